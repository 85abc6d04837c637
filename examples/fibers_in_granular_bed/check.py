#!/usr/bin/python3
"""The figures of examples/fibers_in_granular_bed from a run's output folder (README.md):
  1. the scene: 5,000 loose spheres (fiber_id = -1), 2,500 of radius 1.5 mm and 2,500 of 1 mm,
     and 12 fibers of 31 bonded spheres;
  2. the fall: until the first contact (no sphere or wall contact yet) everything falls freely
     against the drag c: p_z = -M g (1 - exp(-c t)) / c, M the mass of all spheres, loose and
     bonded;
  3. at rest (a run to the scene's 0.6 s): the five walls together carry the weight M g.

    examples/fibers_in_granular_bed/check.py OUT   (OUT from: build/fiberdem run examples/fibers_in_granular_bed/scene.toml --out OUT)

A shortened run (--duration below 0.6 s) checks 1 and 2 only. Exits 1 when a figure is off by
more than its tolerance."""

import csv
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

G, C = 9.81, 5.0                      # scene.toml
LOOSE = {1.5e-3: 2500, 1.0e-3: 2500}  # radius: count
FIBERS, PER_FIBER = 12, 31
AT_REST = 0.6                         # s, the scene's duration
FALL_TOLERANCE = 1e-6                 # relative; velocity Verlet's error (c dt)^2 ~ 1e-8
WEIGHT_TOLERANCE = 0.005              # relative; measured +0.001 % (the bed at rest)


def main(out):
    out = Path(out)
    first = ET.parse(out / "particles.pvd").getroot().find(".//DataSet").get("file")
    p = meshio.read(out / first)
    fiber_id, r, m = (p.point_data[k] for k in ("fiber_id", "radius", "mass"))
    loose = fiber_id == -1
    counts = {radius: int(np.sum(loose & (np.abs(r - radius) < 1e-12))) for radius in LOOSE}
    fibers = np.unique(fiber_id[~loose])
    bonded = [int(np.sum(fiber_id == f)) for f in fibers]
    M = float(np.sum(m))
    print(f"{int(np.sum(loose))} loose spheres ({counts[1.5e-3]} of 1.5 mm, {counts[1.0e-3]} of "
          f"1 mm), {len(fibers)} fibers of {sorted(set(bonded))} spheres; M = {M:.6e} kg")
    ok = counts == LOOSE and len(fibers) == FIBERS and set(bonded) == {PER_FIBER}

    rows = list(csv.DictReader(open(out / "energy.csv")))
    falling = [w for w in rows if int(w["contacts"]) == 0 and int(w["wall_contacts"]) == 0]
    worst = 0.0
    for w in falling[1:]:
        t = float(w["time"])
        expected = -M * G * (1.0 - math.exp(-C * t)) / C
        worst = max(worst, abs(float(w["momentum_z"]) / expected - 1.0))
    print(f"free fall over {len(falling)} outputs to t = {float(falling[-1]['time']):.4f} s: "
          f"momentum_z against -M g (1 - exp(-c t)) / c to {worst:.1e} relative")
    ok = ok and len(falling) >= 3 and worst <= FALL_TOLERANCE
    t_end = float(rows[-1]["time"])
    if t_end < AT_REST - 1e-9:
        print(f"ended at t = {t_end:.4f} s: the rest figure needs the full run to {AT_REST} s")
        return ok
    F = sum(float(rows[-1][f"wall_{k}_force_z"]) for k in range(5))
    print(f"at t = {t_end:.3f} s: the walls carry {-F:.6f} N against M g = {M * G:.6f} N "
          f"({100 * (-F / (M * G) - 1.0):+.3f} %)")
    return ok and abs(-F / (M * G) - 1.0) <= WEIGHT_TOLERANCE


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
