#!/usr/bin/env bash
# The paper's Froude collapse with the embedded DEM (docs/dem.md, "The paper's scene at 1 g"): the
# paper's 1 kg, 10 cm sphere on 39,995 1 cm glass beads (the `paper` scene), one gravity a work
# directory.
#
#   tools/paper-collapse.sh run G [WORK]     the bed at G m/s^2, then Fr 1, 0.5 and 3 at impact
#                                            points 1-3 (one point of every Fr first; POINTS and
#                                            FROUDE below change them); default
#                                            WORK ./paper-gG. A step whose JSON is there is
#                                            skipped; a bed or an impact interrupted with Ctrl-C
#                                            (each writes a checkpoint; the bed also every 10
#                                            minutes) is resumed from it. Every step's wall time
#                                            goes to WORK/wall_s.csv, a row a run.
#   tools/paper-collapse.sh table WORK...    every finished impact of these directories into
#                                            docs/figures/dem-paper-collapse.csv (whose rows of the
#                                            other gravities stay), with the model's curve, and the
#                                            figure docs/figures/dem-paper-collapse.png
#   tools/paper-collapse.sh figure           the figure again from the committed CSV files
#   tools/paper-collapse.sh summary          the committed table's means at each Fr and gravity,
#                                            against the highest gravity's (printed by table too)
#
# Settings (environment): THREADS (default 0: the idle cores), REGOLITH (default build/regolith),
# POINTS (impact points 1..POINTS, default 3), FROUDE (the list, default "1 0.5 3"),
# STAGE_TIME (each stage's cap in simulated seconds; default 2 sqrt(0.1 / G), at least 1: 2 s at
# 0.1 m/s^2, where the bed's kinetic energy is at its floor well before (docs/dem.md), scaled with
# the grain free-fall time sqrt(d / g) to 20 s at 0.001 m/s^2; 1 s at 9.81, where settling ends by
# its threshold at 0.6 s). On the 2-core machine of docs/performance.md, at 9.81 m/s^2, the bed
# takes about 2 minutes and an impact 15-30 s; at 0.1 m/s^2 the bed 41 minutes and an impact 3-4
# minutes; a run interrupted is resumed over as many sittings as it takes (docs/dem.md).
# Needs gnuplot for the figure.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
R=${REGOLITH:-"$root/build/regolith"}
fig="$root/docs/figures"
csv="$fig/dem-paper-collapse.csv"
model_csv="$fig/dem-paper-collapse-model.csv"

run() {
  local g=$1 w=${2:-$PWD/paper-g$1}
  local threads=${THREADS:-0}
  local stage=${STAGE_TIME:-$(python3 -c "import math, sys; print(max(1.0, round(2 * math.sqrt(0.1 / float(sys.argv[1])), 3)))" "$g")}
  mkdir -p "$w"
  timed() {   # name, command...: runs it, records its wall time (also when it fails)
    local t0 rc=0
    t0=$(date +%s.%N)
    "${@:2}" || rc=$?
    echo "$1,$(python3 -c "import sys; print(round($(date +%s.%N) - $t0, 1))"),$rc" >> "$w/wall_s.csv"
    return $rc
  }
  if [[ ! -s $w/prepare.json ]]; then
    # The bed is checkpointed every 10 minutes and on Ctrl-C (WORK/paper.bed.checkpoint): a run
    # interrupted, or killed, resumes from it.
    if [[ -s $w/paper.bed.checkpoint ]]; then
      timed "prepare (resumed)" "$R" dem prepare --resume "$w/paper.bed.checkpoint" --out "$w/paper.bed" \
        --threads "$threads" --quiet --format json > "$w/prepare.json.tmp" 2>> "$w/prepare.err"
    else
      timed prepare "$R" dem prepare --gravity "$g" --scene paper --seed 1 --threads "$threads" \
        --max-stage-time "$stage" --out "$w/paper.bed" --quiet --format json > "$w/prepare.json.tmp" 2> "$w/prepare.err"
    fi
    mv "$w/prepare.json.tmp" "$w/prepare.json"
  fi
  local seed fr
  for seed in $(seq 1 "${POINTS:-3}"); do
    for fr in ${FROUDE:-1 0.5 3}; do
      local tag=fr${fr}_s$seed
      [[ -s $w/imp_$tag.json ]] && continue
      if [[ -s $w/imp_$tag.checkpoint && -e $w/imp_$tag.json.tmp ]]; then   # interrupted: resume
        timed "impact $tag (resumed)" "$R" dem impact --resume "$w/imp_$tag.checkpoint" --threads "$threads" \
          --trace "$w/imp_$tag.csv" --quiet --format json > "$w/imp_$tag.json.tmp" 2>> "$w/imp_$tag.err"
      else
        timed "impact $tag" "$R" dem impact --bed "$w/paper.bed" --froude "$fr" --seed "$seed" \
          --threads "$threads" --trace "$w/imp_$tag.csv" --checkpoint "$w/imp_$tag.checkpoint" --quiet \
          --format json > "$w/imp_$tag.json.tmp" 2> "$w/imp_$tag.err"
      fi
      mv "$w/imp_$tag.json.tmp" "$w/imp_$tag.json"
    done
  done
}

