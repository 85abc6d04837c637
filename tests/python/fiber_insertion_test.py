#!/usr/bin/python3
"""Random insertion of 200 fibers into a box (issue 3): the files of two runs with the same
seed are the same byte for byte, another seed gives other positions, no two spheres that are
not bonded overlap (minimum distance >= r_i + r_j, from the VTU files read back with meshio),
every sphere keeps off the floor plane and the mesh wall, and walls.vtu holds the plane's patch
and the mesh wall's triangles; --dry-run reports fibers, spheres, bonds and the bounding box."""

import re
from pathlib import Path

import meshio
import numpy as np

from fiberdem_test import check, main, run, scratch

N_FIBERS, N_SPHERES, S0, R = 200, 10, 1.0e-3, 0.5e-3
SCENE = """
[simulation]
duration = 1e-3
gravity = [0.0, 0.0, 0.0]

[materials.straw]
density = 1000.0
fiberStiffnessYM = 1.0e7
fiberPoissonsRatio = 0.3

[[fibers]]
file = "fiber.txt"
material = "straw"
radius = {r}
spacing = {s0}
copies = {{ random = {n}, box = [[0.0, 0.0, 0.0], [0.05, 0.05, 0.05]], seed = {seed} }}

[[walls]]
type = "plane"
point = [0.0, 0.0, 0.01]
normal = [0.0, 0.0, 1.0]
material = "straw"

[[walls]]
type = "mesh"
file = "ramp.stl"
material = "straw"
translate = [0.0, 0.0, 0.03]
"""
# A square ramp across the box at z = 0.03 + 0.01 x (two triangles, m).
RAMP = """solid ramp
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0.05 0 0.0005
vertex 0.05 0.05 0.0005
endloop
endfacet
facet normal 0 0 1
outer loop
vertex 0 0 0
vertex 0.05 0.05 0.0005
vertex 0 0.05 0
endloop
endfacet
endsolid ramp
"""


def run_scene(exe, folder, seed, out):
    (folder / "scene.toml").write_text(SCENE.format(r=R, s0=S0, n=N_FIBERS, seed=seed))
    code, _, err = run(exe, "run", folder / "scene.toml", "--out", out, "--steps", 1, "-q")
    check(code == 0, f"run failed ({code}): {err}")


def test(exe, source):
    with scratch() as tmp:
        tmp = Path(tmp)
        (tmp / "fiber.txt").write_text("".join(f"{k * S0} 0 0\n" for k in range(N_SPHERES)))
        (tmp / "ramp.stl").write_text(RAMP)

        (tmp / "scene.toml").write_text(SCENE.format(r=R, s0=S0, n=N_FIBERS, seed=7))
        code, out, err = run(exe, "run", tmp / "scene.toml", "--dry-run")
        check(code == 0, f"--dry-run failed ({code}): {err}")
        model = re.search(r"model\s+(\d+) fibers, (\d+) spheres, (\d+) bonds, (\d+) walls", out)
        check(model is not None, f"no model line in:\n{out}")
        check([int(g) for g in model.groups()] ==
              [N_FIBERS, N_FIBERS * N_SPHERES, N_FIBERS * (N_SPHERES - 1), 2],
              f"model line: {model.group(0)}")
        check("fibers[0] (fiber.txt): 200 fibers, 2000 spheres, 1800 bonds" in out,
              f"no per-source counts in:\n{out}")
        check("mesh wall 0: 2 triangles, 4 vertices" in out, f"no mesh wall line in:\n{out}")
        bounds = re.search(r"bounds\s+\[(.*)\] \.\. \[(.*)\] m", out)
        lo = np.array(bounds.group(1).split(), float)
        hi = np.array(bounds.group(2).split(), float)
        check(np.all(lo >= 0.0) and np.all(hi <= 0.05), f"bounds {lo} .. {hi} leave the box")

        run_scene(exe, tmp, 7, tmp / "a")
        run_scene(exe, tmp, 7, tmp / "b")
        run_scene(exe, tmp, 8, tmp / "c")
        for name in ["particles_000000.vtu", "bonds_000000.vtu", "particles_000001.vtu",
                     "walls.vtu"]:
            check((tmp / "a" / name).read_bytes() == (tmp / "b" / name).read_bytes(),
                  f"{name} differs between two runs with the same seed")
        a = meshio.read(tmp / "a" / "particles_000000.vtu")
        c = meshio.read(tmp / "c" / "particles_000000.vtu")
        check(np.abs(a.points - c.points).max() > 1e-3, "seeds 7 and 8 give the same positions")

        x, r = a.points, a.point_data["radius"].ravel()
        check(len(x) == N_FIBERS * N_SPHERES, f"{len(x)} spheres")
        bonds = meshio.read(tmp / "a" / "bonds_000000.vtu").cells_dict["line"]
        bonded = {(min(i, j), max(i, j)) for i, j in bonds}
        check(len(bonded) == N_FIBERS * (N_SPHERES - 1), f"{len(bonded)} bonds")
        # Minimum of |x_i - x_j| - (r_i + r_j) over the pairs that are not bonded.
        gap = np.inf
        for i in range(len(x)):
            d = np.linalg.norm(x[i + 1:] - x[i], axis=1) - (r[i + 1:] + r[i])
            for j in np.flatnonzero(d < 0.0) + i + 1:
                check((i, j) in bonded, f"spheres {i} and {j} overlap by {-d[j - i - 1]} m")
            others = [d[k] for k in range(len(d)) if (i, i + 1 + k) not in bonded]
            if others:
                gap = min(gap, min(others))
        check(gap >= 0.0, f"minimum non-bonded gap {gap} m")
        print(f"minimum non-bonded distance - (r_i + r_j) = {gap:.3e} m")
        # Off the floor z = 0.01 and the ramp z = 0.03 + 0.01 x by at least r.
        ramp = 0.03 + 0.01 * x[:, 0]
        check(np.all((x[:, 2] - 0.01 >= R) & (np.abs(x[:, 2] - ramp) / np.sqrt(1.0001) >= R)),
              "a sphere touches the floor or the ramp")

        walls = meshio.read(tmp / "a" / "walls.vtu")
        wall_id = walls.cell_data["wall_id"][0].ravel()
        check(list(wall_id) == [0, 0, 1, 1], f"wall_id {list(wall_id)}")
        ramp_points = walls.points[walls.cells_dict["triangle"][2:]].reshape(-1, 3)
        check(np.allclose(ramp_points[:, 2], 0.03 + 0.01 * ramp_points[:, 0], atol=1e-15),
              "the mesh wall in walls.vtu is not the translated ramp")


if __name__ == "__main__":
    main(test)
