#!/usr/bin/env python3
"""Pictures of a bubble run (bubble_2d / bubble_3d) from mps_run's output folder.

    build/devel/lib/mps_sim/mps_run config/scenes/bubble_2d.yaml --out out/bubble
    scripts/plot_bubble.py out/bubble [--compare out/bubble_no_st] [--out DIR]

Writes into DIR (default: the run's folder):
  bubble_path.png       the bubble's height, rise velocity, aspect ratio and air particles in
                        the bubble against time, with the events (screen formed, burst, gone);
                        --compare adds a second run (e.g. without surface tension) to each panel
  bubble_frames.png     snapshots of the water and air (a slice through the middle in 3D) at six
                        times from the start to after the burst (and
                        bubble_frames_no_surface_tension.png of the --compare run)
Reads probes.csv, events.csv and the VTU frames listed in the .pvd file (ASCII VTU, as mps_run
writes them). Needs matplotlib and numpy.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from mps_output import read_csv, read_events, read_frames, read_vtu  # noqa: E402

EVENTS = ("screen_formed", "bubble_burst", "bubble_gone")


def plot_path(out, runs):
    fig, axes = plt.subplots(4, 1, figsize=(8, 10), sharex=True)
    for k, (label, (probes, events)) in enumerate(runs.items()):
        t = probes["time"]
        height = probes.get("bubble_y") if "bubble_z" not in probes else probes["bubble_z"]
        rise = probes.get("rise_y") if "rise_z" not in probes else probes["rise_z"]
        axes[0].plot(t, 1e3 * height, label=label)
        axes[1].plot(t, rise, label=label)
        axes[2].plot(t, probes["aspect_ratio"], label=label)
        axes[3].plot(t, probes["bubble_air"], label=label)
        for time, kind, _ in events:
            for ax in axes:
                ax.axvline(time, color="C%d" % k, alpha=0.5, lw=0.8, ls={"screen_formed": ":", "bubble_burst": "--",
                                                          "bubble_gone": "-"}[kind])
    axes[0].set_ylabel("bubble centroid height (mm)")
    axes[1].set_ylabel("rise velocity (m/s)")
    axes[2].set_ylabel("aspect ratio")
    axes[2].set_ylim(0.9, 3.0)
    axes[3].set_ylabel("air particles in the bubble")
    axes[3].set_xlabel("time (s)   (lines: screen formed ..., burst - -, gone -)")
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "bubble_path.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_frames(out, run, events, name="bubble_frames.png"):
    frames = read_frames(run)
    if not frames:
        return None
    end = frames[-1][0]
    burst = next((t for t, k, _ in events if k == "bubble_burst"), end)
    wanted = list(np.linspace(0.0, burst, 4)) + [min(burst + 0.01, end), min(burst + 0.05, end)]
    fig, axes = plt.subplots(1, len(wanted), figsize=(2.4 * len(wanted), 3.6))
    for ax, t in zip(axes, wanted):
        time, path = min(frames, key=lambda f: abs(f[0] - t))
        v = read_vtu(path)
        x = v["position"]
        three_d = np.ptp(x[:, 2]) > 0.0
        keep = np.ones(len(x), bool)
        if three_d:  # a slice two particles thick through the middle
            mid = 0.5 * (x[:, 1].min() + x[:, 1].max())
            keep = np.abs(x[:, 1] - mid) < 1e-3
        up = 2 if three_d else 1
        fluid = (v["kind"] == 0) & keep
        air = fluid & (v["material"] == 0)
        water = fluid & (v["material"] != 0)
        wall = (v["kind"] != 0) & keep
        ax.scatter(1e3 * x[wall, 0], 1e3 * x[wall, up], s=2, c="0.5")
        ax.scatter(1e3 * x[water, 0], 1e3 * x[water, up], s=2, c="tab:blue")
        ax.scatter(1e3 * x[air, 0], 1e3 * x[air, up], s=4, c="tab:red")
        ax.set_title("t = %.3f s" % time, fontsize=9)
        ax.set_aspect("equal")
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("water (blue) and air (red)" + (", slice through the middle" if three_d else ""))
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", help="mps_run output folder of a bubble scene")
    ap.add_argument("--compare", help="a second run (e.g. without surface tension)")
    ap.add_argument("--out", help="where to write the pictures (default: the run folder)")
    a = ap.parse_args()
    out = a.out or a.run
    os.makedirs(out, exist_ok=True)
    runs = {"with surface tension" if a.compare else os.path.basename(a.run.rstrip("/")):
            (read_csv(os.path.join(a.run, "probes.csv")), read_events(os.path.join(a.run, "events.csv"), EVENTS))}
    if a.compare:
        runs["without"] = (read_csv(os.path.join(a.compare, "probes.csv")),
                           read_events(os.path.join(a.compare, "events.csv"), EVENTS))
    print(plot_path(out, runs))
    print(plot_frames(out, a.run, runs[next(iter(runs))][1]))
    if a.compare:
        print(plot_frames(out, a.compare, runs["without"][1], "bubble_frames_no_surface_tension.png"))


if __name__ == "__main__":
    main()
