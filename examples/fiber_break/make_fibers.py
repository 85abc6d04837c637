#!/usr/bin/python3
"""Writes fibers.csv: two straight fibers of 60 spheres 1 mm apart along x, 6 mm apart in y;
the 5 spheres at each end move outwards at v (2.7 m/s for fiber 0, 3.9 m/s for fiber 1), the
rest is at rest."""

N, K, S0 = 60, 5, 1.0e-3  # spheres per fiber, spheres per pulled end, spacing [m]

with open("fibers.csv", "w") as f:
    f.write("fiber,x,y,z,vx,vy,vz\n")
    for fiber, (y, v) in enumerate([(0.0, 2.7), (0.006, 3.9)]):
        for k in range(N):
            vx = -v if k < K else (v if k >= N - K else 0.0)
            f.write(f"{fiber},{k * S0:.4f},{y},0,{vx:g},0,0\n")
