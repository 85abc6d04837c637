"""Helpers shared by the Python tests: run the fiberdem executable in a scratch folder."""

import csv
import subprocess
import sys
import tempfile
from pathlib import Path


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def run(exe, *args, cwd=None):
    """Runs fiberdem; returns (exit code, stdout, stderr)."""
    p = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True, cwd=cwd,
                       timeout=600)
    return p.returncode, p.stdout, p.stderr


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [{k: float(v) for k, v in r.items()} for r in rows]


def scratch():
    return tempfile.TemporaryDirectory(prefix="fiberdem-test-")


def main(test):
    """Runs test(exe, source_dir); prints a closing line and exits non-zero on failure."""
    exe, source = Path(sys.argv[1]), Path(sys.argv[2])
    try:
        test(exe, source)
    except Failure as e:
        print(f"FAILED: {e}")
        sys.exit(1)
    print("passed")
