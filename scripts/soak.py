#!/usr/bin/env python3
"""Soak driver for mps_sim_node in lock-step mode (scripts/soak.sh starts roscore and the node).

It plays the probe press of scripts/data/make_trajectory_bags.py (1.6 s: approach, press, hold,
release, rest) in a loop for ever, with stamps that keep increasing, and keeps the node busy:
poses are published only up to WINDOW s of simulated time ahead of the node's status.sim_time,
so the node always has work and the driver never floods it. Every SAMPLE s (wall clock) it
writes one row of OUT/soak.csv:

  wall_s, sim_s, rss_mb (the node's resident memory, from /proc), wall_per_sim (wall seconds per
  simulated second over the last sample: the step latency), rollbacks, events, lag_s,
  solver_iterations and max_density_error (of the node's last step: the water's state, which
  sets the PPE's cost, so that a change in latency can be told from a leak)

and at the end OUT/soak.png and OUT/summary.txt: memory and latency in the first and the last
tenth of the run, and their growth.

Usage: soak.py --node-pid PID [--minutes M] [--out DIR] [--sample S]
"""
import argparse
import os
import sys
import time

import rospy
from geometry_msgs.msg import PoseStamped
from mps_sim.msg import SimStatus

PERIOD = 1.6   # s, one press cycle
WINDOW = 0.2   # s of sim time published ahead of the node
RATE = 50.0    # Hz of poses (as the shipped bags)
X = 0.15       # m, the probe's x in tool_press_2d


def probe_y(t):
    """The shipped probe press (make_trajectory_bags.py), repeated every PERIOD s."""
    keys = [(0.0, 0.20), (0.3, 0.16), (0.7, 0.08), (1.0, 0.08), (1.4, 0.20), (1.6, 0.20)]
    t = t % PERIOD
    for (t0, y0), (t1, y1) in zip(keys, keys[1:]):
        if t <= t1:
            return y0 + (y1 - y0) * (t - t0) / (t1 - t0)
    return keys[-1][1]


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return float(line.split()[1]) / 1024.0
    return float("nan")


def summarise(rows, out):
    n = max(1, len(rows) // 10)
    first, last = rows[:n], rows[-n:]

    def mean(rs, k):
        return sum(r[k] for r in rs) / len(rs)

    lines = [
        f"run: {rows[-1]['wall_s']:.0f} s wall, {rows[-1]['sim_s']:.1f} s simulated "
        f"({rows[-1]['sim_s'] / PERIOD:.0f} press cycles), {len(rows)} samples",
        f"memory (RSS): first tenth {mean(first, 'rss_mb'):.1f} MB, last tenth "
        f"{mean(last, 'rss_mb'):.1f} MB, growth {mean(last, 'rss_mb') - mean(first, 'rss_mb'):+.1f} MB",
        f"latency (wall s per simulated s): first tenth {mean(first, 'wall_per_sim'):.3f}, last "
        f"tenth {mean(last, 'wall_per_sim'):.3f}, ratio "
        f"{mean(last, 'wall_per_sim') / mean(first, 'wall_per_sim'):.3f}",
        f"rollbacks {rows[-1]['rollbacks']:.0f}, engine events {rows[-1]['events']:.0f}",
    ]
    with open(os.path.join(out, "summary.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
        w = [r["wall_s"] / 60 for r in rows]
        ax[0].plot(w, [r["rss_mb"] for r in rows])
        ax[0].set_ylabel("node RSS (MB)")
        ax[1].plot(w, [r["wall_per_sim"] for r in rows])
        ax[1].set_ylabel("wall s per simulated s")
        ax[1].set_xlabel("wall time (min)")
        fig.suptitle("mps_sim_node soak, lock-step, looping probe press (tool_press_2d)")
        fig.tight_layout()
        fig.savefig(os.path.join(out, "soak.png"), dpi=100)
    except ImportError:
        pass


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--minutes", type=float, default=20.0)
    ap.add_argument("--out", default="out/soak")
    ap.add_argument("--sample", type=float, default=10.0, help="s between rows")
    ap.add_argument("--node-pid", type=int, required=True, help="the node's process id")
    args = ap.parse_args(rospy.myargv()[1:])
    os.makedirs(args.out, exist_ok=True)
    rospy.init_node("soak_driver")
    pid = args.node_pid
    status = {"msg": None}
    rospy.Subscriber("status", SimStatus, lambda m: status.update(msg=m), queue_size=10)
    pub = rospy.Publisher("tools/probe/pose", PoseStamped, queue_size=1000)
    deadline = time.time() + 30.0  # poses sent before the node subscribes would be lost
    while (pub.get_num_connections() == 0 or status["msg"] is None) and time.time() < deadline:
        time.sleep(0.1)
    if pub.get_num_connections() == 0 or status["msg"] is None:
        sys.exit("soak: the node neither subscribed to tools/probe/pose nor sent status in 30 s")
    base = rospy.Time(100.0)  # the stamp of sim time 0 (the node anchors on the first stamp)
    sent = 0                  # poses published
    start = time.time()
    rows, last_sample = [], None
    with open(os.path.join(args.out, "soak.csv"), "w") as csv:
        csv.write("wall_s,sim_s,rss_mb,wall_per_sim,rollbacks,events,lag_s,solver_iterations,"
                  "max_density_error\n")
        while not rospy.is_shutdown() and time.time() - start < 60.0 * args.minutes:
            sim = status["msg"].sim_time if status["msg"] else 0.0
            while sent / RATE <= sim + WINDOW:
                t = sent / RATE
                msg = PoseStamped()
                msg.header.stamp = base + rospy.Duration(t)
                msg.header.frame_id = "world"
                msg.pose.position.x, msg.pose.position.y = X, probe_y(t)
                msg.pose.orientation.w = 1.0
                pub.publish(msg)
                sent += 1
            now = time.time()
            if status["msg"] and (last_sample is None or now - last_sample[0] >= args.sample):
                s = status["msg"]
                if last_sample is not None and s.sim_time > last_sample[1]:
                    row = dict(wall_s=now - start, sim_s=s.sim_time, rss_mb=rss_mb(pid),
                               wall_per_sim=(now - last_sample[0]) / (s.sim_time - last_sample[1]),
                               rollbacks=s.rollbacks, events=s.events, lag_s=s.lag,
                               solver_iterations=s.solver_iterations,
                               max_density_error=s.max_density_error)
                    rows.append(row)
                    csv.write(",".join(f"{row[k]:.6g}" for k in row) + "\n")
                    csv.flush()
                last_sample = (now, s.sim_time)
            time.sleep(0.005)
    if len(rows) < 2:
        sys.exit("soak: fewer than two samples (is the node publishing status?)")
    summarise(rows, args.out)


if __name__ == "__main__":
    main()
