#!/usr/bin/python3
"""Plastic bending (docs/bond_model.md): a cantilever of 6 spheres, clamped at its first, set
swinging and left to settle under background drag with no load. With fiberYieldStress its root
yields and it keeps a permanent bend; without, it comes back straight. energy.csv books the
plastic work (its own column, never decreasing) so that `total` stays conserved, and a run
resumed from a checkpoint taken while the fiber flows gives the same rows bit for bit."""

import csv
from pathlib import Path

import meshio

from fiberdem_test import check, main, read_csv, run, scratch

SCENE = """
[simulation]
duration = 0.05
output_interval = 0.01
gravity = [0.0, 0.0, 0.0]
viscous_damping = 200.0

[materials.wire]
density = 1000.0
fiberStiffnessYM = 1.0e7
fiberPoissonsRatio = 0.3
{yield_line}

[[fibers]]
file = "wire.csv"
material = "wire"
radius = 0.5e-3
spacing = 1.0e-3
fixed_first = 1
"""
# A rigid swing about the clamped end: 0.2 m/s per mm from it.
CURVE = "fiber,x,y,z,vx,vy,vz\n" + "".join(f"0,{k * 1e-3},0,0,0,{0.2 * k},0\n" for k in range(6))


def swing(exe, tmp, yield_line, *extra):
    (tmp / "scene.toml").write_text(SCENE.format(yield_line=yield_line))
    (tmp / "wire.csv").write_text(CURVE)
    out = tmp / "out"
    code, _, err = run(exe, "run", tmp / "scene.toml", "--out", out, "-q", *extra)
    check(code == 0, f"run failed ({code}): {err}")
    return out


def tip(out):
    return meshio.read(sorted(out.glob("particles_*.vtu"))[-1]).points[-1]


def test(exe, source):
    with scratch() as tmp:
        out = swing(exe, Path(tmp), "fiberYieldStress = 3.0e4")
        rows = read_csv(out / "energy.csv")
        check(rows[-1]["kinetic"] < 1e-5 * rows[0]["kinetic"], "the wire has not settled")
        bend = tip(out)[1]
        check(bend > 1.0e-3, f"plastic wire: tip at y = {bend:.3g} m, expected a kept bend > 1 mm")
        work = [r["plastic_work"] for r in rows]
        check(work[-1] > 0.3 * rows[0]["total"] and all(b >= a for a, b in zip(work, work[1:])),
              f"plastic work {work}")
        drift = max(abs(r["total"] / rows[0]["total"] - 1.0) for r in rows)
        check(drift < 1e-4, f"total drifts by {drift:.3g} of itself with plastic flow")

        # A resume from a checkpoint while the root yields continues bit for bit.
        again = Path(tmp) / "again"
        again.mkdir()
        out2 = swing(exe, again, "fiberYieldStress = 3.0e4", "--steps", "2000")
        code, _, err = run(exe, "resume", out2, "-q", "--duration", "0.05")
        check(code == 0, f"resume failed ({code}): {err}")
        with open(out / "energy.csv") as a, open(out2 / "energy.csv") as b:
            full = {r.split(",")[0]: r for r in a}
            for r in b:
                step = r.split(",")[0]
                check(step not in full or full[step] == r, f"resumed row of step {step} differs")
        check(abs(tip(out2)[1] - bend) == 0.0, "the resumed wire ends elsewhere")

    with scratch() as tmp:
        out = swing(exe, Path(tmp), "")
        straight = tip(out)[1]
        check(abs(straight) < 5.0e-5, f"elastic wire: tip at y = {straight:.3g} m, not straight")
        check("plastic_work" not in read_csv(out / "energy.csv")[0], "plastic_work column without "
              "fiberYieldStress")


if __name__ == "__main__":
    main(test)
