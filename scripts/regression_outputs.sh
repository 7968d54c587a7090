#!/usr/bin/env bash
# Before/after check for refactors that must not change behaviour: runs a fixed set of dtgcal
# commands (every shipped example through every method, the simulator, plan evaluation, every
# shipped study) and stores their machine-readable outputs in a directory; two such directories
# are then compared byte for byte.
#   scripts/regression_outputs.sh produce build/dtgcal OUT_DIR
#   scripts/regression_outputs.sh compare BEFORE_DIR AFTER_DIR     (exit 1 on any difference)
# Run `produce` with the old binary (e.g. a worktree at the commit before the change) and the new.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

produce() {
  local exe out ex
  exe=$(realpath "$1"); out=$2; ex=$here/data/examples
  mkdir -p "$out"; out=$(realpath "$out")
  run() {  # run NAME ARGS...: stdout to NAME.txt (exit status recorded), files as the args name
    local name=$1; shift
    set +e; "$exe" "$@" >"$out/$name.txt" 2>"$out/$name.err"; echo "exit $?" >>"$out/$name.txt"; set -e
  }
  for csv in "$ex"/*.csv; do
    b=$(basename "$csv" .csv)
    for m in analytic iterative joint; do
      run "solve-$b-$m" solve "$csv" --lat 55.75 --method "$m" --json "$out/solve-$b-$m.json"
      run "solve-$b-$m-passport" solve "$csv" --lat 55.75 --method "$m" \
          --passport "$ex/table3-passport.json" --json "$out/solve-$b-$m-passport.json"
    done
    run "solve-$b-joint-est" solve "$csv" --lat 55.75 --method joint --estimate-passport \
        --allow-unobservable --passport "$ex/table3-passport.json" --json "$out/solve-$b-joint-est.json"
  done
  run simulate simulate --plan "$here/data/plans/four-azimuths.yaml" --gyro "$here/data/gyros/table2.yaml" \
      --lat 55.75 --seed 7 --csv "$out/sim.csv" --truth-json "$out/sim-truth.json"
  for m in analytic iterative joint; do
    run "solve-sim-$m" solve "$out/sim.csv" --lat 55.75 --method "$m" --json "$out/solve-sim-$m.json"
  done
  run plan plan "$here/data/plans/eight-position.yaml" "$here/data/plans/four-azimuths.yaml" \
      --lat 55.75 --estimate-passport --level-prior-arcsec 10
  for s in "$here"/data/studies/*.yaml; do
    b=$(basename "$s" .yaml)
    run "study-$b" study run "$s" --out "$out/study-$b"
    # Plots and timings are not behaviour: keep the numbers only.
    find "$out/study-$b" -type f ! -name '*.json' ! -name '*.csv' -delete 2>/dev/null || true
  done
  # Durations and paths printed in the text are not behaviour either.
  find "$out" -type f -exec sed -i -E "s#$out#OUT#g; s#$here#SRC#g" {} +
  sed -i -E "/ after [0-9.]+ s$/d; s/[0-9.]+ s (wall|elapsed)//g; s/in [0-9.]+ s/in T s/g" "$out"/*.txt "$out"/*.err
}

compare() {
  if diff -r "$1" "$2" >/tmp/regression_outputs.diff; then
    echo "regression_outputs: identical ($(find "$1" -type f | wc -l) files)"
  else
    echo "regression_outputs: differences (see /tmp/regression_outputs.diff):"
    head -50 /tmp/regression_outputs.diff
    return 1
  fi
}

case "${1:-}" in
  produce) produce "$2" "$3" ;;
  compare) compare "$2" "$3" ;;
  *) echo "usage: $0 produce DTGCAL OUT_DIR | compare BEFORE AFTER" >&2; exit 2 ;;
esac
