// Perception per frame on a 512×424 Kinect v2 frame: self-filter + depth-space distances of the
// paper's three control points, with a person-sized obstacle near the arm, single-threaded.
// The arm is either the project's primitive model (robots/j2s7s300.urdf, argument robot:0) or
// Kinova's official description with its COLLADA meshes, about 130 000 triangles with the
// fingers (robots/kinova_description, robot:1): the filter then ray-casts the padded meshes.
// Baseline: the same self-filter followed by the brute-force point cloud (every valid pixel
// back-projected, then every point tested against every control point with the same
// occlusion rule and region), as a PCL-style implementation would do.
// perception_peers.cpp (same executable): both frames (this one and a real one), more control
// points and ρ, two cameras, and PCL's search structures (with SETIK_BENCH_PCL).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <memory>

#include "../tests/support/kinect_person_scene.hpp"
#include "setik/control_point.hpp"
#include "setik/perception/distance_overlay.hpp"
#include "setik/perception/obstacle_perception.hpp"
#include "setik/perception/occlusion_map.hpp"

#include <cstdlib>

using namespace setik;
using namespace setik::test_support;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

using Scene = KinectPersonScene;

// SETIK_BENCH_OVERLAY=out.png: picture of the benchmark frame (filtered, with the points).
void writeOverlay(const Scene& s) {
  if (const char* path = std::getenv("SETIK_BENCH_OVERLAY")) {
    ObstaclePerception p(s.model, s.camera, s.X_BC, s.points);
    const auto res = p.process(s.q, s.depth);
    std::vector<std::string> names;
    for (const auto& cp : s.points) names.push_back(cp.name);
    writeDistanceOverlay(path, s.camera, p.filtered(), names, res);
  }
}

const Scene& scene(std::int64_t meshes = 0) {
  static const Scene primitives = [] {
    Scene s(false);
    writeOverlay(s);
    return s;
  }();
  static const Scene kinova(true);
  return meshes ? kinova : primitives;
}

// The cell's floor and wall behind the arm, in the camera frame (X_CB: the base in the camera).
struct CellPlanes {
  Plane floor, wall;
  explicit CellPlanes(const Isometry3d& X_CB)
      : floor(Plane::fromPointNormal({0, 0, -0.01}, {0, 0, 1}).transformed(X_CB)),
        wall(Plane::fromPointNormal({-1.5, 0, 0}, {1, 0, 0}).transformed(X_CB)) {}
};

// The scene without the person, rendered by r: the arm's visual geometry, the floor (label
// floor_id) and the wall (floor_id + 1).
void renderEmptyCell(DepthRenderer& r, const Scene& s, int floor_id) {
  Kinematics kin(s.model);
  kin.update(s.q);
  const Isometry3d X_CB = s.X_BC.inverse();
  const CellPlanes cell(X_CB);
  r.begin();
  drawRobot(r, kin, X_CB, true);
  r.drawPlane(cell.floor, floor_id);
  r.drawPlane(cell.wall, floor_id + 1);
  r.finish();
}

// The padding the case studies use (meshes are padded once, at the filter's construction).
ObstaclePerceptionOptions caseStudyOptions() {
  ObstaclePerceptionOptions o;
  o.filter.padding_m = 0.03;
  return o;
}

