#!/usr/bin/python3
"""Bad input for the keys and columns of tapered fibers, touching spacing, maxDistanceBondFactor,
loose spheres and clamped ends that move (docs/scene.md): each case exits with status 2, prints a message naming the
file and key or line, the value and what is valid, and leaves no output directory behind."""

from pathlib import Path

from fiberdem_test import check, main, run, scratch

HEAD = """[simulation]
duration = 0.01
gravity = [0.0, 0.0, 0.0]

[materials.straw]
density = 1000.0
fiberStiffnessYM = 1.0e7
fiberPoissonsRatio = 0.3
"""


def fiber(keys):
    return f'{HEAD}\n[[fibers]]\nfile = "f.csv"\nmaterial = "straw"\nradius = 0.5e-3\n{keys}\n'


def spheres(keys, with_fiber=False):
    return (fiber("spacing = 1.0e-3") if with_fiber else HEAD) + f"\n[[spheres]]\n{keys}\n"


STRAIGHT = "fiber,x,y,z\n1,0,0,0\n1,0.01,0,0\n"
TAPER = "fiber,x,y,z,radius\n1,0,0,0,1e-3\n1,0.02,0,0,0.5e-3\n"
# A hairpin: touching spheres of 0.4 mm on the way back overlap those on the way out.
HAIRPIN = "fiber,x,y,z,radius\n1,0,0,0,4e-4\n1,0.01,0,0,4e-4\n1,0.01,5e-4,0,4e-4\n1,0,5e-4,0,4e-4\n"
# A 60 degree V: the next-but-one sphere at the tip is 1.73 s_0 away.
KINK = "fiber,x,y,z\n1,0,0,0\n1,0.005,0.00866,0\n1,0.01,0,0\n"
BED = 'file = "bed.csv"\nmaterial = "straw"\nradius = 1e-3'

