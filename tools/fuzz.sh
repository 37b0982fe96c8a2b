#!/bin/bash
# Fuzzes the input parsers (docs/cli.md "Fuzzing"): builds the libFuzzer targets of fuzz/ with
# clang under AddressSanitizer and UndefinedBehaviorSanitizer in build-fuzz/ (only what they
# link: no command layer, no inversion), then runs each for SECONDS, one after the other, at the
# lowest priority. New inputs go to build-fuzz/corpus/TARGET (the seeds of fuzz/corpus/TARGET are
# read, never written); a crash, a sanitizer report or a slow input is saved under
# build-fuzz/findings/TARGET/ and makes the script exit 1.
#
#   tools/fuzz.sh SECONDS [TARGET...]      (all targets when none is named)
set -euo pipefail
cd "$(dirname "$0")/.."

all=(predict_batch invert_batch calibrate_data trace_v1 trace_foreign case_file material_file
     constants_file bed_file)
seconds=${1:-}
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "usage: tools/fuzz.sh SECONDS [TARGET...]; targets: ${all[*]}" >&2
  exit 2
fi
shift
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "tools/fuzz.sh: no target '$t'; targets: ${all[*]}" >&2; exit 2; }
done
command -v clang++ >/dev/null || { echo "tools/fuzz.sh: clang++ is not installed (apt-get install clang libclang-rt-14-dev libomp-14-dev)" >&2; exit 1; }

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DREGOLITH_FUZZ=ON \
  -DREGOLITH_BUILD_TESTS=OFF -DREGOLITH_BUILD_BENCHMARKS=OFF -DREGOLITH_PYTHON=OFF \
  -DBUILD_SHARED_LIBS=OFF "${launcher[@]}" >/dev/null
nice -n 19 cmake --build build-fuzz -j"${FUZZ_JOBS:-2}" --target "${targets[@]/#/fuzz_}"

status=0
for t in "${targets[@]}"; do
  mkdir -p "build-fuzz/corpus/$t" "build-fuzz/findings/$t"
  log="build-fuzz/findings/$t/last-run.log"
  # -timeout: an input slower than 10 s is a finding (a parser must reject early);
  # -rss_limit_mb: a parser allocating 1 GB for a small input is one too.
  rc=0
  TIMEFORMAT='%U %S'
  { time UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 ASAN_OPTIONS=detect_leaks=1 \
      nice -n 19 "build-fuzz/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 \
        -max_len=16384 -print_final_stats=1 -artifact_prefix="build-fuzz/findings/$t/" \
        "build-fuzz/corpus/$t" "fuzz/corpus/$t" >"$log" 2>&1 || rc=$?; } 2>"$log.time"
  if [ "$rc" -ne 0 ]; then
    status=1
    echo "fuzz $t: FINDING (see $log and build-fuzz/findings/$t/)"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cpu=$(awk '{ printf "%.0f", $1 + $2 }' "$log.time")
  echo "fuzz $t: ${cpu} s of CPU (${seconds} s allowed), ${execs:-?} executions, corpus $(ls "build-fuzz/corpus/$t" | wc -l) inputs"
done
exit $status
