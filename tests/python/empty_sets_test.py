#!/usr/bin/python3
"""Output files of empty sets read everywhere (issue 19): the bonds files of a pair whose only
bond breaks. meshio 5.0 cannot read a VTU file with NumberOfCells="0", so a file without cells
holds one polygon of no points with bond_id -1 and NaN values (docs/output.md). Every
bonds file must read in meshio and in VTK's own XML reader, with the spheres as its points and
the bond line (one, then none) as its cells; ParaView's render.py must draw the run's last
output, whose bond is broken. (A scene cannot have no bonds at all: a fiber has two spheres or
more, and maxDistanceBond > spacing.)"""

import math
import shutil
import subprocess
from pathlib import Path

import meshio
import numpy as np
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

from fiberdem_test import check, main, run, scratch, x_server_lost
from png_image import read_png

R, S0, S_MAX, V = 0.5e-3, 1.0e-3, 1.1e-3, 5.0
DT = 1.0e-7
BOND_ARRAYS = ("bond_id", "normal_force", "shear_force", "bending_moment", "twist_moment",
               "strain", "energy")
SCENE = f"""
[simulation]
duration = 2.0e-5
dt = {DT}
output_interval = 2.0e-6
gravity = [0.0, 0.0, 0.0]

[materials.m]
density = 1000.0
fiberStiffnessYM = 1.0e7
fiberPoissonsRatio = 0.3

[[fibers]]
file = "fibers.csv"
material = "m"
radius = {R}
spacing = {S0}
maxDistanceBond = {S_MAX}
"""
# Two bonded spheres flying apart at 2 V: the bond breaks after about 10 us.
PAIR = f"fiber,x,y,z,vx,vy,vz\n0,0,0,0,{-V},0,0\n0,{S0},0,0,{V},0,0\n"
X_RETRIES = 3


def read_vtk(path):
    """(points, cell types, cell arrays) through VTK's XML reader; fails on any VTK error."""
    errors = []
    reader = vtkXMLUnstructuredGridReader()
    reader.AddObserver(vtkCommand.ErrorEvent, lambda *a: errors.append(a))
    reader.SetFileName(str(path))
    reader.Update()
    check(not errors and reader.GetErrorCode() == 0, f"{path.name}: VTK cannot read it")
    grid = reader.GetOutput()
    points = np.array([grid.GetPoint(k) for k in range(grid.GetNumberOfPoints())])
    types = [grid.GetCellType(k) for k in range(grid.GetNumberOfCells())]
    data = grid.GetCellData()
    arrays = {}
    for name in BOND_ARRAYS:
        a = data.GetArray(name)
        check(a is not None, f"{path.name}: VTK finds no cell array {name}")
        arrays[name] = [a.GetValue(k) for k in range(a.GetNumberOfTuples())]
    return points, types, arrays


def check_bonds_files(out, n_spheres):
    """Reads every bonds file in meshio and VTK; returns the number of lines in each."""
    lines = []
    for f in sorted(out.glob("bonds_*.vtu")):
        particles = meshio.read(out / f.name.replace("bonds_", "particles_"))
        try:
            m = meshio.read(f)
        except Exception as e:  # the defect: meshio 5.0 raised on NumberOfCells="0"
            check(False, f"meshio cannot read {f.name}: {type(e).__name__}: {e}")
        check(m.points.shape == (n_spheres, 3) and np.array_equal(m.points, particles.points),
              f"{f.name}: points are not the {n_spheres} sphere centres")
        blocks = {c.type: len(c.data) for c in m.cells}
        points, types, arrays = read_vtk(f)
        check(np.array_equal(points, particles.points), f"{f.name}: VTK reads other points")
        n_lines = blocks.get("line", 0)
        lines.append(n_lines)
        if n_lines:
            check(blocks == {"line": n_lines} and types == [3] * n_lines,
                  f"{f.name}: cells {blocks} (VTK types {types}), expected lines only")
            check(arrays["bond_id"] == list(range(n_lines)), f"{f.name}: bond_id "
                  f"{arrays['bond_id']}")
        else:
            check(blocks == {"polygon": 1} and types == [7],
                  f"{f.name}: no intact bond, cells {blocks} (VTK types {types}): expected one "
                  "polygon of no points")
            check(arrays["bond_id"] == [-1], f"{f.name}: bond_id {arrays['bond_id']}, not -1")
            for name in BOND_ARRAYS[1:]:
                check(len(arrays[name]) == 1 and math.isnan(arrays[name][0]),
                      f"{f.name}: {name} = {arrays[name]}, expected NaN")
                check(np.isnan(m.cell_data[name][0]).all(), f"{f.name}: meshio {name}")
    return lines


def render(source, out, png):
    """render.py on the run's last output; returns the PNG as an array."""
    for _ in range(X_RETRIES):
        p = subprocess.run(["xvfb-run", "-a", "pvbatch", str(source / "paraview/render.py"),
                            str(out), "--out", str(png), "--size", "400", "300"],
                           capture_output=True, text=True, timeout=600)
        if p.returncode == 0 or not x_server_lost(p.stderr):
            break
    check(p.returncode == 0 and png.is_file(),
          f"render.py failed on {out} ({p.returncode}):\n{p.stdout}{p.stderr[-3000:]}")
    print(p.stdout.strip())
    return read_png(png)[:, :, :3]


def test(exe, source):
    check(shutil.which("xvfb-run") and shutil.which("pvbatch"),
          "xvfb-run or pvbatch not found: scripts/install-deps.sh installs them")
    with scratch() as tmp:
        tmp = Path(tmp)
        (tmp / "scene.toml").write_text(SCENE)
        (tmp / "fibers.csv").write_text(PAIR)
        out = tmp / "pair"
        code, _, err = run(exe, "run", tmp / "scene.toml", "--out", out, "-q")
        check(code == 0, f"run failed ({code}): {err}")
        lines = check_bonds_files(out, 2)
        print(f"{len(lines)} bonds files, lines per file {lines}")
        check(lines[0] == 1 and lines[-1] == 0 and sorted(lines, reverse=True) == lines,
              f"the pair's bond must hold, then break: lines per file {lines}")
        image = render(source, out, tmp / "pair.png")
        h = image.shape[0]  # between the time label and the colour bar
        drawn = np.any(image[int(0.12 * h):int(0.78 * h)] != 255, axis=2).sum()
        check(drawn > 1000, f"render.py drew {drawn} pixels of spheres")
        print(f"render.py: {drawn} pixels of spheres drawn")


if __name__ == "__main__":
    main(test)
