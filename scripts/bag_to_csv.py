#!/usr/bin/env python3
"""Turns a bag of mps_sim_node outputs (record.launch) into CSV files.

    export PATH=/usr/bin:$PATH
    scripts/bag_to_csv.py OUTPUTS.bag [--out DIR]

Writes into DIR (default: the bag's folder):
  wrench.csv            time, fx, fy, fz, tx, ty, tz of the (first) tool, from tools/<tool>/wrench
  wrench_<tool>.csv     the same for every tool, when the bag has more than one
  status.csv            every SimStatus field (status topic), one row per message
  events.csv            time, type, message: each change of status.last_warning, and every
                        bleeding event (sequence, phase, position, rate, cumulative volume)

`time` is the simulation time (s since the simulation started): the header stamp minus the node's
clock origin, which status messages give (header.stamp - sim_time). Without status in the bag it
is the stamp minus the first wrench stamp. Forces are N (N/m in 2D), torques N m (N in 2D), in
the tool frame. Needs Debian's python3-rosbag (no roscore; message classes come from the bag).
"""
import argparse
import csv
import os
import re
import sys

import rosbag

STATUS_FIELDS = ["sim_time", "real_time_factor", "lag", "dt", "dt_bound", "substeps",
                 "solver_iterations", "solver_residual", "max_density_error", "fluid_particles",
                 "wall_particles", "tool_particles", "rollbacks", "events", "paused", "mode",
                 "last_warning"]
BLEEDING_PHASES = {0: "start", 1: "ongoing", 2: "stop"}
WRENCH_TOPIC = re.compile(r"^(?:.*/)?tools/([^/]+)/wrench$")


def stamp(msg):
    return msg.header.stamp.to_sec()


def read(bag_path):
    wrenches, statuses, bleeding = {}, [], []
    with rosbag.Bag(bag_path) as bag:
        info = bag.get_type_and_topic_info().topics
        for topic, msg, _ in bag.read_messages():
            kind = info[topic].msg_type
            if kind == "geometry_msgs/WrenchStamped":
                m = WRENCH_TOPIC.match(topic)
                wrenches.setdefault(m.group(1) if m else topic.strip("/"), []).append(msg)
            elif kind == "mps_sim/SimStatus":
                statuses.append(msg)
            elif kind == "mps_sim/BleedingEvent":
                bleeding.append(msg)
    return wrenches, statuses, bleeding


def clock_origin(statuses, wrenches):
    """header.stamp - sim_time, from status messages that carry sim stamps (sim_time > 0)."""
    offsets = sorted(stamp(s) - s.sim_time for s in statuses if s.sim_time > 0)
    if offsets:
        # The node stamps status with origin + sim time once it has an origin; a reset or a
        # jump back re-anchors it, so take the most common value (the median is robust).
        return offsets[len(offsets) // 2]
    firsts = [stamp(w[0]) for w in wrenches.values() if w]
    return min(firsts) if firsts else 0.0


def write_wrench(path, msgs, origin):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "fx", "fy", "fz", "tx", "ty", "tz"])
        for m in msgs:
            fo, to = m.wrench.force, m.wrench.torque
            w.writerow([f"{stamp(m) - origin:.6f}"] + [repr(v) for v in
                                                        (fo.x, fo.y, fo.z, to.x, to.y, to.z)])


def write_status(path, statuses):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["stamp"] + STATUS_FIELDS)
        for s in statuses:
            w.writerow([f"{stamp(s):.6f}"] + [getattr(s, k) for k in STATUS_FIELDS])


def write_events(path, statuses, bleeding, origin):
    rows = []
    last = ""
    for s in statuses:
        if s.last_warning != last:
            rows.append((s.sim_time, "warning", s.last_warning))
            last = s.last_warning
    for b in bleeding:
        rows.append((stamp(b) - origin, "bleeding_" + BLEEDING_PHASES.get(b.phase, str(b.phase)),
                     f"sequence={b.sequence} position=({b.position.x:.4f},{b.position.y:.4f},"
                     f"{b.position.z:.4f}) rate={b.rate:.6g} cumulative_volume="
                     f"{b.cumulative_volume:.6g}"))
    rows.sort(key=lambda r: r[0])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "type", "message"])
        for t, kind, text in rows:
            w.writerow([f"{t:.6f}", kind, text])
    return len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("bag")
    ap.add_argument("--out", help="folder for the CSV files (default: the bag's folder)")
    args = ap.parse_args()
    if not os.path.isfile(args.bag):
        sys.exit(f"bag_to_csv: {args.bag}: no such file")
    out = args.out or os.path.dirname(os.path.abspath(args.bag))
    os.makedirs(out, exist_ok=True)
    try:
        wrenches, statuses, bleeding = read(args.bag)
    except rosbag.ROSBagException as e:
        sys.exit(f"bag_to_csv: {args.bag}: {e}")
    origin = clock_origin(statuses, wrenches)
    tools = sorted(wrenches)
    if tools:
        write_wrench(os.path.join(out, "wrench.csv"), wrenches[tools[0]], origin)
        if len(tools) > 1:
            for tool in tools:
                write_wrench(os.path.join(out, f"wrench_{tool}.csv"), wrenches[tool], origin)
    write_status(os.path.join(out, "status.csv"), statuses)
    n_events = write_events(os.path.join(out, "events.csv"), statuses, bleeding, origin)
    counts = ", ".join(f"{t}: {len(wrenches[t])}" for t in tools) or "none"
    print(f"bag_to_csv: {args.bag}: wrenches ({counts}), {len(statuses)} status, "
          f"{len(bleeding)} bleeding, {n_events} events -> {out}/")
    if not tools:
        print("bag_to_csv: warning: no wrench messages in the bag", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
