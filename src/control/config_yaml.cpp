#include "setik/control/config_yaml.hpp"

#include "setik/tasks/task_yaml.hpp"
#include "setik/control/controller_yaml.hpp"
#include "setik/error.hpp"
#include "setik/yaml/field_yaml.hpp"

namespace setik {

namespace detail {

namespace {
std::vector<ControlPoint> readControlPoints(YamlReader& r, const RobotModel& model) {
  if (!r.has("control_points")) return paperControlPoints(model);
  YAML::Node n = r.node("control_points");
  if (n.IsScalar() && n.Scalar() == "paper") return paperControlPoints(model);
  if (n.IsMap()) {  // {along_links: {spacing_m, padding_m, links}}
    YamlReader m = r.child("control_points");
    YamlReader a = m.child("along_links");
    AlongLinksOptions o;
    o.spacing_m = a.number("spacing_m", o.spacing_m);
    o.padding_m = a.number("padding_m", o.padding_m);
    if (a.has("links")) {
      o.links = a.strings("links");
      for (const auto& l : o.links)
        if (!model.findLink(l)) a.fail("links", "no link '" + l + "' on the chain " + model.baseLink() + " .. " + model.tipLink());
    }
    a.finish();
    m.finish();
    o.validate(r.file(), m.keyPath("along_links"));
    try {
      return alongLinkControlPoints(model, o);
    } catch (const Error& e) {
      r.fail("control_points", e.what());
    }
  }
  std::vector<ControlPoint> out;
  const auto items = r.sequence("control_points");
  for (std::size_t i = 0; i < items.size(); ++i) {
    YamlReader c(items[i], r.file(), r.itemPath("control_points", i));
    ControlPoint cp;
    cp.name = c.string("name");
    const std::string link = c.string("link");
    auto idx = model.findLink(link);
    if (!idx) c.fail("link", "no link '" + link + "' on the chain " + model.baseLink() + " .. " + model.tipLink());
    cp.link_index = *idx;
    cp.p_link = c.vec3("offset", Eigen::Vector3d::Zero());
    cp.radius_m = c.number("radius_m", 0.0);
    c.finish();
    out.push_back(cp);
  }
  return out;
}
}  // namespace

ControllerConfig readControllerConfig(YamlReader r, const RobotModel& model) {
  ControllerConfig c;
  c.source = r.file();
  if (r.has("solver")) c.solver.activation = parseActivationMode(r.string("solver"), r.file(), r.keyPath("solver"));
  if (r.has("composition"))
    c.solver.composition = parseComposition(r.string("composition"), r.file(), r.keyPath("composition"));
  readFields(r, c.solver);
  if (r.has("insert_beyond_safety"))
    r.fail("insert_beyond_safety",
           "was removed: obstacle tasks now estimate how fast the obstacle approaches (∂σ/∂t) and the "
           "validity rule counts it, so a task is inserted inside its activation band, before the safety "
           "distance is crossed (obstacle task keys estimate_rate, rate_filter_s, max_approach_mps); "
           "delete the key");
  if (r.has("limits")) c.solver.limits = parseLimitMode(r.string("limits"), r.file(), r.keyPath("limits"));
  readFields(r, c);
  if (r.has("acceleration_limits_rad_s2")) {
    const auto a = r.numbers("acceleration_limits_rad_s2", model.dof());
    c.acceleration_limits = Eigen::Map<const Eigen::VectorXd>(a.data(), model.dof());
  }
  if (r.has("velocity_limits")) {
    const auto v = r.numbers("velocity_limits", model.dof());
    c.velocity_limits = Eigen::Map<const Eigen::VectorXd>(v.data(), model.dof());
  }
  c.control_points = readControlPoints(r, model);
  const TaskSetup setup = c.taskSetup(model);
  const auto levels = r.sequence("hierarchy");
  if (levels.empty()) r.fail("hierarchy", "needs at least one level");
  for (std::size_t l = 0; l < levels.size(); ++l) {
    YamlReader lr(levels[l], r.file(), r.itemPath("hierarchy", l));
    LevelConfig level;
    level.name = "level" + std::to_string(l + 1);
    readFields(lr, level);
    const auto tasks = lr.sequence("tasks");
    if (tasks.empty()) lr.fail("tasks", "a level needs at least one task");
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      YamlReader t(tasks[k], r.file(), lr.itemPath("tasks", k));
      readTaskYaml(t, setup, level.tasks);
    }
    lr.finish();
    c.levels.push_back(std::move(level));
  }
  r.finish();
  c.validate(model);
  return c;
}

}  // namespace detail

namespace {
ControllerConfig fromDocument(const YAML::Node& doc, const std::string& source, const RobotModel& model) {
  detail::YamlReader top(doc, source, "");
  if (top.has("controller")) return detail::readControllerConfig(top.child("controller"), model);
  return detail::readControllerConfig(top, model);
}
}  // namespace

ControllerConfig loadControllerConfig(const std::string& path, const RobotModel& model) {
  return fromDocument(detail::loadYamlFile(path), path, model);
}

ControllerConfig controllerConfigFromYaml(const std::string& yaml, const std::string& source,
                                          const RobotModel& model) {
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw Error(source, "", "not valid YAML: line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return fromDocument(doc, source, model);
}

}  // namespace setik
