#!/usr/bin/env python3
"""Pictures of an mps_sim_node run from its recorded outputs (record.launch).

    export PATH=/usr/bin:$PATH
    scripts/plot_node_run.py OUTPUTS.bag [--out DIR] [--poses POSES.bag]
        [--at T ...] [--surface 0.15 --width 0.04 --density 1000 --g 9.81] [--plane xy]

Writes into DIR (default: the bag's folder):
  force.png           the tool's force (fx, fy; N/m in 2D) against simulation time. With --poses
                      (the bag of tool poses that drove the run, e.g. data/trajectories/
                      probe_press_topic.bag) a second panel shows the tool's height, and the force
                      panel the hydrostatic estimate rho g depth width of the tip below --surface.
  snapshot.png        the last clouds/fluid, clouds/solid and clouds/tools of the bag: fluid
                      coloured by pressure (Pa), walls grey, tool dark red
  snapshot_<T>.png    the same for the clouds nearest to simulation time T (each --at T)

Simulation time is the header stamp minus the node's clock origin (status: stamp - sim_time);
for poses, the stamp minus the first pose stamp (lock-step: the first pose is sim time 0).
Needs Debian's python3-rosbag, matplotlib and numpy (no roscore).
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import rosbag  # noqa: E402

CLOUDS = ("fluid", "solid", "tools", "elastic")


def cloud_array(msg):
    """PointCloud2 (float32 fields) -> numpy structured array."""
    names = [f.name for f in msg.fields]
    dtype = np.dtype({"names": names, "formats": ["<f4"] * len(names),
                      "offsets": [f.offset for f in msg.fields], "itemsize": msg.point_step})
    return np.frombuffer(bytes(msg.data), dtype=dtype, count=msg.width * msg.height)


def read_outputs(path):
    wrenches, statuses, clouds = {}, [], {k: [] for k in CLOUDS}
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        for topic, msg, _ in bag.read_messages():
            kind = topics[topic].msg_type
            if kind == "geometry_msgs/WrenchStamped":
                tool = topic.rstrip("/").split("/")[-2]
                wrenches.setdefault(tool, []).append(msg)
            elif kind == "mps_sim/SimStatus":
                statuses.append(msg)
            elif kind == "sensor_msgs/PointCloud2":
                name = topic.rstrip("/").split("/")[-1]
                if name in clouds:
                    clouds[name].append(msg)
    return wrenches, statuses, clouds


def clock_origin(statuses, wrenches):
    offsets = sorted(s.header.stamp.to_sec() - s.sim_time for s in statuses if s.sim_time > 0)
    if offsets:
        return offsets[len(offsets) // 2]
    firsts = [w[0].header.stamp.to_sec() for w in wrenches.values() if w]
    return min(firsts) if firsts else 0.0


def read_poses(path):
    """(time, x, y, z) of the first tool in a pose bag (PoseStamped topics or /tf)."""
    rows = []
    with rosbag.Bag(path) as bag:
        topics = bag.get_type_and_topic_info().topics
        for topic, msg, _ in bag.read_messages():
            kind = topics[topic].msg_type
            if kind == "geometry_msgs/PoseStamped":
                p = msg.pose.position
                rows.append((msg.header.stamp.to_sec(), p.x, p.y, p.z))
            elif kind == "tf2_msgs/TFMessage":
                for tr in msg.transforms:
                    p = tr.transform.translation
                    rows.append((tr.header.stamp.to_sec(), p.x, p.y, p.z))
    if not rows:
        return None
    a = np.array(sorted(rows))
    a[:, 0] -= a[0, 0]
    return a


def plot_force(out, tool, msgs, origin, poses, args):
    t = np.array([m.header.stamp.to_sec() - origin for m in msgs])
    fx = np.array([m.wrench.force.x for m in msgs])
    fy = np.array([m.wrench.force.y for m in msgs])
    panels = 2 if poses is not None else 1
    fig, axes = plt.subplots(panels, 1, figsize=(8, 3.2 * panels + 0.6), sharex=True,
                             squeeze=False)
    ax = axes[0, 0]
    ax.axhline(0.0, color="0.8", lw=0.8)
    ax.plot(t, fy, "-", color="C0", lw=1.0, marker=".", ms=3, label="$f_y$ (MPS, per step batch)")
    ax.plot(t, fx, "-", color="C1", lw=0.8, alpha=0.8, label="$f_x$")
    if len(t) >= 5:
        k = 5
        smooth = np.convolve(fy, np.ones(k) / k, mode="same")
        ax.plot(t[k // 2:-(k // 2)], smooth[k // 2:-(k // 2)], color="C0", lw=2.2, alpha=0.5,
                label=f"$f_y$, running mean of {k}")
    if poses is not None:
        depth = np.clip(args.surface - poses[:, 2], 0.0, None)
        ax.plot(poses[:, 0], args.density * args.g * depth * args.width, "k--", lw=1.2,
                label=r"hydrostatic $\rho g d w$ on the tip")
    ax.set_ylabel("force on the tool (N/m in 2D)")
    ax.set_title(f"tool '{tool}': wrench in the tool frame")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    if poses is not None:
        ax2 = axes[1, 0]
        ax2.plot(poses[:, 0], poses[:, 2], color="C2", lw=1.5, label="tool tip height $y$")
        ax2.axhline(args.surface, color="C9", ls=":", lw=1.5, label="water surface at rest")
        ax2.set_ylabel("y (m)")
        ax2.legend(loc="lower right", fontsize=8)
        ax2.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("simulation time (s)")
    fig.tight_layout()
    path = os.path.join(out, "force.png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def nearest(msgs, origin, t):
    if not msgs:
        return None
    return min(msgs, key=lambda m: abs(m.header.stamp.to_sec() - origin - t))


def plot_snapshot(path, fluid, solid, tools, origin, plane, title):
    i, j = {"xy": ("x", "y"), "xz": ("x", "z"), "yz": ("y", "z")}[plane]
    fig, ax = plt.subplots(figsize=(7, 6))
    pts = [cloud_array(m) for m in (fluid, solid, tools) if m is not None]
    allx = np.concatenate([p[i] for p in pts]) if pts else np.zeros(1)
    ally = np.concatenate([p[j] for p in pts]) if pts else np.zeros(1)
    pad = 0.02 * max(np.ptp(allx), np.ptp(ally), 1e-3)
    ax.set_xlim(allx.min() - pad, allx.max() + pad)
    ax.set_ylim(ally.min() - pad, ally.max() + pad)
    ax.set_aspect("equal")
    # Marker size from the particle spacing (nearest-neighbour distance in the fluid).
    spacing = None
    if fluid is not None and fluid.width > 1:
        f = cloud_array(fluid)
        xy = np.stack([f[i], f[j]], axis=1)[:2000]
        d = np.sqrt(((xy[:, None, :] - xy[None, :, :]) ** 2).sum(-1))
        d[d == 0] = np.inf
        spacing = float(np.median(d.min(axis=1)))
    fig.canvas.draw()
    if spacing:
        x0 = ax.transData.transform((0, 0))[0]
        x1 = ax.transData.transform((spacing, 0))[0]
        size = (0.9 * abs(x1 - x0) * 72.0 / fig.dpi) ** 2
    else:
        size = 8.0
    if solid is not None and solid.width:
        s = cloud_array(solid)
        ax.scatter(s[i], s[j], s=size, c="0.6", marker="s", lw=0, label="walls")
    if tools is not None and tools.width:
        k = cloud_array(tools)
        ax.scatter(k[i], k[j], s=size, c="#8b1a1a", marker="s", lw=0, label="tool")
    if fluid is not None and fluid.width:
        f = cloud_array(fluid)
        sc = ax.scatter(f[i], f[j], s=size, c=f["pressure"], cmap="viridis", lw=0,
                        vmin=0.0, vmax=max(float(np.percentile(f["pressure"], 99)), 1.0))
        cb = fig.colorbar(sc, ax=ax, shrink=0.8)
        cb.set_label("fluid pressure (Pa)")
    stamp = next(m for m in (fluid, solid, tools) if m is not None).header.stamp.to_sec()
    ax.set_title(f"{title}: simulation time {stamp - origin:.3f} s")
    ax.set_xlabel(f"{i} (m)")
    ax.set_ylabel(f"{j} (m)")
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=2, fontsize=8,
              markerscale=1.5)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def run_arguments(description):
    """The arguments every node-run plotter takes: the outputs bag, --out, --poses, --at."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("bag")
    ap.add_argument("--out")
    ap.add_argument("--poses", help="bag of the tool poses that drove the run")
    ap.add_argument("--at", type=float, action="append", default=[],
                    help="also a snapshot of the clouds nearest to this simulation time (s)")
    return ap


