#!/usr/bin/env python3
"""Where a bubble's air goes, frame by frame, from mps_run's VTU frames (the diagnosis of
the 3D bubble at 1000:1 was measured with it).

    build/devel/lib/mps_sim/mps_run config/scenes/bubble_3d.yaml --out out/b3 --duration 0.016 \
      --set materials.air.density=1.2 --set pressure.multiphase_gradient=pairwise \
      --set pressure.relaxation_time=0.01 --set collision.light_distance=0.7 \
      --set output.frame_interval=0.0005
    scripts/figures/bubble_air_frames.py out/b3 [--spacing 0.001] [--fastest 4]

One line per frame: air particles in the bubble (the largest group connected within 2.1 l0, as
the bubble watch counts it) of those in the water, the fastest air and water particle, the
closest air pair and the most air neighbours within 2.1 l0 (a lattice has 32 in 3D, 12 in 2D),
the largest wall pressure, the water's mean upward velocity and the air particles marked free
surface. --fastest N lists the N fastest air particles of each frame: position from the bubble's
centroid, smoothed density (Shakibaeinia & Jin, over 2.1 l0, as the Stepper's), neighbours,
pressure. Material 0 is the air and 1 the water (the bubble scenes' order). Needs numpy, scipy.
"""
import argparse
import os
import sys

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))  # mps_output
from mps_output import read_frames, read_vtu  # noqa: E402

FLUID, WALL = 0, 1
AIR, WATER = 0, 1


def largest_group(x, radius):
    """Mask of the largest group of points connected within radius."""
    pairs = cKDTree(x).query_pairs(radius, output_type="ndarray")
    n = len(x)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    labels = connected_components(graph, directed=False)[1]
    return labels == np.bincount(labels).argmax()


def smoothed_density(tree, x, rho, i, re):
    """sum_j rho_j k_ij / sum_j k_ij, k = (1 - r/re)^2 over fluid neighbours, self weight 1."""
    num, den = rho[i], 1.0
    for j in tree.query_ball_point(x[i], re):
        if j == i:
            continue
        k = (1.0 - np.linalg.norm(x[j] - x[i]) / re) ** 2
        num, den = num + k * rho[j], den + k
    return num / den


def frame_line(t, a, l0, up, fastest, rho_air, rho_water):
    kind, mat = a["kind"], a["material"]
    x, v = a["position"], a["velocity"].reshape(-1, 3)
    fluid = kind == FLUID
    air, water = fluid & (mat == AIR), fluid & (mat == WATER)
    if not air.any():
        return f"{t:.4f} s: no air"
    xa, va = x[air], v[air]
    re = 2.1 * l0
    in_bubble = largest_group(xa, re)
    tree = cKDTree(xa)
    nearest = tree.query(xa, 2)[0][:, 1] / l0
    most = max(len(tree.query_ball_point(p, re)) - 1 for p in xa)
    speed = np.linalg.norm(va, axis=1)
    line = (f"{t:.4f} s: bubble {in_bubble.sum()}/{air.sum()}, fastest air "
            f"{speed.max():.2f} water {np.linalg.norm(v[water], axis=1).max():.2f} m/s, closest "
            f"air pair {nearest.min():.2f} l0, most air neighbours {most}, wall p max "
            f"{a['pressure'][kind == WALL].max():.0f} Pa, water up {1e3 * v[water, up].mean():+.1f}"
            f" mm/s, air on surface {int(a['on_surface'][air].sum())}")
    if fastest:
        xf, rho = x[fluid], np.where(mat[fluid] == AIR, rho_air, rho_water)
        ftree, fidx = cKDTree(xf), np.flatnonzero(fluid)
        centre = xa[in_bubble].mean(axis=0)
        for k in np.argsort(-speed)[:fastest]:
            i = np.flatnonzero(air)[k]
            fi = np.searchsorted(fidx, i)
            nb = [fidx[j] for j in ftree.query_ball_point(x[i], re) if fidx[j] != i]
            n_water = sum(mat[j] == WATER for j in nb)
            line += (f"\n    id {int(a['id'][i])}: {speed[k]:.2f} m/s at "
                     f"{np.round((x[i] - centre) / l0, 1)} l0 from the centroid, smoothed density "
                     f"{smoothed_density(ftree, xf, rho, fi, re):.1f}, {len(nb) - n_water} air and "
                     f"{n_water} water neighbours, p {a['pressure'][i]:.0f} Pa")
    return line


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--spacing", type=float, default=1e-3, help="l0 (m)")
    ap.add_argument("--fastest", type=int, default=0)
    ap.add_argument("--rho-air", type=float, default=1.2)
    ap.add_argument("--rho-water", type=float, default=1000.0)
    args = ap.parse_args()
    frames = read_frames(args.run)
    if not frames:
        sys.exit(f"{args.run}: no frames (.pvd)")
    for t, path in frames[1:]:
        a = read_vtu(path)
        up = 2 if np.ptp(a["position"][:, 2]) > 0 else 1
        print(frame_line(t, a, args.spacing, up, args.fastest, args.rho_air, args.rho_water))


if __name__ == "__main__":
    main()
