#include "setik/sim/recorder.hpp"

#include <cmath>
#include <limits>

#include "setik/numeric.hpp"
#include "setik/sim/log_columns.hpp"

namespace setik::sim {

void Recorder::column(std::string_view name, std::function<double()> value, CellText text) {
  names_.emplace_back(name);
  values_.push_back(std::move(value));
  text_.push_back(std::move(text));
}

Recorder::Recorder(const Scenario& sc, const Controller& ctrl, bool keep_log, long expected_steps,
                   RunSummary& summary)
    : ctrl_(ctrl), keep_log_(keep_log) {
  const RobotModel& model = *sc.model;
  const StepRecord& s = step_;
  perceived_m_.assign(sc.controller.control_points.size(), kInf);

  // ---- the log's columns, in order (their names: log_columns.hpp)
  namespace col = log_column;
  auto vector = [this](std::string_view prefix, auto component) {
    for (int a = 0; a < 3; ++a) column(col::axis(prefix, a), [component, a] { return component(a); });
  };
  column(col::kTime, [&s] { return s.t_s; });
  column(col::kStatus, [&s] { return static_cast<double>(static_cast<int>(s.status)); },
         [](double v) { return std::string(toString(static_cast<Status>(static_cast<int>(v)))); });
  for (int j = 0; j < model.dof(); ++j) column(col::jointPosition(model.joint(j).name), [&s, j] { return (*s.q)[j]; });
  for (int j = 0; j < model.dof(); ++j)
    column(col::jointVelocity(model.joint(j).name), [&s, j] { return s.output->qdot[j]; });
  vector(col::kEndEffector, [&s](int a) { return s.p_B_ee[a]; });
  vector(col::kGoal, [&s](int a) { return s.p_B_target[a]; });
  column(col::kGoalError, [&s] { return (s.p_B_target - s.p_B_ee).norm(); });
  column(col::kWaypointVisit, [&s] { return static_cast<double>(s.waypoint_visit); });
  for (int k = 0; k < ctrl.numTasks(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    column(col::taskValue(ctrl.task(k).name()), [&s, i] { return s.output->tasks[i].value; });
    column(col::taskActive(ctrl.task(k).name()), [&s, i] { return s.output->tasks[i].active ? 1.0 : 0.0; });
  }
  // Per level: the fraction of its task velocity the joint box left it (1: all of it) and the
  // joints the saturation in the null space held at a bound for it.
  for (int l = 0; l < ctrl.numLevels(); ++l) {
    const auto i = static_cast<std::size_t>(l);
    const std::string& name = sc.controller.levels[i].name;
    column(col::levelScale(name), [&s, i] { return s.output->levels[i].scale; });
    column(col::levelSaturated(name), [&s, i] { return static_cast<double>(s.output->levels[i].saturated); });
  }
  // A stall (ControlOutput::stall): the starved equality task, -1 when none is starved.
  column(col::kStall, [&s] { return s.output->stall.stalled ? 1.0 : 0.0; });
  column(col::kStallTask, [&s] { return static_cast<double>(s.output->stall.task); });
  const auto& cps = sc.controller.control_points;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    const std::string& name = cps[i].name;
    column(col::controlPointDistance(name), [&s, this, i] { return s.obstacles[i].valid ? perceived_m_[i] : kNaN; });
    vector(col::controlPointClosest(name),
           [&s, i](int a) { return s.obstacles[i].valid ? s.obstacles[i].p_B_obstacle[a] : kNaN; });
    column(col::controlPointFound(name), [&s, i] { return s.obstacles[i].valid ? 1.0 : 0.0; });
    column(col::controlPointTrueDistance(name), [&s, i] { return s.true_distances_m[i]; });
    vector(col::controlPoint(name), [&s, i](int a) { return s.p_B_control_points[i][a]; });
  }
  column(col::kJudgeSeparation, [&s] { return s.separation->distance_m; });
  vector(col::kJudgeArm, [&s](int a) { return std::isfinite(s.separation->distance_m) ? s.separation->p_B_arm[a] : kNaN; });
  vector(col::kJudgePerson,
         [&s](int a) { return std::isfinite(s.separation->distance_m) ? s.separation->p_B_other[a] : kNaN; });
  column(col::kJudgeApproach, [&s] { return s.approach_mps; });
  column(col::kSolverTime, [&s] { return s.solver_us; });
  column(col::kSafetyState, [&s] { return static_cast<double>(static_cast<int>(s.output->safety.state)); },
         [](double v) { return std::string(toString(static_cast<SafetyState>(static_cast<int>(v)))); });
  column(col::kSafetyReasons, [&s] { return static_cast<double>(s.output->safety.reasons); },
         [](double v) { return reasonsToString(static_cast<std::uint32_t>(v)); });
  // The inserted task a higher level pushed (kSafetyTaskPushed): its index, written as its name
  // ("none": -1).
  std::vector<std::string> task_names;
  for (int k = 0; k < ctrl.numTasks(); ++k) task_names.push_back(ctrl.task(k).name());
  column(col::kSafetyPushedTask, [&s] { return static_cast<double>(s.output->safety.pushed_task); },
         [task_names](double v) {
           const int k = static_cast<int>(v);
           return k >= 0 && k < static_cast<int>(task_names.size()) ? task_names[static_cast<std::size_t>(k)]
                                                                      : std::string("none");
         });
  column(col::kPerceptionAge, [&s] { return s.output->safety.perception_age_s; });
  column(col::kUnknownPoints, [&s] { return static_cast<double>(s.output->safety.unknown_points); });
  log_ = RunLog(names_, text_);
  if (keep_log_) log_.reserveRows(static_cast<std::size_t>(expected_steps));
  solver_us_.reserve(static_cast<std::size_t>(expected_steps));

  // ---- the summary's controller part
  summary.scenario = sc.name;
  summary.duration_s = sc.duration_s;
  summary.control_rate_hz = sc.control_rate_hz;
  summary.perception_rate_hz = sc.perceptionRateHz();
  int k = 0;
  for (const auto& level : sc.controller.levels)
    for (const auto& tc : level.tasks) {
      TaskActivity a;
      a.name = ctrl.task(k).name();
      a.type = std::string(taskTypeName(tc));
      a.level = ctrl.taskLevel(k);
      a.set_based = ctrl.task(k).isSetBased();
      if (a.set_based) {
        const Thresholds& th = ctrl.task(k).thresholds();
        a.physical_lower = th.physical_lower;
        a.safety_lower = th.safety_lower;
        a.safety_upper = th.safety_upper;
        a.physical_upper = th.physical_upper;
        a.epsilon = th.epsilon;
      } else {
        a.physical_lower = a.safety_lower = a.safety_upper = a.physical_upper = a.epsilon = kNaN;
      }
      summary.tasks.push_back(a);
      ++k;
    }
  for (const auto& level : sc.controller.levels) summary.levels.push_back({level.name});
}

void Recorder::record(const StepRecord& step, RunSummary& summary) {
  step_ = step;
  solver_us_.push_back(step.solver_us);
  const ControlOutput& out = *step.output;
  for (int k = 0; k < ctrl_.numTasks(); ++k) {
    const TaskDiagnostics& d = out.tasks[static_cast<std::size_t>(k)];
    TaskActivity& a = summary.tasks[static_cast<std::size_t>(k)];
    // Equality tasks are solved every step (active); set-based ones while inserted.
    if (d.active) {
      ++a.steps_active;
      if (!a.first_active_s) a.first_active_s = step.t_s;
    }
  }
  for (std::size_t l = 0; l < summary.levels.size(); ++l) {
    const LevelDiagnostics& d = out.levels[l];
    LevelScaleSummary& ls = summary.levels[l];
    if (d.scale >= 1.0) continue;
    ++ls.scaled_steps;
    ls.change_steps += d.scaled_change ? 1 : 0;
    ls.min_scale = std::min(ls.min_scale, d.scale);
    ls.scale_sum += d.scale;
  }
  if (out.stall.stalled) {
    StallSummary& st = summary.stall;
    ++st.steps;
    st.longest_s = std::max(st.longest_s, out.stall.starved_s);
    if (!st.first_s) {
      st.first_s = step.t_s;
      st.first_task = ctrl_.task(out.stall.task).name();
      if (out.stall.holding_task >= 0) st.first_holding_task = ctrl_.task(out.stall.holding_task).name();
    }
  }
  for (std::size_t i = 0; i < perceived_m_.size(); ++i) {
    const ObstacleInput& o = step.obstacles[i];
    perceived_m_[i] = o.valid ? (o.p_B_obstacle - step.p_B_control_points[i]).norm() : kInf;
    ControlPointSummary& cs = summary.control_points[i];
    if (perceived_m_[i] < cs.min_distance_m) {
      cs.min_distance_m = perceived_m_[i];
      cs.min_distance_at_s = step.t_s;
    }
  }
  if (!keep_log_) return;
  double* row = log_.appendRow();
  for (std::size_t c = 0; c < values_.size(); ++c) row[c] = values_[c]();
}

}  // namespace setik::sim
