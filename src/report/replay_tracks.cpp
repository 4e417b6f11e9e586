// The replay page's tracks (replay_internal.hpp): what changes over the run, row by row — the
// arm's link poses, the people's shapes, the set-based tasks' states (as runs), the control
// points with their closest obstacle points and distances, and the judge's closest pair —
// reduced to key rows (replay_encoding.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <variant>
#include <vector>

#include "replay_encoding.hpp"
#include "replay_internal.hpp"
#include "setik/kinematics.hpp"
#include "setik/sim/log_columns.hpp"
#include "setik/tasks/thresholds.hpp"

namespace setik::sim::replay_detail {

namespace {

// Three consecutive columns name_x, name_y, name_z; the index of the first or -1.
int xyzColumns(const LogView& log, std::string_view name) {
  const int x = log.column(log_column::axis(name, 0));
  return x >= 0 && log.column(log_column::axis(name, 1)) == x + 1 && log.column(log_column::axis(name, 2)) == x + 2 ? x
                                                                                                               : -1;
}

// The rotation's quaternion on the same side as the previous row's (q and −q are the same
// rotation; interpolating between keys must not take the long way).
Eigen::Quaterniond continuous(const Eigen::Matrix3d& R, Eigen::Quaterniond& previous) {
  Eigen::Quaterniond q(R);
  if (q.coeffs().dot(previous.coeffs()) < 0) q.coeffs() *= -1;
  previous = q;
  return q;
}
}  // namespace

std::vector<double> Builder::tolerances(int positions, int quaternions) const {
  std::vector<double> t(static_cast<std::size_t>(positions), opt.position_tolerance_m);
  t.insert(t.end(), static_cast<std::size_t>(quaternions), opt.rotation_tolerance);
  return t;
}

void Builder::arm() {
  const RobotModel& model = *sc.model;
  std::vector<int> qcol;
  for (const auto& j : model.joints()) qcol.push_back(log.required(log_column::jointPosition(j.name)));
  std::vector<int> posed;  // chain links with visual shapes
  json links = json::array(), bodies = json::array();
  for (int i = 0; i < model.numLinks(); ++i) {
    if (model.link(i).visual.empty()) continue;
    for (const Shape& s : model.link(i).visual) {
      json b = bodyJson(s);
      b["link"] = posed.size();
      bodies.push_back(b);
    }
    links.push_back({{"name", model.link(i).name}, {"label", label(model.link(i).name, model.name())}});
    posed.push_back(i);
  }
  Kinematics kin(sc.model);
  Eigen::VectorXd q(model.dof());
  std::vector<Eigen::Quaterniond> previous(posed.size(), Eigen::Quaterniond::Identity());
  const int w = 7;
  std::vector<double> tol;
  for (std::size_t k = 0; k < posed.size(); ++k) {
    const auto t = tolerances(3, 4);
    tol.insert(tol.end(), t.begin(), t.end());
  }
  detail::TrackBuilder track(tol, stride);
  for (long r = 0; r < log.rows(); ++r) {
    for (int j = 0; j < model.dof(); ++j) q[j] = log.at(r, qcol[static_cast<std::size_t>(j)]);
    double* v = track.add(r);
    if (!q.allFinite()) continue;  // NaN: the page hides the arm for that row
    kin.update(q);
    for (std::size_t k = 0; k < posed.size(); ++k) {
      const Eigen::Isometry3d& X = kin.X_B_link(posed[k]);
      const Eigen::Quaterniond qk = continuous(X.rotation(), previous[k]);
      for (int a = 0; a < 3; ++a) v[w * k + a] = X.translation()[a];
      for (int a = 0; a < 4; ++a) v[w * k + 3 + a] = qk.coeffs()[a];
      arm_points.push_back(X.translation());
    }
    tip_points.push_back(kin.X_B_tip().translation());
  }
  data["robot"] = model.name();
  data["links"] = links;
  data["bodies"] = bodies;
  data["arm"] = track.encode(max_gap);
}

// People's shapes per row: spheres by their centre, capsules and cylinders by the two ends of
// their axis, boxes by their pose; sizes from the first row.
void Builder::people() {
  json out = json::array();
  std::vector<Shape> shapes;
  for (const Person& person : sc.people) {
    shapes.clear();
    person.appendShapes(log.time(0), shapes);
    json desc = json::array();
    std::vector<double> tol;
    for (const Shape& s : shapes) {
      desc.push_back(shapeJson(s));
      const auto t = s.type == ShapeType::Sphere ? tolerances(3) : s.type == ShapeType::Box ? tolerances(3, 4) : tolerances(6);
      tol.insert(tol.end(), t.begin(), t.end());
    }
    detail::TrackBuilder track(tol, stride);
    std::vector<Eigen::Quaterniond> previous(shapes.size(), Eigen::Quaterniond::Identity());
    for (long r = 0; r < log.rows(); ++r) {
      shapes.clear();
      person.appendShapes(log.time(r), shapes);
      if (shapes.size() != desc.size())
        throw Error(kSource, "people." + person.name(), "the number of body shapes changed over time");
      double* v = track.add(r);
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        const Eigen::Isometry3d& X = shapes[k].X_parent_shape;
        people_points.push_back(X.translation());
        if (shapes[k].type == ShapeType::Sphere) {
          for (int a = 0; a < 3; ++a) *v++ = X.translation()[a];
        } else if (shapes[k].type == ShapeType::Box) {
          const Eigen::Quaterniond qk = continuous(X.rotation(), previous[k]);
          for (int a = 0; a < 3; ++a) *v++ = X.translation()[a];
          for (int a = 0; a < 4; ++a) *v++ = qk.coeffs()[a];
        } else {
          const Eigen::Vector3d half = X.linear().col(2) * (shapes[k].length_m / 2);
          for (int a = 0; a < 3; ++a) *v++ = X.translation()[a] - half[a];
          for (int a = 0; a < 3; ++a) *v++ = X.translation()[a] + half[a];
        }
      }
    }
    out.push_back({{"name", person.name()}, {"shapes", desc}, {"track", track.encode(max_gap)}});
  }
  data["people"] = out;
}