void BM_SelfFilterAndDistances(benchmark::State& state) {
  const Scene& s = scene(state.range(0));
  ObstaclePerception p(s.model, s.camera, s.X_BC, s.points, caseStudyOptions());
  for (auto _ : state) {
    auto r = p.process(s.q, s.depth);
    benchmark::DoNotOptimize(r.data());
  }
  const auto r = p.process(s.q, s.depth);
  for (std::size_t i = 0; i < r.size(); ++i) {
    state.counters["d" + std::to_string(i + 1) + "_m"] = r[i].found ? r[i].distance_m : -1;
    state.counters["window" + std::to_string(i + 1) + "_px"] = r[i].pixels_in_window;
  }
}
BENCHMARK(BM_SelfFilterAndDistances)->ArgName("robot")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_SelfFilterOnly(benchmark::State& state) {
  const Scene& s = scene(state.range(0));
  SelfFilter f(s.model, s.camera, s.X_BC, caseStudyOptions().filter);
  Kinematics kin(s.model);
  DepthImage out(s.camera.width(), s.camera.height());
  MaskImage mask(s.camera.width(), s.camera.height());
  for (auto _ : state) {
    kin.update(s.q);
    f.filter(kin, s.depth, out, &mask);
    benchmark::DoNotOptimize(out.data.data());
  }
  state.counters["removed_px"] = f.removedCount();
}
BENCHMARK(BM_SelfFilterOnly)->ArgName("robot")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// tiles: 1 = the points share one DepthTiles (as ObstaclePerception does), 0 = each alone.
void BM_DepthSpaceDistancesOnly(benchmark::State& state) {
  const Scene& s = scene();
  ObstaclePerception p(s.model, s.camera, s.X_BC, s.points);
  p.process(s.q, s.depth);
  const DepthImage filtered = p.filtered();
  DepthDistanceEvaluator eval(s.camera);
  Kinematics kin(s.model);
  kin.update(s.q);
  std::vector<PointDistance> out(s.points.size());
  DepthTiles tiles(s.camera.width(), s.camera.height());
  for (auto _ : state) {
    eval.evaluate(filtered, s.X_BC, kin, s.points, out, 0, state.range(0) ? &tiles : nullptr);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DepthSpaceDistancesOnly)->ArgName("tiles")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_BruteForcePointCloudBaseline(benchmark::State& state) {
  const Scene& s = scene();
  SelfFilter f(s.model, s.camera, s.X_BC);
  Kinematics kin(s.model);
  DepthImage out(s.camera.width(), s.camera.height());
  BruteForceDistance brute(s.camera, 0.5);
  brute.setFrame(s.depth);  // sizes the cloud once
  const Isometry3d X_CB = s.X_BC.inverse();
  double d = 0;
  for (auto _ : state) {
    kin.update(s.q);
    f.filter(kin, s.depth, out);
    brute.setFrame(out);
    for (const ControlPoint& cp : s.points) {
      const auto r = brute.query(X_CB * (kin.X_B_link(cp.link_index) * cp.p_link));
      d += r.distance_m;
    }
    benchmark::DoNotOptimize(d);
  }
  state.counters["cloud_points"] = static_cast<double>(brute.cloudSize());
}
BENCHMARK(BM_BruteForcePointCloudBaseline)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The occlusion map (perception/occlusion_map.hpp) over case study 1's cell (the default box,
// 3 × 3 × 2 m in 5 cm voxels, 144 000 voxels) from the benchmark's camera: one frame observed
// and the map updated, per iteration, at 30 Hz stamps. The map first sees the scene without the
// person (arm, floor, wall: its static scene), so that in the benchmark frames the person is
// foreground and the memory grows through what the arm hides, as when a person walks in.
struct OcclusionBench {
  ObstaclePerception perception;
  OcclusionMap map;
  double min_valid_m, max_valid_m;
  double t_s = 0.0;

  explicit OcclusionBench(const Scene& s)
      : perception(s.model, s.camera, s.X_BC, s.points, caseStudyOptions()),
        map(OcclusionMapOptions{}, 1),
        min_valid_m(std::max(perception.distanceEvaluator().options().min_valid_depth_m, 0.5)),
        max_valid_m(perception.distanceEvaluator().options().max_valid_depth_m) {
    DepthRenderer r(s.camera);
    renderEmptyCell(r, s, 10);
    const DepthImage empty = r.depth();
    perception.process(s.q, empty);
    observe(s, empty);
    perception.process(s.q, s.depth);  // the person's frame: its mask and virtual depth
    observe(s, s.depth);
  }
  void observe(const Scene& s, const DepthImage& depth) {
    map.observe(0, s.camera, s.X_BC, depth, perception.mask(), perception.selfFilter().virtualDepth(), min_valid_m,
                max_valid_m);
    t_s += 1.0 / 30.0;
    map.update(t_s);
  }
};

void countCells(benchmark::State& state, const OcclusionMap& map) {
  double n[5] = {0, 0, 0, 0, 0}, possible = 0;
  for (int k = 0; k < map.nz(); ++k)
    for (int j = 0; j < map.ny(); ++j)
      for (int i = 0; i < map.nx(); ++i) {
        n[map.cameraCell(0, i, j, k)] += 1;
        possible += map.cell(i, j, k) == OcclusionMap::kHidden && map.possible(i, j, k);
      }
  state.counters["out_of_view"] = n[OcclusionMap::kOutOfView];
  state.counters["free"] = n[OcclusionMap::kFree];
  state.counters["hidden"] = n[OcclusionMap::kHidden];
  state.counters["foreground"] = n[OcclusionMap::kForeground];
  state.counters["static"] = n[OcclusionMap::kStatic];
  state.counters["hidden_possible"] = possible;
}

void BM_OcclusionMapObserve(benchmark::State& state) {
  const Scene& s = scene();
  OcclusionBench b(s);
  for (auto _ : state) {
    b.observe(s, s.depth);
    benchmark::DoNotOptimize(&b.map);
  }
  countCells(state, b.map);
}
BENCHMARK(BM_OcclusionMapObserve)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The queries a control cycle makes of the map: nearestUnknown and unseenFraction within ρ =
// 0.5 m of each of the paper's three control points.
void BM_OcclusionMapQueries(benchmark::State& state) {
  const Scene& s = scene();
  OcclusionBench b(s);
  Kinematics kin(s.model);
  kin.update(s.q);
  std::vector<Vector3d> p_B;
  for (const ControlPoint& cp : s.points) p_B.push_back(kin.X_B_link(cp.link_index) * cp.p_link);
  double sum = 0.0;
  for (auto _ : state) {
    for (const Vector3d& p : p_B) {
      const OcclusionMap::Nearest n = b.map.nearestUnknown(p, 0.5);
      sum += n.distance_m + b.map.unseenFraction(p, 0.5);
    }
    benchmark::DoNotOptimize(sum);
  }
  for (std::size_t i = 0; i < p_B.size(); ++i) {
    const OcclusionMap::Nearest n = b.map.nearestUnknown(p_B[i], 0.5);
    state.counters["unknown" + std::to_string(i + 1) + "_m"] = n.found ? n.distance_m : -1;
    state.counters["unseen" + std::to_string(i + 1)] = b.map.unseenFraction(p_B[i], 0.5);
  }
}
BENCHMARK(BM_OcclusionMapQueries)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();

namespace {
// The simulator's Kinect: robot visual geometry + person + floor + wall, 1 or 2 threads.
void BM_RenderKinectScene(benchmark::State& state) {
  const Scene& s = scene(state.range(1));
  RenderOptions o;
  o.threads = static_cast<int>(state.range(0));
  DepthRenderer r(s.camera, o);
  Kinematics kin(s.model);
  kin.update(s.q);
  const Isometry3d X_CB = s.X_BC.inverse();
  const std::vector<Shape> person{Shape::capsule(0.18, 0.8, translation({-0.3, 0.4, 0.5})),
                                  Shape::sphere(0.11, translation({-0.3, 0.4, 1.2}))};
  const CellPlanes cell(X_CB);
  for (auto _ : state) {
    r.begin();
    drawRobot(r, kin, X_CB, true);
    for (std::size_t i = 0; i < person.size(); ++i) r.draw(person[i], X_CB * person[i].X_parent_shape, static_cast<int>(i));
    r.drawPlane(cell.floor, 10);
    r.drawPlane(cell.wall, 11);
    r.finish();
    benchmark::DoNotOptimize(r.depth().data.data());
  }
}
BENCHMARK(BM_RenderKinectScene)->ArgNames({"threads", "robot"})->Args({1, 0})->Args({2, 0})->Args({1, 1})->Args({2, 1})->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The sensor model on that rendered frame: arg 0 = the `ideal` profile's noise
// (DepthNoiseModel::apply), 1 = the `kinect_v2` profile's time-of-flight effects (applyToF).
void BM_KinectNoise(benchmark::State& state) {
  const Scene& s = scene(1);
  DepthRenderer r(s.camera, RenderOptions{});
  renderEmptyCell(r, s, 0);
  const auto profile = state.range(0) ? setik::sim::CameraProfile::KinectV2 : setik::sim::CameraProfile::Ideal;
  setik::sim::DepthNoiseModel noise(setik::sim::SimulatedCameraConfig::fromProfile(profile).noise);
  DepthImage out = r.depth();
  std::uint64_t frame = 0;
  for (auto _ : state) {
    if (state.range(0)) {
      noise.applyToF(r.depth(), r.labels(), {}, s.camera, out, 1, 0, frame++);
    } else {
      out.data = r.depth().data;
      noise.apply(out, 1, 0, frame++);
    }
    benchmark::DoNotOptimize(out.data.data());
  }
}
BENCHMARK(BM_KinectNoise)->ArgName("kinect_v2")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);
}  // namespace
