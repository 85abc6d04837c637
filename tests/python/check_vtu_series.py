#!/usr/bin/python3
"""Check the VTU/PVD output of a fiberdem run directory (DESIGN.md §6), read with meshio.

    check_vtu_series.py RUN_DIR --spheres N --bonds-first B0 --bonds-last B1

Checks that
  * particles.pvd and bonds.pvd are VTKFile type="Collection" files whose DataSet times are finite
    and strictly increasing, list the same times, and name files that exist; the particles_*.vtu
    and bonds_*.vtu files on disk are exactly the ones listed (walls.pvd likewise, if present);
  * every particles file has N points, N vertex cells (cell k on point k) and the point arrays
    id (= 0..N-1), fiber_id, radius (> 0), mass (> 0), fixed (0 or 1) with one component,
    velocity, angular_velocity, force, torque with 3, orientation with 4 (unit quaternion), all
    finite;
  * every bonds file has the same N points as the particles file of its step, only line cells
    between distinct spheres, and one value per line of bond_id (distinct, >= 0), normal_force,
    shear_force (>= 0), bending_moment (>= 0), twist_moment, strain, energy, all finite (a file
    without bonds: one polygon of no points, bond_id -1, NaN values); the first file has B0
    lines, the last B1, and no bond reappears once gone;
  * walls files have only triangle cells and a wall_id per triangle.
Exits 0 if all holds, else 1 after printing every mismatch found.
"""

import argparse
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

PARTICLE_ARRAYS = {  # name: number of components
    "id": 1,
    "fiber_id": 1,
    "radius": 1,
    "mass": 1,
    "fixed": 1,
    "velocity": 3,
    "angular_velocity": 3,
    "force": 3,
    "torque": 3,
    "orientation": 4,
}
BOND_ARRAYS = ["bond_id", "normal_force", "shear_force", "bending_moment", "twist_moment",
               "strain", "energy"]

# Largest ||q| - 1| accepted for a stored orientation (world_from_body is kept unit): round-off
# from quaternion updates stays orders of magnitude below this; more means a lost normalisation.
QUATERNION_NORM_TOLERANCE = 1e-6

MAX_MESSAGES = 30  # mismatches printed; the count of the rest follows


class Checker:
    def __init__(self):
        self.errors = []

    def fail(self, message):
        self.errors.append(message)

    def require(self, condition, message):
        if not condition:
            self.fail(message)
        return condition


def read_pvd(check, path):
    """The (time, file name) entries of a .pvd, checked; [] if unreadable."""
    if not check.require(path.is_file(), f"{path}: missing"):
        return []
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        check.fail(f"{path}: not well-formed XML: {e}")
        return []
    if not check.require(root.tag == "VTKFile" and root.get("type") == "Collection",
                         f"{path}: root is <{root.tag} type={root.get('type')!r}>, "
                         "expected <VTKFile type='Collection'>"):
        return []
    collection = root.find("Collection")
    if not check.require(collection is not None, f"{path}: no <Collection> element"):
        return []
    entries = []
    for k, data_set in enumerate(collection.findall("DataSet")):
        timestep, file = data_set.get("timestep"), data_set.get("file")
        if not check.require(timestep is not None and file is not None,
                             f"{path}: DataSet {k} lacks timestep or file"):
            continue
        try:
            time = float(timestep)
        except ValueError:
            check.fail(f"{path}: DataSet {k} timestep={timestep!r} is not a number")
            continue
        check.require(math.isfinite(time), f"{path}: DataSet {k} timestep={timestep} not finite")
        check.require((path.parent / file).is_file(),
                      f"{path}: DataSet {k} file={file!r} does not exist")
        entries.append((time, file))
    check.require(len(entries) > 0, f"{path}: lists no data set")
    for k in range(1, len(entries)):
        check.require(entries[k][0] > entries[k - 1][0],
                      f"{path}: time of DataSet {k} ({entries[k][0]!r}) is not greater than "
                      f"the previous one ({entries[k - 1][0]!r})")
    return entries


def check_listing(check, run_dir, pvd_name, pattern, entries):
    """The files matching `pattern` in run_dir are exactly those the .pvd lists."""
    on_disk = sorted(p.name for p in run_dir.glob(pattern))
    listed = sorted(file for _, file in entries)
    check.require(on_disk == listed,
                  f"{run_dir / pvd_name}: lists {listed}, but {pattern} on disk is {on_disk}")


def read_vtu(check, path):
    # meshio.vtu.read raises on a bad file (meshio.read would print and sys.exit instead).
    try:
        return meshio.vtu.read(path)
    except Exception as e:  # ReadError, but also zlib, numpy and XML errors on corrupt data
        reason = str(e) or "corrupt or truncated"
        check.fail(f"{path}: meshio cannot read it: {type(e).__name__}: {reason}")
        return None


