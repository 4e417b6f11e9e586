// Part of bench_perception: the per-frame perception on two frames, ours against PCL.
//   frame:0  the simulated Kinect v2 frame (512×424) of a person beside the arm's hand
//            (tests/support/kinect_person_scene.hpp; a second Kinect for the two-camera case);
//   frame:1  the real Kinect frame of five people (640×480, tests/data/real_depth) with the
//            arm composed in beside the nearest person (tests/support/real_depth_scene.hpp).
// Every pipeline runs the same self-filter (primitive arm, 3 cm padding) on the frame first,
// single-threaded, and is timed per frame:
//   BM_Ours*         + the depth-space distances (occlusion rule: the space hidden behind a
//                    measured pixel counts as occupied; restricted: `shadows_from_any_depth`
//                    off, occluders nearer than d_p − ρ ignored);
//   BM_PclPipeline   + the filtered frame back-projected into a PCL cloud, a new search
//                    structure built on it (organized / kd-tree / octree) and one query per
//                    control point: the nearest cloud point within ρ (bench/pcl_peers.hpp).
// The distance stage alone, from the same self-filtered frame (filtered once, outside the
// timed loop): BM_OursDistanceStage (our distances) and BM_PclDistanceStage (cloud, new
// structure and queries).
// Arguments: points = number of control points (3: the paper's elbow, wrist and hand; 8, 16:
// spread along the arm), rho_cm = ρ [cm]. Counters: d<i>_m = distance of point i (−1: nothing
// within ρ; the first three points), found = points with an obstacle within ρ, dmin_m = the
// smallest distance.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "../tests/support/kinect_person_scene.hpp"
#include "../tests/support/real_depth_scene.hpp"
#include "setik/perception/obstacle_perception.hpp"
#ifdef SETIK_HAVE_PCL
#include "pcl_peers.hpp"
#endif

using namespace setik;
using namespace setik::test_support;

namespace {

// One camera's frame of either scene.
struct Frame {
  RobotModelPtr model;
  const CameraModel* camera;
  Eigen::Isometry3d X_BC;
  Eigen::VectorXd q;
  const DepthImage* depth;
};

const KinectPersonScene& kinectScene() {
  static const KinectPersonScene s(false);
  return s;
}

const RealDepthScene& realScene() {
  static const RealDepthScene s;
  return s;
}

// frame 0: the simulated frame (camera 0 or 1), frame 1: the real frame.
Frame frame(std::int64_t which, int camera = 0) {
  if (which == 0) {
    const KinectPersonScene& s = kinectScene();
    return {s.model, &s.camera, camera == 0 ? s.X_BC : s.X_BC2, s.q, camera == 0 ? &s.depth : &s.depth2};
  }
  const RealDepthScene& s = realScene();
  return {s.model, &s.camera, s.X_BC, s.q, &s.depth};
}

ObstaclePerceptionOptions options(double rho_m, bool any_depth = true) {
  ObstaclePerceptionOptions o;
  o.filter.padding_m = 0.03;
  o.distance.rho_m = rho_m;
  o.distance.shadows_from_any_depth = any_depth;
  return o;
}

// found / not found per point as counters (see the file's comment).
template <class Result>
void distanceCounters(benchmark::State& state, const std::vector<Result>& r) {
  int found = 0;
  double dmin = -1;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (i < 3) state.counters["d" + std::to_string(i + 1) + "_m"] = r[i].found ? r[i].distance_m : -1;
    if (!r[i].found) continue;
    ++found;
    dmin = dmin < 0 ? r[i].distance_m : std::min(dmin, r[i].distance_m);
  }
  state.counters["found"] = found;
  state.counters["dmin_m"] = dmin;
}

void runOurs(benchmark::State& state, std::int64_t which, int points, double rho_m, bool any_depth, int cameras) {
  std::vector<std::unique_ptr<ObstaclePerception>> cams;
  std::vector<Frame> frames;
  for (int c = 0; c < cameras; ++c) {
    frames.push_back(frame(which, c));
    const Frame& f = frames.back();
    cams.push_back(std::make_unique<ObstaclePerception>(f.model, *f.camera, f.X_BC,
                                                        benchControlPoints(f.model, points), options(rho_m, any_depth), c));
  }
  std::vector<PointDistance> fused(static_cast<std::size_t>(points));
  const auto perFrame = [&] {
    for (int c = 0; c < cameras; ++c) {
      const auto r = cams[static_cast<std::size_t>(c)]->process(frames[static_cast<std::size_t>(c)].q,
                                                                *frames[static_cast<std::size_t>(c)].depth);
      if (c == 0) std::copy(r.begin(), r.end(), fused.begin());
      else fuseMinimum(r, fused);
    }
  };
  for (auto _ : state) {
    perFrame();
    benchmark::DoNotOptimize(fused.data());
  }
  distanceCounters(state, fused);
}

