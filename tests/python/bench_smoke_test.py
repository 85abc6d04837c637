#!/usr/bin/python3
"""Smoke tests of the benchmark tools (issue 7): they must not rot; the speed itself is measured
by the bench, not asserted here.

    bench_smoke_test.py tiny FIBERDEM SOURCE_DIR WORK_DIR   # bench/run.py --tiny on the real binary
    bench_smoke_test.py peak FIBERDEM_PEAK                  # fiberdem_peak --quick
"""

import json
import math
import re
import subprocess
import sys
import tempfile
from pathlib import Path

from fiberdem_test import Failure, check

NF, NS, STEPS = 10, 10, 50  # bench/run.py --tiny
SUITE = ("pile 12 digits", "pile 9 digits", "curved .geo", "two kinds", "dense pile")
EVERY = 10  # bench/run.py --tiny: the suite's output variant writes every 10 steps
SPHERES = NF * NS
BONDS = NF * (NS - 1)  # straight fibers, consecutive spheres bonded


def positive(x):
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


def tiny(exe, source, work):
    cmd = [sys.executable, str(source / "bench" / "run.py"), "--tiny", "--no-lammps", "--lean",
           "--scaling", "--suite", "--fiberdem", str(exe), "--work", str(work)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, f"run.py failed ({p.returncode}):\n{p.stderr[-3000:]}")
    res = json.loads((work / "results.json").read_text())
    md = (work / "results.md").read_text()
    check(md in p.stdout + "\n", "the printed tables differ from results.md")
    fd = res["fiberdem"]
    threads = [1, 2] if fd["has_threads"] else [None]

    # Every single run: the counts of the scene, and the throughput consistent with them.
    runs = res["runs"]
    check(len(runs) == 2 * len(threads) + 3 + 7 + 2 * len(SUITE), f"{len(runs)} runs")
    for r in runs:
        what = f"{r['section']} {r['case']} T{r['threads_requested']}"
        check(r["program"] == "fiberdem", f"{what}: a {r['program']} run with --no-lammps")
        check(r["steps"] == STEPS, f"{what}: steps {r['steps']}")
        check(positive(r["sphere_steps_per_s"]) and positive(r["loop_s"]), f"{what}: not positive")
        work_done = r["spheres"] * r["steps"]
        check(abs(r["sphere_steps_per_s"] * r["loop_s"] - work_done) <= 1e-6 * work_done,
              f"{what}: sphere-steps/s x loop s = {r['sphere_steps_per_s'] * r['loop_s']} "
              f"!= spheres x steps = {work_done}")
        if r["section"] != "suite":  # a rounded or curved fiber may lose its last sphere
            check(r["bonds_start"] == (r["spheres"] // NS) * (NS - 1),
                  f"{what}: {r['bonds_start']} bonds")
        check(positive(r["peak_rss_kib"]), f"{what}: peak RSS {r['peak_rss_kib']}")

    # The main table: one row per scene and thread count, at the tiny size.
    rows = {(s["scene"], s["threads_requested"]): s for s in res["main"]}
    check(sorted(rows, key=str) == sorted([(sc, t) for sc in ("fiber_pile", "chain") for t in threads],
                                          key=str), f"main rows {sorted(rows, key=str)}")
    for (scene, t), s in rows.items():
        check(s["spheres"] == SPHERES, f"{scene}: {s['spheres']} spheres")
        check(abs(s["sphere_steps_per_s"] * s["loop_s"] - SPHERES * STEPS) <= 1e-6 * SPHERES * STEPS,
              f"{scene}: median row inconsistent")
        # Peak RSS of a run is above that of `fiberdem --version`.
        check(positive(s["rss_bytes_per_sphere"]), f"{scene}: RSS per sphere {s['rss_bytes_per_sphere']}")
        if fd["has_profile"]:
            check(positive(s["ns_per_bond_update"]), f"{scene}: ns per bond update missing")
            shares = [v for v in s["profile_share"].values() if v is not None]
            check(0.5 < sum(shares) < 1.05, f"{scene}: profile shares sum to {sum(shares)}")
        if t == 2:
            check(positive(s["speedup_vs_1T"]), f"{scene}: no 2T speed-up")
    # Nothing breaks in 50 steps of the chain (no gravity, no walls).
    for t in threads:
        check(rows[("chain", t)]["bonds"] == BONDS,
              f"chain: {rows[('chain', t)]['bonds']} intact bonds, expected {BONDS}")
    for scene in ("fiber_pile", "chain"):
        check(re.search(rf"^\| {scene} \| 100 \| \d+ \| 50 \|", md, re.M),
              f"results.md has no {scene} row:\n{md}")

    # The real-input suite: every scene with and without output, and every bond but the last
    # (bonds mod the lane width) on the lane path at every evaluation (the initial forces and
    # one per step), rounded, curved, mixed or dense (issue 18).
    suite = {(s["scene"], s["output_every"]): s for s in res["suite"]}
    check(sorted(suite) == sorted((n, e) for n in SUITE for e in (0, EVERY)),
          f"suite rows {sorted(suite)}")
    for r in (r for r in runs if r["section"] == "suite"):
        what = f"suite {r['case']}"
        check(r["bonds"] == r["bonds_start"] and r["bonds_start"] > 0, f"{what}: bonds broke")
        w = r["bond_lane_width"]
        check(w in (4, 8), f"{what}: lane width {w}")
        want = (r["bonds_start"] % w) * (STEPS + 1)
        check(r["bond_scalar_evaluations"] == want,
              f"{what}: {r['bond_scalar_evaluations']} scalar bond evaluations, want {want}")
        outputs = STEPS // EVERY + 1 if r["output_every"] else 2
        check(r["outputs"] == outputs, f"{what}: {r['outputs']} outputs, want {outputs}")
    check(re.search(r"^\| curved \.geo \| 100 \| 90 \| 10 \|", md, re.M),
          f"results.md has no curved .geo row:\n{md}")

    # Scaling: 100, 200, 400 spheres.
    check([s["spheres"] for s in res["scaling"]] == [100, 200, 400],
          f"scaling sizes {[s['spheres'] for s in res['scaling']]}")
    check(all(positive(s["ns_per_sphere_step"]) for s in res["scaling"]), "scaling ns/sphere-step")

    # Lean: the switched-off terms are gone from the pipeline.
    lean = {s["variant"][:3]: s for s in res["lean"]}
    check(sorted(lean) == [f"({c})" for c in "abcdefg"], f"lean variants {sorted(lean)}")
    terms = {k: [t for t, _ in s["pipeline"]] for k, s in lean.items()}
    bond_what = {k: dict(s["pipeline"]).get("cohesion fiber bonds", "") for k, s in lean.items()}
    check(any("wall" in t for t in terms["(b)"]) and not any("wall" in t for t in terms["(a)"]),
          f"lean (b) has no wall term: {terms['(b)']}")
    check("undamped" in bond_what["(c)"], f"lean (c): {bond_what['(c)']}")
    check("bending" not in bond_what["(d)"] and "bending" in bond_what["(a)"],
          f"lean (d): {bond_what['(d)']}")
    for k in ("(e)", "(g)"):
        check(not any("sphere-sphere" in t for t in terms[k]), f"lean {k}: {terms[k]}")
    check(any("sphere-sphere" in t for t in terms["(f)"]), f"lean (f): {terms['(f)']}")
    for s in res["lean"]:
        check(positive(s["ratio_to_reference"]), f"lean {s['variant']}: no ratio")


def peak(exe):
    with tempfile.TemporaryDirectory(prefix="fiberdem-peak-") as tmp:
        jf = Path(tmp) / "peak.json"
        p = subprocess.run([str(exe), "--quick", "--json", str(jf)], capture_output=True, text=True,
                           timeout=120)
        check(p.returncode == 0, f"fiberdem_peak --quick failed ({p.returncode}): {p.stderr}")
        data = json.loads(jf.read_text())
    keys = ["fma_scalar_gflops", "triad_memory_gbs", "triad_4mib_gbs", "triad_256kib_gbs"]
    if data["avx2_fma"]:
        keys.append("fma_avx2_gflops")
    for k in keys:
        check(positive(data.get(k)), f"{k} = {data.get(k)}")
    # Each FMA kernel's result against the closed form of its 12 chains a <- b a + c: the kernel
    # did the iterations (and so the flops) it is credited with. Round-off of the contraction
    # grows to about eps / (1 - b) = 1e-10.
    fma_keys = [k for k in keys if k.startswith("fma_")]
    for k in fma_keys:
        result, expected = data["fma_check"][k]
        check(abs(result - expected) <= 1e-8 * abs(expected),
              f"{k}: kernel result {result} against the closed form {expected}")
    printed = re.findall(r"^(FMA, \w+|triad, [\w ]+?)\s+([0-9.]+)\s+(GFLOP/s|GB/s)", p.stdout, re.M)
    check(len(printed) == len(keys), f"printed table:\n{p.stdout}")
    check(all(float(v) > 0 for _, v, _ in printed), f"non-positive figure:\n{p.stdout}")


def main():
    try:
        if len(sys.argv) == 5 and sys.argv[1] == "tiny":
            tiny(Path(sys.argv[2]), Path(sys.argv[3]), Path(sys.argv[4]))
        elif len(sys.argv) == 3 and sys.argv[1] == "peak":
            peak(Path(sys.argv[2]))
        else:
            print(__doc__)
            sys.exit(2)
    except Failure as e:
        print(f"FAILED: {e}")
        sys.exit(1)
    print("passed")


if __name__ == "__main__":
    main()
