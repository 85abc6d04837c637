#!/usr/bin/python3
"""fiberdem benchmark driver (issue 7, bench/README.md).

Generates the benchmark scenes in a work folder, runs fiberdem (and LAMMPS on the fiber pile)
interleaved, and prints Markdown tables of the medians: the main table (sizes x scenes x
threads, LAMMPS side by side), the profile breakdown, and on request the scaling table (time per
step against N), the lean-pipeline table and the machine peak (fiberdem_peak).

    bench/run.sh                          # the default: 200x20 and 1000x50, 5,000 steps, 1 and 2 threads
    bench/run.sh --tiny --no-lammps       # a smoke test (seconds)
    bench/run.sh --no-main --scaling --lean --peak

Raw numbers go to WORK/results.json, the tables to WORK/results.md (WORK: bench/work/).
"""

import argparse
import json
import os
import sys
from pathlib import Path

from bench_tools import (BENCH, BenchError, REPO, csv_list, finite_positive, fmt, log, machine_info,
                         md_table, median, parse_size, positive_int, run_checked, size_name)
from engines import Fiberdem, LAMMPS_DECKS, Lammps, find_lammps
from scenes import SUITE, generate, generate_suite, lean_variants

SCENES = ("fiber_pile", "chain")
PROFILE_TERMS = ("bonds", "contacts", "walls", "neighbour search", "integration", "output", "other")


# --- the benchmark -----------------------------------------------------------------------------------

