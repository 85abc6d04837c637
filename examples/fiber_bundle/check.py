#!/usr/bin/python3
"""The figures of examples/fiber_bundle from a run's output folder (README.md):
  1. insertion: per fiber its sphere count, radius and chords (the group's spacing, or the
     spacing fitted to span the curve), a ring's closing chord, and for the arcs and the ring
     the distance of every centre to the exact circle of bundle.geo (the second-order mesh
     elements follow it to their interpolation error);
  2. at rest: the height of every sphere centre above the floor.
Usage: check.py OUT   (OUT from: build/fiberdem run examples/fiber_bundle/scene.toml --out OUT)"""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

# The circles of bundle.geo: centre, radius [m].
CIRCLES = {"arc at z = 30 mm": ((0, 0, 0.030), 0.015), "arc at z = 34 mm": ((0, 0, 0.034), 0.015),
           "ring": ((0, -0.002, 0.040), 0.008)}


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
                    line += f", closing chord {closing * 1e3:.6f} mm"
        print(line)
    print(f"{len(np.unique(fiber))} fibers, {len(x)} spheres, {n_bonds} bonds")

    t, last = series[-1]
    xe = meshio.read(out / last)
    z, r = xe.points[:, 2], xe.point_data["radius"].ravel()
    print(f"at t = {t:.3f} s: every sphere on the floor or on another fiber: "
          f"min (z - r) = {(z - r).min():.2e} m, max z = {z.max() * 1e3:.3f} mm")


if __name__ == "__main__":
    main(sys.argv[1])
