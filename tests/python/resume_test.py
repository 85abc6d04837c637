#!/usr/bin/python3
"""Checkpoint and resume (issue 19, docs/output.md), with the real binary on a fiber pile (1,200
spheres falling onto a floor, sphere-sphere and wall contacts, the neighbour list rebuilt):

- resume identity: a run to step 250, then `fiberdem resume` to step 900, on 1 then 2 threads
  and on 2 then 1, gives byte for byte the particle and bond files and the energy.csv rows of
  one run to step 900; also with a mesh floor (whose term runs the steps one by one);
- SIGTERM: the run stops after a complete step with exit 5, a checkpoint and a .partial folder
  whose run.json says "interrupted"; a resume finishes it, bit for bit;
- kill -9 after a checkpoint: a resume continues from that checkpoint, drops what was written
  after it (no duplicate or missing output), and ends bit for bit;
- a corrupt, truncated or foreign checkpoint and a changed scene: exit 2 with a message naming
  the file and the fault, and the run folder untouched.

Each case is a function that returns (input, exit code, what was kept); catalogue() runs them all
and returns those rows, for the hostile-input catalogue to list too."""

import json
import re
import shutil
import signal
import subprocess
import time
from pathlib import Path

from fiberdem_test import check, main, run, scratch

SCENE = """
[simulation]
duration = 9.0e-4           # s: 900 steps
dt = 1.0e-6                 # s
output_interval = 1.0e-4    # s: every 100 steps
checkpoint_interval = 1.5e-4  # s: every 150 steps
gravity = [0.0, 0.0, -9.81]

[materials.fiber]
density = 1000.0
fiberStiffnessYM = 1.0e7
fiberPoissonsRatio = 0.3
fiberNormalDampingRatio = 0.5
fiberTangentialDampingRatio = 0.5
youngsModulus = 1.0e7
poissonsRatio = 0.3
coefficientRestitution = 0.5
coefficientFriction = 0.5

[[fibers]]
file = "fibers.csv"
material = "fiber"
radius = 0.5e-3
spacing = 1.0e-3
maxDistanceBond = 1.1e-3
"""

PLANE_FLOOR = """
[[walls]]
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "fiber"
"""

MESH_FLOOR = """
[[walls]]
type = "mesh"
file = "floor.stl"
material = "fiber"
"""

FLOOR_STL = """solid floor
facet normal 0 0 1
 outer loop
  vertex -0.03 -0.03 0
  vertex 0.03 -0.03 0
  vertex 0.03 0.03 0
 endloop
endfacet
facet normal 0 0 1
 outer loop
  vertex -0.03 -0.03 0
  vertex 0.03 0.03 0
  vertex -0.03 0.03 0
 endloop
endfacet
endsolid floor
"""


def make_scene(folder, source, floor=PLANE_FLOOR):
    folder.mkdir(parents=True, exist_ok=True)
    subprocess.run(["/usr/bin/python3", str(source / "bench/fiber_pile/make_fibers.py"), "100",
                    "12", "--seed", "7", "--out", str(folder)], check=True, capture_output=True)
    (folder / "scene.toml").write_text(SCENE + floor)
    (folder / "floor.stl").write_text(FLOOR_STL)
    return folder / "scene.toml"


def pvd_entries(path):
    """(time, file) of each DataSet, as written."""
    return re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', path.read_text())


def csv_rows(path):
    """The rows of energy.csv as text lines by step (the first column)."""
    lines = path.read_text().splitlines()
    return {float(line.split(",")[0]): line for line in lines[1:]}


def check_series(out):
    """No duplicates or holes: strictly increasing times, every listed file present, every
    numbered file listed, energy.csv steps strictly increasing."""
    for stem in ("particles", "bonds"):
        entries = pvd_entries(out / f"{stem}.pvd")
        times = [float(t) for t, _ in entries]
        check(all(a < b for a, b in zip(times, times[1:])), f"{stem}.pvd times {times}")
        listed = {f for _, f in entries}
        check(listed == {f"{stem}_{k:06d}.vtu" for k in range(len(entries))},
              f"{stem}.pvd lists {sorted(listed)}")
        on_disk = {p.name for p in out.glob(f"{stem}_*.vtu")}
        check(on_disk == listed, f"{stem} files on disk {sorted(on_disk - listed)} not listed")
    steps = [float(line.split(",")[0]) for line in (out / "energy.csv").read_text().splitlines()[1:]]
    check(all(a < b for a, b in zip(steps, steps[1:])), f"energy.csv steps {steps}")


def check_same_as(out, ref, what):
    """Every output of the single run `ref` is in `out`, at the same time, byte for byte, and so
    is every energy.csv row; `out` may have more (a segment's last state). Returns the count."""
    compared = 0
    for stem in ("particles", "bonds"):
        mine = dict(pvd_entries(out / f"{stem}.pvd"))
        for t, f in pvd_entries(ref / f"{stem}.pvd"):
            check(t in mine, f"{what}: no {stem} output at t = {t}")
            check((out / mine[t]).read_bytes() == (ref / f).read_bytes(),
                  f"{what}: {mine[t]} differs from the single run's {f} (t = {t})")
            compared += 1
    mine = csv_rows(out / "energy.csv")
    for step, line in csv_rows(ref / "energy.csv").items():
        check(mine.get(step) == line, f"{what}: energy.csv row of step {step:.0f} differs:\n"
              f"{mine.get(step)}\n{line}")
    return compared


