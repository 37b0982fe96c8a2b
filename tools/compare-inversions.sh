#!/bin/bash
# Compares the intervals and flags of two builds' `regolith invert --batch` on a fixed, mixed set
# of rows (docs/inversion.md, "Grid method and its accuracy": the check of a quadrature change
# against the previous one). The rows: g 0.001-9.81 m/s^2, four masses and diameters, Fr
# 0.2-9.5, depth sigmas 0.5-30 %, speed sigmas 1-10 %, durations to 1-10 %; friction angle (bulk
# density 1400 kg/m^3 known) and bulk density (the angle known per row), depths and durations
# made by BUILD_A's `regolith predict --batch` and perturbed by their sigmas (seed 11). Prints,
# per set, the largest difference of each quantile and the rows whose flags differ.
# Usage: tools/compare-inversions.sh BUILD_A BUILD_B
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: tools/compare-inversions.sh BUILD_A BUILD_B" >&2; exit 2; }
a=$1/regolith b=$2/regolith
for x in "$a" "$b"; do [[ -x $x ]] || { echo "compare-inversions.sh: no $x" >&2; exit 2; }; done
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
/usr/bin/python3 - "$a" "$work" <<'PY'
import csv, io, random, subprocess, sys
regolith, work = sys.argv[1], sys.argv[2]
random.seed(11)
def truths(n, solve):
    rows = []
    for i in range(n):
        g = random.choice([9.81, 1.62, 0.1, 0.006, 0.001])
        m = random.choice([0.05, 0.514, 1, 10]); d = random.choice([0.02, 0.05, 0.1, 0.3])
        rho_p = m / (3.14159265 / 6 * d ** 3)
        if rho_p < 300 or rho_p > 20000: m = 2000 * 3.14159265 / 6 * d ** 3
        v = random.uniform(0.2, 9.5) * (g * d) ** 0.5
        phi = random.uniform(12, 58) if solve == "phi" else random.uniform(20, 45)
        rho = 1400 if solve == "phi" else random.uniform(600, 3000)
        rows.append((i, m, d, g, v, phi, rho))
    return rows
def predict(rows):
    text = "id,mass,diameter,gravity,velocity,friction_angle,bulk_density\n" + "".join(
        "%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g\n" % r for r in rows)
    out = subprocess.run([regolith, "predict", "--batch", "-", "--format", "csv", "--quiet"],
                         input=text, capture_output=True, text=True, check=True).stdout
    return list(csv.DictReader(io.StringIO(out)))
def observations(name, n, solve, speed, duration):
    head = ["id", "mass", "diameter", "gravity", "velocity", "depth", "depth_sigma"]
    if solve == "rho": head.append("friction_angle")
    if speed: head.append("velocity_sigma")
    if duration: head += ["duration", "duration_sigma"]
    with open(f"{work}/{name}.csv", "w") as f:
        f.write(",".join(head) + "\n")
        for p in predict(truths(n, solve)):
            if p["z_stop"] in ("inf", ""): continue
            z = float(p["z_stop"]); rel = random.choice([0.005, 0.02, 0.05, 0.15, 0.3])
            c = [p["id"], p["mass"], p["diameter"], p["gravity"], p["velocity"],
                 "%.9g" % max(1e-4, z * (1 + rel * random.gauss(0, 1))), "%.6g" % (rel * z)]
            if solve == "rho": c.append(p["friction_angle"])
            if speed: c.append("%.6g" % (float(p["velocity"]) * random.choice([0.01, 0.05, 0.1])))
            if duration:
                t = float(p["t_stop_vstar"]); r2 = random.choice([0.01, 0.03, 0.1])
                c += ["%.9g" % (t * (1 + r2 * random.gauss(0, 1))), "%.6g" % (r2 * t)]
            f.write(",".join(c) + "\n")
observations("phi_depth", 300, "phi", 0, 0)
observations("phi_speed", 200, "phi", 1, 0)
observations("phi_speed_duration", 60, "phi", 1, 1)
observations("rho_depth", 200, "rho", 0, 0)
observations("rho_speed_duration", 40, "rho", 1, 1)
observations("phi_duration", 60, "phi", 0, 1)
PY
for set in phi_depth phi_speed phi_speed_duration phi_duration rho_depth rho_speed_duration; do
  solve=(--solve-for friction-angle --bulk-density 1400)
  [[ $set == rho_* ]] && solve=(--solve-for bulk-density)
  for side in a b; do
    exe=$a; [[ $side == b ]] && exe=$b
    "$exe" invert --batch "$work/$set.csv" "${solve[@]}" --format csv --quiet --keep-going \
      > "$work/$set.$side.out" 2> "$work/$set.$side.err" || true
  done
done
/usr/bin/python3 - "$work" <<'PY'
import csv, sys
work = sys.argv[1]
keys = ["median", "map", "ci68_lo", "ci68_hi", "ci95_lo", "ci95_hi"]
for s in ["phi_depth", "phi_speed", "phi_speed_duration", "phi_duration", "rho_depth", "rho_speed_duration"]:
    ra = list(csv.DictReader(open(f"{work}/{s}.a.out")))
    rb = list(csv.DictReader(open(f"{work}/{s}.b.out")))
    if len(ra) != len(rb):
        print(f"{s}: {len(ra)} rows against {len(rb)}"); continue
    worst, flags = {}, []
    for x, y in zip(ra, rb):
        if x["flags"] != y["flags"]: flags.append(f"id {x['id']}: [{x['flags']}] -> [{y['flags']}]")
        for k in keys:
            if x[k] and y[k]:
                d = abs(float(x[k]) - float(y[k]))
                if d >= worst.get(k, (0.0, ""))[0]: worst[k] = (d, x["id"])
    unit = "kg/m^3" if s.startswith("rho") else "deg"
    print(f"{s} ({len(ra)} rows, {unit}): " + ", ".join(f"{k} {v[0]:.2g} (id {v[1]})" for k, v in worst.items()))
    for f in flags: print("  flags differ, " + f)
PY
