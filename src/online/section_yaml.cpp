#include "setik/online/section_yaml.hpp"

#include "setik/control/controller_yaml.hpp"
#include "setik/yaml/field_yaml.hpp"

namespace setik {

DepthCameraSensorOptions depthSensorOptions(const PerceptionSpec& p, const UnknownSpaceOptions& unknown_space, double min_valid_depth_m, double max_valid_depth_m) {
  DepthCameraSensorOptions so;
  so.perception.filter = p.self_filter;
  so.perception.outliers = p.outliers;
  so.perception.distance.rho_m = p.rho_m;
  so.perception.distance.min_valid_depth_m = min_valid_depth_m;
  so.perception.distance.max_valid_depth_m = max_valid_depth_m;
  so.unknown_space = unknown_space;
  return so;
}

namespace detail {

ControllerSection readControllerSection(YamlReader c, const RobotModel& model) {
  ControllerSection s;
  if (c.has("kind")) s.kind = parseControllerKind(c.string("kind"), c.file(), c.keyPath("kind"));
  if (c.has("servo")) s.servo = readStruct(c.child("servo"), s.servo);
  s.servo.validate(c.file());
  s.config = readControllerConfig(c, model);  // `c` knows kind and servo were read
  return s;
}

GoalSpec readGoalSpec(YamlReader r) {
  GoalSpec g;
  g.task = r.string("task", g.task);
  const int kinds = int(r.has("hold")) + int(r.has("position")) + int(r.has("waypoints"));
  if (kinds != 1) r.fail("", "give exactly one of hold: true, position: [x, y, z], waypoints: {...}");
  if (r.has("hold")) {
    if (!r.boolean("hold", true)) r.fail("hold", "only 'hold: true' is meaningful");
    g.kind = GoalSpec::Kind::Hold;
  } else if (r.has("position")) {
    g.kind = GoalSpec::Kind::Fixed;
    g.p_B_fixed = r.vec3("position");
  } else {
    g.kind = GoalSpec::Kind::Waypoints;
    YamlReader w = r.child("waypoints");
    const auto pts = w.sequence("points");
    if (pts.empty()) w.fail("points", "needs at least one waypoint");
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto v = YamlReader::toNumbers(pts[i], r.file(), w.itemPath("points", i), 3);
      g.waypoints_B.emplace_back(v[0], v[1], v[2]);
    }
    g.tolerance_m = w.number("tolerance_m", g.tolerance_m);
    if (!(g.tolerance_m > 0)) w.fail("tolerance_m", "must be > 0");
    g.dwell_s = w.number("dwell_s", g.dwell_s);
    if (g.dwell_s < 0) w.fail("dwell_s", "must be >= 0");
    g.laps = w.integer("laps", g.laps);
    if (g.laps < 1) w.fail("laps", "must be >= 1");
    w.finish();
  }
  r.finish();
  return g;
}

PerceptionSpec readPerceptionSpec(YamlReader p) {
  PerceptionSpec s;
  readField(p, "rho_m", s.rho_m);
  if (!(s.rho_m > 0)) p.fail("rho_m", "must be > 0");
  if (p.has("self_filter")) {
    YamlReader f = p.child("self_filter");
    s.self_filter = readStruct(f, s.self_filter);
    s.self_filter.validate(f.file(), f.keyPath(""));
  }
  if (p.has("outliers")) {
    YamlReader o = p.child("outliers");
    s.outliers = readStruct(o, s.outliers);
    s.outliers.validate(o.file(), o.keyPath(""));
  }
  if (p.has("occlusion")) {
    YamlReader o = p.child("occlusion");
    OcclusionMapOptions& m = s.occlusion;
    readFields(o, m);
    if (o.has("box")) {
      YamlReader b = o.child("box");
      m.box_min_B = b.vec3("min");
      m.box_max_B = b.vec3("max");
      b.finish();
      s.occlusion_box_given = true;
    }
    o.finish();
    m.validate(o.file(), o.keyPath(""));
  }
  p.finish();
  return s;
}

SafetySpec readSafetySpec(YamlReader r) {
  SafetySpec s;
  s.enabled = r.boolean("enabled", s.enabled);
  readFields(r, s.supervisor);
  if (r.has("unknown_space")) {
    s.unknown_space = readStruct(r.child("unknown_space"), s.unknown_space);
    s.unknown_space.validate(r.file());
  }
  r.finish();
  s.supervisor.validate(r.file());
  return s;
}

}  // namespace detail

}  // namespace setik
