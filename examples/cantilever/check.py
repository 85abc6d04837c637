#!/usr/bin/python3
"""Compares the cantilever's static tip deflection with Euler-Bernoulli (README.md).

    examples/cantilever/check.py OUT      (OUT from: build/fiberdem run examples/cantilever/scene.toml --out OUT)

Each free sphere carries P = m g at x_k = 2 mm, ..., 98 mm from the clamp sphere (L = 98 mm):
w = sum_k P x_k^2 (3 L - x_k) / (6 EI), EI = Y* pi r*^4 / 4, Y* = Y / (2 (1 - nu^2)), r* = r / 2.
Exits 1 when the run's last tip deflection is off by more than TOLERANCE."""

import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio

Y, NU, R, RHO, G = 1.0e10, 0.25, 1.0e-3, 2500.0, 9.81   # scene.toml
SPACING, FREE = 2.0e-3, 49                                 # 51 spheres, the first two clamped
TOLERANCE = 0.005  # measured -0.03 %: the discrete chain's shear and the clamp's two spheres


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    z0 = meshio.read(out / series[0][1]).points[-1, 2]
    t, last = series[-1]
    tip = z0 - meshio.read(out / last).points[-1, 2]
    EI = Y / (2.0 * (1.0 - NU**2)) * math.pi * (R / 2.0) ** 4 / 4.0
    P = RHO * 4.0 / 3.0 * math.pi * R**3 * G
    L = FREE * SPACING
    w = sum(P * x * x * (3.0 * L - x) / (6.0 * EI)
            for x in (SPACING * k for k in range(1, FREE + 1)))
    err = tip / w - 1.0
    print(f"at t = {t:.3f} s: tip deflection {tip:.5e} m, Euler-Bernoulli {w:.5e} m "
          f"({100 * err:+.3f} %)")
    return abs(err) <= TOLERANCE


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
