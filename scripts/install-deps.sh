#!/usr/bin/env bash
# Installs the Debian 12 packages that fiberdem needs to build, test and render, if missing.
# Idempotent: does nothing (and needs no network) when everything is there.
#   --bench  also LAMMPS, the reference of the benchmark (bench/README.md)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libcli11-dev catch2 libtomlplusplus-dev
  libgmsh-dev gmsh
  paraview-dev paraview python3-paraview
  python3-meshio python3-numpy python3-matplotlib
  nlohmann-json3-dev zlib1g-dev
  xvfb xauth
)
if [ "${1:-}" = "--bench" ]; then packages+=(lammps); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
