"""load_scenario / SimulationRun / sweep against `setik run` and `setik sweep` (separate
processes) on the same scenario file: the log to the CSV's 9 significant digits, the summary and
the sweep result exactly (timings aside)."""
import csv as csvlib
import json
import subprocess

import numpy as np
import pytest

import setik
from conftest import JACO, SOURCE_DIR, tool

TIMING = {"wall_time_s", "real_time_factor", "solver_time_us", "perception_time_ms", "render_time_ms"}


@pytest.fixture(scope="module")
def scenario_file(tmp_path_factory):
    """Case study 1 shortened to 3 s (the person stands still; the arm heads for p1)."""
    text = (SOURCE_DIR / "scenarios" / "case_study_1.yaml").read_text()
    text = text.replace("duration_s: 75", "duration_s: 3").replace("../robots/j2s7s300.urdf", JACO)
    path = tmp_path_factory.mktemp("scenario") / "short.yaml"
    path.write_text(text)
    return str(path)


def without(d, keys):
    return {k: v for k, v in d.items() if k not in keys}


def test_run_matches_setik_run(scenario_file, tmp_path):
    subprocess.run([tool("SETIK_CLI"), "run", scenario_file, "--out", str(tmp_path), "--no-plots", "--quiet"],
                   check=True, capture_output=True)
    run = setik.SimulationRun(setik.load_scenario(scenario_file))
    summary = run.run()
    assert run.finished
    with open(tmp_path / "log.csv") as f:
        rows = list(csvlib.reader(f))
    header, cells = rows[0], rows[1:]
    assert header == run.log_columns
    log, text = run.log, run.log_text
    assert list(log) == header and len(cells) == len(log["t_s"]) == 301
    assert set(text) == {"status", "safety_state", "safety_reasons", "safety_pushed_task"}
    for c, name in enumerate(header):
        if name == "solver_us":
            continue  # wall time
        ours = text[name] if name in text else ["nan" if np.isnan(v) else "%.9g" % v for v in log[name]]
        assert ours == [r[c] for r in cells], name
    # At rest until the camera's first frame (its latency), then running normally.
    waiting = [s == "waiting" for s in text["safety_state"]]
    n = waiting.index(False)
    assert n > 0 and not any(waiting[n:]) and text["safety_state"][n] == "normal"
    assert text["status"] == ["perception_stale"] * n + ["ok"] * (len(waiting) - n)
    cli = json.loads((tmp_path / "summary.json").read_text())
    assert without(summary, TIMING) == without(cli, TIMING)
    assert summary["control_steps"] == 301 and summary["scenario"] == "case_study_1"


def test_log_is_a_view_of_the_finished_run(scenario_file):
    run = setik.SimulationRun(setik.load_scenario(scenario_file))
    for _ in range(10):
        assert run.step()
    partial = run.log_array  # during the run: a copy of the rows so far
    assert partial.shape == (10, len(run.log_columns)) and partial.flags.owndata
    run.run()
    table, log = run.log_array, run.log
    assert not table.flags.owndata and not table.flags.writeable
    t = log["t_s"]
    assert np.shares_memory(t, table) and t.strides == (8 * table.shape[1],) and not t.flags.writeable
    np.testing.assert_array_equal(t, table[:, 0])
    np.testing.assert_array_equal(table[:10], partial)
    np.testing.assert_allclose(t, np.arange(table.shape[0]) * 0.01, rtol=0, atol=1e-12)
    assert run.log_array.__array_interface__["data"][0] == table.__array_interface__["data"][0]
    del run  # the arrays keep the run alive
    assert t[-1] == pytest.approx(3.0)
    with pytest.raises(ValueError):
        t[0] = 1.0


def test_scenario_edits(scenario_file, model):
    sc = setik.load_scenario(scenario_file)
    assert sc.model.dof == 7 and sc.camera_names == ["kinect2"] and sc.people_names == ["visitor"]
    sc.duration_s = 0.5
    sc.controller.solver.damping = False
    assert not sc.controller.solver.damping
    cfg = sc.controller
    cfg.levels = cfg.levels[2:]  # only the end-effector task
    sc.controller = cfg
    run = setik.SimulationRun(sc, record_closest_frame=False)
    summary = run.run()
    assert summary["control_steps"] == 51 and [t["name"] for t in summary["tasks"]] == ["ee_position"]
    assert run.closest_frame is None
    with pytest.raises(setik.Error, match="Scenario: q0: has 2 values, expected 7"):
        sc.q0 = [1.0, 2.0]
    with pytest.raises(setik.Error, match=r"Scenario: duration_s: must be in \(0, 36000\] s"):
        sc.duration_s = -1.0
    with pytest.raises(setik.Error, match=r"Scenario: control_rate_hz: must be within \[1, 10000\] Hz"):
        sc.control_rate_hz = 0.0


