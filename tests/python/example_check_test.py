#!/usr/bin/python3
"""An example's figure, as its README states it: runs examples/NAME/scene.toml (in full, or
shortened where the full run takes minutes: then the check asserts the figures the shortened run
reaches), runs examples/NAME/check.py on the output, and asserts its exit status and the numbers
it prints against the README's. `example_check_test.py EXE SOURCE --complete` instead checks
that every example folder has a check.py and an entry here. The full runs of every example with
their checks: scripts/check-examples.sh.

    example_check_test.py EXE SOURCE NAME"""

import re
import subprocess
import sys
from pathlib import Path

from fiberdem_test import check, main, run, scratch

# Per example: the run's extra arguments (none: the full scene) and the figures: a regular
# expression on check.py's output whose groups are numbers, and a predicate on them.
EXAMPLES = {
    "arc_relax": ([], [
        (r"off (\S+) m \(straight", lambda off: abs(off - 0.047) <= 1e-6),
        (r"change (\S+) m\)", lambda d: abs(d) <= 1e-9)]),
    "arcs_drop": ([], [
        (r"\|z - r\| <= (\S+) m", lambda dz: dz <= 1e-6),
        (r"energy balance (\S+) %", lambda b: b <= 0.2)]),
    "cantilever": ([], [
        (r"tip deflection (\S+) m, Euler-Bernoulli (\S+) m",
         lambda w, w_eb: abs(w_eb - 2.3240e-3) <= 1e-7 and abs(w / w_eb - 1) <= 0.005)]),
    "fiber_break": ([], [
        (r"wave speed c = (\S+) m/s", lambda c: abs(c - 45.4) <= 0.05),
        (r"fiber 0: bond extensions of its left half (\S+) m, a v / c = (\S+) m",
         lambda e, ex: abs(ex - 2.974e-4) <= 1e-7 and abs(e / ex - 1) <= 0.02),
        (r"fiber 1: bond extensions of its left half (\S+) m, a v / c = (\S+) m",
         lambda e, ex: abs(ex - 4.296e-4) <= 1e-7 and abs(e / ex - 1) <= 0.02),
        (r"broken bonds \[88\]", lambda: True)]),
    # The full run takes about 10 s on an idle core.
    "fiber_bundle": ([], [
        (r"on the ring to (\S+) m", lambda d: d <= 1e-8),
        (r"6 fibers, 163 spheres, 158 bonds", lambda: True),
        (r"min \(z - r\) = (\S+) m, max z = (\S+) mm",
         lambda dz, z: -1e-6 <= dz and 4.5 <= z <= 5.5)]),
    # The whole drop (0.25 s) takes a minute: the outputs before the first contact (t_c = 0.044 s):
    # the insertion and the free fall.
    "helix_drop": (["--duration", "0.041"], [
        (r"max \|chord - s_0\| / s_0 = (\S+), max distance to the helix = (\S+) m",
         lambda c, d: c <= 1e-12 and d <= 1e-10),
        (r"first contact at t_c = (\S+) s; before it the lowest centre follows "
         r"z_0 - g t\^2/2 to (\S+) m over (\d+) outputs",
         lambda t_c, err, n: abs(t_c - 0.04401) <= 1e-5 and err <= 1e-12 and n >= 5)]),
    # Under its drag (100 1/s) the spring creeps to its static drop, -2.7 % short of it at
    # 0.12 s, -1.5 % at 0.16 s, -1.1 % at the scene's 0.3 s: 0.16 s, within check.py's 2 %.
    "helix_spring": (["--duration", "0.16"], [
        (r"dropped (\S+) mm, close-coiled spring (\S+) mm",
         lambda d, f: abs(f - 4.666) <= 0.001 and abs(d / f - 1) <= 0.02)]),
    "incline_friction": ([], [
        (r"the slider moved (\S+) mm at (\S+) m/s, a t\^2/2 = (\S+) mm, a t = (\S+) m/s",
         lambda s, v, s_a, v_a: abs(s / s_a - 1) <= 1e-3 and abs(v / v_a - 1) <= 1e-3),
        (r"a = (\S+) m/s\^2", lambda a: abs(a - 1.4786) <= 1e-4)]),
    # The pile's full run takes minutes: its free fall, 0.015 s of the 0.3 s.
    "fiber_pile": (["--duration", "0.015"], [
        (r"free fall over (\d+) outputs .* to (\S+) relative", lambda n, err: n >= 4 and err <= 1e-6)]),
    # The settling takes minutes: the scene and the fall of everything before the first contact
    # (t = 0.020 s).
    "fibers_in_granular_bed": (["--duration", "0.018"], [
        (r"5000 loose spheres \(2500 of 1.5 mm, 2500 of 1 mm\), 12 fibers of \[31\] spheres; "
         r"M = (\S+) kg", lambda M: abs(M - 0.114732) <= 1e-6),
        (r"free fall over (\d+) outputs .* to (\S+) relative",
         lambda n, err: n >= 4 and err <= 1e-6)]),
    "tapered_cantilever": ([], [
        (r"radii against r\(x\) to (\S+), chords against r_k \+ r_k\+1 to (\S+)",
         lambda r, c: r <= 1e-9 and c <= 1e-9),
        (r"tip deflection (\S+) m, Euler-Bernoulli (\S+) m",
         lambda w, w_eb: abs(w_eb - 5.5052e-4) <= 1e-8 and abs(w / w_eb - 1) <= 0.005)]),
    "tensile_test": ([], [
        (r"slope (\S+) Pa over \d+ points, Y\* = (\S+) Pa",
         lambda s, y: abs(y - 5.494505e8) <= 1e3 and abs(s / y - 1) <= 1e-4),
        (r"broke between strain (\S+) and (\S+)", lambda a, b: a <= 0.1 < b <= 0.1013)]),
    "torsion_test": ([], [
        (r"slope (\S+) N m/rad over \d+ points, k_tw / 20 = (\S+) N m/rad",
         lambda s, k: abs(k - 3.470545e-5) <= 1e-10 and abs(s / k - 1) <= 0.001)]),
    # tests/python/three_point_bending_test.py runs this example's first half and its check.py.
    "three_point_bending": None,
}


