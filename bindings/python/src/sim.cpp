// Python bindings: scenarios, closed-loop SimulationRun (its log as NumPy views, its summary as
// a dict) and randomized sweeps.
#include <atomic>
#include <exception>

#include "common.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/sim/simulation_run.hpp"
#include "setik/studies/sweep.hpp"

namespace setik::python {

namespace {

using sim::Scenario;
using sim::SimulationRun;

// A SimulationRun that refuses to be used from two Python threads at once (its loop runs with
// the GIL released).
struct PyRun {
  std::unique_ptr<SimulationRun> run;
  std::atomic<bool> busy{false};
};

class BusyGuard {
 public:
  explicit BusyGuard(PyRun& r) : r_(r) {
    if (r_.busy.exchange(true)) throw Error("SimulationRun", "", "is already running in another thread");
  }
  ~BusyGuard() { r_.busy = false; }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  PyRun& r_;
};

// The run, for reading: not while another thread steps it.
const SimulationRun& idle(const PyRun& r) {
  if (r.busy) throw Error("SimulationRun", "", "is running in another thread");
  return *r.run;
}

// Steps a run to its end with the GIL released; every `kStepsPerCheck` steps the GIL is taken
// back to honour Ctrl-C and call `progress(fraction)` (which may read the run).
void runToEnd(PyRun& r, const py::object& progress) {
  constexpr int kStepsPerCheck = 100;
  SimulationRun& run = *r.run;
  const double duration = run.scenario().duration_s;
  bool more = true;
  while (more) {
    {
      BusyGuard busy(r);
      py::gil_scoped_release release;
      for (int i = 0; i < kStepsPerCheck && more; ++i) more = run.step();
    }
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    if (!progress.is_none()) progress(more ? std::min(1.0, run.time() / duration) : 1.0);
  }
  BusyGuard busy(r);
  run.run();  // nothing left to step: finalises the summary
}

// The log as NumPy arrays without copying: once the run is finished its rows no longer change
// and the arrays view the C++ log (kept alive through `owner`); during a run they view a copy
// of the rows so far (the log grows).
py::array logArray(const sim::RunLog& log, py::handle owner, bool finished) {
  const auto rows = static_cast<py::ssize_t>(log.numRows());
  const auto cols = static_cast<py::ssize_t>(log.numColumns());
  const double* data = rows > 0 ? log.row(0) : nullptr;
  const py::ssize_t row_stride = cols * static_cast<py::ssize_t>(sizeof(double));
  if (!finished || rows == 0) {
    py::array_t<double> copy({rows, cols});
    if (rows > 0) std::copy(data, data + rows * cols, copy.mutable_data());
    makeReadOnly(copy);
    return copy;
  }
  py::array a(py::dtype::of<double>(), {rows, cols}, {row_stride, static_cast<py::ssize_t>(sizeof(double))}, data, owner);
  makeReadOnly(a);
  return a;
}

py::dict logColumns(const sim::RunLog& log, const py::array& table) {
  py::dict d;
  const auto rows = static_cast<py::ssize_t>(log.numRows());
  const auto cols = static_cast<py::ssize_t>(log.numColumns());
  const auto* base = static_cast<const double*>(table.data());
  for (py::ssize_t c = 0; c < cols; ++c)
    d[py::str(log.columns()[static_cast<std::size_t>(c)])] = readOnlyView(base + (rows ? c : 0), rows, cols, table);
  return d;
}

void bindScenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario", R"doc(
Everything one closed-loop simulation run needs (robot, initial state, cameras, controller,
goals, scene, people, timing), as read by load_scenario(path). Timing, seed, initial state and
the controller can be changed before a run: sc.duration_s = 10; sc.controller = cfg.)doc")
      .def_readonly("source", &Scenario::source, "The file it came from.")
      .def_readonly("warnings", &Scenario::warnings,
                    "Likely mistakes the loader let through (e.g. a person faster than people walk),\n"
                    "each 'FILE: FIELD: what and the likely cause'.")
      .def_readwrite("name", &Scenario::name, "Name (default: the file's stem).")
      .def_readwrite("description", &Scenario::description, "Free text.")
      .def_property(
          "duration_s", [](const Scenario& s) { return s.duration_s; },
          [](Scenario& s, double v) {  // the scenario loader's ranges
            if (!(v > 0) || v > 36000) throw Error("Scenario", "duration_s", "must be in (0, 36000] s");
            s.duration_s = v;
          },
          "Simulated duration [s], in (0, 36000].")
      .def_property(
          "control_rate_hz", [](const Scenario& s) { return s.control_rate_hz; },
          [](Scenario& s, double v) {
            if (!(v >= 1 && v <= 10000)) throw Error("Scenario", "control_rate_hz", "must be within [1, 10000] Hz");
            s.control_rate_hz = v;
          },
          "Control rate [Hz], in [1, 10000].")
      .def_readwrite("seed", &Scenario::seed, "Seed of the camera noise and random faults.")
      .def_readonly("urdf_path", &Scenario::urdf_path, "The robot's URDF (resolved path).")
      .def_property_readonly(
          "model", [](const Scenario& s) { return std::const_pointer_cast<RobotModel>(s.model); }, "The RobotModel.")
      .def_property(
          "q0", [](const Scenario& s) { return Eigen::VectorXd(s.q0); },
          [](Scenario& s, py::handle v) { s.q0 = vectorArg(v, "Scenario", "q0", s.model->dof(), true); },
          "Initial joint positions [rad|m] (a copy; assign to change).")
      .def_readwrite("controller", &Scenario::controller, "The ControllerConfig (edited in place or assigned).")
      .def_property_readonly("perception_rate_hz", &Scenario::perceptionRateHz, "The fastest camera's rate [Hz].")
      .def_property_readonly(
          "camera_names",
          [](const Scenario& s) { return namesOf(s.cameras, [](const auto& c) { return c.name; }); },
          "Names of the simulated cameras.")
      .def_property_readonly(
          "people_names",
          [](const Scenario& s) { return namesOf(s.people, [](const auto& p) { return p.name(); }); },
          "Names of the simulated people.")
      .def("__repr__", [](const Scenario& s) { return "<Scenario " + s.name + ", " + std::to_string(s.duration_s) + " s>"; });

