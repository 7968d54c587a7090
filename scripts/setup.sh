#!/usr/bin/env bash
# One command for a fresh Debian 12 machine (as root): install every package the project
# needs, configure and build into build/. Safe to run again; it only does what is missing.
#   scripts/setup.sh            install + Release build of the dtgcal executable in build/ (what
#                               the main job needs, first: the tests, benchmarks, fuzzers and the
#                               Python module are built by scripts/test.sh)
#   scripts/setup.sh --all      install + build everything (scripts/test.sh calls this)
#   scripts/setup.sh --deps     install packages only
#   BUILD_DIR=build-asan CMAKE_ARGS="-DDTG_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo" scripts/setup.sh
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  g++ cmake make pkg-config
  libeigen3-dev libceres-dev libboost-dev libgeographiclib-dev
  libcli11-dev libyaml-cpp-dev nlohmann-json3-dev libfmt-dev libspdlog-dev
  libsqlite3-dev libasio-dev libtbb-dev libgfortran-12-dev
  libjemalloc-dev   # the dtgcal executable's allocator, with huge pages (cmake/Allocator.cmake)
  libgtest-dev libgmock-dev libbenchmark-dev librapidcheck-dev
  gnuplot-nox python3 python3-numpy python3-scipy clang-format
  python3-dev pybind11-dev python3-pybind11 python3-pytest python3-matplotlib   # src/python, tests/python
  dpkg-dev   # cpack -G DEB: dpkg-shlibdeps (tests/package)
  clang-14 libclang-rt-14-dev   # scripts/fuzz.sh: clang++-14 and its libFuzzer/ASan runtimes
  clang-tidy-14   # scripts/clang_tidy.sh (.clang-tidy)
  chromium poppler-utils fonts-dejavu-core   # dtgcal report: the PDF (headless Chromium); its test reads it (pdftotext)
  libcpp-httplib-dev   # dtgcal serve: the archive's web view over HTTP (cpp-httplib: Debian ships it as a library with a pkg-config file)
  libsodium-dev   # dtgcal keygen, approve, verify: Ed25519 signatures of certificates
  python3-lxml libxml2-utils   # tests/cli/dcc_export_test.py: the DCC's schema rules (lxml), xmllint
  gcc-avr avr-libc simavr libsimavr-dev   # hw/firmware: the ATmega2560 firmware and its simulated chip (hw/hil)
  libpq-dev postgresql   # the archive on a PostgreSQL server (libpq); the pg tests' throwaway cluster (scripts/pg_test_cluster.sh)
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
[ "${1:-}" = "--deps" ] && exit 0

BUILD_DIR=${BUILD_DIR:-build}
# shellcheck disable=SC2086
cmake -S . -B "$BUILD_DIR" ${CMAKE_ARGS:-} >/dev/null
if [ "${1:-}" = "--all" ]; then
  cmake --build "$BUILD_DIR" -j"${JOBS:-2}"
else
  cmake --build "$BUILD_DIR" -j"${JOBS:-2}" --target dtgcal
fi
