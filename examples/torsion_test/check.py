#!/usr/bin/python3
"""The torsion test's torque against the angle (README.md): its slope against k_tw / 20.

    examples/torsion_test/check.py OUT [--plot PNG]
    (OUT from: build/fiberdem run examples/torsion_test/scene.toml --out OUT)

The held end is at x = 0; the other turns about the fiber's axis at omega = 40 rad/s: angle =
omega t. The torque is the load on the turned clamp about its centre (energy.csv,
fibers_0_last_torque_x). One bond twists with k_tw = G* J / s_0, J = pi r*^4 / 2, r* = r / 2,
G* = Y / (4 (2 - nu) (1 + nu)) (docs/bond_model.md); 20 in series give k_tw / 20. Exits 1 when
the slope is off by more than TOLERANCE."""

import csv
import math
import sys
from pathlib import Path

Y, NU, R, S0 = 1.0e9, 0.3, 0.5e-3, 1.0e-3     # scene.toml
OMEGA, BONDS = 40.0, 20
TOLERANCE = 0.002  # measured -0.03 %: the twist of 1 rad is not quite linear


def main(out, plot=None):
    rows = list(csv.DictReader(open(Path(out) / "energy.csv")))
    angle = [OMEGA * float(r["time"]) for r in rows]
    torque = [-float(r["fibers_0_last_torque_x"]) for r in rows]
    pts = [(a, t) for a, t in zip(angle, torque) if 0.1 <= a <= 0.9]
    n = len(pts)
    ma = sum(a for a, _ in pts) / n
    mt = sum(t for _, t in pts) / n
    slope = sum((a - ma) * (t - mt) for a, t in pts) / sum((a - ma) ** 2 for a, _ in pts)
    g_star = Y / (4.0 * (2.0 - NU) * (1.0 + NU))
    k_tw = g_star * math.pi * (R / 2.0) ** 4 / 2.0 / S0
    err = slope / (k_tw / BONDS) - 1.0
    print(f"slope {slope:.6e} N m/rad over {n} points, k_tw / {BONDS} = {k_tw / BONDS:.6e} "
          f"N m/rad ({100 * err:+.4f} %)")
    if plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 4))
        ax.plot(angle, [1e6 * t for t in torque], ".-", label="fiberdem")
        ax.plot([0, max(angle)], [0, 1e6 * k_tw / BONDS * max(angle)], "--",
                label="k_tw / 20 angle")
        ax.set_xlabel("angle [rad]")
        ax.set_ylabel("torque [µN m]")
        ax.set_title("torsion test: 20 bonds turned at 40 rad/s")
        ax.legend()
        fig.tight_layout()
        fig.savefig(plot, dpi=100)
    return abs(err) <= TOLERANCE


if __name__ == "__main__":
    args = sys.argv[1:]
    plot = args[args.index("--plot") + 1] if "--plot" in args else None
    sys.exit(0 if main(args[0], plot) else 1)
