#!/usr/bin/python3
"""Every bond takes the bond kernel's lanes (issue 18): a pile whose coordinates are rounded to
9 significant digits, so that its chords (the bonds' rest lengths) differ by about 1e-9 relative,
runs the same code path as the exact one. run.json counts the bond evaluations outside the
lanes: only the last (bonds mod the lane width) bonds, at every evaluation (the initial forces
and one per step), whatever the digits. (Rounded down, a fiber's polyline may come out a few
1e-12 m shorter than 8 spacings and lose its last sphere: the piles may differ in bonds.)"""

import json
import math
import shutil
import subprocess
from pathlib import Path

from fiberdem_test import check, main, read_csv, run, scratch

STEPS = 30


def chords_differ(csv):
    """The largest relative difference between a fiber's chords and the spacing 1e-3 m."""
    rows = read_csv(csv)
    worst = 0.0
    for a, b in zip(rows, rows[1:]):
        if a["fiber"] != b["fiber"]:
            continue
        d = math.dist((a["x"], a["y"], a["z"]), (b["x"], b["y"], b["z"]))
        worst = max(worst, abs(d - 1e-3) / 1e-3)
    return worst


def test(exe, source):
    with scratch() as tmp:
        tmp = Path(tmp)
        for ns in (9, 10):
            counts, want = {}, {}
            for digits in (17, 9):
                d = tmp / f"pile_{ns}_{digits}"
                subprocess.run(["/usr/bin/python3", str(source / "bench/fiber_pile/make_fibers.py"),
                                "10", str(ns), "--digits", str(digits), "--out", str(d)],
                               check=True, capture_output=True)
                shutil.copy(source / "bench/fiber_pile/scene.toml", d / "scene.toml")
                if digits == 9:
                    worst = chords_differ(d / "fibers.csv")
                    check(worst > 1e-12, f"9 digits: chords within {worst:.2e} of the spacing")
                out = d / "out"
                code, _, err = run(exe, "run", d / "scene.toml", "--out", out, "--steps", STEPS,
                                   "--threads", 1, "--quiet")
                check(code == 0, f"{d.name}: exit {code}: {err[-400:]}")
                info = json.loads((out / "run.json").read_text())
                perf = info["performance"]
                check(perf["bonds"] == info["bonds"], f"{d.name}: bonds broke")
                check(perf["bond_lane_width"] in (4, 8), f"lane width {perf['bond_lane_width']}")
                counts[digits] = perf["bond_scalar_evaluations"]
                want[digits] = (perf["bonds"] % perf["bond_lane_width"]) * (STEPS + 1)
            check(counts == want, f"{ns} spheres per fiber: scalar evaluations {counts}, want {want}")


if __name__ == "__main__":
    main(test)