def test_sweep_matches_setik_sweep(scenario_file, tmp_path):
    subprocess.run([tool("SETIK_CLI"), "sweep", scenario_file, "--out", str(tmp_path), "--runs", "2", "--duration",
                    "1.5", "--threads", "2", "--no-plots", "--quiet"], check=True, capture_output=True)
    cli = json.loads((tmp_path / "sweep.json").read_text())
    calls = []
    result = setik.sweep(setik.load_scenario(scenario_file), setik.SweepOptions(runs=2, duration_s=1.5, threads=2),
                         progress=lambda done, total: calls.append((done, total)))
    assert sorted(calls) == [(1, 2), (2, 2)]
    assert [without(r, TIMING) for r in result["per_run"]] == [without(r, TIMING) for r in cli["per_run"]]
    assert without(result, TIMING | {"per_run"}) == without(cli, TIMING | {"per_run"})
    variant, speed = setik.make_variant(setik.load_scenario(scenario_file), setik.SweepOptions(runs=2), 1)
    assert speed == result["per_run"][1]["speed_mps"] and isinstance(variant, setik.Scenario)


def cli_error(*args):
    r = subprocess.run([tool("SETIK_CLI"), *args], capture_output=True, text=True)
    assert r.returncode == 2
    return r.stderr.strip().removeprefix("setik: error: ")


def test_bad_inputs_same_messages_as_cli(scenario_file, tmp_path):
    missing = str(tmp_path / "missing.yaml")
    with pytest.raises(setik.Error) as e:
        setik.load_scenario(missing)
    assert str(e.value) == cli_error("run", missing, "--out", str(tmp_path / "o"))
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(scenario_file).read().replace("control_rate_hz: 100", "control_rate_hz: -5"))
    with pytest.raises(setik.Error) as e:
        setik.load_scenario(str(bad))
    assert str(e.value) == cli_error("run", str(bad), "--out", str(tmp_path / "o")) and "control_rate_hz" in str(e.value)
    with pytest.raises(setik.Error) as e:
        setik.sweep(setik.load_scenario(scenario_file), setik.SweepOptions(runs=0))
    assert str(e.value) == cli_error("sweep", scenario_file, "--out", str(tmp_path / "s"), "--runs", "0")
    with pytest.raises(setik.Error, match="not valid YAML|YAML"):
        setik.scenario_from_yaml("robot: [", "<text>")


def test_callback_errors_propagate(scenario_file):
    sc = setik.load_scenario(scenario_file)
    sc.duration_s = 2.0

    def stop(fraction):
        if fraction > 0.2:
            raise KeyboardInterrupt("enough")

    run = setik.SimulationRun(sc)
    with pytest.raises(KeyboardInterrupt):
        run.run(progress=stop)
    assert not run.finished and 0 < run.time_s < 2.0
    assert run.run()["control_steps"] == 201  # it continues where it stopped

    def fail(done, total):
        raise RuntimeError("callback failed")

    with pytest.raises(RuntimeError, match="callback failed"):
        setik.sweep(sc, setik.SweepOptions(runs=2, duration_s=0.5), progress=fail)


def test_scenario_warnings(scenario_file):
    """Likely unit mistakes are listed on the Scenario, naming the file and the field."""
    assert setik.load_scenario(scenario_file).warnings == []
    text = open(scenario_file).read().replace("rho_m: 0.5", "rho_m: 0.38")
    sc = setik.scenario_from_yaml(text, "late.yaml", str(SOURCE_DIR / "scenarios"))
    assert len(sc.warnings) == 1
    assert sc.warnings[0].startswith("late.yaml: controller.hierarchy[1]")
    assert "beyond the perception radius" in sc.warnings[0]
