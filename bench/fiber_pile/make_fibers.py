#!/usr/bin/python3
"""Writes the fiber-pile benchmark scene (issue 7): NF straight fibers of NS touching spheres.

    make_fibers.py NF NS [--seed S] [--out DIR] [--lammps] [--digits D] [--two-kinds] [--dense]

Radius 0.5e-3 m, spacing 1.0e-3 m. Fibers lie in horizontal layers; each layer has its own random
orientation in [0, pi); parallel fibers are 1.5e-3 m apart with a random shift along their line;
every centre is inside a square footprint of side 1.25 NS s_0 centred on the origin; layer k is at
z = r + g + k (2r + g), g = 0.05e-3 m, so nothing overlaps at t = 0. Every fiber falls as a rigid
body with v_z = -0.5 (1 + 0.2 (2u - 1)) m/s, u uniform per fiber.

--two-kinds: every second fiber is of the second kind (radius 0.4e-3 m, the material "stiff" of
bench/two_kinds/scene.toml) and goes to DIR/fibers_b.csv. --dense: fibers 1.05e-3 m apart in a
layer, layers 0.01e-3 m apart, and layer k falls at v_z = -(1 + z_k / 2e-3 s) m/s, so that the
layers pack onto the floor within the first 2 ms.

Writes DIR/fibers.csv (fiber,x,y,z,vx,vy,vz; D significant digits, 17 by default) and, with --lammps, DIR/data.fiber_pile for the
LAMMPS reference input (bench/lammps/in.fiber_pile).
"""

import argparse
import math
from pathlib import Path

import numpy as np

R, S0, GAP, LINE_SPACING = 0.5e-3, 1.0e-3, 0.05e-3, 1.5e-3
R_B, DENSITY_B = 0.4e-3, 1500.0  # the second kind of --two-kinds


def fibers(nf, ns, seed, dense=False):
    rng = np.random.default_rng(seed)
    gap, line_spacing = (0.01e-3, 2 * R + 0.05e-3) if dense else (GAP, LINE_SPACING)
    half = 0.5 * 1.25 * ns * S0
    length = (ns - 1) * S0
    out = []  # (centres (ns x 3), v_z)
    layer = 0
    while len(out) < nf:
        theta = rng.uniform(0.0, math.pi)
        d = np.array([math.cos(theta), math.sin(theta)])
        p = np.array([-math.sin(theta), math.cos(theta)])
        z = R + gap + layer * (2 * R + gap)
        reach = half * math.sqrt(2.0)
        offsets = np.arange(-math.floor(reach / line_spacing), math.floor(reach / line_spacing) + 1)
        for k in offsets:
            if len(out) == nf:
                break
            o = k * line_spacing * p
            # Chord of the square |x|, |y| <= half along o + t d.
            lo, hi = -np.inf, np.inf
            for axis in range(2):
                if abs(d[axis]) < 1e-15:
                    if abs(o[axis]) > half:
                        lo, hi = 1.0, 0.0
                    continue
                t1, t2 = (-half - o[axis]) / d[axis], (half - o[axis]) / d[axis]
                lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
            if hi - lo < length:
                continue
            t0 = rng.uniform(lo, hi - length)
            xy = o + (t0 + S0 * np.arange(ns))[:, None] * d
            centres = np.column_stack([xy, np.full(ns, z)])
            v_z = -0.5 * (1.0 + 0.2 * (2.0 * rng.uniform() - 1.0))
            if dense:
                v_z = -(1.0 + z / 2e-3)
            out.append((centres, v_z))
        layer += 1
    return out


def write_csv(path, fs, digits=17, keep=lambda k: True):
    g = f".{digits}g"
    with open(path, "w") as f:
        f.write("fiber,x,y,z,vx,vy,vz\n")
        for k, (c, vz) in enumerate(fs):
            if not keep(k):
                continue
            for x, y, z in c:
                f.write(f"{k},{x:{g}},{y:{g}},{z:{g}},0,0,{vz:{g}}\n")


def write_lammps(path, fs, density=1000.0, two_kinds=False):
    n = sum(len(c) for c, _ in fs)
    nb = sum(len(c) - 1 for c, _ in fs)
    na = sum(len(c) - 2 for c, _ in fs)
    half = max(float(np.abs(c[:, :2]).max()) for c, _ in fs) + 2 * R
    ztop = max(float(c[:, 2].max()) for c, _ in fs) + 0.1
    with open(path, "w") as f:
        f.write("fiberdem fiber-pile benchmark (bench/fiber_pile/make_fibers.py)\n\n")
        f.write(f"{n} atoms\n{2 if two_kinds else 1} atom types\n{nb} bonds\n1 bond types\n{na} angles\n1 angle types\n\n")
        f.write(f"{-half:.9g} {half:.9g} xlo xhi\n{-half:.9g} {half:.9g} ylo yhi\n")
        f.write(f"0 {ztop:.9g} zlo zhi\n\n")
        # atom_style hybrid sphere angle: id type x y z diameter density molecule
        f.write("Atoms # hybrid\n\n")
        a = 1
        for k, (c, _) in enumerate(fs):
            second = two_kinds and k % 2 == 1
            t, d, rho = (2, 2 * R_B, DENSITY_B) if second else (1, 2 * R, density)
            for x, y, z in c:
                f.write(f"{a} {t} {x:.17g} {y:.17g} {z:.17g} {d:.17g} {rho:.17g} {k + 1}\n")
                a += 1
        f.write("\nVelocities\n\n")
        a = 1
        for c, vz in fs:
            for _ in c:
                f.write(f"{a} 0 0 {vz:.17g} 0 0 0\n")
                a += 1
        f.write("\nBonds\n\n")
        b, a0 = 1, 1
        for c, _ in fs:
            for i in range(len(c) - 1):
                f.write(f"{b} 1 {a0 + i} {a0 + i + 1}\n")
                b += 1
            a0 += len(c)
        f.write("\nAngles\n\n")
        b, a0 = 1, 1
        for c, _ in fs:
            for i in range(len(c) - 2):
                f.write(f"{b} 1 {a0 + i} {a0 + i + 1} {a0 + i + 2}\n")
                b += 1
            a0 += len(c)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("nf", type=int)
    ap.add_argument("ns", type=int)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path(__file__).parent)
    ap.add_argument("--lammps", action="store_true")
    ap.add_argument("--digits", type=int, default=17, choices=range(6, 18), metavar="D",
                    help="significant digits of the CSV's numbers (default 17: exact)")
    ap.add_argument("--two-kinds", action="store_true", help="every second fiber of the second kind")
    ap.add_argument("--dense", action="store_true", help="the dense pile")
    a = ap.parse_args()
    fs = fibers(a.nf, a.ns, a.seed, a.dense)
    a.out.mkdir(parents=True, exist_ok=True)
    if a.two_kinds:
        write_csv(a.out / "fibers.csv", fs, a.digits, lambda k: k % 2 == 0)
        write_csv(a.out / "fibers_b.csv", fs, a.digits, lambda k: k % 2 == 1)
    else:
        write_csv(a.out / "fibers.csv", fs, a.digits)
    if a.lammps:
        write_lammps(a.out / "data.fiber_pile", fs, two_kinds=a.two_kinds)
    layers = len({round(c[0][2], 9) for c, _ in fs})
    print(f"{len(fs)} fibers x {a.ns} spheres = {len(fs) * a.ns} spheres in {layers} layers")


if __name__ == "__main__":
    main()
