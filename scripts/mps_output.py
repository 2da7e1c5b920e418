"""Readers for mps_run's output folder, shared by the plot scripts (numpy only).

  probes.csv   read_csv(path)          {column: array}
  events.csv   read_events(path, ...)  [(time, type, row)] of the chosen types
  *.pvd        read_frames(run)        [(time, VTU path)] in time order
  frame VTU    read_vtu(path)          {point array name: array}; "position" as (n, 3)
The VTU files are the ASCII ones io/vtu_writer writes.
"""
import csv
import glob
import os
import re
import xml.etree.ElementTree as ElementTree

import numpy as np

# ParticleKind (include/mps_sim/core/particle_kind.hpp), as the VTU's "kind" array holds it.
KIND_FLUID, KIND_WALL, KIND_DUMMY, KIND_SOLID = 0, 1, 2, 3


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) if r[k] not in ("", "nan") else np.nan for r in rows])
            for k in rows[0]} if rows else {}


def read_events(path, types=None):
    """(time, type, row) of every event (of the given types), in log order."""
    with open(path) as f:
        return [(float(r["time"]), r["type"], r) for r in csv.DictReader(f)
                if types is None or r["type"] in types]


def read_frames(run):
    """(time, VTU path) of each frame, from the run's PVD collection; [] when there is none."""
    pvd = glob.glob(os.path.join(run, "*.pvd"))
    if not pvd:
        return []
    return [(float(ds.get("timestep")), os.path.join(run, ds.get("file")))
            for ds in ElementTree.parse(pvd[0]).getroot().iter("DataSet")]


def read_vtu(path):
    """Every point array of an ASCII VTU file by name; "position" reshaped to (n, 3)."""
    text = open(path).read()
    arrays = {}
    for m in re.finditer(r'<DataArray[^>]*Name="([a-z_]+)"[^>]*>(.*?)</DataArray>', text, re.S):
        arrays[m.group(1)] = np.array(m.group(2).split(), dtype=float)
    arrays["position"] = arrays["position"].reshape(-1, 3)
    return arrays
