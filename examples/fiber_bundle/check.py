#!/usr/bin/python3
"""The figures of examples/fiber_bundle from a run's output folder (README.md):
  1. insertion: per fiber its sphere count, radius and chords (the group's spacing, or the
     spacing fitted to span the curve), a ring's closing chord, and for the arcs and the ring
     the distance of every centre to the exact circle of bundle.geo (the second-order mesh
     elements follow it to their interpolation error);
  2. at rest: the height of every sphere centre above the floor.
Usage: check.py OUT   (OUT from: build/fiberdem run examples/fiber_bundle/scene.toml --out OUT)
Exits 1 when a figure is off by more than its tolerance."""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

# The circles of bundle.geo: centre, radius [m].
CIRCLES = {"arc at z = 30 mm": ((0, 0, 0.030), 0.015), "arc at z = 34 mm": ((0, 0, 0.034), 0.015),
           "ring": ((0, -0.002, 0.040), 0.008)}
RING_TOLERANCE = 1e-8     # m; measured 3.3e-9 m, the second-order elements' interpolation
OVERLAP_TOLERANCE = 1e-6  # m; the deepest floor overlap, measured 0.8 um (Hertz under the weight)
HIGHEST = (4.5e-3, 5.5e-3)  # m: a thin arc (r = 0.5 mm) resting across a thick fiber (r = 1 mm)


def circle_distance(x, centre, radius):
    d = x - np.array(centre)
    rho = np.hypot(d[:, 0], d[:, 1])
    return np.hypot(rho - radius, d[:, 2])


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    m = meshio.read(out / series[0][1])
    x, fiber = m.points, m.point_data["fiber_id"].ravel()
    radius = m.point_data["radius"].ravel()
    bonds = meshio.read(out / series[0][1].replace("particles", "bonds"))
    n_bonds = len(bonds.cells_dict["line"])
    ok = True
    for f in np.unique(fiber):
        xf = x[fiber == f]
        chords = np.linalg.norm(np.diff(xf, axis=0), axis=1)
        closing = np.linalg.norm(xf[0] - xf[-1])
        line = (f"fiber {f}: {len(xf)} spheres of radius {radius[fiber == f][0] * 1e3:.2f} mm, "
                f"chords {chords.mean() * 1e3:.6f} mm (spread {np.ptp(chords) / chords.mean():.1e})")
        for name, (centre, r) in CIRCLES.items():
            dist = circle_distance(xf, centre, r)
            if dist.max() < 1e-4:
                line += f"; on the {name} to {dist.max():.1e} m"
                if name == "ring":
                    ok = ok and dist.max() <= RING_TOLERANCE
                    line += f", closing chord {closing * 1e3:.6f} mm"
        print(line)
    print(f"{len(np.unique(fiber))} fibers, {len(x)} spheres, {n_bonds} bonds")

    t, last = series[-1]
    xe = meshio.read(out / last)
    z, r = xe.points[:, 2], xe.point_data["radius"].ravel()
    print(f"at t = {t:.3f} s: every sphere on the floor or on another fiber: "
          f"min (z - r) = {(z - r).min():.2e} m, max z = {z.max() * 1e3:.3f} mm")
    return (ok and len(np.unique(fiber)) == 6 and len(x) == 163 and n_bonds == 158
            and (z - r).min() >= -OVERLAP_TOLERANCE and HIGHEST[0] <= z.max() <= HIGHEST[1])


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
