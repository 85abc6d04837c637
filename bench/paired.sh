#!/bin/bash
# The 2-thread speed-up from paired runs: for each repetition and each fiberdem binary in turn,
# one run on 1 thread, then one on 2, back to back; prints each binary's loop times, the ratio
# of every pair and the median ratio. On a host whose speed drifts, a pair sees one state,
# while the medians of separate 1- and 2-thread runs can mix two (bench/README.md, "Results").
#
#   bench/paired.sh SCENE.toml STEPS REPEATS BINARY [BINARY ...]
#   bench/paired.sh bench/work/scenes/fiber_pile_200x20/scene.toml 5000 7 build/fiberdem
#
# Compare two builds by naming both: their runs alternate, so that both see the same drift.
set -euo pipefail
if [ $# -lt 4 ]; then
    sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'
    exit 2
fi
scene=$1 steps=$2 repeats=$3
shift 3
[ -f "$scene" ] || { echo "paired.sh: no scene file $scene" >&2; exit 2; }
for b in "$@"; do [ -x "$b" ] || { echo "paired.sh: $b is not an executable" >&2; exit 2; }; done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

loop_seconds() {  # binary threads
    "$1" run "$scene" --threads "$2" --steps "$steps" --out "$out/run" 2>&1 |
        awk '$1 == "done" { print $5 }'
}

for ((r = 1; r <= repeats; ++r)); do
    for b in "$@"; do
        t1=$(loop_seconds "$b" 1)
        t2=$(loop_seconds "$b" 2)
        echo "$b $t1 $t2"
    done
done | /usr/bin/python3 -c '
import statistics, sys
runs = {}
for line in sys.stdin:
    binary, t1, t2 = line.split()
    runs.setdefault(binary, []).append((float(t1), float(t2)))
for binary, pairs in runs.items():
    ratios = [a / b for a, b in pairs]
    print(binary)
    print("  1 thread  [s]:", " ".join("%.3f" % a for a, _ in pairs))
    print("  2 threads [s]:", " ".join("%.3f" % b for _, b in pairs))
    print("  ratios       :", " ".join("%.2f" % x for x in ratios))
    print("  median ratio %.3f (1 thread %.3f s, 2 threads %.3f s)" % (
        statistics.median(ratios), statistics.median(a for a, _ in pairs),
        statistics.median(b for _, b in pairs)))
'