class Bench:
    def __init__(self, args, fiberdem, lammps):
        self.a, self.fd, self.lmp = args, fiberdem, lammps
        self.work = args.work
        self.runs = []  # every single run, raw
        self.count = 0

    def thread_list(self):
        if self.fd.has_threads:
            return list(self.a.threads)
        return [None]  # the binary's own default

    def profile_flag(self):
        return self.a.profile and self.fd.has_profile

    def fiberdem_run(self, section, label, scene_file, steps, threads, rep, extra=None):
        rundir = self.work / "runs" / section / (label.replace(" ", "_") + f"_T{threads or 'default'}")
        r = self.fd.run(scene_file, rundir, steps, threads, self.profile_flag())
        r.update({"section": section, "program": "fiberdem", "case": label, "rep": rep,
                  "threads_requested": threads, **(extra or {})})
        self.check_run(r, rundir)
        self.runs.append(r)
        self.count += 1
        log(f"  [{self.count}] {section} {label} T{threads or 'default'} rep {rep + 1}: loop "
            f"{r['loop_s']:.4g} s, {r['sphere_steps_per_s']:.3g} sphere-steps/s, "
            f"peak RSS {r['peak_rss_kib'] / 1024:.1f} MiB")
        return r

    def lammps_run(self, section, label, data_file, steps, rep, extra=None, deck="bead-spring",
                   every=0):
        rundir = self.work / "runs" / section / (label.replace(" ", "_") + f"_lammps_{deck}")
        r = self.lmp.run(data_file, rundir, steps, deck, every)
        r.update({"section": section, "program": "lammps", "case": label, "rep": rep,
                  "threads_requested": 1, **(extra or {})})
        self.check_run(r, rundir)
        self.runs.append(r)
        self.count += 1
        log(f"  [{self.count}] {section} {label} LAMMPS rep {rep + 1}: loop {r['loop_s']:.4g} s, "
            f"{r['sphere_steps_per_s']:.3g} sphere-steps/s")
        return r

    @staticmethod
    def check_run(r, rundir):
        for k in ("loop_s", "sphere_steps_per_s", "spheres", "steps"):
            if not finite_positive(r.get(k)):
                raise BenchError(f"run in {rundir}: {k} = {r.get(k)!r}, expected a finite positive "
                                 "number")

    # Main table: per size, repetition-outer so that load drift hits every program alike.
    def main(self):
        a = self.a
        for size in a.sizes:
            dirs = {s: generate(self.work, s, size, a.seed, s == "fiber_pile" and self.lmp)
                    for s in a.scenes}
            for rep in range(a.repeat):
                for scene in a.scenes:
                    for t in self.thread_list():
                        self.fiberdem_run("main", f"{scene} {size_name(size)}", dirs[scene] / "scene.toml",
                                          a.steps, t, rep, {"scene": scene, "size": size_name(size)})
                    if scene == "fiber_pile" and self.lmp:
                        for deck in LAMMPS_DECKS:
                            self.lammps_run("main", f"{scene} {size_name(size)}",
                                            dirs[scene] / "data.fiber_pile", a.steps, rep,
                                            {"scene": scene, "size": size_name(size), "deck": deck},
                                            deck)

    def medians(self, section):
        """One summary per (case, program, threads): the median of every number over the repeats."""
        groups = {}
        for r in self.runs:
            if r["section"] == section:
                key = (r["case"], r["program"], r["threads_requested"], r.get("deck"))
                groups.setdefault(key, []).append(r)
        out = []
        for (case, program, threads, deck), rs in groups.items():
            s = {"case": case, "program": program, "threads_requested": threads, "repeats": len(rs),
                 "deck": deck, "output_every": rs[0].get("output_every"),
                 "scene": rs[0].get("scene"), "size": rs[0].get("size"), "variant": rs[0].get("variant"),
                 "reference": rs[0].get("reference"), "pipeline": rs[0]["pipeline"]}
            for k in ("threads", "steps", "spheres", "bonds", "bonds_start"):
                s[k] = rs[0][k]
            for k in ("loop_s", "bond_updates", "contact_updates", "wall_contact_updates",
                      "contacts_end", "neighbor_builds", "peak_rss_kib"):
                s[k] = median([r[k] for r in rs])
            s["sphere_steps_per_s"] = s["spheres"] * s["steps"] / s["loop_s"]
            s["loop_s_by_rep"] = {r.get("rep"): r["loop_s"] for r in rs}
            s["ns_per_bond_update"] = median([ns_per(r, "bonds", "bond_updates") for r in rs])
            # The share of the bond evaluations that took the scalar kernel (issue 18).
            s["scalar_share"] = median([r["bond_scalar_evaluations"] / r["bond_updates"]
                                        if r.get("bond_scalar_evaluations") is not None
                                        and r.get("bond_updates") else None for r in rs])
            s["ns_per_contact"] = median([ns_per(r, "contacts", "contact_updates") for r in rs])
            s["profile_share"] = {t: median([share(r, t) for r in rs]) for t in PROFILE_TERMS}
            if not any(v is not None for v in s["profile_share"].values()):
                s["profile_share"] = None
            out.append(s)
        return out


def ns_per(r, term, count):
    p = r.get("profile_s") or {}
    if p.get(term) is None or not r.get(count):
        return None
    return 1e9 * p[term] / r[count]


def share(r, term):
    p = r.get("profile_s") or {}
    if p.get(term) is None or not finite_positive(r.get("loop_s")):
        return None
    return p[term] / r["loop_s"]


def paired_ratio(reference, s):
    """Median over the repetitions of reference loop time / this loop time (same spheres and
    steps, so the ratio of throughputs), pairing the runs of one repetition."""
    a, b = reference.get("loop_s_by_rep") or {}, s.get("loop_s_by_rep") or {}
    pairs = [a[k] / b[k] for k in a if k in b and finite_positive(a[k]) and finite_positive(b[k])]
    if not pairs or None in a or None in b:
        return s["sphere_steps_per_s"] / reference["sphere_steps_per_s"]
    return median(pairs)


def rss_per_sphere(s, baseline_kib):
    if s["peak_rss_kib"] is None or baseline_kib is None:
        return None
    return (s["peak_rss_kib"] - baseline_kib) * 1024.0 / s["spheres"]


def thread_label(s):
    if s["program"] == "lammps":
        return "1"
    if s["threads_requested"] is not None:
        return str(s["threads_requested"])
    return f"{s['threads']} (default)" if s["threads"] is not None else "default"


