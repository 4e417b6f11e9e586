#include "setik/tasks/obstacle_task.hpp"

#include <algorithm>

#include "task_util.hpp"

namespace setik {

int ObstacleTaskConfig::resolveControlPoint(std::span<const ControlPoint> points) const {
  if (!control_point.empty()) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (points[i].name == control_point) return static_cast<int>(i);
    std::string names;
    for (const auto& p : points) names += (names.empty() ? "" : ", ") + p.name;
    throw Error("obstacle task", "control_point",
                "unknown control point '" + control_point + "' (control points: " + names + ")");
  }
  if (control_point_index < 0 || control_point_index >= static_cast<int>(points.size()))
    throw Error("obstacle task", "control_point_index",
                "must be in [0, " + std::to_string(points.size()) + "), got " + std::to_string(control_point_index));
  return control_point_index;
}

std::string defaultObstacleTaskName(const std::string& control_point, int rank) {
  return "obstacle_" + control_point + (rank > 0 ? "_" + std::to_string(rank) : std::string());
}

std::string ObstacleTaskConfig::taskName(const TaskSetup& setup) const {
  if (!name.empty()) return name;
  return defaultObstacleTaskName(
      setup.control_points[static_cast<std::size_t>(resolveControlPoint(setup.control_points))].name, rank);
}

void ObstacleTaskConfig::validate(const TaskSetup& setup, const std::string& source, const std::string& field) const {
  const RobotModel& model = setup.robot();
  const std::span<const ControlPoint> points = setup.control_points;
  int i = 0;
  try {
    i = resolveControlPoint(points);
  } catch (const Error& e) {
    throw Error(source, detail::sub(field, control_point.empty() ? "control_point_index" : "control_point"), e.what());
  }
  const ControlPoint& cp = points[static_cast<std::size_t>(i)];
  if (cp.link_index < 0 || cp.link_index >= model.numLinks())
    throw Error(source, detail::sub(field, "control_point"), "control point '" + cp.name + "' has link index " +
                                                                 std::to_string(cp.link_index) + " outside the chain");
  if (rank < 0 || rank > kMaxRank)
    throw Error(source, detail::sub(field, "rank"),
                "must be in [0, " + std::to_string(kMaxRank) + "], got " + std::to_string(rank));
  detail::requireFinite(physical_distance_m, source, detail::sub(field, "physical_distance_m"));
  detail::requireFinite(safety_distance_m, source, detail::sub(field, "safety_distance_m"));
  if (physical_distance_m < 0.0)
    throw Error(source, detail::sub(field, "physical_distance_m"),
                "must be >= 0, got " + detail::num(physical_distance_m));
  Thresholds::lowerOnly(physical_distance_m, safety_distance_m, epsilon_m).validate(source, field);
  auto positive = [&](double v, const char* member) {
    if (!std::isfinite(v) || v <= 0.0)
      throw Error(source, detail::sub(field, member), "must be finite and > 0, got " + detail::num(v));
  };
  positive(rate_filter_s, "rate_filter_s");
  positive(max_approach_mps, "max_approach_mps");
  positive(max_approach_near_mps, "max_approach_near_mps");
  detail::requireFinite(near_distance_m, source, detail::sub(field, "near_distance_m"));
}

std::unique_ptr<Task> ObstacleTaskConfig::build(const TaskSetup& setup) const {
  return std::make_unique<ObstacleTask>(*this, setup.robot(), setup.control_points);
}

void ObstacleTaskConfig::expandYaml(detail::YamlReader& r, const TaskSetup& setup, std::string_view,
                                    std::vector<ObstacleTaskConfig>& out) const {
  std::vector<std::string> names;
  if (r.has("control_points")) names = r.strings("control_points");
  else
    for (const auto& p : setup.control_points) names.push_back(p.name);
  int first_rank = 0, ranks = 1;  // the ranks first_rank … first_rank + ranks − 1
  if (r.has("points") && r.has("rank"))
    r.fail("rank", "cannot be given with 'points' (points: k gives the ranks 0 … k-1; rank: r one task of rank r)");
  if (r.has("points")) {
    ranks = r.integer("points");
    if (ranks < 1 || ranks > kMaxRank + 1)
      r.fail("points", "must be in [1, " + std::to_string(kMaxRank + 1) + "], got " + std::to_string(ranks));
  } else if (r.has("rank")) {
    first_rank = r.integer("rank");
    if (first_rank < 0 || first_rank > kMaxRank)
      r.fail("rank", "must be in [0, " + std::to_string(kMaxRank) + "], got " + std::to_string(first_rank));
  }
  for (const auto& n : names) {
    if (std::none_of(setup.control_points.begin(), setup.control_points.end(),
                     [&](const ControlPoint& p) { return p.name == n; }))
      r.fail("control_points", "no control point '" + n + "'");
    for (int k = first_rank; k < first_rank + ranks; ++k) {
      ObstacleTaskConfig cn = *this;
      cn.control_point = n;
      cn.rank = k;
      cn.name = defaultObstacleTaskName(n, k);
      out.push_back(cn);
    }
  }
}

