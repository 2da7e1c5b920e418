#!/usr/bin/env python3
"""Plots the table of mps_accuracy: error against wall time per simulated second.

    scripts/figures/plot_accuracy.py [out/accuracy/accuracy.csv] [-o accuracy.png]
                                              [--cost wall|cpu]

One panel per problem, log axes, points coloured by dial (spacing, dt, solver, tolerance) and
labelled with the dial value (radii and method variants too). The Pareto front (the lowest error
reachable for a given cost) is drawn as a step line through the non-dominated points. Failed runs are listed in their panel.
Needs matplotlib and numpy (Debian's /usr/bin/python3 has both).
"""
import argparse
import csv
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DIAL_STYLE = {  # dial -> (colour, marker)
    "spacing": ("tab:blue", "o"),
    "dt": ("tab:orange", "s"),
    "solver": ("tab:green", "^"),
    "tolerance": ("tab:red", "D"),
    "radii": ("tab:cyan", "h"),
    "variant": ("tab:olive", "p"),
}
OTHER_STYLES = [("tab:purple", "v"), ("tab:brown", "P"), ("tab:pink", "X"), ("tab:gray", "*")]


def number(text):
    try:
        x = float(text)
    except (TypeError, ValueError):
        return math.nan
    return x


def read_rows(path, cost_column):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["error"] = number(r.get("error"))
        r["cost"] = number(r.get(cost_column))
    return rows


def pareto(points):
    """Non-dominated (cost, error) points: sorted by cost, each with a lower error than all cheaper."""
    front, best = [], math.inf
    for cost, err in sorted(set(points)):
        if err < best:
            front.append((cost, err))
            best = err
    return front


def short(value):
    return (value.replace(" (incomplete_cholesky)", " ic").replace(" (jacobi)", " jac")
            .replace("cg+incomplete_cholesky", "cg+ic"))


def place_labels(ax, labels):
    """Annotates points, moving a label down while it would overlap one already placed."""
    ax.figure.canvas.draw()  # fixes limits and transforms
    placed = []
    for (x, y), text, colour in sorted(labels, key=lambda l: (-l[0][1], l[0][0])):
        px, py = ax.transData.transform((x, y))
        dy = 3
        width = 5.5 * len(text) + 8  # display pixels, generous
        while any(px < qx + qw and qx < px + width and abs(py + dy - qy) < 11
                  for qx, qy, qw in placed):
            dy -= 11
        placed.append((px, py + dy, width))
        arrow = dict(arrowstyle="-", lw=0.4, color=colour, shrinkA=0, shrinkB=3) if dy != 3 else None
        ax.annotate(text, (x, y), textcoords="offset points", xytext=(6, dy), fontsize=7,
                    color=colour, zorder=5, arrowprops=arrow)