table() {
  local d
  for d in "$@"; do
    [[ -s $d/prepare.json ]] && compgen -G "$d/imp_fr*_s*.json" >/dev/null || {
      echo "paper-collapse.sh: WORK = $d holds no finished run (prepare.json and imp_fr*_s*.json of 'run')" >&2
      exit 2
    }
  done
  mkdir -p "$fig"
  # Written beside and moved into place: a failure leaves the committed tables as they were.
  trap 'rm -f "$csv.tmp" "$model_csv.tmp"' EXIT
  python3 - "$csv.tmp" "$csv" "$@" <<'PY'
import csv, glob, json, os, sys
out, committed, dirs = sys.argv[1], sys.argv[2], sys.argv[3:]
columns = ("gravity_mps2,froude,impact_seed,z_stop_over_d,t_stop_scaled,status,steps,wall_s,runs,bed_beads,"
           "bed_packing_fraction,bed_simulated_s,bed_wall_s,bed_runs,bed_max_stage_time_s,bed_stages,"
           "bed_stages_at_cap,bed_last_stage_kinetic_ratio").split(",")
rows = []
for d in dirs:
    prep = json.load(open(os.path.join(d, "prepare.json")))
    # Runs of each step (a resumed run is a row of its own); one each where no log was kept.
    runs = {}
    log = os.path.join(d, "wall_s.csv")
    if os.path.exists(log):
        for line in open(log):
            name = line.rsplit(",", 2)[0].replace(" (resumed)", "")
            runs[name] = runs.get(name, 0) + 1
    # How the bed's stages ended (a report from before the record was kept leaves these empty).
    stages = prep.get("stages") or []
    capped = sum(st["ended_by"] == "time cap" for st in stages) if stages else None
    last_ke = stages[-1]["kinetic_energy_over_threshold"] if stages else None
    for f in sorted(glob.glob(os.path.join(d, "imp_fr*_s*.json"))):
        j = json.load(open(f))
        tag = os.path.basename(f)[4:-5]
        seed = int(tag.split("_s")[1])
        rows.append(dict(zip(columns, (
            j["gravity_mps2"], j["froude"], seed, j["z_stop_over_d"], j["t_stop_scaled"], j["status"], j["steps"],
            j["wall_s"], runs.get("impact " + tag, 1), prep["beads"], prep["packing_fraction"], prep["settle_time_s"],
            prep["wall_s"], prep.get("segments", 1), prep.get("max_stage_time_s"), len(stages) or None, capped,
            last_ke))))
# The committed rows of every other gravity stay: one gravity a sitting, the table grows.
given = {float(r["gravity_mps2"]) for r in rows}
if os.path.exists(committed):
    for r in csv.DictReader(open(committed)):
        if float(r["gravity_mps2"]) not in given:
            rows.append({c: r.get(c) or None for c in columns})
key = lambda r: (-float(r["gravity_mps2"]), float(r["froude"]), int(r["impact_seed"]))
with open(out, "w") as o:
    o.write(",".join(columns) + "\n")
    for r in sorted(rows, key=key):
        o.write(",".join("" if r[c] is None else str(r[c]) for c in columns) + "\n")
PY
  # The model for the same sphere on the scene's glass beads (phi 22 deg, rho_g 1500 kg/m^3, the
  # sizing's material) and with the paper's fit (f'_o 4.07 kg, h' 1.66 kg, z_1 0.4 D); in scaled
  # form it is one curve for every gravity.
  {
    echo "froude,z_stop_over_d,t_stop_vstar_scaled,z_stop_over_d_paper_fit"
    for fr in $(seq 0.1 0.1 3.5); do
      a=$("$R" predict --mass 1 --diameter 0.1 --gravity 9.81 --froude "$fr" --friction-angle 22 \
        --bulk-density 1500 --format json)
      b=$("$R" predict --mass 1 --diameter 0.1 --gravity 9.81 --froude "$fr" --f0-prime 4.07 --h-prime 1.66 \
        --z1-ratio 0.4 --format json)
      # The duration to v* < 1e-2, as the DEM's, scaled by sqrt(D / g).
      python3 -c 'import json,sys; a=json.loads(sys.argv[1]); b=json.loads(sys.argv[2]); print(a["froude"], a["z_stop_over_d"], a["t_stop_vstar"] / (0.1 / 9.81) ** 0.5, b["z_stop_over_d"], sep=",")' "$a" "$b"
    done
  } > "$model_csv.tmp"
  mv "$csv.tmp" "$csv"
  mv "$model_csv.tmp" "$model_csv"
  figure
  cat "$csv"
  summary
}

