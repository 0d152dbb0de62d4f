// tests/fuzz/fuzz_hadcp_sonar.cpp — libFuzzer target for the sensor input validation of the world
// model: HADCP profiles into world::CurrentField::assimilate and forward-looking sonar scans into
// world::ObstacleTracker::update (firmware/world/), each with the navigation pose it comes with.
//
// Input (fuzz_support.hpp ByteReader; floats are in-range, special (NaN, inf, max, ...) or raw):
//   header: flags (bit 0: forecast grid from the input, else the fixed 12 x 12 x 5 grid) and, if
//           set, nx ny nz (raw bytes), spacing_xy spacing_z origin_n origin_e origin_d u v w
//   then up to 16 records: kind (bit 0: sonar, else HADCP; bit 1: advance_to before it), the
//           NavEstimate (time, n, e, d, heading, pitch, 3 velocities, sigma, valid), then either
//           a HadcpProfile (time, beam heading, depth, count (raw, may exceed 32), cells) or a
//           SonarScan (time, count (raw), contacts). Times are "previous + int16 ms" unless the
//           time's mode byte is >= 0xF0 (then 8 raw bytes: any 64-bit time).
// Properties (FUZZ_CHECK): every grid node is finite after the last profile, and every sample
// after each; after every call, every track's state, covariance and radius, and every forecast,
// is finite; each profile/scan is counted once (used or rejected), and no cell or contact of an
// accepted one goes uncounted.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "firmware/world/current_field.hpp"
#include "firmware/world/obstacle_forecast.hpp"
#include "firmware/world/obstacle_tracker.hpp"
#include "hal/types.hpp"
#include "tests/fuzz/fuzz_support.hpp"

using namespace rdv;
using rdv::fuzz::ByteReader;