// frame, points, rho_cm
void BM_OursPerFrame(benchmark::State& state) {
  runOurs(state, state.range(0), static_cast<int>(state.range(1)), state.range(2) / 100.0, true, 1);
}
BENCHMARK(BM_OursPerFrame)
    ->ArgNames({"frame", "points", "rho_cm"})
    ->ArgsProduct({{0, 1}, {3, 8, 16}, {30, 50, 80}})
    ->Unit(benchmark::kMicrosecond);

// The self-filtered frame of `f` (filtered once).
DepthImage filteredFrame(const Frame& f, double rho_m) {
  SelfFilter filter(f.model, *f.camera, f.X_BC, options(rho_m).filter);
  DepthImage filtered(f.camera->width(), f.camera->height());
  filter.filter(f.q, *f.depth, filtered);
  return filtered;
}

// Distances only, from the self-filtered frame: frame, points, rho_cm.
void BM_OursDistanceStage(benchmark::State& state) {
  const Frame f = frame(state.range(0));
  const int points = static_cast<int>(state.range(1));
  const double rho_m = state.range(2) / 100.0;
  const std::vector<ControlPoint> cps = benchControlPoints(f.model, points);
  const DepthImage filtered = filteredFrame(f, rho_m);
  const ObstaclePerceptionOptions o = options(rho_m);
  const DepthDistanceEvaluator eval(*f.camera, o.distance, o.outliers);
  Kinematics kin(f.model);
  kin.update(f.q);
  std::vector<PointDistance> out(cps.size());
  DepthTiles tiles(f.camera->width(), f.camera->height());
  for (auto _ : state) {
    eval.evaluate(filtered, f.X_BC, kin, cps, out, 0, &tiles);
    benchmark::DoNotOptimize(out.data());
  }
  distanceCounters(state, out);
}
void stageArgs(benchmark::internal::Benchmark* b) {
  for (int frame : {0, 1}) {
    for (int points : {3, 8, 16}) b->Args({frame, points, 50});
    for (int rho : {30, 80}) b->Args({frame, 3, rho});
    b->Args({frame, 16, 80});
  }
}
BENCHMARK(BM_OursDistanceStage)->ArgNames({"frame", "points", "rho_cm"})->Apply(stageArgs)->Unit(benchmark::kMicrosecond);

// Occluders nearer than d_p − ρ ignored (the literal region of surveillance).
void BM_OursRestrictedPerFrame(benchmark::State& state) {
  runOurs(state, state.range(0), static_cast<int>(state.range(1)), state.range(2) / 100.0, false, 1);
}
BENCHMARK(BM_OursRestrictedPerFrame)
    ->ArgNames({"frame", "points", "rho_cm"})
    ->ArgsProduct({{0, 1}, {3}, {50}})
    ->Unit(benchmark::kMicrosecond);

// The simulated scene seen by both Kinects: two filters, two evaluations, fuseMinimum.
void BM_OursTwoCameras(benchmark::State& state) {
  runOurs(state, 0, static_cast<int>(state.range(0)), state.range(1) / 100.0, true, 2);
}
BENCHMARK(BM_OursTwoCameras)
    ->ArgNames({"points", "rho_cm"})
    ->ArgsProduct({{3, 8, 16}, {30, 50, 80}})
    ->Unit(benchmark::kMicrosecond);

#ifdef SETIK_HAVE_PCL
using bench::PclNearest;
using bench::PclNearestPoint;
using bench::PclQuery;
using bench::PclSearch;

// A new PCL cloud and structure from `filtered`, then one query per control point.
void pclQueries(PclNearestPoint& pcl, const DepthImage& filtered, const Kinematics& kin, const Eigen::Isometry3d& X_CB,
                const std::vector<ControlPoint>& cps, std::vector<PclNearest>& out) {
  pcl.setFrame(filtered);
  for (std::size_t i = 0; i < cps.size(); ++i)
    out[i] = pcl.query(X_CB * (kin.X_B_link(cps[i].link_index) * cps[i].p_link));
}

