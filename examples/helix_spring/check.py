#!/usr/bin/python3
"""The static extension of examples/helix_spring under its own weight (README.md): bond j from
the clamp carries the N - j + 1 free spheres below it, so a close-coiled spring of coil radius R
and pitch angle alpha (tan alpha = pitch / (2 pi R)) extends by

    delta = m g R^2 s_0 (cos^2 alpha / GJ + sin^2 alpha / EI) N (N + 1) / 2,

GJ = G* 2I, EI = Y* I, I = pi r*^4 / 4, r* = r / 2, Y* = Y / (2 (1 - nu^2)),
G* = Y / (4 (2 - nu) (1 + nu)) (DESIGN.md §3.2, two equal spheres).

    examples/helix_spring/check.py OUT   (OUT from: build/fiberdem run examples/helix_spring/scene.toml --out OUT)

Exits 1 when the lowest sphere's drop is off by more than TOLERANCE."""

import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio

Y, NU, R_WIRE, RHO, G = 1.0e9, 0.3, 0.5e-3, 1000.0, 9.81   # scene.toml
R_COIL, PITCH, S0, N = 6.0e-3, 3.0e-3, 1.0e-3, 187          # make_helix.py; 189 spheres, 2 clamped
# Measured -1.1 %: the coil radius shrinks as the spring stretches by 30 %, which stiffens it.
TOLERANCE = 0.02


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    z0 = meshio.read(out / series[0][1]).points[-1, 2]
    t, last = series[-1]
    drop = z0 - meshio.read(out / last).points[-1, 2]
    I = math.pi * (R_WIRE / 2.0) ** 4 / 4.0
    EI = Y / (2.0 * (1.0 - NU**2)) * I
    GJ = Y / (4.0 * (2.0 - NU) * (1.0 + NU)) * 2.0 * I
    alpha = math.atan(PITCH / (2.0 * math.pi * R_COIL))
    mg = RHO * 4.0 / 3.0 * math.pi * R_WIRE**3 * G
    delta = (mg * R_COIL**2 * S0 * (math.cos(alpha) ** 2 / GJ + math.sin(alpha) ** 2 / EI)
             * N * (N + 1) / 2.0)
    err = drop / delta - 1.0
    print(f"at t = {t:.3f} s: the lowest sphere dropped {drop * 1e3:.3f} mm, close-coiled spring "
          f"{delta * 1e3:.3f} mm ({100 * err:+.2f} %; GJ = {GJ:.3g} N m^2, EI = {EI:.3g} N m^2)")
    return abs(err) <= TOLERANCE


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
