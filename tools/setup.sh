#!/bin/bash
# Installs regolith's build dependencies (Debian 12 packages only) and builds it in Release mode
# into build/ (or $1). Run as root on a fresh machine; safe to rerun.
set -euo pipefail
build_dir=${1:-build}
packages=(
  cmake g++ make dpkg-dev file                # dpkg-dev, file: cpack -G DEB's dpkg-shlibdeps
  libboost-dev libboost-program-options-dev   # Odeint, Math, Multiprecision; the CLI
  libeigen3-dev libceres-dev libnlopt-dev libnlopt-cxx-dev
  nlohmann-json3-dev
  libtoml11-dev                               # mission-case and constants files (TOML)
  libgtest-dev libbenchmark-dev
  gnuplot-nox                                 # figures (docs/, tools/work-precision.sh)
  python3-emcee python3-scipy                 # bench/emcee_crosscheck.py (peer sampler)
  pybind11-dev python3-dev python3-numpy       # the Python module (python/)
  python3-pytest                              # its tests
  python3-matplotlib                          # docs/python.md, run as a test
  liggghts openmpi-bin                        # DEM engine bridge (docs/dem.md, LIGGGHTS bridge): ~1.4 GB
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build_dir" -j"$(nproc)"
