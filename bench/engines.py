"""The two programs the benchmark runs (bench/run.py): fiberdem, read back from run.json, and
LAMMPS, read back from its screen output."""

import json
import os
import re
import shutil
import subprocess
from pathlib import Path

from bench_tools import (BENCH, BenchError, REPO, describe_exit, finite_positive, log, median,
                         run_checked, tail)


# LAMMPS's timing sections mapped to the fiberdem profile terms; Modify holds the integrator, the
# gravity fix and the floor (fix wall/gran), so LAMMPS's walls are inside "integration".
LAMMPS_SECTIONS = {"Bond": "bonds", "Pair": "contacts", "Neigh": "neighbour search",
                   "Modify": "integration", "Output": "output", "Comm": "other", "Other": "other"}
LAMMPS_LOOP = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
LAMMPS_BUILDS = re.compile(r"Neighbor list builds = (\d+)")


# --- fiberdem and LAMMPS -----------------------------------------------------------------------------

class Fiberdem:
    def __init__(self, path):
        self.path = Path(path).resolve()
        if not self.path.is_file() or not os.access(self.path, os.X_OK):
            raise BenchError(f"fiberdem binary not found or not executable: {self.path}\n"
                             "  build it (scripts/build.sh) or pass --fiberdem PATH")
        p = subprocess.run([str(self.path), "--version"], capture_output=True, text=True)
        if p.returncode != 0:
            raise BenchError(f"{self.path} --version failed: {p.stderr.strip()}")
        self.version = p.stdout.strip()
        helptext = subprocess.run([str(self.path), "run", "--help"], capture_output=True,
                                  text=True).stdout
        # The flags arrive with the engine work of issue 7; an older binary still benches.
        self.has_threads = "--threads" in helptext
        self.has_profile = "--profile" in helptext

    def baseline_rss(self, workdir):
        """Peak RSS of the empty process (KiB): the median of three `fiberdem --version`."""
        d = workdir / "runs" / "baseline_fiberdem"
        return median([run_checked("fiberdem --version", [str(self.path), "--version"], d)
                       for _ in range(3)])

    def run(self, scene_file, rundir, steps, threads, profile):
        out = rundir / "out"
        # The bench's own folder of an earlier repetition: fiberdem refuses to write into a
        # run's folder without --overwrite, which older binaries do not know.
        if out.exists():
            shutil.rmtree(out)
        cmd = [str(self.path), "run", str(scene_file), "--out", str(out), "--steps", str(steps),
               "--quiet"]
        if threads is not None:
            cmd += ["--threads", str(threads)]
        if profile:
            cmd += ["--profile"]
        rss = run_checked(f"fiberdem run {scene_file.name} ({rundir.name})", cmd, rundir)
        try:
            info = json.loads((out / "run.json").read_text())
        except (OSError, ValueError) as e:
            raise BenchError(f"{out / 'run.json'}: cannot read: {e}")
        if info.get("status") != "completed":
            raise BenchError(f"{out / 'run.json'}: status {info.get('status')!r}, not 'completed'")
        return parse_run_json(info, rss)


def parse_run_json(info, rss_kib):
    """The numbers of one run from run.json: "performance" when the binary writes it, the older
    top-level keys and timings_s otherwise; missing keys stay None."""
    perf = info.get("performance") or {}
    timings = info.get("timings_s") or {}
    r = {
        "threads": perf.get("threads"),
        "loop_s": perf.get("loop_s", timings.get("loop")),
        "steps": perf.get("steps", info.get("steps")),
        "spheres": perf.get("spheres", info.get("spheres")),
        "bonds": perf.get("bonds", info.get("intact_bonds")),
        "bonds_start": info.get("bonds"),
        "sphere_steps_per_s": perf.get("sphere_steps_per_s", timings.get("sphere_steps_per_s")),
        "bond_updates": perf.get("bond_updates"),
        "bond_scalar_evaluations": perf.get("bond_scalar_evaluations"),
        "bond_lane_width": perf.get("bond_lane_width"),
        "outputs": info.get("outputs"),
        "contact_updates": perf.get("contact_updates"),
        "wall_contact_updates": perf.get("wall_contact_updates"),
        "contacts_end": perf.get("contacts_end"),
        "neighbor_builds": perf.get("neighbor_builds"),
        "profile_s": perf.get("profile_s"),
        "peak_rss_kib": rss_kib,
        "pipeline": [(t.get("term"), t.get("what")) for t in info.get("pipeline", [])],
    }
    if r["sphere_steps_per_s"] is None and finite_positive(r["loop_s"]) and r["spheres"] and r["steps"]:
        r["sphere_steps_per_s"] = r["spheres"] * r["steps"] / r["loop_s"]
    return r


