#!/bin/bash
# The chart of docs/telemetry.md "What a better accelerometer buys": the median width of the
# friction angle's 68 % interval (depth alone, speed given to 1 %, 1 g, Fr 0.5-6) against the
# accelerometer's sample rate, one curve per noise level, from
# `regolith sbc --from-trace --width-table --format csv`. Writes docs/figures/telemetry-width.csv
# and docs/figures/telemetry-width.png (or into OUT_DIR).
# Usage: tools/telemetry-width-chart.sh [BUILD_DIR] [DRAWS] [OUT_DIR]   (build/, 40, docs/figures)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
draws=${2:-40}
out=${3:-$root/docs/figures}
command -v gnuplot >/dev/null || { echo "telemetry-width-chart.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }
csv=$out/telemetry-width.csv
# Both files are written beside their targets and moved into place together at the end: a
# failed run leaves neither a half-written file nor a staged one.
trap 'rm -f "$csv.tmp" "$out/telemetry-width.png.tmp"' EXIT
"$build/regolith" sbc --from-trace --width-table --draws "$draws" --seed 100 --format csv --quiet >"$csv.tmp"
gnuplot <<GP
set terminal pngcairo size 900,600 font ",11"
set output "$out/telemetry-width.png.tmp"
set datafile separator ","
set key top right title "trace noise (of the peak)"
set logscale xy
set xlabel "sample rate [kHz]"
set ylabel "median width of the 68 % interval [deg]"
set title "Friction angle from the depth alone: 1 kg, 10 cm sphere, Fr 0.5-6, 1 g, speed given to 1 %, $draws draws a point"
set xtics (2.5, 5, 10, 20)
set xrange [2:25]
set yrange [0.05:1.2]
set grid
plot for [nz in "0.005 0.01 0.02 0.03"] "$csv.tmp" every ::1 using (\$1 == nz ? \$2 / 1e3 : 1/0):4 \
     with linespoints lw 2 pt 7 title sprintf("%g %%", 100 * nz)
GP
mv "$out/telemetry-width.png.tmp" "$out/telemetry-width.png"
mv "$csv.tmp" "$csv"
echo "wrote $csv and $out/telemetry-width.png"
