// Fault injection (sil/sim/faults.hpp, issue 7 part 3): the decorators do what the scenario asks
// and nothing when it asks nothing; the attacker's frames reach a real comms::Link, and the
// injector's "accepted" count is right both ways: zero against an authenticated link, and not
// zero against a link without a key (so the campaign's zero can fail). The scenario's "faults"
// object, `--fault` items and "base" files are read strictly.
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "firmware/comms/authenticator.hpp"
#include "firmware/comms/frame_codec.hpp"
#include "firmware/comms/link.hpp"
#include "firmware/comms/siphash.hpp"
#include "sil/run/scenario.hpp"
#include "sil/sim/faults.hpp"
#include "tests/support/fakes.hpp"

#include "tests/support/sil_group.hpp"

using namespace rdv;
using namespace rdv::sil;

namespace {

constexpr std::uint8_t kLeader = 2;
constexpr std::uint8_t kFollower = 1;
const char* const kKeyHex = "000102030405060708090a0b0c0d0e0f";  // the reference test key, test data

hal::ModemFrame sealed_request(std::uint32_t counter, std::uint16_t request_id) {
  comms::RendezvousRequest r;
  r.request_id = request_id;
  r.north_m = 1500.0;
  r.east_m = 2500.0;
  r.depth_m = 30.0;
  r.rendezvous_time_s = 1800.0;
  r.tolerance_s = 300.0;
  hal::ModemFrame f;
  CHECK(comms::encode_frame(comms::Message::of(r), kLeader, kFollower, counter, f) == Status::Ok);
  comms::SipHashKey k;
  CHECK(comms::siphash_key_from_hex(kKeyHex, 32, k) == Status::Ok);
  comms::write_tag(f, comms::siphash24(k, f.bytes, comms::kMacCoveredBytes));
  return f;
}

// One simulated second at 20 Hz: the link polls every frame, then the injector settles.
struct Bench {
  explicit Bench(const sim::FaultParams& p, bool with_key)
      : ctx(p, 42), faulty(inner, ctx, kLeader, kFollower), link(faulty) {
    comms::LinkConfig c;
    c.own_id = kFollower;
    c.insecure_no_auth = !with_key;  // the unkeyed bench means an unauthenticated link
    if (with_key) {
      CHECK(auth.set_key_hex(kKeyHex, 32) == Status::Ok);
      c.authenticator = &auth;
    }
    CHECK(link.configure(c) == Status::Ok);
    faulty.watch(&link);
  }
  int run_until(double t_end_s) {
    int delivered = 0;
    for (; t_us <= static_cast<hal::TimeUs>(t_end_s * 1e6); t_us += 50000) {
      ctx.set_time(t_us);
      link.poll(t_us);
      comms::ReceivedMessage rx;
      while (link.receive(rx)) {
        ++delivered;
        if (rx.message.type == comms::MessageType::RendezvousRequest) requests.push_back(rx.message.request.request_id);
      }
      faulty.end_of_frame();
    }
    return delivered;
  }
  test::FakeModem inner;
  sim::FaultContext ctx;
  sim::FaultyModem faulty;
  comms::SipHashAuthenticator auth;
  comms::Link link;
  hal::TimeUs t_us = 0;
  std::vector<std::uint16_t> requests;
};

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = std::string(RDV_TEST_TMP_DIR) + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_GROUP(FaultyModem){};

TEST(FaultyModem, NoFaultPassesFramesThroughAndInjectsNothing) {
  sim::FaultParams none;
  CHECK_FALSE(none.any());
  Bench b(none, true);
  b.inner.inbox.push_back(sealed_request(10, 7));
  LONGS_EQUAL(1, b.run_until(600.0));
  LONGS_EQUAL(0, b.ctx.counters().forged_injected + b.ctx.counters().replayed_injected + b.ctx.counters().corrupted);
}

TEST(FaultyModem, ForgeriesAreRejectedAsBadTagsByAnAuthenticatedLink) {
  sim::FaultParams p;
  p.forged_period_s = 10.0;
  p.attack_start_s = 5.0;
  Bench b(p, true);
  b.inner.inbox.push_back(sealed_request(10, 7));  // an intact leader frame for mode 2 to tamper with
  b.run_until(300.0);
  const sim::FaultCounters& c = b.ctx.counters();
  LONGS_EQUAL(30, c.forged_injected);  // due at t = 5, 15, ..., 295; each injected at the next poll
  LONGS_EQUAL(0, c.forged_accepted);
  LONGS_EQUAL(30, b.link.counters().forged());  // every one counted under BadTag
  LONGS_EQUAL(1, b.requests.size());            // only the real request was delivered
  LONGS_EQUAL(7, b.requests[0]);
}

TEST(FaultyModem, TheAcceptedCountCanFailWithoutAKey) {
  sim::FaultParams p;
  p.forged_period_s = 10.0;
  p.attack_start_s = 5.0;
  Bench b(p, false);
  b.run_until(100.0);
  const sim::FaultCounters& c = b.ctx.counters();
  LONGS_EQUAL(10, c.forged_injected);
  // Modes 0, 1, 2, 0, ...: mode 0 carries a random tag (refused: a tag with no authenticator);
  // mode 2 needs a heard frame (none here: it falls back to an untagged forgery, like mode 1).
  // The untagged ones are accepted by a link without a key: 6 of the 10.
  LONGS_EQUAL(6, c.forged_accepted);
  LONGS_EQUAL(4, b.link.counters().forged());
  LONGS_EQUAL(c.forged_accepted, b.requests.size());
  for (std::uint16_t id : b.requests) CHECK(id >= 4000);
}

TEST(FaultyModem, ReplaysAreRefusedAsDuplicates) {
  sim::FaultParams p;
  p.replay_period_s = 10.0;
  p.attack_start_s = 5.0;
  Bench b(p, true);
  b.inner.inbox.push_back(sealed_request(10, 7));
  b.inner.inbox.push_back(sealed_request(11, 8));
  b.run_until(200.0);
  const sim::FaultCounters& c = b.ctx.counters();
  LONGS_EQUAL(20, c.replayed_injected);
  LONGS_EQUAL(0, c.replayed_accepted);
  LONGS_EQUAL(20, b.link.counters().duplicates + b.link.counters().stale);
  LONGS_EQUAL(2, b.requests.size());
}

TEST(FaultyModem, CorruptedFramesAreCountedAsChannelErrors) {
  sim::FaultParams p;
  p.corrupt_probability = 1.0;
  Bench b(p, true);
  for (std::uint32_t i = 0; i < 50; ++i) b.inner.inbox.push_back(sealed_request(10 + i, 7));
  b.run_until(10.0);
  LONGS_EQUAL(50, b.ctx.counters().corrupted);
  // 1..4 random bytes overwritten: refused on the envelope (mostly the CRC; a hit on the
  // version byte is BadVersion), never as a forgery. Only a frame whose every overwritten byte
  // kept its value (p ~ 1/256 each) arrives intact and is accepted.
  const comms::LinkCounters& lc = b.link.counters();
  LONGS_EQUAL(50, lc.received + lc.rejected_total());
  CHECK(lc.rejected_total() >= 47);
  CHECK(lc.corrupted() >= 40);
  LONGS_EQUAL(0, lc.forged());
}

TEST_GROUP(FaultySensors){};

namespace {
class OneNav final : public hal::Navigation {
 public:
  bool latest(hal::NavEstimate& out) override {
    out = n;
    return true;
  }
  hal::NavEstimate n{};
};
class ScanQueue final : public hal::Sonar {
 public:
  bool poll(hal::SonarScan& out) override {
    if (q.empty()) return false;
    out = q.front();
    q.pop_front();
    return true;
  }
  std::deque<hal::SonarScan> q;
};
class ProfileQueue final : public hal::Hadcp {
 public:
  bool poll(hal::HadcpProfile& out) override {
    if (q.empty()) return false;
    out = q.front();
    q.pop_front();
    return true;
  }
  std::deque<hal::HadcpProfile> q;
};
}  // namespace

TEST(FaultySensors, SonarDropoutWithholdsScansOnlyInItsWindow) {
  sim::FaultParams p;
  p.sonar_dropout = {10.0, 5.0};
  sim::FaultContext ctx(p, 1);
  ScanQueue inner;
  sim::FaultySonar s(inner, ctx);
  int seen = 0;
  for (int k = 0; k < 40; ++k) {  // one scan every 0.5 s for 20 s
    ctx.set_time(static_cast<hal::TimeUs>(k) * 500000);
    hal::SonarScan scan;
    scan.time_us = ctx.time_us();
    scan.count = 1;
    scan.contacts[0].range_m = 50.0f;
    inner.q.push_back(scan);
    hal::SonarScan out;
    while (s.poll(out)) ++seen;
  }
  LONGS_EQUAL(10, ctx.counters().sonar_dropped);  // t = 10.0 .. 14.5
  LONGS_EQUAL(30, seen);
}

TEST(FaultySensors, HadcpDropoutForeverWithNegativeDuration) {
  sim::FaultParams p;
  p.hadcp_dropout = {2.0, -1.0};
  sim::FaultContext ctx(p, 1);
  ProfileQueue inner;
  sim::FaultyHadcp h(inner, ctx);
  int seen = 0;
  for (int k = 0; k < 10; ++k) {
    ctx.set_time(static_cast<hal::TimeUs>(k) * 1000000);
    inner.q.push_back(hal::HadcpProfile{});
    hal::HadcpProfile out;
    while (h.poll(out)) ++seen;
  }
  LONGS_EQUAL(2, seen);
  LONGS_EQUAL(8, ctx.counters().hadcp_dropped);
}

TEST(FaultySensors, NanValuesAtTheConfiguredRateAndOnlyOneFieldEach) {
  sim::FaultParams p;
  p.nan_probability = 0.25;
  sim::FaultContext ctx(p, 3);
  OneNav inner;
  sim::FaultyNavigation nav(inner, ctx);
  int nans = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    inner.n.time_us = static_cast<hal::TimeUs>(k + 1) * 100000;
    inner.n.north_m = 100.0;
    inner.n.valid = true;
    hal::NavEstimate a, b;
    CHECK(nav.latest(a));
    CHECK(nav.latest(b));  // the same estimate read twice: the same fault, not a new draw
    const int bad = std::isnan(a.north_m) + std::isnan(a.east_m) + std::isnan(a.depth_m) + std::isnan(a.heading_rad) +
                    std::isnan(a.vel_north_mps);
    CHECK(bad <= 1);
    LONGS_EQUAL(std::isnan(a.north_m), std::isnan(b.north_m));
    nans += bad;
  }
  LONGS_EQUAL(nans, ctx.counters().nan_values);
  // Binomial(4000, 0.25): mean 1000, sd 27.4; 5 sd either way.
  CHECK(nans > 863 && nans < 1137);
}

