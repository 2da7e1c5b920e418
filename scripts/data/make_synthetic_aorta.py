#!/usr/bin/env python3
"""Makes the synthetic aorta-like geometry that the patient-geometry path is tested and shown with.

It writes, in --out-dir (default config/geometry):
  synthetic_aorta.nii.gz      a uint8 label volume (1 = lumen, 0 = outside), NIfTI-1, voxel 0.5 mm,
                              units mm, sform = qform (code 2, aligned) in mm with y up
  synthetic_aorta_lumen.stl   the same lumen as a closed binary STL (a tube swept along the same
                              centreline, capped at the two open ends), for the mesh path

The lumen is a tube of radius --radius around a centreline in the x-y plane (z = 0), in mm:
  root       a horizontal inlet straight entering through the volume's -x face at
             x = -(arch + bend + inlet), height y = -(ascending + bend), then a quarter bend
             (radius --bend) turning upwards;
  ascending  straight up at x = -arch from y = -ascending to y = 0;
  arch       a semicircle of radius --arch about the origin, over the top (y = +arch);
  descending straight down at x = +arch from y = 0 to the volume's bottom face y = -descending.
The descending part goes down further than the ascending part starts, so the inlet (the ascending
end) is higher than the outlet (blood flows in at the top and out at the bottom). Both ends run out
through the volume's boundary: the inlet through the -x face, the outlet through the -y face; the
root bend is there so that one clip box cuts both ends open. In metres (defaults) the box
  clip: {min: [-0.031, -0.050, -0.02], max: [0.05, 0.05, 0.02]}
is the volume's -x and -y faces and leaves the rest alone; the arch's centre is at (0, 0, 0).

The defaults give, at spacing 1 mm with a 3 mm wall (offset 0.003, fill hollow, thickness 0.003),
7,176 blood and 14,330 wall particles (test/unit/patient_geometry_test.cpp checks them;
asked for: about 7,000 and 15,000).

Command (from the repository root, Debian's python3 first on PATH: numpy and nibabel are its):
  scripts/data/make_synthetic_aorta.py [--out-dir config/geometry] [--radius 4.0] ...
"""
import argparse
import math
import os
import struct

import nibabel as nib
import numpy as np


def centreline(a):
    """The centreline as segments: ('line', p0, p1) or ('arc', centre, radius, theta0, theta1)."""
    x_in = -(a.arch + a.bend + a.inlet)
    y_root = -(a.ascending + a.bend)
    return [
        ("line", (x_in, y_root), (-(a.arch + a.bend), y_root)),
        ("arc", (-(a.arch + a.bend), -a.ascending), a.bend, -0.5 * math.pi, 0.0),
        ("line", (-a.arch, -a.ascending), (-a.arch, 0.0)),
        ("arc", (0.0, 0.0), a.arch, math.pi, 0.0),
        ("line", (a.arch, 0.0), (a.arch, -a.descending)),
    ]


def volume_box(a):
    """Volume faces (mm): the -x and -y faces are the open ends; elsewhere a margin round the tube."""
    lo = np.array([-(a.arch + a.bend + a.inlet), -a.descending, -(a.radius + a.margin)])
    hi = np.array([a.arch + a.radius + a.margin, a.arch + a.radius + a.margin, a.radius + a.margin])
    return lo, hi


def distance_to_centreline(p, segments, extend):
    """Distance (mm) of points p (..., 3) to the centreline; the two end straights are extended
    by `extend` past the ends, so the volume's faces, not round caps, end the tube."""
    best = np.full(p.shape[:-1], np.inf)
    for n, seg in enumerate(segments):
        if seg[0] == "line":
            p0, p1 = np.array(seg[1] + (0.0,)), np.array(seg[2] + (0.0,))
            t = (p1 - p0) / np.linalg.norm(p1 - p0)
            if n == 0:
                p0 = p0 - extend * t
            if n == len(segments) - 1:
                p1 = p1 + extend * t
            length = np.linalg.norm(p1 - p0)
            s = np.clip(((p - p0) * t).sum(-1), 0.0, length)
            d = np.linalg.norm(p - (p0 + s[..., None] * t), axis=-1)
        else:
            c, radius, th0, th1 = np.array(seg[1]), seg[2], seg[3], seg[4]
            qx, qy = p[..., 0] - c[0], p[..., 1] - c[1]
            phi = np.arctan2(qy, qx)
            lo, hi = min(th0, th1), max(th0, th1)
            # Angles are compared on the arc's own branch (the arch runs from pi down to 0).
            phi = np.where(phi < lo - 1e-12, phi + 2 * math.pi, phi)
            inside = (phi >= lo) & (phi <= hi)
            radial = np.sqrt((np.hypot(qx, qy) - radius) ** 2 + p[..., 2] ** 2)
            ends = np.inf
            for th in (th0, th1):
                e = np.array([c[0] + radius * math.cos(th), c[1] + radius * math.sin(th), 0.0])
                ends = np.minimum(ends, np.linalg.norm(p - e, axis=-1))
            d = np.where(inside, radial, ends)
        best = np.minimum(best, d)
    return best


