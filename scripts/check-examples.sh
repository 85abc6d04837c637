#!/usr/bin/env bash
# Runs every example in full (examples/*/scene.toml, minutes for the longest) and its check.py,
# which prints the README's figures and exits 1 when one is off. CTest runs the same checks,
# some on shortened runs (tests/python/example_check_test.py).
#     scripts/check-examples.sh [OUT]     (default: out/check-examples; build/fiberdem)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
out=${1:-out/check-examples}
failed=0
for scene in "$root"/examples/*/scene.toml; do
  name=$(basename "$(dirname "$scene")")
  echo "== $name"
  "$root/build/fiberdem" run "$scene" --out "$out/$name" -q
  if ! /usr/bin/python3 "$root/examples/$name/check.py" "$out/$name"; then
    echo "FAILED: $name"
    failed=1
  fi
done
exit $failed
