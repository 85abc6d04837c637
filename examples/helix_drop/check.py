#!/usr/bin/python3
"""The figures of examples/helix_drop from a run's output folder (README.md):
  1. insertion: every chord between consecutive centres against spacing = 1 mm, and every
     centre's distance to the analytic helix of helix.geo (placed as in scene.toml);
  2. free fall: the lowest centre against z_0 - g t^2 / 2 until the first contact, at
     t_c = sqrt(2 (z_0 - r) / g);
  3. at rest: the coil's shape against the inserted one (after the best rigid fit) and its
     height (2 R + r when it lies on its side).
Usage: check.py OUT   (OUT from: build/fiberdem run examples/helix_drop/scene.toml --out OUT)
Exits 1 when a figure is off by more than its tolerance (the figures at rest: for a run to
the scene's 0.25 s)."""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

R, C, S0, RADIUS, G = 5e-3, 5e-3 / (2 * np.pi), 1e-3, 0.5e-3, 9.81
TRANSLATE = np.array([0.0, 0.0, 0.015])
CHORD_TOLERANCE, HELIX_TOLERANCE = 1e-12, 1e-10  # relative, m; measured 2.7e-14, 1.9e-12 m
FALL_TOLERANCE = 1e-12     # m; velocity Verlet is exact for a constant force (measured 1.6e-15)
SHAPE_TOLERANCE = 1e-4     # m, 2 % of R; measured 9.2e-5 m at most
AT_REST = 0.25             # s, the scene's duration


def helix_distance(x):
    """Distance [m] of scene points x (n x 3) to the helix, undoing rotate and translate."""
    # rotate = 90 degrees about x maps file (x, y, z) to (x, -z, y): invert it.
    p = x - TRANSLATE
    p = np.stack([p[:, 0], p[:, 2], -p[:, 1]], axis=1)
    phi = p[:, 2] / C
    for _ in range(30):  # Newton on the nearest helix parameter
        h = np.stack([R * np.cos(phi), R * np.sin(phi), C * phi], axis=1)
        d = np.stack([-R * np.sin(phi), R * np.cos(phi), np.full_like(phi, C)], axis=1)
        dd = np.stack([-R * np.cos(phi), -R * np.sin(phi), np.zeros_like(phi)], axis=1)
        phi -= ((h - p) * d).sum(1) / ((d * d).sum(1) + ((h - p) * dd).sum(1))
    h = np.stack([R * np.cos(phi), R * np.sin(phi), C * phi], axis=1)
    return np.linalg.norm(h - p, axis=1)


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    x0 = meshio.read(out / series[0][1]).points
    chords = np.linalg.norm(np.diff(x0, axis=0), axis=1)
    print(f"insertion: {len(x0)} spheres, max |chord - s_0| / s_0 = "
          f"{np.abs(chords - S0).max() / S0:.2e}, max distance to the helix = "
          f"{helix_distance(x0).max():.2e} m")

    z0 = x0[:, 2].min()
    t_c = np.sqrt(2 * (z0 - RADIUS) / G)
    fall = [abs(meshio.read(out / f).points[:, 2].min() - (z0 - 0.5 * G * t * t))
            for t, f in series if t < t_c]
    print(f"free fall: first contact at t_c = {t_c:.5f} s; before it the lowest centre "
          f"follows z_0 - g t^2/2 to {max(fall):.1e} m over {len(fall)} outputs")

    ok = (np.abs(chords - S0).max() / S0 <= CHORD_TOLERANCE
          and helix_distance(x0).max() <= HELIX_TOLERANCE and max(fall) <= FALL_TOLERANCE)
    if series[-1][0] < AT_REST - 1e-9:
        print(f"ended at t = {series[-1][0]:.3f} s: the figures at rest need the run to {AT_REST} s")
        return ok
    x = meshio.read(out / series[-1][1]).points
    a, b = x0 - x0.mean(0), x - x.mean(0)
    u, _, vt = np.linalg.svd(a.T @ b)
    rot = u @ np.diag([1, 1, np.sign(np.linalg.det(u @ vt))]) @ vt
    dev = np.linalg.norm(a @ rot - b, axis=1)
    print(f"at t = {series[-1][0]:.3f} s: shape change (best rigid fit) rms {np.sqrt((dev ** 2).mean()):.1e} m, "
          f"max {dev.max():.1e} m; top of the coil at z = {x[:, 2].max() + RADIUS:.5f} m "
          f"(lying on its side: 2 R + 2 r = {2 * R + 2 * RADIUS:.5f} m)")
    return (ok and dev.max() <= SHAPE_TOLERANCE
            and abs(x[:, 2].max() + RADIUS - 2 * R - 2 * RADIUS) <= SHAPE_TOLERANCE)


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