def write_volume(a, path):
    lo, hi = volume_box(a)
    n = np.round((hi - lo) / a.voxel).astype(int)
    centres = [lo[k] + (np.arange(n[k]) + 0.5) * a.voxel for k in range(3)]
    grid = np.stack(np.meshgrid(*centres, indexing="ij"), axis=-1)
    d = distance_to_centreline(grid, centreline(a), extend=2.0 * a.radius)
    label = (d < a.radius).astype(np.uint8)
    affine = np.diag([a.voxel, a.voxel, a.voxel, 1.0])
    affine[:3, 3] = [c[0] for c in centres]  # the centre of voxel (0, 0, 0)
    img = nib.Nifti1Image(label, affine)
    img.header.set_xyzt_units("mm")
    img.set_sform(affine, code=2)
    img.set_qform(affine, code=2)
    img.header["descrip"] = b"mps_sim synthetic aorta, 1 = lumen"
    nib.save(img, path)
    return label


def sweep_rings(a):
    """Ring centres and tangents along the centreline (mm): straights by their ends, arcs in steps
    of at most --ring-step."""
    rings = []
    for seg in centreline(a):
        if seg[0] == "line":
            p0, p1 = np.array(seg[1]), np.array(seg[2])
            t = (p1 - p0) / np.linalg.norm(p1 - p0)
            pts = [(p0, t), (p1, t)]
        else:
            c, radius, th0, th1 = np.array(seg[1]), seg[2], seg[3], seg[4]
            steps = max(2, int(math.ceil(abs(th1 - th0) * radius / a.ring_step)))
            sign = 1.0 if th1 > th0 else -1.0
            pts = []
            for k in range(steps + 1):
                th = th0 + (th1 - th0) * k / steps
                pos = c + radius * np.array([math.cos(th), math.sin(th)])
                pts.append((pos, sign * np.array([-math.sin(th), math.cos(th)])))
        if rings:
            pts = pts[1:]  # the joint is shared with the previous segment
        rings.extend(pts)
    return rings


def write_stl(a, path):
    rings = sweep_rings(a)
    m = a.ring_segments
    verts = []
    for pos, t in rings:
        normal = np.array([-t[1], t[0], 0.0])
        centre = np.array([pos[0], pos[1], 0.0])
        for k in range(m):
            phi = 2 * math.pi * k / m
            verts.append(centre + a.radius * (math.cos(phi) * normal + math.sin(phi) * np.array([0, 0, 1.0])))
    first = np.array([rings[0][0][0], rings[0][0][1], 0.0])
    last = np.array([rings[-1][0][0], rings[-1][0][1], 0.0])
    verts.append(first)
    verts.append(last)
    verts = np.array(verts)
    c0, c1 = len(verts) - 2, len(verts) - 1
    tris = []
    for r in range(len(rings) - 1):
        for k in range(m):
            i0, i1 = r * m + k, r * m + (k + 1) % m
            j0, j1 = i0 + m, i1 + m
            tris += [(i0, j1, j0), (i0, i1, j1)]
    end = (len(rings) - 1) * m
    for k in range(m):
        tris.append((c0, (k + 1) % m, k))
        tris.append((c1, end + k, end + (k + 1) % m))
    # Orient outwards: the sign of the enclosed volume tells whether the winding is inverted.
    v = verts[np.array(tris)]
    volume = np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0
    if volume < 0:
        tris = [(i, k, j) for i, j, k in tris]
    with open(path, "wb") as f:
        f.write(b"mps_sim synthetic aorta lumen, mm".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for tri in tris:
            p = verts[list(tri)].astype(np.float32)
            nrm = np.cross(p[1] - p[0], p[2] - p[0])
            nrm = nrm / max(np.linalg.norm(nrm), 1e-12)
            f.write(struct.pack("<12fH", *nrm, *p[0], *p[1], *p[2], 0))
    return len(tris), abs(volume)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out-dir", default=os.path.join(here, "..", "..", "config", "geometry"))
    ap.add_argument("--radius", type=float, default=4.0, help="lumen radius (mm)")
    ap.add_argument("--arch", type=float, default=15.0, help="arch radius (mm)")
    ap.add_argument("--ascending", type=float, default=20.0, help="ascending straight (mm)")
    ap.add_argument("--descending", type=float, default=50.0,
                    help="descending straight, arch centre to the bottom face (mm)")
    ap.add_argument("--bend", type=float, default=8.0, help="root bend radius (mm)")
    ap.add_argument("--inlet", type=float, default=8.0, help="inlet straight (mm)")
    ap.add_argument("--margin", type=float, default=1.5, help="volume margin round the tube (mm)")
    ap.add_argument("--voxel", type=float, default=0.5, help="voxel size (mm)")
    ap.add_argument("--ring-segments", type=int, default=32, help="STL: vertices per ring")
    ap.add_argument("--ring-step", type=float, default=2.0, help="STL: ring spacing on arcs (mm)")
    a = ap.parse_args()
    if a.bend <= a.radius or a.arch <= a.radius:
        ap.error("the bend and arch radii must exceed the lumen radius")
    if a.descending <= a.ascending + a.bend + a.radius:
        ap.error("the descending part must go down further than the inlet")
    os.makedirs(a.out_dir, exist_ok=True)
    nii = os.path.join(a.out_dir, "synthetic_aorta.nii.gz")
    stl = os.path.join(a.out_dir, "synthetic_aorta_lumen.stl")
    label = write_volume(a, nii)
    ntri, vol = write_stl(a, stl)
    print(f"{nii}: {label.shape} voxels of {a.voxel} mm, lumen {label.sum() * a.voxel ** 3:.0f} mm^3")
    print(f"{stl}: {ntri} triangles, enclosed {vol:.0f} mm^3")


if __name__ == "__main__":
    main()
