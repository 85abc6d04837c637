"""The catalogue of hostile inputs and faults (issue 19): one table of cases, each with how it
is set up, the exit status and a fragment of the message it must give, and a check that nothing
of the user's was lost: every file that existed before the run (a thesis.tex, an earlier
complete run, the scene) is still there, byte-identical, unless the case replaces it by design
(--overwrite of an earlier run). At the end the table is printed: case, exit status, what was kept.

Adding a case is one Case(...) entry in CASES. A case's `setup(w)` prepares its folder w (a Work)
and returns the arguments after `fiberdem`; `runner`, when given, runs them itself (concurrent
runs, kill -9, a folder removed during the run); `check(w, out, err)` asserts more.
"""

import hashlib
import math
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Optional

import resume_test
from fiberdem_test import Failure, check, read_csv

EXE = Path(sys.argv[1]).resolve()
SOURCE = Path(sys.argv[2]).resolve()

LINE = "0 0 0\n0.01 0 0\n"  # a 1 cm straight fiber: 11 spheres at 1 mm


def toml_value(v):
    if isinstance(v, str):
        return v if v.startswith(("[", "{", '"')) else f'"{v}"'
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def scene_text(sim=None, material=None, fiber=None, walls=(), extra=""):
    """A small cantilever (11 spheres, about 200 steps) with keys replaced or added."""
    s = {"duration": 2.0e-3, "output_interval": 5.0e-4, "gravity": "[0.0, 0.0, -9.81]"}
    m = {"density": 1000.0, "fiberStiffnessYM": 1.0e7, "fiberPoissonsRatio": 0.3}
    f = {"file": "line.txt", "material": "straw", "radius": 0.5e-3, "spacing": 1.0e-3,
         "fixed_first": 1}
    s.update(sim or {})
    m.update(material or {})
    f.update(fiber or {})
    text = "[simulation]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in s.items())
    text += "\n[materials.straw]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in m.items())
    text += "\n[[fibers]]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in f.items())
    for w in walls:
        text += "\n[[walls]]\n" + "".join(f"{k} = {toml_value(v)}\n" for k, v in w.items())
    return text + extra


class Work:
    """A case's folder: scene/ (scene.toml, line.txt), mine/thesis.tex, runs/earlier (a complete
    run of the base scene)."""

    def __init__(self, root: Path, template: Path):
        self.root = root
        shutil.copytree(template, root, symlinks=True)
        self.scene = root / "scene" / "scene.toml"
        self.mounts = []
        self.procs = []

    def write_scene(self, text, name="scene.toml"):
        (self.root / "scene" / name).write_text(text)
        return self.root / "scene" / name

    def run_args(self, out, *extra, scene=None):
        return ["run", scene or self.scene, "--out", out, "-q", *extra]

    def mount_tmpfs(self, name, size="200k", readonly=False):
        d = self.root / name
        d.mkdir()
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(d)],
                           capture_output=True, text=True)
        if r.returncode != 0:
            return None
        self.mounts.append(d)
        return d

    def remount_readonly(self, d):
        subprocess.run(["mount", "-o", "remount,ro", str(d)], check=True)

    def cleanup(self):
        for p in self.procs:
            if p.poll() is None:
                p.kill()
                p.wait()
        for d in reversed(self.mounts):
            subprocess.run(["umount", str(d)], capture_output=True)


def snapshot(root: Path):
    files = {}
    for p in sorted(root.rglob("*")):
        if p.is_file() and not p.is_symlink():
            files[str(p.relative_to(root))] = hashlib.sha256(p.read_bytes()).hexdigest()
    return files


def run(args, cwd=None, timeout=120):
    p = subprocess.run([str(EXE), *map(str, args)], capture_output=True, text=True, cwd=cwd,
                       timeout=timeout)
    return p.returncode, p.stdout, p.stderr


