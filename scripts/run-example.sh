#!/usr/bin/env bash
# Installs what is missing, builds, and runs the default example scene (examples/cantilever),
# writing its VTU/PVD series to out/cantilever/. Another scene: scripts/run-example.sh NAME.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
name=${1:-cantilever}
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
# --overwrite: a second call replaces the earlier run of the example.
"$root/build/fiberdem" run "$root/examples/$name/scene.toml" --out "$root/out/$name" --overwrite
echo "Open $root/out/$name/particles.pvd and bonds.pvd in ParaView."