# The collapse in numbers: at each Fr and gravity the mean (sd) of the impact points, and how far
# each gravity's means stand from those at the highest gravity (the collapse is held to depth within
# 10 %, duration within 15 %).
summary() {
  python3 - "$csv" <<'PY'
import csv, statistics, sys
every = list(csv.DictReader(open(sys.argv[1])))
rows = [r for r in every if r["status"] == "stopped"]
if len(rows) < len(every):
    print(f"({len(every) - len(rows)} impacts that did not stop left out)")
gs = sorted({float(r["gravity_mps2"]) for r in rows}, reverse=True)
# Fr as the command was given it (v_c / sqrt(g D) comes back as 3.0000000000000004).
fr_of = lambda r: round(float(r["froude"]), 9)
frs = sorted({fr_of(r) for r in rows})
def stats(g, fr, col):
    v = [float(r[col]) for r in rows if float(r["gravity_mps2"]) == g and fr_of(r) == fr]
    return (statistics.mean(v), statistics.stdev(v) if len(v) > 1 else float("nan"), len(v)) if v else None
print("\n| Fr | g [m/s^2] | impacts | z_stop / D, mean (sd) | vs g = %g | t_stop / sqrt(D/g), mean (sd) | vs g = %g |" % (gs[0], gs[0]))
print("|---|---|---|---|---|---|---|")
for fr in frs:
    ref_z, ref_t = stats(gs[0], fr, "z_stop_over_d"), stats(gs[0], fr, "t_stop_scaled")
    for g in gs:
        z, t = stats(g, fr, "z_stop_over_d"), stats(g, fr, "t_stop_scaled")
        if not z: continue
        rel = lambda a, b: "" if g == gs[0] or not b else "%+.1f %%" % (100 * (a[0] / b[0] - 1))
        print("| %g | %g | %d | %.3f (%.3f) | %s | %.2f (%.2f) | %s |" % (fr, g, z[2], z[0], z[1], rel(z, ref_z), t[0], t[1], rel(t, ref_t)))
PY
}

figure() {
  command -v gnuplot >/dev/null || { echo "paper-collapse.sh: gnuplot not found (apt-get install gnuplot-nox)" >&2; exit 1; }
  # One set of points a gravity present in the table.
  local points
  points() {   # column
    python3 - "$csv" "$1" <<'PY'
import csv, sys
# Point type, size, colour, and a shift in Fr that keeps the gravities' points apart.
style = {9.81: ("7", "1.2", "#1f77b4", -0.05), 0.1: ("5", "1.0", "#d62728", 0.05), 0.001: ("9", "1.2", "#2ca02c", 0.0)}
gs = sorted({float(r["gravity_mps2"]) for r in csv.DictReader(open(sys.argv[1]))}, reverse=True)
parts = []
for g in gs:
    pt, ps, lc, dx = style.get(g, ("6", "1.0", "#7f7f7f", 0.0))
    parts.append(f'"{sys.argv[1]}" skip 1 using ($1 == {g!r} ? $2 + ({dx}) : 1/0):{sys.argv[2]} with points pt {pt} '
                 f'ps {ps} lc rgb "{lc}" title "DEM, g = {g:g} m/s^2"')
print(", ".join(parts))
PY
  }
  gnuplot <<GP
set terminal pngcairo size 1100,480 font ",11" noenhanced
set datafile separator ","
set output "$fig/dem-paper-collapse.png"
set multiplot layout 1,2 title "Embedded DEM, the paper's 1 kg, 10 cm sphere on 1 cm glass beads (39,995 beads), one point an impact, gravities shifted 0.05 in Fr"
set xlabel "Fr = v_c / sqrt(g D)"
set xrange [0:3.5]
set yrange [0:*]
set key top left
set ylabel "z_stop / D"
plot "$model_csv" skip 1 using 1:2 with lines lw 2 lc rgb "black" title "model, phi 22 deg, rho_g 1500", \
     "$model_csv" skip 1 using 1:4 with lines lw 1 dt 2 lc rgb "black" title "model, paper's fit", \
     $(points 4)
set key bottom right
set ylabel "t_stop / sqrt(D/g)  (to v* < 1e-2)"
plot "$model_csv" skip 1 using 1:3 with lines lw 2 lc rgb "black" title "model, phi 22 deg, rho_g 1500", \
     $(points 5)
unset multiplot
GP
  echo "wrote $fig/dem-paper-collapse.png"
}

case ${1:-} in
  run) shift; [[ $# -ge 1 ]] || { echo "usage: tools/paper-collapse.sh run G [WORK]" >&2; exit 2; }; run "$@" ;;
  table) shift; [[ $# -ge 1 ]] || { echo "usage: tools/paper-collapse.sh table WORK..." >&2; exit 2; }; table "$@" ;;
  figure) figure ;;
  summary) summary ;;
  *) sed -n '2,/^set -euo/{/^set -euo/!p}' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