def main_tables(summ, base_fd, base_lmp):
    by = {(s["case"], s["program"], s["threads_requested"], s.get("deck")): s for s in summ}
    rows = []
    header = ["scene", "spheres", "bonds", "steps", "threads", "loop s", "sphere-steps/s",
              "ns/bond update", "ns/contact", "contacts/sphere", "nbr rebuilds", "RSS B/sphere",
              "speed-up vs 1T", "ratio to LAMMPS (fair)", "ratio to LAMMPS (bead-spring)"]
    for s in summ:
        lmp = by.get((s["case"], "lammps", 1, "fair"))
        old = by.get((s["case"], "lammps", 1, "bead-spring"))
        one = by.get((s["case"], "fiberdem", 1, None))
        if s["program"] == "lammps":
            name, base = f"{s['scene']} (LAMMPS, {s['deck']} deck)", base_lmp
            speedup = "-"
            ratio = "1.00" if s["deck"] == "fair" else "-"
            ratio_old = "1.00" if s["deck"] == "bead-spring" else "-"
        else:
            name, base = s["scene"], base_fd
            t = s["threads_requested"]
            # Ratios are medians of the ratios within each repetition (runs next to each other
            # in time), not ratios of medians: the load of a shared machine drifts between
            # repetitions, and this pairs runs that saw the same load.
            speedup = (fmt(paired_ratio(one, s), "f2")
                       if one is not None and t not in (None, 1) else "-")
            ratio = (fmt(paired_ratio(lmp, s), "f2")
                     if lmp is not None and s["scene"] == "fiber_pile" else "-")
            ratio_old = (fmt(paired_ratio(old, s), "f2")
                         if old is not None and s["scene"] == "fiber_pile" else "-")
        s["rss_bytes_per_sphere"] = rss_per_sphere(s, base)
        s["speedup_vs_1T"] = None if speedup == "-" else float(speedup)
        s["ratio_to_lammps"] = None if ratio == "-" else float(ratio)
        s["ratio_to_lammps_bead_spring"] = None if ratio_old == "-" else float(ratio_old)
        cps = s["contacts_end"] / s["spheres"] if s["contacts_end"] is not None else None
        rows.append([name, fmt(s["spheres"], "int"), fmt(s["bonds"], "int"), fmt(s["steps"], "int"),
                     thread_label(s), fmt(s["loop_s"], "s"), fmt(s["sphere_steps_per_s"], "sci"),
                     fmt(s["ns_per_bond_update"], "f1"), fmt(s["ns_per_contact"], "f1"),
                     fmt(cps, "f2"), fmt(s["neighbor_builds"], "int"),
                     fmt(s["rss_bytes_per_sphere"], "int"), speedup, ratio, ratio_old])
    t1 = md_table(header, rows)
    prow = []
    for s in summ:
        p = s["profile_share"]
        if p is None:
            continue
        covered = sum(v for v in p.values() if v is not None)
        name = (f"{s['scene']} (LAMMPS, {s['deck']} deck)" if s["program"] == "lammps"
                else s["scene"])
        prow.append([name, fmt(s["spheres"], "int"), thread_label(s)]
                    + [fmt(p[t], "pct") for t in PROFILE_TERMS] + [fmt(covered, "pct")])
    t2 = (md_table(["scene", "spheres", "threads"] + list(PROFILE_TERMS) + ["sum"], prow)
          if prow else "(no profile: the binary has no --profile, or --no-profile)")
    return t1, t2


# --- the real-input suite ---------------------------------------------------------------------------

