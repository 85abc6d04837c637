#!/usr/bin/python3
"""Every kind of output file read back with meshio, and the PVD collections parsed (DESIGN.md
§6), on two gallery scenes: examples/fiber_break (bonds break: the series ends with fewer
lines) and examples/incline_friction (a plane wall: walls.vtu, walls.pvd).

For each: check_vtu_series.py (counts, array names, components, finite values, PVD times
increasing and listing exactly the files on disk) with the counts the scene implies; the exact
set of point and cell arrays; the PVD times against energy.csv, output_interval and dt; and for
fiber_break the one bond that breaks, the centre bond of the faster fiber (examples/fiber_break/
README.md); for the wall, its patch: two triangles of wall 0 whose corners lie on the plane."""

import json
import math
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

from fiberdem_test import check, main, read_csv, run, scratch

PARTICLE_ARRAYS = {"id": 1, "fiber_id": 1, "radius": 1, "mass": 1, "fixed": 1, "velocity": 3,
                   "angular_velocity": 3, "force": 3, "torque": 3, "orientation": 4}
BOND_ARRAYS = {"bond_id", "normal_force", "shear_force", "bending_moment", "twist_moment",
               "strain", "energy"}
# Plane through the origin, normal (sin 25, 0, cos 25): examples/incline_friction/scene.toml.
SLOPE_NORMAL = np.array([math.sin(math.radians(25.0)), 0.0, math.cos(math.radians(25.0))])
ON_PLANE_TOLERANCE = 1e-12  # m: patch corners are computed in double precision from the plane


def pvd(path):
    return [(float(d.get("timestep")), d.get("file")) for d in ET.parse(path).getroot()
            .iter("DataSet")]


def check_series(out, spheres, bonds_first, bonds_last):
    checker = Path(__file__).with_name("check_vtu_series.py")
    p = subprocess.run([sys.executable, str(checker), str(out), "--spheres", str(spheres),
                        "--bonds-first", str(bonds_first), "--bonds-last", str(bonds_last)],
                       capture_output=True, text=True)
    check(p.returncode == 0, f"check_vtu_series: {p.stdout}{p.stderr}")
    print(p.stdout.strip())


def check_arrays(out):
    """The exact array names and shapes of the last particles and bonds files."""
    times = pvd(out / "particles.pvd")
    particles = meshio.read(out / times[-1][1])
    n = len(particles.points)
    names = set(particles.point_data)
    check(names == set(PARTICLE_ARRAYS), f"particle arrays {sorted(names)}")
    for name, components in PARTICLE_ARRAYS.items():
        shape = particles.point_data[name].shape
        check(shape in ((n, components),) + (((n,),) if components == 1 else ()),
              f"particle array {name} has shape {shape}, expected {n} x {components}")
    bonds = meshio.read(out / pvd(out / "bonds.pvd")[-1][1])
    names = set(bonds.cell_data)
    check(names == BOND_ARRAYS, f"bond arrays {sorted(names)}")
    lines = sum(len(c.data) for c in bonds.cells)
    for name in BOND_ARRAYS:
        values = np.concatenate(bonds.cell_data[name])
        check(values.shape == (lines,), f"bond array {name} has shape {values.shape}")
    return particles, bonds


def output_steps(steps, dt, interval):
    """The steps fiberdem writes (app/run.cpp): 0, every round(interval / dt) steps, and the
    last step; only the first and the last when output_interval is 0."""
    every = max(1, round(interval / dt)) if interval > 0 else steps + 1
    written = list(range(0, steps + 1, every))
    return written if written[-1] == steps else written + [steps]


