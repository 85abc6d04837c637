#!/usr/bin/python3
"""Strength-based breakage (docs/bond_model.md): two bonded spheres flying apart with a tensile
strength sigma_t break on the first step whose strain reaches sigma_t / Y* (long before
maxDistanceBond), breaks.csv records it (cause tension, the contact point, the energy released)
and energy.csv counts it by cause with `total` conserved across the break. Without a strength,
the same pair breaks by stretch beyond maxDistanceBond, breaks.csv says so and energy.csv has
no columns by cause."""

import csv
import math
from pathlib import Path

import meshio

from fiberdem_test import check, main, read_csv, run, scratch

Y, NU, RHO, R, S0, S_MAX, V = 1.0e7, 0.3, 1000.0, 0.5e-3, 1.0e-3, 1.1e-3, 5.0
SIGMA_T = 2.0e5  # [Pa]: strain 2e5 / Y* = 0.0364, a third of maxDistanceBond's 0.1
DT = 1.0e-7


def scene(strength):
    return f"""
[simulation]
duration = 3.0e-5
dt = {DT}
output_interval = {DT}
gravity = [0.0, 0.0, 0.0]

[materials.m]
density = {RHO}
fiberStiffnessYM = {Y}
fiberPoissonsRatio = {NU}
{strength}

[[fibers]]
file = "pair.csv"
material = "m"
radius = {R}
spacing = {S0}
maxDistanceBond = {S_MAX}
"""


CURVE = f"fiber,x,y,z,vx,vy,vz\n0,0,0,0,{-V},0,0\n0,{S0},0,0,{V},0,0\n"


def read_breaks(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run_pair(tmp, strength):
    (tmp / "scene.toml").write_text(scene(strength))
    (tmp / "pair.csv").write_text(CURVE)
    out = tmp / "out"
    code, _, err = run(exe_path, "run", tmp / "scene.toml", "--out", out, "-q")
    check(code == 0, f"run failed ({code}): {err}")
    return out


def strains(out):
    return [math.dist(*meshio.read(f).points[:2]) / S0 - 1.0
            for f in sorted(out.glob("particles_*.vtu"))]


exe_path = None


def test(exe, source):
    global exe_path
    exe_path = exe
    Y_star = Y / (2.0 * (1.0 - NU**2))
    k_n = Y_star * math.pi * (R / 2.0) ** 2 / S0
    with scratch() as tmp:
        out = run_pair(Path(tmp), f"fiberTensileStrength = {SIGMA_T}")
        eps = strains(out)
        first = next(k for k, e in enumerate(eps) if e >= SIGMA_T / Y_star)
        breaks = read_breaks(out / "breaks.csv")
        check(len(breaks) == 1, f"{len(breaks)} rows in breaks.csv, expected 1")
        b = breaks[0]
        check(int(b["step"]) == first, f"broke at step {b['step']}, the strain reached "
              f"sigma_t / Y* = {SIGMA_T / Y_star:.6g} at step {first}")
        check(b["cause"] == "tension", f"cause {b['cause']}, expected tension")
        check((b["bond"], b["sphere_i"], b["sphere_j"], b["fiber"]) == ("0", "0", "1", "0"),
              f"bond, spheres, fiber: {b}")
        x = meshio.read(sorted(out.glob("particles_*.vtu"))[first]).points
        mid = (x[0] + x[1]) / 2.0
        check(all(abs(float(b[c]) - mid[k]) < 1e-12 for k, c in enumerate("xyz")),
              f"break at {b['x']}, {b['y']}, {b['z']}, the contact point is {mid}")
        # The energy held: between 1/2 k_n (s - s_0)^2 of the step before and of the step.
        lo, hi = (0.5 * k_n * (e * S0) ** 2 for e in (eps[first - 1], eps[first]))
        check(lo <= float(b["energy"]) <= hi, f"energy {b['energy']} not in [{lo}, {hi}]")
        rows = read_csv(out / "energy.csv")
        check(rows[-1]["broken_tension"] == 1 and rows[-1]["broken_stretch"] == 0
              and rows[-1]["broken_shear"] == 0, f"counts by cause: {rows[-1]}")
        check(rows[first - 1]["broken_tension"] == 0, "counted before it broke")
        check(abs(rows[-1]["broken_bond_energy"] - float(b["energy"])) < 1e-12 * hi,
              "broken_bond_energy is not the energy breaks.csv records")
        drift = max(abs(r["total"] - rows[0]["total"]) for r in rows) / rows[0]["total"]
        check(drift < 1e-4, f"total drifts by {drift:.3g} of itself across the break")

    with scratch() as tmp:
        out = run_pair(Path(tmp), "")
        eps = strains(out)
        first = next(k for k, e in enumerate(eps) if e * S0 + S0 > S_MAX)
        breaks = read_breaks(out / "breaks.csv")
        check(len(breaks) == 1 and breaks[0]["cause"] == "stretch"
              and int(breaks[0]["step"]) == first, f"breaks.csv without a strength: {breaks}")
        rows = read_csv(out / "energy.csv")
        check("broken_tension" not in rows[0], "columns by cause without a strength")


if __name__ == "__main__":
    main(test)
