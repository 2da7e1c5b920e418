#!/usr/bin/env python3
"""Writes one RViz configuration per scene that has a launch file: config/rviz/<scene>.rviz.

Each view is framed on its scene (the bounding box of its bodies and tools, from the scene file),
seen from above for a 2D scene and in perspective for a 3D one; it shows the four particle clouds
the node publishes (blood/fluid coloured by pressure, the elastic wall by von Mises stress, walls
grey, tools red) and one wrench arrow per tool of the scene (its topic tools/<name>/wrench, drawn in
the tool's frame, which the node broadcasts to tf when poses come from topics).

  scripts/make_rviz_configs.py            write the files
  scripts/make_rviz_configs.py --check    exit 1 if a file differs from what would be written
"""
import argparse
import math
import os
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENES = ["vessel", "vessel_realtime", "tool_press_2d", "bubble_2d", "bubble_3d", "spinnability",
          "aorta", "dam_break_2d", "dam_break_3d", "hydrostatic_2d", "hydrostatic_3d"]
# The force a tool typically feels in each scene (N, or N/m in 2D): its arrow is a quarter of the
# scene's size at that force.
TYPICAL_FORCE = {"vessel": 0.4, "vessel_realtime": 0.4, "tool_press_2d": 30.0,
                 "spinnability": 0.05, "aorta": 0.5}


def extent_of_body(body, dim, scene_dir):
    """(lo, hi) corners of a body's shape, or None when the shape gives none."""
    shape = body.get("shape")
    if shape == "box":
        return body["min"], body["max"]
    if shape in ("disc", "sphere"):
        c, r = body["center"], body["radius"]
        return [x - r for x in c], [x + r for x in c]
    if shape in ("tube", "cylinder"):
        base, axis, r, length = body["base"], body["axis"], body["radius"], body["length"]
        norm = math.sqrt(sum(a * a for a in axis))
        tip = [b + a / norm * length for b, a in zip(base, axis)]
        return ([min(b, t) - r for b, t in zip(base, tip)],
                [max(b, t) + r for b, t in zip(base, tip)])
    if shape == "image":
        import nibabel
        image = nibabel.load(os.path.join(scene_dir, body["file"]))
        corners = []
        nx, ny, nz = image.shape[:3]
        for i in (0, nx - 1):
            for j in (0, ny - 1):
                for k in (0, nz - 1):
                    corners.append(image.affine.dot([i, j, k, 1])[:3] * 1e-3)  # mm to m
        return ([float(min(c[a] for c in corners)) for a in range(3)],
                [float(max(c[a] for c in corners)) for a in range(3)])
    return None


def extent_of_tool(tool):
    position = tool.get("pose", {}).get("position", [0.0, 0.0, 0.0])
    if tool.get("shape") == "box":
        return ([p + m for p, m in zip(position, tool["min"])],
                [p + m for p, m in zip(position, tool["max"])])
    return [p - 0.005 for p in position], [p + 0.005 for p in position]


def scene_box(scene, scene_dir):
    dim = scene["dimension"]
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    boxes = [extent_of_body(b, dim, scene_dir) for b in scene.get("bodies", [])]
    boxes += [extent_of_tool(t) for t in scene.get("tools", [])]
    for box in boxes:
        if box is None:
            continue
        for a in range(dim):
            lo[a] = min(lo[a], box[0][a])
            hi[a] = max(hi[a], box[1][a])
    for a in range(dim, 3):
        lo[a] = hi[a] = 0.0
    return lo, hi


def cloud(name, topic, channel, colour, transformer, size):
    return {"Alpha": 1, "Autocompute Intensity Bounds": True,
            "Autocompute Value Bounds": {"Max Value": 10, "Min Value": -10, "Value": True},
            "Axis": "Z", "Channel Name": channel, "Class": "rviz/PointCloud2", "Color": colour,
            "Color Transformer": transformer, "Decay Time": 0, "Enabled": True,
            "Invert Rainbow": channel == "pressure", "Max Color": "255; 255; 255",
            "Min Color": "0; 0; 0", "Name": name, "Position Transformer": "XYZ", "Queue Size": 2,
            "Selectable": True, "Size (Pixels)": 3, "Size (m)": size, "Style": "Flat Squares",
            "Topic": topic, "Unreliable": False, "Use Fixed Frame": True, "Use rainbow": True,
            "Value": True}


def wrench(tool, scale):
    return {"Accept NaN Values": False, "Alpha": 1, "Arrow Width": 0.3,
            "Class": "rviz/WrenchStamped", "Enabled": True, "Force Arrow Scale": scale,
            "Force Color": "230; 120; 20", "History Length": 1, "Name": tool + " wrench",
            "Queue Size": 10, "Topic": "/tools/" + tool + "/wrench", "Torque Arrow Scale": 0.0,
            "Torque Color": "204; 204; 51", "Unreliable": False, "Value": True}


