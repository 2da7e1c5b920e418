#!/usr/bin/env python3
"""Cost per particle-step against size, one line per preconditioner, from mps_bench CSVs.

Usage: scripts/figures/plot_flatness.py LABEL=FILE.csv [LABEL=FILE.csv ...] --out PNG

Left: microseconds per particle-step (all particles, walls included) and its PPE-solve part.
Right: the same per fluid particle (the wall share of the 3D dam break falls from 92 % to 57 %
between 1.4e4 and 7.3e5 particles, and wall particles cost little). The grey band is the
target's 1.5x above the smallest case's cost.
"""
import argparse
import csv

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    keys = ("particles", "fluid", "us_total", "us_ppe_solve", "max_solver_iterations")
    return {k: [float(r[k]) for r in rows] for k in keys}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", help="LABEL=FILE.csv")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for spec in args.runs:
        label, path = spec.split("=", 1)
        d = read(path)
        n, fluid = d["particles"], d["fluid"]
        per_fluid = [t * p / f for t, p, f in zip(d["us_total"], n, fluid)]
        solve_fluid = [t * p / f for t, p, f in zip(d["us_ppe_solve"], n, fluid)]
        line = axes[0].plot(n, d["us_total"], "o-", label=f"{label}: step")[0]
        axes[0].plot(n, d["us_ppe_solve"], "s--", color=line.get_color(), label=f"{label}: PPE solve")
        axes[1].plot(fluid, per_fluid, "o-", color=line.get_color(), label=f"{label}: step")
        axes[1].plot(fluid, solve_fluid, "s--", color=line.get_color(), label=f"{label}: PPE solve")
        for x, y, it in zip(n, d["us_total"], d["max_solver_iterations"]):
            axes[0].annotate(f"{int(it)} it", (x, y), textcoords="offset points", xytext=(4, 4),
                             fontsize=7, color=line.get_color())
        axes[0].axhspan(d["us_total"][0], 1.5 * d["us_total"][0], color=line.get_color(), alpha=0.08)
        axes[1].axhspan(per_fluid[0], 1.5 * per_fluid[0], color=line.get_color(), alpha=0.08)
    axes[0].set_xlabel("particles (walls included)")
    axes[0].set_ylabel("µs per particle-step")
    axes[1].set_xlabel("fluid particles")
    axes[1].set_ylabel("µs per fluid particle-step")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("3D dam break: cost per particle-step against size (band: 1.5x the smallest case)")
    fig.tight_layout()
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
