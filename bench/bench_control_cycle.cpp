// Control-cycle benchmark (Performance): Controller::update() — kinematics, every task
// value, the Jacobians of the tasks in use, set-based activation, hierarchy solves, velocity
// scaling — on the paper's case-study-2 hierarchy on the Jaco2: (1) limits of joints 2, 4, 6;
// (2) six walls; (3) three obstacle tasks at the paper's control points; (4) end-effector
// position; with 0, 2, 4 and 6 set-based tasks in their zone, in both activation modes.
// The same cycle with control points along the links vs the paper's three
// (BM_ControlCycleForearmObstacle).
// Peer: Orocos KDL's ChainIkSolverVel_wdls on the end-effector task alone (chain from
// kdl_parser, same URDF), with and without its forward kinematics.
//
// Run: bench_control_cycle --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <fstream>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>

#include "setik/control/controller.hpp"
#include "setik/control/paper_hierarchies.hpp"

namespace {

const std::string kUrdf = std::string(SETIK_SOURCE_DIR) + "/robots/j2s7s300.urdf";

setik::RobotModelPtr model() {
  static setik::RobotModelPtr m = std::make_shared<const setik::RobotModel>(setik::RobotModel::fromUrdfFile(kUrdf));
  return m;
}

struct State {
  setik::ControlInput input;
  int zone = 0;
};

// Deterministic search for a state of the case-study-2 hierarchy with exactly `zone` set-based
// tasks in their zone, a mix of joint limits, walls and obstacles when possible, and at least
// zone/2 of them inserted by a cold bounded solve (the end-effector goal pushes into them).
State findState(setik::Controller& ctl, int zone) {
  const auto& m = *model();
  std::mt19937 rng(42 + zone);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N01;
  setik::Kinematics kin(model());
  State s{ctl.makeInput(), 0};
  setik::ControlOutput out = ctl.makeOutput();
  const int ee = ctl.taskIndex("ee_position");
  for (int attempt = 0; attempt < 200000; ++attempt) {
    Eigen::VectorXd q(7);
    q << 4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88;  // Home, perturbed
    for (int j = 0; j < 7; ++j) q[j] += 0.6 * (U(rng) - 0.5);
    for (int j : {1, 3, 5})
      if (U(rng) < 0.3) q[j] = m.lowerLimits()[j] + 0.02 + 0.1 * U(rng);
    kin.update(q);
    for (std::size_t c = 0; c < s.input.obstacles.size(); ++c) {
      const auto& cp = ctl.config().control_points[c];
      s.input.obstacles[c].valid = U(rng) < 0.6;
      s.input.obstacles[c].p_B_obstacle = kin.X_B_link(cp.link_index).translation() +
                                          (0.25 + 0.3 * U(rng)) * Eigen::Vector3d(N01(rng), N01(rng), N01(rng)).normalized();
    }
    s.input.q = q;
    s.input.goals[static_cast<std::size_t>(ee)].desired = kin.X_B_tip().translation() + Eigen::Vector3d(0.2, -0.1, 0.15);
    ctl.reset();
    if (ctl.update(s.input, out) != setik::Status::Ok) continue;
    if (out.zone_tasks != zone) continue;
    // Prefer states where every group is represented (for zone ≥ 4).
    if (zone >= 4) {
      bool limit = false, wall = false, obstacle = false;
      for (int t = 0; t < ctl.numTasks(); ++t) {
        if (!out.tasks[static_cast<std::size_t>(t)].in_zone) continue;
        const std::string& n = ctl.task(t).name();
        limit |= n.rfind("limit_", 0) == 0;
        wall |= n.rfind("wall_", 0) == 0;
        obstacle |= n.rfind("obstacle_", 0) == 0;
      }
      if (!(limit && wall && obstacle) && attempt < 100000) continue;
    }
    // Not a flattering state: at least half of the zone tasks must need inserting.
    if (out.inserted_tasks < zone / 2 && attempt < 150000) continue;
    s.zone = zone;
    return s;
  }
  throw std::runtime_error("no state with " + std::to_string(zone) + " zone tasks found");
}

// Times ctl.update(in, out): warm-started as in a running loop (one cycle before the timing),
// or cold, the previous active set forgotten before every cycle (ctl.reset()). Reports the last
// cycle's zone tasks, inserted tasks and hierarchy solves.
void timeCycles(benchmark::State& st, setik::Controller& ctl, const setik::ControlInput& in, setik::ControlOutput& out,
                bool cold = false) {
  if (!cold) ctl.update(in, out);
  for (auto _ : st) {
    if (cold) ctl.reset();
    ctl.update(in, out);
    benchmark::DoNotOptimize(out.qdot.data());
    benchmark::ClobberMemory();
  }
  st.counters["zone"] = out.zone_tasks;
  st.counters["inserted"] = out.inserted_tasks;
  st.counters["solves"] = out.hierarchy_solves;
}

void BM_ControlCycle(benchmark::State& st, setik::ActivationMode mode) {
  const int zone = static_cast<int>(st.range(0));
  setik::PaperHierarchyOptions opt;
  opt.solver.activation = mode;
  setik::Controller ctl(model(), setik::paperCaseStudy2(*model(), opt));
  State s = findState(ctl, zone);
  setik::ControlOutput out = ctl.makeOutput();
  ctl.reset();
  timeCycles(st, ctl, s.input, out);
}

// Bounded mode without the warm start (the previous set forgotten every cycle): worst case.
void BM_ControlCycleColdBounded(benchmark::State& st) {
  const int zone = static_cast<int>(st.range(0));
  setik::Controller ctl(model(), setik::paperCaseStudy2(*model()));
  State s = findState(ctl, zone);
  setik::ControlOutput out = ctl.makeOutput();
  timeCycles(st, ctl, s.input, out, true);
}

// The state bench/bench_python_update.py times from Python (the difference is the binding's
// per-call cost): Home, an obstacle point 0.3 m below each control point, the end-effector goal
// 0.5 m below the hand. Arg: case study 1 or 2.
void BM_ControlCycleObstaclesBelow(benchmark::State& st) {
  const auto& m = *model();
  setik::Controller ctl(model(), st.range(0) == 1 ? setik::paperCaseStudy1(m) : setik::paperCaseStudy2(m));
  setik::ControlInput in = ctl.makeInput();
  setik::ControlOutput out = ctl.makeOutput();
  in.q << 4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88;
  setik::Kinematics kin(model());
  kin.update(in.q);
  for (std::size_t c = 0; c < in.obstacles.size(); ++c)
    in.obstacles[c] = {kin.X_B_link(ctl.config().control_points[c].link_index).translation() - Eigen::Vector3d(0, 0, 0.3),
                       true, 0.0};
  in.goals[static_cast<std::size_t>(ctl.taskIndex("ee_position"))].desired =
      kin.X_B_tip().translation() - Eigen::Vector3d(0, 0, 0.5);
  timeCycles(st, ctl, in, out);
}

// The paper's case-study-1 hierarchy with its three control points, or with the along-link
// points (alongLinkControlPoints, spacing 0.1 m: 23 points; 0.2 m: 17; one obstacle task each
// in the obstacle level), in the same world: Home, the end-effector goal 0.2 m away, one obstacle
// point (what perception reports for one small obstacle) at Arg cm from the forearm's
// midpoint between the origins of joints 4 and 6, horizontally outward, seen by every point
// within ρ = 0.5 m of it. Arg 100: nothing seen; 45: seen, nothing in its zone; 30, 20: the
// forearm's points in their zone.
void BM_ControlCycleForearmObstacle(benchmark::State& st, double along_links_spacing_m) {
  const auto& m = *model();
  setik::PaperHierarchyOptions opt;
  if (along_links_spacing_m > 0.0)
    opt.control_points = setik::alongLinkControlPoints(m, {along_links_spacing_m, 0.0, {}});
  setik::Controller ctl(model(), setik::paperCaseStudy1(m, opt));
  setik::ControlInput in = ctl.makeInput();
  setik::ControlOutput out = ctl.makeOutput();
  in.q << 4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88;
  setik::Kinematics kin(model());
  kin.update(in.q);
  const Eigen::Vector3d p4 = kin.X_B_link(m.joint(3).link_index).translation();
  const Eigen::Vector3d p6 = kin.X_B_link(m.joint(5).link_index).translation();
  const Eigen::Vector3d mid = 0.5 * (p4 + p6);
  Eigen::Vector3d n = (p6 - p4).cross(Eigen::Vector3d::UnitZ()).normalized();
  if (n.dot(Eigen::Vector3d(mid.x(), mid.y(), 0.0)) < 0.0) n = -n;
  const Eigen::Vector3d O = mid + 0.01 * static_cast<double>(st.range(0)) * n;
  for (std::size_t c = 0; c < in.obstacles.size(); ++c) {
    const auto& cp = ctl.config().control_points[c];
    in.obstacles[c] = {O, (O - kin.X_B_link(cp.link_index) * cp.p_link).norm() <= 0.5, 0.0};
  }
  in.goals[static_cast<std::size_t>(ctl.taskIndex("ee_position"))].desired =
      kin.X_B_tip().translation() + Eigen::Vector3d(0.2, -0.1, 0.15);
  timeCycles(st, ctl, in, out);
  st.counters["points"] = static_cast<double>(in.obstacles.size());
}

struct KdlPeer {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainIkSolverVel_wdls> ik;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  KDL::JntArray q{7}, qdot{7};
  KDL::Twist twist;
  KdlPeer() {
    std::ifstream f(kUrdf);
    std::stringstream ss;
    ss << f.rdbuf();
    KDL::Tree tree;
    if (!kdl_parser::treeFromString(ss.str(), tree)) throw std::runtime_error("kdl_parser failed");
    if (!tree.getChain(model()->baseLink(), model()->tipLink(), chain)) throw std::runtime_error("no chain");
    ik = std::make_unique<KDL::ChainIkSolverVel_wdls>(chain, 1e-5, 150);
    fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain);
    const double home[7] = {4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88};
    for (int j = 0; j < 7; ++j) q(j) = home[j];
    twist = KDL::Twist(KDL::Vector(0.2, -0.1, 0.15), KDL::Vector(0, 0, 0));
  }
};

