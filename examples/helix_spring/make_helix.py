#!/usr/bin/python3
"""Writes helix.txt: a helix of coil radius R and pitch p about the z axis, n_turns turns,
hanging down from z = 0, with vertices 1 mm apart along the wire (its sphere spacing)."""
import math

R, p, n_turns, s0 = 6.0e-3, 3.0e-3, 5, 1.0e-3  # m, m, -, m
length = n_turns * math.hypot(2 * math.pi * R, p)  # wire length [m]
n = int(length / s0) + 1
# Chord s0 between vertices: angle step d with (2 R sin(d/2))^2 + (p d / 2 pi)^2 = s0^2.
d = 2 * math.asin(s0 / (2 * R))
for _ in range(50):  # fixed point: the pitch adds a little to each chord
    d = 2 * math.asin(math.sqrt(s0**2 - (p * d / (2 * math.pi))**2) / (2 * R))
with open("helix.txt", "w") as f:
    f.write(f"# helix: R = {R} m, pitch = {p} m, {n_turns} turns, vertex spacing {s0} m\n")
    for k in range(n):
        a = k * d
        if a > 2 * math.pi * n_turns:
            break
        f.write(f"{R * math.cos(a):.9f} {R * math.sin(a):.9f} {-p * a / (2 * math.pi):.9f}\n")
