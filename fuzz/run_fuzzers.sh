#!/usr/bin/env bash
# Runs every libFuzzer target (or the ones named) for SECONDS each, seeded from the
# repository's own files, and prints executions and coverage per target.
#   fuzz/run_fuzzers.sh BUILD_DIR SECONDS [TARGET...]
# BUILD_DIR is a DECANT_FUZZ=ON configuration with the `fuzzers` target built:
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 \
#         -DDECANT_FUZZ=ON -DDECANT_BUILD_TESTS=OFF -DDECANT_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz -j2 --target fuzzers
# The corpus grows in BUILD_DIR/fuzz/corpus/<target> across runs; a finding (crash,
# sanitizer report, leak, allocation over 2 GiB, 10 s on one input) is saved under
# BUILD_DIR/fuzz/artifacts/<target>/ and makes the script exit 1. FUZZ_JOBS=N runs N
# targets at once (default 1). Targets run under nice: the machine may be shared. The
# per-input limit is wall-clock time, so a target starved by other work at low priority can
# hit it on an input that takes milliseconds: on a loaded machine raise FUZZ_TIMEOUT
# (seconds, default 10) and read the slowest input's time from the table instead.
set -euo pipefail
build=${1:?usage: $0 BUILD_DIR SECONDS [TARGET...]}
seconds=${2:?usage: $0 BUILD_DIR SECONDS [TARGET...]}
shift 2
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
build=$(cd "$build" && pwd)
all=(fuzz_scene fuzz_actions fuzz_dataset_csv fuzz_ply_frame fuzz_forest_model fuzz_gp_model
     fuzz_experiment_config fuzz_manifest fuzz_snapshot)
targets=("$@")
((${#targets[@]})) || targets=("${all[@]}")
for t in "${targets[@]}" fuzz_seeds; do
  [[ -x "$build/bin/$t" ]] || { echo "$0: $build/bin/$t not found; build the 'fuzzers' target" >&2; exit 2; }
done

work="$build/fuzz"
seeds="$work/seeds"
rm -rf "$seeds"
mkdir -p "$seeds"
"$build/bin/fuzz_seeds" "$root" "$seeds"
copy_seeds() {  # target files...
  mkdir -p "$seeds/$1"
  cp "${@:2}" "$seeds/$1/"
}
copy_seeds fuzz_scene "$root"/scenes/*.json "$root"/tests/engine/bad_scenes/*.json "$root"/tests/planners/small_pour.json
copy_seeds fuzz_actions "$root"/scenes/*.csv
copy_seeds fuzz_dataset_csv "$root"/tests/models/data/*.csv "$root"/scenes/*.csv

dictionary() {
  case "$1" in
    fuzz_scene | fuzz_experiment_config | fuzz_manifest) echo "-dict=$here/json.dict" ;;
    fuzz_ply_frame) echo "-dict=$here/ply.dict" ;;
  esac
}

run_one() {  # target
  local t=$1
  rm -f "$work/$t.status" "$work/$t.log"
  mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
  local status=0 TIMEFORMAT='%U %S'
  # shellcheck disable=SC2046
  { time (cd "$root" && nice -n 10 "$build/bin/$t" -max_total_time="$seconds" -timeout="${FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
      -malloc_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$work/artifacts/$t/" $(dictionary "$t") \
      "$work/corpus/$t" "$seeds/$t" > "$work/$t.log" 2>&1); } 2> "$work/$t.cpu" || status=$?
  echo "$status" > "$work/$t.status"
}

running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if ((running >= ${FUZZ_JOBS:-1})); then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

failed=0
# seconds: wall clock (libFuzzer's -max_total_time); cpu: user + system seconds it got.
# slowest: the slowest input's wall-clock seconds.
printf '%-24s %7s %7s %12s %8s %8s %7s %7s  %s\n' target seconds cpu executions edges features corpus slowest result
for t in "${targets[@]}"; do
  log="$work/$t.log"
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  slowest=$(sed -n 's/^stat::slowest_unit_time_sec: *//p' "$log" | tail -1)
  cpu=$(awk '{printf "%.0f", $1 + $2}' "$work/$t.cpu" 2>/dev/null || true)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  edges=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<< "$last")
  features=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<< "$last")
  corpus=$(ls "$work/corpus/$t" | wc -l)
  result=clean
  if [[ $(cat "$work/$t.status") != 0 ]]; then
    result="FINDING (see $log and $work/artifacts/$t/)"
    failed=1
  fi
  printf '%-24s %7s %7s %12s %8s %8s %7s %7s  %s\n' "$t" "$seconds" "${cpu:-?}" "${runs:-?}" "${edges:-?}" \
    "${features:-?}" "$corpus" "${slowest:-?}" "$result"
done
exit $failed