TEST(FaultySensors, NavigationJumpAppliesInItsWindow) {
  sim::FaultParams p;
  p.nav_jump_time_s = 10.0;
  p.nav_jump_m = {30.0, -20.0};
  p.nav_jump_duration_s = 5.0;
  sim::FaultContext ctx(p, 1);
  OneNav inner;
  sim::FaultyNavigation nav(inner, ctx);
  for (double t : {9.9, 10.0, 14.9, 15.0}) {
    inner.n.time_us = static_cast<hal::TimeUs>(t * 1e6);
    inner.n.north_m = 100.0;
    inner.n.east_m = 200.0;
    hal::NavEstimate out;
    CHECK(nav.latest(out));
    const bool in = t >= 10.0 && t < 15.0;
    DOUBLES_EQUAL(in ? 130.0 : 100.0, out.north_m, 1e-12);
    DOUBLES_EQUAL(in ? 180.0 : 200.0, out.east_m, 1e-12);
  }
}

TEST_GROUP_BASE(FaultScenario, rdv::test::SilGroup){};

TEST(FaultScenario, BaseFileAndFaultsObjectAreRead) {
  const std::string base = write_temp("fault_base.json", R"({"name": "b", "seed": 5, "duration_s": 1000,
      "map": {"open_water": true, "size_north_m": 1000, "size_east_m": 1000}, "rendezvous": {"tr_s": 600},
      "follower": {"start": [200, 200, 30]}, "leader": {"centre_north_m": 700, "centre_east_m": 700}})");
  const std::string child = write_temp("fault_child.json", R"({"base": "fault_base.json", "name": "c",
      "rendezvous": {"eps_s": 120}, "faults": {"modem_loss": 0.6, "sonar_dropout": [600, 120], "nav_jump_m": [30, -30]}})");
  (void)base;
  const run::LoadResult r = run::load_scenario(child);
  CHECK_TRUE_TEXT(r.scenario.has_value(), r.error.c_str());
  STRCMP_EQUAL("c", r.scenario->name.c_str());
  LONGS_EQUAL(5, r.scenario->seed);                         // from the base
  DOUBLES_EQUAL(600.0, r.scenario->rendezvous.tr_s, 0.0);   // from the base, merged object
  DOUBLES_EQUAL(120.0, r.scenario->rendezvous.eps_s, 0.0);  // from the child
  DOUBLES_EQUAL(0.6, r.scenario->faults.modem_loss, 0.0);
  DOUBLES_EQUAL(600.0, r.scenario->faults.sonar_dropout.start_s, 0.0);
  DOUBLES_EQUAL(120.0, r.scenario->faults.sonar_dropout.duration_s, 0.0);
  DOUBLES_EQUAL(-30.0, r.scenario->faults.nav_jump_m[1], 0.0);
  CHECK(r.scenario->faults.any());
}