def run_suite(bench):
    """Every scene of SUITE at every size, 1 thread, with and without one output every
    --output-every steps, and the fair LAMMPS deck on the same spheres; repetition-outer."""
    a = bench.a
    t = 1 if bench.fd.has_threads else None
    dirs = {(n, s): generate_suite(bench.work, n, g, o, f, s, a.seed, bench.lmp, a.output_every)
            for n, g, o, f in SUITE for s in a.sizes}
    for rep in range(a.repeat):
        for (name, size), d in dirs.items():
            for every in (0, a.output_every):
                label = f"{name} {size_name(size)}" + (f" out{every}" if every else "")
                extra = {"scene": name, "size": size_name(size), "output_every": every}
                bench.fiberdem_run("suite", label, d / ("scene_out.toml" if every else "scene.toml"),
                                   a.steps, t, rep, extra)
                if bench.lmp:
                    bench.lammps_run("suite", label, d / "data.fiber_pile", a.steps, rep,
                                     {**extra, "deck": "fair"}, "fair", every)
    summ = bench.medians("suite")
    by = {(s["case"], s["program"]): s for s in summ}
    rows = []
    for s in summ:
        lmp = by.get((s["case"], "lammps"))
        if s["program"] == "lammps":
            name, ratio = f"{s['scene']} (LAMMPS, fair deck)", "1.00"
        else:
            name = s["scene"]
            ratio = fmt(paired_ratio(lmp, s), "f2") if lmp is not None else "-"
        s["ratio_to_lammps"] = None if ratio == "-" else float(ratio)
        p = s["profile_share"] or {}
        cps = s["contacts_end"] / s["spheres"] if s["contacts_end"] is not None else None
        rows.append([name, fmt(s["spheres"], "int"), fmt(s["bonds"], "int"),
                     str(s["output_every"] or "-"), fmt(s["loop_s"], "s"),
                     fmt(s["sphere_steps_per_s"], "sci"), fmt(s["ns_per_bond_update"], "f1"),
                     fmt(s.get("scalar_share"), "pct"), fmt(s["ns_per_contact"], "f1"),
                     fmt(cps, "f2"), fmt(p.get("output"), "pct"), ratio])
    return summ, md_table(["scene", "spheres", "bonds", "output every", "loop s", "sphere-steps/s",
                           "ns/bond update", "scalar bonds", "ns/contact", "contacts/sphere",
                           "output share", "ratio to LAMMPS (fair)"], rows)


# --- scaling, lean, peak -----------------------------------------------------------------------------

def run_scaling(bench):
    a = bench.a
    dirs = {size: generate(bench.work, "fiber_pile", size, a.seed, False) for size in a.scaling_sizes}
    t = 1 if bench.fd.has_threads else None
    for rep in range(a.repeat):
        for size in a.scaling_sizes:
            bench.fiberdem_run("scaling", f"fiber_pile {size_name(size)}", dirs[size] / "scene.toml",
                               a.scaling_steps, t, rep, {"scene": "fiber_pile", "size": size_name(size)})
    summ = sorted(bench.medians("scaling"), key=lambda s: s["spheres"])
    rows = []
    first = None
    for s in summ:
        ns = 1e9 * s["loop_s"] / (s["spheres"] * s["steps"])
        s["ns_per_sphere_step"] = ns
        s["us_per_step"] = 1e6 * s["loop_s"] / s["steps"]
        first = first or ns
        rows.append([s["size"], fmt(s["spheres"], "int"), fmt(s["steps"], "int"), fmt(s["loop_s"], "s"),
                     fmt(ns, "f1"), fmt(s["us_per_step"], "s"), fmt(ns / first, "f2"),
                     fmt(s["neighbor_builds"], "int")])
    return summ, md_table(["size", "spheres", "steps", "loop s", "ns/sphere-step", "µs/step",
                           "ns/sphere-step ÷ smallest", "nbr rebuilds"], rows)


def pipeline_label(term, what):
    """A term's name; the bond term also with its parts (bending, damping), which the lean study
    switches off."""
    if term and "bond" in term and what and ": " in what:
        return f"{term} ({what.split(': ', 1)[1]})"
    return term or "?"


