#!/usr/bin/env bash
# Installs what is missing, builds, and runs the default example scene (examples/cantilever),
# writing its VTU/PVD series to out/cantilever/. Another scene: scripts/run-example.sh NAME.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
name=${1:-cantilever}
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
"$root/build/fiberdem" run "$root/examples/$name/scene.toml" --out "$root/out/$name"
echo "Open $root/out/$name/particles.pvd and bonds.pvd in ParaView."
