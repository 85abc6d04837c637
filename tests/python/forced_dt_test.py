#!/usr/bin/python3
"""A forced dt of 3x the critical step (DESIGN.md §5): the run is caught diverging while it runs,
stops with an error naming the step, the fastest term and a dt that would work, exits with 3,
and keeps a complete output whose last state is finite; run.json says "diverged". The dt it
suggests does work."""

import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio

from fiberdem_test import check, main, read_csv, run, scratch

SPHERES, S0, R = 11, 2.0e-3, 1.0e-3
SCENE = """
[simulation]
duration = {duration}
dt = {dt}
output_interval = {interval}
gravity = [0.0, 0.0, -9.81]

[materials.glass]
density = 2500.0
fiberStiffnessYM = 1.0e9
fiberPoissonsRatio = 0.25
fiberNormalDampingRatio = 0.05
fiberTangentialDampingRatio = 0.05

[[fibers]]
file = "fiber.txt"
material = "glass"
radius = {r}
spacing = {s0}
maxDistanceBond = {s_max}
fixed_first = 1
"""
GOVERNS = re.compile(r"dt_c = ([0-9.eE+-]+) s .*<- governs")
WORKS = re.compile(r"a dt that would work: ([0-9.eE+-]+) s")


def write_scene(folder, dt, duration, interval):
    (folder / "scene.toml").write_text(SCENE.format(dt=dt, duration=duration, interval=interval,
                                                    r=R, s0=S0, s_max=1.1 * S0))


def finite(array):
    return all(math.isfinite(float(x)) for x in array.ravel())


def test(exe, source):
    with scratch() as tmp:
        tmp = Path(tmp)
        (tmp / "fiber.txt").write_text("".join(f"{k * S0} 0 0\n" for k in range(SPHERES)))

        # The critical step as --dry-run reports it.
        write_scene(tmp, '"auto"', 1e-3, 0.0)
        code, out, err = run(exe, "run", tmp / "scene.toml", "--dry-run")
        check(code == 0, f"dry run failed ({code}): {err}")
        m = GOVERNS.search(out)
        check(m is not None, f"no governing limit in the dry run:\n{out}")
        dt_c = float(m.group(1))

        # Forced dt = 3 dt_c, every step written: caught while running, within a few steps.
        dt = 3.0 * dt_c
        write_scene(tmp, dt, 2000 * dt, dt)
        result = tmp / "forced"
        code, _, err = run(exe, "run", tmp / "scene.toml", "--out", result, "-q")
        check(code == 3, f"exit {code}, expected 3 (diverged); stderr:\n{err}")
        check("is above the critical step" in err, "no warning about the forced dt")
        for fragment in ("error: step ", "the fastest term is cohesion fiber bonds",
                         "a dt that would work: ", "The output keeps the last good state"):
            check(fragment in err, f"message lacks '{fragment}':\n{err}")
        step = int(re.search(r"error: step (\d+)", err).group(1))
        check(0 < step < 2000, f"diverged at step {step}: not detected while running")
        dt_works = float(WORKS.search(err).group(1))
        check(dt_works <= dt_c, f"suggested dt {dt_works} is above the critical step {dt_c}")

        # The output is complete and its last state finite.
        check(result.is_dir() and not Path(str(result) + ".partial").exists(),
              "the output directory was not completed")
        info = json.loads((result / "run.json").read_text())
        check(info["status"] == "diverged", f"run.json status {info['status']}")
        check(info["error"].startswith(f"step {step} "), f"run.json error: {info['error']}")
        check(info["steps"] == step, f"run.json steps {info['steps']}, diverged at {step}")
        rows = read_csv(result / "energy.csv")
        for name in ("particles", "bonds"):
            files = [d.get("file") for d in ET.parse(result / f"{name}.pvd").getroot()
                     .iter("DataSet")]
            check(len(files) == len(rows) >= 2,
                  f"{name}.pvd lists {len(files)} files, energy.csv has {len(rows)} rows")
            for f in files:
                check((result / f).is_file(), f"{name}.pvd lists a missing file {f}")
            last = meshio.read(result / files[-1])
            check(finite(last.points), f"{files[-1]}: non-finite points")
            for key, values in last.point_data.items():
                check(finite(values), f"{files[-1]}: non-finite point data {key}")
            for key, blocks in last.cell_data.items():
                check(all(finite(b) for b in blocks), f"{files[-1]}: non-finite cell data {key}")
        check(all(math.isfinite(v) for r in rows for v in r.values()), "non-finite energy.csv")
        check(rows[-1]["step"] < step, "the diverged state was written")

        # The suggested dt works for the same duration.
        write_scene(tmp, dt_works, 2000 * dt, 0.0)
        code, _, err = run(exe, "run", tmp / "scene.toml", "--out", tmp / "suggested", "-q")
        check(code == 0, f"the suggested dt {dt_works} did not work ({code}):\n{err}")
        print(f"[measured] dt_c = {dt_c:.4g} s; forced 3 dt_c diverged at step {step}; "
              f"suggested {dt_works:.4g} s completed")


if __name__ == "__main__":
    main(test)
