#!/usr/bin/env bash
# Installs the build into a clean prefix (a fresh directory, nothing else on it), as
# `cmake --install` does for a user, and checks the layout users and dtgcalConfig.cmake rely on.
#   install_test.sh BUILD_DIR PREFIX
set -euo pipefail
build=$1 prefix=$2
rm -rf "$prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/dtgcal include/dtg/estimators/calibrate.h include/dtg/hw/archive/archive.h \
         include/dtg/sim/static_simulator.h include/dtg/error.h \
         share/dtgcal/data/plans/eight-position.yaml share/dtgcal/data/examples/table2-ideal.csv \
         share/doc/dtgcal/README.md; do
  [ -e "$prefix/$f" ] || { echo "install_test: $prefix/$f is missing" >&2; exit 1; }
done
# Public headers only: the internal ones (cmake/Install.cmake) are not installed, and every
# installed header's "dtg/..." includes are (so each compiles from the prefix alone).
for f in include/dtg/csv_line.h include/dtg/estimators/joint/problem_jacobian.h \
         include/dtg/estimators/joint/gyro_block_residual.h include/dtg/report/pdf_print.h; do
  [ ! -e "$prefix/$f" ] || { echo "install_test: internal header $prefix/$f is installed" >&2; exit 1; }
done
missing=$(cd "$prefix/include" && grep -rhoE '#include "dtg/[^"]+"' dtg | sed -E 's/#include "(.*)"/\1/' |
          sort -u | while read -r h; do [ -e "$h" ] || echo "$h"; done)
[ -z "$missing" ] || { echo "install_test: installed headers include headers not installed: $missing" >&2; exit 1; }
echo "install_test: $(find "$prefix/include/dtg" -name '*.h' | wc -l) public headers"
ls "$prefix"/lib*/cmake/dtgcal/dtgcalConfig.cmake "$prefix"/lib*/cmake/dtgcal/dtgcalConfigVersion.cmake
"$prefix/bin/dtgcal" --version
