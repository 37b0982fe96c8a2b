#!/usr/bin/env bash
# The effect of the assumed contact parameters on depth (docs/dem.md, "Sensitivity"): the small
# scene's bed (776 beads) prepared again with one parameter changed for every pair, then the same
# impacts (9.81 m/s^2, Fr 1, impact seeds 1-3) on each. Writes docs/figures/dem-sensitivity.csv
# (one row per variant: packing fraction, mean and spread of z_stop / D, mean t_stop, a_peak).
#
#   tools/dem-sensitivity.sh [WORK_DIR]   (default /tmp/regolith-sensitivity)
#
# Needs build/regolith (Release). A few minutes on two cores.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
R=${REGOLITH:-"$root/build/regolith"}
W=${1:-/tmp/regolith-sensitivity}
csv="$root/docs/figures/dem-sensitivity.csv"
mkdir -p "$W"
variants=("defaults|" "e 0.3|--restitution 0.3" "e 0.8|--restitution 0.8" "mu 0.3|--friction 0.3"
          "mu 0.7|--friction 0.7" "mu_r 0.05|--rolling-friction 0.05" "mu_r 0.2|--rolling-friction 0.2"
          "E 2e8 Pa|--youngs-modulus 2e8")
echo "variant,packing_fraction,z_stop_over_d_mean,z_stop_over_d_min,z_stop_over_d_max,t_stop_scaled_mean,a_peak_mean_mps2" > "$csv.tmp"
for v in "${variants[@]}"; do
  name=${v%%|*}; flags=${v#*|}; tag=${name// /_}
  # shellcheck disable=SC2086
  "$R" dem prepare --gravity 9.81 --scene small --seed 2 --quiet --format json $flags --out "$W/$tag.bed" > "$W/$tag.json"
  for s in 1 2 3; do
    "$R" dem impact --bed "$W/$tag.bed" --froude 1 --seed "$s" --quiet --format json > "$W/${tag}_$s.json"
  done
  python3 - "$W" "$tag" "$name" >> "$csv.tmp" <<'PY'
import json, sys
w, tag, name = sys.argv[1:]
bed = json.load(open(f"{w}/{tag}.json"))
runs = [json.load(open(f"{w}/{tag}_{s}.json")) for s in (1, 2, 3)]
z = [r["z_stop_over_d"] for r in runs if r["z_stop_over_d"] is not None]
t = [r["t_stop_scaled"] for r in runs if r["t_stop_scaled"] is not None]
a = [r["a_peak"] for r in runs if r["a_peak"] is not None]
mean = lambda x: sum(x) / len(x) if x else float("inf")
print(f'{name},{bed["packing_fraction"]:.3f},{mean(z):.3f},{min(z):.3f},{max(z):.3f},{mean(t):.2f},{mean(a):.0f}')
PY
done
mv "$csv.tmp" "$csv"
cat "$csv"
