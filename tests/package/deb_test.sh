#!/usr/bin/env bash
# Makes the Debian package with cpack, unpacks it into a clean directory tree (dpkg -x, no
# root, nothing installed on the machine) and runs what it holds: dtgcal --version, one solve of
# a shipped example compared with its truth, and the Python module solving the same file.
#   deb_test.sh BUILD_DIR WORK_DIR PYTHON
set -euo pipefail
build=$1 work=$2 python=$3
rm -rf "$work"
mkdir -p "$work"
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" >cpack.log 2>&1) ||
  { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/dtgcal_*_amd64.deb)
echo "package: $(basename "$deb"), $(du -k "$deb" | cut -f1) KiB"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
for need in libc6 libstdc++6 python3-numpy; do
  grep -q "$need" <<<"$depends" || { echo "deb_test: Depends lacks $need" >&2; exit 1; }
done
root="$work/root"
dpkg -x "$deb" "$root"
exe="$root/usr/bin/dtgcal"
"$exe" --version
# No DTGCAL_DATA_DIR: the unpacked tree's own share/dtgcal/data is found beside its bin/.
data="$root/usr/share/dtgcal/data"
"$exe" solve "$data/examples/table2-ideal.csv" --lat 55.75 --json "$work/cli.json" >/dev/null
"$exe" plan "$data/plans/eight-position.yaml" --lat 55.75 >/dev/null
site=$(ls -d "$root"/usr/lib/python3*/dist-packages)
PYTHONPATH="$site" "$python" - "$data" "$work/cli.json" "$root" <<'PY'
import json, sys
import dtgcal
data, cli, root = sys.argv[1:4]
assert dtgcal.__file__.startswith(root), dtgcal.__file__  # the unpacked module, no other
r = dtgcal.solve(data + "/examples/table2-ideal.csv", lat_deg=55.75)
truth = json.load(open(data + "/examples/table2-truth.json"))["gyro"]
for name, value in truth.items():
    got = r["gyros"][0]["parameters"][name]["value"]
    assert abs(got - value) <= 1e-6 * max(1.0, abs(value)), (name, got, value)
assert dtgcal.as_document(r) == json.load(open(cli)), "Python and CLI results differ"
print("python from the package:", dtgcal.__file__, "Kx", r["gyros"][0]["parameters"]["Kx"]["value"])
PY
