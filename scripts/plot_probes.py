#!/usr/bin/env python3
"""Plots the probes of a run directory written by mps_run.

    scripts/plot_probes.py RUN_DIR [-o RUN_DIR/probes.png] [--a 0.25] [--height 0.5]

Reads RUN_DIR/probes.csv ('time' first, one column per probe value) and RUN_DIR/summary.yaml, and
writes probes.png with one subplot per column against time. If there is a front_x column (the dam
break scenes), one more panel shows the dimensionless front Z = x / a against T = t sqrt(2 g / a)
(Martin & Moyce 1952; a = initial column width, 0.25 m in dam_break_2d.yaml), with the
shallow-water (Ritter) front Z = 1 + T sqrt(2 H / a) as an upper bound for comparison.
front_x is the largest particle centre, so Z(0) = 1 - l0 / (2 a).
Needs matplotlib and numpy (Debian's /usr/bin/python3 has both).
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

G = 9.81


def read_probes(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    if not header or header[0] != "time":
        sys.exit(f"plot_probes: {path}: the first column must be 'time' (got {header[:1]})")
    data = np.genfromtxt(path, delimiter=",", skip_header=1, dtype=float)
    data = np.atleast_2d(data)
    if data.size == 0:
        sys.exit(f"plot_probes: {path} has no rows")
    return header, data


def read_summary(path):
    """summary.yaml as a flat dict (uses PyYAML when present, else 'key: value' lines)."""
    if not os.path.exists(path):
        return {}
    try:
        import yaml

        with open(path) as f:
            return yaml.safe_load(f) or {}
    except ImportError:
        out = {}
        with open(path) as f:
            for line in f:
                if ":" in line and not line.startswith(" "):
                    k, v = line.split(":", 1)
                    out[k.strip()] = v.strip()
        return out


def title_of(summary, run_dir):
    if not summary:
        return run_dir
    parts = [str(summary.get("scene", os.path.basename(os.path.normpath(run_dir))))]
    p = summary.get("particles")
    if isinstance(p, dict):
        parts.append(f"{sum(int(v) for v in p.values())} particles ({p.get('fluid', '?')} fluid)")
    for key, label, f in (("steps", "steps", "{}"), ("sim_time_s", "t", "{:.3g} s"),
                          ("wall_time_s", "wall", "{:.3g} s"), ("real_time_factor", "rtf", "{:.3g}")):
        if key in summary:
            try:
                parts.append(f"{label} " + f.format(float(summary[key]) if key != "steps" else summary[key]))
            except (TypeError, ValueError):
                parts.append(f"{label} {summary[key]}")
    if str(summary.get("completed", "true")).lower() not in ("true", "1"):
        parts.append("NOT COMPLETED" + (f": {summary['failure']}" if "failure" in summary else ""))
    return ", ".join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("-o", "--output", help="PNG to write (default RUN_DIR/probes.png)")
    ap.add_argument("--a", type=float, default=0.25, help="dam-break column width a [m] (default 0.25)")
    ap.add_argument("--height", type=float, default=0.5, help="dam-break column height H [m] (default 0.5)")
    args = ap.parse_args()
    csv_path = os.path.join(args.run_dir, "probes.csv")
    if not os.path.exists(csv_path):
        sys.exit(f"plot_probes: {csv_path} not found (is {args.run_dir} an mps_run output directory?)")
    header, data = read_probes(csv_path)
    summary = read_summary(os.path.join(args.run_dir, "summary.yaml"))
    t = data[:, 0]
    columns = header[1:]
    dam = "front_x" in columns
    panels = len(columns) + (1 if dam else 0)
    if panels == 0:
        sys.exit(f"plot_probes: {csv_path} has only a time column")
    ncols = 1 if panels == 1 else 2 if panels <= 4 else 3
    nrows = math.ceil(panels / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(5.2 * ncols, 3.0 * nrows), squeeze=False)
    flat = axes.ravel()
    for k, name in enumerate(columns):
        ax = flat[k]
        ax.plot(t, data[:, k + 1], lw=1.2)
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3)
    if dam:
        ax = flat[len(columns)]
        a = args.a
        x = data[:, 1 + columns.index("front_x")]
        T = t * math.sqrt(2 * G / a)
        ax.plot(T, x / a, lw=1.5, label="MPS (front_x / a)")
        ritter = 1 + T * math.sqrt(2 * args.height / a)
        keep = ritter <= max(np.nanmax(x / a), 1.0) * 1.15
        ax.plot(T[keep], ritter[keep], "k--", lw=1, label=r"shallow water (Ritter) $1+T\sqrt{2H/a}$")
        # The front stops at the far wall: show the surge up to the impact (first time at 99% of
        # the largest x), which is the part that compares with Martin & Moyce.
        hit = np.nonzero(x >= 0.99 * np.nanmax(x))[0]
        if len(hit) and T[hit[0]] > 0:
            ax.set_xlim(0, 1.25 * T[hit[0]])
            ax.axvline(T[hit[0]], color="gray", lw=0.8, ls=":")
            ax.annotate("front reaches the wall", (T[hit[0]], 1.0), xytext=(-4, 4),
                        textcoords="offset points", fontsize=7, color="gray", ha="right")
            ax.set_ylim(0.9, 1.05 * np.nanmax(x) / a)
        ax.set_xlabel(r"$T = t\,\sqrt{2g/a}$")
        ax.set_ylabel(r"$Z = x/a$")
        ax.set_title(f"dimensionless front (a = {a:g} m, H = {args.height:g} m)", fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="center right")
    for ax in flat[panels:]:
        ax.set_visible(False)
    fig.suptitle(title_of(summary, args.run_dir), fontsize=10)
    fig.tight_layout()
    out = args.output or os.path.join(args.run_dir, "probes.png")
    fig.savefig(out, dpi=110)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
