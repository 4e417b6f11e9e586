// Python bindings: the task config structs (every type of task_registry.hpp), LevelConfig,
// SolverConfig, ControllerConfig (from Python objects, YAML text/files or a dict) and the
// paper's hierarchies.
#include "common.hpp"
#include "setik/control/config.hpp"
#include "setik/control/config_yaml.hpp"
#include "setik/control/paper_hierarchies.hpp"
#include "setik/tasks/task_registry.hpp"

namespace setik::python {

namespace {

// The Python names of the task config classes, in registry order (for error messages).
template <class... Config>
std::string configClassNames(std::variant<Config...>*) {
  std::string s;
  ((s += (s.empty() ? "" : ", ") + std::string(py::str(py::type::of<Config>().attr("__name__")))), ...);
  return s;
}

std::vector<TaskConfig> taskList(py::handle value, const std::string& field) {
  if (!py::isinstance<py::sequence>(value) || py::isinstance<py::str>(value))
    throw Error("LevelConfig", field, "expected a list of task configs, got " + std::string(py::repr(value)));
  std::vector<TaskConfig> tasks;
  const auto seq = py::reinterpret_borrow<py::sequence>(value);
  for (std::size_t i = 0; i < seq.size(); ++i) {
    try {
      tasks.push_back(seq[i].cast<TaskConfig>());
    } catch (py::cast_error&) {
      throw Error("LevelConfig", field + "[" + std::to_string(i) + "]",
                  "expected a task config (" + configClassNames(static_cast<TaskConfig*>(nullptr)) + "), got " +
                      std::string(py::repr(seq[i])));
    }
  }
  return tasks;
}

// A task config class: its YAML type name, its fields (from its field list, each with its doc
// and default), the keyword constructor.
template <class C>
void bindTaskConfig(py::module_& m, const char* name, const char* doc) {
  py::class_<C> cls(m, name, doc);
  cls.def_property_readonly_static(
      "type_name", [](py::object) { return std::string(C::kType); }, "The YAML `type:` of this task type.");
  Fields<C>(cls).all().finish();
}

void bindTasks(py::module_& m) {
  py::enum_<GradientMethod>(m, "GradientMethod", "Gradient of the manipulability measure.")
      .value("Analytic", GradientMethod::Analytic)
      .value("FiniteDifference", GradientMethod::FiniteDifference);
  bindTaskConfig<PositionTaskConfig>(m, "PositionTaskConfig", R"doc(
Position of a link point, equality task (3 rows): σ = p_B [m, base frame], J = J_pos.
Goal (ControlInput.goals[i].desired): x, y, z [m, B]. YAML type 'position'.)doc");
  bindTaskConfig<OrientationTaskConfig>(m, "OrientationTaskConfig", R"doc(
Orientation of a link frame, equality task (3 rows): error = angle-axis of R_d R_Eᵀ (base frame),
J = J_rot. Goal: quaternion w, x, y, z. YAML type 'orientation'.)doc");
  bindTaskConfig<PoseTaskConfig>(m, "PoseTaskConfig", R"doc(
Position and orientation stacked, equality task (6 rows). Goal: x, y, z [m], w, qx, qy, qz.
YAML type 'pose'.)doc");
  bindTaskConfig<PostureTaskConfig>(m, "PostureTaskConfig", R"doc(
Joint posture, equality task (dof rows): σ = q, J = I. Goal: q [rad|m]. YAML type 'posture'.)doc");
  bindTaskConfig<JointLimitTaskConfig>(m, "JointLimitTaskConfig", R"doc(
Joint limit, set-based, two-sided (1 row): σ = q_j. Thresholds from the URDF limits:
σ_s = limit ∓ safety_margin_rad, activation σ_s ± epsilon_rad. YAML type 'joint_limit'.)doc");
  bindTaskConfig<WallTaskConfig>(m, "WallTaskConfig", R"doc(
Virtual wall, set-based, lower bound (1 row): σ = nᵀ(p − c) [m] for a link point p, plane
through point_B with unit normal normal_B into the allowed side (base frame). YAML type 'wall'.)doc");
  bindTaskConfig<ObstacleTaskConfig>(m, "ObstacleTaskConfig", R"doc(
Obstacle avoidance at a control point P, set-based, lower bound (1 row): σ = ‖O − P‖ [m] with
O = ControlInput.obstacles[Controller.obstacle_slot(control point, rank)].p_B_obstacle (base
frame); an invalid obstacle puts the task out of its zone. Rank 0 is the nearest point (the one
perception fills); higher ranks are further points given through the API. YAML type 'obstacle'
(`points: k` gives ranks 0 … k−1).)doc");
  bindTaskConfig<ManipulabilityTaskConfig>(m, "ManipulabilityTaskConfig", R"doc(
Manipulability lower bound, set-based (1 row): w = sqrt(det(J Jᵀ)) of a link's Jacobian (6 x n,
or 3 x n with position_only). YAML type 'manipulability'.)doc");
  bindTaskConfig<FieldOfViewTaskConfig>(m, "FieldOfViewTaskConfig", R"doc(
Field of view, set-based, upper bound (1 row): θ [rad] between a tool axis and the direction to
a target point. Goal: target x, y, z [m, B]. YAML type 'field_of_view'.)doc");
  bindTaskConfig<AxisAlignmentTaskConfig>(m, "AxisAlignmentTaskConfig", R"doc(
Axis alignment, equality task (2 rows): a link's body axis a = R_B_link axis_link points along a
direction d of the base frame, the rotation about a left free. Error: the rotation vector θ k
taking a onto d in a basis u, v of the plane ⟂ a; J = [uᵀ; vᵀ] J_rot. Goal: d x, y, z (B,
normalised; a zero vector keeps the last direction). YAML type 'axis_alignment'.)doc");
  m.def(
      "task_type_names",
      [] { return namesOf(taskTypeNames(), [](std::string_view s) { return s; }); },
      "Every name a YAML task `type:` may take (types and aliases), in registry order.");
}

void bindSolver(py::module_& m) {
  py::enum_<LimitMode>(m, "LimitMode", "How the joint box (velocity, position, acceleration limits) is met.")
      .value("Sns", LimitMode::Sns, "saturation in the null space, level by level in priority order")
      .value("UniformScaling", LimitMode::UniformScaling, "one scale of the whole command (velocity limits only)");
  py::enum_<Composition>(m, "Composition", "How the priority levels are composed.")
      .value("NullSpace", Composition::NullSpace, "NSB: q̇ = q̇_1 + N_1 q̇_2 + … (the paper's)")
      .value("Recursive", Composition::Recursive, "q̇_k = q̇_{k−1} + (J_k N_{k−1})^# (r_k − J_k q̇_{k−1})");
  py::enum_<ActivationMode>(m, "ActivationMode", "How the inserted set-based tasks are chosen each cycle.")
      .value("Exhaustive", ActivationMode::Exhaustive, "2^k combinations, fewest insertions first")
      .value("Bounded", ActivationMode::Bounded, "warm-started active set, at most 2k+1 solves");
  py::enum_<ZoneSide>(m, "ZoneSide", "Which side of its valid set a set-based task is on.")
      .value("None_", ZoneSide::None, "not in a zone (C++ ZoneSide::None)")
      .value("Lower", ZoneSide::Lower)
      .value("Upper", ZoneSide::Upper);

  py::class_<SolverConfig> sc(m, "SolverConfig", "Options of the set-based task-priority solver (docs/cpp-api.md, Tasks and options).");
  Fields<SolverConfig>(sc).all().finish();
  sc.def("validate", &SolverConfig::validate, py::arg("source") = "SolverConfig", py::arg("field") = "solver",
         "Raise setik.Error on the first bad value.");

  py::class_<Thresholds> th(m, "Thresholds", R"doc(
Thresholds of a scalar set-based task, ordered σ_m < σ_s,l < σ_a,l ≤ … ≤ σ_a,u < σ_s,u < σ_M with
σ_a = σ_s ± epsilon; a one-sided task has ±inf on the other side.)doc");
  Fields<Thresholds>(th).all().finish();
  th.def_property_readonly("activation_lower", &Thresholds::activationLower, "σ_a,l = σ_s,l + ε")
      .def_property_readonly("activation_upper", &Thresholds::activationUpper, "σ_a,u = σ_s,u − ε");
}

void bindControllerConfig(py::module_& m) {
  py::class_<LevelConfig> lc(m, "LevelConfig", "One priority level: a name and its tasks (priority within the level: list order).");
  Fields<LevelConfig>(lc)
      .all()
      .property(
          "tasks", [](const LevelConfig& l) { return l.tasks; },
          [](LevelConfig& l, py::handle v) { l.tasks = taskList(v, "tasks"); },
          "List of task configs (PositionTaskConfig, ObstacleTaskConfig, ...). Reading gives a copy:\n"
          "assign the whole list to change it.")
      .finish();
  lc.def(py::init([](const std::string& name, py::handle tasks) {
           LevelConfig l;
           l.name = name;
           l.tasks = taskList(tasks, "tasks");
           return l;
         }),
         py::arg("name"), py::arg("tasks"), "LevelConfig(name, [task configs]).");

  py::class_<ControllerConfig> cc(m, "ControllerConfig", R"doc(
The immutable definition of a controller: control points, the priority levels (highest first)
and the solver options. Build it from Python objects,

    cfg = setik.ControllerConfig(
        control_points=setik.paper_control_points(model),
        levels=[setik.LevelConfig("safety", [setik.ObstacleTaskConfig(control_point="j2s7s300_joint_7")]),
                setik.LevelConfig("operational", [setik.PositionTaskConfig(p_B_desired=[-0.5, 0.4, 0.7])])])

or read it: ControllerConfig.load(path, model) (a scenario file's `controller:` section or a
controller file), from_yaml(text, model), from_dict(dict, model). List fields (control_points,
levels) read as copies: assign whole lists. setik.Controller(model, cfg) validates it.)doc");
  Fields<ControllerConfig>(cc)
      .all()
      .field("control_points", &ControllerConfig::control_points,
             "List of ControlPoint; ControlInput.obstacles[i] belongs to point i.")
      .field("levels", &ControllerConfig::levels, "List of LevelConfig, highest priority first.")
      .field("solver", &ControllerConfig::solver, "SolverConfig (edited in place: cfg.solver.damping = False).")
      .finish();
  cc.def("validate", &ControllerConfig::validate, py::arg("model"),
         "Raise setik.Error(source: levels[1].tasks[0].<field>: reason) on the first problem.")
      .def("resolved_velocity_limits", &ControllerConfig::resolvedVelocityLimits, py::arg("model"),
           "The velocity limits in use: velocity_limits, or the URDF's [rad/s|m/s].")
      .def(
          "task_names",
          [](const ControllerConfig& c, const RobotModel& model) {
            const TaskSetup setup = c.taskSetup(model);
            std::vector<std::string> names;
            for (const LevelConfig& l : c.levels)
              for (const TaskConfig& t : l.tasks) names.push_back(taskName(t, setup));
            return names;
          },
          py::arg("model"), "Names the tasks will carry, in task-index order.")
      .def_static("load", &loadControllerConfig, py::arg("path"), py::arg("model"),
                  "Read a scenario file's `controller:` section, or a file whose top level is that section\n"
                  "(strict: unknown keys and task types are setik.Error naming the file and key path).")
      .def_static(
          "from_yaml",
          [](const std::string& yaml, const RobotModel& model, const std::string& source) {
            return controllerConfigFromYaml(yaml, source, model);
          },
          py::arg("yaml"), py::arg("model"), py::arg("source") = "<yaml>", "The same from YAML text.")
      .def_static(
          "from_dict",
          [](py::handle d, const RobotModel& model, const std::string& source) {
            // JSON is YAML: the dict goes through the same strict reader as the files.
            const std::string text = py::str(py::module_::import("json").attr("dumps")(d));
            return controllerConfigFromYaml(text, source, model);
          },
          py::arg("data"), py::arg("model"), py::arg("source") = "<dict>",
          "The same from a dict with the YAML's keys (e.g. yaml.safe_load of a file).");

  py::class_<PaperHierarchyOptions> po(m, "PaperHierarchyOptions", "Options of paper_case_study_1/2.");
  Fields<PaperHierarchyOptions>(po).all().finish();
  m.def("paper_case_study_1", &paperCaseStudy1, py::arg("model"), py::arg("options") = PaperHierarchyOptions{},
        "The paper's case study 1: (1) limits of joints 2, 4, 6; (2) obstacle avoidance at the three\n"
        "control points; (3) end-effector position. Task names limit_<joint>, obstacle_<joint>, ee_position.");
  m.def("paper_case_study_2", &paperCaseStudy2, py::arg("model"), py::arg("options") = PaperHierarchyOptions{},
        "The paper's case study 2: (1) joint limits 2, 4, 6; (2) six walls (x, y in [-0.5, 0.5],\n"
        "z in [0.2, 0.9] m); (3) obstacle avoidance; (4) end-effector position.");
}

}  // namespace

void bindConfig(py::module_& m) {
  bindTasks(m);
  bindSolver(m);
  bindControllerConfig(m);
}

}  // namespace setik::python
