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


def x_server_lost(stderr):
    """Whether a ParaView program under xvfb-run failed for its X server, not for its work: the
    connection lost, or the render window not made (pvbatch aborts in CreateVTKObjects). Both
    happen now and then on a busy machine; a second try on a fresh server passes."""
    return ("bad X server connection" in stderr or
            ("SIGABRT" in stderr and "vtkSMRenderViewProxy::CreateVTKObjects" in stderr))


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
