#!/usr/bin/python3
"""Writes arcs.txt: four circular arcs, each in its own tilted plane, 2-4 cm above the floor
z = 0, 4 cm apart (there are no fiber-fiber contacts in this scene), one vertex per mm."""
import math

ARCS = [  # centre [m], arc radius [m], opening angle [rad], tilt about x [rad], turn about z [rad]
    ((0.000, 0.000, 0.020), 0.012, 1.00 * math.pi, 0.5, 0.0),
    ((0.040, 0.000, 0.030), 0.015, 0.75 * math.pi, 1.0, 0.8),
    ((0.000, 0.040, 0.040), 0.010, 1.25 * math.pi, 0.3, 2.0),
    ((0.040, 0.040, 0.025), 0.014, 0.50 * math.pi, 1.3, -0.6),
]

with open("arcs.txt", "w") as f:
    f.write("# four arcs above the floor z = 0: x y z [m], a blank line ends a fiber\n")
    for (cx, cy, cz), R, opening, tilt, turn in ARCS:
        n = int(opening * R / 1.0e-3) + 1
        shift = R * (1.0 + math.cos(opening / 2.0)) / 2.0  # arc's middle near its centre
        for k in range(n):
            a = opening * (k / (n - 1) - 0.5)
            x, y, z = R * math.cos(a) - shift, R * math.sin(a), 0.0
            y, z = y * math.cos(tilt) - z * math.sin(tilt), y * math.sin(tilt) + z * math.cos(tilt)
            x, y = x * math.cos(turn) - y * math.sin(turn), x * math.sin(turn) + y * math.cos(turn)
            f.write(f"{cx + x:.6f} {cy + y:.6f} {cz + z:.6f}\n")
        f.write("\n")