def run_lean(bench):
    a = bench.a
    chain = generate(bench.work, "chain", a.lean_size, a.seed, False)
    pile = generate(bench.work, "fiber_pile", a.lean_size, a.seed, False)
    variants = lean_variants(chain, pile)
    t = 1 if bench.fd.has_threads else None
    for rep in range(a.repeat):
        for name, ref, f in variants:
            bench.fiberdem_run("lean", name, f, a.steps, t, rep,
                               {"scene": name, "size": size_name(a.lean_size), "variant": name,
                                "reference": ref})
    summ = bench.medians("lean")
    by = {s["variant"]: s for s in summ}
    rows = []
    for s in summ:
        ref = by.get(s["reference"])
        s["ratio_to_reference"] = s["sphere_steps_per_s"] / ref["sphere_steps_per_s"] if ref else None
        terms = ", ".join(pipeline_label(term, what) for term, what in s["pipeline"])
        rows.append([s["variant"], terms, fmt(s["loop_s"], "s"), fmt(s["sphere_steps_per_s"], "sci"),
                     fmt(s["ratio_to_reference"], "f2") + f" (to {s['reference'][:3]})"])
    return summ, md_table(["variant", "pipeline terms", "loop s", "sphere-steps/s",
                           "speed ratio"], rows)


PEAK_ROWS = [("fma_scalar_gflops", "FMA, scalar", "GFLOP/s"),
             ("fma_avx2_gflops", "FMA, AVX2", "GFLOP/s"),
             ("triad_memory_gbs", "triad, memory", "GB/s"),
             ("triad_4mib_gbs", "triad, 4 MiB", "GB/s"),
             ("triad_256kib_gbs", "triad, 256 KiB", "GB/s")]


def run_peak(bench):
    a = bench.a
    exe = Path(a.peak_binary) if a.peak_binary else bench.fd.path.parent / "bench" / "fiberdem_peak"
    if not exe.is_file():
        raise BenchError(f"fiberdem_peak not found at {exe}: build the target fiberdem_peak "
                         "(cmake --build BUILD --target fiberdem_peak) or pass --peak-binary PATH")
    results = {}
    for t in (1, 2):
        d = bench.work / "runs" / "peak"
        jf = d / f"peak_{t}T.json"
        cmd = [str(exe), "--threads", str(t), "--json", str(jf)] + (["--quick"] if a.tiny else [])
        run_checked(f"fiberdem_peak --threads {t}", cmd, d / f"{t}T")
        try:
            results[t] = json.loads(jf.read_text())
        except (OSError, ValueError) as e:
            raise BenchError(f"{jf}: cannot read: {e}")
        for key, _, _ in PEAK_ROWS:
            v = results[t].get(key)
            if v is not None and not finite_positive(v):
                raise BenchError(f"fiberdem_peak --threads {t}: {key} = {v}, not a positive number")
        log(f"  peak {t}T: " + ", ".join(f"{k} {results[t].get(k)}" for k, _, _ in PEAK_ROWS))
    rows = [[label, fmt(results[1].get(k), "f1"), fmt(results[2].get(k), "f1"), unit]
            for k, label, unit in PEAK_ROWS]
    return results, md_table(["measure", "1 core", "2 cores (together)", "unit"], rows)


def small_run_rss(a, fd):
    """Peak RSS (KiB) of a 100-sphere pile for one step: what a run costs beyond `--version` for the
    code and libraries it touches (output writers), independent of N; in results.json only, to
    judge the per-sphere figure of the small scenes."""
    d = generate(a.work, "fiber_pile", (10, 10), a.seed, False)
    rundir = a.work / "runs" / "baseline_fiberdem_10x10"
    return fd.run(d / "scene.toml", rundir, 1, None, False)["peak_rss_kib"]


# --- main --------------------------------------------------------------------------------------------