def reference(exe, scene, out, steps, threads=1):
    code, _, err = run(exe, "run", scene, "--out", out, "--steps", steps, "--threads", threads,
                       "--fixed-threads", "--quiet")
    check(code == 0, f"reference run to step {steps}: exit {code}: {err[-400:]}")
    return out


def case_resume_identity(exe, tmp, scene, ref, first, then, label):
    out = tmp / f"seg_{label}_{first}_{then}"
    code, _, err = run(exe, "run", scene, "--out", out, "--duration", 2.5e-4, "--threads", first,
                       "--fixed-threads", "--quiet")
    check(code == 0, f"{label}: run to step 250: exit {code}: {err[-400:]}")
    code, _, err = run(exe, "resume", out, "--duration", 9.0e-4, "--threads", then,
                       "--fixed-threads", "--quiet")
    check(code == 0, f"{label}: resume to step 900: exit {code}: {err[-400:]}")
    info = json.loads((out / "run.json").read_text())
    segments = [(s["start_step"], s["end_step"], s["threads"]) for s in info["segments"]]
    check(segments == [(0, 250, first), (250, 900, then)], f"{label}: segments {segments}")
    check(info["status"] == "completed" and info["steps"] == 900, f"{label}: run.json {info}")
    check_series(out)
    n = check_same_as(out, ref, label)
    return (f"{label}: run 250 steps on {first} thread(s), resume to 900 on {then}", 0,
            f"{n} output files and every energy.csv row identical to one run")


