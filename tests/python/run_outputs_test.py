#!/usr/bin/python3
"""A real run of examples/cantilever: its VTU/PVD series read back with meshio have the
expected counts and arrays, the PVD times are the output times, energy.csv balances energy and
run.json describes the run."""

import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from fiberdem_test import check, main, read_csv, run, scratch

STEPS = 3000
# Energy balance of velocity Verlet: kinetic + elastic + gravity + dissipated is conserved to
# O(dt^2); over 3000 steps at dt = 0.5 dt_c the error stays far below 1e-6 of the work done.
ENERGY_BALANCE_TOLERANCE = 1e-6


def test(exe, source):
    with scratch() as tmp:
        out = Path(tmp) / "cantilever"
        code, _, err = run(exe, "run", source / "examples/cantilever/scene.toml", "--out", out,
                           "--steps", STEPS, "-q")
        check(code == 0, f"run failed ({code}): {err}")
        check(not Path(str(out) + ".partial").exists(), "the .partial directory was left behind")

        info = json.loads((out / "run.json").read_text())
        check(info["status"] == "completed", f"status {info['status']}")
        check(info["steps"] == STEPS, f"steps {info['steps']}")
        check(info["spheres"] == 51 and info["bonds"] == 50, "counts in run.json")
        names = [t["term"] for t in info["pipeline"]]
        check(names == ["cohesion fiber bonds", "gravity", "viscous damping"], f"pipeline {names}")
        dt = info["dt_s"]
        gov = min(l["dt_critical_s"] for l in info["time_step_limits"])
        check(abs(dt - info["scene"]["simulation"]["dt_safety"] * gov) <= 1e-15 * dt,
              f"dt {dt} is not dt_safety x the governing limit {gov}")

        checker = Path(__file__).with_name("check_vtu_series.py")
        p = subprocess.run([sys.executable, str(checker), str(out), "--spheres", "51",
                            "--bonds-first", "50", "--bonds-last", "50"],
                           capture_output=True, text=True)
        check(p.returncode == 0, f"check_vtu_series: {p.stdout}{p.stderr}")

        # PVD times: the simulation time of every output row of energy.csv.
        rows = read_csv(out / "energy.csv")
        times = [float(d.get("timestep")) for d in
                 ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
        check(len(times) == len(rows), f"{len(times)} PVD entries, {len(rows)} CSV rows")
        for t, r in zip(times, rows):
            check(abs(t - r["time"]) <= 1e-15 * max(t, 1e-30), f"PVD time {t} vs CSV {r['time']}")
        check(abs(times[-1] - STEPS * dt) <= 1e-9 * STEPS * dt, f"last time {times[-1]}")

        # Energy balance: the total is conserved (it starts at 0: at rest, gravity at z = 0).
        work = max(abs(r["gravity"]) for r in rows)
        check(work > 0, "gravity did no work")
        drift = max(abs(r["total"] - rows[0]["total"]) for r in rows)
        check(drift <= ENERGY_BALANCE_TOLERANCE * work,
              f"energy balance drift {drift:.3e} J > {ENERGY_BALANCE_TOLERANCE} x {work:.3e} J")
        # The clamp holds the momentum sink: only free spheres count; the bond count is constant.
        check(all(r["intact_bonds"] == 50 for r in rows), "bonds broke in the cantilever")


if __name__ == "__main__":
    main(test)
