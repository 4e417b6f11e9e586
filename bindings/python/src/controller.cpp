// Python bindings: the control loop — ControlInput/ControlOutput (NumPy views of their C++
// buffers), Controller.update, SafetySupervisor.
#include <array>
#include <cmath>

#include "common.hpp"
#include "setik/control/controller.hpp"
#include "setik/control/safety_supervisor.hpp"

namespace setik::python {

namespace {

// A list-like view of a std::vector member of a bound object (`owner`, kept alive): indexing
// gives the element itself (not a copy); the vector's size is fixed.
template <class T>
struct ListView {
  py::object owner;
  std::vector<T>* items;
};

template <class T>
T& itemAt(ListView<T>& l, py::ssize_t i) {
  const auto n = static_cast<py::ssize_t>(l.items->size());
  if (i < 0) i += n;
  if (i < 0 || i >= n) throw py::index_error("index " + std::to_string(i) + " out of range (" + std::to_string(n) + " items)");
  return (*l.items)[static_cast<std::size_t>(i)];
}

template <class T>
py::class_<ListView<T>> bindListView(py::module_& m, const char* name, const char* doc) {
  return py::class_<ListView<T>>(m, name, doc)
      .def("__len__", [](const ListView<T>& l) { return l.items->size(); })
      .def("__getitem__", &itemAt<T>, py::return_value_policy::reference_internal, py::arg("index"),
           "The element itself (changes to it are changes of the owner).");
}

template <class T, class Owner>
auto listProperty(std::vector<T> Owner::*member) {
  return [member](py::object self) { return ListView<T>{self, &(self.cast<Owner&>().*member)}; };
}

// The Status values as Python objects made once: update() returns one of them without creating
// a new Python object per cycle.
py::handle statusObject(Status s) {
  static const std::array<PyObject*, 6> objects = [] {
    std::array<PyObject*, 6> o{};
    for (int i = 0; i < 6; ++i) o[static_cast<std::size_t>(i)] = py::cast(static_cast<Status>(i)).release().ptr();
    return o;  // owned for the life of the process (never decremented at exit)
  }();
  return objects[static_cast<std::size_t>(s)];
}

py::object statusResult(Status s) { return py::reinterpret_borrow<py::object>(statusObject(s)); }

// A view of a VectorXd member (its size never changes after make_input/make_output); assigning
// copies into it with a size check, so earlier views stay valid.
template <class Owner>
void vectorView(py::class_<Owner>& cls, const char* name, Eigen::VectorXd Owner::*member, const char* doc,
                bool writable) {
  const std::string source = py::str(cls.attr("__name__"));
  if (writable)
    cls.def_property(
        name, [member](Owner& o) -> Eigen::VectorXd& { return o.*member; },
        [member, source, field = std::string(name)](Owner& o, py::handle v) { assignInPlace(o.*member, v, source, field); },
        doc);
  else
    cls.def_property_readonly(name, [member](const Owner& o) -> const Eigen::VectorXd& { return o.*member; }, doc);
}

// A task index from Python, checked (the C++ accessors do not check).
int taskArg(const Controller& c, int index) {
  if (index < 0 || index >= c.numTasks())
    throw Error("Controller", "index", "task index " + std::to_string(index) + " is not in 0.." +
                                           std::to_string(c.numTasks() - 1));
  return index;
}

struct Supervised {
  SafetySupervisor supervisor;
  Controller* controller;  // kept alive by the Python object (keep_alive)
};

constexpr const char* kControllerDoc = R"doc(
The set-based task-priority controller: every update() turns the joint state, the goals and the
obstacle points into a joint-velocity command.

