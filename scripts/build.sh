#!/usr/bin/env bash
# Configures and builds fiberdem in build/ (Release, Ninja). Extra arguments go to CMake.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
vtk_dir=$(dirname "$(dpkg -L paraview-dev | grep '/vtk-config.cmake$' | head -n 1)")
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DVTK_DIR="$vtk_dir" -DPython3_EXECUTABLE=/usr/bin/python3 "$@" >/dev/null
cmake --build "$root/build" --parallel "$(nproc)"
