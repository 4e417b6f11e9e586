#!/usr/bin/python3
"""Figures of a `setik run` output directory, like the paper's Figs. 7-9 and 11-13.

Usage: /usr/bin/python3 plot_run.py RUN_DIR

Reads RUN_DIR/log.csv and RUN_DIR/summary.json and writes into RUN_DIR:
  position_error.png   end-effector position error over time
  distances.png        control-point distances with their obstacle task's thresholds (physical
                       sigma_m, safety sigma_s, activation sigma_a = sigma_s + epsilon), and the
                       judge's arm-person separation with its violation and protective distances
                       and the judged violations marked
  joints.png           the joints with position limits (Jaco2: 2, 4, 6) with limits/thresholds
  end_effector.png     end-effector x, y, z with the virtual-wall limits
  task_activity.png    when each set-based task was active (inserted in the hierarchy)
  joint_velocities.png the commanded joint velocities against their limits
  supervisor.png       the safety supervisor's state and the faults behind it (if supervised)
log.csv columns of names (status, safety_state, safety_reasons, safety_pushed_task) are read
as text, all others as numbers.
Exit codes: 0 ok, 2 bad input, 3 matplotlib (or numpy) missing.
"""
import csv
import json
import math
import os
import sys


def fail(msg, code=2):
    sys.stderr.write("plot_run.py: error: " + msg + "\n")
    sys.exit(code)


try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as e:  # pragma: no cover
    fail("needs matplotlib and numpy for this python (%s): apt install python3-matplotlib python3-numpy" % e, 3)


