#include "setik/sim/judge.hpp"

#include <algorithm>
#include <cmath>

#include "setik/error.hpp"
#include "setik/numeric.hpp"

namespace setik::sim {

namespace {
}

void JudgeSpec::validate(const std::string& source) const {
  auto fail = [&](const char* field, const std::string& reason) {
    throw Error(source, std::string("judge.") + field, reason);
  };
  if (!(std::isfinite(violation_distance_m) && violation_distance_m >= 0))
    fail("violation_distance_m", "must be finite and >= 0");
  if (!(std::isfinite(protective_distance_m) && protective_distance_m >= violation_distance_m))
    fail("protective_distance_m", "must be finite and >= violation_distance_m");
  if (!(std::isfinite(moving_speed_mps) && moving_speed_mps >= 0)) fail("moving_speed_mps", "must be finite and >= 0");
}

Judge::Judge(const Scenario& sc, const Controller& ctrl, RunSummary& summary)
    : sc_(sc),
      spec_(sc.judge),
      people_(sc.model, /*moving_links_only=*/false),
      objects_(sc.model, /*moving_links_only=*/true),
      Jp_(Eigen::Matrix3Xd::Zero(3, sc.model->dof())) {
  const auto& cps = sc.controller.control_points;
  for (const auto& level : sc.controller.levels)
    for (const auto& tc : level.tasks)
      if (const auto* w = std::get_if<WallTaskConfig>(&tc)) {
        const int link = w->link.empty() ? sc.model->numLinks() - 1 : sc.model->linkIndex(w->link);
        walls_.push_back({link, w->p_link, w->normal_B.normalized(), w->point_B});
        summary.walls.push_back({.name = w->name, .min_signed_distance_m = kInf});
      }
  p_B_cp_.assign(cps.size(), Eigen::Vector3d::Zero());
  true_m_.assign(cps.size(), kInf);
  const Eigen::VectorXd qdot_max = sc.controller.resolvedVelocityLimits(*sc.model);
  for (int j = 0; j < sc.model->dof(); ++j) {
    const auto& joint = sc.model->joint(j);
    summary.joints.push_back({.name = joint.name,
                              .min_rad = kInf,
                              .max_rad = -kInf,
                              .lower_limit_rad = joint.lower,
                              .upper_limit_rad = joint.upper,
                              .velocity_limit_rad_s = qdot_max[j]});
  }
  for (std::size_t i = 0; i < cps.size(); ++i) {
    ControlPointSummary c;
    c.name = cps[i].name;
    c.min_distance_m = kInf;
    c.min_true_distance_m = kInf;
    c.safety_threshold_m = kNaN;
    for (int k = 0; k < ctrl.numTasks(); ++k)
      if (const auto* ob = dynamic_cast<const ObstacleTask*>(&ctrl.task(k));
          ob && ob->controlPoint() == static_cast<int>(i) && ob->rank() == 0)  // the nearest point's task
        c.safety_threshold_m = ob->thresholds().safety_lower;
    summary.control_points.push_back(c);
  }
  summary.safety.supervised = sc.safety.enabled;
  JudgeSummary& j = summary.judge;
  j.protective_distance_m = spec_.protective_distance_m;
  j.violation_distance_m = spec_.violation_distance_m;
  j.moving_speed_mps = spec_.moving_speed_mps;
  j.min_separation_m = kInf;
  j.min_object_separation_m = kInf;
}

void Judge::judgeArm(const Kinematics& kin, const ControlOutput& out, RunSummary& summary) {
  const Eigen::VectorXd& q = kin.q();
  JudgeSummary& js = summary.judge;

  // ---- joints and walls
  bool beyond_joint = false, beyond_wall = false;
  for (int j = 0; j < q.size(); ++j) {
    JointSummary& s = summary.joints[static_cast<std::size_t>(j)];
    s.min_rad = std::min(s.min_rad, q[j]);
    s.max_rad = std::max(s.max_rad, q[j]);
    beyond_joint = beyond_joint || q[j] < s.lower_limit_rad || q[j] > s.upper_limit_rad;
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Wall& wall = walls_[w];
    const double d = wall.n_B.dot(kin.X_B_link(wall.link) * wall.p_link - wall.c_B);
    summary.walls[w].min_signed_distance_m = std::min(summary.walls[w].min_signed_distance_m, d);
    beyond_wall = beyond_wall || d < 0.0;
  }
  js.joint_limit_steps += beyond_joint;
  js.wall_crossing_steps += beyond_wall;
  if (!out.qdot.allFinite()) ++summary.non_finite_commands;
  const auto& cps = sc_.controller.control_points;
  for (std::size_t i = 0; i < cps.size(); ++i) p_B_cp_[i] = kin.X_B_link(cps[i].link_index) * cps[i].p_link;
}

void Judge::observeMeasured(double t_s, double dt_s, const Kinematics& kin, const ControlOutput& out,
                            RunSummary& summary) {
  judgeArm(kin, out, summary);
  std::fill(true_m_.begin(), true_m_.end(), kNaN);
  if (sc_.safety.enabled) summary.safety.add(t_s, dt_s, out.safety);
}

void Judge::observe(double t_s, double dt_s, const World& world, const ControlOutput& out, RunSummary& summary) {
  const Kinematics& kin = world.arm();
  JudgeSummary& js = summary.judge;
  judgeArm(kin, out, summary);

  // ---- the arm against the people
  separation_ = people_.compute(kin, world.peopleShapes());
  approach_mps_ = 0.0;
  if (std::isfinite(separation_.distance_m)) {
    Eigen::Vector3d n = separation_.p_B_other - separation_.p_B_arm;
    if (n.norm() < 1e-9)  // touching: toward the person's shape centre
      n = world.peopleShapes()[static_cast<std::size_t>(separation_.other)].X_parent_shape.translation() -
          separation_.p_B_arm;
    if (n.norm() > 1e-12) {
      kin.positionJacobian(separation_.arm_link, separation_.p_B_arm, Jp_);
      approach_mps_ = n.normalized().dot(Jp_ * world.armSimulator().qdot());
    }
    if (separation_.distance_m < js.min_separation_m) {
      js.min_separation_m = separation_.distance_m;
      js.min_separation_at_s = t_s;
    }
    const bool moving_toward = approach_mps_ > spec_.moving_speed_mps;
    if (separation_.distance_m < spec_.protective_distance_m) {
      js.time_below_protective_s += dt_s;
      js.max_approach_speed_mps = std::max(js.max_approach_speed_mps, approach_mps_);
      if (moving_toward) ++js.protective_breaches;
      else ++js.person_caused;
      if (moving_toward && separation_.distance_m < spec_.violation_distance_m) ++js.violations;
    }
  }
  if (!world.objectShapes().empty())
    js.min_object_separation_m =
        std::min(js.min_object_separation_m, objects_.compute(kin, world.objectShapes()).distance_m);

  // ---- control points: true distance to the nearest solid
  for (std::size_t i = 0; i < p_B_cp_.size(); ++i) {
    true_m_[i] = world.distanceToObstacles(p_B_cp_[i]);
    ControlPointSummary& cs = summary.control_points[i];
    cs.min_true_distance_m = std::min(cs.min_true_distance_m, true_m_[i]);
  }
  if (sc_.safety.enabled) summary.safety.add(t_s, dt_s, out.safety);
}

}  // namespace setik::sim
