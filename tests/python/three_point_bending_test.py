#!/usr/bin/python3
"""examples/three_point_bending, the first half of its run (DESIGN.md §4, docs/contact_model.md):
a plunger (a moving rectangle wall) presses a fiber on two frictionless supports. The plunger's
force against the mid-span deflection (its travel since it touched, less the Hertz indentations)
has the slope of the beam formula, 48 EI / L^3 with EI = Y* I (docs/bond_model.md), within 1 %;
each support carries half the load; the work the plunger did is in the energy balance. The
moving plunger is written as a walls series: at every output time its corners are where its
prescribed velocity has carried them, the supports stay put."""

import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio

from fiberdem_test import check, main, read_csv, run, scratch

Y, NU, R, E_C = 1.0e10, 0.3, 0.5e-3, 1.0e10   # as in the example's scene.toml
L, U, GAP = 0.04, 0.01, 0.05e-3
PLUNGER_Z0 = 1.05e-3  # m, the plunger's height at t = 0 (scene.toml)
SLOPE_TOLERANCE = 0.01  # measured +0.15 %: the discrete chain and the damping's drag


def test(exe, source):
    y_star = Y / (2.0 * (1.0 - NU**2))
    stiffness = 48.0 * y_star * math.pi * (R / 2.0) ** 4 / 4.0 / L**3
    y_star_c = 1.0 / (2.0 * (1.0 - NU**2) / E_C)

    def indentation(f):
        return (3.0 * max(f, 0.0) / (4.0 * y_star_c * math.sqrt(R))) ** (2.0 / 3.0)

    with scratch() as tmp:
        out = Path(tmp) / "bending"
        code, _, err = run(exe, "run", source / "examples/three_point_bending/scene.toml",
                           "--out", out, "--duration", 0.1, "-q")
        check(code == 0, f"run failed ({code}): {err[-2000:]}")
        rows = read_csv(out / "energy.csv")
        points = []
        for r in rows:
            P = r["wall_2_force_z"]
            w = U * (r["time"] - GAP / U) - indentation(P) - indentation(0.5 * P)
            if 0.3e-3 <= w <= 1.0e-3:
                points.append((w, P))
        check(len(points) >= 20, f"only {len(points)} outputs with w in [0.3, 1.0] mm")
        n = len(points)
        mw = sum(w for w, _ in points) / n
        mp = sum(p for _, p in points) / n
        slope = sum((w - mw) * (p - mp) for w, p in points) / sum((w - mw) ** 2 for w, _ in points)
        print(f"[measured] three-point bending: dP/dw = {slope:.5g} N/m, 48 EI/L^3 = "
              f"{stiffness:.5g} N/m ({100 * (slope / stiffness - 1):+.3f} %)")
        check(abs(slope / stiffness - 1.0) <= SLOPE_TOLERANCE,
              f"slope {slope} N/m against 48 EI / L^3 = {stiffness} N/m")

        last = rows[-1]
        P = last["wall_2_force_z"]
        for k in (0, 1):
            check(abs(last[f"wall_{k}_force_z"] + 0.5 * P) <= 2e-3 * P,
                  f"support {k} carries {last[f'wall_{k}_force_z']} N, expected {-0.5 * P} N")
        # Energy: the plunger's work went into bending, damping and drag; the balance holds.
        check(last["wall_work"] > 0.0, "the plunger did no work")
        drift = max(abs(r["total"] - rows[0]["total"]) for r in rows)
        check(drift <= 1e-3 * last["wall_work"],
              f"energy balance drift {drift} J against the work {last['wall_work']} J")
        print(f"[measured] supports {last['wall_0_force_z']:.5g}, {last['wall_1_force_z']:.5g} N "
              f"for P = {P:.5g} N; energy balance {drift / last['wall_work']:.2e} of the work")

        # The walls series: one walls file per particles file, at the same times; the plunger
        # (wall 2) at z0 - U t, the supports at z = 0.
        def pvd(name):
            return [(float(d.get("timestep")), d.get("file"))
                    for d in ET.parse(out / name).getroot().iter("DataSet")]
        walls, particles = pvd("walls.pvd"), pvd("particles.pvd")
        check(not (out / "walls.vtu").exists(), "walls.vtu written although a wall moves")
        check([t for t, _ in walls] == [t for t, _ in particles],
              f"walls.pvd times {len(walls)} entries, particles.pvd {len(particles)}")
        worst = 0.0
        for t, f in walls:
            mesh = meshio.read(out / f)
            wall_id = mesh.cell_data["wall_id"][0]
            tri = mesh.cells[0].data
            for w, z in ((0, 0.0), (1, 0.0), (2, PLUNGER_Z0 - U * t)):
                zs = mesh.points[tri[wall_id == w].ravel(), 2]
                worst = max(worst, float(abs(zs - z).max()))
        check(worst <= 1e-15, f"a wall vertex is {worst} m off its prescribed height")
        print(f"[measured] walls series: {len(walls)} files, vertices on their prescribed path "
              f"to {worst:.1e} m")

        # The example's own check.py on the same output gives the README's slope figure.
        p = subprocess.run([sys.executable, str(source / "examples/three_point_bending/check.py"),
                            str(out)], capture_output=True, text=True, timeout=600)
        check(p.returncode == 0, f"check.py exit {p.returncode}: {p.stderr[-2000:]}")
        m = re.search(r"slope dP/dw over w = 0.3 .. 1.0 mm: (\S+) N/m, (\S+) % against", p.stdout)
        check(m is not None, f"check.py printed no slope: {p.stdout}")
        check(abs(float(m.group(1)) / slope - 1.0) <= 1e-4 and  # printed to 5 digits
              abs(float(m.group(2))) <= 100 * SLOPE_TOLERANCE,
              f"check.py: {m.group(0)}, this test: {slope} N/m")
        print(f"[measured] check.py: {m.group(0)}")


if __name__ == "__main__":
    main(test)
