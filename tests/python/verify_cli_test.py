#!/usr/bin/python3
"""`fiberdem verify` on the command line (DESIGN.md §7): the quick axial-pair cases write a CSV
whose finest rungs are within tolerance at order 2, a Markdown table and a PNG plot; the quick
stability study maps its 32 corner cells as bounded; an unknown --case exits 2 naming the
studies."""

import csv
import math
from pathlib import Path

from fiberdem_test import check, main, run, scratch


def test(exe, source):
    with scratch() as tmp:
        out = Path(tmp) / "verify"
        code, stdout, err = run(exe, "verify", "--quick", "--case", "axial_pair", "--out", out)
        check(code == 0, f"verify failed ({code}):\n{stdout}\n{err}")
        with open(out / "verify.csv", newline="") as f:
            rows = list(csv.DictReader(f))
        cases = sorted({r["case"] for r in rows})
        check(cases == ["axial_pair_D0", "axial_pair_D0.1", "axial_pair_D1", "axial_pair_D2"],
              f"cases {cases}")
        for name in cases:
            rungs = [r for r in rows if r["case"] == name]
            check(len(rungs) == 4, f"{name}: {len(rungs)} rungs")
            fractions = [float(r["fraction"]) for r in rungs]
            check(fractions == [0.5, 0.25, 0.125, 0.0625], f"{name}: ladder {fractions}")
            steps = [int(r["steps"]) for r in rungs]
            check(all(b == 2 * a for a, b in zip(steps, steps[1:])), f"{name}: steps {steps}")
            fine = rungs[-1]
            error, tol, order = float(fine["error"]), float(fine["tolerance"]), float(fine["order"])
            check(0 < error <= tol, f"{name}: error {error} above tolerance {tol}")
            check(1.8 <= order <= 2.2, f"{name}: order {order}")
            check(math.isnan(float(rungs[0]["order"])), f"{name}: first rung has an order")
        md = (out / "verify.md").read_text()
        check("| axial_pair_D0.1 |" in md and "pass" in md, "verify.md lacks the table")
        png = (out / "work_precision.png").read_bytes()
        check(png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10_000, "no work-precision PNG")

        code, stdout, err = run(exe, "verify", "--quick", "--stability", "--out", out)
        check(code == 0, f"verify --stability --quick failed ({code}):\n{stdout}\n{err}")
        check("Cells bounded and finished: 32 of 32" in stdout, f"stability map:\n{stdout}")
        check((out / "stability.csv").is_file(), "no stability.csv")

        code, _, err = run(exe, "verify", "--case", "no_such_case", "--out", out)
        check(code == 2, f"unknown case: exit {code}, expected 2")
        check("matches no study" in err and "axial_chain_N8" in err, f"message: {err}")


if __name__ == "__main__":
    main(test)
