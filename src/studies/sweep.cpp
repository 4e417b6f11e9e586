#include "setik/studies/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>
#include <random>
#include <thread>

#include "setik/error.hpp"
#include "setik/numeric.hpp"
#include "setik/sim/simulation_run.hpp"
#include "script_transform.hpp"

namespace setik::sim {


void SweepOptions::validate() const {
  auto fail = [](const std::string& f, const std::string& r) { throw Error("sweep", f, r); };
  if (runs < 1 || runs > 100000) fail("--runs", "must be within [1, 100000]");
  if (!(min_speed_mps > 0 && max_speed_mps >= min_speed_mps && max_speed_mps < 20))
    fail("--max-speed", "need 0 < min speed <= max speed < 20 m/s");
  if (!(duration_s >= 0 && duration_s < 36000)) fail("--duration", "must be within [0, 36000) s (0 = automatic)");
  if (threads < 1 || threads > 64) fail("--threads", "must be within [1, 64]");
  if (!(lead_min_s >= 0 && lead_max_s >= lead_min_s)) fail("lead", "need 0 <= lead_min <= lead_max");
  if (!(noise_scale_min >= 0 && noise_scale_max >= noise_scale_min)) fail("noise", "need 0 <= min <= max");
  if (shard_count < 1 || shard_count > runs)
    fail("--shard", "the shard count must be within [1, runs = " + std::to_string(runs) + "], got " +
                        std::to_string(shard_count));
  if (cell.enabled) cell.validate();
  if (cell.enabled && every_motion_at_speed)
    fail("--every-motion-at-speed", "not with --cell (the cell re-times each person's script to its own body speed, "
                                    "the script's speed ratios kept)");
  if (shard_index < 0 || shard_index >= shard_count)
    fail("--shard", "the shard index must be within [0, " + std::to_string(shard_count - 1) + "], got " +
                        std::to_string(shard_index));
}

IndexRange shardRange(int runs, int index, int count) {
  const auto at = [&](int k) { return static_cast<int>(static_cast<long long>(runs) * k / count); };
  return {at(index), at(index + 1)};
}

double peakScriptSpeed(const Person& person, double t_end_s) {
  const double dt = 0.01;
  PersonPose prev = person.poseAt(0.0);
  double peak = 0.0;
  for (double t = dt; t <= t_end_s + 1e-9; t += dt) {
    const PersonPose p = person.poseAt(t);
    peak = std::max({peak, (p.position_B - prev.position_B).norm() / dt,
                     (p.p_left_hand_B - prev.p_left_hand_B).norm() / dt,
                     (p.p_right_hand_B - prev.p_right_hand_B).norm() / dt});
    prev = p;
  }
  return peak;
}

Scenario makeVariant(const Scenario& base, const SweepOptions& o, int index, double* speed_out, CellDraw* cell_out) {
  if (o.cell.enabled) {
    CellDraw draw;
    Scenario sc = makeCellVariant(base, o, index, &draw);
    if (speed_out) *speed_out = draw.approachSpeedMps();
    if (cell_out) *cell_out = std::move(draw);
    return sc;
  }
  if (base.people.empty()) throw Error(base.source, "people", "a sweep varies the people: the scenario has none");
  std::mt19937_64 rng(splitmix64(splitmix64(o.seed) ^ static_cast<std::uint64_t>(index)));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };

  Scenario sc = base;
  sc.seed = splitmix64(o.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 1);
  const double speed = uniform(o.min_speed_mps, o.max_speed_mps);
  const double lead = uniform(o.lead_min_s, o.lead_max_s);
  const double theta = uniform(-o.path_rotation_deg, o.path_rotation_deg) * std::numbers::pi / 180.0;
  const Eigen::Vector2d shift = Eigen::Vector2d(uniform(-1, 1), uniform(-1, 1)) * o.path_shift_m;
  const double noise_scale = uniform(o.noise_scale_min, o.noise_scale_max);
  if (speed_out) *speed_out = speed;