// Self-filter, then cloud + new PCL structure + one query per control point, per frame.
void BM_PclPipeline(benchmark::State& state) {
  const Frame f = frame(state.range(0));
  const auto search = static_cast<PclSearch>(state.range(1));
  const auto query = static_cast<PclQuery>(state.range(2));
  const int points = static_cast<int>(state.range(3));
  const double rho_m = state.range(4) / 100.0;
  const std::vector<ControlPoint> cps = benchControlPoints(f.model, points);
  SelfFilter filter(f.model, *f.camera, f.X_BC, options(rho_m).filter);
  Kinematics kin(f.model);
  DepthImage filtered(f.camera->width(), f.camera->height());
  PclNearestPoint pcl(*f.camera, search, query, rho_m);
  const Eigen::Isometry3d X_CB = f.X_BC.inverse();
  std::vector<PclNearest> out(cps.size());
  for (auto _ : state) {
    kin.update(f.q);
    filter.filter(kin, *f.depth, filtered);
    pclQueries(pcl, filtered, kin, X_CB, cps, out);
    benchmark::DoNotOptimize(out.data());
  }
  distanceCounters(state, out);
  state.counters["cloud_points"] = static_cast<double>(pcl.cloudSize());
  state.SetLabel(std::string(toString(search)) + "/" + toString(query));
}
// Every structure × query at the paper's 3 points and ρ = 0.5 m; then the scaling in points
// and ρ for each structure with its query (kd-tree and octree: nearestKSearch(k = 1);
// organized: radiusSearch(ρ)).
// The organized search needs a pinhole camera (it fits a projection matrix to the cloud): the
// real frame only, not the simulated Kinect v2 with its lens distortion.
void pclArgs(benchmark::internal::Benchmark* b) {
  for (int frame : {0, 1}) {
    const int first = frame == 0 ? 1 : 0;
    for (int s = first; s < 3; ++s)
      for (int q = 0; q < 2; ++q) b->Args({frame, s, q, 3, 50});
    for (int s = first; s < 3; ++s) {
      const int q = s == static_cast<int>(PclSearch::Organized) ? 1 : 0;
      for (int points : {8, 16}) b->Args({frame, s, q, points, 50});
      for (int rho : {30, 80}) b->Args({frame, s, q, 3, rho});
      b->Args({frame, s, q, 16, 80});
    }
  }
}
BENCHMARK(BM_PclPipeline)
    ->ArgNames({"frame", "search", "query", "points", "rho_cm"})
    ->Apply(pclArgs)
    ->Unit(benchmark::kMicrosecond);

// Cloud + new structure + queries from the self-filtered frame: frame, search, points, rho_cm
// (each structure with the query of the scaling rows above).
void BM_PclDistanceStage(benchmark::State& state) {
  const Frame f = frame(state.range(0));
  const auto search = static_cast<PclSearch>(state.range(1));
  const auto query = search == PclSearch::Organized ? PclQuery::Radius : PclQuery::Nearest;
  const int points = static_cast<int>(state.range(2));
  const double rho_m = state.range(3) / 100.0;
  const std::vector<ControlPoint> cps = benchControlPoints(f.model, points);
  const DepthImage filtered = filteredFrame(f, rho_m);
  Kinematics kin(f.model);
  kin.update(f.q);
  PclNearestPoint pcl(*f.camera, search, query, rho_m);
  const Eigen::Isometry3d X_CB = f.X_BC.inverse();
  std::vector<PclNearest> out(cps.size());
  for (auto _ : state) {
    pclQueries(pcl, filtered, kin, X_CB, cps, out);
    benchmark::DoNotOptimize(out.data());
  }
  distanceCounters(state, out);
  state.SetLabel(std::string(toString(search)) + "/" + toString(query));
}
void pclStageArgs(benchmark::internal::Benchmark* b) {
  for (int frame : {0, 1})
    for (int s = frame == 0 ? 1 : 0; s < 3; ++s) {
      for (int points : {3, 8, 16}) b->Args({frame, s, points, 50});
      for (int rho : {30, 80}) b->Args({frame, s, 3, rho});
      b->Args({frame, s, 16, 80});
    }
}
BENCHMARK(BM_PclDistanceStage)
    ->ArgNames({"frame", "search", "points", "rho_cm"})
    ->Apply(pclStageArgs)
    ->Unit(benchmark::kMicrosecond);
#endif

}  // namespace