void BM_KdlWdls(benchmark::State& st) {
  KdlPeer k;
  for (auto _ : st) {
    k.ik->CartToJnt(k.q, k.twist, k.qdot);
    benchmark::DoNotOptimize(k.qdot.data.data());
    benchmark::ClobberMemory();
  }
}

// KDL with its forward kinematics and the CLIK error, the closest like-for-like cycle.
void BM_KdlWdlsWithFk(benchmark::State& st) {
  KdlPeer k;
  const KDL::Vector target(0.3, -0.2, 0.5);
  KDL::Frame X;
  for (auto _ : st) {
    k.fk->JntToCart(k.q, X);
    k.twist = KDL::Twist(target - X.p, KDL::Vector::Zero());
    k.ik->CartToJnt(k.q, k.twist, k.qdot);
    benchmark::DoNotOptimize(k.qdot.data.data());
    benchmark::ClobberMemory();
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_ControlCycle, bounded, setik::ActivationMode::Bounded)->Arg(0)->Arg(2)->Arg(4)->Arg(6);
BENCHMARK_CAPTURE(BM_ControlCycle, exhaustive, setik::ActivationMode::Exhaustive)->Arg(0)->Arg(2)->Arg(4)->Arg(6);
BENCHMARK(BM_ControlCycleColdBounded)->Arg(0)->Arg(2)->Arg(4)->Arg(6);
BENCHMARK_CAPTURE(BM_ControlCycleForearmObstacle, paper_points, 0.0)->Arg(100)->Arg(45)->Arg(30)->Arg(20);
BENCHMARK_CAPTURE(BM_ControlCycleForearmObstacle, along_links, 0.1)->Arg(100)->Arg(45)->Arg(30)->Arg(20);
BENCHMARK_CAPTURE(BM_ControlCycleForearmObstacle, along_links_spacing_0_2, 0.2)->Arg(100)->Arg(45)->Arg(30)->Arg(20);
BENCHMARK(BM_ControlCycleObstaclesBelow)->Arg(1)->Arg(2);
BENCHMARK(BM_KdlWdls);
BENCHMARK(BM_KdlWdlsWithFk);

BENCHMARK_MAIN();