  // Time warp, piecewise linear over the segments between consecutive key times (all tracks
  // of all people): a segment in which someone moves is rescaled so that its peak body-part
  // speed becomes `speed`; an idle segment keeps at most max_idle_s (the one before the first
  // motion becomes the lead-in).
  std::vector<double> keys{0.0};
  for (const auto& p : base.people) detail::addKeyTimes(p.script(), keys);
  std::vector<double> v_segs;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double a = keys[i], b = keys[i + 1], dur = b - a;
    double v_seg = 0.0;
    for (const auto& p : base.people) {
      constexpr int kSub = 40;
      PersonPose prev = p.poseAt(a);
      for (int j = 1; j <= kSub; ++j) {
        const double t = a + dur * j / kSub;
        const PersonPose q = p.poseAt(t);
        const double h = dur / kSub;
        v_seg = std::max({v_seg, (q.position_B - prev.position_B).norm() / h,
                          (q.p_left_hand_B - prev.p_left_hand_B).norm() / h,
                          (q.p_right_hand_B - prev.p_right_hand_B).norm() / h});
        prev = q;
      }
    }
    v_segs.push_back(v_seg);
  }
  const double v_base = v_segs.empty() ? 0.0 : *std::max_element(v_segs.begin(), v_segs.end());
  std::vector<double> mapped{0.0};
  bool moved = false;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double dur = keys[i + 1] - keys[i], v_seg = v_segs[i];
    double dur_new;
    if (v_seg > 1e-6) {  // uniform: the script's own speed ratios kept, its peak at `speed`
      dur_new = dur * (o.every_motion_at_speed ? v_seg : v_base) / speed;
      moved = true;
    } else {
      dur_new = moved ? std::min(dur, o.max_idle_s) : lead;
    }
    mapped.push_back(mapped.back() + dur_new);
  }
  if (!moved) throw Error(base.source, "people", "nobody moves: nothing to sweep");
  const std::function<double(double)> warp = detail::piecewiseLinearWarp(keys, mapped);
  const double t_end = keys.back();
  sc.people.clear();
  for (const auto& p : base.people)
    sc.people.emplace_back(p.name(), p.dimensions(), p.groundZ(), detail::transformedScript(p.script(), warp, theta, shift),
                           p.reflectivity());
  // Goals.
  auto jitter = [&](Eigen::Vector3d& v) {
    for (int a = 0; a < 3; ++a) v[a] += uniform(-o.target_jitter_m, o.target_jitter_m);
  };
  for (auto& wp : sc.goal.waypoints_B) jitter(wp);
  jitter(sc.goal.p_B_fixed);
  for (auto& cam : sc.cameras) cam.noise.sigma_at_1m_m *= noise_scale;
  sc.duration_s = o.duration_s > 0 ? o.duration_s : std::min(base.duration_s, warp(t_end) + 2.0);
  return sc;
}