def open_run(args, who):
    """(out dir, wrenches, clouds, clock origin, poses) of the run in args.bag."""
    if not os.path.isfile(args.bag):
        sys.exit(f"{who}: {args.bag}: no such file")
    out = args.out or os.path.dirname(os.path.abspath(args.bag))
    os.makedirs(out, exist_ok=True)
    wrenches, statuses, clouds = read_outputs(args.bag)
    origin = clock_origin(statuses, wrenches)
    poses = read_poses(args.poses) if args.poses else None
    return out, wrenches, clouds, origin, poses


def main():
    ap = run_arguments(__doc__.split("\n")[0])
    ap.add_argument("--surface", type=float, default=0.15, help="water surface at rest (m)")
    ap.add_argument("--width", type=float, default=0.04, help="tool width (m)")
    ap.add_argument("--density", type=float, default=1000.0)
    ap.add_argument("--g", type=float, default=9.81)
    ap.add_argument("--plane", choices=("xy", "xz", "yz"), default="xy")
    args = ap.parse_args()
    out, wrenches, clouds, origin, poses = open_run(args, "plot_node_run")
    written = []
    for tool in sorted(wrenches)[:1]:
        written.append(plot_force(out, tool, wrenches[tool], origin, poses, args))
    if not wrenches:
        print("plot_node_run: no wrenches in the bag: no force.png", file=sys.stderr)
    if any(clouds.values()):
        last = {k: (v[-1] if v else None) for k, v in clouds.items()}
        written.append(plot_snapshot(os.path.join(out, "snapshot.png"), last["fluid"],
                                     last["solid"], last["tools"], origin, args.plane,
                                     "last clouds"))
        for t in args.at:
            near = {k: nearest(v, origin, t) for k, v in clouds.items()}
            written.append(plot_snapshot(os.path.join(out, f"snapshot_{t:g}.png"), near["fluid"],
                                         near["solid"], near["tools"], origin, args.plane,
                                         "clouds"))
    else:
        print("plot_node_run: no clouds in the bag: no snapshot", file=sys.stderr)
    print("plot_node_run: " + ", ".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
