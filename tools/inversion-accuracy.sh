#!/usr/bin/env bash
# Interval accuracy against time for the inversion methods: builds regolith_bench (Release) if
# needed, writes docs/figures/inversion-accuracy.csv with it and draws
# docs/figures/inversion-accuracy.png (gnuplot). See docs/inversion.md.
#
#   tools/inversion-accuracy.sh [BUILD_DIR]      BUILD_DIR defaults to build-bench in the source tree
#
# Takes about 10 s of one core once built.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"$root/build-bench"}
csv="$root/docs/figures/inversion-accuracy.csv"
png="$root/docs/figures/inversion-accuracy.png"

command -v gnuplot >/dev/null || { echo "inversion-accuracy.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DREGOLITH_BUILD_TESTS=OFF
elif ! grep -q '^REGOLITH_BUILD_BENCHMARKS:BOOL=ON' "$build/CMakeCache.txt"; then
  cmake -S "$root" -B "$build" -DREGOLITH_BUILD_BENCHMARKS=ON
fi
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
[[ "$build_type" == Release ]] || echo "inversion-accuracy.sh: warning: $build is a '$build_type' build; timings assume Release" >&2
cmake --build "$build" --target regolith_bench -j"$(nproc)"

mkdir -p "$root/docs/figures"
"$build/bench/regolith_bench" --inversion-accuracy="$csv"

cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)
machine="$cpu, $(nproc) cores (shared); $(date -u +%Y-%m-%d)"
gnuplot -e "csv='$csv'; png='$png'; machine='$machine'" "$root/tools/inversion-accuracy.gp"
echo "wrote $csv and $png"
