#!/usr/bin/python3
"""Figures of a `setik run` output directory, like the paper's Figs. 7-9 and 11-13.

Usage: /usr/bin/python3 plot_run.py RUN_DIR

Reads RUN_DIR/log.csv and RUN_DIR/summary.json and writes into RUN_DIR:
  position_error.png   end-effector position error over time
  distances.png        control-point distances with their safety thresholds
  joints.png           the joints with position limits (Jaco2: 2, 4, 6) with limits/thresholds
  end_effector.png     end-effector x, y, z with the virtual-wall limits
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
    with open(log_path) as f:
        header = next(csv.reader(f))
    data = np.loadtxt(log_path, delimiter=",", skiprows=1, ndmin=2)
    cols = {name: data[:, i] for i, name in enumerate(header)}
    with open(sum_path) as f:
        summary = json.load(f)
    return cols, summary


def finite(x):
    return x is not None and math.isfinite(x)


def red_line(ax, y, style="-", label=None):
    ax.axhline(y, color="red", linestyle=style, linewidth=1.0, label=label)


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

    # 2. Distances of the control points (paper Figs. 8, 12).
    cps = s.get("control_points", [])
    if cps:
        fig, axes = plt.subplots(len(cps), 1, figsize=(7, 2.2 * len(cps)), sharex=True, squeeze=False)
        for ax, cp in zip(axes[:, 0], cps):
            key = "cp_%s_distance_m" % cp["name"]
            ax.plot(t, c[key], color="tab:blue", label="measured (depth space)")
            truth = "cp_%s_true_distance_m" % cp["name"]
            if truth in c:
                ax.plot(t, np.minimum(c[truth], 1.0), color="tab:gray", linewidth=0.8, linestyle=":",
                        label="ground truth")
            if finite(cp.get("safety_threshold_m")):
                red_line(ax, cp["safety_threshold_m"], label="threshold")
            ax.set_ylabel("%s [m]" % cp["name"].replace("j2s7s300_", ""))
            ax.set_ylim(0.0, 0.8)
            ax.grid(alpha=0.3)
        axes[0, 0].set_title("%s: distance to the closest obstacle point" % name)
        axes[0, 0].legend(loc="upper right", fontsize=7)
        axes[-1, 0].set_xlabel("t [s]")
        fig.tight_layout()
        fig.savefig(os.path.join(run_dir, "distances.png"), dpi=120)
        plt.close(fig)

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


if __name__ == "__main__":
    main()
