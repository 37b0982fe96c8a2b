#!/bin/bash
# The worked example of docs/telemetry.md: a synthetic 10 kHz accelerometer trace of the paper's
# 1 kg, 10 cm sphere at 3 m/s into a 30 deg, 1190 kg/m^3 bed at 1 g, measured and inverted;
# writes docs/figures/telemetry-example.csv and docs/figures/telemetry-example.png.
# Usage: tools/telemetry-example.sh [BUILD_DIR]   (default build/)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
command -v gnuplot >/dev/null || { echo "telemetry-example.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }
csv=$root/docs/figures/telemetry-example.csv
"$build/tests/synthetic_trace" "$csv" 9.81 3 30 1190 42
"$build/regolith" telemetry "$csv" --columns time,acc --time-unit s --accel-unit g \
  --signal specific-force --positive up --gravity 9.81 --diameter 0.1 \
  --plot "$root/docs/figures/telemetry-example.png" \
  --invert --solve-for friction-angle --mass 1 --bulk-density 1190 --bulk-density-sigma 100 --no-duration
