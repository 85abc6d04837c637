#!/usr/bin/python3
"""The tensile test's stress-strain curve (README.md): slope against Y*, and the strain at break.

    examples/tensile_test/check.py OUT [--plot PNG]
    (OUT from: build/fiberdem run examples/tensile_test/scene.toml --out OUT)

The held end is at x = 0, the pulled one at L = 20 mm moves at v = 0.1 m/s: strain = v t / L.
Stress = load / A with the load on the pulled clamp (energy.csv, fibers_0_last_force_x) and
A = pi r*^2, r* = r / 2 (the bond of two equal spheres, docs/bond_model.md). For 20 bonds in
series the slope is k_n s_0 / A = Y* = Y / (2 (1 - nu^2)). The bonds break at s = maxDistanceBond:
strain 10 %. Exits 1 when the slope is off by more than TOLERANCE or the break is not at 10 %."""

import csv
import math
import sys
from pathlib import Path

Y, NU, R = 1.0e9, 0.3, 0.5e-3                 # scene.toml
L, V, BONDS, BREAK = 20e-3, 0.1, 20, 0.1      # 21 spheres 1 mm apart; maxDistanceBond 1.1 mm
TOLERANCE = 0.002  # measured below 0.01 %: the dashpots add a constant, not a slope


def main(out, plot=None):
    rows = list(csv.DictReader(open(Path(out) / "energy.csv")))
    area = math.pi * (R / 2.0) ** 2
    strain = [V * float(r["time"]) / L for r in rows]
    stress = [-float(r["fibers_0_last_force_x"]) / area for r in rows]
    intact = [int(float(r["intact_bonds"])) for r in rows]
    # Least squares over the elastic range, 1 % to 9 %.
    pts = [(e, s) for e, s, n in zip(strain, stress, intact) if 0.01 <= e <= 0.09 and n == BONDS]
    n = len(pts)
    me = sum(e for e, _ in pts) / n
    ms = sum(s for _, s in pts) / n
    slope = sum((e - me) * (s - ms) for e, s in pts) / sum((e - me) ** 2 for e, _ in pts)
    y_star = Y / (2.0 * (1.0 - NU**2))
    err = slope / y_star - 1.0
    last_intact = max(e for e, k in zip(strain, intact) if k == BONDS)
    first_broken = min((e for e, k in zip(strain, intact) if k < BONDS), default=math.inf)
    print(f"slope {slope:.6e} Pa over {n} points, Y* = {y_star:.6e} Pa ({100 * err:+.4f} %); "
          f"broke between strain {last_intact:.5f} and {first_broken:.5f} "
          f"(maxDistanceBond: {BREAK:.5f})")
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot([100 * e for e in strain], [s / 1e6 for s in stress], ".-", label="fiberdem")
        ax.plot([0, 100 * BREAK], [0, y_star * BREAK / 1e6], "--", label="Y* strain")
        ax.set_xlabel("strain [%]")
        ax.set_ylabel("stress = load / A [MPa]")
        ax.set_title("tensile test: 20 bonds pulled at 0.1 m/s")
        ax.legend()
        fig.tight_layout()
        fig.savefig(plot, dpi=100)
    return abs(err) <= TOLERANCE and last_intact <= BREAK + 1e-9 < first_broken + 1e-3


if __name__ == "__main__":
    args = sys.argv[1:]
    plot = args[args.index("--plot") + 1] if "--plot" in args else None
    sys.exit(0 if main(args[0], plot) else 1)