    model = setik.RobotModel.from_urdf_file("robots/j2s7s300.urdf")
    ctrl = setik.Controller(model, setik.paper_case_study_2(model))   # validates; setik.Error
    inp, out = ctrl.make_input(), ctrl.make_output()                   # sized once
    q, qdot = inp.q, out.qdot            # NumPy views of the C++ buffers: take them once
    q[:] = [4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88]                  # [rad]
    inp.goals[ctrl.task_index("ee_position")].desired[:] = [0.3, -0.2, 0.5]   # [m, base frame]
    for k in range(500):
        inp.time_s = 0.01 * k                                          # [s]
        inp.set_obstacle(0, [0.6, 0.6, 0.3], valid=True, stamp_s=inp.time_s)   # O_0 [m, base frame]
        if ctrl.update(inp, out) != setik.Status.Ok:
            break                                                      # out.qdot is zero
        q += 0.01 * qdot                                               # [rad/s] * [s]

update() writes into `out` in place and allocates nothing in C++: a Python loop costs the
call and the NumPy arithmetic only. Frames: every position is in the base frame B of the
model; q [rad|m], qdot [rad/s|m/s]. Wrong sizes, NaN/Inf in q or a goal give
Status.InvalidInput and a zero command (as in C++), not an exception.)doc";

void bindIo(py::module_& m) {
  py::enum_<Status>(m, "Status", "Status of one control cycle; anything but Ok means a zero (or stopping) command.")
      .value("Ok", Status::Ok)
      .value("InvalidInput", Status::InvalidInput, "wrong sizes, NaN/Inf in q or a goal")
      .value("NonFiniteResult", Status::NonFiniteResult, "the solver produced NaN/Inf")
      .value("StateJump", Status::StateJump, "q moved farther than the velocity limits allow (SafetySupervisor)")
      .value("PerceptionStale", Status::PerceptionStale, "no fresh obstacle data (SafetySupervisor)")
      .value("Stopping", Status::Stopping, "stopping on request, unknown space or an obstacle inside σ_m");
  statusObject(Status::Ok);  // make the cached objects now, with the enum registered

  py::class_<ObstacleInput> ob(m, "ObstacleInput", R"doc(
The closest obstacle point of one control point, base frame B; held between depth frames.)doc");
  Fields<ObstacleInput>(ob)
      .vec3("p_B_obstacle", &ObstacleInput::p_B_obstacle, "O_i [m, base frame] (a writable view).")
      .field("valid", &ObstacleInput::valid, "False: nothing within the surveillance region (task out of its zone).")
      .field("stamp_s", &ObstacleInput::stamp_s, "Capture time of the depth frame it came from [s].")
      .field("unknown", &ObstacleInput::unknown,
             "Perception could not see the point's surroundings (treated as occupied by the SafetySupervisor).")
      .finish();

  py::class_<TaskGoal> goal(m, "TaskGoal", "The per-cycle goal of one task (layout per task type; empty: no goal).");
  vectorView(goal, "desired", &TaskGoal::desired, "σ_d: a writable view (size fixed by the task type).", true);
  vectorView(goal, "velocity", &TaskGoal::velocity, "σ̇_d, feed-forward task velocity: a writable view (size dim).",
             true);

  bindListView<ObstacleInput>(m, "ObstacleInputList",
                              "ControlInput.obstacles: Controller.obstacle_ranks ObstacleInputs per control point, "
                              "slot Controller.obstacle_slot(point, rank).")
      .def(
          "__setitem__",
          [](ListView<ObstacleInput>& l, py::ssize_t i, const ObstacleInput& v) { itemAt(l, i) = v; },
          py::arg("index"), py::arg("value"), "Replace one obstacle input.");
  bindListView<TaskGoal>(m, "TaskGoalList", "ControlInput.goals: one TaskGoal per task (index = Controller.task_index).");
  bindListView<TaskDiagnostics>(m, "TaskDiagnosticsList", "ControlOutput.tasks: one TaskDiagnostics per task.");
  bindListView<LevelDiagnostics>(m, "LevelDiagnosticsList", "ControlOutput.levels: one LevelDiagnostics per level.");

  py::class_<ControlInput> in(m, "ControlInput", R"doc(
The input of one control cycle; get it from Controller.make_input() (sized once) and fill it in
place every cycle. q, qdot_measured and goals[i].desired are writable NumPy views of the C++
buffers; assigning to them copies (the size is fixed).)doc");
  in.def_readwrite("time_s", &ControlInput::time_s, "Time of the cycle [s].")
      .def_readwrite("has_qdot_measured", &ControlInput::has_qdot_measured, "Use qdot_measured (False).")
      .def_property_readonly("obstacles", listProperty(&ControlInput::obstacles),
                             "num_control_points × obstacle_ranks ObstacleInputs (base frame), rank-major: slot\n"
                             "point + rank × num_control_points (Controller.obstacle_slot); the first\n"
                             "num_control_points are each point's nearest (perception's).")
      .def_property_readonly("goals", listProperty(&ControlInput::goals),
                             "One TaskGoal per task, index = Controller.task_index(name); initialised to the "
                             "config's defaults.")
      .def(
          "set_obstacle",
          [](ControlInput& self, py::ssize_t i, py::handle p_B, bool valid, py::object stamp_s, bool unknown) {
            ListView<ObstacleInput> l{py::none(), &self.obstacles};
            ObstacleInput& o = itemAt(l, i);
            o.p_B_obstacle = vec3Arg(p_B, "ControlInput.set_obstacle", "p_B", false);
            o.valid = valid;
            o.stamp_s = stamp_s.is_none() ? self.time_s : stamp_s.cast<double>();
            o.unknown = unknown;
          },
          py::arg("index"), py::arg("p_B"), py::arg("valid") = true, py::arg("stamp_s") = py::none(),
          py::arg("unknown") = false,
          "Set obstacle slot `index` (control point `index`'s nearest point, or Controller.obstacle_slot(point,\n"
          "rank)) to p_B [m, base frame]; stamp_s [s] defaults to the input's time_s.");
  vectorView(in, "q", &ControlInput::q, "Joint positions [rad|m], size dof (a writable view).", true);
  vectorView(in, "qdot_measured", &ControlInput::qdot_measured,
             "Measured joint velocities [rad/s|m/s], used if has_qdot_measured (a writable view).", true);

  py::class_<TaskDiagnostics>(m, "TaskDiagnostics", "What one task did this cycle.")
      .def_readonly("value", &TaskDiagnostics::value, "σ for scalar tasks, ‖σ‖ for vector tasks.")
      .def_readonly("error_norm", &TaskDiagnostics::error_norm, "‖σ̃‖ (set-based: distance to the safety threshold).")
      .def_readonly("in_zone", &TaskDiagnostics::in_zone, "Set-based: beyond an activation threshold.")
      .def_readonly("side", &TaskDiagnostics::side, "ZoneSide of the zone.")
      .def_readonly("inserted", &TaskDiagnostics::inserted, "Set-based: inserted into the hierarchy this cycle.")
      .def_readonly("active", &TaskDiagnostics::active, "Its rows were solved (equality tasks: always).")
      .def_readonly("velocity", &TaskDiagnostics::velocity, "J q̇ of the final command (‖J q̇‖ for vector tasks).")
      .def_readonly("value_rate", &TaskDiagnostics::value_rate, "Set-based, in zone: ∂σ/∂t of the set (< 0: approaching).")
      .def_readonly("push_rate", &TaskDiagnostics::push_rate,
                    "Set-based, inserted: how much faster than its reference a higher level drives it toward its "
                    "invalid side (≥ 0) [σ units/s].")
      .def_readonly("pushed", &TaskDiagnostics::pushed, "push_rate above the validity tolerance.");
  py::class_<LevelDiagnostics>(m, "LevelDiagnostics", "One priority level's solve.")
      .def_readonly("rows", &LevelDiagnostics::rows, "Rows solved at this level.")
      .def_readonly("damping", &LevelDiagnostics::damping, "Damping λ used.")
      .def_readonly("s_min", &LevelDiagnostics::s_min, "Smallest singular value of the (projected) Jacobian.")
      .def_readonly("rank", &LevelDiagnostics::rank, "Numerical rank.")
      .def_readonly("scale", &LevelDiagnostics::scale,
                    "Joint box: the fraction of its task velocity the level got (1: all of it).")
      .def_readonly("saturated", &LevelDiagnostics::saturated, "Joint box: joints held at a bound for this level.")
      .def_readonly("scaled_change", &LevelDiagnostics::scaled_change,
                    "Joint box: the level's velocity change was scaled (J Δ = s (v − c)), not its task velocity.");
  py::class_<StallDiagnostics>(m, "StallDiagnostics", "An equality task that makes no progress (SolverConfig.stall_*).")
      .def_readonly("stalled", &StallDiagnostics::stalled, "Starved for stall_time_s or longer.")
      .def_readonly("task", &StallDiagnostics::task, "The highest-priority starved equality task (-1: none).")
      .def_readonly("starved_s", &StallDiagnostics::starved_s, "How long it has been starved [s].")
      .def_readonly("holding_task", &StallDiagnostics::holding_task,
                    "The highest-priority set-based task inserted above it (-1: none).");

  py::enum_<SafetyState>(m, "SafetyState", "State of the SafetySupervisor.")
      .value("Normal", SafetyState::Normal)
      .value("Stopping", SafetyState::Stopping)
      .value("Holding", SafetyState::Holding)
      .value("Resuming", SafetyState::Resuming)
      .value("Refused", SafetyState::Refused)
      .value("Waiting", SafetyState::Waiting);
  py::module_ reasons = m.def_submodule("safety_reason", "Bits of SafetyDiagnostics.reasons.");
  reasons.attr("NONE") = safety_reason::kNone;
  reasons.attr("PERCEPTION_STALE") = safety_reason::kPerceptionStale;
  reasons.attr("OBSTACLE_UNKNOWN") = safety_reason::kObstacleUnknown;
  reasons.attr("STATE_NON_FINITE") = safety_reason::kStateNonFinite;
  reasons.attr("STATE_JUMP") = safety_reason::kStateJump;
  reasons.attr("CONTROLLER_ERROR") = safety_reason::kControllerError;
  reasons.attr("OBSTACLE_NON_FINITE") = safety_reason::kObstacleNonFinite;
  reasons.attr("STOP_REQUESTED") = safety_reason::kStopRequested;
  reasons.attr("OBSTACLE_INSIDE") = safety_reason::kObstacleInside;
  reasons.def("to_string", &reasonsToString, py::arg("reasons"), "'perception_stale|obstacle_unknown'; 'none' for 0.");

  py::class_<SafetyDiagnostics>(m, "SafetyDiagnostics", "What the SafetySupervisor did this cycle and why.")
      .def_readonly("state", &SafetyDiagnostics::state, "SafetyState.")
      .def_readonly("reasons", &SafetyDiagnostics::reasons, "Bit set of setik.safety_reason values.")
      .def_property_readonly(
          "reason_names", [](const SafetyDiagnostics& d) { return reasonsToString(d.reasons); },
          "The reasons as text.")
      .def_readonly("perception_age_s", &SafetyDiagnostics::perception_age_s, "Input time − newest obstacle stamp [s].")
      .def_readonly("unknown_points", &SafetyDiagnostics::unknown_points, "Control points of unknown surroundings.")
      .def_readonly("first_unknown_point", &SafetyDiagnostics::first_unknown_point, "First of them (-1: none).")
      .def_readonly("speed_envelope_rad_s", &SafetyDiagnostics::speed_envelope_rad_s, "‖q̇‖∞ allowed while stopping/resuming [rad/s].")
      .def_readonly("jump_ratio", &SafetyDiagnostics::jump_ratio, "max |Δq_j| / allowed_j since the last accepted state.")
      .def_readonly("worst_joint_jump", &SafetyDiagnostics::worst_joint_jump, "The joint of jump_ratio.");

  py::class_<ControlOutput> out(m, "ControlOutput", R"doc(
The output of one control cycle; get it from Controller.make_output() once. Controller.update
writes into it in place: qdot is a read-only NumPy view of the command buffer.)doc");
  vectorView(out, "qdot", &ControlOutput::qdot, "Joint-velocity command [rad/s|m/s], size dof (read-only view).", false);
  out.def_readonly("status", &ControlOutput::status, "Status of the last cycle.")
      .def_readonly("velocity_scale", &ControlOutput::velocity_scale, "Uniform scale applied for the velocity limits.")
      .def_readonly("hierarchy_solves", &ControlOutput::hierarchy_solves, "Hierarchy solves this cycle.")
      .def_readonly("pushed_tasks", &ControlOutput::pushed_tasks, "Inserted tasks a higher level drives the wrong way.")
      .def_readonly("zone_tasks", &ControlOutput::zone_tasks, "Set-based tasks in their zone (k).")
      .def_readonly("inserted_tasks", &ControlOutput::inserted_tasks, "Of those, inserted.")
      .def_readonly("mode_used", &ControlOutput::mode_used, "ActivationMode actually used.")
      .def_readonly("valid", &ControlOutput::valid, "The validity rule holds.")
      .def_property_readonly("tasks", listProperty(&ControlOutput::tasks), "TaskDiagnostics per task index.")
      .def_property_readonly("levels", listProperty(&ControlOutput::levels), "LevelDiagnostics per level.")
      .def_readonly("stall", &ControlOutput::stall, "StallDiagnostics of this cycle.")
      .def_readonly("safety", &ControlOutput::safety, "SafetyDiagnostics (filled by SafetySupervisor.update).");
}

void bindControllerClass(py::module_& m) {
  py::class_<Controller>(m, "Controller", kControllerDoc)
      .def(py::init([](std::shared_ptr<RobotModel> model, ControllerConfig config) {
             return std::make_unique<Controller>(std::move(model), std::move(config));
           }),
           py::arg("model"), py::arg("config"), "Build the tasks from `config`; raises setik.Error naming the bad field.")
      .def_property_readonly(
          "config", [](const Controller& c) { return ControllerConfig(c.config()); }, "The ControllerConfig (a copy).")
      .def_property_readonly("dof", &Controller::dof, "Joints (size of q).")
      .def_property_readonly("num_levels", &Controller::numLevels, "Priority levels.")
      .def_property_readonly("num_tasks", &Controller::numTasks, "Tasks over all levels.")
      .def_property_readonly("num_control_points", &Controller::numControlPoints, "Control points (obstacle inputs).")
      .def_property_readonly("obstacle_ranks", &Controller::obstacleRanks,
                             "Obstacle points per control point in ControlInput.obstacles (1 + the largest rank).")
      .def("obstacle_slot", &Controller::obstacleSlot, py::arg("control_point"), py::arg("rank") = 0,
           "Index in ControlInput.obstacles of a control point's obstacle point of `rank`: point + rank ×\n"
           "num_control_points; raises setik.Error when out of range.")
      .def_property_readonly(
          "task_names",
          [](const Controller& c) {
            std::vector<std::string> n;
            for (int i = 0; i < c.numTasks(); ++i) n.push_back(c.task(i).name());
            return n;
          },
          "Task names in task-index order.")
      .def("task_index", &Controller::taskIndex, py::arg("name"), "Index of a task; raises setik.Error listing the names.")
      .def("find_task", &Controller::findTask, py::arg("name"), "Index of a task, or None.")
      .def(
          "task_level", [](const Controller& c, int i) { return c.taskLevel(taskArg(c, i)); }, py::arg("index"),
          "Priority level of task `index` (0 = highest).")
      .def(
          "task_dim", [](const Controller& c, int i) { return c.task(taskArg(c, i)).dim(); }, py::arg("index"),
          "Rows of task `index`'s σ and J.")
      .def(
          "task_is_set_based", [](const Controller& c, int i) { return c.task(taskArg(c, i)).isSetBased(); }, py::arg("index"),
          "Whether task `index` is set-based (an inequality).")
      .def(
          "task_thresholds",
          [](const Controller& c, int i) -> py::object {
            if (!c.task(taskArg(c, i)).isSetBased()) return py::none();
            return py::cast(c.task(i).thresholds());
          },
          py::arg("index"), "Thresholds of a set-based task (None for equality tasks).")
      .def_property_readonly("velocity_limits", &Controller::velocityLimits, "Joint velocity limits in use [rad/s|m/s].")
      .def("make_input", &Controller::makeInput,
           "A ControlInput sized for this controller: q = 0, goals = the config's defaults, obstacles invalid.")
      .def("make_output", &Controller::makeOutput, "A ControlOutput sized for this controller.")
      .def(
          "update",
          [](Controller& c, const ControlInput& in, ControlOutput& out) { return statusResult(c.update(in, out)); },
          py::arg("input"), py::arg("output"),
          "One control cycle: kinematics, task values, set-based activation, hierarchy solve,\n"
          "velocity-limit scaling; writes out.qdot [rad/s|m/s] and the diagnostics in place and\n"
          "returns the Status. No allocation in C++.")
      .def(
          "update_with_inserted",
          [](Controller& c, const ControlInput& in, py::handle inserted, ControlOutput& out) {
            const Eigen::VectorXd v = vectorArg(inserted, "Controller.update_with_inserted", "inserted", c.numTasks());
            std::vector<char> mask(static_cast<std::size_t>(c.numTasks()));
            for (int i = 0; i < c.numTasks(); ++i) mask[static_cast<std::size_t>(i)] = v[i] != 0.0;
            return statusResult(c.updateWithInserted(in, mask, out));
          },
          py::arg("input"), py::arg("inserted"), py::arg("output"),
          "The same cycle with a forced set of inserted zone tasks (inserted[i] for task i; tasks not\n"
          "in their zone are ignored); out.valid tells whether the validity rule holds. For analysis.")
      .def("reset", &Controller::reset, "Forget the warm start (the previous cycle's inserted set).")
      .def("__repr__", [](const Controller& c) {
        return "<Controller " + std::to_string(c.numLevels()) + " levels, " + std::to_string(c.numTasks()) + " tasks>";
      });
}

void bindSafety(py::module_& m) {
  py::class_<SafetyConfig> sc(m, "SafetyConfig", "Fault handling of the SafetySupervisor (docs/safety.md).");
  Fields<SafetyConfig>(sc).all().finish();
  sc.def("validate", &SafetyConfig::validate, py::arg("source") = "safety config", "Raise setik.Error on a bad value.");

  py::class_<Supervised>(m, "SafetySupervisor", R"doc(
Fault handling around a Controller: refuses NaN/Inf or jumping joint states, stops with bounded
deceleration on stale or unknown perception or an obstacle inside σ_m, resumes with bounded
acceleration. Use safety.update(inp, out) instead of controller.update(inp, out); out.qdot is
always finite and out.safety says what happened. No allocation in C++ per cycle.)doc")
      .def(py::init([](Controller& c, const SafetyConfig& config) {
             return std::make_unique<Supervised>(Supervised{SafetySupervisor(c, config), &c});
           }),
           py::keep_alive<1, 2>(), py::arg("controller"), py::arg("config") = SafetyConfig{},
           "Supervise `controller` (kept alive); raises setik.Error for a bad config.")
      .def(
          "update",
          [](Supervised& s, const ControlInput& in, ControlOutput& out) {
            return statusResult(s.supervisor.update(*s.controller, in, out));
          },
          py::arg("input"), py::arg("output"), "One supervised cycle of the controller; returns the Status.")
      .def(
          "request_stop", [](Supervised& s, bool on) { s.supervisor.requestStop(on); }, py::arg("on"),
          "Operator stop: while on, stop with bounded deceleration and hold (Status.Stopping).")
      .def(
          "reset", [](Supervised& s) { s.supervisor.reset(); }, "Forget the accepted state and the last command.")
      .def_property_readonly(
          "controller", [](const Supervised& s) { return py::cast(s.controller, py::return_value_policy::reference); },
          "The supervised Controller.")
      .def_property_readonly(
          "config", [](const Supervised& s) { return s.supervisor.config(); }, "The SafetyConfig.")
      .def_property_readonly(
          "state", [](const Supervised& s) { return s.supervisor.state(); }, "The current SafetyState.")
      .def_property_readonly(
          "last_command", [](const Supervised& s) { return Eigen::VectorXd(s.supervisor.lastCommand()); },
          "The last command sent [rad/s|m/s] (a copy).");
}

}  // namespace

void bindController(py::module_& m) {
  bindIo(m);
  bindControllerClass(m);
  bindSafety(m);
}

}  // namespace setik::python
