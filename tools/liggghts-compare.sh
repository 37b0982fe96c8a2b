#!/usr/bin/env bash
# The embedded DEM against LIGGGHTS on one scene (docs/dem.md, "LIGGGHTS bridge"):
#   docs/figures/dem-liggghts-traces.png   depth traces of the same impact (1 m/s, 1 g) in both
#                                          engines, without and with rolling friction (0.1)
#   docs/figures/dem-liggghts.csv          z_stop, t_stop and throughput of every run
# The scene: the small scene's 4 cm sphere in a 14 cm container with 7 cm of beads (1,232 beads),
# beds prepared by the embedded DEM (seed 5); throughput of both engines at 1 and 2 threads/ranks
# measured in the same run, one after the other. On a shared machine a spinning waiter starves
# the other worker: Open MPI ranks yield when idle (the embedded engine's threads do by default).
#
#   tools/liggghts-compare.sh [WORK_DIR]   (default /tmp/regolith-liggghts)
#
# Needs build/regolith (Release), liggghts, mpirun and gnuplot. A few minutes on two cores.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
R=${REGOLITH:-"$root/build/regolith"}
W=${1:-/tmp/regolith-liggghts}
fig="$root/docs/figures"
mkdir -p "$W" "$fig"
for t in liggghts mpirun gnuplot python3; do
  command -v "$t" >/dev/null || { echo "liggghts-compare.sh: $t not found (tools/setup.sh installs it)" >&2; exit 1; }
done
scene=(--scene small --container-diameter 0.14 --bed-depth 0.07 --seed 5 --quiet)
csv="$fig/dem-liggghts.csv"
echo "rolling_friction,engine,workers,z_stop_m,t_stop_s,particles,steps,wall_s,particle_steps_per_s" > "$csv"
field() { python3 -c "import json,sys; j=json.load(open('$1')); print(','.join(str(j[k]) for k in '$2'.split()))"; }
for mu in 0 0.1; do
  bed="$W/bed_mu$mu.bed"
  [[ -f "$bed" ]] || "$R" dem prepare --gravity 9.81 "${scene[@]}" --rolling-friction "$mu" --out "$bed" > /dev/null
  for n in 1 2; do
    "$R" dem impact --bed "$bed" --velocity 1 --seed 1 --threads "$n" --quiet --format json \
      --trace "$W/emb_mu${mu}_$n.csv" > "$W/emb_mu${mu}_$n.json"
    "$R" dem impact --bed "$bed" --velocity 1 --seed 1 --engine liggghts --ranks "$n" --quiet \
      --mpirun "mpirun --allow-run-as-root --oversubscribe --mca mpi_yield_when_idle 1 -np $n" --format json \
      --run-dir "$W/lig_mu${mu}_$n" --trace "$W/lig_mu${mu}_$n.csv" > "$W/lig_mu${mu}_$n.json"
    for e in emb lig; do
      echo "$mu,$([[ $e == emb ]] && echo embedded || echo liggghts),$n,$(field "$W/${e}_mu${mu}_$n.json" \
        'z_stop t_stop particles steps wall_s particle_steps_per_s')" >> "$csv"
    done
  done
done
cat "$csv"
gnuplot <<GP
set terminal pngcairo size 1000,420 font ",10"
set output "$fig/dem-liggghts-traces.png"
set datafile separator ","
set multiplot layout 1,2 title "Same bed, same impact (4 cm sphere, 1 m/s, 9.81 m s^{-2}, 1,232 beads): embedded DEM vs LIGGGHTS 3.8"
set xlabel "t [s]"; set ylabel "z below first contact [mm]"; set yrange [*:*] reverse; set key top right
set title "no rolling friction"
plot "$W/emb_mu0_1.csv" every ::1 using 1:(\$2*1000) with lines lw 2 title "embedded", \
     "$W/lig_mu0_1.csv" every ::1 using 1:(\$2*1000) with lines lw 2 dt 2 title "LIGGGHTS"
set title "rolling friction 0.1 (cdt in both engines)"
plot "$W/emb_mu0.1_1.csv" every ::1 using 1:(\$2*1000) with lines lw 2 title "embedded", \
     "$W/lig_mu0.1_1.csv" every ::1 using 1:(\$2*1000) with lines lw 2 dt 2 title "LIGGGHTS"
unset multiplot
GP
echo "wrote $fig/dem-liggghts-traces.png and $csv"
