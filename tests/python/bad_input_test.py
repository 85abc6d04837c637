#!/usr/bin/python3
"""Bad input (DESIGN.md §8): each case exits with status 2, prints a message that names the
problem, and leaves no output directory (complete or partial) behind."""

from pathlib import Path

from fiberdem_test import check, main, run, scratch

MATERIAL = """
[materials.straw]
density = 1000.0
fiberStiffnessYM = 1.0e7
fiberPoissonsRatio = 0.3
"""


def scene(fiber="", simulation="duration = 0.01", walls=""):
    return f"[simulation]\n{simulation}\n{MATERIAL}\n[[fibers]]\nmaterial = \"straw\"\n{fiber}\n{walls}"


GOOD_FIBER = 'file = "f.txt"\nradius = 0.5e-3\nspacing = 1.0e-3'
STRAIGHT = "0 0 0\n0.01 0 0\n"
# A V with a 60 degree angle at its tip: the chain cuts the corner and the next-but-one sphere
# there is about 1.73 s_0 away, closer than maxDistanceBond = 1.9 s_0.
KINK = "0 0 0\n0.005 0.00866 0\n0.01 0 0\n"

CASES = [
    # (name, scene text, curve file text, fragments the message must contain)
    ("unknown key", scene(GOOD_FIBER, "duration = 0.01\ndutation = 1"), STRAIGHT,
     ["simulation.dutation", "unknown key", "valid keys", "duration"]),
    ("negative radius", scene('file = "f.txt"\nradius = -0.5e-3\nspacing = 1.0e-3'), STRAIGHT,
     ["fibers[0].radius", "-0.0005", "> 0"]),
    ("missing geometry file", scene('file = "nope.txt"\nradius = 0.5e-3\nspacing = 1.0e-3'),
     None, ["fibers[0].file", "nope.txt", "not found"]),
    ("NaN coordinate", scene(GOOD_FIBER), "0 0 0\n0.005 nan 0\n0.01 0 0\n",
     ["f.txt:2", "nan", "finite"]),
    ("curve shorter than one spacing", scene(GOOD_FIBER), "0 0 0\n0.0004 0 0\n",
     ["shorter than one spacing"]),
    ("fewer than two distinct points", scene(GOOD_FIBER), "0 0 0\n0 0 0\n",
     ["f.txt:1", "one distinct point", "at least two"]),
    ("maxDistanceBond below spacing", scene(GOOD_FIBER + "\nmaxDistanceBond = 0.9e-3"),
     STRAIGHT, ["maxDistanceBond", "0.0009", "no bond would form"]),
    ("maxDistanceBond skips a sphere",
     scene(GOOD_FIBER + "\nmaxDistanceBond = 2.0e-3"), STRAIGHT,
     ["maxDistanceBond", "0.002", "skip"]),
    ("maxDistanceBond skips a sphere at a kink",
     scene(GOOD_FIBER + "\nmaxDistanceBond = 1.9e-3"), KINK, ["maxDistanceBond", "skip"]),
    ("overlapping fibers", scene(GOOD_FIBER) + '\n[[fibers]]\nmaterial = "straw"\n' + GOOD_FIBER,
     STRAIGHT, ["overlap"]),
    ("Poisson ratio out of range", scene(GOOD_FIBER).replace("0.3", "0.7"), STRAIGHT,
     ["fiberPoissonsRatio", "0.7", "[0, 0.5)"]),
    ("negative tensile strength",
     scene(GOOD_FIBER).replace("fiberPoissonsRatio = 0.3", "fiberPoissonsRatio = 0.3\nfiberTensileStrength = -1.0e5"),
     STRAIGHT, ["materials.straw.fiberTensileStrength", "-100000", "> 0"]),
    ("infinite shear strength",
     scene(GOOD_FIBER).replace("fiberPoissonsRatio = 0.3", "fiberPoissonsRatio = 0.3\nfiberShearStrength = inf"),
     STRAIGHT, ["materials.straw.fiberShearStrength", "finite"]),
    ("yield stress without bending",
     scene(GOOD_FIBER, "duration = 0.01\nbending = \"off\"").replace(
         "fiberPoissonsRatio = 0.3", "fiberPoissonsRatio = 0.3\nfiberYieldStress = 1.0e5"),
     STRAIGHT, ["materials.straw.fiberYieldStress", "bending", "off"]),
    ("zero yield stress",
     scene(GOOD_FIBER).replace("fiberPoissonsRatio = 0.3", "fiberPoissonsRatio = 0.3\nfiberYieldStress = 0"),
     STRAIGHT, ["materials.straw.fiberYieldStress", "> 0"]),
    ("negative cohesion",
     scene(GOOD_FIBER).replace("fiberPoissonsRatio = 0.3", "fiberPoissonsRatio = 0.3\ncohesionEnergyDensity = -5.0"),
     STRAIGHT, ["materials.straw.cohesionEnergyDensity", "-5", ">= 0"]),
    ("TOML syntax error", scene(GOOD_FIBER) + "\nthis is not toml\n", STRAIGHT, ["syntax"]),
]


def test(exe, source):
    failures = []
    for name, text, curve, fragments in CASES:
        with scratch() as tmp:
            tmp = Path(tmp)
            (tmp / "scene.toml").write_text(text)
            if curve is not None:
                (tmp / "f.txt").write_text(curve)
            out = tmp / "out"
            code, stdout, err = run(exe, "run", tmp / "scene.toml", "--out", out, "-q")
            missing = [f for f in fragments if f not in err]
            if code != 2:
                failures.append(f"{name}: exit {code}, expected 2; stderr: {err.strip()}")
            if missing:
                failures.append(f"{name}: message lacks {missing}: {err.strip()}")
            if out.exists() or Path(str(out) + ".partial").exists():
                failures.append(f"{name}: an output directory was created")
            print(f"{name}: exit {code}: {err.strip().splitlines()[-1] if err.strip() else ''}")
    check(not failures, "\n".join(failures))


if __name__ == "__main__":
    main(test)
