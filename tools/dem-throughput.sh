#!/usr/bin/env bash
# Throughput of the embedded DEM against LIGGGHTS, both engines in one run, one after the other
# (docs/performance.md "The embedded DEM against LIGGGHTS", docs/dem.md "Threads and a shared
# machine"), on two scenes:
#   13k  a 31.5 cm container with 14.5 cm of 1 cm beads (12,917 beads, seed 7);
#   7k   the auto scene for Fr <= 1 (7,331 beads, seed 7);
# both prepared once by the embedded DEM; the paper's 1 kg, 10 cm sphere at 1 m/s and 9.81 m/s^2
# (Fr 1.01), the same bed, impact point, contact law and time step (8.33 us) in both engines, 1 and
# 2 workers, a 0.1 s impact (capped).
# Each scene on an idle machine and beside one other busy process (a shell loop, the same for both
# engines: what a laptop or a shared node has). The embedded engine runs with its defaults;
# LIGGGHTS with Open MPI's default (ranks spin while they wait) and with `mpi_yield_when_idle 1`
# (they yield): the better of the two is the fair comparison on a busy machine.
# REGOLITH_COMPARE=BINARY measures another regolith build beside it (an earlier commit's).
#
#   tools/dem-throughput.sh [WORK_DIR]   (default /tmp/regolith-throughput)
#
# Writes docs/figures/dem-throughput.csv. Needs build/regolith (Release), liggghts and mpirun.
# About twenty minutes on two cores (two of them preparing the beds, once).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
R=${REGOLITH:-"$root/build/regolith"}
C=${REGOLITH_COMPARE:-}
W=${1:-/tmp/regolith-throughput}
csv="$root/docs/figures/dem-throughput.csv"
mkdir -p "$W" "$(dirname "$csv")"
for t in liggghts mpirun python3; do
  command -v "$t" >/dev/null || { echo "dem-throughput.sh: $t not found (tools/setup.sh installs it)" >&2; exit 1; }
done
declare -A prepare=(
  [13k]="--scene auto --froude-max 1 --container-diameter 0.315 --bed-depth 0.145 --seed 7"
  [7k]="--scene auto --froude-max 1 --seed 7")
for scene in 13k 7k; do
  # shellcheck disable=SC2086
  [[ -f "$W/bed$scene.bed" ]] || "$R" dem prepare --gravity 9.81 ${prepare[$scene]} --quiet --format json \
    --out "$W/bed$scene.bed" > "$W/prepare$scene.json"
done
field() { python3 -c "import json,sys; j=json.load(open('$1')); print(','.join(str(j[k]) for k in '$2'.split()))"; }
busy_pid=""
stop_busy() { [[ -n $busy_pid ]] && kill "$busy_pid" 2>/dev/null; wait "$busy_pid" 2>/dev/null || true; busy_pid=""; }
trap stop_busy EXIT
echo "scene,load,engine,workers,particles,steps,z_stop_m,t_stop_s,wall_s,particle_steps_per_s" > "$csv.tmp"
row() {   # scene load engine workers json
  echo "$1,$2,$3,$4,$(field "$5" 'particles steps z_stop t_stop wall_s particle_steps_per_s')" >> "$csv.tmp"
}
for scene in 13k 7k; do
  bed="$W/bed$scene.bed"
  for load in idle busy; do
    if [[ $load == busy ]]; then
      sh -c 'while :; do :; done' &
      busy_pid=$!
    fi
    for n in 1 2; do
      tag="${scene}_${load}_$n"
      "$R" dem impact --bed "$bed" --velocity 1 --seed 1 --threads "$n" --time-cap 0.1 --quiet --format json \
        > "$W/emb_$tag.json"
      row "$scene" "$load" embedded "$n" "$W/emb_$tag.json"
      if [[ -n $C ]]; then
        "$C" dem impact --bed "$bed" --velocity 1 --seed 1 --threads "$n" --time-cap 0.1 --quiet --format json \
          > "$W/cmp_$tag.json"
        row "$scene" "$load" embedded-compare "$n" "$W/cmp_$tag.json"
      fi
      for wait in spin yield; do
        mca=""
        [[ $wait == yield ]] && mca="--mca mpi_yield_when_idle 1"
        "$R" dem impact --bed "$bed" --velocity 1 --seed 1 --time-cap 0.1 --engine liggghts --ranks "$n" --quiet \
          --mpirun "mpirun --allow-run-as-root --oversubscribe $mca -np $n" --format json \
          --run-dir "$W/lig_${wait}_$tag" > "$W/lig_${wait}_$tag.json"
        row "$scene" "$load" "liggghts-$wait" "$n" "$W/lig_${wait}_$tag.json"
      done
    done
    stop_busy
  done
done
mv "$csv.tmp" "$csv"
{ echo "# $(date -u +%Y-%m-%dT%H:%MZ) $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"; cat "$csv"; } | tee "$W/summary.txt"
