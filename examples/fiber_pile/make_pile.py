#!/usr/bin/python3
"""Writes the fiber_pile example's geometry: box.stl, an open box of side 30 mm and height 25 mm
(floor and four side walls, 10 triangles, normals pointing into the box), and fibers.csv,
300 straight fibers of 8 touching spheres (r = 0.5 mm, spacing 1 mm) in horizontal layers above
the floor. Each layer has its own random direction; fibers of a layer lie on parallel lines
1.5 mm apart, shifted along their line at random; layers are 1.1 mm apart from z = 8 mm, so
nothing overlaps at t = 0.

    examples/fiber_pile/make_pile.py [--fibers 300] [--seed 4]
"""

import argparse
import math
import random
from pathlib import Path

R, S0, SPHERES = 0.5e-3, 1.0e-3, 8
SIDE, HEIGHT = 30e-3, 25e-3
LINE, LAYER, Z0, MARGIN = 1.5e-3, 1.1e-3, 8e-3, 1.0e-3


def box_triangles():
    """Floor and four walls of [0, SIDE]^2 x [0, HEIGHT], wound so that the normal
    (v1 - v0) x (v2 - v0) points into the box."""
    s, h = SIDE, HEIGHT
    quads = [  # corners counter-clockwise seen from inside the box
        [(0, 0, 0), (s, 0, 0), (s, s, 0), (0, s, 0)],  # floor, normal +z
        [(0, 0, 0), (0, 0, h), (s, 0, h), (s, 0, 0)],  # y = 0, normal +y
        [(s, s, 0), (s, s, h), (0, s, h), (0, s, 0)],  # y = s, normal -y
        [(0, s, 0), (0, s, h), (0, 0, h), (0, 0, 0)],  # x = 0, normal +x
        [(s, 0, 0), (s, 0, h), (s, s, h), (s, s, 0)],  # x = s, normal -x
    ]
    for a, b, c, d in quads:
        yield a, b, c
        yield a, c, d


def write_stl(path):
    def sub(p, q):
        return [p[k] - q[k] for k in range(3)]

    lines = ["solid box"]
    for a, b, c in box_triangles():
        u, v = sub(b, a), sub(c, a)
        n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
        length = math.sqrt(sum(x * x for x in n))
        lines.append("  facet normal " + " ".join(f"{x / length:.9g}" for x in n))
        lines.append("    outer loop")
        for p in (a, b, c):
            lines.append("      vertex " + " ".join(f"{x:.9g}" for x in p))
        lines.append("    endloop")
        lines.append("  endfacet")
    lines.append("endsolid box")
    path.write_text("\n".join(lines) + "\n")


def fibers(count, seed):
    rng = random.Random(seed)
    length = (SPHERES - 1) * S0
    lo, hi = MARGIN + R, SIDE - MARGIN - R  # centres stay this far inside the walls
    out, layer = [], 0
    while len(out) < count:
        theta = rng.uniform(0.0, math.pi)
        d = (math.cos(theta), math.sin(theta))
        p = (-d[1], d[0])
        z = Z0 + layer * LAYER
        c = 0.5 * SIDE
        for k in range(-20, 21):
            # The line c + k LINE p + t d, clipped to the square [lo, hi]^2.
            o = (c + k * LINE * p[0], c + k * LINE * p[1])
            t_lo, t_hi = -1e9, 1e9
            for axis in range(2):
                if abs(d[axis]) < 1e-12:
                    if not lo <= o[axis] <= hi:
                        t_lo, t_hi = 1.0, 0.0
                    continue
                t1, t2 = (lo - o[axis]) / d[axis], (hi - o[axis]) / d[axis]
                t_lo, t_hi = max(t_lo, min(t1, t2)), min(t_hi, max(t1, t2))
            room = t_hi - t_lo
            n = int((room + 1.5e-3) // (length + 1.5e-3))  # fibers 1.5 mm apart end to end
            if n <= 0:
                continue
            free = room - n * length - (n - 1) * 1.5e-3
            t = t_lo + rng.uniform(0.0, free)
            for _ in range(n):
                if len(out) == count:
                    return out
                out.append([(o[0] + (t + j * S0) * d[0], o[1] + (t + j * S0) * d[1], z)
                            for j in range(SPHERES)])
                t += length + 1.5e-3
        layer += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fibers", type=int, default=300)
    ap.add_argument("--seed", type=int, default=4)
    args = ap.parse_args()
    here = Path(__file__).resolve().parent
    write_stl(here / "box.stl")
    rows = ["fiber,x,y,z"]
    for f, centres in enumerate(fibers(args.fibers, args.seed)):
        rows += [f"{f},{x!r},{y!r},{z!r}" for x, y, z in centres]
    (here / "fibers.csv").write_text("\n".join(rows) + "\n")
    print(f"wrote box.stl and fibers.csv ({args.fibers} fibers of {SPHERES} spheres)")


if __name__ == "__main__":
    main()