def numbers(match):
    return [float(g) for g in match.groups()]


def check_example(exe, source, name):
    spec = EXAMPLES[name]
    check(spec is not None, f"{name}: checked by another test")
    args, figures = spec
    folder = source / "examples" / name
    with scratch() as tmp:
        out = Path(tmp) / name
        code, _, err = run(exe, "run", folder / "scene.toml", "--out", out, "-q", "-j", 1, *args)
        check(code == 0, f"{name}: run exit {code}: {err.strip()[-2000:]}")
        p = subprocess.run([sys.executable, str(folder / "check.py"), str(out)],
                           capture_output=True, text=True, timeout=600)
        print(p.stdout, end="")
        check(p.returncode == 0, f"{name}: check.py exit {p.returncode}: {p.stdout}{p.stderr}")
        for pattern, holds in figures:
            m = re.search(pattern, p.stdout)
            check(m is not None, f"{name}: check.py printed no /{pattern}/")
            check(holds(*numbers(m)), f"{name}: figure off the README's: {m.group(0)}")


def check_complete(source):
    names = sorted(p.parent.name for p in (source / "examples").glob("*/scene.toml"))
    for name in names:
        check((source / "examples" / name / "check.py").is_file(),
              f"examples/{name} has no check.py of its README figure")
        check(name in EXAMPLES, f"examples/{name} is not in {Path(__file__).name}")
    check(sorted(EXAMPLES) == names, f"{Path(__file__).name} lists examples that do not exist: "
          f"{sorted(set(EXAMPLES) - set(names))}")
    print(f"{len(names)} examples, each with a check.py")


def test(exe, source):
    if sys.argv[3] == "--complete":
        check_complete(source)
    else:
        check_example(exe, source, sys.argv[3])


if __name__ == "__main__":
    main(test)
