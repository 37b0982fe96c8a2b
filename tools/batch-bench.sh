#!/bin/bash
# Times `regolith predict --batch` on N random closed-form cases over the tested box (default
# 300000), CSV in and out, into a file and into /dev/null. Usage: tools/batch-bench.sh [BUILD_DIR] [N]
set -euo pipefail
build=${1:-build}
n=${2:-300000}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
awk -v n="$n" 'BEGIN {
  srand(1);
  print "mass,diameter,gravity,velocity,friction_angle,bulk_density";
  for (i = 0; i < n; i++) {
    m = 10 ^ (-1 + 3 * rand()); D = 10 ^ (-1.7 + 1.7 * rand()); g = 10 ^ (-5 + 6 * rand());
    fr = 15 * rand(); v = fr * sqrt(g * D);
    printf "%.6g,%.6g,%.6g,%.6g,%.4g,%.5g\n", m, D, g, v, 15 + 35 * rand(), 500 + 2000 * rand();
  }
}' > "$work/cases.csv"
echo "$n cases, $(du -h "$work/cases.csv" | cut -f1) of CSV; $(nproc) cores"
for target in file devnull; do
  for run in 1 2 3; do
    out=/dev/null
    [[ $target == file ]] && out=$work/out.csv
    /usr/bin/time -f "into $target: %e s wall, %U s user, %S s sys" \
      "$build/regolith" predict --batch "$work/cases.csv" --format csv > "$out"
    rm -f "$work/out.csv"
  done
done
