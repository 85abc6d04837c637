#!/usr/bin/python3
"""Writes the curved-fiber benchmark scene (bench/README.md, the real-input suite): NF curved
fibers of about NS spheres as the CAD curves of a gmsh .geo, a third each circular arcs, helices
and splines.

    make_curves.py NF NS [--seed S] [--out DIR] [--lammps]

Drawn in millimetres (scene.toml scales by 1e-3) with spacing 1 mm: every curve is NS - 1 mm
long plus half a spacing. Arcs: 150 degrees, as OpenCASCADE circles. Helices: radius 2 mm,
pitch 4 mm, axis horizontal, a spline through 16 points per turn. Splines: a horizontal wave of
amplitude 2 mm and wavelength 8 mm through 12 points per wavelength. Each curve lies in its own
square cell of side NS + 4 mm, turned by a random angle about z, the cells in a square grid per
layer and layers 6 mm apart, so nothing overlaps.

Writes DIR/curves.geo and, with --lammps, DIR/data.fiber_pile for bench/lammps/in.fiber_pile_fair:
the spheres at arc-length steps of 1 mm along each curve, which is where fiberdem places them to
within a small fraction of the spacing.
"""

import argparse
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "fiber_pile"))
from make_fibers import write_lammps  # noqa: E402

R_MM, SPACING_MM, LAYER_MM = 0.5, 1.0, 6.0


def arc_length(p):
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def shape(kind, length):
    """(points in local mm coordinates centred near 0, 'circle' or 'spline')."""
    if kind == 0:
        theta = math.radians(150.0)
        rc = length / theta
        a = np.linspace(math.pi / 2 - theta / 2, math.pi / 2 + theta / 2, 3)
        p = np.column_stack([rc * np.cos(a), rc * np.sin(a) - rc * math.cos(theta / 2), 0 * a])
        return p, "circle", rc
    if kind == 1:
        rh, pitch = 2.0, 4.0
        turns = length / math.hypot(2 * math.pi * rh, pitch)
        phi = np.linspace(0.0, 2 * math.pi * turns, max(4, int(16 * turns) + 1))
        p = np.column_stack([pitch * phi / (2 * math.pi), rh * np.cos(phi), rh * np.sin(phi)])
        p[:, 0] -= p[:, 0].mean()
        return p, "spline", None
    amp, wl = 2.0, 8.0
    x = np.linspace(0.0, 1.0, 2001)
    unit = np.column_stack([x, amp * np.sin(2 * math.pi * x / wl), 0 * x])
    # the x extent whose wave is `length` long
    lo, hi = 0.1, length
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        xs = x * mid
        l = arc_length(np.column_stack([xs, amp * np.sin(2 * math.pi * xs / wl), 0 * xs]))
        lo, hi = (mid, hi) if l < length else (lo, mid)
    n = max(4, int(12 * hi / wl) + 1)
    xs = np.linspace(0.0, hi, n)
    p = np.column_stack([xs - hi / 2, amp * np.sin(2 * math.pi * xs / wl), 0 * xs])
    return p, "spline", None


def dense_points(p, kind, rc):
    """A fine polyline of the curve (for the LAMMPS spheres)."""
    if kind == "circle":
        c = np.array([0.0, -rc * math.cos(math.radians(75.0)), 0.0])
        a0 = math.atan2(p[0, 1] - c[1], p[0, 0] - c[0])
        a1 = math.atan2(p[-1, 1] - c[1], p[-1, 0] - c[0])
        a = np.linspace(a0, a1, 4001)
        return np.column_stack([c[0] + rc * np.cos(a), c[1] + rc * np.sin(a), 0 * a])
    # the spline through the points, approximated by a fine cubic (Catmull-Rom) interpolation
    out = []
    q = np.vstack([2 * p[0] - p[1], p, 2 * p[-1] - p[-2]])
    for k in range(1, len(q) - 2):
        t = np.linspace(0.0, 1.0, 64, endpoint=False)[:, None]
        p0, p1, p2, p3 = q[k - 1], q[k], q[k + 1], q[k + 2]
        out.append(0.5 * ((2 * p1) + (-p0 + p2) * t + (2 * p0 - 5 * p1 + 4 * p2 - p3) * t ** 2
                          + (-p0 + 3 * p1 - 3 * p2 + p3) * t ** 3))
    out.append(p[-1:])
    return np.vstack(out)


def spheres_along(fine, step):
    seg = np.linalg.norm(np.diff(fine, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    targets = np.arange(0.0, s[-1] + 1e-9, step)
    return np.column_stack([np.interp(targets, s, fine[:, d]) for d in range(3)])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("nf", type=int)
    ap.add_argument("ns", type=int)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path(__file__).parent)
    ap.add_argument("--lammps", action="store_true")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    length = (a.ns - 1) * SPACING_MM + 0.5 * SPACING_MM
    cell = a.ns + 4.0
    per_side = max(1, math.ceil(math.sqrt(a.nf / 4)))
    lines = ['// bench/curved/make_curves.py %d %d --seed %d (millimetres)' % (a.nf, a.ns, a.seed),
             'SetFactory("OpenCASCADE");']
    fibers, point, curve = [], 1, 1
    for f in range(a.nf):
        layer, k = divmod(f, per_side * per_side)
        gx, gy = divmod(k, per_side)
        centre = np.array([(gx - (per_side - 1) / 2) * cell, (gy - (per_side - 1) / 2) * cell,
                           R_MM + 0.05 + 2.0 + layer * LAYER_MM])
        p, kind, rc = shape(f % 3, length)
        phi = rng.uniform(0.0, 2 * math.pi)
        rot = np.array([[math.cos(phi), -math.sin(phi), 0.0], [math.sin(phi), math.cos(phi), 0.0],
                        [0.0, 0.0, 1.0]])
        fine = dense_points(p, kind, rc) @ rot.T + centre
        world = p @ rot.T + centre
        ids = []
        if kind == "circle":
            c = np.array([0.0, -rc * math.cos(math.radians(75.0)), 0.0]) @ rot.T + centre
            for q in (world[0], c, world[-1]):
                lines.append(f"Point({point}) = {{{q[0]:.12g}, {q[1]:.12g}, {q[2]:.12g}}};")
                ids.append(point)
                point += 1
            lines.append(f"Circle({curve}) = {{{ids[0]}, {ids[1]}, {ids[2]}}};")
        else:
            for q in world:
                lines.append(f"Point({point}) = {{{q[0]:.12g}, {q[1]:.12g}, {q[2]:.12g}}};")
                ids.append(point)
                point += 1
            lines.append(f"Spline({curve}) = {{{ids[0]}:{ids[-1]}}};")
        curve += 1
        fibers.append((1e-3 * spheres_along(fine, SPACING_MM), 0.0))
    lines.append(f"Physical Curve(\"fibers\") = {{1:{curve - 1}}};")
    a.out.mkdir(parents=True, exist_ok=True)
    (a.out / "curves.geo").write_text("\n".join(lines) + "\n")
    if a.lammps:
        write_lammps(a.out / "data.fiber_pile", fibers)
    n = sum(len(c) for c, _ in fibers)
    print(f"{a.nf} curves, about {n} spheres in {math.ceil(a.nf / per_side ** 2)} layers")


if __name__ == "__main__":
    main()
