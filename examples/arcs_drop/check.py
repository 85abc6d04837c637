#!/usr/bin/python3
"""examples/arcs_drop at rest (README.md): every sphere centre at z = r = 1 mm on the floor, the
gravity energy left M g r for the 68 spheres, and the energy balance (`total` of energy.csv)
closed to a small part of the energy released.

    examples/arcs_drop/check.py OUT   (OUT from: build/fiberdem run examples/arcs_drop/scene.toml --out OUT)

Exits 1 when a figure is off by more than its tolerance."""

import csv
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

R, RHO, G = 1.0e-3, 1000.0, 9.81
HEIGHT_TOLERANCE = 1e-6     # m; measured 0.7 um (the shape friction locks in on landing)
BALANCE_TOLERANCE = 2e-3    # of the energy released; measured 6.0e-4 at dt_safety = 0.5


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    t, last = series[-1]
    z = meshio.read(out / last).points[:, 2]
    rows = list(csv.DictReader(open(out / "energy.csv")))
    total = [float(r["total"]) for r in rows]
    gravity = [float(r["gravity"]) for r in rows]
    released = gravity[0] - gravity[-1]
    balance = (max(total) - min(total)) / released
    Mgr = len(z) * RHO * 4.0 / 3.0 * math.pi * R**3 * G * R
    print(f"at t = {t:.3f} s: |z - r| <= {np.abs(z - R).max():.2e} m over {len(z)} spheres; "
          f"gravity energy {gravity[-1]:.4e} J (M g r = {Mgr:.4e} J); energy balance "
          f"{100 * balance:.3f} % of the {released:.3e} J released")
    return (np.abs(z - R).max() <= HEIGHT_TOLERANCE and abs(gravity[-1] / Mgr - 1.0) <= 1e-3
            and balance <= BALANCE_TOLERANCE)


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
