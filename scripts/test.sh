#!/usr/bin/env bash
# The whole test suite: installs missing packages, builds (Release by default), runs CTest.
#   scripts/test.sh              Release build in build/, all tests (with the Python module's
#                                pytest and the installed-package checks, tests/python, tests/package)
#   scripts/test.sh --sanitize   ASan+UBSan build in build-asan/ (or $BUILD_DIR), all tests
#   scripts/test.sh --tsan       ThreadSanitizer build in build-tsan/ (or $BUILD_DIR): hw tests only
# Extra arguments after -- go to ctest, e.g. scripts/test.sh -- -R seed
set -euo pipefail
cd "$(dirname "$0")/.."
sanitize=0
ctest_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --sanitize) sanitize=1 ;;
    --tsan) sanitize=tsan ;;
    --) shift; ctest_args=("$@"); break ;;
    *) echo "test.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
if [ "$sanitize" = 1 ]; then
  export BUILD_DIR=${BUILD_DIR:-build-asan}
  export CMAKE_ARGS="-DDTG_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDTG_BUILD_BENCHMARKS=OFF -DDTG_PYTHON=OFF"
  # Abort on the first error so that CTest reports it as a failure.
  export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
  export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
  # Monte Carlo repetitions (hundreds of solves of one path to measure a coverage or a rate): the
  # Release run has them; under the sanitizers the same paths run once in the other tests, and
  # these would cost about 3 CPU-minutes of CI for no new code. So would the walks through the
  # docs (the README's commands, the lab's day), the Chromium-driven web test (the browser is not
  # instrumented; web_server_test runs the server's code under the sanitizers) and the comparison
  # with numpy (the Allan code runs in the allan tests): about 2 CPU-minutes more.
  ctest_args=(-E '^(ApplyCli\.CompensatedRatesCoverTheTrueRatesWithinTheirSigmas|PriorConflict\.PriorsThatFitPassAtTheAlphaRate|JointWalk\.SigmasCoverTheScatterOnlyWithTheWalk|UncertaintyBudget\.EachLineMatchesMonteCarloWithOnlyThatSourceOn|DriftWalkEstimate\.RecoversTheSimulatorsWalkOnLongStarts|cli_readme_commands|cli_lab_day_page|web_browser|allan_numpy_reference)$' "${ctest_args[@]}")
elif [ "$sanitize" = tsan ]; then
  # DTG_TSAN builds only the hw tests and the libraries they link (tests/hw/CMakeLists.txt).
  export BUILD_DIR=${BUILD_DIR:-build-tsan}
  export CMAKE_ARGS="-DDTG_TSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDTG_BUILD_BENCHMARKS=OFF -DDTG_PYTHON=OFF"
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1:second_deadlock_stack=1}
else
  export BUILD_DIR=${BUILD_DIR:-build}
fi
scripts/setup.sh --all
ctest --test-dir "$BUILD_DIR" --output-on-failure -j2 --timeout 900 "${ctest_args[@]}"
