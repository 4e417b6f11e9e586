#!/usr/bin/python3
"""Figure of a `setik sweep` output directory: DIR/min_distance_vs_speed.png from DIR/sweep.json.

usage: /usr/bin/python3 plot_sweep.py DIR
Exit code 3 when matplotlib is missing (setik reports how to install it).
"""
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(3)


def main():
    if len(sys.argv) != 2:
        print("usage: plot_sweep.py DIR", file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    with open(os.path.join(out_dir, "sweep.json")) as f:
        sweep = json.load(f)
    runs = sweep["per_run"]

    def val(r, k):
        v = r.get(k)
        return math.nan if v is None else v

    ok = [r for r in runs if not r["violations"] and not r["error"]]
    bad = [r for r in runs if r["violations"] or r["error"]]
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.scatter([r["speed_mps"] for r in ok], [val(r, "min_true_distance_m") for r in ok], s=14,
               c="tab:blue", label="true min distance (no violation)")
    ax.scatter([r["speed_mps"] for r in ok], [val(r, "min_distance_m") for r in ok], s=8, marker="x",
               c="tab:gray", alpha=0.6, label="perceived min distance")
    if bad:
        ax.scatter([r["speed_mps"] for r in bad], [val(r, "min_true_distance_m") for r in bad], s=22,
                   c="tab:red", label="true min distance (violation)")
    # physical minimum distance σ_m = true distance − clearance (same for every run)
    sig = [val(r, "min_true_distance_m") - val(r, "min_true_clearance_m") for r in runs
           if r.get("min_true_clearance_m") is not None and r.get("min_true_distance_m") is not None]
    sig = [s for s in sig if not math.isnan(s)]
    if sig:
        ax.axhline(min(sig), color="tab:red", ls="--", lw=1, label=f"physical limit σ_m = {min(sig):.2f} m")
    fv = sweep.get("first_violation_speed_mps")
    if fv is not None:
        ax.axvline(fv, color="tab:red", ls=":", lw=1, label=f"slowest violation {fv:.2f} m/s")
    ax.set_xlabel("approach speed [m/s]")
    ax.set_ylabel("minimum distance of a control point [m]")
    ax.set_title(f"{sweep['scenario']}: {sweep['runs']} runs, {sweep['violations']} with violations, "
                 f"{sweep['non_finite']} non-finite")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "min_distance_vs_speed.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
