#!/usr/bin/env python3
"""Pictures of a bleeding run (vessel_cut_2d, aorta, or any scene with a bleeding detector) from
mps_run's output folder.

    build/devel/lib/mps_sim/mps_run config/scenes/vessel_cut_2d.yaml --out out/cut
    scripts/plot_bleeding.py out/cut [--out DIR] [--wall damage|stress]
        [--at T ...] [--view xy|xz|yz] [--slab S]

Writes into DIR (default: the run's folder):
  bleeding_frames.png   snapshots (default: the first frame, the last before the first cut, and
                        three after it): the wall coloured by damage (share of broken bonds) or by
                        von Mises stress, the blood inside the vessel in blue, the blood that has
                        left it (the bleeding jet) in red, the tools and fixed walls in grey. A 3D
                        run is drawn on --view (default: its two longest extents): the slab of
                        half-thickness --slab (default 1.5 mm) through the middle, and the bled
                        blood at every depth; the view is the first frame's extent and half of
                        it again round it
  bleeding_rate.png     the cumulative leaked volume (the leaked_volume probe) and the bleeding
                        rate (its slope over each reporting interval, and the rate of each
                        bleeding event) against time, with the cuts and ruptures marked
Reads probes.csv, events.csv and the VTU frames of the .pvd. Needs matplotlib and numpy.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mps_output import (KIND_FLUID, KIND_SOLID, KIND_WALL, read_csv, read_events,  # noqa: E402
                        read_frames, read_vtu)

BREACH_EVENTS = ("wall_cut", "wall_ruptured")
BLEEDING_EVENTS = ("bleeding_start", "bleeding_ongoing", "bleeding_stop")


def volume_unit(three_d):
    """(factor from SI, label): mL in 3D, mm^2 in 2D (a plane-strain section)."""
    return (1e6, "mL") if three_d else (1e6, "mm$^2$")


def view_axes(frame, view):
    if view:
        return ["xyz".index(view[0]), "xyz".index(view[1])]
    extent = np.ptp(frame["position"], axis=0)
    return sorted(np.argsort(extent)[-2:].tolist())


def snapshot_times(frames, events, wanted):
    if wanted:
        return wanted
    end = frames[-1][0]
    cut = next((t for t, k, _ in events if k in BREACH_EVENTS), None)
    if cut is None:
        return list(np.linspace(0.0, end, 5))
    before = max((t for t, _ in frames if t < cut), default=0.0)
    return [0.0, before] + list(np.linspace(cut, end, 4)[1:])


def draw_frame(ax, v, axes, wall_field, vmax, slab):
    x = 1e3 * v["position"]
    a, b = axes
    depth = 3 - a - b
    middle = 0.5 * (x[:, depth].min() + x[:, depth].max())
    in_slab = np.abs(x[:, depth] - middle) <= 1e3 * slab if np.ptp(x[:, 2]) > 0 else True
    fixed = (v["kind"] == KIND_WALL) & in_slab
    wall = (v["kind"] == KIND_SOLID) & in_slab
    blood = v["kind"] == KIND_FLUID
    leaked = blood & (v.get("leaked", np.zeros(len(x))) > 0)
    inside = blood & ~leaked & in_slab
    ax.scatter(x[fixed, a], x[fixed, b], s=1, c="0.7", lw=0)
    sc = ax.scatter(x[wall, a], x[wall, b], s=2, c=v[wall_field][wall], cmap="viridis",
                    vmin=0.0, vmax=vmax, lw=0)
    ax.scatter(x[inside, a], x[inside, b], s=2, c="tab:blue", lw=0, alpha=0.6)
    ax.scatter(x[leaked, a], x[leaked, b], s=4, c="tab:red", lw=0)
    ax.set_xlabel("xyz"[a] + " (mm)", fontsize=8)
    ax.tick_params(labelsize=7)
    return sc


def plot_frames(out, run, events, wall, wanted, view, slab):
    frames = read_frames(run)
    if not frames:
        return None
    times = snapshot_times(frames, events, wanted)
    picked = [min(frames, key=lambda f: abs(f[0] - t)) for t in times]
    data = [(t, read_vtu(p)) for t, p in picked]
    field = "damage" if wall == "damage" else "von_mises_stress"
    if field not in data[0][1]:
        sys.exit(f"{picked[0][1]}: no '{field}' array (is there an elastic wall?)")
    if field == "damage":
        vmax = 1.0
    else:
        vmax = max(max(float(np.percentile(v[field][v["kind"] == KIND_SOLID], 99)) for _, v in data),
                   1.0)
    axes = view_axes(data[0][1], view)
    fig, panels = plt.subplots(1, len(data), figsize=(3.6 * len(data), 4.2), squeeze=False,
                               sharex=True, sharey=True)
    sc = None
    # The first frame's extent and half of it again round it: a jet beyond is cut off.
    first = 1e3 * data[0][1]["position"][:, axes]
    lo, hi = first.min(axis=0), first.max(axis=0)
    margin = 0.5 * (hi - lo).max()
    for ax, (t, v) in zip(panels[0], data):
        sc = draw_frame(ax, v, axes, field, vmax, slab)
        ax.set_xlim(lo[0] - margin, hi[0] + margin)
        ax.set_ylim(lo[1] - margin, hi[1] + margin)
        ax.set_aspect("equal", adjustable="box")
        leaked = int(np.sum((v["kind"] == KIND_FLUID) & (v.get("leaked", 0) > 0)))
        ax.set_title("t = %.3f s, %d bled" % (t, leaked), fontsize=9)
    panels[0][0].set_ylabel("xyz"[axes[1]] + " (mm)", fontsize=8)
    label = "wall damage (share of broken bonds)" if field == "damage" else "wall von Mises stress (Pa)"
    fig.colorbar(sc, ax=panels[0].tolist(), shrink=0.8, label=label)
    fig.suptitle("blood inside (blue), bled blood (red), wall by %s, tools and fixed walls (grey)"
                 % ("damage" if field == "damage" else "stress"), fontsize=10)
    path = os.path.join(out, "bleeding_frames.png")
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def plot_rate(out, probes, events, three_d):
    if "leaked_volume" not in probes:
        sys.exit("probes.csv has no leaked_volume column (add a leaked_volume probe to the scene)")
    scale, unit = volume_unit(three_d)
    t, leaked = probes["time"], scale * probes["leaked_volume"]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    top.plot(t, leaked, color="tab:red")
    top.set_ylabel("leaked volume (%s)" % unit)
    reports = [(time, scale * float(r["value"])) for time, kind, r in events if kind in BLEEDING_EVENTS]
    if len(t) > 2:
        # The slope between bleeding reports (or over 10 probe rows without reports).
        marks = [time for time, _ in reports] or list(t[::10])
        marks = [t[0]] + [m for m in marks if t[0] < m < t[-1]] + [t[-1]]
        v = np.interp(marks, t, leaked)
        rate = np.diff(v) / np.maximum(np.diff(marks), 1e-12)
        bottom.step(marks[1:], rate, where="pre", color="tab:red", label="slope of the leaked volume")
    if reports:
        bottom.plot([r[0] for r in reports], [r[1] for r in reports], "o", ms=3, color="k",
                    label="bleeding events")
    bottom.set_ylabel("bleeding rate (%s/s)" % unit)
    bottom.set_xlabel("time (s)   (dashed: cut, dotted: rupture)")
    for time, kind, _ in events:
        if kind in BREACH_EVENTS:
            for ax in (top, bottom):
                ax.axvline(time, color="0.4", lw=0.8, ls="--" if kind == "wall_cut" else ":")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    if bottom.get_legend_handles_labels()[0]:
        bottom.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "bleeding_rate.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="mps_run output folder of a scene with a bleeding detector")
    ap.add_argument("--out", help="where to write the pictures (default: the run folder)")
    ap.add_argument("--wall", choices=("damage", "stress"), default="damage")
    ap.add_argument("--at", type=float, action="append", help="snapshot time (repeatable)")
    ap.add_argument("--view", choices=("xy", "xz", "yz"), help="projection plane of a 3D run")
    ap.add_argument("--slab", type=float, default=0.0015, help="half-thickness (m) of a 3D slab")
    a = ap.parse_args()
    out = a.out or a.run
    os.makedirs(out, exist_ok=True)
    probes = read_csv(os.path.join(a.run, "probes.csv"))
    events = read_events(os.path.join(a.run, "events.csv"), BREACH_EVENTS + BLEEDING_EVENTS)
    frames = read_frames(a.run)
    three_d = bool(frames) and np.ptp(read_vtu(frames[0][1])["position"][:, 2]) > 0.0
    print(plot_rate(out, probes, events, three_d))
    print(plot_frames(out, a.run, events, a.wall, a.at, a.view, a.slab))


if __name__ == "__main__":
    main()
