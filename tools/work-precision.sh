#!/usr/bin/env bash
# Work-precision chart of the Eq. 12 depth: builds regolith_bench (Release) if needed, writes
# docs/figures/work-precision.csv with it and draws docs/figures/work-precision.png (gnuplot).
#
#   tools/work-precision.sh [BUILD_DIR]      BUILD_DIR defaults to build-bench in the source tree
#
# Takes about 15 s of one core once built. See docs/performance.md.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-"$root/build-bench"}
csv="$root/docs/figures/work-precision.csv"
png="$root/docs/figures/work-precision.png"

command -v gnuplot >/dev/null || { echo "work-precision.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }

if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DREGOLITH_BUILD_TESTS=OFF
elif ! grep -q '^REGOLITH_BUILD_BENCHMARKS:BOOL=ON' "$build/CMakeCache.txt"; then
  cmake -S "$root" -B "$build" -DREGOLITH_BUILD_BENCHMARKS=ON
fi
build_type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
[[ "$build_type" == Release ]] || echo "work-precision.sh: warning: $build is a '$build_type' build; timings assume Release" >&2
cmake --build "$build" --target regolith_bench -j"$(nproc)"

mkdir -p "$root/docs/figures"
"$build/bench/regolith_bench" --work-precision="$csv"

cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)
machine="$cpu, $(nproc) cores; $(date -u +%Y-%m-%d)"
gnuplot -e "csv='$csv'; png='$png'; machine='$machine'" "$root/tools/work-precision.gp"
echo "wrote $csv and $png"