SweepResult runSweep(const Scenario& base, const SweepOptions& o,
                     const std::function<void(int, int)>& progress) {
  o.validate();
  (void)makeVariant(base, o, 0);  // a base that cannot be varied is bad input, not N failed runs
  SweepResult res;
  res.scenario = base.name;
  res.scenario_digest = base.digest;
  res.options = o;
  const IndexRange range = shardRange(o.runs, o.shard_index, o.shard_count);
  const int n = range.end - range.first;
  res.per_run.resize(static_cast<std::size_t>(n));
  const auto wall0 = std::chrono::steady_clock::now();
  std::atomic<int> next{0}, done{0};
  std::mutex mu;
  auto worker = [&]() {
    for (int k = next++; k < n; k = next++) {
      const int i = range.first + k;
      SweepRun& r = res.per_run[static_cast<std::size_t>(k)];
      r.index = i;
      const auto t0 = std::chrono::steady_clock::now();
      try {
        const Scenario sc = makeVariant(base, o, i, &r.speed_mps, &r.cell);
        r.seed = sc.seed;
        r.duration_s = sc.duration_s;
        RunOptions ro;
        ro.record_log = false;
        ro.record_closest_frame = false;
        ro.render_threads = 1;
        SimulationRun run(sc, ro);
        const RunSummary& s = run.run();
        r.min_distance_m = kInf;
        r.min_true_distance_m = kInf;
        for (const auto& c : s.control_points) {
          r.min_distance_m = std::min(r.min_distance_m, c.min_distance_m);
          r.min_true_distance_m = std::min(r.min_true_distance_m, c.min_true_distance_m);
        }
        r.judge = s.judge;
        r.non_finite_commands = s.non_finite_commands;
        r.stops = s.safety.stops;
        r.time_stopped_s = s.safety.time_stopped_s;
        r.stop_reason_steps = s.safety.reason_steps;
        r.waypoints_started = static_cast<int>(s.waypoints.size());
        for (const auto& v : s.waypoints) r.waypoints_reached += v.reached_at_s ? 1 : 0;
      } catch (const std::exception& e) {
        r.error = e.what();
      }
      r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const int d = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(mu);
        progress(d, n);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::min(o.threads, n); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  res.summarize();
  return res;
}

void SweepResult::summarize() {
  runs = static_cast<int>(per_run.size());
  violations = breached = non_finite = 0;
  judge = JudgeSummary{};
  min_distance_m = min_true_distance_m = kInf;
  first_violation_speed_mps = kNaN;
  JudgeSummary& sum = judge;
  sum.min_separation_m = sum.min_object_separation_m = kInf;
  for (const auto& r : per_run) {
    if (r.violated()) {
      ++violations;
      if (!(r.speed_mps >= first_violation_speed_mps)) first_violation_speed_mps = r.speed_mps;
    }
    if (r.judge.protective_breaches > 0) ++breached;
    if (r.non_finite_commands > 0) ++non_finite;
    min_distance_m = std::min(min_distance_m, r.min_distance_m);
    min_true_distance_m = std::min(min_true_distance_m, r.min_true_distance_m);
    if (!r.error.empty()) continue;
    sum.protective_distance_m = r.judge.protective_distance_m;
    sum.violation_distance_m = r.judge.violation_distance_m;
    sum.moving_speed_mps = r.judge.moving_speed_mps;
    sum.min_separation_m = std::min(sum.min_separation_m, r.judge.min_separation_m);
    sum.min_object_separation_m = std::min(sum.min_object_separation_m, r.judge.min_object_separation_m);
    sum.violations += r.judge.violations;
    sum.protective_breaches += r.judge.protective_breaches;
    sum.person_caused += r.judge.person_caused;
    sum.time_below_protective_s += r.judge.time_below_protective_s;
    sum.max_approach_speed_mps = std::max(sum.max_approach_speed_mps, r.judge.max_approach_speed_mps);
    sum.joint_limit_steps += r.judge.joint_limit_steps;
    sum.wall_crossing_steps += r.judge.wall_crossing_steps;
  }
  cell = CellTotals{};
  if (!options.cell.enabled) return;
  std::vector<double> below, separation, stopped, body;
  for (const auto& r : per_run) {
    if (!r.error.empty()) continue;
    ++cell.runs;
    if (r.cell.cameras.size() > 1) ++cell.two_camera_runs;
    if (r.cell.people.size() > 1) ++cell.two_people_runs;
    for (const auto& c : r.cell.cameras) cell.camera_redraws += c.redraws;
    below.push_back(r.judge.time_below_protective_s);
    if (std::isfinite(r.judge.min_separation_m)) separation.push_back(r.judge.min_separation_m);
    stopped.push_back(r.time_stopped_s);
    body.push_back(r.speed_mps);
    cell.waypoints_reached += r.waypoints_reached;
    cell.waypoints_started += r.waypoints_started;
    if (r.waypoints_reached == r.waypoints_started) ++cell.runs_all_waypoints;
  }
  cell.time_below_protective_s = Percentiles::of(std::move(below));
  cell.min_separation_m = Percentiles::of(std::move(separation));
  cell.time_stopped_s = Percentiles::of(std::move(stopped));
  cell.peak_body_speed_mps = Percentiles::of(std::move(body));
}

Percentiles Percentiles::of(std::vector<double> x) {
  Percentiles p;
  if (x.empty()) return p;
  std::sort(x.begin(), x.end());
  const auto rank = [&](std::size_t q) {  // nearest rank: the ceil(q/100 * n)-th smallest (integers)
    const std::size_t k = (q * x.size() + 99) / 100;
    return x[std::min(x.size(), std::max<std::size_t>(k, 1)) - 1];
  };
  p.min = x.front();
  p.p1 = rank(1);
  p.p10 = rank(10);
  p.p50 = rank(50);
  p.p90 = rank(90);
  p.p99 = rank(99);
  p.max = x.back();
  return p;
}

bool SweepRun::violated() const {
  return !error.empty() || judge.violations > 0 || judge.joint_limit_steps > 0 || judge.wall_crossing_steps > 0;
}

}  // namespace setik::sim
