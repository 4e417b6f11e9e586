#!/usr/bin/python3
"""Figure of a `setik compare` output directory: DIR/compare.png from DIR/compare.json and the
per-scenario time series DIR/<scenario>.csv.

One row per scenario: the judged arm-person separation over time per controller (with the
judge's violation distance), the end-effector speed over time, and bars of the time held off the goal
and the largest command acceleration.

usage: /usr/bin/python3 plot_compare.py DIR
Exit code 3 when matplotlib is missing (setik reports how to install it).
"""
import csv
import os
import sys

import plot_common

plt = plot_common.pyplot()

COLOURS = {"setik": "tab:blue", "setik_paper": "tab:cyan", "servo_slowdown": "tab:orange",
           "no_avoidance": "tab:red"}


def series(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return {name: [float(r[c]) for r in body] for c, name in enumerate(header)}


def main():
    out_dir = plot_common.output_dir("plot_compare.py")
    result = plot_common.load_json(out_dir, "compare.json")
    scenarios = result["scenarios"]
    fig, axes = plt.subplots(len(scenarios), 3, figsize=(16, 4.2 * len(scenarios)), squeeze=False,
                             gridspec_kw={"width_ratios": [3, 3, 2]})
    for row, sc in zip(axes, scenarios):
        data = series(os.path.join(out_dir, sc["name"] + ".csv"))
        t = data["t_s"]
        kinds = [c["kind"] for c in sc["controllers"]]
        for k in kinds:
            row[0].plot(t, data[k + "_separation_m"], color=COLOURS.get(k), label=k, lw=1.2)
            row[1].plot(t, data[k + "_ee_speed_mps"], color=COLOURS.get(k), label=k, lw=1.0)
        row[0].axhline(sc["violation_distance_m"], color="k", ls="--", lw=0.8, label="judge violation distance")
        row[0].set_ylim(bottom=0.0)
        row[0].set_ylabel("arm-person separation [m]")
        row[0].set_title(sc["name"] + ": separation (judge, true geometry)")
        row[1].set_ylabel("end-effector speed [m/s]")
        row[1].set_title("end-effector speed")
        for ax in row[:2]:
            ax.set_xlabel("t [s]")
            ax.grid(alpha=0.3)
        row[0].legend(fontsize=8, loc="best")
        stopped = [c["time_held_off_goal_s"] for c in sc["controllers"]]
        accel = [c["max_joint_accel_rad_s2"] for c in sc["controllers"]]
        x = range(len(kinds))
        bars = row[2].bar([i - 0.2 for i in x], stopped, width=0.4, color="tab:gray", label="time held off goal [s]")
        twin = row[2].twinx()
        twin.bar([i + 0.2 for i in x], accel, width=0.4, color="tab:purple", label="max |q̈| command [rad/s²]")
        row[2].set_xticks(list(x))
        row[2].set_xticklabels(kinds, rotation=20, fontsize=8)
        row[2].set_ylabel("time held off goal [s]")
        twin.set_ylabel("max |q̈| of the command [rad/s²]")
        row[2].set_title("held off goal / acceleration")
        row[2].legend(handles=[bars, twin.containers[0]], fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "compare.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
