#!/usr/bin/env bash
# Throughput of the embedded DEM against LIGGGHTS on the issue's 13,000-bead scene, both engines
# in one run, one after the other (docs/performance.md "DEM throughput", docs/dem.md "Speed"):
# a 31.5 cm container with 14.5 cm of 1 cm beads (12,917 beads, prepared once by the embedded
# DEM, seed 7), the paper's 1 kg, 10 cm sphere at 1 m/s and 9.81 m/s^2 (Fr 1.01), the same bed,
# impact point, contact law and time step (8.33 us) in both engines, 1 and 2 threads/ranks.
# Two waiting modes, each engine in both: `spin` (the defaults: OpenMP threads and Open MPI ranks
# spin while they wait, the fastest on an idle machine) and `yield` (OpenMP threads wait
# passively, Open MPI ranks yield when idle: what a shared machine needs, where a spinning waiter
# starves the other worker).
#
#   tools/dem-throughput.sh [WORK_DIR]   (default /tmp/regolith-throughput)
#
# Writes docs/figures/dem-throughput.csv. Needs build/regolith (Release), liggghts and mpirun.
# About six minutes on two cores (one of them the bed).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
R=${REGOLITH:-"$root/build/regolith"}
W=${1:-/tmp/regolith-throughput}
csv="$root/docs/figures/dem-throughput.csv"
mkdir -p "$W" "$(dirname "$csv")"
for t in liggghts mpirun python3; do
  command -v "$t" >/dev/null || { echo "dem-throughput.sh: $t not found (tools/setup.sh installs it)" >&2; exit 1; }
done
bed="$W/bed13k.bed"
[[ -f "$bed" ]] || "$R" dem prepare --gravity 9.81 --scene auto --froude-max 1 --container-diameter 0.315 \
  --bed-depth 0.145 --seed 7 --quiet --format json --out "$bed" > "$W/prepare.json"
field() { python3 -c "import json,sys; j=json.load(open('$1')); print(','.join(str(j[k]) for k in '$2'.split()))"; }
echo "mode,engine,workers,particles,steps,z_stop_m,t_stop_s,wall_s,particle_steps_per_s" > "$csv.tmp"
for mode in spin yield; do
  if [[ $mode == spin ]]; then omp=active; mca=(); else omp=passive; mca=(--mca mpi_yield_when_idle 1); fi
  for n in 1 2; do
    OMP_WAIT_POLICY=$omp "$R" dem impact --bed "$bed" --velocity 1 --seed 1 --threads "$n" --time-cap 0.1 \
      --quiet --format json > "$W/emb_${mode}_$n.json"
    "$R" dem impact --bed "$bed" --velocity 1 --seed 1 --time-cap 0.1 --engine liggghts --ranks "$n" --quiet \
      --mpirun "mpirun --allow-run-as-root --oversubscribe ${mca[*]} -np $n" --format json \
      --run-dir "$W/lig_${mode}_$n" > "$W/lig_${mode}_$n.json"
    for e in emb lig; do
      echo "$mode,$([[ $e == emb ]] && echo embedded || echo liggghts),$n,$(field "$W/${e}_${mode}_$n.json" \
        'particles steps z_stop t_stop wall_s particle_steps_per_s')" >> "$csv.tmp"
    done
  done
done
mv "$csv.tmp" "$csv"
{ echo "# $(date -u +%Y-%m-%dT%H:%MZ) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"; cat "$csv"; } | tee "$W/summary.txt"
