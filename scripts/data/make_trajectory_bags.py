#!/usr/bin/env python3
"""Writes the recorded tool trajectories shipped in data/trajectories/ (their source).

    export PATH=/usr/bin:$PATH
    scripts/data/make_trajectory_bags.py [--out data/trajectories]

Trajectories 1 and 2 move one tool up and down at fixed x and z, identity orientation, sampled at
50 Hz, linear between key points.

1. The probe of config/scenes/tool_press_2d.yaml (tool `probe`, frame `probe_link`) at x = 0.15 m:

    0.0-0.3 s  approach  y 0.20 -> 0.16   (tip above the water surface at y = 0.15)
    0.3-0.7 s  press     y 0.16 -> 0.08   (tip 0.07 m under the surface)
    0.7-1.0 s  hold      y 0.08
    1.0-1.4 s  release   y 0.08 -> 0.20
    1.4-1.6 s  rest      y 0.20           (the tip out of the water: the force falls back to ~0)

   probe_press_topic.bag: geometry_msgs/PoseStamped on /tools/probe/pose, frame_id `world`.
   probe_press_tf.bag:    tf2_msgs/TFMessage on /tf, parent `world`, child `probe_link`.

2. The jaw of config/scenes/vessel.yaml (tool `jaw`, frame `jaw_link`) at x = 0.0335 m, z = 0:

    0.0-0.3 s  push     y 0.009 -> 0.003  (its face 0.5 mm above the vessel, then 6 mm down)
    0.3-0.4 s  hold     y 0.003
    0.4-0.6 s  release  y 0.003 -> 0.009
    0.6-0.7 s  rest     y 0.009

   vessel_jaw_topic.bag: PoseStamped on /tools/jaw/pose.  vessel_jaw_tf.bag: /tf, child `jaw_link`.

3. The grips of config/scenes/spinnability.yaml (tools `grip_left`, `grip_right`, frames
   `grip_left_link`, `grip_right_link`), pulled apart along x at 0.1 m/s (each at 0.05 m/s), as the
   scene's own keyframes do; the right grip is turned 180 degrees about z:

    0.0-1.0 s  pull     x -+0.00705 -> -+0.05705 (100 mm apart more)

   spinnability_grips_topic.bag: PoseStamped on /tools/grip_left/pose and /tools/grip_right/pose.
   spinnability_grips_tf.bag:    /tf with both children in one message per sample.

4. The two tools of config/scenes/aorta.yaml (tools `arch_pusher`, `side_pusher`, frames
   `arch_pusher_link`, `side_pusher_link`): the arch pusher at x = 0 comes down 6 mm on the top of
   the arch, the side pusher at y = -25 mm presses the descending part 5 mm from the right:

    0.0-0.15 s  push     arch pusher y 0.0225 -> 0.0165, side pusher x 0.0225 -> 0.0175
    0.15-0.3 s  hold

   aorta_tools_topic.bag: PoseStamped on /tools/arch_pusher/pose and /tools/side_pusher/pose.
   aorta_tools_tf.bag:    /tf with both children in one message per sample.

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
WORLD = "world"

# The two tools of config/scenes/aorta.yaml (keep the scene's trajectories the same): the arch
# pusher comes down on the top of the arch at x = 0, the side pusher presses the descending part
# from the right at y = -25 mm. Key points (t s, y or x m).
AORTA_ARCH_KEYS = [(0.0, 0.0225), (0.15, 0.0165), (0.3, 0.0165)]
AORTA_SIDE_Y = -0.025
AORTA_SIDE_KEYS = [(0.0, 0.0225), (0.15, 0.0175), (0.3, 0.0175)]


class Trajectory:
    """One tool's pose, linear between key points (t, (x, y, z)), at a fixed orientation
    (quaternion x, y, z, w)."""

    def __init__(self, tool, frame, keys, quaternion=(0.0, 0.0, 0.0, 1.0)):
        self.tool, self.frame, self.keys, self.q = tool, frame, keys, quaternion

    def position_at(self, t):
        for (t0, p0), (t1, p1) in zip(self.keys, self.keys[1:]):
            if t <= t1 + 1e-12:
                s = 0.0 if t1 == t0 else max(0.0, min(1.0, (t - t0) / (t1 - t0)))
                return tuple(round(a + s * (b - a), 9) for a, b in zip(p0, p1))
        return self.keys[-1][1]

    def duration(self):
        return self.keys[-1][0]


def vertical(tool, frame, x, z, keys):
    """A tool moving up and down at fixed x and z: keys (t, y)."""
    return Trajectory(tool, frame, [(t, (x, y, z)) for t, y in keys])


def samples(trajectories):
    """(k, stamp, [(trajectory, position)]) at RATE over the longest trajectory."""
    n = int(round(max(tr.duration() for tr in trajectories) * RATE))
    for k in range(n + 1):
        t = k / RATE
        # Integer nanoseconds: exact, platform-independent stamps.
        stamp = genpy.Time(nsecs=int(round(T0 * 1e9)) + k * int(round(1e9 / RATE)))
        yield k, stamp, [(tr, tr.position_at(t)) for tr in trajectories]


# The right grip is turned 180 degrees about z.
TURNED = (0.0, 0.0, 1.0, 0.0)
BAGS = {
    "probe_press": [vertical("probe", "probe_link", 0.15, 0.0,
                             [(0.0, 0.20), (0.3, 0.16), (0.7, 0.08), (1.0, 0.08), (1.4, 0.20),
                              (1.6, 0.20)])],
    "vessel_jaw": [vertical("jaw", "jaw_link", 0.0335, 0.0,
                            [(0.0, 0.009), (0.3, 0.003), (0.4, 0.003), (0.6, 0.009),
                             (0.7, 0.009)])],
    "spinnability_grips": [
        Trajectory("grip_left", "grip_left_link", [(0.0, (-0.00705, 0.0, 0.0)),
                                                   (1.0, (-0.05705, 0.0, 0.0))]),
        Trajectory("grip_right", "grip_right_link", [(0.0, (0.00705, 0.0, 0.0)),
                                                     (1.0, (0.05705, 0.0, 0.0))], TURNED)],
    "aorta_tools": [
        vertical("arch_pusher", "arch_pusher_link", 0.0, 0.0, AORTA_ARCH_KEYS),
        Trajectory("side_pusher", "side_pusher_link",
                   [(t, (x, AORTA_SIDE_Y, 0.0)) for t, x in AORTA_SIDE_KEYS])],
}


def write_topic_bag(path, trajectories):
    with rosbag.Bag(path, "w") as bag:
        for k, stamp, poses in samples(trajectories):
            for tr, (x, y, z) in poses:
                m = PoseStamped()
                m.header.seq = k
                m.header.stamp = stamp
                m.header.frame_id = WORLD
                m.pose.position.x, m.pose.position.y, m.pose.position.z = x, y, z
                (m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z,
                 m.pose.orientation.w) = tr.q
                bag.write(f"/tools/{tr.tool}/pose", m, t=stamp)


def write_tf_bag(path, trajectories):
    """One TFMessage per sample with every tool's transform."""
    with rosbag.Bag(path, "w") as bag:
        for k, stamp, poses in samples(trajectories):
            msg = TFMessage()
            for tr, (x, y, z) in poses:
                t = TransformStamped()
                t.header.seq = k
                t.header.stamp = stamp
                t.header.frame_id = WORLD
                t.child_frame_id = tr.frame
                t.transform.translation.x, t.transform.translation.y = x, y
                t.transform.translation.z = z
                (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
                 t.transform.rotation.w) = tr.q
                msg.transforms.append(t)
            bag.write("/tf", msg, t=stamp)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(here, "..", "..", "data", "trajectories"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for prefix, trajectories in BAGS.items():
        for suffix, writer in (("topic", write_topic_bag), ("tf", write_tf_bag)):
            path = os.path.join(args.out, f"{prefix}_{suffix}.bag")
            writer(path, trajectories)
            print(f"make_trajectory_bags: {os.path.normpath(path)} ({os.path.getsize(path)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
