#!/usr/bin/env python3
"""Snapshots of a spinnability run (mps_run with VTU frames): the thread before and after break.

    export PATH=/usr/bin:$PATH OMP_WAIT_POLICY=passive
    build/devel/lib/mps_sim/mps_run config/scenes/spinnability.yaml --out out/spin --quiet
    scripts/plot_spinnability.py out/spin [--out DIR] [--times T ...]
        [--slab L]

Reads the run's PVD series (frames/frame_*.vtu) and RUN_DIR/events.csv and writes
  DIR/thread.png   a column of snapshots (side view, x-y) of the particles in the slab
                   |z| < L (default: the spacing, i.e. the two middle layers of the 3D block;
                   all particles in 2D): fluid coloured by the polymer stress tau_xx, grips grey;
                   by default the first frame, two frames before the break, the frame after it
                   and the last frame, each titled with its time.
  DIR/thread_<t>.png  one picture per snapshot.
  DIR/neck.png     the thread's neck against the stretch (the time times the scene's pull
                   speed, 0.1 m/s): the probe neck_area of RUN_DIR/probes.csv (the least cross-section
                   of the fluid between the grips, sim/probes.cpp), with the radius of a round
                   thread of that area on the right, the break marked.
DIR defaults to RUN_DIR.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mps_output import KIND_FLUID, read_csv, read_frames, read_vtu  # noqa: E402

PULL_SPEED = 0.1  # m/s: the shipped scene's grips part at this speed


def read_series(run_dir):
    """(time, VTU path) of each frame, from the run's PVD collection."""
    series = read_frames(run_dir)
    if not series:
        sys.exit(f"no .pvd in {run_dir} (run mps_run without --no-frames)")
    return series


def read_break_time(run_dir):
    path = os.path.join(run_dir, "events.csv")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        for row in csv.DictReader(f):
            if row["type"] == "thread_broke":
                return float(row["time"]), float(row["value"])
    return None


def spacing_of(frame):
    """The lattice spacing: the least distance between the first fluid particles at t = 0."""
    pos = frame["position"][frame["kind"] == KIND_FLUID][:200]
    d = np.linalg.norm(pos[:, None, :] - pos[None, :, :], axis=2)
    return float(d[d > 0].min())


def draw(ax, frame, vmax, slab):
    pos, kind = frame["position"], frame["kind"]
    cut = np.abs(pos[:, 2]) < slab
    pos, kind = pos[cut], kind[cut]
    fluid = kind == KIND_FLUID
    ax.scatter(pos[~fluid, 0] * 1e3, pos[~fluid, 1] * 1e3, s=2, c="0.6", lw=0)
    sc = ax.scatter(pos[fluid, 0] * 1e3, pos[fluid, 1] * 1e3, s=4, lw=0,
                    c=frame.get("tau_xx", np.zeros(len(cut)))[cut][fluid], cmap="viridis",
                    vmin=0.0, vmax=vmax)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return sc


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("--out")
    ap.add_argument("--times", type=float, nargs="*", help="snapshot times (s)")
    ap.add_argument("--slab", type=float, help="half thickness (m) of the cut shown")
    args = ap.parse_args()
    out = args.out or args.run_dir
    os.makedirs(out, exist_ok=True)
    series = read_series(args.run_dir)
    frames = [read_vtu(f) for _, f in series]
    times = np.array([t for t, _ in series])
    broke = read_break_time(args.run_dir)
    l0 = spacing_of(frames[0])
    three_d = np.ptp(frames[0]["position"][:, 2]) > 0
    slab = args.slab if args.slab else (l0 if three_d else np.inf)
    if args.times:
        picks = sorted({int(np.argmin(abs(times - t))) for t in args.times})
    else:
        picks = {0, len(frames) - 1}
        if broke:
            after = int(np.searchsorted(times, broke[0]))
            picks |= {max(after - 2, 0), max(after - 1, 0), min(after, len(frames) - 1)}
        picks = sorted(picks)
    fluid_tau = np.concatenate([f["tau_xx"][f["kind"] == KIND_FLUID] for f in frames
                                if "tau_xx" in f])
    vmax = float(np.percentile(fluid_tau, 99)) if fluid_tau.size else 1.0
    fig, axes = plt.subplots(len(picks), 1, figsize=(5.5, 2.6 * len(picks)), squeeze=False,
                             constrained_layout=True)
    for ax, k in zip(axes[:, 0], picks):
        sc = draw(ax, frames[k], vmax, slab)
        state = ""
        if broke:
            state = " (after break)" if times[k] >= broke[0] else " (before break)"
        ax.set_title(f"t = {times[k]:.3f} s{state}", fontsize=9)
        single, sax = plt.subplots(figsize=(7, 2.4))
        draw(sax, frames[k], vmax, slab)
        sax.set_title(f"t = {times[k]:.3f} s{state}", fontsize=9)
        single.colorbar(sax.collections[-1], ax=sax, label="tau_xx (Pa)")
        single.tight_layout()
        single.savefig(os.path.join(out, f"thread_{times[k]:.3f}.png"), dpi=110)
        plt.close(single)
    fig.colorbar(sc, ax=axes[:, 0].tolist(), label="polymer stress tau_xx (Pa)", shrink=0.8)
    head = f"break at t = {broke[0]:.3f} s, stretch {1e3 * broke[1]:.1f} mm" if broke else \
        "no break"
    fig.suptitle(f"{os.path.basename(os.path.normpath(args.run_dir))}: {head}", fontsize=10)
    fig.savefig(os.path.join(out, "thread.png"), dpi=110)
    print(f"wrote {out}/thread.png ({len(picks)} snapshots; {head})")
    probes = read_csv(os.path.join(args.run_dir, "probes.csv"))
    if "neck_area" not in probes:
        print("no neck_area column in probes.csv: neck.png not written")
        return
    stretch = 1e3 * PULL_SPEED * probes["time"]
    area = 1e6 * probes["neck_area"]
    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.plot(stretch, area, "-", lw=1.2)
    rax = ax.secondary_yaxis("right", functions=(lambda a: np.sqrt(np.maximum(a, 0) / np.pi),
                                                 lambda r: np.pi * r * r))
    rax.set_ylabel("radius of a round thread (mm)")
    if broke:
        ax.axvline(1e3 * broke[1], color="tab:red", ls="--",
                   label=f"thread_broke (stretch {1e3 * broke[1]:.1f} mm)")
        ax.legend(fontsize=8)
    ax.set_xlabel("stretch (mm)")
    ax.set_ylabel("neck area (mm²)")
    ax.set_yscale("log")
    ax.set_title("the neck: the least cross-section of the fluid between the grips", fontsize=9)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "neck.png"), dpi=110)
    print(f"wrote {out}/neck.png")


if __name__ == "__main__":
    main()