def view(lo, hi, dim):
    centre = [(a + b) / 2 for a, b in zip(lo, hi)]
    size = max(b - a for a, b in zip(lo, hi))
    if dim == 2:  # from above, the scene filling 80 % of a 1000 x 750 pixel view
        scale = 0.8 * 750 / max(hi[1] - lo[1], (hi[0] - lo[0]) * 0.75)
        return {"Angle": 0, "Class": "rviz/TopDownOrtho", "Invert Z Axis": False,
                "Name": "Current View", "Near Clip Distance": 0.001, "Scale": round(scale, 1),
                "Target Frame": "<Fixed Frame>", "X": round(centre[0], 4), "Y": round(centre[1], 4)}
    return {"Class": "rviz/Orbit", "Distance": round(1.6 * size, 4), "Enable Stereo Rendering": {
        "Stereo Eye Separation": 0.06, "Stereo Focal Distance": 1, "Swap Stereo Eyes": False,
        "Value": False}, "Field of View": 0.785,
        "Focal Point": {"X": round(centre[0], 4), "Y": round(centre[1], 4),
                        "Z": round(centre[2], 4)},
        "Focal Shape Fixed Size": False, "Focal Shape Size": 0.05, "Invert Z Axis": False,
        "Name": "Current View", "Near Clip Distance": 0.001, "Pitch": 0.45,
        "Target Frame": "<Fixed Frame>", "Yaw": 0.75}


def config(name):
    path = os.path.join(ROOT, "config", "scenes", name + ".yaml")
    with open(path) as f:
        scene = yaml.safe_load(f)
    dim, l0 = scene["dimension"], scene["spacing"]
    lo, hi = scene_box(scene, os.path.dirname(path))
    size = max(b - a for a, b in zip(lo, hi))
    tools = [t["name"] for t in scene.get("tools", [])]
    force = TYPICAL_FORCE.get(name, 1.0)
    displays = [
        {"Alpha": 0.3, "Cell Size": round(size / 10, 4), "Class": "rviz/Grid",
         "Color": "160; 160; 164", "Enabled": True,
         "Line Style": {"Line Width": 0.001, "Value": "Lines"}, "Name": "Grid",
         "Normal Cell Count": 0, "Offset": {"X": round((lo[0] + hi[0]) / 2, 4),
                                            "Y": round((lo[1] + hi[1]) / 2, 4),
                                            "Z": round(lo[2] if dim == 3 else 0.0, 4)},
         "Plane": "XY" if dim == 2 else "XZ", "Plane Cell Count": 12,
         "Reference Frame": "<Fixed Frame>", "Value": True},
        cloud("fluid (pressure)", "/clouds/fluid", "pressure", "255; 255; 255", "Intensity",
              round(0.9 * l0, 5)),
        cloud("elastic (von Mises stress)", "/clouds/elastic", "von_mises_stress",
              "255; 255; 255", "Intensity", round(0.9 * l0, 5)),
        cloud("walls", "/clouds/solid", "pressure", "150; 150; 150", "FlatColor",
              round(0.9 * l0, 5)),
        cloud("tools", "/clouds/tools", "index", "180; 30; 30", "FlatColor", round(0.9 * l0, 5)),
    ] + [wrench(t, round(0.25 * size / force, 5)) for t in tools]
    return {
        "Panels": [{"Class": "rviz/Displays", "Help Height": 0, "Name": "Displays",
                    "Property Tree Widget": {"Expanded": None, "Splitter Ratio": 0.5},
                    "Tree Height": 500}],
        "Preferences": {"PromptSaveOnExit": False},
        "Toolbars": {"toolButtonStyle": 2},
        "Visualization Manager": {
            "Class": "", "Displays": displays, "Enabled": True,
            "Global Options": {"Background Color": "40; 40; 48", "Default Light": True,
                               "Fixed Frame": "world", "Frame Rate": 30},
            "Name": "root",
            "Tools": [{"Class": "rviz/Interact", "Hide Inactive Objects": True},
                      {"Class": "rviz/MoveCamera"}, {"Class": "rviz/Select"},
                      {"Class": "rviz/FocusCamera"}, {"Class": "rviz/Measure"}],
            "Value": True,
            "Views": {"Current": view(lo, hi, dim), "Saved": None}},
        "Window Geometry": {"Displays": {"collapsed": False}, "Height": 800,
                            "Hide Left Dock": False, "Hide Right Dock": True, "Width": 1300,
                            "X": 0, "Y": 0},
    }


def text_of(name):
    header = ("# The RViz view of the %s scene (roslaunch mps_sim ... rviz:=true), written by\n"
              "# scripts/make_rviz_configs.py from config/scenes/%s.yaml: edit that script, not "
              "this file.\n" % (name, name))
    return header + yaml.safe_dump(config(name), sort_keys=False, default_flow_style=False)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true")
    args = parser.parse_args()
    stale = []
    for name in SCENES:
        if not os.path.exists(os.path.join(ROOT, "config", "scenes", name + ".yaml")):
            continue
        path = os.path.join(ROOT, "config", "rviz", name + ".rviz")
        text = text_of(name)
        old = open(path).read() if os.path.exists(path) else None
        if args.check:
            if old != text:
                stale.append(path)
        elif old != text:
            with open(path, "w") as f:
                f.write(text)
            print("wrote " + os.path.relpath(path, ROOT))
    if stale:
        print("stale (run scripts/make_rviz_configs.py): " + ", ".join(stale))
        sys.exit(1)


if __name__ == "__main__":
    main()
