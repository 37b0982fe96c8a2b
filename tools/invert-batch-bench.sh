#!/bin/bash
# Times `regolith invert --batch` at 1 and 2 threads (docs/performance.md "Batch inversions"): the
# paper's 1 kg, 10 cm sphere on Phobos (0.006 m/s^2), friction angle with 1400 kg/m^3 known, on
# five paths: the depth alone; the depth with the speed to 5 %; the depth and the duration with
# the speed to 5 %; both parameters from the depth and the duration (speed known); sites of 10
# impacts, each a depth with the speed to 5 %. The truths (15-50 deg, 0.05-0.24 m/s: Fr 2-9.8)
# are drawn once and their depths and durations made by `regolith predict --batch`; the output
# at 1 and 2 threads is compared byte for byte.
# Usage: tools/invert-batch-bench.sh [BUILD_DIR] [ROWS_DEPTH] [ROWS_SPEED] [ROWS_DURATION]
#        [ROWS_BOTH] [SITES_OF_10]
set -euo pipefail
build=${1:-build}
rows=("${2:-2000}" "${3:-400}" "${4:-100}" "${5:-4}" "${6:-20}")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
max=${rows[0]}
for r in "${rows[@]}"; do ((r > max)) && max=$r; done
((10 * rows[4] > max)) && max=$((10 * rows[4]))
awk -v n="$max" 'BEGIN {
  srand(7);
  print "id,mass,diameter,gravity,velocity,friction_angle,bulk_density";
  for (i = 0; i < n; i++) printf "%d,1,0.1,0.006,%.6g,%.6g,1400\n", i, 0.05 + 0.19 * rand(), 15 + 35 * rand();
}' > "$work/truth.csv"
"$build/regolith" predict --batch "$work/truth.csv" --format csv --quiet > "$work/pred.csv"
# Columns of the prediction: id,mass,diameter,gravity,velocity,... z_stop, t_stop_vstar.
make_obs() {   # $1 rows, $2 with a speed sigma (0/1), $3 with a duration (0/1), $4 sites of 10 (0/1)
  awk -F, -v n="$1" -v vs="$2" -v du="$3" -v site="${4:-0}" 'NR == 1 {
      for (c = 1; c <= NF; c++) col[$c] = c;
      h = "id,mass,diameter,gravity,velocity,depth,depth_sigma";
      if (site) h = h ",site";
      if (vs) h = h ",velocity_sigma";
      if (du) h = h ",duration,duration_sigma";
      print h; next }
    NR - 1 <= n {
      z = $col["z_stop"]; t = $col["t_stop_vstar"]; v = $col["velocity"];
      line = $col["id"] ",1,0.1,0.006," v "," z "," 0.005;
      if (site) line = line "," int(($col["id"]) / 10);
      if (vs) line = line "," 0.05 * v;
      if (du) line = line "," t "," 0.03 * t;
      print line }' "$work/pred.csv"
}
printf '%s\n' "rows, path, threads, wall [s], CPU [s], CPU per row [ms]; $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p')"
names=("depth alone" "depth, speed to 5 %" "depth + duration, speed to 5 %" "both, depth + duration"
       "sites of 10 impacts, speed to 5 %")
for p in 0 1 2 3 4; do
  vs=0; du=0; site=0; n=${rows[$p]}
  solve=(--solve-for friction-angle --bulk-density 1400)
  ((p == 1 || p == 2 || p == 4)) && vs=1
  ((p == 2 || p == 3)) && du=1
  ((p == 3)) && solve=(--solve-for both)
  ((p == 4)) && { site=1; n=$((10 * rows[4])); }
  ((rows[p] > 0)) || continue
  make_obs "$n" "$vs" "$du" "$site" > "$work/obs.csv"
  for threads in 1 2; do
    /usr/bin/time -f "%e %U %S" -o "$work/time" "$build/regolith" invert --batch "$work/obs.csv" \
      "${solve[@]}" --format csv --quiet --threads "$threads" > "$work/out-$threads.csv"
    read -r wall user sys < "$work/time"
    awk -v r="${rows[$p]}" -v n="${names[$p]}" -v t="$threads" -v w="$wall" -v u="$user" -v s="$sys" \
      'BEGIN { printf "%d, %s, %d, %.2f, %.2f, %.3f\n", r, n, t, w, u + s, 1000 * (u + s) / r }'
  done
  cmp -s "$work/out-1.csv" "$work/out-2.csv" || { echo "outputs differ at 1 and 2 threads" >&2; exit 1; }
done
