#!/bin/bash
# A synthetic Froude sweep for `regolith calibrate`: the paper's fit constants (f'_o 4.07 kg,
# h' 1.66 kg, z'_1 0.4; 1 kg, 10 cm sphere) at 60 Froude numbers 0.25-10, depths from
# `regolith predict --batch` plus Gaussian noise of SIGMA diameters (fixed seed).
# Usage: tools/synthetic-sweep.sh [BUILD_DIR] [SIGMA] > sweep.csv
set -euo pipefail
build=${1:-build}
sigma=${2:-0.01}
tmp=$(mktemp)
trap 'rm -f "$tmp"' EXIT
{
  echo "mass,diameter,gravity,froude,f0_prime,h_prime,z1_ratio"
  for i in $(seq 1 60); do
    awk -v i="$i" 'BEGIN { printf "1,0.1,9.81,%.6g,4.07,1.66,0.4\n", 0.25 + (i - 1) * 9.75 / 59 }'
  done
} > "$tmp"
"$build/regolith" predict --batch "$tmp" --format csv | python3 -c '
import csv, random, sys
random.seed(2022)
sigma = float(sys.argv[1])
rows = list(csv.DictReader(sys.stdin))
print("froude,z_stop_over_d")
for r in rows:
    print("%s,%.6f" % (r["froude"], float(r["z_stop_over_d"]) + random.gauss(0.0, sigma)))
' "$sigma"
