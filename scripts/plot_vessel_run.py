#!/usr/bin/env python3
"""Pictures of an mps_sim_node run of the vessel scene from its recorded outputs (record.launch).

    export PATH=/usr/bin:$PATH
    scripts/plot_vessel_run.py OUTPUTS.bag [--out DIR] [--poses POSES.bag]
        [--at T ...] [--section 0.0335]

Writes into DIR (default: the bag's folder):
  force.png             the jaw's and the support's vertical force against simulation time and,
                        with --poses (e.g. data/trajectories/vessel_jaw_topic.bag), the jaw's height
  vessel_<T>.png        at simulation time T (each --at T, default: the last clouds): a side view
                        of the vessel wall (clouds/elastic) coloured by von Mises stress, and the
                        cross-section at x = --section: wall by stress, blood by pressure, tools
Needs Debian's python3-rosbag, matplotlib and numpy (no roscore).
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_node_run import cloud_array, nearest, open_run, run_arguments  # noqa: E402


def plot_forces(out, wrenches, origin, poses):
    panels = 2 if poses is not None else 1
    fig, axes = plt.subplots(panels, 1, figsize=(8, 3.0 * panels + 0.6), sharex=True, squeeze=False)
    ax = axes[0, 0]
    for tool, msgs in sorted(wrenches.items()):
        t = np.array([m.header.stamp.to_sec() - origin for m in msgs])
        fy = np.array([m.wrench.force.y for m in msgs])
        ax.plot(t, fy, lw=0.8, label=f"{tool}: $f_y$")
    ax.axhline(0.0, color="0.8", lw=0.8)
    ax.set_ylabel("force on the tool (N)")
    ax.set_title("tool wrenches (tool frame): the jaw is pushed up, the support down")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    if poses is not None:
        axes[1, 0].plot(poses[:, 0], 1e3 * poses[:, 2], color="C2")
        axes[1, 0].set_ylabel("jaw height y (mm)")
        axes[1, 0].grid(alpha=0.3)
    axes[-1, 0].set_xlabel("simulation time (s)")
    fig.tight_layout()
    path = os.path.join(out, "force.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_vessel(path, clouds, origin, section, title):
    wall = cloud_array(clouds["elastic"]) if clouds.get("elastic") is not None else None
    if wall is None or len(wall) == 0:
        return None
    fig, (side, cut) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [2, 1]})
    vmax = max(float(np.percentile(wall["von_mises_stress"], 99)), 1.0)
    sc = side.scatter(1e3 * wall["x"], 1e3 * wall["y"], c=wall["von_mises_stress"], s=2,
                      cmap="inferno", vmin=0.0, vmax=vmax)
    tools = cloud_array(clouds["tools"]) if clouds.get("tools") is not None else None
    if tools is not None:
        side.scatter(1e3 * tools["x"], 1e3 * tools["y"], c="#3a6ea5", s=2)
    side.set_aspect("equal")
    side.set_xlabel("x (mm)")
    side.set_ylabel("y (mm)")
    side.set_title("side view: vessel wall by von Mises stress, tools blue")
    fig.colorbar(sc, ax=side, shrink=0.7).set_label("von Mises stress (Pa)")
    half = 0.6e-3
    w = wall[np.abs(wall["x"] - section) < half]
    cut.scatter(1e3 * w["z"], 1e3 * w["y"], c=w["von_mises_stress"], s=14, cmap="inferno",
                vmin=0.0, vmax=vmax, marker="s")
    if clouds.get("fluid") is not None:
        f = cloud_array(clouds["fluid"])
        f = f[np.abs(f["x"] - section) < half]
        if len(f):
            pc = cut.scatter(1e3 * f["z"], 1e3 * f["y"], c=f["pressure"], s=14, cmap="viridis")
            fig.colorbar(pc, ax=cut, shrink=0.7).set_label("blood pressure (Pa)")
    if tools is not None:
        k = tools[np.abs(tools["x"] - section) < half]
        cut.scatter(1e3 * k["z"], 1e3 * k["y"], c="#3a6ea5", s=14, marker="s")
    cut.set_aspect("equal")
    cut.set_xlabel("z (mm)")
    cut.set_title(f"cross-section at x = {1e3 * section:.1f} mm")
    stamp = clouds["elastic"].header.stamp.to_sec()
    fig.suptitle(f"{title}: simulation time {stamp - origin:.3f} s")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def main():
    ap = run_arguments(__doc__.split("\n")[0])
    ap.add_argument("--section", type=float, default=0.0335, help="x of the cross-section (m)")
    args = ap.parse_args()
    out, wrenches, clouds, origin, poses = open_run(args, "plot_vessel_run")
    written = [plot_forces(out, wrenches, origin, poses)] if wrenches else []
    if clouds["elastic"]:
        picks = {f"vessel_{t:g}.png": {k: nearest(v, origin, t) for k, v in clouds.items()}
                 for t in args.at}
        picks["vessel_last.png"] = {k: (v[-1] if v else None) for k, v in clouds.items()}
        for name, pick in picks.items():
            p = plot_vessel(os.path.join(out, name), pick, origin, args.section, "vessel")
            if p:
                written.append(p)
    else:
        print("plot_vessel_run: no clouds/elastic in the bag: no vessel pictures", file=sys.stderr)
    print("plot_vessel_run: " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
