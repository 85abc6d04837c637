#!/usr/bin/python3
"""Threads change nothing (issue 7, docs/performance.md): a small fiber pile (1,200 spheres, so
that every parallel loop really runs on threads) for 600 steps, long enough for fibers to hit the
floor and each other, gives byte-identical particle and bond series and energy balance on 1, 2
and 3 threads. The run must have had sphere-sphere and wall contacts, or it would not test the
contact passes. With --profile, run.json reports each thread's wait at the ends of the parallel
loops: one entry per thread, each between 0 and the loop time (and none on one thread); and the
split of the spheres between the threads: from sphere 0 to the last, every thread with spheres.
That the split follows the threads' work is tested in tests/lib/simulation_threads_test.cpp,
with a thread made slow on purpose."""

import json
import shutil
import subprocess
from pathlib import Path

from fiberdem_test import check, main, read_csv, run, scratch


def test(exe, source):
    with scratch() as tmp:
        tmp = Path(tmp)
        subprocess.run(["/usr/bin/python3", str(source / "bench/fiber_pile/make_fibers.py"), "100",
                        "12", "--seed", "7", "--out", str(tmp)], check=True, capture_output=True)
        shutil.copy(source / "bench/fiber_pile/scene.toml", tmp / "scene.toml")
        outputs = {}
        for threads in (1, 2, 3):
            out = tmp / f"out{threads}"
            code, _, err = run(exe, "run", tmp / "scene.toml", "--out", out, "--steps", 600,
                               "--threads", threads, "--quiet", "--profile")
            check(code == 0, f"{threads} threads: exit {code}: {err[-400:]}")
            outputs[threads] = out
        rows = read_csv(outputs[1] / "energy.csv")
        check(rows[-1]["contacts"] > 0, f"no sphere-sphere contact at the end: {rows[-1]}")
        check(rows[-1]["wall_contacts"] > 0, f"no wall contact at the end: {rows[-1]}")
        for threads, out in outputs.items():
            perf = json.loads((out / "run.json").read_text())["performance"]
            waits = perf.get("thread_wait_s")
            if threads == 1:
                check(waits is None, f"1 thread reports waits: {waits}")
                check("team_cut" not in perf, f"1 thread reports a cut: {perf.get('team_cut')}")
                continue
            check(waits is not None and len(waits) == threads,
                  f"{threads} threads: thread_wait_s = {waits}")
            check(all(0.0 <= w <= perf["loop_s"] for w in waits),
                  f"{threads} threads: waits {waits} outside [0, {perf['loop_s']}] s")
            cut, moves = perf.get("team_cut"), perf.get("team_cut_moves")
            check(cut is not None and len(cut) == threads + 1 and cut[0] == 0 and
                  cut[-1] == perf["spheres"] == 1200 and
                  all(a < b for a, b in zip(cut, cut[1:])),
                  f"{threads} threads: team_cut = {cut}")
            check(isinstance(moves, int) and moves >= 0, f"{threads} threads: team_cut_moves = {moves}")
        compared = 0
        for f in sorted(outputs[1].iterdir()):
            if f.name == "run.json":  # timings
                continue
            for threads in (2, 3):
                other = outputs[threads] / f.name
                check(other.exists(), f"{threads} threads wrote no {f.name}")
                check(f.read_bytes() == other.read_bytes(),
                      f"{f.name} differs between 1 and {threads} threads")
            compared += 1
        check(compared >= 5, f"only {compared} files compared")
        print(f"{compared} files byte-identical on 1, 2 and 3 threads; "
              f"{rows[-1]['contacts']:.0f} contacts, {rows[-1]['wall_contacts']:.0f} wall contacts")


if __name__ == "__main__":
    main(test)
