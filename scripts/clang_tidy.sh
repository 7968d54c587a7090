#!/usr/bin/env bash
# clang-tidy (the checks of .clang-tidy) on every library source: src/dtg, src/workflows,
# estimators and hw .cc
# files (not the tests, the CLI or the Python module), two at a time. Prints the findings of each
# file that has any and exits 1; every check is an error (docs/developing.md, section 4).
#   scripts/clang_tidy.sh                    every library source
#   scripts/clang_tidy.sh src/dtg/plan.cc    only these files
# Reads $BUILD_DIR/compile_commands.json (default build/, which CMake always writes); configures
# the build directory if it has none. Nothing needs to be built first: the generated sources live
# in the build directory and are not checked. JOBS=N runs N at a time (default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
tidy=$(command -v clang-tidy-14 || command -v clang-tidy || true)
[ -n "$tidy" ] || { echo "clang_tidy: clang-tidy-14 is not installed (scripts/setup.sh --deps)" >&2; exit 2; }
build_dir=${BUILD_DIR:-build}
if [ ! -f "$build_dir/compile_commands.json" ]; then
  # shellcheck disable=SC2086
  cmake -S . -B "$build_dir" ${CMAKE_ARGS:-} >/dev/null
fi

if [ $# -gt 0 ]; then
  files=("$@")
else
  mapfile -t files < <(git ls-files 'src/dtg/*.cc' 'src/workflows/*.cc' 'estimators/*.cc' 'hw/*.cc')
fi
# A source that the compile database does not know would be checked with guessed flags (or not
# at all): refuse instead, so that no file is silently skipped.
mapfile -t unknown < <(python3 - "$build_dir/compile_commands.json" "${files[@]}" <<'EOF'
import json, os, sys
known = {os.path.realpath(e["file"]) for e in json.load(open(sys.argv[1]))}
print("\n".join(f for f in sys.argv[2:] if os.path.realpath(f) not in known))
EOF
)
if [ -n "${unknown[*]}" ]; then
  printf 'clang_tidy: not in %s/compile_commands.json:\n' "$build_dir" >&2
  printf '  %s\n' "${unknown[@]}" >&2
  exit 2
fi

# One file: quiet when clean; otherwise its findings without clang-tidy's counting lines.
check_one() {
  local out rc=0
  out=$("$TIDY" -p "$BUILD_DIR_TIDY" --quiet "$1" 2>&1) || rc=$?
  if [ "$rc" -ne 0 ]; then
    printf '%s\n' "$out" | grep -Ev '^[0-9]+ warnings? (generated|treated as errors)\.$' || true
  fi
  return "$rc"
}
export -f check_one
export TIDY=$tidy BUILD_DIR_TIDY=$build_dir
start=$SECONDS
rc=0
# shellcheck disable=SC2016  # $0 is expanded by the inner bash, not here
printf '%s\0' "${files[@]}" | xargs -0 -n1 -P"${JOBS:-2}" bash -c 'check_one "$0"' || rc=$?
if [ "$rc" -ne 0 ]; then
  echo "clang_tidy: findings above (${#files[@]} files checked, $((SECONDS - start)) s)" >&2
  exit 1
fi
echo "clang_tidy: ${#files[@]} sources, no findings ($((SECONDS - start)) s)"
