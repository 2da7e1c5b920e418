#!/usr/bin/env python3
"""The spinnability thread's neck against the stretch, for runs at several spacings.

    export PATH=/usr/bin:$PATH OMP_WAIT_POLICY=passive
    for l0 in 0.00175 0.0014 0.0011666666666666668 0.001 0.000875; do
      build/devel/lib/mps_sim/mps_run config/scenes/spinnability.yaml --out out/conv_$l0 \\
          --quiet --no-frames --stop-after thread_broke:0.03 --set spacing=$l0
    done
    scripts/figures/plot_thread_convergence.py out/conv_*=... [--out FILE]

Each argument is RUN_DIR=LABEL (the label, e.g. "l0 = 1 mm", names the curve). From each run's
probes.csv it reads the neck_area probe (the least cross-section of the fluid between the grips,
sim/probes.cpp) and the grips' separation is the time times the pull speed (the scene's 0.1 m/s);
from events.csv the thread_broke event. Writes FILE (default docs/spinnability_neck_convergence.png):
the neck area (log scale) against the stretch, each run's break marked with a cross, and prints a
table of the stretch at which each run's neck first falls below 50 / 25 / 15 / 10 % of its
initial area, and its stretch at break.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # mps_output
from mps_output import read_csv, read_events  # noqa: E402

PULL_SPEED = 0.1  # m/s: the shipped scene's grips part at this speed
SHARES = (0.5, 0.25, 0.15, 0.1)


def first_below(stretch, area, level):
    """The stretch at which area first falls below level (linear between samples), or None."""
    below = np.nonzero(area < level)[0]
    if not below.size or below[0] == 0:
        return None
    k = below[0]
    return stretch[k - 1] + (level - area[k - 1]) / (area[k] - area[k - 1]) * \
        (stretch[k] - stretch[k - 1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("runs", nargs="+", help="RUN_DIR=LABEL")
    ap.add_argument("--out", default="docs/spinnability_neck_convergence.png")
    args = ap.parse_args()
    fig, ax = plt.subplots(figsize=(7, 4))
    print("| run | " + " | ".join(f"{int(100 * s)} %" for s in SHARES) + " | break |")
    print("|---" * (len(SHARES) + 2) + "|")
    for spec in args.runs:
        run, _, label = spec.partition("=")
        probes = read_csv(os.path.join(run, "probes.csv"))
        if "neck_area" not in probes:
            sys.exit(f"{run}/probes.csv has no neck_area column (a run from before the probe)")
        keep = np.isfinite(probes["neck_area"])
        stretch = 1e3 * PULL_SPEED * probes["time"][keep]
        area = 1e6 * probes["neck_area"][keep]
        broke = [float(r["value"]) for _, _, r in
                 read_events(os.path.join(run, "events.csv"), ["thread_broke"])]
        line, = ax.plot(stretch, np.maximum(area, 1e-2), lw=1.2, label=label or run)
        if broke:
            ax.plot([1e3 * broke[0]], [np.interp(1e3 * broke[0], stretch, area) + 1e-2], "x",
                    color=line.get_color(), ms=8)
        crossings = [first_below(stretch, area, s * area[0]) for s in SHARES]
        cells = [f"{c:.1f}" if c is not None else "–" for c in crossings]
        end = f"{1e3 * broke[0]:.1f}" if broke else "–"
        print(f"| {label or run} | " + " | ".join(cells) + f" | {end} |")
    ax.set_yscale("log")
    ax.set_ylim(0.5, 300)
    ax.set_xlabel("stretch (mm)")
    ax.set_ylabel("neck area (mm²)")
    ax.set_title("spinnability thread (Giesekus, 0.1 m/s): neck against stretch; × = break",
                 fontsize=9)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
