#!/usr/bin/python3
"""Compares the tapered cantilever's static tip deflection with Euler-Bernoulli (README.md).

    examples/tapered_cantilever/check.py OUT   (OUT from: build/fiberdem run examples/tapered_cantilever/scene.toml --out OUT)

The spheres' radius is r(x) = 1.5 mm - 0.01 x along the fiber and consecutive spheres touch, so
the bond section is a tapered rod of radius r(x)/2 (r* = r_i r_j / (r_i + r_j)): EI(x) = Y* pi
(r(x)/2)^4 / 4 with Y* = Y / (2 (1 - nu^2)). Each free sphere k carries P_k = m_k g at x_k; the
clamp is the centre of sphere 1 (fixed_first = 2). The tip deflection is the unit-load integral
w = int M(x) (x_tip - x) / EI(x) dx, M(x) = sum_{x_k > x} P_k (x_k - x), by Gauss-Legendre
quadrature (8 points between consecutive centres: exact to round-off for this smooth integrand).
Exits 1 when the run's last tip deflection is off by more than TOLERANCE, or the spheres do not
have the radius column's radii and touch."""

import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

Y, NU, RHO, G = 1.0e10, 0.25, 2500.0, 9.81   # scene.toml
R0, R1, LENGTH = 1.5e-3, 0.5e-3, 0.1         # fiber.csv: radius at x = 0 and x = 0.1 m
CLAMPED = 2
TOLERANCE = 0.005    # relative; measured +0.02 % (the chain's shear, its discrete clamp)
GEOMETRY = 1e-9      # radii and chords, relative: both are doubles in the VTU


def radius(x):
    return R0 + (R1 - R0) * x / LENGTH


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    first = meshio.read(out / series[0][1])
    x = first.points[:, 0]
    r = first.point_data["radius"]
    m = first.point_data["mass"]
    radii = max(abs(r[k] / radius(x[k]) - 1.0) for k in range(len(x)))
    chords = max(abs((x[k + 1] - x[k]) / (r[k] + r[k + 1]) - 1.0) for k in range(len(x) - 1))
    print(f"{len(x)} spheres, radius {r[0] * 1e3:.3f} .. {r[-1] * 1e3:.3f} mm: radii against "
          f"r(x) to {radii:.1e}, chords against r_k + r_k+1 to {chords:.1e}")

    Y_star = Y / (2.0 * (1.0 - NU**2))
    x_c, x_tip = x[CLAMPED - 1], x[-1]
    loads = [(x[k], m[k] * G) for k in range(CLAMPED, len(x))]
    nodes, weights = np.polynomial.legendre.leggauss(8)
    w = 0.0
    for a, b in zip(x[CLAMPED - 1:-1], x[CLAMPED:]):
        for u, weight in zip(nodes, weights):
            s = 0.5 * (a + b) + 0.5 * (b - a) * u
            M = sum(P * (xk - s) for xk, P in loads if xk > s)
            EI = Y_star * math.pi * (radius(s) / 2.0) ** 4 / 4.0
            w += 0.5 * (b - a) * weight * M * (x_tip - s) / EI

    t, last = series[-1]
    tip = first.points[-1, 2] - meshio.read(out / last).points[-1, 2]
    err = tip / w - 1.0
    print(f"at t = {t:.3f} s: tip deflection {tip:.5e} m, Euler-Bernoulli {w:.5e} m "
          f"({100 * err:+.3f} %)")
    return abs(err) <= TOLERANCE and radii <= GEOMETRY and chords <= GEOMETRY


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
