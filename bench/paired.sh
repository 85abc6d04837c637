#!/bin/bash
# The 2-thread speed-up from paired runs: for each repetition and each fiberdem binary in turn,
# one run on 1 thread pinned to each of the first two cores the process may use, then one on 2
# threads, back to back. On a host whose speed drifts, a set of runs sees one state, while the
# medians of separate 1- and 2-thread runs can mix two (bench/README.md, "Results").
#
#   bench/paired.sh SCENE.toml STEPS REPEATS BINARY [BINARY ...]
#   bench/paired.sh bench/work/scenes/fiber_pile_200x20/scene.toml 5000 7 build/fiberdem
#
# Prints, per binary, the loop seconds of every run and the medians of:
#   speed-up  2 threads against 1 thread on the faster core of that set (the figure);
#   bound     what the two cores can give together against the faster one, 1 + t_fast / t_slow:
#             2 when the cores are equal, less when a virtual core shares its physical one;
#   use       speed-up / bound, the share of the two cores' joint speed the 2-thread run gets.
# Compare two builds by naming both: their runs alternate, so that both see the same drift.
# With one core allowed, both 1-thread runs take it (the bound is then about 2 by construction).
set -euo pipefail
if [ $# -lt 4 ]; then
    sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
scene=$1 steps=$2 repeats=$3
shift 3
[ -f "$scene" ] || { echo "paired.sh: no scene file $scene" >&2; exit 2; }
for b in "$@"; do [ -x "$b" ] || { echo "paired.sh: $b is not an executable" >&2; exit 2; }; done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# The first two cores of this process's affinity (one twice when only one is allowed).
read -r core_a core_b < <(/usr/bin/python3 -c '
import os
c = sorted(os.sched_getaffinity(0))
print(c[0], c[1] if len(c) > 1 else c[0])')

loop_seconds() {  # binary threads [core]
    local pin=()
    [ $# -gt 2 ] && pin=(taskset -c "$3")
    # A new folder each time: fiberdem refuses to write into an earlier run's (the binaries
    # compared may predate --overwrite).
    rm -rf "$out/run"
    "${pin[@]}" "$1" run "$scene" --threads "$2" --steps "$steps" --out "$out/run" 2>&1 |
        awk '$1 == "done" { print $5 }'
}

for ((r = 1; r <= repeats; ++r)); do
    for b in "$@"; do
        ta=$(loop_seconds "$b" 1 "$core_a")
        tb=$(loop_seconds "$b" 1 "$core_b")
        t2=$(loop_seconds "$b" 2)
        echo "$b $ta $tb $t2"
    done
done | /usr/bin/python3 -c '
import statistics, sys
core_a, core_b = sys.argv[1:3]
runs = {}
for line in sys.stdin:
    binary, ta, tb, t2 = line.split()
    runs.setdefault(binary, []).append((float(ta), float(tb), float(t2)))
med = statistics.median
for binary, sets in runs.items():
    fast = [min(a, b) for a, b, _ in sets]
    slow = [max(a, b) for a, b, _ in sets]
    speedup = [f / t2 for f, (_, _, t2) in zip(fast, sets)]
    bound = [1 + f / s for f, s in zip(fast, slow)]
    use = [x / y for x, y in zip(speedup, bound)]
    row = lambda name, xs, f: print("  %-22s" % name, " ".join(f % x for x in xs))
    print(binary)
    row("1 thread, core %s [s]:" % core_a, [a for a, _, _ in sets], "%.3f")
    row("1 thread, core %s [s]:" % core_b, [b for _, b, _ in sets], "%.3f")
    row("2 threads [s]:", [t2 for _, _, t2 in sets], "%.3f")
    row("speed-up:", speedup, "%.2f")
    row("bound:", bound, "%.2f")
    print("  median speed-up %.3f, bound %.3f, use %.3f (1 thread %.3f s on the faster core, "
          "%.3f s on the slower, 2 threads %.3f s)" % (med(speedup), med(bound), med(use),
          med(fast), med(slow), med(t2 for _, _, t2 in sets)))
' "$core_a" "$core_b"