CASES = [
    # (name, scene text, {file: text}, fragments the message must contain)
    ("negative radius column", fiber("spacing = 1.0e-3"),
     {"f.csv": "fiber,x,y,z,radius\n1,0,0,0,1e-3\n1,0.01,0,0,-1e-3\n"},
     ["f.csv:3", "radius -1e-3 m must be positive"]),
    ("radius column not a number", fiber('spacing = "touching"'),
     {"f.csv": "fiber,x,y,z,radius\n1,0,0,0,thick\n1,0.01,0,0,1e-3\n"},
     ["f.csv:2", "radius 'thick' is not a number"]),
    ("unknown material column", fiber("spacing = 1.0e-3"),
     {"f.csv": "fiber,x,y,z,material\n1,0,0,0,straw\n1,0.01,0,0,glass\n"},
     ["fibers[0]", "f.csv:3", "material 'glass' is not a material of the scene",
      "defined materials: straw"]),
    ("partial spin columns", fiber("spacing = 1.0e-3"),
     {"f.csv": "fiber,x,y,z,wx,wy\n1,0,0,0,0,0\n"}, ["f.csv:1", "only some of wx,wy,wz"]),
    ("touching spheres overlap at a hairpin", fiber('spacing = "touching"'), {"f.csv": HAIRPIN},
     ["f.csv:", "radius 0.0004 m with spacing = \"touching\"", "not neighbours",
      "bends too sharply"]),
    ("touching radius changes faster than the arc", fiber('spacing = "touching"'),
     {"f.csv": "fiber,x,y,z,radius\n1,0,0,0,1e-3\n1,0.001,0,0,3e-3\n"},
     ["f.csv:3", "radius 0.003 m", "swallow"]),
    ("spacing neither a number nor touching", fiber('spacing = "touchy"'), {"f.csv": TAPER},
     ["fibers[0].spacing = \"touchy\"", "must be a number > 0 m or \"touching\""]),
    ("touching with fit by length", fiber('spacing = "touching"\nfit = "length"'),
     {"f.csv": TAPER}, ["fibers[0].fit = \"length\"", "only fit = \"spacing\""]),
    ("touching with an absolute maxDistanceBond",
     fiber('spacing = "touching"\nmaxDistanceBond = 2e-3'), {"f.csv": TAPER},
     ["fibers[0].maxDistanceBond = 0.002", "give maxDistanceBondFactor"]),
    ("touching for a gmsh file",
     f'{HEAD}\n[[fibers]]\nfile = "f.geo"\nmaterial = "straw"\nradius = 1e-3\n'
     'spacing = "touching"\n',
     {"f.geo": "Point(1) = {0, 0, 0};\nPoint(2) = {0.01, 0, 0};\nLine(1) = {1, 2};\n"},
     ["fibers[0].spacing = \"touching\"", "for curve files"]),
    ("maxDistanceBondFactor out of range", fiber("spacing = 1e-3\nmaxDistanceBondFactor = 2.5"),
     {"f.csv": STRAIGHT}, ["fibers[0].maxDistanceBondFactor = 2.5", "must be in (1, 2)"]),
    ("maxDistanceBondFactor with maxDistanceBond",
     fiber("spacing = 1e-3\nmaxDistanceBond = 1.5e-3\nmaxDistanceBondFactor = 1.5"),
     {"f.csv": STRAIGHT}, ["fibers[0].maxDistanceBondFactor", "not both"]),
    ("maxDistanceBondFactor skips a sphere at a kink",
     fiber("spacing = 1e-3\nmaxDistanceBondFactor = 1.9"), {"f.csv": KINK},
     ["maxDistanceBondFactor 1.9", "next-but-one", "skip"]),
    ("spheres without a radius", spheres('file = "bed.csv"\nmaterial = "straw"'),
     {"bed.csv": "x,y,z\n0,0,0\n"}, ["spheres[0]", "bed.csv:2", "no radius"]),
    ("spheres: negative radius key", spheres('file = "bed.csv"\nmaterial = "straw"\nradius = -1.0'),
     {"bed.csv": "x,y,z\n0,0,0\n"}, ["spheres[0].radius = -1.0", "must be > 0 m"]),
    ("spheres: unknown key", spheres(BED + "\nradus = 1"), {"bed.csv": "x,y,z\n0,0,0\n"},
     ["spheres[0].radus: unknown key", "valid keys: file, material, radius, copies"]),
    ("spheres: missing material", spheres('file = "bed.csv"\nradius = 1e-3'),
     {"bed.csv": "x,y,z\n0,0,0\n"}, ["spheres[0].material", "missing required key"]),
    ("spheres: unknown material column", spheres(BED),
     {"bed.csv": "x,y,z,material\n0,0,0,sand\n"},
     ["spheres[0]", "bed.csv:2", "material 'sand' is not a material of the scene"]),
    ("spheres: bad coordinate", spheres(BED), {"bed.csv": "x,y,z\n0,a,0\n"},
     ["spheres[0]", "bed.csv:2", "coordinate 'a' is not a number"]),
    ("spheres: negative radius column", spheres(BED), {"bed.csv": "x,y,z,radius\n0,0,0,-2e-3\n"},
     ["bed.csv:2", "radius -2e-3 m must be positive"]),
    ("spheres overlap each other", spheres(BED), {"bed.csv": "x,y,z\n0,0,0\n0.001,0,0\n"},
     ["inserted spheres overlap", "sphere 0 of spheres[0]", "bed.csv:2",
      "sphere 1 of spheres[0]", "bed.csv:3"]),
    ("spheres overlap a fiber", spheres(BED, with_fiber=True),
     {"f.csv": STRAIGHT, "bed.csv": "x,y,z\n0.005,0.001,0\n"},
     ["inserted spheres overlap", "of fiber", "sphere 0 of spheres[0]"]),
    ("spheres: random copies do not fit",
     spheres(BED + "\ncopies = { random = 1000, box = [[0, 0, 0], [0.01, 0.01, 0.01]] }"),
     {"bed.csv": "x,y,z\n0,0,0\n"}, ["spheres[0].copies: placed", "of 1000 copies"]),
    ("spheres as a table", HEAD + '\n[spheres]\nfile = "bed.csv"\n', {"bed.csv": "x,y,z\n0,0,0\n"},
     ["spheres", "write [[spheres]]"]),
    # Clamped ends that move.
    ("a clamp's velocity without the clamp",
     fiber("spacing = 1.0e-3\nfixed_last_velocity = [0.1, 0.0, 0.0]"), {"f.csv": STRAIGHT},
     ["fibers[0].fixed_last_velocity", "clamps none", "fixed_last >= 1"]),
    ("a clamp's turn without the clamp",
     fiber("spacing = 1.0e-3\nfixed_last = 1\nfixed_first_angular_velocity = [1.0, 0.0, 0.0]"),
     {"f.csv": STRAIGHT}, ["fibers[0].fixed_first_angular_velocity", "fixed_first >= 1"]),
    ("a clamp's velocity not finite",
     fiber("spacing = 1.0e-3\nfixed_first = 1\nfixed_first_velocity = [nan, 0.0, 0.0]"),
     {"f.csv": STRAIGHT}, ["fibers[0].fixed_first_velocity", "nan"]),
    ("a clamp's velocity of two numbers",
     fiber("spacing = 1.0e-3\nfixed_first = 1\nfixed_first_velocity = [0.1, 0.0]"),
     {"f.csv": STRAIGHT}, ["fibers[0].fixed_first_velocity", "3"]),
]


def test(exe, source):
    failures = []
    for name, text, files, fragments in CASES:
        with scratch() as tmp:
            tmp = Path(tmp)
            (tmp / "scene.toml").write_text(text)
            for file, content in files.items():
                (tmp / file).write_text(content)
            out = tmp / "out"
            code, _, err = run(exe, "run", tmp / "scene.toml", "--out", out, "-q")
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
