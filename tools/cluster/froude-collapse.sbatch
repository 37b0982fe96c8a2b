#!/usr/bin/env bash
# The Froude collapse at one gravity through the LIGGGHTS bridge, as one batch job for a
# Slurm-like scheduler (docs/dem.md, "A batch job on a cluster"): prepare the bed at gravity G
# with LIGGGHTS on N ranks, then one impact of the scene's sphere per Froude number and impact
# point, and a table of z_stop/D and t_stop/sqrt(D/g) against Fr.
#
#   sbatch --ntasks=16 --export=ALL,G=0.1 tools/cluster/froude-collapse.sbatch
#   G=9.81 SCENE=auto FROUDE=1 POINTS=1 NTASKS=2 bash tools/cluster/froude-collapse.sbatch   # here
#
# Settings (environment): G [m/s^2] (required), SCENE (paper: the paper's 45 cm container with
# 22 cm of 1 cm beads and its 1 kg, 10 cm sphere; or auto), FROUDE (list, default "0.5 1 3"),
# POINTS (impact points per Froude number, default 3), STAGE_TIME (each settling stage's cap in
# simulated seconds, default 2 sqrt(0.1 / G) and at least 1: 2 s at 0.1 m/s^2, 20 s at 0.001, as
# tools/paper-collapse.sh and docs/dem.md), WORK (default ./collapse-gG), REGOLITH
# (the binary, default regolith on PATH). Under Slurm the ranks are the job's (srun); elsewhere
# NTASKS ranks (default 2) through mpirun. A step already done (its output present) is skipped,
# so a job that ran out of time resumes where it stopped when submitted again.
#SBATCH --job-name=regolith-collapse
#SBATCH --ntasks=16
#SBATCH --time=48:00:00
#SBATCH --output=regolith-collapse-%j.log
set -euo pipefail

: "${G:?set G, the gravity in m/s^2 (0.1, 0.001, ...)}"
SCENE=${SCENE:-paper}
FROUDE=${FROUDE:-"0.5 1 3"}
POINTS=${POINTS:-3}
# The rule of tools/paper-collapse.sh, written here again: this job script runs on its own.
STAGE_TIME=${STAGE_TIME:-$(python3 -c "import math, sys; print(max(1.0, round(2 * math.sqrt(0.1 / float(sys.argv[1])), 3)))" "$G")}
W=${WORK:-$PWD/collapse-g$G}
R=${REGOLITH:-regolith}
if [[ -n ${SLURM_JOB_ID:-} ]] && command -v srun >/dev/null; then
  N=${SLURM_NTASKS:-1}
  launch="srun -n $N"
else
  N=${NTASKS:-2}
  launch="mpirun --allow-run-as-root --oversubscribe -np $N"
fi
mkdir -p "$W"
log() { echo "$(date -u +%H:%M:%S) $*"; }
timed() {   # name, command...: runs it and records its wall time
  local t0=$SECONDS
  "${@:2}"
  echo "$1,$((SECONDS - t0))" >> "$W/wall_s.csv"
}

sizing=()   # the auto scene is sized for the largest Froude number asked
[[ $SCENE == auto ]] && sizing=(--froude-max "$(printf '%s\n' $FROUDE | sort -g | tail -1)")
bed="$W/bed.bed"
if [[ ! -f $bed ]]; then
  log "preparing the $SCENE bed at g = $G m/s^2 on $N ranks"
  timed prepare "$R" dem prepare --engine liggghts --scene "$SCENE" "${sizing[@]}" --gravity "$G" \
    --max-stage-time "$STAGE_TIME" --ranks "$N" --mpirun "$launch" --run-dir "$W/prepare" --quiet \
    --format json --out "$bed" > "$W/prepare.json"
fi
for fr in $FROUDE; do
  for point in $(seq 1 "$POINTS"); do
    run="fr${fr}_p$point"
    [[ -f "$W/$run.json" ]] && continue
    log "impact Fr $fr, point $point"
    timed "$run" "$R" dem impact --bed "$bed" --froude "$fr" --seed "$point" --engine liggghts --ranks "$N" \
      --mpirun "$launch" --run-dir "$W/$run" --trace "$W/$run.csv" --quiet --format json > "$W/$run.json.tmp"
    mv "$W/$run.json.tmp" "$W/$run.json"
  done
done
python3 - "$W" <<'PY'
import glob, json, os, sys
w = sys.argv[1]
rows = []
for f in sorted(glob.glob(os.path.join(w, "fr*_p*.json"))):
    j = json.load(open(f))
    rows.append((j["froude"], os.path.basename(f)[:-5], j["gravity_mps2"], j["z_stop_over_d"], j["t_stop_scaled"], j["status"]))
with open(os.path.join(w, "collapse.csv"), "w") as out:
    out.write("froude,run,gravity_mps2,z_stop_over_d,t_stop_scaled,status\n")
    for r in sorted(rows):
        out.write(",".join("" if v is None else str(v) for v in r) + "\n")
print(open(os.path.join(w, "collapse.csv")).read(), end="")
PY
log "done: $W/collapse.csv, wall times in $W/wall_s.csv"
