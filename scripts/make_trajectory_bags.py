#!/usr/bin/python3
"""Writes the recorded tool trajectories shipped in test/data/bags/ (this script is their source).

    export PATH=/usr/bin:$PATH
    /usr/bin/python3 scripts/make_trajectory_bags.py [--out test/data/bags]

The probe of config/scenes/tool_press_2d.yaml (tool `probe`, frame `probe_link`) at x = 0.15 m,
identity orientation, sampled at 50 Hz:

    0.0-0.3 s  approach  y 0.20 -> 0.16   (tip above the water surface at y = 0.15)
    0.3-0.7 s  press     y 0.16 -> 0.08   (tip 0.07 m under the surface)
    0.7-1.0 s  hold      y 0.08
    1.0-1.4 s  release   y 0.08 -> 0.20
    1.4-1.6 s  rest      y 0.20           (the tip out of the water: the force falls back to ~0)

probe_press_topic.bag: geometry_msgs/PoseStamped on /tools/probe/pose, frame_id `world`.
probe_press_tf.bag:    tf2_msgs/TFMessage on /tf, parent `world`, child `probe_link`.

Stamps and bag times start at T0 = 100 s (a fixed, non-zero time: re-running the script gives the
same bytes). No /clock is recorded: `rosbag play --clock` publishes it from the bag times.
Needs Debian's python3-rosbag, python3-geometry-msgs and python3-tf2-msgs.
"""
import argparse
import os
import sys

import genpy
import rosbag
from geometry_msgs.msg import PoseStamped, TransformStamped
from tf2_msgs.msg import TFMessage

T0 = 100.0          # s, stamp of the first sample
RATE = 50.0         # Hz
X = 0.15            # m
# (time, y) key points, linear in between
KEYS = [(0.0, 0.20), (0.3, 0.16), (0.7, 0.08), (1.0, 0.08), (1.4, 0.20), (1.6, 0.20)]
TOOL, FRAME, WORLD = "probe", "probe_link", "world"


def y_at(t):
    for (t0, y0), (t1, y1) in zip(KEYS, KEYS[1:]):
        if t <= t1 + 1e-12:
            s = 0.0 if t1 == t0 else max(0.0, min(1.0, (t - t0) / (t1 - t0)))
            return y0 + s * (y1 - y0)
    return KEYS[-1][1]


def samples():
    n = int(round(KEYS[-1][0] * RATE))
    for k in range(n + 1):
        t = k / RATE
        # Integer nanoseconds: exact, platform-independent stamps.
        stamp = genpy.Time(nsecs=int(round(T0 * 1e9)) + k * int(round(1e9 / RATE)))
        yield k, stamp, round(y_at(t), 9)


def write_topic_bag(path):
    with rosbag.Bag(path, "w") as bag:
        for k, stamp, y in samples():
            m = PoseStamped()
            m.header.seq = k
            m.header.stamp = stamp
            m.header.frame_id = WORLD
            m.pose.position.x, m.pose.position.y, m.pose.position.z = X, y, 0.0
            m.pose.orientation.w = 1.0
            bag.write(f"/tools/{TOOL}/pose", m, t=stamp)


def write_tf_bag(path):
    with rosbag.Bag(path, "w") as bag:
        for k, stamp, y in samples():
            tr = TransformStamped()
            tr.header.seq = k
            tr.header.stamp = stamp
            tr.header.frame_id = WORLD
            tr.child_frame_id = FRAME
            tr.transform.translation.x, tr.transform.translation.y = X, y
            tr.transform.translation.z = 0.0
            tr.transform.rotation.w = 1.0
            bag.write("/tf", TFMessage(transforms=[tr]), t=stamp)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "test", "data", "bags"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, writer in (("probe_press_topic.bag", write_topic_bag),
                         ("probe_press_tf.bag", write_tf_bag)):
        path = os.path.join(args.out, name)
        writer(path)
        print(f"make_trajectory_bags: {os.path.normpath(path)} ({os.path.getsize(path)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