def case_sigterm(exe, tmp, scene):
    out = tmp / "sig"
    p = subprocess.Popen([str(exe), "run", str(scene), "--out", str(out), "--duration", "1.0",
                          "--threads", "2", "--fixed-threads", "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    partial = Path(str(out) + ".partial")
    deadline = time.time() + 120
    while not (partial / "particles_000001.vtu").exists() and p.poll() is None:
        check(time.time() < deadline, "SIGTERM: no output after 120 s")
        time.sleep(0.01)
    # The live run holds its folder's lock: a resume of it is refused and changes nothing.
    code, _, lock_err = run(exe, "resume", partial, "--steps", 10, "--quiet")
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    check(code == 2 and "live run" in lock_err, f"resume of a live run: exit {code}: {lock_err}")
    check(p.returncode == 5, f"SIGTERM: exit {p.returncode} (expected 5): {err[-400:]}")
    check("fiberdem resume" in err, f"SIGTERM: the message does not say how to resume: {err}")
    check(not out.exists() and partial.is_dir(), "SIGTERM: the folder is not left as .partial")
    info = json.loads((partial / "run.json").read_text())
    stopped = info["steps"]
    check(info["status"] == "interrupted" and 100 <= stopped < 1000000,
          f"SIGTERM: run.json status {info['status']}, steps {stopped}")
    check_series(partial)
    code, _, err = run(exe, "resume", partial, "--steps", 100, "--threads", 1, "--quiet")
    check(code == 0, f"SIGTERM: resume: exit {code}: {err[-400:]}")
    check(out.is_dir() and not partial.exists(),
          "SIGTERM: the resumed run did not take its final name")
    check_series(out)
    ref = reference(exe, scene, tmp / "sig_ref", stopped + 100)
    n = check_same_as(out, ref, "SIGTERM")
    return (f"SIGTERM at step {stopped}, then resume 100 steps", 5,
            f"checkpoint at step {stopped}; {n} outputs identical to one run to step "
            f"{stopped + 100}")


def case_kill9(exe, tmp, scene):
    out = tmp / "kill"
    partial = Path(str(out) + ".partial")
    p = subprocess.Popen([str(exe), "run", str(scene), "--out", str(out), "--duration", "1.0",
                          "--threads", "2", "--fixed-threads", "--quiet"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.time() + 120
    # After the first checkpoint (step 150) and the output at step 200: work after the
    # checkpoint that the resume must drop.
    while not (partial / "particles_000002.vtu").exists() and p.poll() is None:
        check(time.time() < deadline, "kill -9: no output after 120 s")
        time.sleep(0.005)
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=60)
    check(p.returncode == -signal.SIGKILL, f"kill -9: exit {p.returncode}")
    killed_rows = len((partial / "energy.csv").read_text().splitlines()) - 1
    code, _, err = run(exe, "resume", partial, "--steps", 100, "--threads", 2, "--fixed-threads",
                       "--quiet")
    check(code == 0, f"kill -9: resume: exit {code}: {err[-400:]}")
    info = json.loads((out / "run.json").read_text())
    start = info["segments"][-1]["start_step"]
    check(start % 150 == 0 and start > 0, f"kill -9: resumed from step {start}, not a checkpoint")
    check_series(out)
    ref = reference(exe, scene, tmp / "kill_ref", start + 100)
    n = check_same_as(out, ref, "kill -9")
    return (f"kill -9 after {killed_rows} energy rows, then resume 100 steps", 0,
            f"resumed from the checkpoint at step {start}; later outputs dropped; {n} outputs "
            "identical to one run")


def folder_bytes(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def refused(exe, run_dir, fragments, label, args=("--steps", 10)):
    """A resume of run_dir must exit 2 with every fragment in its message and change nothing."""
    before = folder_bytes(run_dir) if run_dir.is_dir() else None
    code, _, err = run(exe, "resume", run_dir, *args, "--quiet")
    check(code == 2, f"{label}: exit {code} (expected 2): {err[-400:]}")
    for f in fragments:
        check(f in err, f"{label}: message lacks {f!r}: {err}")
    check((folder_bytes(run_dir) if run_dir.is_dir() else None) == before,
          f"{label}: the run folder changed")
    return (label, 2, "run folder byte for byte unchanged; message: " + err.strip()[:100])


def case_corrupt(exe, good, tmp, label, damage, fragments):
    bad = tmp / f"bad_{label.split()[0]}"
    shutil.copytree(good, bad)
    ck = bad / "checkpoint.bin"
    ck.write_bytes(damage(ck.read_bytes()))
    return refused(exe, bad, [str(ck)] + fragments, label)


def flip_middle(b):
    b = bytearray(b)
    b[len(b) // 2] ^= 0x40
    return bytes(b)


def catalogue(exe, source, tmp):
    """Runs every case in the folder tmp; returns the rows (input, exit code, what was kept).
    Raises Failure at the first case that does not behave."""
    scene = make_scene(tmp / "pile", source)
    ref = reference(exe, scene, tmp / "ref", 900)
    table = []
    table.append(case_resume_identity(exe, tmp, scene, ref, 1, 2, "plane floor"))
    table.append(case_resume_identity(exe, tmp, scene, ref, 2, 1, "plane floor"))
    mesh_scene = make_scene(tmp / "mesh", source, MESH_FLOOR)
    mesh_ref = reference(exe, mesh_scene, tmp / "mesh_ref", 900)
    table.append(case_resume_identity(exe, tmp, mesh_scene, mesh_ref, 1, 2, "mesh floor"))
    table.append(case_sigterm(exe, tmp, scene))
    table.append(case_kill9(exe, tmp, scene))
    good = tmp / "seg_plane floor_1_2"
    table.append(case_corrupt(exe, good, tmp, "corrupt checkpoint (a flipped bit)",
                              flip_middle, ["corrupt"]))
    table.append(case_corrupt(exe, good, tmp, "truncated checkpoint", lambda b: b[:-1000],
                              ["truncated"]))
    table.append(case_corrupt(exe, good, tmp, "empty checkpoint", lambda b: b"",
                              ["not a checkpoint"]))
    table.append(case_corrupt(exe, good, tmp, "foreign file as checkpoint",
                              lambda b: b"solid x\n" * 100, ["not a fiberdem checkpoint"]))
    table.append(case_corrupt(exe, good, tmp, "other format version",
                              lambda b: b[:8] + bytes([9, 0, 0, 0]) + b[12:],
                              ["format version 9"]))
    table.append(refused(exe, good, ["its checkpoint is at step 900"],
                         "resume to a time before the checkpoint", ("--duration", 1e-4)))
    table.append(refused(exe, tmp / "no_such_run", ["no run folder"], "no such run folder"))
    no_ck = tmp / "no_checkpoint"
    shutil.copytree(good, no_ck)
    (no_ck / "checkpoint.bin").unlink()
    table.append(refused(exe, no_ck, [str(no_ck / "checkpoint.bin"), "cannot open"],
                         "run folder without a checkpoint"))
    # The same run folder, its scene changed since: refused.
    changed = tmp / "changed"
    shutil.copytree(tmp / "pile", tmp / "pile2")
    shutil.copytree(good, changed)
    info = json.loads((changed / "run.json").read_text())
    info["scene_file"] = str(tmp / "pile2" / "scene.toml")
    (changed / "run.json").write_text(json.dumps(info))
    s2 = tmp / "pile2" / "scene.toml"
    s2.write_text(s2.read_text().replace("density = 1000.0", "density = 1001.0"))
    table.append(refused(exe, changed, ["another scene"], "scene changed since the run"))
    (tmp / "pile2" / "scene.toml").write_text((tmp / "pile" / "scene.toml").read_text())
    csv_file = tmp / "pile2" / "fibers.csv"
    lines = csv_file.read_text().splitlines()
    lines[1] = lines[1].replace("0.", "0.1", 1)  # one sphere moved: the geometry changed
    csv_file.write_text("\n".join(lines) + "\n")
    table.append(refused(exe, changed, ["another scene"], "fiber geometry changed since"))
    return table


def test(exe, source):
    with scratch() as tmp:
        for row in catalogue(exe, source, Path(tmp)):
            print(f"| {row[0]} | {row[1]} | {row[2]} |")


if __name__ == "__main__":
    main(test)
