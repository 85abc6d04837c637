#!/usr/bin/python3
"""The pulses and the break of examples/fiber_break (README.md). Each pulse carries the
elongation a v / c (a = 5 mm the pulled length, v = 2.7 and 3.9 m/s): the bond extensions of one
half of each fiber sum to it while the pulse runs (at the output nearest 0.26 ms). Of the two
fibers only the upper one (pulled
at 3.9 m/s, fiber 1) breaks, at exactly one bond, its centre one (bond 29 of its 0..58, id
59 + 29 = 88), when the two pulses meet there: the fronts travel 24.5 mm at
c = s_0 sqrt(k_n / m) = 45.4 m/s (0.54 ms), the peaks behind them arrive about 0.1 ms later.

    examples/fiber_break/check.py OUT      (OUT from: build/fiberdem run examples/fiber_break/scene.toml --out OUT)

Exits 1 when a figure is off."""

import csv
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio

Y, NU, R, S0, RHO = 1.0e7, 0.3, 0.5e-3, 1.0e-3, 1000.0   # scene.toml
TRAVEL = 24.5e-3                                          # m: from the pulled ends to the centre
BONDS, CENTRE_BOND = 118, 59 + 29
PULLED, SPEEDS = 5.0e-3, (2.7, 3.9)                        # m, m/s: fibers.csv
PULSE_TIME, PULSE_TOLERANCE = 0.26e-3, 0.02  # s; measured -0.7 %, the discrete chain's dispersion
BREAK_WINDOW = (1.0, 1.3)  # the break after the fronts meet: 1.0 .. 1.3 times TRAVEL / c


def main(out):
    out = Path(out)
    k_n = Y / (2.0 * (1.0 - NU**2)) * math.pi * (R / 2.0) ** 2 / S0  # A = pi r*^2, r* = r / 2
    c = S0 * math.sqrt(k_n / (RHO * 4.0 / 3.0 * math.pi * R**3))
    rows = list(csv.DictReader(open(out / "energy.csv")))
    broken = [float(r["time"]) for r in rows if int(r["intact_bonds"]) < BONDS]
    series = [d.get("file") for d in ET.parse(out / "bonds.pvd").getroot().iter("DataSet")]
    ids = set(meshio.read(out / series[-1]).cell_data["bond_id"][0].ravel().astype(int).tolist())
    missing = sorted(set(range(BONDS)) - ids)
    ok = True
    t_pulse, f_pulse = min(((float(d.get("timestep")), d.get("file")) for d in
                            ET.parse(out / "bonds.pvd").getroot().iter("DataSet")),
                           key=lambda x: abs(x[0] - PULSE_TIME))
    b = meshio.read(out / f_pulse)
    bond_id = b.cell_data["bond_id"][0].ravel().astype(int)
    strain = b.cell_data["strain"][0].ravel()
    for fiber, (first, v) in enumerate(zip((0, 59), SPEEDS)):
        half = (bond_id >= first) & (bond_id < first + 29)
        elongation, expected = S0 * strain[half].sum(), PULLED * v / c
        print(f"at t = {t_pulse * 1e3:.3f} ms fiber {fiber}: bond extensions of its left half "
              f"{elongation:.4e} m, a v / c = {expected:.4e} m "
              f"({100 * (elongation / expected - 1):+.2f} %)")
        ok = ok and abs(elongation / expected - 1.0) <= PULSE_TOLERANCE
    t_meet = TRAVEL / c
    t_break = broken[0] if broken else math.nan
    print(f"wave speed c = {c:.4g} m/s, fronts meet at {t_meet * 1e3:.3f} ms; broken bonds "
          f"{missing} (centre of the upper fiber: {CENTRE_BOND}), first output without it at "
          f"{t_break * 1e3:.3f} ms")
    return (ok and missing == [CENTRE_BOND]
            and BREAK_WINDOW[0] * t_meet <= t_break <= BREAK_WINDOW[1] * t_meet)


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