def load(run_dir):
    log_path = os.path.join(run_dir, "log.csv")
    sum_path = os.path.join(run_dir, "summary.json")
    for p in (log_path, sum_path):
        if not os.path.isfile(p):
            fail("missing %s" % p)
    with open(log_path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        fail("%s is empty" % log_path)
    header, body = rows[0], rows[1:]
    if any(len(r) != len(header) for r in body):
        fail("%s: rows differ in length from the header" % log_path)
    cols = {}
    for i, name in enumerate(header):
        cells = [r[i] for r in body]
        if name in TEXT_COLUMNS:
            cols[name] = cells
            continue
        try:
            cols[name] = np.array([float(x) for x in cells])
        except ValueError as e:
            fail("%s: column %s: %s" % (log_path, name, e))
    with open(sum_path) as f:
        summary = json.load(f)
    return cols, summary


TEXT_COLUMNS = {"status", "safety_state", "safety_reasons", "safety_pushed_task"}
SAFETY_STATES = ["normal", "stopping", "holding", "resuming", "refused", "waiting"]


def finite(x):
    return x is not None and math.isfinite(x)


def red_line(ax, y, style="-", label=None):
    ax.axhline(y, color="red", linestyle=style, linewidth=1.0, label=label)


def spans(t, on):
    """(start, width) of each run of True in `on`, a step lasting until the next sample."""
    dt = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    out, start = [], None
    for i, v in enumerate(on):
        if v and start is None:
            start = t[i]
        if not v and start is not None:
            out.append((start, t[i] - start))
            start = None
    if start is not None:
        out.append((start, t[-1] + dt - start))
    return out


def timeline(ax, t, rows, colors):
    """One horizontal band per (label, on) in rows, filled where on."""
    for k, (label, on) in enumerate(rows):
        ax.broken_barh(spans(t, on), (k - 0.4, 0.8), facecolors=colors[k % len(colors)])
    ax.set_yticks(range(len(rows)))
    ax.set_yticklabels([label for label, _ in rows], fontsize=7)
    ax.set_ylim(-0.6, len(rows) - 0.4)
    ax.set_xlim(t[0], t[-1])
    ax.grid(alpha=0.3, axis="x")


def obstacle_task(tasks, cp_name):
    """The obstacle task guarding control point cp_name (named obstacle_<point> by the loader)."""
    for task in tasks.values():
        if task.get("type") == "obstacle" and task["name"].endswith(cp_name):
            return task
    return None


def save(fig, run_dir, name):
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, name), dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        fail("usage: plot_run.py RUN_DIR")
    run_dir = sys.argv[1]
    c, s = load(run_dir)
    t = c["t_s"]
    name = s.get("scenario", "")
    tasks = {x["name"]: x for x in s.get("tasks", [])}

    # 1. Position error (paper Fig. 7).
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(t, c["ee_error_m"], color="tab:blue")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position error [m]")
    ax.set_title("%s: end-effector position error" % name)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "position_error.png"), dpi=120)
    plt.close(fig)

    # 2. Distances of the control points (paper Figs. 8, 12), and the judge's separation.
    cps = s.get("control_points", [])
    judge = s.get("judge", {})
    has_judge = "judge_separation_m" in c and np.isfinite(c["judge_separation_m"]).any()
    if cps or has_judge:
        n = len(cps) + (1 if has_judge else 0)
        fig, axes = plt.subplots(n, 1, figsize=(7, 2.3 * n), sharex=True, squeeze=False)
        for ax, cp in zip(axes[:, 0], cps):
            key = "cp_%s_distance_m" % cp["name"]
            ax.plot(t, c[key], color="tab:blue", label="measured (depth space)")
            truth = "cp_%s_true_distance_m" % cp["name"]
            if truth in c:
                ax.plot(t, np.minimum(c[truth], 1.0), color="tab:gray", linewidth=0.8, linestyle=":",
                        label="ground truth")
            task = obstacle_task(tasks, cp["name"])
            sigma_s = task.get("safety_lower") if task else cp.get("safety_threshold_m")
            if finite(sigma_s):
                red_line(ax, sigma_s, label="safety $\\sigma_s$")
                if task and finite(task.get("epsilon")):
                    ax.axhline(sigma_s + task["epsilon"], color="tab:orange", linestyle="--", linewidth=1.0,
                               label="activation $\\sigma_a = \\sigma_s + \\epsilon$")
            if task and finite(task.get("physical_lower")):
                ax.axhline(task["physical_lower"], color="darkred", linestyle=":", linewidth=1.2,
                           label="physical $\\sigma_m$")
            ax.set_ylabel("%s [m]" % cp["name"].replace("j2s7s300_", ""))
            ax.set_ylim(0.0, 0.8)
            ax.grid(alpha=0.3)
        if cps:
            axes[0, 0].set_title("%s: distance to the closest obstacle point" % name)
            axes[0, 0].legend(loc="upper right", fontsize=6, ncol=2)
        if has_judge:
            ax = axes[-1, 0]
            sep = c["judge_separation_m"]
            ax.plot(t, np.minimum(sep, 1.0), color="tab:purple", label="judge: arm-person separation")
            viol, prot = judge.get("violation_distance_m"), judge.get("protective_distance_m")
            if finite(prot):
                ax.axhline(prot, color="tab:orange", linestyle="--", linewidth=1.0, label="protective distance")
            if finite(viol):
                red_line(ax, viol, label="violation distance")
            # The judge's rule: robot-caused when the arm's closest point moves toward the person.
            speed = judge.get("moving_speed_mps")
            if finite(speed) and "judge_approach_mps" in c:
                with np.errstate(invalid="ignore"):
                    toward = c["judge_approach_mps"] > speed
                for limit, style, color, what in ((prot, ".", "tab:orange", "protective breach"),
                                                  (viol, "x", "red", "violation")):
                    if not finite(limit):
                        continue
                    with np.errstate(invalid="ignore"):
                        bad = toward & (sep < limit)
                    if bad.any():
                        ax.plot(t[bad], sep[bad], style, color=color, markersize=4,
                                label="%s, arm moving toward (%d steps)" % (what, int(bad.sum())))
            ax.set_ylabel("separation [m]")
            ax.set_ylim(0.0, 1.0)
            ax.grid(alpha=0.3)
            ax.legend(loc="upper right", fontsize=6)
            if not cps:
                ax.set_title("%s: judged arm-person separation" % name)
        axes[-1, 0].set_xlabel("t [s]")
        save(fig, run_dir, "distances.png")

    # 3. Joints with position limits (paper Figs. 9, 13).
    joints = [j for j in s.get("joints", []) if finite(j.get("lower_limit_rad")) and finite(j.get("upper_limit_rad"))]
    if joints:
        fig, axes = plt.subplots(len(joints), 1, figsize=(7, 2.2 * len(joints)), sharex=True, squeeze=False)
        for ax, j in zip(axes[:, 0], joints):
            ax.plot(t, c["q_" + j["name"]], color="tab:blue")
            red_line(ax, j["lower_limit_rad"], label="mechanical limit")
            red_line(ax, j["upper_limit_rad"])
            task = tasks.get("limit_" + j["name"])
            if task and finite(task.get("safety_lower")):
                red_line(ax, task["safety_lower"], "--", label="safety threshold")
                red_line(ax, task["safety_upper"], "--")
            ax.set_ylabel("%s [rad]" % j["name"].replace("j2s7s300_", ""))
            ax.grid(alpha=0.3)
        axes[0, 0].set_title("%s: joint positions and limits" % name)
        axes[0, 0].legend(loc="upper right", fontsize=7)
        axes[-1, 0].set_xlabel("t [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(run_dir, "joints.png"), dpi=120)
        plt.close(fig)

    # 4. End-effector coordinates with the wall limits (paper Fig. 11).
    fig, axes = plt.subplots(3, 1, figsize=(7, 6.6), sharex=True)
    walls = {w["name"]: w for w in s.get("walls", [])}
    for ax, axis in zip(axes, "xyz"):
        ax.plot(t, c["ee_" + axis], color="tab:blue", label="end effector")
        ax.plot(t, c["goal_" + axis], color="tab:green", linewidth=0.8, linestyle="--", label="goal")
        for side in ("min", "max"):
            wname = "wall_%s_%s" % (axis, side)
            if wname in walls:
                key = "task_%s_value" % wname
                # the wall plane position: ee coordinate minus its signed distance (constant)
                plane = c["ee_" + axis] - c[key] if side == "min" else c["ee_" + axis] + c[key]
                red_line(ax, float(np.nanmedian(plane)), label="virtual wall" if side == "min" else None)
        ax.set_ylabel("%s [m]" % axis)
        ax.grid(alpha=0.3)
    axes[0].set_title("%s: end-effector position" % name)
    axes[0].legend(loc="upper right", fontsize=7)
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "end_effector.png"), dpi=120)
    plt.close(fig)

    # 5. Activity of the set-based tasks (inserted into the hierarchy as equality tasks).
    set_based = [x for x in s.get("tasks", []) if x.get("set_based") and "task_%s_active" % x["name"] in c]
    if set_based:
        fig, ax = plt.subplots(figsize=(7, max(2.0, 0.8 + 0.3 * len(set_based))))
        rows = [("%s (L%d)" % (x["name"].replace("j2s7s300_", ""), x["level"]), c["task_%s_active" % x["name"]] > 0.5)
                for x in set_based]
        timeline(ax, t, rows, ["C%d" % x["level"] for x in set_based])
        ax.set_xlabel("t [s]")
        ax.set_title("%s: set-based tasks active (level L)" % name)
        save(fig, run_dir, "task_activity.png")

    # 6. Commanded joint velocities against their limits.
    qjoints = [j for j in s.get("joints", []) if "qdot_" + j["name"] in c]
    if qjoints:
        fig, axes = plt.subplots(len(qjoints), 1, figsize=(7, max(2.0, 1.5 * len(qjoints))), sharex=True, squeeze=False)
        for ax, j in zip(axes[:, 0], qjoints):
            ax.plot(t, c["qdot_" + j["name"]], color="tab:blue", linewidth=0.8)
            limit = j.get("velocity_limit_rad_s")
            if finite(limit):
                red_line(ax, limit, "--", label="velocity limit")
                red_line(ax, -limit, "--")
            ax.set_ylabel("%s\n[rad/s]" % j["name"].replace("j2s7s300_", ""), fontsize=7)
            ax.grid(alpha=0.3)
        axes[0, 0].set_title("%s: commanded joint velocities" % name)
        if finite(qjoints[0].get("velocity_limit_rad_s")):
            axes[0, 0].legend(loc="upper right", fontsize=7)
        axes[-1, 0].set_xlabel("t [s]")
        save(fig, run_dir, "joint_velocities.png")

    # 7. The safety supervisor: its state, and the faults (reasons) holding at each step.
    if s.get("safety", {}).get("supervised") and "safety_state" in c:
        states = c["safety_state"]
        reasons = [set(x.split("|")) - {"none", ""} for x in c.get("safety_reasons", [""] * len(t))]
        names = sorted(set().union(*reasons)) if reasons else []
        fig, axes = plt.subplots(2, 1, figsize=(7, 2.6 + 0.3 * max(1, len(names))), sharex=True,
                                 gridspec_kw={"height_ratios": [2, max(1, len(names))]})
        # names; a log written before codes became names holds their numbers
        level = [SAFETY_STATES.index(x) if x in SAFETY_STATES else int(float(x)) if x[:1].isdigit() else
                 len(SAFETY_STATES) for x in states]
        axes[0].step(t, level, where="post", color="tab:red")
        axes[0].set_yticks(range(len(SAFETY_STATES)))
        axes[0].set_yticklabels(SAFETY_STATES, fontsize=7)
        axes[0].set_ylim(-0.5, len(SAFETY_STATES) - 0.5)
        axes[0].grid(alpha=0.3)
        sf = s["safety"]
        stops = sf.get("stops", 0)
        axes[0].set_title("%s: safety supervisor (%d stop%s, %.2f s stopped)" %
                          (name, stops, "" if stops == 1 else "s", sf.get("time_stopped_s", 0.0)))
        if names:
            timeline(axes[1], t, [(r, [r in x for x in reasons]) for r in names], ["tab:red"])
        else:
            axes[1].text(0.5, 0.5, "no faults", ha="center", va="center", transform=axes[1].transAxes)
            axes[1].set_yticks([])
        axes[1].set_xlabel("t [s]")
        save(fig, run_dir, "supervisor.png")


if __name__ == "__main__":
    main()
