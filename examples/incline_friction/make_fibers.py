#!/usr/bin/python3
"""Writes slider.txt and sticker.txt: straight fibers of 20 spheres (2 mm apart) lying on the
plane through the origin that slopes down towards +x at 25 degrees, pointing down the slope,
their sphere centres one radius above it; 8 mm apart across the slope."""
import math

theta, r, s0, n = math.radians(25.0), 1.0e-3, 2.0e-3, 20
down = (math.cos(theta), 0.0, -math.sin(theta))  # down the slope
normal = (math.sin(theta), 0.0, math.cos(theta))  # out of the plane
for name, y in (("slider.txt", -4.0e-3), ("sticker.txt", 4.0e-3)):
    with open(name, "w") as f:
        f.write("# x y z [m]: a straight fiber on the 25 degree slope\n")
        for k in range(n):
            s = (k - (n - 1) / 2) * s0
            p = [s * down[i] + r * normal[i] for i in range(3)]
            f.write(f"{p[0]:.9f} {y:.9f} {p[2]:.9f}\n")
