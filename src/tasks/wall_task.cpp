#include "setik/tasks/wall_task.hpp"

#include "task_util.hpp"

namespace setik {

void WallTaskConfig::validate(const TaskSetup&, const std::string& source, const std::string& field) const {
  if (normal_B.norm() < 1e-9) throw Error(source, detail::sub(field, "normal_B"), "must not be zero");
  detail::requireFinite(physical_distance_m, source, detail::sub(field, "physical_distance_m"));
  detail::requireFinite(safety_distance_m, source, detail::sub(field, "safety_distance_m"));
  Thresholds::lowerOnly(physical_distance_m, safety_distance_m, epsilon_m).validate(source, field);
}

// {type: wall, name, point, normal (into the allowed side), link, offset (p_link),
//  safety_distance_m, physical_distance_m, epsilon_m, gain_per_s}: one wall;
// {type: walls_box, min, max, link, offset, the same distances and gain}: the six walls of an
// axis-aligned box, named wall_x_min, wall_x_max, ..., wall_z_max.
void WallTaskConfig::expandYaml(detail::YamlReader& r, const TaskSetup&, std::string_view type,
                                std::vector<WallTaskConfig>& out) const {
  WallTaskConfig c = *this;
  if (type == "walls_box") {
    const Eigen::Vector3d lo = r.vec3("min"), hi = r.vec3("max");
    if ((hi.array() <= lo.array()).any()) r.fail("max", "must be greater than min in x, y and z");
    const char* axes = "xyz";
    for (int a = 0; a < 3; ++a) {
      WallTaskConfig lower = c, upper = c;
      lower.name = std::string("wall_") + axes[a] + "_min";
      lower.normal_B = Eigen::Vector3d::Unit(a);
      lower.point_B = lo;
      upper.name = std::string("wall_") + axes[a] + "_max";
      upper.normal_B = -Eigen::Vector3d::Unit(a);
      upper.point_B = hi;
      out.push_back(lower);
      out.push_back(upper);
    }
    return;
  }
  c.name = r.string("name", c.name);
  c.point_B = r.vec3("point");
  c.normal_B = r.vec3("normal");
  if (c.normal_B.norm() < 1e-9) r.fail("normal", "must be non-zero");
  c.normal_B.normalize();
  out.push_back(c);
}

WallTask::WallTask(const WallTaskConfig& config, const RobotModel& model)
    : SetBasedTask(config.name, config.gain_per_s,
                   Thresholds::lowerOnly(config.physical_distance_m, config.safety_distance_m, config.epsilon_m)),
      point_(model, config.link, config.p_link, "WallTask " + config.name),
      n_B_(config.normal_B.normalized()),
      c_B_(config.point_B) {}

void WallTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  value[0] = n_B_.dot(point_.update(ctx.kin) - c_B_);
}

void WallTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  J.row(0).noalias() = n_B_.transpose() * point_.positionJacobian(ctx.kin);
}

}  // namespace setik
