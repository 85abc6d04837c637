#!/usr/bin/python3
"""The figures of examples/fiber_pile from a run's output folder (README.md):
  1. the fall: until the first contact (no sphere or wall contact yet) the pile falls freely
     against the drag c: its momentum is p_z = -M g (1 - exp(-c t)) / c;
  2. at rest (a run to the scene's 0.3 s): the box carries the weight, wall_0_force_z = -M g,
     M = 2400 spheres of radius 0.5 mm and density 1000 kg/m^3, and the energy balance (`total`
     of energy.csv) holds to a small part of the energy released.

    examples/fiber_pile/check.py OUT   (OUT from: build/fiberdem run examples/fiber_pile/scene.toml --out OUT)

A shortened run (--duration below 0.3 s) checks the fall only. Exits 1 when a figure is off by
more than its tolerance."""

import csv
import math
import sys
from pathlib import Path

N, R, RHO, G, C = 2400, 0.5e-3, 1000.0, 9.81, 5.0   # scene.toml, fibers.csv
AT_REST = 0.3                  # s, the scene's duration
FALL_TOLERANCE = 1e-6          # relative; velocity Verlet's error (c dt)^2 ~ 1e-10
WEIGHT_TOLERANCE = 5e-3        # relative; measured +0.06 % (the pile still settling)
BALANCE_TOLERANCE = 5e-3       # of the energy released; measured 8e-4


def main(out):
    rows = list(csv.DictReader(open(Path(out) / "energy.csv")))
    M = N * RHO * 4.0 / 3.0 * math.pi * R**3
    falling = [r for r in rows if int(r["contacts"]) == 0 and int(r["wall_contacts"]) == 0]
    worst = 0.0
    for r in falling[1:]:
        t = float(r["time"])
        expected = -M * G * (1.0 - math.exp(-C * t)) / C
        worst = max(worst, abs(float(r["momentum_z"]) / expected - 1.0))
    print(f"free fall over {len(falling)} outputs to t = {float(falling[-1]['time']):.4f} s: "
          f"momentum_z against -M g (1 - exp(-c t)) / c to {worst:.1e} relative")
    ok = len(falling) >= 3 and worst <= FALL_TOLERANCE
    t_end = float(rows[-1]["time"])
    if t_end < AT_REST - 1e-9:
        print(f"ended at t = {t_end:.4f} s: the rest figures need the full run to {AT_REST} s")
        return ok
    F = float(rows[-1]["wall_0_force_z"])
    total = [float(r["total"]) for r in rows]
    released = float(rows[0]["gravity"]) - float(rows[-1]["gravity"])
    balance = (max(total) - min(total)) / released
    print(f"at t = {t_end:.3f} s: wall_0_force_z = {F:.6f} N against -M g = {-M * G:.6f} N "
          f"({100 * (-F / (M * G) - 1.0):+.2f} %); energy balance {balance:.1e} of the "
          f"{released:.3e} J released")
    return ok and abs(-F / (M * G) - 1.0) <= WEIGHT_TOLERANCE and balance <= BALANCE_TOLERANCE


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
