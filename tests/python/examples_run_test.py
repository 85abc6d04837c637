#!/usr/bin/python3
"""Every example scene (examples/*/scene.toml: a new example folder is covered without a change
here) runs for a short --steps override, exits 0, and writes its series: run.json says
completed after exactly that many steps; particles.pvd and bonds.pvd end at steps x dt; the
VTU files pass check_vtu_series.py with the counts of run.json and energy.csv; a scene with
walls writes walls.pvd, one without does not. An example folder without the gallery's
README.md or picture.png gets a note (scripts/render-gallery.sh renders the picture)."""

import json
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

from fiberdem_test import check, main, read_csv, run, scratch

STEPS = 100
MIN_EXAMPLES = 6  # the gallery's promise (README.md, "Gallery")


def check_example(exe, scene, out):
    name = scene.parent.name
    code, _, err = run(exe, "run", scene, "--out", out, "--steps", STEPS, "-q")
    check(code == 0, f"{name}: exit {code}: {err.strip()[-2000:]}")
    info = json.loads((out / "run.json").read_text())
    check(info["status"] == "completed" and info["steps"] == STEPS,
          f"{name}: run.json status {info['status']}, {info['steps']} steps")

    times = [float(d.get("timestep")) for d in
             ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    bond_times = [float(d.get("timestep")) for d in
                  ET.parse(out / "bonds.pvd").getroot().iter("DataSet")]
    check(times == bond_times, f"{name}: particles.pvd and bonds.pvd list different times")
    last = STEPS * info["dt_s"]
    check(times[0] == 0.0 and abs(times[-1] - last) <= 1e-9 * last,
          f"{name}: series runs {times[0]} .. {times[-1]} s, expected 0 .. {last} s")
    rows = read_csv(out / "energy.csv")
    check(len(rows) == len(times), f"{name}: {len(rows)} energy.csv rows, {len(times)} outputs")

    checker = Path(__file__).with_name("check_vtu_series.py")
    p = subprocess.run([sys.executable, str(checker), str(out), "--spheres",
                        str(info["spheres"]), "--bonds-first", str(info["bonds"]),
                        "--bonds-last", str(int(rows[-1]["intact_bonds"]))],
                       capture_output=True, text=True)
    check(p.returncode == 0, f"{name}: check_vtu_series: {p.stdout}{p.stderr}")

    walls = bool(info["scene"].get("walls"))
    check((out / "walls.pvd").is_file() == walls,
          f"{name}: walls.pvd {'missing' if walls else 'written'} for a scene "
          f"{'with' if walls else 'without'} walls")
    missing = [f for f in ("README.md", "picture.png") if not (scene.parent / f).is_file()]
    if missing:  # a note, not a failure: a new example gets its picture from the gallery script
        print(f"{name}: note: no {' or '.join(missing)} yet (scripts/render-gallery.sh {name})")
    print(f"{name}: {info['spheres']} spheres, {info['bonds']} bonds, {len(times)} outputs, "
          f"t = {times[-1]:.4g} s{', walls' if walls else ''}")


def test(exe, source):
    scenes = sorted((source / "examples").glob("*/scene.toml"))
    check(len(scenes) >= MIN_EXAMPLES, f"{len(scenes)} example scenes, expected at least "
          f"{MIN_EXAMPLES}")
    with scratch() as tmp:
        failures = []
        for scene in scenes:
            try:
                check_example(exe, scene, Path(tmp) / scene.parent.name)
            except Exception as e:  # report every failing example, not just the first
                failures.append(str(e))
        check(not failures, "\n".join(failures))


if __name__ == "__main__":
    main(test)