  m.def("load_scenario", &sim::loadScenario, py::arg("path"),
        "Read a scenario YAML file (docs/simulation.md, Scenario files). Strict: unknown keys, bad values, missing\n"
        "files are setik.Error naming the file, the key path and the reason.");
  m.def("scenario_from_yaml", &sim::loadScenarioFromString, py::arg("yaml"), py::arg("source") = "<yaml>",
        py::arg("base_dir") = ".", "The same from YAML text; relative paths are resolved against base_dir.");
}

void bindRun(py::module_& m) {
  py::class_<PyRun>(m, "SimulationRun", R"doc(
One closed-loop run of a Scenario with all of setik in the loop (simulated Kinect, self-filter,
depth-space distances, controller, arm). Deterministic: the same scenario and seed give the
same run, bit for bit.

    run = setik.SimulationRun(setik.load_scenario("scenarios/case_study_1.yaml"))
    summary = run.run()                       # dict, as DIR/summary.json of `setik run`
    log = run.log                             # {column: 1-D float64 array}, e.g. log["t_s"]

The log columns are those of DIR/log.csv (t_s, status, q_<joint>, qdot_<joint>, ee_x ...,
task_<name>_value/_active, cp_<point>_distance_m ...): positions in the base frame [m], joint
values [rad], times [s]. Code columns (status, safety_state, safety_reasons, safety_pushed_task)
are numbers in run.log and names in log.csv; run.log_text gives the names.)doc")
      .def(py::init([](const Scenario& scenario, int render_threads, bool record_log, bool record_closest_frame) {
             sim::RunOptions o;
             o.render_threads = render_threads;
             o.record_log = record_log;
             o.record_closest_frame = record_closest_frame;
             auto r = std::make_unique<PyRun>();
             r->run = std::make_unique<SimulationRun>(scenario, o);
             return r;
           }),
           py::arg("scenario"), py::arg("render_threads") = 1, py::arg("record_log") = true,
           py::arg("record_closest_frame") = true,
           "Build robot, controller, cameras and perception (raises setik.Error on bad input).\n"
           "render_threads: 1 or 2 threads per camera frame (same result).")
      .def(
          "step",
          [](PyRun& r) {
            BusyGuard busy(r);
            py::gil_scoped_release release;
            return r.run->step();
          },
          "One control period; False once the scenario's duration has been simulated.")
      .def(
          "run",
          [](PyRun& r, py::object progress) {
            runToEnd(r, progress);
            BusyGuard busy(r);
            return parseJson(r.run->summary().toJson());
          },
          py::arg("progress") = py::none(),
          "Step to the end (the GIL is released; Ctrl-C stops it) and return the summary dict.\n"
          "progress: optional callable(fraction in [0, 1]).")
      .def_property_readonly(
          "time_s", [](const PyRun& r) { return idle(r).time(); }, "Simulated time of the next step [s].")
      .def_property_readonly(
          "finished", [](const PyRun& r) { return idle(r).finished(); }, "The whole duration has been simulated.")
      .def_property_readonly(
          "scenario", [](const PyRun& r) { return idle(r).scenario(); }, "The Scenario (a copy).")
      .def_property_readonly(
          "q", [](const PyRun& r) { return Eigen::VectorXd(idle(r).q()); }, "The arm's joint positions now [rad] (a copy).")
      .def_property_readonly(
          "log_columns", [](const PyRun& r) { return idle(r).log().columns(); }, "Names of the log columns.")
      .def_property_readonly(
          "log_array",
          [](py::object self) {
            const SimulationRun& r = idle(self.cast<const PyRun&>());
            return logArray(r.log(), self, r.finished());
          },
          "The log as a read-only (rows, columns) float64 array: a view of the C++ log once the run is\n"
          "finished, a copy of the rows so far before.")
      .def_property_readonly(
          "log",
          [](py::object self) {
            const SimulationRun& r = idle(self.cast<const PyRun&>());
            const py::array table = logArray(r.log(), self, r.finished());
            return logColumns(r.log(), table);
          },
          "The log as {column name: read-only 1-D float64 array}, strided views of log_array (no\n"
          "per-cell Python objects).")
      .def_property_readonly(
          "log_text",
          [](const PyRun& r) {
            const sim::RunLog& log = idle(r).log();
            py::dict d;
            for (int c = 0; c < log.numColumns(); ++c) {
              if (!log.isText(c)) continue;
              py::list cells;
              for (std::size_t row = 0; row < log.numRows(); ++row) cells.append(log.cell(row, c));
              d[py::str(log.columns()[static_cast<std::size_t>(c)])] = cells;
            }
            return d;
          },
          "The code columns as {column name: list of names}, as written to log.csv (e.g. status\n"
          "'ok', safety_reasons 'perception_stale|obstacle_unknown').")
      .def(
          "summary",
          [](PyRun& r) {
            BusyGuard busy(r);
            return parseJson(r.run->summary().toJson());
          },
          "The summary so far as a dict (json.loads of RunSummary::toJson; final after the run).")
      .def(
          "write_log_csv", [](const PyRun& r, const std::string& path) { idle(r).log().writeCsv(path); },
          py::arg("path"), "Write the log as CSV (the log.csv of `setik run`).")
      .def_property_readonly(
          "closest_frame",
          [](const PyRun& r) -> py::object {
            const sim::ClosestFrame& f = idle(r).closestFrame();
            if (!f.valid) return py::none();
            py::dict d;
            d["t_s"] = f.t_s;
            d["camera"] = f.camera;
            d["filtered"] = py::array_t<float>({f.filtered.height, f.filtered.width}, f.filtered.data.data());
            d["robot_mask"] = py::array_t<std::uint8_t>({f.robot_mask.height, f.robot_mask.width}, f.robot_mask.data.data());
            d["names"] = f.names;
            d["distance_m"] = f.distance_m;
            return d;
          },
          "The self-filtered frame of the closest measured approach (dict of copies: t_s, camera,\n"
          "filtered [m] (H, W), robot_mask, names, distance_m per control point), or None.");
}

void bindSweep(py::module_& m) {
  py::class_<sim::SweepOptions> so(m, "SweepOptions", "Options of sweep() (the flags of `setik sweep`).");
  // The schema's fields (schema/studies/sweep.yaml), then the member outside the list.
  Fields<sim::SweepOptions>(so)
      .all()
      .field("threads", &sim::SweepOptions::threads, "Runs in parallel.")
      .finish();
  so.def("validate", &sim::SweepOptions::validate, "Raise setik.Error on a bad value.");

  m.def(
      "sweep",
      [](const Scenario& base, const sim::SweepOptions& options, py::object progress) {
        std::exception_ptr callback_error;
        std::function<void(int, int)> report;
        if (!progress.is_none())
          report = [&](int done, int total) {  // from worker threads, one at a time
            py::gil_scoped_acquire gil;
            if (callback_error) return;
            try {
              progress(done, total);
            } catch (...) {
              callback_error = std::current_exception();
            }
          };
        sim::SweepResult result;
        {
          py::gil_scoped_release release;
          result = sim::runSweep(base, options, report);
        }
        if (callback_error) std::rethrow_exception(callback_error);
        return parseJson(result.toJson());
      },
      py::arg("scenario"), py::arg("options") = sim::SweepOptions{}, py::arg("progress") = py::none(),
      "N randomized variants of a scenario with people (approach speed, paths, targets, noise), run\n"
      "in a thread pool; returns the result dict (the sweep.json of `setik sweep`: runs, violations,\n"
      "min distances [m], per_run ...). progress: optional callable(done, total).");
  m.def(
      "make_variant",
      [](const Scenario& base, const sim::SweepOptions& options, int index) {
        double speed = 0.0;
        Scenario s = sim::makeVariant(base, options, index, &speed);
        return py::make_tuple(std::move(s), speed);
      },
      py::arg("scenario"), py::arg("options"), py::arg("index"),
      "Run `index`'s variant of a sweep: (Scenario, approach speed [m/s]).");
}

}  // namespace

void bindSim(py::module_& m) {
  bindScenario(m);
  bindRun(m);
  bindSweep(m);
}

}  // namespace setik::python
