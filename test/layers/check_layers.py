#!/usr/bin/env python3
"""Fails when a source file includes a header of a layer it may not use.

The layers of mps_sim point down only (docs/architecture.md). A file belongs to the layer of
its folder: include/mps_sim/<layer>/... and src/<layer>/... (src/nodes is the ROS layer,
src/tools the command-line tools). Every `#include "mps_sim/<layer>/..."` must name a layer in
the file's row of ALLOWED. yaml-cpp is read in scene/ only, ROS headers (and the package's
generated messages) in the ROS layer only.

Usage: check_layers.py [PACKAGE_ROOT]   (default: the folder above test/)
"""
import pathlib
import re
import sys

# layer -> the layers its files may include (itself included).
BELOW = {
    "core": [],
    "mps": ["core"],
    "pressure": ["core", "mps"],
    "effects": ["core", "mps", "pressure"],
    "sim": ["core", "mps", "pressure", "effects"],
    "io": ["core", "mps"],
    "scene": ["core", "mps", "pressure", "effects", "sim", "io"],
    "app": ["core", "mps", "pressure", "effects", "sim", "io", "scene"],
    "ros": ["core", "mps", "pressure", "effects", "sim", "io", "scene", "app"],
    "tools": ["core", "mps", "pressure", "effects", "sim", "io", "scene", "app"],
}
ALLOWED = {layer: set(below) | {layer} for layer, below in BELOW.items()}
SRC_LAYER = {"nodes": "ros"}  # src/<folder> -> layer, where the names differ

LAYER_INCLUDE = re.compile(r'^\s*#\s*include\s*"mps_sim/([a-z_]+)/', re.M)
MESSAGE_INCLUDE = re.compile(r'^\s*#\s*include\s*"mps_sim/[A-Z]\w*\.h"', re.M)
ROS_INCLUDE = re.compile(r"^\s*#\s*include\s*<(ros|tf2_ros|nodelet|pluginlib|sensor_msgs|"
                         r"geometry_msgs|std_msgs|visualization_msgs|diagnostic_updater)/", re.M)
YAML_INCLUDE = re.compile(r"^\s*#\s*include\s*<yaml-cpp/", re.M)


def layer_of(root, path):
    rel = path.relative_to(root).parts
    if rel[0] == "include" and len(rel) > 3 and rel[1] == "mps_sim":
        return rel[2]
    if rel[0] == "src" and len(rel) > 2:
        return SRC_LAYER.get(rel[1], rel[1])
    return None


def check(root):
    errors = []
    files = sorted(p for d in ("include/mps_sim", "src") for p in (root / d).rglob("*")
                   if p.suffix in (".hpp", ".cpp", ".h"))
    for path in files:
        layer = layer_of(root, path)
        rel = path.relative_to(root)
        if layer is None:
            continue
        if layer not in ALLOWED:
            errors.append(f"{rel}: folder '{layer}' is no layer (add it to ALLOWED)")
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        for m in LAYER_INCLUDE.finditer(text):
            used = m.group(1)
            if used not in ALLOWED:
                errors.append(f"{rel}: includes mps_sim/{used}/, which is no layer")
            elif used not in ALLOWED[layer]:
                errors.append(f"{rel}: {layer}/ includes mps_sim/{used}/ (allowed: "
                              f"{', '.join(sorted(ALLOWED[layer]))})")
        if layer != "ros":
            if MESSAGE_INCLUDE.search(text) or ROS_INCLUDE.search(text):
                errors.append(f"{rel}: {layer}/ includes a ROS header (ROS layer only)")
        if layer != "scene" and YAML_INCLUDE.search(text):
            errors.append(f"{rel}: {layer}/ includes yaml-cpp (scene/ is the only YAML reader)")
    return files, errors


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else
                        pathlib.Path(__file__).resolve().parents[2])
    files, errors = check(root)
    for e in errors:
        print(e)
    if not files:
        print(f"no sources under {root}")
        return 1
    print(f"{len(files)} files checked, {len(errors)} include(s) against the layers")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