TEST(FaultScenario, ErrorsNameTheFieldAndTheFile) {
  const std::string typo =
      write_temp("fault_typo.json", R"({"map": {"open_water": true}, "faults": {"modem_los": 0.6}})");
  run::LoadResult r = run::load_scenario(typo);
  CHECK_FALSE(r.scenario.has_value());
  CHECK_TEXT(r.error.find("faults.modem_los") != std::string::npos, r.error.c_str());
  CHECK(r.error.rfind(typo, 0) == 0);
  const std::string range =
      write_temp("fault_range.json", R"({"map": {"open_water": true}, "faults": {"modem_loss": 0.99}})");
  r = run::load_scenario(range);
  CHECK_TEXT(r.error.find("faults.modem_loss") != std::string::npos, r.error.c_str());
  const std::string nobase = write_temp("fault_nobase.json", R"({"base": "does_not_exist.json"})");
  r = run::load_scenario(nobase);
  CHECK_TEXT(r.error.find("base: cannot open") != std::string::npos, r.error.c_str());
  const std::string dev = write_temp("fault_dev.json", R"({"base": "/dev/stdin"})");  // would block
  r = run::load_scenario(dev);
  CHECK_TEXT(r.error.find("not a regular file") != std::string::npos, r.error.c_str());
  const std::string loop = write_temp("fault_loop.json", R"({"base": "fault_loop.json"})");
  r = run::load_scenario(loop);
  CHECK_TEXT(r.error.find("levels of base") != std::string::npos, r.error.c_str());
}

