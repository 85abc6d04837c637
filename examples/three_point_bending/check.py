#!/usr/bin/python3
"""Compares the three_point_bending run with the beam formula (README.md).

    examples/three_point_bending/check.py [OUT]      (default out/three_point_bending)

The plunger (walls[2]) touches the middle sphere at t_0 = gap / u and then moves on at u; the
mid-span deflection is its travel less the Hertz indentations at the plunger and at the two
supports (each carrying P/2): w = u (t - t_0) - d(P) - d(P/2), d(F) = (3 F / (4 Y* sqrt(r)))^(2/3).
The beam formula for a simply supported span L under a central load: w = P L^3 / (48 EI),
EI = Y* I, Y* = Y / (2 (1 - nu^2)), I = pi r*^4 / 4, r* = r / 2 (docs/bond_model.md).
"""

import csv
import math
import sys
from pathlib import Path

Y, NU, R = 1.0e10, 0.3, 0.5e-3            # fiber: fiberStiffnessYM, fiberPoissonsRatio, radius
E_C = 1.0e10                               # contact youngsModulus of fiber and steel
L, U, GAP = 0.04, 0.01, 0.05e-3            # span, plunger speed, initial gap [m, m/s, m]

Y_STAR = Y / (2.0 * (1.0 - NU**2))
EI = Y_STAR * math.pi * (R / 2.0) ** 4 / 4.0
STIFFNESS = 48.0 * EI / L**3               # P / w [N/m]
Y_STAR_CONTACT = 1.0 / (2.0 * (1.0 - NU**2) / E_C)


def indentation(force):
    return (3.0 * max(force, 0.0) / (4.0 * Y_STAR_CONTACT * math.sqrt(R))) ** (2.0 / 3.0)


def main():
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "out/three_point_bending")
    rows = list(csv.DictReader(open(out / "energy.csv")))
    t_0 = GAP / U
    print(f"EI = {EI:.5g} N m^2, 48 EI / L^3 = {STIFFNESS:.5g} N/m")
    print(f"{'t [s]':>8} {'w [mm]':>9} {'P [N]':>11} {'P/w [N/m]':>11} {'error':>8}")
    errors = []
    for r in rows:
        t = float(r["time"])
        P = float(r["wall_2_force_z"])  # the spheres push the plunger up
        w = U * (t - t_0) - indentation(P) - indentation(0.5 * P)
        if w < 0.1e-3:
            continue
        err = (P / w) / STIFFNESS - 1.0
        errors.append((w, err))
        if len(errors) % 10 == 1 or r is rows[-1]:
            print(f"{t:8.4f} {w * 1e3:9.4f} {P:11.5g} {P / w:11.5g} {100 * err:7.3f}%")
    supports = [float(rows[-1][f"wall_{k}_force_z"]) for k in (0, 1)]
    print(f"supports at the end: {supports[0]:.5g} N, {supports[1]:.5g} N "
          f"(each -P/2 = {-0.5 * float(rows[-1]['wall_2_force_z']):.5g} N)")
    # Least-squares slope of P(w) over w in [0.3, 1.0] mm (w / L up to 2.5 %), past the
    # vibration the plunger's first touch excites.
    fit = [(w, (1.0 + e) * STIFFNESS * w) for w, e in errors if 0.3e-3 <= w <= 1.0e-3]
    n = len(fit)
    mw = sum(w for w, _ in fit) / n
    mp = sum(p for _, p in fit) / n
    slope = sum((w - mw) * (p - mp) for w, p in fit) / sum((w - mw) ** 2 for w, _ in fit)
    print(f"slope dP/dw over w = 0.3 .. 1.0 mm: {slope:.5g} N/m, "
          f"{100 * (slope / STIFFNESS - 1):+.3f} % against 48 EI / L^3")
    print(f"secant P/w: {100 * errors[-1][1]:+.3f} % at w = {errors[-1][0] * 1e3:.2f} mm")


if __name__ == "__main__":
    main()