def style(dial, extra):
    if dial in DIAL_STYLE:
        return DIAL_STYLE[dial]
    if dial not in extra:
        extra[dial] = OTHER_STYLES[len(extra) % len(OTHER_STYLES)]
    return extra[dial]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", nargs="?", default="out/accuracy/accuracy.csv")
    ap.add_argument("-o", "--output", help="PNG to write (default: accuracy.png next to the CSV)")
    ap.add_argument("--cost", choices=("wall", "cpu"), default="wall",
                    help="x axis: wall_time_per_sim_second (default) or cpu_time_per_sim_second "
                         "(steadier on a shared machine)")
    args = ap.parse_args()
    cost_column = f"{args.cost}_time_per_sim_second"
    if not os.path.exists(args.csv):
        sys.exit(f"plot_accuracy: {args.csv} not found (run mps_accuracy first)")
    rows = read_rows(args.csv, cost_column)
    problems = list(dict.fromkeys(r["problem"] for r in rows))
    if not problems:
        sys.exit(f"plot_accuracy: {args.csv} has no rows")
    out = args.output or os.path.join(os.path.dirname(os.path.abspath(args.csv)), "accuracy.png")

    n = len(problems)
    cols = min(n, 4)  # panels wrap after four
    rows_of_panels = (n + cols - 1) // cols
    fig, grid = plt.subplots(rows_of_panels, cols, figsize=(6.4 * cols + 1.6, 5.6 * rows_of_panels),
                             squeeze=False)
    axes = [list(grid.flat)[:n]]
    for ax in list(grid.flat)[n:]:
        ax.set_visible(False)
    extra_styles = {}
    pending = []  # (axes, labels): placed once the layout and the limits are final
    for ax, problem in zip(axes[0], problems):
        prow = [r for r in rows if r["problem"] == problem]
        good = [r for r in prow if r.get("status", "ok") == "ok" and r["error"] > 0 and r["cost"] > 0
                and math.isfinite(r["error"]) and math.isfinite(r["cost"])]
        bad = [r for r in prow if r not in good]
        ax.set_xscale("log")
        ax.set_yscale("log")
        # A setting shared by several dials is one run, drawn once. The one every dial shares is
        # the baseline (a gold star); others (e.g. cg+jacobi at 1e-8 under solver and tolerance)
        # keep their first dial's style and get one combined label.
        all_dials = {r["dial"] for r in good}
        groups = {}
        for r in good:
            groups.setdefault((r["cost"], r["error"]), []).append(r)
        base = [k for k, g in groups.items() if len(all_dials) > 1 and {r["dial"] for r in g} == all_dials]
        if base:
            ax.scatter([k[0] for k in base], [k[1] for k in base], c="gold", marker="*", s=190,
                       edgecolors="black", linewidths=0.6, label="baseline (every dial)", zorder=4)
        labels = [(k, "baseline", "black") for k in base]
        for dial in dict.fromkeys(r["dial"] for r in good):
            colour, marker = style(dial, extra_styles)
            pts = [k for k, g in groups.items() if k not in base and g[0]["dial"] == dial]
            ax.scatter([k[0] for k in pts], [k[1] for k in pts], c=colour, marker=marker,
                       s=46, alpha=0.85, edgecolors="black", linewidths=0.5, label=dial, zorder=3)
            for k in pts:
                texts = dict.fromkeys(short(r["value"]) for r in groups[k])
                labels.append((k, " = ".join(texts), colour))
        front = pareto([(r["cost"], r["error"]) for r in good])
        if front:
            xs = [c for c, _ in front]
            ys = [e for _, e in front]
            # Step line: from each front point the best error stays until the next cheaper-better one.
            xmax = max(r["cost"] for r in good) * 1.3
            ax.step(xs + [xmax], ys + [ys[-1]], where="post", color="black", lw=1.2, ls="--",
                    label="Pareto front", zorder=2)
        pending.append((ax, labels))
        ax.grid(True, which="both", alpha=0.3)
        ax.set_xlabel(f"{args.cost} time per simulated second [s]")
        ref = prow[0].get("error_reference", "") if prow else ""
        unit = "relative error [-]" if "relative" in ref else "error [m]" if "in m" in ref else "error"
        ax.set_ylabel(unit)
        ax.set_title(problem, fontsize=12)
        ax.text(0.5, -0.13, "\n".join(textwrap.wrap("error vs " + ref, 90)), transform=ax.transAxes,
                fontsize=7.5, va="top", ha="center", color="dimgray")
        if bad:
            msg = "not plotted: " + "; ".join(f"{r['dial']}={r['value']} ({r.get('status', '')[:40]})"
                                              for r in bad)
            ax.text(0.01, 0.99, "\n".join(textwrap.wrap(msg, 70)), transform=ax.transAxes, fontsize=7,
                    va="top", ha="left", color="firebrick")
    fig.suptitle("MPS: what accuracy costs in time (" + os.path.basename(args.csv) + ")", fontsize=13)
    # One legend for all panels, outside them, so it hides no point.
    handles = {}
    for ax in axes[0]:
        for h, l in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(l, h)
    fig.legend(handles.values(), handles.keys(), loc="center right", fontsize=9, frameon=True)
    fig.tight_layout(rect=(0, 0, 1 - 1.6 / (6.4 * cols + 1.6), 1))
    for ax, labels in pending:
        place_labels(ax, labels)
    fig.savefig(out, dpi=130)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