def start(w, args):
    p = subprocess.Popen([str(EXE), *map(str, args)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    w.procs.append(p)
    return p


def wait_for(path: Path, proc, seconds=60):
    t0 = time.time()
    while not path.exists():
        if proc.poll() is not None:
            raise Failure(f"the run ended (exit {proc.returncode}) before {path} appeared: "
                          f"{proc.stderr.read()}")
        if time.time() - t0 > seconds:
            raise Failure(f"{path} did not appear in {seconds} s")
        time.sleep(0.02)


def long_scene(w):
    """A run of some seconds that writes every step."""
    return w.write_scene(scene_text(sim={"duration": 2.0, "output_interval": 1e-9}), "long.toml")


def completed_run(path: Path):
    import json
    info = json.loads((path / "run.json").read_text())
    check(info["status"] == "completed", f"{path}/run.json: status {info['status']}")
    check((path / "particles.pvd").exists(), f"{path}: no particles.pvd")
    return info


@dataclass
class Case:
    name: str
    what: str                       # the input, as the table shows it
    setup: Callable                 # setup(w) -> the arguments after fiberdem
    code: int                       # the exit status
    fragment: str                   # in stderr (or stdout)
    replaced: tuple = ()            # folders the case replaces by design (relative to w.root)
    check: Optional[Callable] = None
    runner: Optional[Callable] = None  # runner(w, args) -> (code, out, err)
    cwd: Optional[str] = None       # relative to w.root
    seconds: Optional[float] = None  # must end within (refused fast)


# --- setups -----------------------------------------------------------------------------------

def fresh(w):
    return w.run_args(w.root / "runs/new")


def check_new_run(w, out, err):
    completed_run(w.root / "runs/new")


def check_replaced(w, out, err):
    info = completed_run(w.root / "runs/earlier")
    check(info["steps_planned"] == 3, "runs/earlier holds the new run (3 steps)")
    check(not (w.root / "runs/earlier.partial").exists(), "no .partial left")


def check_diverged_beside(w, out, err):
    import json
    d = json.loads((w.root / "runs/earlier.diverged/run.json").read_text())
    check(d["status"] == "diverged", "runs/earlier.diverged holds the diverged run")


def diverging(w):
    w.write_scene(scene_text(sim={"dt": 1e-4, "duration": 0.05}))  # 10x the critical step
    return w.run_args(w.root / "runs/earlier", "--overwrite")


def stale_partial(w):
    shutil.copytree(w.root / "runs/earlier", w.root / "runs/k.partial")
    (w.root / "runs/k.partial/particles_000003.vtu").unlink()
    return w.run_args(w.root / "runs/k")


def locked_by_live_run(w, args):
    long = start(w, w.run_args(w.root / "runs/c", scene=long_scene(w)))
    wait_for(w.root / "runs/c.partial/particles_000002.vtu", long)
    before = len(list((w.root / "runs/c.partial").iterdir()))
    code, out, err = run(args)
    after = len(list((w.root / "runs/c.partial").iterdir()))
    check(after >= before, f"the live run's files went from {before} to {after}")
    check(long.poll() is None, "the live run is still running")
    return code, out, err


def killed_then(overwrite):
    def runner(w, args):
        long = start(w, w.run_args(w.root / "runs/k", scene=long_scene(w)))
        wait_for(w.root / "runs/k.partial/particles_000002.vtu", long)
        long.send_signal(signal.SIGKILL)
        long.wait()
        code, out, err = run(args)
        if not overwrite:
            check((w.root / "runs/k.partial/particles_000002.vtu").exists(),
                  "the killed run's output is kept")
        else:
            completed_run(w.root / "runs/k")
        return code, out, err
    return runner


def vanished(w, args):
    p = start(w, args)
    wait_for(w.root / "runs/v.partial/particles_000003.vtu", p)
    for _ in range(50):
        shutil.rmtree(w.root / "runs/v.partial", ignore_errors=True)
        if not (w.root / "runs/v.partial").exists():
            break
    out, err = p.communicate(timeout=120)
    return p.returncode, out, err


def full_disk(w):
    disk = w.mount_tmpfs("disk", "200k")
    if disk is None:
        return None
    shutil.copytree(w.root / "runs/earlier", disk / "earlier")
    return w.run_args(disk / "new", scene=long_scene(w))


def check_full_disk(w, out, err):
    check("No space left on device" in err, "names the reason")
    check(".vtu" in err or ".pvd" in err or ".csv" in err or ".json" in err, "names the file")
    check(not (w.root / "disk/new").exists(), "no folder disk/new that looks complete")


def read_only(w):
    disk = w.mount_tmpfs("ro", "1m")
    if disk is None:
        return None
    shutil.copytree(w.root / "runs/earlier", disk / "earlier")
    w.remount_readonly(disk)
    return w.run_args(disk / "new")


def with_scene(text, *extra, out="runs/new"):
    def setup(w):
        scene = w.write_scene(text if isinstance(text, str) else text(w))
        return w.run_args(w.root / out, *extra, scene=scene)
    return setup


def check_outputs(n):
    def f(w, out, err):
        rows = read_csv(w.root / "runs/new/energy.csv")
        check(len(rows) == n, f"{len(rows)} outputs, expected {n}")
    return f


def check_warning_and_run(w, out, err):
    completed_run(w.root / "runs/new")


def energy_across_break(w):
    shutil.copy(SOURCE / "examples/fiber_break/fibers.csv", w.root / "scene/fibers.csv")
    text = (SOURCE / "examples/fiber_break/scene.toml").read_text()
    return w.run_args(w.root / "runs/new", scene=w.write_scene(text))


def check_energy_across_break(w, out, err):
    rows = read_csv(w.root / "runs/new/energy.csv")
    broke = [k for k in range(1, len(rows)) if rows[k]["intact_bonds"] < rows[k - 1]["intact_bonds"]]
    check(broke, "a bond breaks")
    released = rows[-1]["broken_bond_energy"]
    total0 = rows[0]["total"]
    drift = max(abs(r["total"] - total0) for r in rows) / total0
    # Without the booking the total drops by the released energy, 11 % of it here.
    check(released > 0.05 * total0, f"broken_bond_energy {released} J of a total {total0} J")
    check(drift < 2e-3, f"total drifts by {drift:.2e} of itself across the break")
    for r in rows:
        s = r["kinetic"] + r["elastic"] + r["gravity"] + r["dissipated"] + r["broken_bond_energy"]
        check(math.isclose(r["total"], s - r["wall_work"], rel_tol=1e-12, abs_tol=1e-15),
              "total is the sum of its columns")
    w.energy_note = f"total drift {drift:.1e}, released {released / total0:.3f} of total"


def plane_wall(z, normal="[0.0, 0.0, 1.0]"):
    return {"type": "plane", "point": f"[0.0, 0.0, {z!r}]", "normal": normal, "material": "straw"}


def mesh_wall_scene(w):
    # A square of two triangles at z = -0.2 mm under the fiber (radius 0.5 mm): 40 % overlap.
    (w.root / "scene/floor.stl").write_text(
        "solid floor\n"
        "facet normal 0 0 1\nouter loop\nvertex -1 -1 -2e-4\nvertex 1 -1 -2e-4\nvertex 1 1 -2e-4\n"
        "endloop\nendfacet\n"
        "facet normal 0 0 1\nouter loop\nvertex -1 -1 -2e-4\nvertex 1 1 -2e-4\nvertex -1 1 -2e-4\n"
        "endloop\nendfacet\nendsolid floor\n")
    return scene_text(walls=[{"type": "mesh", "file": "floor.stl", "material": "straw"}])


def too_long_message(w, out, err):
    check(len(err) < 400, f"a short message ({len(err)} characters)")


CASES = [
    # --- --out: never destroy the user's data (issue 19, defect 1) ---------------------------
    Case("out_new", "--out runs/new (new folder)", fresh, 0, "outputs in", check=check_new_run),
    Case("out_existing_run", "--out runs/earlier (an earlier run)",
         lambda w: w.run_args(w.root / "runs/earlier"), 2, "exists and is not empty"),
    Case("out_trailing_slash", "--out runs/earlier/ (tab completion)",
         lambda w: w.run_args(str(w.root / "runs/earlier") + "/"), 2, "exists and is not empty"),
    Case("out_trailing_slash_overwrite", "--out runs/earlier/ --overwrite",
         lambda w: w.run_args(str(w.root / "runs/earlier") + "/", "--overwrite", "--steps", 3),
         0, "replaced the earlier run", replaced=("runs/earlier",), check=check_replaced),
    Case("out_user_folder", "--out mine (holds thesis.tex)",
         lambda w: w.run_args(w.root / "mine"), 2, "exists and is not empty"),
    Case("out_user_folder_overwrite", "--out mine --overwrite",
         lambda w: w.run_args(w.root / "mine", "--overwrite"), 2, "thesis.tex"),
    Case("out_all_runs_overwrite", "--out runs --overwrite (folder of runs)",
         lambda w: w.run_args(w.root / "runs", "--overwrite"), 2, "does not hold a fiberdem run"),
    Case("out_run_with_user_file", "--out runs/earlier --overwrite, notes.txt inside",
         lambda w: ((w.root / "runs/earlier/notes.txt").write_text("mine\n"),
                    w.run_args(w.root / "runs/earlier", "--overwrite"))[1], 2, "notes.txt"),
    Case("out_dot", "--out . (in a run folder)",
         lambda w: w.run_args(".", "--overwrite"), 2, "current folder", cwd="runs/earlier"),
    Case("out_dotdot", "--out .. --overwrite",
         lambda w: w.run_args("..", "--overwrite"), 2, "current folder", cwd="runs/earlier"),
    Case("out_scene_folder", "--out <scene folder> --overwrite",
         lambda w: w.run_args(w.root / "scene", "--overwrite"), 2, "contains the scene file"),
    Case("out_file", "--out mine/thesis.tex (a file)",
         lambda w: w.run_args(w.root / "mine/thesis.tex", "--overwrite"), 2, "is a file"),
    Case("out_below_file", "--out mine/thesis.tex/run",
         lambda w: w.run_args(w.root / "mine/thesis.tex/run"), 2, "is a file"),
    Case("out_symlink_to_run", "--out link -> runs/earlier",
         lambda w: ((w.root / "link").symlink_to(w.root / "runs/earlier"),
                    w.run_args(w.root / "link"))[1], 2, "exists and is not empty"),
    Case("out_empty_folder", "--out runs/empty (an empty folder)",
         lambda w: ((w.root / "runs/empty").mkdir(), w.run_args(w.root / "runs/empty"))[1], 0,
         "outputs in"),
    Case("diverged_keeps_earlier", "dt = 10 x critical, --out runs/earlier --overwrite",
         diverging, 3, "runs/earlier.diverged", check=check_diverged_beside),
    Case("partial_of_killed_run", "runs/k.partial left by a killed run",
         stale_partial, 2, "stopped before it ended"),
    Case("partial_foreign_file", "runs/k.partial holding thesis.tex",
         lambda w: ((w.root / "runs/k.partial").mkdir(),
                    shutil.copy(w.root / "mine/thesis.tex", w.root / "runs/k.partial"),
                    w.run_args(w.root / "runs/k", "--overwrite"))[2], 2, "thesis.tex"),
    Case("partial_is_file", "runs/k.partial is a file",
         lambda w: ((w.root / "runs/k.partial").write_text("x"),
                    w.run_args(w.root / "runs/k"))[1], 2, "is in the way"),
    Case("second_run_same_out", "a second run into a folder a live run writes",
         lambda w: w.run_args(w.root / "runs/c", "--overwrite"), 2,
         "being written by another fiberdem run", runner=locked_by_live_run),
    Case("kill9_then_rerun", "kill -9 a run, rerun into its folder",
         lambda w: w.run_args(w.root / "runs/k"), 2, "stopped before it ended",
         runner=killed_then(False)),
    Case("kill9_then_overwrite", "kill -9 a run, rerun with --overwrite",
         lambda w: w.run_args(w.root / "runs/k", "--overwrite", "--steps", 3), 0, "outputs in",
         runner=killed_then(True)),
    # --- I/O errors (defect 2) ------------------------------------------------------------------
    Case("full_disk", "--out on a 200 kB tmpfs", full_disk, 4, "No space left on device",
         check=check_full_disk),
    Case("read_only_disk", "--out on a read-only file system", read_only, 4,
         "Read-only file system"),
    Case("folder_vanishes", "runs/v.partial removed during the run",
         lambda w: w.run_args(w.root / "runs/v", scene=long_scene(w)), 4, "cannot",
         runner=vanished),
    # --- sizes (defect 3) -----------------------------------------------------------------------
    Case("dt_1e-30", "dt = 1e-30", with_scene(scene_text(sim={"dt": 1e-30})), 2, "2^53"),
    Case("density_1e300", "density = 1e300", with_scene(scene_text(material={"density": 1e300})),
         2, "not representable"),
    Case("density_1e-300", "density = 1e-300",
         with_scene(scene_text(material={"density": 1e-300})), 2, "not representable"),
    Case("youngs_1e300", "fiberStiffnessYM = 1e300",
         with_scene(scene_text(material={"fiberStiffnessYM": 1e300})), 2, "simulation.d"),
    Case("duration_1e300", "duration = 1e300",
         with_scene(scene_text(sim={"duration": 1e300})), 2, "2^53"),
    Case("gravity_1e300", "gravity = 1e300", with_scene(
        scene_text(sim={"gravity": "[0.0, 0.0, -1e300]"})), 2, "not representable"),
    Case("velocity_1e300", "velocity = 1e300", with_scene(
        scene_text(fiber={"velocity": "[0.0, 0.0, 1e300]"})), 2, "not representable"),
    Case("viscous_damping_1e300", "viscous_damping = 1e300", with_scene(
        scene_text(sim={"viscous_damping": 1e300})), 2, "simulation.d"),
    Case("output_interval_1e100", "output_interval = 1e100 (first and last only)",
         with_scene(scene_text(sim={"output_interval": 1e100})), 0, "outputs in",
         check=check_outputs(2)),
    Case("spacing_1e-9", "spacing = 1e-9 on a 1 m curve", with_scene(
        lambda w: ((w.root / "scene/line.txt").write_text("0 0 0\n1 0 0\n"),
                   scene_text(fiber={"spacing": 1e-9, "radius": 0.5e-9, "fixed_first": 0}))[1]),
         2, "spheres and", seconds=20),
    Case("spacing_1e-9_dry_run", "spacing = 1e-9, --dry-run", with_scene(
        lambda w: ((w.root / "scene/line.txt").write_text("0 0 0\n1 0 0\n"),
                   scene_text(fiber={"spacing": 1e-9, "radius": 0.5e-9, "fixed_first": 0}))[1],
        "--dry-run"), 2, "available (MemAvailable", seconds=20),
    Case("gmsh_spacing_1e-9", "spacing = 1e-9 on a 1 m gmsh line (.geo)", with_scene(
        lambda w: ((w.root / "scene/line.geo").write_text(
            "Point(1) = {0, 0, 0};\nPoint(2) = {1, 0, 0};\nLine(1) = {1, 2};\n"),
            scene_text(fiber={"file": "line.geo", "spacing": 1e-9, "radius": 0.5e-9,
                              "fixed_first": 0}))[1]),
         2, "spheres and", seconds=20),
    Case("lattice_1000_cubed", "copies lattice 1000^3", with_scene(scene_text(fiber={
        "copies": "{ lattice = [1000, 1000, 1000], step = [0.02, 0.02, 0.02] }"})), 2,
        "1e+09 copies", seconds=20),
    Case("lattice_1000_cubed_dry_run", "copies lattice 1000^3, --dry-run", with_scene(
        scene_text(fiber={"copies": "{ lattice = [1000, 1000, 1000], step = [0.02, 0.02, 0.02] }"}),
        "--dry-run"), 2, "spheres and", seconds=20),
    Case("dry_run_estimate", "--dry-run prints the memory estimate",
         with_scene(scene_text(), "--dry-run"), 0, "memory    about"),
    Case("curve_dev_zero", "fibers.file = /dev/zero",
         with_scene(scene_text(fiber={"file": "/dev/zero"})), 2, "not a regular file",
         seconds=20),
    Case("mesh_dev_zero", "walls.file = /dev/zero", with_scene(scene_text(
        walls=[{"type": "mesh", "file": "/dev/zero", "material": "straw"}])), 2,
        "not a regular file", seconds=20),
    # --- walls through spheres at the start (defect 4) ------------------------------------------
    Case("centre_behind_plane", "a plane 0.1 mm above the cantilever's axis",
         with_scene(scene_text(walls=[plane_wall(1e-4)])), 2, "behind the plane of walls[0]"),
    Case("overlap_plane_2pc", "plane 2 % of the radius into the spheres",
         with_scene(scene_text(walls=[plane_wall(-0.49e-3)])), 2, "overlaps by 2"),
    Case("overlap_plane_half_pc", "plane 0.5 % of the radius into the spheres (settled)",
         with_scene(scene_text(walls=[plane_wall(-0.4975e-3)]), "--steps", 3), 0,
         "start overlapping a wall"),
    Case("overlap_mesh", "a mesh floor 40 % into the spheres", with_scene(mesh_wall_scene), 2,
         "overlaps the mesh wall"),
    # --- energy across a break (defect 5) -------------------------------------------------------
    Case("energy_across_break", "examples/fiber_break: total across a break",
         energy_across_break, 0, "outputs in", check=check_energy_across_break),
    # --- the command line (defect 7) ------------------------------------------------------------
    Case("cli_unknown_option", "run --frobnicate",
         lambda w: w.run_args(w.root / "runs/new", "--frobnicate"), 2, "frobnicate"),
    Case("cli_missing_scene", "run no_such.toml",
         lambda w: ["run", w.root / "no_such.toml"], 2, "no_such.toml"),
    Case("cli_no_command", "no subcommand", lambda w: [], 2, "subcommand"),
    Case("cli_duration_nan", "--duration nan",
         lambda w: w.run_args(w.root / "runs/new", "--duration", "nan"), 2, "finite number > 0"),
    Case("cli_duration_inf", "--duration inf",
         lambda w: w.run_args(w.root / "runs/new", "--duration", "inf"), 2, "finite number > 0"),
    Case("cli_duration_negative", "--duration -1",
         lambda w: w.run_args(w.root / "runs/new", "--duration=-1"), 2, "finite number > 0"),
    Case("cli_steps_and_duration", "--steps 5 --duration 1e-3",
         lambda w: w.run_args(w.root / "runs/new", "--steps", 5, "--duration", 1e-3), 2,
         "excludes"),
    Case("cli_steps_0", "--steps 0", lambda w: w.run_args(w.root / "runs/new", "--steps", 0), 2,
         "whole number >= 1", check=too_long_message),
    Case("cli_steps_text", "--steps ten",
         lambda w: w.run_args(w.root / "runs/new", "--steps", "ten"), 2, "whole number >= 1"),
    Case("cli_threads_0", "--threads 0",
         lambda w: w.run_args(w.root / "runs/new", "--threads", 0), 2, "whole number >= 1"),
    Case("cli_threads_64", "--threads 64 (more than the cores)",
         lambda w: w.run_args(w.root / "runs/new", "--threads", 64, "--steps", 3), 0,
         "more than the", check=check_warning_and_run),
]


def make_template(root: Path):
    (root / "scene").mkdir(parents=True)
    (root / "scene/line.txt").write_text(LINE)
    (root / "scene/scene.toml").write_text(scene_text())
    (root / "mine").mkdir()
    (root / "mine/thesis.tex").write_text("\\documentclass{article}\n\\begin{document}\n"
                                          "Four years of work.\n\\end{document}\n")
    code, _, err = run(["run", root / "scene/scene.toml", "--out", root / "runs/earlier", "-q"])
    check(code == 0, f"the earlier run: exit {code}: {err}")


def run_case(case: Case, base: Path, template: Path):
    w = Work(base / case.name, template)
    try:
        args = case.setup(w)
        if args is None:
            return "skipped", "tmpfs cannot be mounted here (not root?)"
        before = snapshot(w.root)
        t0 = time.time()
        cwd = w.root / case.cwd if case.cwd else None
        if case.runner:
            code, out, err = case.runner(w, args)
        else:
            code, out, err = run(args, cwd=cwd)
        seconds = time.time() - t0
        text = err + out
        check(code == case.code, f"exit {code}, expected {case.code}: {text[-600:]}")
        check(code != 134 and "munmap" not in text, "no crash")
        check(case.fragment in text, f"no '{case.fragment}' in: {text[-600:]}")
        if case.seconds is not None:
            check(seconds < case.seconds, f"took {seconds:.1f} s (at most {case.seconds} s)")
        kept, lost = 0, []
        now = snapshot(w.root)
        for path, digest in before.items():
            if any(path.startswith(r + "/") for r in case.replaced):
                continue
            if now.get(path) != digest:
                lost.append(path)
            else:
                kept += 1
        check(not lost, f"lost or changed: {lost[:5]}")
        if case.check:
            case.check(w, out, err)
        earlier = sum(1 for p in before if p.startswith("runs/earlier/"))
        what = f"all {kept} files"
        if case.replaced:
            what = f"{kept} files; runs/earlier replaced by the new run"
        elif earlier:
            what += f" (thesis.tex, runs/earlier: {earlier})"
        if getattr(w, "energy_note", None):
            what += "; " + w.energy_note
        return "ok", what
    finally:
        w.cleanup()


def main():
    base = Path(tempfile.mkdtemp(prefix="fiberdem-catalogue-"))
    results, failures = [], []
    try:
        template = base / "template"
        make_template(template)
        for case in CASES:
            try:
                status, what = run_case(case, base, template)
            except Failure as e:
                status, what = "FAILED", str(e)
                failures.append(case.name)
            except subprocess.TimeoutExpired as e:
                status, what = "FAILED", f"timed out: {e}"
                failures.append(case.name)
            if status == "skipped":
                print(f"skipped {case.name}: {what}")
            results.append((case, status, what))
        # Checkpoint and resume (resume_test.py): the resume identity on 1 and 2 threads,
        # SIGTERM and kill -9 then resume, corrupt and mismatched checkpoints.
        resume_rows = []
        try:
            resume_rows = resume_test.catalogue(EXE, SOURCE, base / "resume")
        except (Failure, subprocess.TimeoutExpired) as e:
            failures.append(f"resume: {e}")
    finally:
        shutil.rmtree(base, ignore_errors=True)
    total = len(CASES) + len(resume_rows)
    print(f"\n{total} hostile inputs and faults\n")
    print("| case | input | exit | result | what was kept |")
    print("|---|---|---|---|---|")
    for case, status, what in results:
        print(f"| {case.name} | {case.what} | {case.code} | {status} | {what} |")
    for what, code, kept in resume_rows:
        print(f"| resume | {what} | {code} | ok | {kept} |")
    check_count = total >= 40
    if failures or not check_count:
        print(f"FAILED: {', '.join(failures)}")
        sys.exit(1)
    print("passed")


if __name__ == "__main__":
    main()