def find_lammps(want, notes):
    if not want:
        return None
    lmp = shutil.which("lmp")
    if lmp is None:
        script = REPO / "scripts" / "install-deps.sh"
        log(f"LAMMPS (lmp) not found: running {script} --bench")
        p = subprocess.run([str(script), "--bench"])
        if p.returncode != 0:
            log(f"  install-deps.sh --bench failed ({describe_exit(p.returncode)})")
        lmp = shutil.which("lmp")
    if lmp is None:
        notes.append("LAMMPS (lmp) is not installed and scripts/install-deps.sh --bench did not "
                     "install it: the LAMMPS rows are skipped.")
        log("note: " + notes[-1])
    return lmp


LAMMPS_DECKS = {"bead-spring": "in.fiber_pile", "fair": "in.fiber_pile_fair"}


class Lammps:
    def __init__(self, path):
        self.path = path
        self.input = BENCH / "lammps" / "in.fiber_pile"
        # One MPI rank and one OpenMP thread: the single-core reference.
        self.env = dict(os.environ, OMP_NUM_THREADS="1")
        self.version = None

    def baseline_rss(self, workdir):
        d = workdir / "runs" / "baseline_lammps"
        cmd = [self.path, "-in", "/dev/null", "-log", "none", "-echo", "none", "-screen", "none"]
        return median([run_checked("lmp on an empty input", cmd, d, env=self.env)
                       for _ in range(3)])

    def run(self, data_file, rundir, steps, deck="bead-spring", every=0):
        """deck: a key of LAMMPS_DECKS; every > 0: the fair deck dumps the atoms every so many
        steps."""
        screen = rundir / "screen.txt"
        cmd = [self.path, "-in", str(BENCH / "lammps" / LAMMPS_DECKS[deck]), "-var", "data",
               str(data_file), "-var", "steps", str(steps), "-log", "none", "-echo", "none",
               "-screen", str(screen)] + (["-var", "every", str(every)] if every else [])
        # The output variant's dumps go to the run's folder.
        rss = run_checked(f"LAMMPS {rundir.name}", cmd, rundir, env=self.env, cwd=rundir)
        text = screen.read_text(errors="replace")
        m = LAMMPS_LOOP.search(text)
        if not m:
            raise BenchError(f"{screen}: no 'Loop time of ... on 1 procs for N steps with A atoms' "
                             f"line:\n{tail(screen)}")
        v = re.search(r"LAMMPS \(([^)]*)\)", text)
        self.version = v.group(1) if v else self.version
        loop, procs, nsteps, atoms = float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))
        builds = LAMMPS_BUILDS.search(text)
        sections = {}
        for line in text[m.end():].splitlines():
            cells = [c.strip() for c in line.split("|")]
            if len(cells) >= 3 and cells[0] in LAMMPS_SECTIONS:
                try:
                    sections[cells[0]] = float(cells[2])  # the "avg time" column
                except ValueError:
                    pass
        profile = {}
        for sec, t in sections.items():
            profile[LAMMPS_SECTIONS[sec]] = profile.get(LAMMPS_SECTIONS[sec], 0.0) + t
        nbonds = lammps_bond_count(data_file)
        return {"threads": procs, "loop_s": loop, "steps": nsteps, "spheres": atoms,
                "bonds": nbonds, "bonds_start": nbonds,
                "sphere_steps_per_s": atoms * nsteps / loop if loop > 0 else None,
                # The Bond section holds the harmonic bonds and the cosine angles.
                "bond_updates": nbonds * nsteps if nbonds else None,
                "contact_updates": None, "wall_contact_updates": None, "contacts_end": None,
                "neighbor_builds": int(builds.group(1)) if builds else None,
                "profile_s": profile or None, "peak_rss_kib": rss, "pipeline": []}


def lammps_bond_count(data_file):
    with open(data_file) as f:
        for line in f:
            m = re.fullmatch(r"\s*(\d+)\s+bonds\s*", line)
            if m:
                return int(m.group(1))
            if line.strip() == "Atoms # hybrid":
                break
    return None