ObstacleTask::ObstacleTask(const ObstacleTaskConfig& config, const RobotModel& model,
                           std::span<const ControlPoint> points)
    : SetBasedTask(config.name.empty()
                       ? defaultObstacleTaskName(
                             points[static_cast<std::size_t>(config.resolveControlPoint(points))].name, config.rank)
                       : config.name,
                   config.gain_per_s,
                   Thresholds::lowerOnly(config.physical_distance_m, config.safety_distance_m, config.epsilon_m)),
      cp_index_(config.resolveControlPoint(points)),
      rank_(config.rank),
      slot_(obstacleSlot(cp_index_, rank_, static_cast<int>(points.size()))),
      radius_m_(points[static_cast<std::size_t>(cp_index_)].radius_m),
      point_(model, points[static_cast<std::size_t>(cp_index_)].link_index,
             points[static_cast<std::size_t>(cp_index_)].p_link),
      rate_cfg_(config),
      d_B_(Eigen::Vector3d::Zero()) {}

bool ObstacleTask::available(const TaskContext& ctx) const {
  if (slot_ < 0 || slot_ >= static_cast<int>(ctx.obstacles.size())) return false;
  const ObstacleInput& o = ctx.obstacles[static_cast<std::size_t>(slot_)];
  return o.valid && o.p_B_obstacle.allFinite();
}

void ObstacleTask::reset() {
  has_prev_ = false;
  rate_ = approach_rate_ = 0.0;
}

void ObstacleTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  const Eigen::Vector3d& p_B = point_.update(ctx.kin);
  if (!available(ctx)) {
    d_B_.setZero();
    value[0] = std::numeric_limits<double>::infinity();
    reset();  // the obstacle was lost: its motion is unknown again
    return;
  }
  const ObstacleInput& o = ctx.obstacles[static_cast<std::size_t>(slot_)];
  d_B_ = o.p_B_obstacle - p_B;
  const double d = d_B_.norm();
  if (rate_cfg_.estimate_rate) {
    if (!has_prev_) {
      rate_ = 0.0;
    } else if (o.stamp_s != prev_stamp_s_) {  // a new frame: the obstacle's own motion
      const double dt = o.stamp_s - prev_stamp_s_;
      if (dt > 0.0 && dt < 1.0) {
        const double v_max = d < rate_cfg_.near_distance_m ? rate_cfg_.max_approach_near_mps : rate_cfg_.max_approach_mps;
        const double raw = std::clamp((d - (prev_O_ - p_B).norm()) / dt, -v_max, v_max);
        rate_ += dt / (rate_cfg_.rate_filter_s + dt) * (raw - rate_);
      } else {
        rate_ = 0.0;  // stamps out of order or a long gap: start again
      }
    }
    if (!has_prev_ || o.stamp_s != prev_stamp_s_) {
      prev_O_ = o.p_B_obstacle;
      prev_stamp_s_ = o.stamp_s;
      has_prev_ = true;
    }
  }
  approach_rate_ = std::min(0.0, rate_);
  const double age = std::max(0.0, ctx.time_s - o.stamp_s);
  const double clearance = d - radius_m_;  // surface clearance of the point's ball (0: a bare point)
  value[0] = rate_cfg_.predict_approach ? std::max(std::min(0.0, clearance), clearance + approach_rate_ * age) : clearance;
}

void ObstacleTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  const double dist = d_B_.norm();
  if (dist < 1e-12) {
    J.setZero();
    return;
  }
  J.row(0).noalias() = (-d_B_ / dist).transpose() * point_.positionJacobian(ctx.kin);
}

}  // namespace setik
