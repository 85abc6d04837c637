#!/usr/bin/python3
"""Work-precision plot of `fiberdem verify`: error against wall time, log-log, one line per case.

Usage: plot_work_precision.py VERIFY_CSV OUT_PNG   (VERIFY_CSV as written by fiberdem verify)
"""

import csv
import math
import sys
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(csv_path, png_path):
    cases = OrderedDict()
    with open(csv_path, newline="") as f:
        for row in csv.DictReader(f):
            wall, error = float(row["wall_s"]), float(row["error"])
            if wall > 0 and error > 0 and math.isfinite(error):
                cases.setdefault(row["case"], []).append((wall, error, row["convergence"]))
    fig, ax = plt.subplots(figsize=(9, 5.5), dpi=90)
    markers = "osD^v<>ph*"
    colours = plt.get_cmap("tab20").colors
    for k, (name, points) in enumerate(cases.items()):
        points.sort()
        style = "-" if points[0][2] == "second_order" else "--"
        ax.loglog([p[0] for p in points], [p[1] for p in points], style,
                  color=colours[k % len(colours)], marker=markers[k % len(markers)],
                  markersize=4, linewidth=1.2, label=name)
    # Second order in dt is slope -2 here: the wall time of a fixed simulated time goes as 1/dt.
    walls = [p[0] for points in cases.values() for p in points]
    if walls:
        w0 = min(walls)
        ax.loglog([w0, 10 * w0], [1e-2, 1e-4], ":", color="black", linewidth=1,
                  label="slope -2 (order 2)")
    ax.set_xlabel("wall time of the time loop [s]")
    ax.set_ylabel("error against the exact reference")
    ax.set_title("fiberdem verify: error against run time (dt = fractions of the critical step)")
    ax.grid(True, which="major", alpha=0.4)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.tight_layout()
    fig.savefig(png_path)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
