// Campaign bookkeeping: run seeds against a textbook splitmix64, the global index and shards
// (brute-force partition), Slurm array variables, the merge's checks (missing, twice, foreign
// runs) and its statistics against values computed by hand from handcrafted summaries.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "sil/campaign/campaign.hpp"
#include "sil/campaign/merge.hpp"

#include <CppUTest/TestHarness.h>

namespace fs = std::filesystem;
using namespace rdv::sil::campaign;

namespace {

// Steele, Lea, Flood (2014) splitmix64 finaliser, written out independently of firmware/core/rng.hpp.
std::uint64_t ref_splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
std::uint64_t ref_fnv1a(const std::string& s) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

CampaignSpec small_spec() {
  CampaignSpec s;
  for (const char* k : {"scenA", "scenB"}) {
    ScenarioEntry e;
    e.key = k;
    e.name = k;
    e.file = std::string(k) + ".json";
    e.file_hash = ref_fnv1a(k);
    e.request_time_s = 10;
    e.tr_s = 500;
    e.eps_s = 150;
    s.scenarios.push_back(e);
  }
  s.algos = {"pso", "de"};
  s.runs = 3;
  s.base_seed = 42;
  return s;
}

std::map<std::string, std::string> g_env;
const char* fake_getenv(const char* name) {
  const auto it = g_env.find(name);
  return it == g_env.end() ? nullptr : it->second.c_str();
}

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

struct FakeRun {
  std::string outcome;
  double tf, coast, obstacle;
  int collisions;
  unsigned replans, plans, ffe;
  std::string cancel;
  std::string firmware;  // the firmware's claim ("": a summary from before the truth verdict)
};

std::string summary(std::uint64_t seed, const FakeRun& r, double tr) {
  const bool met = r.tf >= 0;
  return std::string("{\"scenario\":\"x\",\"algorithm\":\"y\",\"seed\":") + std::to_string(seed) + ",\"outcome\":\"" +
         r.outcome + "\",\"success\":" + (r.outcome == "met" ? "true" : "false") + ",\"tf_s\":" + std::to_string(r.tf) +
         ",\"arrival_error_s\":" + std::to_string(met ? r.tf - tr : 0.0) +
         ",\"min_coast_clearance_m\":" + std::to_string(r.coast) +
         ",\"min_obstacle_clearance_m\":" + std::to_string(r.obstacle) +
         ",\"collisions\":" + std::to_string(r.collisions) + ",\"replans\":" + std::to_string(r.replans) +
         ",\"plans_accepted\":" + std::to_string(r.plans) + ",\"first_feasible_eval\":" + std::to_string(r.ffe) +
         ",\"cancel_reason\":\"" + r.cancel + "\"" +
         (r.firmware.empty() ? std::string()
                             : ",\"firmware\":{\"outcome\":\"" + r.firmware + "\"},\"verdict_disagrees\":" +
                                   ((r.firmware == "met") != (r.outcome == "met") ? "true" : "false")) +
         "}";
}

// A complete campaign directory for small_spec() written by 2 shards; (scenA, de) has known values.
std::string make_campaign(const std::string& name) {
  const std::string dir = std::string(RDV_TEST_TMP_DIR) + "/" + name;
  fs::remove_all(dir);
  const CampaignSpec spec = small_spec();
  write(dir + "/manifest.json", manifest_json(spec));
  // The second run's firmware claimed met where truth says late: one disagreement.
  const FakeRun de_runs[3] = {{"met", 480.0, 120.0, 30.0, 0, 4, 5, 100, "", "met"},
                              {"met_late", 700.0, 80.0, 1e9, 0, 6, 7, 300, "", "met"},
                              {"cancelled", -1.0, 200.0, 12.5, 1, 1, 0, 0, "infeasible", "cancelled"}};
  const FakeRun plain = {"met", 500.0, 1e9, 1e9, 0, 2, 1, 10, "", ""};
  std::vector<std::uint64_t> shard[2];
  for (std::uint64_t g = 0; g < spec.total(); ++g) {
    const RunId id = run_at(spec, g);
    const bool special = id.scenario == 0 && spec.algos[id.algo] == "de";
    const std::string d = run_dir(dir, spec, id);
    write(d + "/summary.json", summary(run_seed(spec.base_seed, spec.scenarios[id.scenario].key, id.index),
                                       special ? de_runs[id.index] : plain, 500.0));
    write(d + "/timing.json",
          "{\"first_plan_wall_ms\": " + std::to_string(10.0 * (id.index + 1)) + ", \"wall_s\": 2.0}");
    shard[g % 2].push_back(g);
  }
  for (int i = 0; i < 2; ++i) {
    std::string runs;
    for (auto g : shard[i]) runs += (runs.empty() ? "" : ",") + std::to_string(g);
    write(dir + "/shards/shard-" + std::to_string(i + 1) + "-of-2.json",
          "{\"shard\":" + std::to_string(i + 1) + ",\"count\":2,\"runs\":[" + runs + "]}");
  }
  return dir;
}

bool any_error_contains(const std::vector<std::string>& errors, const std::string& needle) {
  for (const auto& e : errors)
    if (e.find(needle) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_GROUP(CampaignSeeds){};

TEST(CampaignSeeds, RunSeedIsTheDocumentedSplitmixChain) {
  for (std::uint64_t base : {0ull, 1ull, 0xdeadbeefull})
    for (const char* key : {"scenario1", "scenario4", "tiny"})
      for (std::uint32_t i : {0u, 1u, 29u, 1000u}) {
        const std::uint64_t expect = ref_splitmix64(ref_splitmix64(base ^ ref_fnv1a(key)) +
                                                    0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(i) + 1));
        CHECK(run_seed(base, key, i) == expect);
      }
}

TEST(CampaignSeeds, SeedsAreDistinctAcrossScenariosAndRuns) {
  std::set<std::uint64_t> seen;
  for (const char* key : {"scenario1", "scenario2", "scenario3", "scenario4"})
    for (std::uint32_t i = 0; i < 200; ++i) seen.insert(run_seed(7, key, i));
  LONGS_EQUAL(800, seen.size());
  CHECK(run_seed(7, "scenario1", 0) != run_seed(8, "scenario1", 0));
}

TEST(CampaignSeeds, GlobalIndexIsABijectionInTheDocumentedOrder) {
  CampaignSpec spec = small_spec();
  spec.runs = 5;
  spec.algos = {"pso", "bbo", "de"};
  std::uint64_t expect = 0;
  for (std::size_t s = 0; s < spec.scenarios.size(); ++s)
    for (std::uint32_t r = 0; r < spec.runs; ++r)
      for (std::size_t a = 0; a < spec.algos.size(); ++a, ++expect) {
        const RunId id{s, a, r};
        CHECK(global_index(spec, id) == expect);
        const RunId back = run_at(spec, expect);
        CHECK(back.scenario == s && back.algo == a && back.index == r);
      }
  CHECK(expect == spec.total());
  STRCMP_EQUAL("scenB/bbo/004", run_name(spec, RunId{1, 1, 4}).c_str());
}

TEST(CampaignSeeds, ShardsPartitionTheRuns) {
  const std::uint64_t total = 30;
  for (std::uint32_t n = 1; n <= 7; ++n) {
    std::vector<int> hits(total, 0);
    for (std::uint32_t i = 1; i <= n; ++i)
      for (std::uint64_t g = i - 1; g < total; g += n) ++hits[g];  // what run_campaign iterates
    for (std::uint64_t g = 0; g < total; ++g) LONGS_EQUAL(1, hits[g]);
  }
}

TEST_GROUP(CampaignShard){void teardown() override{g_env.clear();
}
}
;

TEST(CampaignShard, ParsesAndRejects) {
  Shard s;
  std::string e;
  CHECK(parse_shard("2/8", s, e));
  LONGS_EQUAL(2, s.index);
  LONGS_EQUAL(8, s.count);
  CHECK(parse_shard("1/1", s, e));
  for (const char* bad : {"0/3", "4/3", "1/0", "3", "a/b", "-1/3", "1/3x", "", "/3"})
    CHECK_FALSE(parse_shard(bad, s, e));
}

TEST(CampaignShard, SlurmArrayStartingAtOneOrZero) {
  Shard s;
  std::string e;
  CHECK_FALSE(shard_from_slurm(&fake_getenv, s, e));  // not an array task
  CHECK(e.empty());
  g_env = {{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "1"}};
  CHECK(shard_from_slurm(&fake_getenv, s, e));
  LONGS_EQUAL(3, s.index);
  LONGS_EQUAL(3, s.count);
  g_env = {{"SLURM_ARRAY_TASK_ID", "0"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "0"}};
  CHECK(shard_from_slurm(&fake_getenv, s, e));
  LONGS_EQUAL(1, s.index);
  g_env = {{"SLURM_ARRAY_TASK_ID", "9"},
           {"SLURM_ARRAY_TASK_COUNT", "4"},
           {"SLURM_ARRAY_TASK_MIN", "3"},
           {"SLURM_ARRAY_TASK_STEP", "2"}};  // --array=3-9:2 -> 3,5,7,9
  CHECK(shard_from_slurm(&fake_getenv, s, e));
  LONGS_EQUAL(4, s.index);
  LONGS_EQUAL(4, s.count);
}

TEST(CampaignShard, NonContiguousArraysAreRefused) {
  Shard s;
  std::string e;
  g_env = {
      {"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_COUNT", "3"}, {"SLURM_ARRAY_TASK_MIN", "1"}};  // --array=1,3,7
  CHECK_FALSE(shard_from_slurm(&fake_getenv, s, e));
  CHECK(e.find("contiguous") != std::string::npos);
  g_env = {{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "3"}};
  CHECK_FALSE(shard_from_slurm(&fake_getenv, s, e));
  CHECK_FALSE(e.empty());
}

TEST_GROUP(CampaignMerge){};

TEST(CampaignMerge, ManifestRoundTrips) {
  const CampaignSpec a = small_spec();
  CampaignSpec b;
  std::string e;
  CHECK(parse_manifest(manifest_json(a), b, e));
  CHECK(same_campaign(a, b));
  CHECK(b.scenarios[1].file_hash == a.scenarios[1].file_hash);
  DOUBLES_EQUAL(150.0, b.scenarios[0].eps_s, 0);
  b.scenarios[0].file_hash ^= 1;  // the scenario file changed between shards
  CHECK_FALSE(same_campaign(a, b));
  CHECK_FALSE(parse_manifest("{\"format\":\"other\"}", b, e));
}

TEST(CampaignMerge, StatisticsMatchHandComputedValues) {
  const std::string dir = make_campaign("merge_stats");
  const CampaignSpec spec = small_spec();
  std::vector<RunRecord> recs;
  std::vector<std::string> errors;
  CHECK(collect_runs(dir, spec, recs, errors));
  LONGS_EQUAL(0, errors.size());
  LONGS_EQUAL(12, recs.size());
  const std::vector<Cell> cells = aggregate(spec, recs);
  LONGS_EQUAL(4, cells.size());
  const Cell& c = cells[1];  // scenA x de (scenario-major, algorithms in manifest order)
  LONGS_EQUAL(0, c.scenario);
  STRCMP_EQUAL("de", spec.algos[c.algo].c_str());
  LONGS_EQUAL(3, c.runs);
  LONGS_EQUAL(1, c.success);
  LONGS_EQUAL(1, c.met);
  LONGS_EQUAL(1, c.met_late);
  LONGS_EQUAL(1, c.cancelled);
  LONGS_EQUAL(3, c.claim_n);
  LONGS_EQUAL(2, c.firmware_met);
  LONGS_EQUAL(1, c.disagreements);
  LONGS_EQUAL(2, c.tf_n);
  DOUBLES_EQUAL(590.0, c.tf_mean_s, 1e-9);                          // (480 + 700) / 2
  DOUBLES_EQUAL(std::sqrt(2.0 * 110.0 * 110.0), c.tf_std_s, 1e-9);  // n-1: sqrt((110^2 + 110^2) / 1)
  DOUBLES_EQUAL(90.0, c.arrival_error_mean_s, 1e-9);                // (-20 + 200) / 2
  DOUBLES_EQUAL(80.0, c.coast_min_m, 1e-9);
  DOUBLES_EQUAL(120.0, c.coast_median_m, 1e-9);  // of 80, 120, 200
  CHECK(c.has_obstacles);
  DOUBLES_EQUAL(12.5, c.obstacle_min_m, 1e-9);
  DOUBLES_EQUAL(21.25, c.obstacle_median_m, 1e-9);  // of 12.5, 30 (1e9 = none)
  LONGS_EQUAL(2, c.planned_n);
  DOUBLES_EQUAL(200.0, c.first_feasible_eval_median, 1e-9);  // of 100, 300 (the run without plans is left out)
  DOUBLES_EQUAL(11.0 / 3.0, c.replans_mean, 1e-9);
  LONGS_EQUAL(1, c.collisions);
  LONGS_EQUAL(1, c.cancels);
  LONGS_EQUAL(3, c.timed_n);
  DOUBLES_EQUAL(15.0, c.first_plan_wall_ms_median, 1e-9);  // of 10, 20 (runs with plans)
  const Cell& p = cells[0];                                // scenA x pso: no coast, no obstacle in any run
  CHECK_FALSE(p.has_coast);
  CHECK_FALSE(p.has_obstacles);
  DOUBLES_EQUAL(0.0, p.tf_std_s, 1e-12);
  const std::string csv = aggregate_csv(spec, cells);
  CHECK(csv.find(
            "\nscenA,de,3,1,0.3333,1,1,1,0,0,0,500.000,150.000,2,590.000,155.563,480.000,700.000,90.000,80.000,120.000,"
            "12.500,21.250,200.0,3.667,1,1,0,,,,0,3,2,1\n") != std::string::npos);
  CHECK(csv.find("\nscenA,pso,3,3,1.0000,3,0,0,0,0,0,500.000,150.000,3,500.000,0.000,500.000,500.000,0.000,,,,,10.0,2."
                 "000,0,0,0,,,,0,0,0,0\n") != std::string::npos);
  const std::string html = aggregate_html(spec, cells);
  CHECK(html.find("<script") == std::string::npos);  // self-contained: nothing fetched
  CHECK(html.find("href=") == std::string::npos);
  CHECK(html.find("src=") == std::string::npos);
  CHECK(html.find("class=\"fig16\"") != std::string::npos);
}

TEST(CampaignMerge, MissingTwiceAndForeignRunsAreErrorsNamingTheRun) {
  const std::string dir = make_campaign("merge_errors");
  const CampaignSpec spec = small_spec();
  fs::remove(dir + "/runs/scenB/pso/002/summary.json");                                // g = (1*3+2)*2+0 = 10
  write(dir + "/shards/shard-1-of-1.json", "{\"shard\":1,\"count\":1,\"runs\":[3]}");  // g 3 = scenA/de/001 twice
  write(dir + "/runs/scenA/pso/001/summary.json",
        summary(12345, {"met", 500.0, 1e9, 1e9, 0, 2, 1, 10, ""}, 500.0));  // g 2: foreign seed
  fs::create_directories(dir + "/runs/scenA/pso/003");                      // beyond --runs 3
  fs::create_directories(dir + "/runs/scenA/de/000.tmp.host.99");           // an interrupted run: ignored
  std::vector<RunRecord> recs;
  std::vector<std::string> errors;
  CHECK_FALSE(collect_runs(dir, spec, recs, errors));
  LONGS_EQUAL(4, errors.size());
  CHECK(any_error_contains(errors, "scenB/pso/002 (global index 10): missing"));
  CHECK(any_error_contains(errors, "scenA/de/001 (global index 3): written twice, by shard-1-of-1 and shard-2-of-2"));
  CHECK(any_error_contains(errors, "scenA/pso/001 (global index 2): seed 12345"));
  CHECK(any_error_contains(errors, "runs/scenA/pso/003: not a run index"));
}

TEST(CampaignMerge, AnUnrecordedRunIsNotTrusted) {
  const std::string dir = make_campaign("merge_unrecorded");
  write(dir + "/shards/shard-2-of-2.json", "{\"shard\":2,\"count\":2,\"runs\":[]}");  // shard 2 never finished
  std::vector<RunRecord> recs;
  std::vector<std::string> errors;
  CHECK_FALSE(collect_runs(dir, small_spec(), recs, errors));
  LONGS_EQUAL(6, errors.size());
  CHECK(
      any_error_contains(errors, "scenA/de/000 (global index 1): summary.json is there but no shard recorded the run"));
}

TEST(CampaignMerge, MedianAndStd) {
  DOUBLES_EQUAL(0.0, median({}), 0);
  DOUBLES_EQUAL(3.0, median({5, 1, 3}), 0);
  DOUBLES_EQUAL(2.5, median({4, 1, 3, 2}), 0);
  DOUBLES_EQUAL(0.0, sample_std({7}), 0);
  DOUBLES_EQUAL(std::sqrt(32.0 / 7.0), sample_std({2, 4, 4, 4, 5, 5, 7, 9}), 1e-12);
}

TEST(CampaignMerge, AtomicWriteLeavesNoTemporaryFile) {
  const std::string dir = std::string(RDV_TEST_TMP_DIR) + "/atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string e;
  CHECK(write_file_atomic(dir + "/a.txt", "one\n", e));
  CHECK(write_file_atomic(dir + "/a.txt", "two\n", e));
  std::string text;
  CHECK(read_text(dir + "/a.txt", text));
  STRCMP_EQUAL("two\n", text.c_str());
  int files = 0;
  for (const auto& x : fs::directory_iterator(dir)) {
    (void)x;
    ++files;
  }
  LONGS_EQUAL(1, files);
  CHECK_FALSE(write_file_atomic(dir + "/no/such/dir/b.txt", "x", e));
}
