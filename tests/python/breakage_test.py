#!/usr/bin/python3
"""Bond breakage (DESIGN.md §3.1): two bonded spheres flying apart. The bond breaks on the first
step with s > s_max (not before, not later), exerts no force afterwards, the bond count in the
output drops from 1 to 0 and the run finishes. The relative speed after the break follows from
energy conservation: m* v1^2 = m* v0^2 - k_n (s_b - s_0)^2."""

import math
from pathlib import Path

import meshio

from fiberdem_test import check, main, read_csv, run, scratch

Y, NU, RHO, R, S0, S_MAX, V = 1.0e7, 0.3, 1000.0, 0.5e-3, 1.0e-3, 1.1e-3, 5.0
DT = 1.0e-7
SCENE = f"""
[simulation]
duration = 3.0e-5
dt = {DT}
output_interval = {DT}
gravity = [0.0, 0.0, 0.0]

[materials.m]
density = {RHO}
fiberStiffnessYM = {Y}
fiberPoissonsRatio = {NU}

[[fibers]]
file = "pair.csv"
material = "m"
radius = {R}
spacing = {S0}
maxDistanceBond = {S_MAX}
"""
CURVE = f"fiber,x,y,z,vx,vy,vz\n0,0,0,0,{-V},0,0\n0,{S0},0,0,{V},0,0\n"


def test(exe, source):
    with scratch() as tmp:
        tmp = Path(tmp)
        (tmp / "scene.toml").write_text(SCENE)
        (tmp / "pair.csv").write_text(CURVE)
        out = tmp / "out"
        code, _, err = run(exe, "run", tmp / "scene.toml", "--out", out, "-q")
        check(code == 0, f"run failed ({code}): {err}")

        rows = read_csv(out / "energy.csv")
        files = sorted(out.glob("particles_*.vtu"))
        check(len(files) == len(rows), "one particles file per CSV row")
        s = []
        for f in files:
            x = meshio.read(f).points
            s.append(math.dist(x[0], x[1]))
        intact = [r["intact_bonds"] for r in rows]
        first_beyond = next(k for k, d in enumerate(s) if d > S_MAX)
        check(all(b == 1 for b in intact[:first_beyond]),
              f"bond broke before s > s_max (at output {intact.index(0)}, first s > s_max at "
              f"{first_beyond})")
        check(all(b == 0 for b in intact[first_beyond:]),
              f"bond not broken on the first step with s > s_max ({first_beyond})")
        last_bonds = meshio.read(sorted(out.glob("bonds_*.vtu"))[0])
        check(sum(len(c.data) for c in last_bonds.cells) == 1, "first bonds file has one line")

        # After the break: no force, so the speed is constant and given by the energy balance.
        m = RHO * 4.0 / 3.0 * math.pi * R**3
        m_star = m / 2.0
        Y_star = 1.0 / (2.0 * (1.0 - NU**2) / Y)
        k_n = Y_star * math.pi * (R / 2.0) ** 2 / S0
        # The bond lets go between the last step with s <= s_max and the first with s > s_max:
        # the speed after the break lies between the two energy-balance values.
        def v1(s_b):
            return math.sqrt((2 * V) ** 2 - k_n * (s_b - S0) ** 2 / m_star)

        s_b = s[first_beyond]
        v_lo, v_hi = v1(s_b), v1(s[first_beyond - 1])
        p_last = meshio.read(files[-1])
        p_mid = meshio.read(files[(first_beyond + len(files)) // 2 + 1])
        v_last = p_last.point_data["velocity"]
        v_rel = v_last[1][0] - v_last[0][0]
        # Slack: the O(dt^2) Verlet energy error before the break, (omega dt)^2 ~ 1e-4.
        check(v_lo * (1 - 1e-4) <= v_rel <= v_hi * (1 + 1e-4),
              f"relative speed after the break {v_rel} m/s, energy balance gives [{v_lo}, {v_hi}]")
        check((p_mid.point_data["velocity"] == v_last).all(), "speed changed after the break")
        check(all(abs(f) < 1e-300 for f in p_last.point_data["force"].ravel()), "force after break")
        print(f"broke at output {first_beyond}, s = {s_b:.9g} m > s_max; "
              f"v_rel after = {v_rel:.6f} m/s, energy balance [{v_lo:.6f}, {v_hi:.6f}]")


if __name__ == "__main__":
    main(test)
