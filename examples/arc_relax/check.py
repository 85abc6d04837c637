#!/usr/bin/python3
"""The end-to-end distances of examples/arc_relax (README.md): the `off` fiber (fiber 0)
straightens to 47 spacings, 0.047 m; the `on` fiber (fiber 1) keeps its chord from the first
output to the last.

    examples/arc_relax/check.py OUT      (OUT from: build/fiberdem run examples/arc_relax/scene.toml --out OUT)

Exits 1 when a figure is off by more than its tolerance."""

import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import meshio
import numpy as np

STRAIGHT = 47 * 1.0e-3   # m: 47 bonds of rest length 1 mm in a line
STRAIGHT_TOLERANCE = 1e-6  # m: the run ends at rest (measured 0.047000 m)
KEPT_TOLERANCE = 1e-9      # m: the `on` fiber starts at rest in its rest shape


def end_to_end(m, fiber):
    x = m.points[m.point_data["fiber_id"].ravel() == fiber]
    return float(np.linalg.norm(x[-1] - x[0]))


def main(out):
    out = Path(out)
    series = [(float(d.get("timestep")), d.get("file"))
              for d in ET.parse(out / "particles.pvd").getroot().iter("DataSet")]
    first, last = meshio.read(out / series[0][1]), meshio.read(out / series[-1][1])
    off, on0, on = end_to_end(last, 0), end_to_end(first, 1), end_to_end(last, 1)
    print(f"at t = {series[-1][0]:.3f} s: off {off:.6f} m (straight: {STRAIGHT:.6f} m), "
          f"on {on:.6f} m (inserted: {on0:.6f} m, change {on - on0:.1e} m)")
    return abs(off - STRAIGHT) <= STRAIGHT_TOLERANCE and abs(on - on0) <= KEPT_TOLERANCE


if __name__ == "__main__":
    sys.exit(0 if main(sys.argv[1]) else 1)