namespace {

constexpr std::size_t kMaxRecords = 16;  // one full scan fills the track table; more only costs time
constexpr std::size_t kGridNodes = cap::kCurrentMaxNodesXY * cap::kCurrentMaxNodesXY * cap::kCurrentMaxLayers;

// Large objects: static (CurrentField is ~171 KB).
world::CurrentField g_field;
world::ObstacleTracker g_tracker;
float g_u[kGridNodes], g_v[kGridNodes], g_w[kGridNodes];
world::ObstacleForecast g_forecasts[cap::kMaxTracks];

// RDV_FUZZ_TRACE=1 prints every record and the tracker after it (to read a reproducer).
const bool g_trace = std::getenv("RDV_FUZZ_TRACE") != nullptr;

void trace_nav(const hal::NavEstimate& n) {
  if (!g_trace) return;
  std::printf("nav t=%lld n=%.9g e=%.9g d=%.9g hdg=%.9g pitch=%.9g sigma=%.9g valid=%d\n",
              static_cast<long long>(n.time_us), n.north_m, n.east_m, n.depth_m, static_cast<double>(n.heading_rad),
              static_cast<double>(n.pitch_rad), static_cast<double>(n.position_sigma_m), n.valid ? 1 : 0);
}

hal::TimeUs read_time(ByteReader& in, hal::TimeUs previous) {
  const std::uint8_t mode = in.u8();
  if (mode >= 0xF0) return in.i64();
  const auto delta_ms = static_cast<std::int16_t>(static_cast<std::uint16_t>(in.be(2)));
  // Wrapping add in unsigned: the fuzzer may have put `previous` anywhere in int64.
  return static_cast<hal::TimeUs>(static_cast<std::uint64_t>(previous) +
                                  static_cast<std::uint64_t>(static_cast<std::int64_t>(delta_ms) * 1000));
}

hal::NavEstimate read_nav(ByteReader& in, hal::TimeUs previous) {
  hal::NavEstimate nav;
  nav.time_us = read_time(in, previous);
  nav.north_m = in.f64(-500.0, 4000.0);
  nav.east_m = in.f64(-500.0, 4000.0);
  nav.depth_m = in.f64(-10.0, 1010.0);
  nav.heading_rad = in.f32(-7.0f, 7.0f);
  nav.pitch_rad = in.f32(-1.6f, 1.6f);
  nav.vel_north_mps = in.f32(-3.0f, 3.0f);
  nav.vel_east_mps = in.f32(-3.0f, 3.0f);
  nav.vel_down_mps = in.f32(-3.0f, 3.0f);
  nav.position_sigma_m = in.f32(0.0f, 50.0f);
  nav.valid = in.flag();  // a bool is set from a bit, never memcpy'd (any other byte is UB)
  return nav;
}

void init_field(ByteReader& in, bool from_input) {
  hal::CurrentForecastView f;
  std::uint16_t nx = 12, ny = 12, nz = 5;
  float sxy = 300.0f, sz = 25.0f, on = 0.0f, oe = 0.0f, od = 0.0f, u = 0.2f, v = -0.1f, w = 0.0f;
  if (from_input) {
    nx = in.u8();
    ny = in.u8();
    nz = in.u8();
    sxy = in.f32(0.0f, 1000.0f);
    sz = in.f32(0.0f, 200.0f);
    on = in.f32(-1000.0f, 1000.0f);
    oe = in.f32(-1000.0f, 1000.0f);
    od = in.f32(-10.0f, 100.0f);
    u = in.f32(-25.0f, 25.0f);
    v = in.f32(-25.0f, 25.0f);
    w = in.f32(-1.0f, 1.0f);
  }
  const std::size_t n = static_cast<std::size_t>(nx) * ny * nz;
  const std::size_t fill = n < kGridNodes ? n : kGridNodes;  // init must refuse more than capacity
  // Node i holds (u + s_i, v - s_i, w), s_i = 0.001 (i % 97): a pure function of (u, v, w, i).
  // So the arrays are rewritten only when (u, v, w) differ bit for bit from the last input's, or
  // more nodes are needed: skipping a rewrite skips writing the same values (no state carries
  // over between inputs), and saves ~14 k node writes per input with a large grid.
  static std::uint32_t filled_bits[3] = {0, 0, 0};
  static std::size_t filled = 0;
  std::uint32_t bits[3];
  std::memcpy(&bits[0], &u, 4);
  std::memcpy(&bits[1], &v, 4);
  std::memcpy(&bits[2], &w, 4);
  if (fill > filled || std::memcmp(bits, filled_bits, sizeof bits) != 0) {
    for (std::size_t i = 0; i < fill; ++i) {
      const float s = 0.001f * static_cast<float>(i % 97);
      g_u[i] = u + s;
      g_v[i] = v - s;
      g_w[i] = w;
    }
    std::memcpy(filled_bits, bits, sizeof bits);
    filled = fill;
  }
  f.u_mps = g_u;
  f.v_mps = g_v;
  f.w_mps = g_w;
  f.nx = nx;
  f.ny = ny;
  f.nz = nz;
  f.spacing_xy_m = sxy;
  f.spacing_z_m = sz;
  f.origin_north_m = on;
  f.origin_east_m = oe;
  f.origin_depth_m = od;
  // A grid larger than capacity is refused before any node is read (n > kGridNodes never reads
  // past g_u: init checks the sizes first; ASan would report it otherwise).
  (void)g_field.init(f);
}

// Every node, once per input after the last profile (a NaN stored by any profile would stay:
// blending a NaN node gives NaN).
void check_grid() {
  if (!g_field.ready()) return;
  for (std::uint16_t k = 0; k < g_field.nz(); ++k)
    for (std::uint16_t j = 0; j < g_field.ny(); ++j)
      for (std::uint16_t i = 0; i < g_field.nx(); ++i) {
        const Vec3f x = g_field.node(i, j, k);
        FUZZ_CHECK(fuzz::finite(x.x()) && fuzz::finite(x.y()) && fuzz::finite(x.z()));
      }
}

// After each profile: the field sampled where the profile was taken, and elsewhere.
void check_field(const hal::HadcpProfile& p, const hal::NavEstimate& nav) {
  if (!g_field.ready()) return;
  const float pts[3][3] = {{static_cast<float>(nav.north_m), static_cast<float>(nav.east_m), p.depth_m},
                           {p.cells[0].range_m, p.beam_heading_rad, p.depth_m},
                           {1000.0f, 1000.0f, 30.0f}};
  for (const auto& q : pts) {
    const Vec3f s = g_field.sample(q[0], q[1], q[2]);
    FUZZ_CHECK(fuzz::finite(s.x()) && fuzz::finite(s.y()) && fuzz::finite(s.z()));
  }
}

void check_tracker() {
  FUZZ_CHECK(g_tracker.track_count() <= cap::kMaxTracks);
  for (std::size_t i = 0; i < g_tracker.track_count(); ++i) {
    const world::ObstacleTrack& t = g_tracker.track(i);
    FUZZ_CHECK(t.x.allFinite());
    FUZZ_CHECK(t.P.allFinite());
    FUZZ_CHECK(fuzz::finite(t.radius_m) && t.radius_m >= 0.0f);
  }
  const std::size_t n = g_tracker.forecasts(g_forecasts, cap::kMaxTracks);
  FUZZ_CHECK(n == g_tracker.confirmed_count());
  for (std::size_t i = 0; i < n; ++i) {
    const world::ObstacleForecast& f = g_forecasts[i];
    for (float t : {0.0f, 60.0f, 600.0f}) {
      const Vec3f c = f.centre_at(t);
      FUZZ_CHECK(c.allFinite());
      FUZZ_CHECK(fuzz::finite(f.boundary_at(t)));
    }
  }
}

void hadcp_record(ByteReader& in, const hal::NavEstimate& nav) {
  hal::HadcpProfile p;
  p.time_us = read_time(in, nav.time_us);
  p.beam_heading_rad = in.f32(-7.0f, 7.0f);
  p.depth_m = in.f32(-10.0f, 1010.0f);
  p.count = in.u8();
  const std::size_t cells = p.count < hal::kHadcpMaxCells ? p.count : hal::kHadcpMaxCells;
  for (std::size_t c = 0; c < cells; ++c) {
    p.cells[c].range_m = in.f32(-10.0f, 200.0f);
    p.cells[c].vel_north_mps = in.f32(-6.0f, 6.0f);
    p.cells[c].vel_east_mps = in.f32(-6.0f, 6.0f);
    p.cells[c].correlation = in.f32(-0.2f, 1.2f);
  }
  const world::CurrentFieldStats before = g_field.stats();
  const Status s = g_field.assimilate(p, nav);
  if (g_trace) {
    std::printf("profile t=%lld beam=%.9g depth=%.9g count=%u -> %s\n", static_cast<long long>(p.time_us),
                static_cast<double>(p.beam_heading_rad), static_cast<double>(p.depth_m), p.count, to_string(s));
  }
  const world::CurrentFieldStats& after = g_field.stats();
  FUZZ_CHECK((after.profiles_used - before.profiles_used) + (after.profiles_rejected - before.profiles_rejected) <= 1);
  if (s == Status::Ok || s == Status::Empty) {
    FUZZ_CHECK(p.count <= hal::kHadcpMaxCells);
    FUZZ_CHECK((after.cells_used - before.cells_used) + (after.cells_rejected - before.cells_rejected) == p.count);
  } else {
    FUZZ_CHECK(after.profiles_rejected == before.profiles_rejected + 1);
    FUZZ_CHECK(after.cells_used == before.cells_used);
  }
  check_field(p, nav);
}

void sonar_record(ByteReader& in, const hal::NavEstimate& nav) {
  hal::SonarScan scan;
  scan.time_us = read_time(in, nav.time_us);
  scan.count = in.u8();
  const std::size_t n = scan.count < hal::kSonarMaxContacts ? scan.count : hal::kSonarMaxContacts;
  for (std::size_t c = 0; c < n; ++c) {
    scan.contacts[c].range_m = in.f32(-10.0f, 250.0f);
    scan.contacts[c].bearing_rad = in.f32(-4.0f, 4.0f);
    scan.contacts[c].elevation_rad = in.f32(-2.0f, 2.0f);
    scan.contacts[c].radius_m = in.f32(-5.0f, 300.0f);
  }
  const world::ObstacleTrackerStats b = g_tracker.stats();
  const Status s = g_tracker.update(scan, nav);
  if (g_trace) {
    std::printf("scan t=%lld count=%u -> %s\n", static_cast<long long>(scan.time_us), scan.count, to_string(s));
    for (std::size_t c = 0; c < n; ++c) {
      const hal::SonarContact& k = scan.contacts[c];
      std::printf("  contact r=%.9g b=%.9g el=%.9g rad=%.9g\n", static_cast<double>(k.range_m),
                  static_cast<double>(k.bearing_rad), static_cast<double>(k.elevation_rad),
                  static_cast<double>(k.radius_m));
    }
    for (std::size_t i = 0; i < g_tracker.track_count(); ++i) {
      const world::ObstacleTrack& t = g_tracker.track(i);
      std::printf("  track %zu id=%u hits=%u x=(%.6g %.6g %.6g | %.6g %.6g %.6g) P00=%.6g P33=%.6g t=%lld\n", i, t.id,
                  t.hits, static_cast<double>(t.x[0]), static_cast<double>(t.x[1]), static_cast<double>(t.x[2]),
                  static_cast<double>(t.x[3]), static_cast<double>(t.x[4]), static_cast<double>(t.x[5]),
                  static_cast<double>(t.P(0, 0)), static_cast<double>(t.P(3, 3)), static_cast<long long>(t.time_us));
    }
  }
  const world::ObstacleTrackerStats& a = g_tracker.stats();
  FUZZ_CHECK((a.scans_used - b.scans_used) + (a.scans_rejected - b.scans_rejected) == 1);
  if (s == Status::Ok) {
    FUZZ_CHECK(scan.count <= hal::kSonarMaxContacts);
    const std::uint64_t counted = std::uint64_t{a.contacts_used - b.contacts_used} +
                                  (a.rejected_not_finite - b.rejected_not_finite) +
                                  (a.rejected_range - b.rejected_range) + (a.rejected_radius - b.rejected_radius) +
                                  (a.rejected_volume - b.rejected_volume) + (a.rejected_coast - b.rejected_coast) +
                                  (a.rejected_full - b.rejected_full) +
                                  (a.rejected_numeric - b.rejected_numeric);
    FUZZ_CHECK(counted >= scan.count);  // a contact may be counted twice (a failed merge), never zero times
  }
  check_tracker();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (g_trace) std::setvbuf(stdout, nullptr, _IONBF, 0);
  ByteReader in(data, size);
  const std::uint8_t flags = in.u8();
  init_field(in, (flags & 1u) != 0);
  FUZZ_CHECK(g_tracker.init(world::ObstacleTrackerConfig{}, world::OperatingVolume{}) == Status::Ok);

  hal::TimeUs t = 10'000'000;
  for (std::size_t r = 0; r < kMaxRecords && !in.empty(); ++r) {
    const std::uint8_t kind = in.u8();
    const hal::NavEstimate nav = read_nav(in, t);
    t = nav.time_us;
    trace_nav(nav);
    if ((kind & 2u) != 0) {
      (void)g_tracker.advance_to(nav.time_us);
      check_tracker();
    }
    if ((kind & 1u) != 0) {
      sonar_record(in, nav);
    } else {
      hadcp_record(in, nav);
    }
  }
  if (g_field.stats().profiles_used > 0) check_grid();
  return 0;
}
