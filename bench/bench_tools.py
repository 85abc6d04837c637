"""What the benchmark driver (bench/run.py) shares: the repository paths, running a child with its
own peak RSS, argument parsers and table formatting."""

import argparse
import datetime
import hashlib
import math
import os
import re
import signal
import statistics
import subprocess
import sys
from pathlib import Path


REPO = Path(__file__).resolve().parent.parent
BENCH = REPO / "bench"


class BenchError(Exception):
    pass


def log(msg):
    print(msg, file=sys.stderr, flush=True)


# --- running a child with its own rusage ----------------------------------------------------------

def spawn(cmd, stdout_path, stderr_path, env=None, cwd=None):
    """Runs cmd to completion; returns (exit code, peak RSS in KiB).

    os.wait4 gives the rusage of exactly this child: RUSAGE_CHILDREN only grows as the maximum over
    all children waited for so far, so it cannot tell a small run after a large one."""
    with open(stdout_path, "wb") as out, open(stderr_path, "wb") as err:
        pid = os.fork()
        if pid == 0:  # the child: redirect, chdir, exec; never return into Python
            try:
                os.dup2(out.fileno(), 1)
                os.dup2(err.fileno(), 2)
                if cwd is not None:
                    os.chdir(cwd)
                os.execvpe(cmd[0], cmd, env if env is not None else os.environ)
            except BaseException as e:  # report any exec failure, then leave
                os.write(2, f"exec {cmd[0]}: {e}\n".encode())
            os._exit(127)
    _, status, usage = os.wait4(pid, 0)
    return os.waitstatus_to_exitcode(status), usage.ru_maxrss


def describe_exit(code):
    if code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exit code {code}"


def tail(path, lines=15):
    try:
        text = Path(path).read_text(errors="replace").splitlines()
    except OSError:
        return ""
    return "\n".join("    " + l for l in text[-lines:])


def run_checked(what, cmd, rundir, env=None, cwd=None):
    rundir.mkdir(parents=True, exist_ok=True)
    so, se = rundir / "stdout.txt", rundir / "stderr.txt"
    code, rss = spawn(cmd, so, se, env=env, cwd=cwd)
    if code != 0:
        raise BenchError(f"{what} failed ({describe_exit(code)}):\n  {' '.join(map(str, cmd))}\n"
                         f"  last lines of {se}:\n{tail(se)}\n  last lines of {so}:\n{tail(so)}")
    return rss


# --- helpers -----------------------------------------------------------------------------------------

def parse_size(s):
    m = re.fullmatch(r"\s*(\d+)\s*[xX]\s*(\d+)\s*", s)
    if not m or int(m.group(1)) < 1 or int(m.group(2)) < 2:
        raise argparse.ArgumentTypeError(f"size {s!r}: expected NFxNS (fibers x spheres per fiber, "
                                          "NS >= 2), e.g. 200x20")
    return int(m.group(1)), int(m.group(2))


def csv_list(conv):
    def parse(s):
        try:
            return [conv(x) for x in s.split(",") if x.strip()]
        except (ValueError, argparse.ArgumentTypeError) as e:
            raise argparse.ArgumentTypeError(str(e))
    return parse


def positive_int(s):
    v = int(s)
    if v < 1:
        raise argparse.ArgumentTypeError(f"{s}: must be >= 1")
    return v


def size_name(size):
    return f"{size[0]}x{size[1]}"


def finite_positive(x):
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def sha(path):
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def fmt(x, kind="g"):
    """Formats a table cell; None (a key the binary did not report) prints as '-'."""
    if x is None:
        return "-"
    if kind == "int":
        return f"{int(round(x)):,}"
    if kind == "sci":
        return f"{x:.3g}" if abs(x) < 1e4 else f"{x:.3e}".replace("e+0", "e").replace("e+", "e")
    if kind == "pct":
        return f"{100 * x:.1f} %"
    if kind == "f2":
        return f"{x:.2f}"
    if kind == "f1":
        return f"{x:.1f}"
    if kind == "s":
        return f"{x:.4g}"
    return f"{x:.3g}"


def md_table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def machine_info():
    info = {"date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
            "cores": os.cpu_count()}
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name:"):
                info["cpu"] = line.split(":", 1)[1].strip()
    except OSError:
        pass
    info["load_average_start"] = list(os.getloadavg())
    return info