def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fiberdem", default=str(REPO / "build" / "fiberdem"),
                    help="the fiberdem binary (default: <repo>/build/fiberdem)")
    ap.add_argument("--work", type=Path, default=BENCH / "work",
                    help="work folder for scenes, runs and results (default: bench/work)")
    ap.add_argument("--sizes", type=csv_list(parse_size), default=[(200, 20), (1000, 50)],
                    help="NFxNS list (default: 200x20,1000x50)")
    ap.add_argument("--steps", type=positive_int, default=None, help="steps per run (default 5000)")
    ap.add_argument("--threads", type=csv_list(positive_int), default=[1, 2],
                    help="thread counts (default: 1,2)")
    ap.add_argument("--repeat", type=positive_int, default=None, help="repetitions (default 3)")
    ap.add_argument("--scenes", type=csv_list(str), default=list(SCENES),
                    help="scenes (default: fiber_pile,chain)")
    ap.add_argument("--seed", type=int, default=1, help="make_fibers.py seed (default 1)")
    ap.add_argument("--no-lammps", action="store_true", help="skip the LAMMPS runs")
    ap.add_argument("--tiny", action="store_true",
                    help="sizes 10x10, steps 50, repeat 1 (also for --scaling, --lean, --peak): a smoke test")
    ap.add_argument("--no-main", action="store_true", help="skip the main table")
    ap.add_argument("--scaling", action="store_true",
                    help="also the pile at 4,000 ... 200,000 spheres on 1 thread: time per step against N")
    ap.add_argument("--scaling-steps", type=positive_int, default=None,
                    help="steps of the scaling runs (default 500)")
    ap.add_argument("--lean", action="store_true", help="also the lean-pipeline table")
    ap.add_argument("--suite", action="store_true",
                    help="also the real-input suite (1 thread, --sizes, with and without output)")
    ap.add_argument("--output-every", type=positive_int, default=None,
                    help="steps between outputs in the suite's output variant (default 100)")
    ap.add_argument("--peak", action="store_true", help="also the machine peak (fiberdem_peak)")
    ap.add_argument("--peak-binary", default=None,
                    help="fiberdem_peak (default: bench/fiberdem_peak next to the fiberdem binary)")
    prof = ap.add_mutually_exclusive_group()
    prof.add_argument("--profile", dest="profile", action="store_true", default=True,
                      help="pass --profile to fiberdem (default)")
    prof.add_argument("--no-profile", dest="profile", action="store_false")
    a = ap.parse_args(argv)
    if a.tiny:
        a.sizes = [(10, 10)]
        a.steps = a.steps or 50
        a.repeat = a.repeat or 1
        a.scaling_sizes = [(10, 10), (20, 10), (40, 10)]
        a.scaling_steps = a.scaling_steps or 50
        a.lean_size = (10, 10)
        a.output_every = a.output_every or 10
    else:
        a.scaling_sizes = [(200, 20), (250, 50), (1000, 50), (4000, 50)]
        a.lean_size = (200, 20)
    a.steps = a.steps or 5000
    a.repeat = a.repeat or 3
    a.output_every = a.output_every or 100
    a.scaling_steps = a.scaling_steps or 500
    for s in a.scenes:
        if s not in SCENES:
            ap.error(f"--scenes: unknown scene {s!r}; the scenes are {', '.join(SCENES)}")
    if not a.scenes or not a.sizes or not a.threads:
        ap.error("--scenes, --sizes and --threads need at least one entry")
    a.work = a.work.resolve()
    return a


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    a.work.mkdir(parents=True, exist_ok=True)
    notes = []
    results = {"machine": machine_info(), "args": {k: (str(v) if isinstance(v, Path) else v)
                                                   for k, v in vars(a).items()}, "notes": notes}
    md = [f"# fiberdem benchmark, {results['machine']['date']}",
          f"{results['machine'].get('cpu', '?')}, {results['machine']['cores']} cores"]
    bench = None
    status = 0
    try:
        fd = Fiberdem(a.fiberdem)
        results["fiberdem"] = {"path": str(fd.path), "version": fd.version,
                               "has_threads": fd.has_threads, "has_profile": fd.has_profile}
        if not fd.has_threads:
            notes.append(f"{fd.path} has no --threads flag: each case ran once at the binary's "
                         "default thread count; no speed-up column.")
        if a.profile and not fd.has_profile:
            notes.append(f"{fd.path} has no --profile flag: no ns per bond update / contact and "
                         "no profile table.")
        for n in notes:
            log("note: " + n)
        need_lammps = not a.no_lammps and ((not a.no_main and "fiber_pile" in a.scenes) or a.suite)
        lmp_path = find_lammps(need_lammps, notes)
        lmp = Lammps(lmp_path) if lmp_path else None
        bench = Bench(a, fd, lmp)
        md.append(f"{fd.version} ({fd.path})")

        if not a.no_main:
            log(f"main: sizes {', '.join(map(size_name, a.sizes))}, {a.steps} steps, scenes "
                f"{', '.join(a.scenes)}, threads {a.threads}, repeat {a.repeat}"
                + (", LAMMPS" if lmp else ""))
            base_fd = fd.baseline_rss(a.work)
            base_lmp = lmp.baseline_rss(a.work) if lmp else None
            results["baseline_rss_kib"] = {"fiberdem": base_fd, "lammps": base_lmp,
                                           "fiberdem_10x10_1_step": small_run_rss(a, fd)}
            bench.main()
            summ = bench.medians("main")
            t1, t2 = main_tables(summ, base_fd, base_lmp)
            results["main"] = summ
            for s in summ:
                if s["scene"] == "chain" and any("sphere-sphere" in (t or "") for t, _ in s["pipeline"]):
                    notes.append("the chain scene builds sphere-sphere contacts (sphere_sphere = "
                                 "\"auto\" with several fibers): it is not bonds only.")
                    break
            if lmp:
                results["lammps_version"] = lmp.version
            md += ["## Main table (medians of %d runs)" % a.repeat, t1]
            if lmp:
                md.append("LAMMPS: ns/bond update is its Bond section (harmonic bonds and cosine "
                          "angles) per bond and step; in its profile, integration is Modify "
                          "(nve/sphere, gravity and the floor wall) and other is Comm + Other.")
            md += ["## Profile: share of the loop time per term", t2]
        if a.suite:
            log(f"suite: sizes {', '.join(map(size_name, a.sizes))}, {a.steps} steps, 1 thread"
                + (", LAMMPS (fair deck)" if lmp else ""))
            summ, t = run_suite(bench)
            results["suite"] = summ
            md += ["## Real-input suite (1 thread, medians of %d runs)" % a.repeat, t]
        if a.scaling:
            log(f"scaling: sizes {', '.join(map(size_name, a.scaling_sizes))}, {a.scaling_steps} steps")
            summ, t = run_scaling(bench)
            results["scaling"] = summ
            md += ["## Scaling: fiber pile, 1 thread", t]
        if a.lean:
            log(f"lean: {size_name(a.lean_size)}, {a.steps} steps")
            summ, t = run_lean(bench)
            results["lean"] = summ
            md += ["## Lean pipeline (1 thread)", t]
        if a.peak:
            log("peak: fiberdem_peak on 1 and 2 threads")
            peak, t = run_peak(bench)
            results["peak"] = {f"{k}T": v for k, v in peak.items()}
            md += ["## Machine peak (fiberdem_peak)", t]
    except BenchError as e:
        log(f"error: {e}")
        notes.append(f"error: {e}")
        status = 1
    except KeyboardInterrupt:
        log("interrupted")
        notes.append("interrupted")
        status = 130
    results["runs"] = bench.runs if bench else []
    results["machine"]["load_average_end"] = list(os.getloadavg())
    if notes:
        md += ["## Notes", "\n".join(f"- {n}" for n in notes)]
    text = "\n\n".join(md) + "\n"
    (a.work / "results.json").write_text(json.dumps(results, indent=1, default=str) + "\n")
    (a.work / "results.md").write_text(text)
    if status == 0:
        print(text)
    log(f"results: {a.work / 'results.md'}, {a.work / 'results.json'}")
    return status


if __name__ == "__main__":
    sys.exit(main())