def one_value_per_item(check, path, name, array, n, components):
    """`array` has shape (n,) for one component or (n, components); returns it as 2-d or None."""
    array = np.asarray(array)
    shape = array.shape
    if components == 1 and array.ndim == 1:
        array = array.reshape(-1, 1)
    expected = (n, components) if components > 1 else (n,)
    if not check.require(array.shape == (n, components),
                         f"{path}: array {name} has shape {shape}, expected {expected}"):
        return None
    if array.dtype.kind == "f":
        check.require(np.all(np.isfinite(array)), f"{path}: array {name} has non-finite values")
    return array


def check_particles(check, path, n):
    """Checks one particles file; returns its points, or None."""
    mesh = read_vtu(check, path)
    if mesh is None:
        return None
    if not check.require(mesh.points.shape == (n, 3),
                         f"{path}: {mesh.points.shape[0]} points, expected --spheres {n}"):
        return None
    types = [block.type for block in mesh.cells]
    if check.require(types == ["vertex"], f"{path}: cell blocks {types}, expected ['vertex']"):
        vertices = mesh.cells[0].data
        check.require(vertices.shape == (n, 1) and np.array_equal(vertices[:, 0], np.arange(n)),
                      f"{path}: vertex cells have shape {vertices.shape}, expected one per point "
                      f"in order ({n}, 1)")
    data = mesh.point_data or {}
    for name, components in PARTICLE_ARRAYS.items():
        if not check.require(name in data, f"{path}: point array {name} missing"):
            continue
        array = one_value_per_item(check, path, name, data[name], n, components)
        if array is None:
            continue
        if name == "id":
            check.require(np.array_equal(array[:, 0], np.arange(n)),
                          f"{path}: id is not 0..{n - 1}")
        elif name in ("radius", "mass"):
            check.require(np.all(array > 0), f"{path}: {name} has values <= 0")
        elif name == "fixed":
            check.require(np.all((array == 0) | (array == 1)), f"{path}: fixed not 0 or 1")
        elif name == "orientation":
            deviation = np.max(np.abs(np.linalg.norm(array, axis=1) - 1.0), initial=0.0)
            check.require(deviation <= QUATERNION_NORM_TOLERANCE,
                          f"{path}: orientation is not unit (max ||q| - 1| = {deviation:.3g})")
        if name in ("id", "fiber_id", "fixed"):
            check.require(array.dtype.kind in "iu", f"{path}: {name} has dtype {array.dtype}, "
                          "expected an integer type")
    return mesh.points


def check_bonds(check, path, n, particle_points):
    """Checks one bonds file; returns the set of its bond ids, or None."""
    mesh = read_vtu(check, path)
    if mesh is None:
        return None
    if not check.require(mesh.points.shape == (n, 3),
                         f"{path}: {mesh.points.shape[0]} points, expected --spheres {n}"):
        return None
    if particle_points is not None:
        check.require(np.array_equal(mesh.points, particle_points),
                      f"{path}: points differ from the sphere centres of the particles file")
    types = [block.type for block in mesh.cells]
    if types == ["polygon"]:
        # No intact bond: one polygon of no points, bond_id -1, NaN values (meshio 5.0 reads no
        # file without cells).
        check.require(mesh.cells[0].data.shape == (1, 0),
                      f"{path}: polygon cells of shape {mesh.cells[0].data.shape}, expected the "
                      "one polygon of no points of a file without bonds")
        for name in BOND_ARRAYS:
            if not check.require(name in mesh.cell_data, f"{path}: cell array {name} missing"):
                continue
            values = np.concatenate(mesh.cell_data[name]).ravel()
            expected = "-1" if name == "bond_id" else "NaN"
            check.require(values.shape == (1,) and (values[0] == -1 if name == "bond_id"
                                                    else np.isnan(values[0])),
                          f"{path}: {name} of the no-bond placeholder is {values}, expected "
                          f"{expected}")
        return set()
    if not check.require(all(t == "line" for t in types),
                         f"{path}: cell blocks {types}, expected only 'line'"):
        return None
    lines = (np.concatenate([block.data for block in mesh.cells]) if mesh.cells
             else np.zeros((0, 2), dtype=int))
    n_bonds = len(lines)
    check.require(n_bonds > 0, f"{path}: no cells (meshio 5.0 cannot read such a file)")
    check.require(np.all((lines >= 0) & (lines < n)), f"{path}: line ends outside 0..{n - 1}")
    check.require(np.all(lines[:, 0] != lines[:, 1]), f"{path}: a line joins a sphere to itself")

    ids = None
    for name in BOND_ARRAYS:
        if not check.require(name in mesh.cell_data, f"{path}: cell array {name} missing"):
            continue
        array = one_value_per_item(check, path, name, np.concatenate(mesh.cell_data[name]),
                                   n_bonds, 1)
        if array is None:
            continue
        if name == "bond_id":
            ids = array[:, 0]
            check.require(array.dtype.kind in "iu" and np.all(ids >= 0)
                          and len(set(ids.tolist())) == n_bonds,
                          f"{path}: bond_id is not distinct non-negative integers")
        elif name in ("shear_force", "bending_moment"):
            check.require(np.all(array >= 0), f"{path}: {name} (a magnitude) has negative values")
    return set(ids.tolist()) if ids is not None else None


