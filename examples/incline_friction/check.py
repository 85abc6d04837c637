#!/usr/bin/python3
"""Coulomb sliding on examples/incline_friction's 25 degree slope (README.md): the slider
(fiber 0, mu = 0.3) moves down the slope with a = g (sin 25 - 0.3 cos 25) = 1.4786 m/s^2, so
by time t by a t^2 / 2 at a t (the mean over its spheres); the sticker (fiber 1, mu = 0.8 >
tan 25) creeps only by the elastic give of the tangential spring.

    examples/incline_friction/check.py OUT   (OUT from: build/fiberdem run examples/incline_friction/scene.toml --out OUT)

Exits 1 when a figure is off by more than its tolerance."""

import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

G, ANGLE, MU = 9.81, math.radians(25.0), 0.3
DOWN = np.array([math.cos(ANGLE), 0.0, -math.sin(ANGLE)])  # down the slope, in its plane
TOLERANCE = 1e-3   # relative; measured 1e-5 (the start's settling into the Hertz overlap)
CREEP = 1e-6       # m; measured 0.08 um


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    first, (t, last) = meshio.read(out / series[0][1]), series[-1]
    m = meshio.read(out / last)
    fiber = m.point_data["fiber_id"].ravel()
    moved = (m.points - first.points) @ DOWN
    speed = m.point_data["velocity"] @ DOWN
    a = G * (math.sin(ANGLE) - MU * math.cos(ANGLE))
    s, v = moved[fiber == 0].mean(), speed[fiber == 0].mean()
    creep = np.abs(moved[fiber == 1]).max()
    print(f"at t = {t:.5f} s: the slider moved {s * 1e3:.4f} mm at {v:.5f} m/s, a t^2/2 = "
          f"{0.5 * a * t * t * 1e3:.4f} mm, a t = {a * t:.5f} m/s (a = {a:.4f} m/s^2); the "
          f"sticker crept {creep:.1e} m")
    return (abs(s / (0.5 * a * t * t) - 1.0) <= TOLERANCE and abs(v / (a * t) - 1.0) <= TOLERANCE
            and creep <= CREEP)


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
