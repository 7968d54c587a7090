#!/usr/bin/env bash
# Builds the libFuzzer targets (DTG_FUZZ=ON, clang-14, build-fuzz/) and runs each for a bounded
# time or number of runs; fails when one finds a crash. docs/developing.md, "Fuzzing".
#   scripts/fuzz.sh                          every target, 20 s each
#   scripts/fuzz.sh --seconds 60 plan_yaml   one target, 60 s
#   scripts/fuzz.sh --runs 1000000           every target, 1e6 executions each
#   scripts/fuzz.sh --runs 1000000 --seconds 600   each until 1e6 executions or 600 s
#   scripts/fuzz.sh --jobs 2                 two targets at a time (default 1)
# Each target starts from tests/fuzz/corpus/<target>/ (read only; new inputs go to
# build-fuzz/corpus/<target>/) with tests/fuzz/dict/ where one fits. A crash, leak, timeout or
# sanitizer report is saved as build-fuzz/crashes/<target>/crash-* (or leak-, timeout-, oom-);
# make it a regression: copy it to tests/fuzz/regressions/<target>/ and fix the parser.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=""
runs=""
jobs=1
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift ;;
    --runs) runs="$2"; shift ;;
    --jobs) jobs="$2"; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1") ;;
  esac
  shift
done
# Every target the build defines (tests/fuzz/CMakeLists.txt's list), so that none is left out here.
read -r -a ALL <<< "$(sed -n '/^set(DTG_FUZZ_TARGETS/,/)/p' tests/fuzz/CMakeLists.txt |
                       sed -e 's/set(DTG_FUZZ_TARGETS//' -e 's/)//' | tr '\n' ' ')"
[ ${#targets[@]} -eq 0 ] && targets=("${ALL[@]}")

BUILD_DIR=${BUILD_DIR:-build-fuzz}
CC=${CC:-clang-14} CXX=${CXX:-clang++-14} cmake -S . -B "$BUILD_DIR" -DDTG_FUZZ=ON \
  -DDTG_BUILD_TESTS=OFF -DDTG_BUILD_BENCHMARKS=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$BUILD_DIR" -j"${JOBS:-2}" --target $(printf 'fuzz_%s ' "${targets[@]}")

# The longest input worth trying per format: a few times the largest seed.
max_len() {
  case "$1" in
    protocol_command|protocol_reply) echo 1024 ;;
    firmware_command) echo 8192 ;;  # past the 4096-byte line limit
    session_metadata|site_yaml|passport_json) echo 2048 ;;
    archive_file) echo 131072 ;;  # the seeds are small archives of ~100 KB
    *) echo 4096 ;;
  esac
}
# protocol_command simulates the stand: one command may take up to ~1000 device-s at 10 Hz (fuzz_targets.cc).
timeout_s() {
  case "$1" in
    protocol_command) echo 60 ;;
    archive_file) echo 10 ;;
    *) echo 5 ;;
  esac
}
dict() {
  case "$1" in
    measurements_csv|samples_csv) echo tests/fuzz/dict/measurements_csv.dict ;;
    passport_json|session_metadata) echo tests/fuzz/dict/json.dict ;;
    protocol_command|firmware_command) echo tests/fuzz/dict/protocol_command.dict ;;
    protocol_reply) echo tests/fuzz/dict/protocol_reply.dict ;;
    archive_file) echo tests/fuzz/dict/sqlite.dict ;;
    *) echo tests/fuzz/dict/yaml.dict ;;
  esac
}

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
run_one() {
  local t=$1
  local crashes="$BUILD_DIR/crashes/$t" corpus="$BUILD_DIR/corpus/$t" log="$BUILD_DIR/fuzz-$t.log"
  rm -rf "$crashes"
  mkdir -p "$crashes" "$corpus"
  local limit=()
  [ -n "$runs" ] && limit+=(-runs="$runs")
  [ -n "$seconds" ] && limit+=(-max_total_time="$seconds")
  [ ${#limit[@]} -eq 0 ] && limit=(-max_total_time=20)
  local start=$SECONDS rc=0
  "$BUILD_DIR/fuzz/fuzz_$t" "${limit[@]}" -max_len="$(max_len "$t")" -timeout="$(timeout_s "$t")" \
    -rss_limit_mb=2048 -dict="$(dict "$t")" -artifact_prefix="$crashes/" -print_final_stats=1 \
    "$corpus" "tests/fuzz/corpus/$t" >"$log" 2>&1 || rc=$?
  local execs rate
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  # slow-unit-* files are libFuzzer's note of an input that took over 10 s once (on a loaded or
  # paused machine too); they are kept for a look but are not findings. -timeout makes a real hang
  # a timeout-* finding.
  local slow
  slow=$(find "$crashes" -name 'slow-unit-*' | wc -l)
  if [ "$rc" -ne 0 ] || find "$crashes" -type f ! -name 'slow-unit-*' | grep -q .; then
    echo "fuzz: $t: FOUND A CRASH (exit $rc) after ${execs:-?} executions; see $log, $crashes/"
    grep -m5 -E 'ERROR|runtime error|terminate called|what\(\)' "$log" || true
    return 1
  fi
  local note=""
  [ "$slow" -gt 0 ] && note=", $slow slow units noted in $crashes/"
  echo "fuzz: $t: ok, ${execs:-?} executions, ${rate:-?} exec/s, $((SECONDS - start)) s$note"
}

failed=0
running=0
for t in "${targets[@]}"; do
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || failed=1
    running=$((running - 1))
  fi
done
while [ "$running" -gt 0 ]; do
  wait -n || failed=1
  running=$((running - 1))
done
[ "$failed" = 0 ] || { echo "fuzz: a target found a crash" >&2; exit 1; }
echo "fuzz: ${#targets[@]} targets, no crash"