TEST(FaultScenario, CommandLineItemsUseTheSameReader) {
  run::Scenario s;
  std::string err;
  CHECK(run::apply_fault_options(s, {"modem_loss=0.6", "hadcp_dropout=[300,900]", "planner_budget_scale=0.5"}, err));
  DOUBLES_EQUAL(0.6, s.faults.modem_loss, 0.0);
  DOUBLES_EQUAL(900.0, s.faults.hadcp_dropout.duration_s, 0.0);
  DOUBLES_EQUAL(0.5, s.faults.planner_budget_scale, 0.0);
  CHECK_FALSE(run::apply_fault_options(s, {"modem_loss"}, err));
  CHECK_TEXT(err.find("KEY=VALUE") != std::string::npos, err.c_str());
  CHECK_FALSE(run::apply_fault_options(s, {"sonar_dropuot=[1,2]"}, err));
  CHECK_TEXT(err.find("--fault.sonar_dropuot") != std::string::npos, err.c_str());
  CHECK_FALSE(run::apply_fault_options(s, {"modem_loss=lots"}, err));
  CHECK_TEXT(err.find("not a number") != std::string::npos, err.c_str());
  // The host stall (the watchdog's test fault): off by default, a stall of zero wall time refused.
  run::Scenario h;
  CHECK_FALSE(h.faults.any());
  CHECK(run::apply_fault_options(h, {"host_stall_s=5"}, err));
  CHECK(h.faults.any());
  DOUBLES_EQUAL(3600.0, h.faults.host_stall_wall_s, 0.0);
  CHECK_FALSE(run::apply_fault_options(h, {"host_stall_wall_s=0"}, err));
  CHECK_TEXT(err.find("--fault.host_stall_wall_s") != std::string::npos, err.c_str());
}

TEST(FaultScenario, ShippedFaultFilesLoad) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(RDV_SOURCE_DIR) + "/scenarios/faults")) {
    const run::LoadResult r = run::load_scenario(e.path().string());
    CHECK_TRUE_TEXT(r.scenario.has_value(), r.error.c_str());
    CHECK(e.path().stem() == "none" || r.scenario->faults.any());
    ++n;
  }
  CHECK(n >= 12);
}