// Set-based tasks with their columns: state per row (1 in zone, 2 inserted) as runs.
void Builder::tasks() {
  json out = json::array();
  for (const TaskActivity& a : summary.tasks) {
    if (!a.set_based) continue;
    const int cv = log.column(log_column::taskValue(a.name)), ca = log.column(log_column::taskActive(a.name));
    if (cv < 0 || ca < 0) continue;
    const int cz = log.column(log_column::taskInZone(a.name));  // preferred when the log has it
    Thresholds th;
    th.physical_lower = a.physical_lower;
    th.safety_lower = std::isfinite(a.safety_lower) ? a.safety_lower : -Thresholds::kInf;
    th.safety_upper = std::isfinite(a.safety_upper) ? a.safety_upper : Thresholds::kInf;
    th.physical_upper = a.physical_upper;
    th.epsilon = std::isfinite(a.epsilon) ? a.epsilon : 0.0;
    std::vector<std::uint8_t> state(static_cast<std::size_t>(log.rows()));
    for (long r = 0; r < log.rows(); ++r) {
      const bool inserted = log.at(r, ca) >= 0.5;
      const bool in_zone = cz >= 0 ? log.at(r, cz) >= 0.5 : th.zone(log.at(r, cv)) != ZoneSide::None;
      state[static_cast<std::size_t>(r)] = inserted ? 2 : in_zone ? 1 : 0;
    }
    out.push_back({{"name", a.name},
                   {"label", label(a.name, sc.model->name())},
                   {"type", a.type},
                   {"level", a.level},
                   {"in_zone_column", cz >= 0},
                   {"runs", detail::runs(state)}});
    task_names.push_back(a.name);
  }
  data["tasks"] = out;
}

const TaskActivity* Builder::activity(const std::string& name) const {
  for (const auto& a : summary.tasks)
    if (a.name == name) return &a;
  return nullptr;
}

int Builder::taskSlot(const std::string& name) const {
  const auto it = std::find(task_names.begin(), task_names.end(), name);
  return it == task_names.end() ? -1 : static_cast<int>(it - task_names.begin());
}

// Control points: P, the held closest obstacle point O (NaN when none is found), and the
// logged distance; their obstacle task's lane gives the colour.
void Builder::controlPoints() {
  const TaskSetup setup = sc.controller.taskSetup(*sc.model);
  json out = json::array();
  for (std::size_t i = 0; i < sc.controller.control_points.size(); ++i) {
    const std::string& name = sc.controller.control_points[i].name;
    const int cpx = xyzColumns(log, log_column::controlPoint(name));
    const int cox = xyzColumns(log, log_column::controlPointClosest(name));
    const int cf = log.column(log_column::controlPointFound(name));
    const int cd = log.column(log_column::controlPointDistance(name));
    if (cpx < 0 || cox < 0 || cf < 0 || cd < 0) continue;
    std::string task;
    for (const auto& level : sc.controller.levels)
      for (const auto& tc : level.tasks)
        if (const auto* ob = std::get_if<ObstacleTaskConfig>(&tc);  // the task of the drawn (nearest) point
            ob && task.empty() && ob->rank == 0 &&
            ob->resolveControlPoint(sc.controller.control_points) == static_cast<int>(i))
          task = taskName(tc, setup);
    detail::TrackBuilder track(tolerances(7), stride);
    for (long r = 0; r < log.rows(); ++r) {
      double* v = track.add(r);
      const bool found = log.at(r, cf) >= 0.5;
      for (int a = 0; a < 3; ++a) {
        v[a] = log.at(r, cpx + a);
        v[3 + a] = found ? log.at(r, cox + a) : kNaN;
      }
      v[6] = found ? log.at(r, cd) : kNaN;
    }
    json j = {{"name", name}, {"label", label(name, sc.model->name())}, {"task", taskSlot(task)},
              {"track", track.encode(max_gap)}};
    if (const TaskActivity* a = activity(task)) {
      j["safety_m"] = num(a->safety_lower);
      j["activation_m"] = num(a->safety_lower + a->epsilon);
    }
    out.push_back(j);
  }
  data["control_points"] = out;
}

// The judge's closest arm–person pair, when the log has it (and its protective distance).
void Builder::judge() {
  const int arm = xyzColumns(log, log_column::kJudgeArm), person = xyzColumns(log, log_column::kJudgePerson);
  const int sep = log.column(log_column::kJudgeSeparation);
  if (arm < 0 || person < 0 || sep < 0) return;
  detail::TrackBuilder track(tolerances(7), stride);
  for (long r = 0; r < log.rows(); ++r) {
    double* v = track.add(r);
    for (int a = 0; a < 3; ++a) {
      v[a] = log.at(r, arm + a);
      v[3 + a] = log.at(r, person + a);
    }
    v[6] = log.at(r, sep);
  }
  data["judge"] = {{"track", track.encode(max_gap)}};
  if (summary.judge.protective_distance_m > 0) data["judge"]["protective_m"] = num(summary.judge.protective_distance_m);
}

}  // namespace setik::sim::replay_detail