def check_times(out, info):
    """PVD times = energy.csv times = the output steps x dt."""
    dt, interval = info["dt_s"], info["scene"]["simulation"]["output_interval_s"]
    expected = [s * dt for s in output_steps(info["steps"], dt, interval)]
    rows = read_csv(out / "energy.csv")
    check(len(rows) == len(expected), f"energy.csv has {len(rows)} rows, expected {len(expected)}")
    for name in ("particles.pvd", "bonds.pvd"):
        times = [t for t, _ in pvd(out / name)]
        check(len(times) == len(expected), f"{name}: {len(times)} entries, expected "
              f"{len(expected)} (output_interval {interval} s, dt {dt} s, {info['steps']} steps)")
        check(all(abs(t - r["time"]) <= 1e-12 * max(t, 1e-30) for t, r in zip(times, rows)),
              f"{name} times differ from energy.csv")
        check(all(abs(t - e) <= 1e-9 * max(e, 1e-30) for t, e in zip(times, expected)),
              f"{name} times are not the output steps x dt")
    return times


def test(exe, source):
    with scratch() as tmp:
        tmp = Path(tmp)

        # fiber_break: 2 fibers x 60 spheres, 118 bonds; exactly one breaks.
        out = tmp / "fiber_break"
        code, _, err = run(exe, "run", source / "examples/fiber_break/scene.toml", "--out", out,
                           "-q")
        check(code == 0, f"fiber_break failed ({code}): {err}")
        info = json.loads((out / "run.json").read_text())
        check((info["spheres"], info["bonds"]) == (120, 118), "fiber_break counts")
        check_series(out, 120, 118, 117)
        check_arrays(out)
        times = check_times(out, info)
        first = meshio.read(out / pvd(out / "bonds.pvd")[0][1])
        last = meshio.read(out / pvd(out / "bonds.pvd")[-1][1])
        ids_first = set(np.concatenate(first.cell_data["bond_id"]).tolist())
        ids_last = set(np.concatenate(last.cell_data["bond_id"]).tolist())
        check(ids_first == set(range(118)), "fiber_break: the first bonds file lacks bonds")
        # Fiber 1's bonds are 59..117; its centre bond joins spheres 89 and 90.
        check(ids_first - ids_last == {59 + 29}, f"broken bonds {sorted(ids_first - ids_last)}, "
              "expected only the centre bond of fiber 1 (88)")
        print(f"fiber_break: {len(times)} outputs, bond 88 broke, times = energy.csv times")

        # incline_friction: 2 fibers x 20 spheres, one plane wall.
        out = tmp / "incline"
        code, _, err = run(exe, "run", source / "examples/incline_friction/scene.toml", "--out",
                           out, "--steps", 2000, "-q")
        check(code == 0, f"incline_friction failed ({code}): {err}")
        info = json.loads((out / "run.json").read_text())
        check_series(out, 40, 38, 38)
        particles, _ = check_arrays(out)
        check_times(out, info)
        walls = pvd(out / "walls.pvd")
        check(walls == [(0.0, "walls.vtu")], f"walls.pvd lists {walls}")
        wall = meshio.read(out / "walls.vtu")
        check([c.type for c in wall.cells] == ["triangle"] and len(wall.cells[0].data) == 2,
              f"walls.vtu cells {[(c.type, len(c.data)) for c in wall.cells]}: one plane is a "
              "patch of two triangles")
        check(wall.points.shape == (4, 3), f"walls.vtu has {len(wall.points)} points, expected 4")
        check(np.array_equal(np.concatenate(wall.cell_data["wall_id"]), [0, 0]), "wall_id")
        distance = np.abs(wall.points @ SLOPE_NORMAL).max()
        check(distance <= ON_PLANE_TOLERANCE, f"patch corners {distance} m off the plane")
        # The spheres rest on it: centres one radius above, to the Hertz overlap (< 1 um).
        heights = particles.points @ SLOPE_NORMAL
        check(np.all(np.abs(heights - 1e-3) < 1e-6), "spheres not resting on the slope: "
              f"heights {heights.min()} .. {heights.max()} m")
        print(f"incline_friction: walls.vtu 4 points, 2 triangles, on the plane to {distance:.1e}"
              f" m; sphere heights {heights.min():.7f} .. {heights.max():.7f} m")


if __name__ == "__main__":
    main(test)
