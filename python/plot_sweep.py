#!/usr/bin/python3
"""Figure of a `setik sweep` output directory: DIR/min_distance_vs_speed.png from DIR/sweep.json.

usage: /usr/bin/python3 plot_sweep.py DIR
Exit code 3 when matplotlib is missing (setik reports how to install it).
"""
import math
import os
import sys

import plot_common

plt = plot_common.pyplot()


def main():
    out_dir = plot_common.output_dir("plot_sweep.py")
    sweep = plot_common.load_json(out_dir, "sweep.json")
    runs = sweep["per_run"]

    def val(r, k):
        v = r.get(k)
        return math.nan if v is None else v

    def sep(r):
        j = r.get("judge") or {}
        v = j.get("min_separation_m")
        return math.nan if v is None else v

    ok = [r for r in runs if not r["violated"] and not r["error"]]
    bad = [r for r in runs if r["violated"] or r["error"]]
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.scatter([r["speed_mps"] for r in ok], [sep(r) for r in ok], s=14, c="tab:blue",
               label="arm-person separation (judge), no violation")
    ax.scatter([r["speed_mps"] for r in ok], [val(r, "min_distance_m") for r in ok], s=8, marker="x",
               c="tab:gray", alpha=0.6, label="perceived min distance of a control point")
    if bad:
        ax.scatter([r["speed_mps"] for r in bad], [sep(r) for r in bad], s=22, c="tab:red",
                   label="arm-person separation (judge), violated")
    judge = sweep.get("judge") or {}
    if judge.get("protective_distance_m") is not None:
        ax.axhline(judge["protective_distance_m"], color="tab:orange", ls="--", lw=1,
                   label=f"protective distance {judge['protective_distance_m']:.2f} m")
    if judge.get("violation_distance_m") is not None:
        ax.axhline(judge["violation_distance_m"], color="tab:red", ls="--", lw=1,
                   label=f"violation distance {judge['violation_distance_m']:.2f} m")
    fv = sweep.get("first_violation_speed_mps")
    if fv is not None:
        ax.axvline(fv, color="tab:red", ls=":", lw=1, label=f"slowest violation {fv:.2f} m/s")
    ax.set_xlabel("approach speed [m/s]")
    ax.set_ylabel("minimum distance [m]")
    ax.set_title(f"{sweep['scenario']}: {sweep['runs']} runs, {sweep['violations']} with violations, "
                 f"{sweep['non_finite']} non-finite")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "min_distance_vs_speed.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