def check_walls(check, run_dir):
    entries = read_pvd(check, run_dir / "walls.pvd")
    for _, file in entries:
        path = run_dir / file
        mesh = read_vtu(check, path) if path.is_file() else None
        if mesh is None:
            continue
        types = [block.type for block in mesh.cells]
        if not check.require(types and all(t == "triangle" for t in types),
                             f"{path}: cell blocks {types}, expected only 'triangle'"):
            continue
        n_triangles = sum(len(block.data) for block in mesh.cells)
        if check.require("wall_id" in mesh.cell_data, f"{path}: cell array wall_id missing"):
            one_value_per_item(check, path, "wall_id", np.concatenate(mesh.cell_data["wall_id"]),
                               n_triangles, 1)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("run_dir", type=Path, help="directory holding particles.pvd, bonds.pvd")
    parser.add_argument("--spheres", type=int, required=True, help="number of spheres N")
    parser.add_argument("--bonds-first", type=int, required=True,
                        help="intact bonds in the first bonds file")
    parser.add_argument("--bonds-last", type=int, required=True,
                        help="intact bonds in the last bonds file")
    args = parser.parse_args()
    run_dir, n = args.run_dir, args.spheres

    check = Checker()
    if not run_dir.is_dir():
        print(f"check_vtu_series: {run_dir} is not a directory", file=sys.stderr)
        return 1

    # The collections: times, listed files, nothing unlisted on disk.
    particles = read_pvd(check, run_dir / "particles.pvd")
    bonds = read_pvd(check, run_dir / "bonds.pvd")
    check_listing(check, run_dir, "particles.pvd", "particles_*.vtu", particles)
    check_listing(check, run_dir, "bonds.pvd", "bonds_*.vtu", bonds)
    check.require([t for t, _ in particles] == [t for t, _ in bonds],
                  f"{run_dir}: particles.pvd and bonds.pvd list different times")

    # Each step's files; bonds read against the particles of the same step.
    bond_counts = []
    previous_ids = None
    for k, (time, file) in enumerate(particles):
        path = run_dir / file
        points = check_particles(check, path, n) if path.is_file() else None
        if k >= len(bonds):
            continue
        bonds_path = run_dir / bonds[k][1]
        ids = check_bonds(check, bonds_path, n, points) if bonds_path.is_file() else None
        if ids is None:
            bond_counts.append(None)
            continue
        bond_counts.append(len(ids))
        if previous_ids is not None:
            check.require(ids <= previous_ids,
                          f"{bonds_path}: bonds {sorted(ids - previous_ids)} reappear after being "
                          "absent from the previous step")
        previous_ids = ids

    if bond_counts and bond_counts[0] is not None:
        check.require(bond_counts[0] == args.bonds_first,
                      f"{run_dir / bonds[0][1]}: {bond_counts[0]} bonds, expected --bonds-first "
                      f"{args.bonds_first}")
    if bond_counts and bond_counts[-1] is not None:
        check.require(bond_counts[-1] == args.bonds_last,
                      f"{run_dir / bonds[-1][1]}: {bond_counts[-1]} bonds, expected --bonds-last "
                      f"{args.bonds_last}")

    if (run_dir / "walls.pvd").exists():
        check_walls(check, run_dir)
        check_listing(check, run_dir, "walls.pvd", "walls*.vtu",
                      read_pvd(Checker(), run_dir / "walls.pvd"))

    if check.errors:
        for message in check.errors[:MAX_MESSAGES]:
            print(f"check_vtu_series: {message}", file=sys.stderr)
        if len(check.errors) > MAX_MESSAGES:
            print(f"check_vtu_series: ... and {len(check.errors) - MAX_MESSAGES} more",
                  file=sys.stderr)
        print(f"check_vtu_series: FAILED, {len(check.errors)} mismatch(es) in {run_dir}",
              file=sys.stderr)
        return 1
    print(f"check_vtu_series: OK, {len(particles)} steps, {n} spheres, bonds "
          f"{bond_counts[0]} -> {bond_counts[-1]} in {run_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
