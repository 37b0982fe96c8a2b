#!/usr/bin/env bash
# Figures of docs/dem.md from the embedded DEM (small scene, seed 2):
#   docs/figures/dem-froude-collapse.png   depth traces at Fr 1, g = 9.81 and 0.1 m/s^2, scaled
#   docs/figures/dem-sweep.png             z_stop / D against Fr, DEM at both gravities and the
#                                          forward model (regolith predict) for the same sphere
#   docs/figures/dem-paper-sweep.png       the paper's 1 kg, 10 cm sphere (auto scene, 30 cm
#                                          container, 9,471 beads) at 9.81 m/s^2 against the model
#
#   tools/dem-figures.sh [WORK_DIR]      WORK_DIR keeps beds and traces (default /tmp/regolith-dem)
#
# Needs build/regolith (Release). Takes about 15-30 minutes of one core, most of it the
# 0.1 m/s^2 bed and impacts (each lasts about ten times longer in simulated time).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
R=${REGOLITH:-"$root/build/regolith"}
W=${1:-/tmp/regolith-dem}
fig="$root/docs/figures"
mkdir -p "$W" "$fig"
command -v gnuplot >/dev/null || { echo "dem-figures.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }

for g in 9.81 0.1; do
  [[ -f "$W/small_g$g.bed" ]] || "$R" dem prepare --gravity "$g" --scene small --seed 2 --quiet --out "$W/small_g$g.bed"
  [[ -f "$W/tr_${g}_1.csv" ]] || "$R" dem impact --bed "$W/small_g$g.bed" --froude 1 --quiet \
    --trace "$W/tr_${g}_1.csv" --format json > "$W/imp_${g}_1.json"
done
[[ -f "$W/small_sweep.csv" ]] || "$R" dem sweep --froude 0:4:9 --gravity 9.81,0.1 --scene small --seed 2 \
  --quiet --out "$W/small_sweep.csv"
cp "$W/small_sweep.csv" "$fig/dem-sweep.csv"
[[ -f "$W/paper_sweep.csv" ]] || "$R" dem sweep --froude 0:3:4 --gravity 9.81 --scene auto \
  --container-diameter 0.3 --seed 3 --threads 1 --quiet --out "$W/paper_sweep.csv"
cp "$W/paper_sweep.csv" "$fig/dem-paper-sweep.csv"

# The forward model for the small scene's sphere on glass beads (phi 22 deg, rho_g 1500 kg/m^3,
# the scene sizing's material; docs/dem.md).
mass=$(sed -n 's/^# mass_kg = //p' "$W/tr_9.81_1.csv")
{
  echo "fr,z_stop_over_d"
  for fr in $(seq 0 0.1 4); do
    "$R" predict --mass "$mass" --diameter 0.04 --gravity 9.81 --froude "$fr" --friction-angle 22 \
      --bulk-density 1500 --format json |
      python3 -c 'import json,sys; j=json.load(sys.stdin); print(j["froude"], j["z_stop_over_d"], sep=",")'
  done
} > "$fig/dem-model.csv"
{
  echo "fr,z_stop_over_d"
  for fr in $(seq 0 0.1 3.5); do
    "$R" predict --mass 1 --diameter 0.1 --gravity 9.81 --froude "$fr" --friction-angle 22 \
      --bulk-density 1500 --format json |
      python3 -c 'import json,sys; j=json.load(sys.stdin); print(j["froude"], j["z_stop_over_d"], sep=",")'
  done
} > "$fig/dem-paper-model.csv"

gnuplot <<GP
set terminal pngcairo size 900,560 font ",11" noenhanced
set datafile separator ","
set output "$fig/dem-froude-collapse.png"
set title "Embedded DEM, small scene (4 cm sphere, 1 cm beads), Fr = 1: depth against scaled time"
set xlabel "t / sqrt(D/g)"
set ylabel "z / D (from first contact)"
set yrange [*:*] reverse
set key top right
plot "$W/tr_9.81_1.csv" every ::1 using (\$1/sqrt(0.04/9.81)):(\$2/0.04) with lines lw 2 title "g = 9.81 m/s^2", \
     "$W/tr_0.1_1.csv" every ::1 using (\$1/sqrt(0.04/0.1)):(\$2/0.04) with lines lw 2 dt 2 title "g = 0.1 m/s^2"
set output "$fig/dem-sweep.png"
set title "z_stop / D against Fr: embedded DEM (small scene) and the forward model"
set xlabel "Froude number"
set ylabel "z_stop / D"
set yrange [0:*] noreverse
set key top left
plot "$fig/dem-model.csv" every ::1 using 1:2 with lines lw 2 title "regolith predict (phi 22 deg, rho_g 1500)", \
     "$fig/dem-sweep.csv" every ::1 using (\$3 > 1 ? \$1 : 1/0):2 with points pt 7 ps 1.3 title "DEM, g = 9.81", \
     "$fig/dem-sweep.csv" every ::1 using (\$3 < 1 ? \$1 : 1/0):2 with points pt 5 ps 1.3 title "DEM, g = 0.1"
set output "$fig/dem-paper-sweep.png"
set title "The paper's 1 kg, 10 cm sphere at 9.81 m/s^2: embedded DEM (9,471 beads) and the forward model"
plot "$fig/dem-paper-model.csv" every ::1 using 1:2 with lines lw 2 title "regolith predict (phi 22 deg, rho_g 1500)", \
     "$fig/dem-paper-sweep.csv" every ::1 using 1:2 with points pt 7 ps 1.5 title "embedded DEM, 30 cm container"
GP
echo "wrote $fig/dem-froude-collapse.png and $fig/dem-sweep.png"
