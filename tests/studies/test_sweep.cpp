// Randomized closed-loop sweeps. The verdicts come from SimulationRun's truth
// geometry (joint limits, walls, distances of the control points to the simulated solids),
// not from what the controller perceived.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/studies/sweep.hpp"
#include "setik/studies/sweep_merge.hpp"
#include "support/bad_input.hpp"
#include "support/sweep_runs.hpp"

namespace setik::sim {
namespace {

using test_support::caseStudy;

// Run by the ThreadSanitizer pass of CI: a small sweep on 1 and on 2 threads.
TEST(SweepThreads, ResultsDoNotDependOnTheThreadCount) {
  const Scenario base = caseStudy(1);
  SweepOptions o;
  o.runs = 4;
  o.seed = 7;
  o.duration_s = 2.0;
  const auto [one, two] = test_support::sweepOnOneAndTwoThreads(base, o);
  ASSERT_EQ(one.per_run.size(), two.per_run.size());
  for (std::size_t i = 0; i < one.per_run.size(); ++i) {
    const SweepRun &a = one.per_run[i], &b = two.per_run[i];
    EXPECT_TRUE(a.error.empty()) << a.error;
    EXPECT_EQ(a.seed, b.seed);
    EXPECT_EQ(a.speed_mps, b.speed_mps);
    EXPECT_EQ(a.min_true_distance_m, b.min_true_distance_m);
    EXPECT_TRUE(a.min_distance_m == b.min_distance_m || (std::isinf(a.min_distance_m) && std::isinf(b.min_distance_m)));
    EXPECT_EQ(a.judge.violations, b.judge.violations);
    EXPECT_EQ(a.judge.min_separation_m, b.judge.min_separation_m);
  }
  // different indices are different variants
  EXPECT_NE(one.per_run[0].speed_mps, one.per_run[1].speed_mps);
}

TEST(SweepVariants, SpeedIsThePeakScriptedSpeedAndWithinBounds) {
  const Scenario base = caseStudy(1);
  SweepOptions o;
  o.min_speed_mps = 0.2;
  o.max_speed_mps = 0.5;
  for (int i = 0; i < 5; ++i) {
    double v = 0;
    const Scenario sc = makeVariant(base, o, i, &v);
    EXPECT_GE(v, 0.2);
    EXPECT_LE(v, 0.5);
    // independent measurement of the warped script: sampled poses
    double peak = 0;
    for (const auto& p : sc.people) peak = std::max(peak, peakScriptSpeed(p, sc.duration_s));
    EXPECT_NEAR(peak, v, 0.03 * v) << "variant " << i;
  }
}

// 200 variants per case study with SETIK_LONG_SWEEPS (the CMake option CI turns on), 40 in a
// plain `make test`.
#ifdef SETIK_LONG_SWEEPS
constexpr int kCaseStudySweepRuns = 200;
#else
constexpr int kCaseStudySweepRuns = 40;
#endif

void sweepCaseStudy(int n, double duration_s, const char* label) {
  const Scenario base = caseStudy(n);
  SweepOptions o;
  o.runs = kCaseStudySweepRuns;
  o.seed = 2026;
  o.min_speed_mps = 0.1;
  o.max_speed_mps = 0.5;
  o.duration_s = duration_s;
  o.threads = 2;
  const SweepResult r = runSweep(base, o);
  int close = 0;
  double max_speed = 0;
  for (const auto& run : r.per_run) {
    EXPECT_TRUE(run.error.empty()) << run.error;
    EXPECT_LE(run.speed_mps, 0.5);
    max_speed = std::max(max_speed, run.speed_mps);
    const double activation = 0.40;  // the obstacle tasks' activation distance (0.35 + 0.05)
    if (run.min_distance_m < activation) ++close;
  }
  EXPECT_EQ(r.runs, kCaseStudySweepRuns);
  EXPECT_EQ(r.violations, 0);
  EXPECT_EQ(r.non_finite, 0);
  EXPECT_GT(r.judge.min_separation_m, r.judge.violation_distance_m);
  // not trivial: in most variants the person comes into the obstacle tasks' zone
  EXPECT_GT(close, kCaseStudySweepRuns / 2) << "only " << close << " runs came within the activation distance";
  std::printf("[sweep] %s: %d runs, speeds up to %.3f m/s, %d violating runs, %d with protective breaches, %d "
              "non-finite, min perceived %.3f m, min true %.3f m, min arm-person separation %.3f m, %.1f s below "
              "protective (%ld person-caused steps), %d runs in the zone, %.1f s wall\n",
              label, r.runs, max_speed, r.violations, r.breached, r.non_finite, r.min_distance_m, r.min_true_distance_m,
              r.judge.min_separation_m, r.judge.time_below_protective_s, r.judge.person_caused, close, r.wall_time_s);
  ::testing::Test::RecordProperty("min_separation_m", std::to_string(r.judge.min_separation_m));
}

TEST(SweepCaseStudies, CaseStudy1NoViolationAtWalkingSpeeds) { sweepCaseStudy(1, 12.0, "case study 1"); }
TEST(SweepCaseStudies, CaseStudy2NoViolationAtWalkingSpeeds) { sweepCaseStudy(2, 15.0, "case study 2"); }

// The check can fail: an arm without its obstacle level, driven to where a person holds out a
// hand, violates in every variant.
TEST(SweepCaseStudies, AnArmDrivenIntoAPersonViolates) {
  const Scenario base = loadScenario(std::string(SETIK_TEST_DATA_DIR) + "/drive_into_hand.yaml");
  SweepOptions o;
  o.runs = 4;
  o.seed = 3;
  o.min_speed_mps = 0.2;
  o.max_speed_mps = 0.4;
  o.target_jitter_m = 0.0;
  const SweepResult r = runSweep(base, o);
  EXPECT_EQ(r.violations, 4);
  EXPECT_GT(r.judge.violations, 0);
  EXPECT_LT(r.judge.min_separation_m, 0.05);
}

// Shards: consecutive blocks covering every index once, sizes within one (brute force).
TEST(SweepShards, RangesPartitionTheIndices) {
  for (int runs = 1; runs <= 40; ++runs)
    for (int count = 1; count <= runs; ++count) {
      int next = 0, smallest = runs, largest = 0;
      for (int i = 0; i < count; ++i) {
        const IndexRange r = shardRange(runs, i, count);
        ASSERT_EQ(r.first, next) << runs << " runs, shard " << i << "/" << count;
        smallest = std::min(smallest, r.end - r.first);
        largest = std::max(largest, r.end - r.first);
        next = r.end;
      }
      ASSERT_EQ(next, runs);
      ASSERT_LE(largest - smallest, 1);
      ASSERT_GE(smallest, 1);
    }
}

TEST(SweepShards, BadShardOptionsAreErrors) {
  SweepOptions o;
  o.runs = 4;
  o.shard_count = 5;
  EXPECT_THROW(o.validate(), Error);
  o.shard_count = 4;
  o.shard_index = 4;
  EXPECT_THROW(o.validate(), Error);
  o.shard_index = -1;
  EXPECT_THROW(o.validate(), Error);
  o.shard_index = 3;
  EXPECT_NO_THROW(o.validate());
}

std::string readText(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// The digest follows the scenario's content, not its comments or the file it came from.
TEST(SweepShards, ScenarioDigestFollowsTheContent) {
  const std::string dir = SETIK_TEST_DATA_DIR, path = dir + "/sweep_short.yaml";
  const std::string text = readText(path);
  const std::string digest = loadScenario(path).digest;
  EXPECT_EQ(digest.size(), 16u);
  EXPECT_EQ(loadScenarioFromString("# another comment\n" + text, "<copy>", dir).digest, digest);
  std::string edited = text;
  const std::size_t at = edited.find("tolerance_m: 0.005");
  ASSERT_NE(at, std::string::npos);
  edited.replace(at, 18, "tolerance_m: 0.006");
  EXPECT_NE(loadScenarioFromString(edited, "<edited>", dir).digest, digest);
  EXPECT_NE(loadScenario(dir + "/drive_into_hand.yaml").digest, digest);
}

// A result with the awkward values: infinite minima (written as null), an error, a 64-bit seed.
SweepResult syntheticSweep(int runs) {
  SweepResult res;
  res.scenario = "synthetic";
  res.scenario_digest = "0123456789abcdef";
  res.options.runs = runs;
  res.options.seed = 42;
  res.options.max_speed_mps = 0.7;
  for (int i = 0; i < runs; ++i) {
    SweepRun r;
    r.index = i;
    r.seed = std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(i);
    r.speed_mps = 0.1 + 0.6 / 3.0 * i;
    r.duration_s = 4.0;
    r.min_distance_m = i == 1 ? std::numeric_limits<double>::infinity() : 0.3 + 1e-17 * i + 1.0 / 7.0;
    r.min_true_distance_m = 0.25 + i / 3.0;
    r.judge.min_separation_m = i == 2 ? std::numeric_limits<double>::infinity() : 0.2 / (i + 1);
    r.judge.min_object_separation_m = 0.1 * std::sqrt(2.0 + i);
    r.judge.violations = i == 3 ? 5 : 0;
    r.judge.time_below_protective_s = 0.01 * i;
    r.stops = i % 2;
    r.wall_time_s = 0.5 + i;
    if (i == 4) r.error = "runaway \"quoted\" error";
    res.per_run.push_back(r);
  }
  res.summarize();
  return res;
}

TEST(SweepShards, JsonReadsBackWhatWasWritten) {
  const SweepResult res = syntheticSweep(6);
  EXPECT_EQ(res.violations, 2);  // run 3 (judge) and run 4 (error)
  const std::string text = res.toJson();
  const SweepResult back = sweepResultFromJson(text, "synthetic.json");
  EXPECT_EQ(back.toJson(), text);
  ASSERT_EQ(back.per_run.size(), 6u);
  EXPECT_EQ(back.per_run[0].min_distance_m, res.per_run[0].min_distance_m);  // the same double
  EXPECT_TRUE(std::isinf(back.per_run[1].min_distance_m));
  EXPECT_EQ(back.per_run[5].seed, res.per_run[5].seed);
  EXPECT_EQ(back.per_run[4].error, res.per_run[4].error);
}

TEST(SweepShards, MalformedJsonNamesTheKey) {
  std::string text = syntheticSweep(2).toJson();
  const std::size_t at = text.find("\"stops\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 7, "\"stopz\"");
  EXPECT_EQ(test_support::errorOf([&] { (void)sweepResultFromJson(text, "bad.json"); }),
            "bad.json: per_run[0].stops: missing");
  EXPECT_THROW((void)sweepResultFromJson("[1, 2]", "x.json"), Error);
  EXPECT_THROW((void)sweepResultFromJson("{", "x.json"), Error);
}

// Merging parts split from a result gives the result back; overlap and gaps are errors.
TEST(SweepShards, MergeOfTheBlocksIsTheWhole) {
  const SweepResult whole = syntheticSweep(7);
  auto part = [&](int first, int end, int index, int count) {
    SweepResult p = whole;
    p.options.shard_index = index;
    p.options.shard_count = count;
    p.per_run.assign(whole.per_run.begin() + first, whole.per_run.begin() + end);
    p.summarize();
    return p;
  };
  const SweepResult merged = mergeSweeps({part(4, 7, 2, 3), part(0, 2, 0, 3), part(2, 4, 1, 3)}, {"c", "a", "b"});
  SweepResult expected = whole;
  expected.wall_time_s = 3 * whole.wall_time_s;
  expected.merged_from = merged.merged_from;
  EXPECT_EQ(merged.toJson(), expected.toJson());
  ASSERT_EQ(merged.merged_from.size(), 3u);
  EXPECT_EQ(merged.merged_from[0].source, "c");
  EXPECT_EQ(merged.merged_from[0].runs, 3);
  EXPECT_THROW((void)mergeSweeps({part(0, 4, 0, 2), part(3, 7, 1, 2)}, {"a", "b"}), Error);  // run 3 twice
  EXPECT_THROW((void)mergeSweeps({part(0, 2, 0, 3), part(4, 7, 2, 3)}, {"a", "c"}), Error);  // 2..3 missing
  SweepResult other = part(4, 7, 2, 3);
  other.options.path_shift_m = 0.06;
  EXPECT_THROW((void)mergeSweeps({part(0, 4, 0, 2), other}, {"a", "b"}), Error);
  other = part(4, 7, 2, 3);
  other.options.threads = 7;  // who ran it does not matter
  EXPECT_NO_THROW((void)mergeSweeps({part(0, 4, 0, 2), other}, {"a", "b"}));
  other.scenario_digest = "fedcba9876543210";
  EXPECT_THROW((void)mergeSweeps({part(0, 4, 0, 2), other}, {"a", "b"}), Error);
}

}  // namespace
}  // namespace setik::sim
