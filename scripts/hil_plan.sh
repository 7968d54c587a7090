#!/usr/bin/env bash
# The seed's whole eight-position plan (60 s dwell, 30 s settling) through the reference firmware
# on its simulated chip (docs/firmware.md, "Hardware in the loop"): `dtgcal emulator --firmware`,
# `dtgcal run` (over TCP, or a pty with --pty), export, solve. Prints the solve, the device time,
# the wall time and the chip seconds simulated per wall second. CI runs a short plan instead
# (tests/hil/hil_plan_cli_test.cc).
#   scripts/hil_plan.sh                      the Table 2 gyro, TCP
#   scripts/hil_plan.sh --pty                over a pseudo-terminal (serial:PTY)
#   scripts/hil_plan.sh --gyro G.yaml        another gyro description
# BUILD_DIR (default build/) holds dtgcal and firmware-avr/dtg-stand-fw.elf.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build}
link=tcp
gyro=data/gyros/table2.yaml
while [ $# -gt 0 ]; do
  case "$1" in
    --pty) link=pty ;;
    --gyro) gyro="$2"; shift ;;
    *) echo "hil_plan.sh: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done
dtgcal="$build/dtgcal"
elf="$build/firmware-avr/dtg-stand-fw.elf"
[ -x "$dtgcal" ] && [ -f "$elf" ] || { echo "hil_plan.sh: build dtgcal and the firmware first (a Release build with gcc-avr and simavr)" >&2; exit 2; }
work=$(mktemp -d)
trap 'kill "$emulator" 2>/dev/null || true; rm -rf "$work"' EXIT

if [ "$link" = pty ]; then
  "$dtgcal" emulator --firmware "$elf" --pty --gyro "$gyro" >"$work/emulator.out" 2>"$work/emulator.err" &
else
  "$dtgcal" emulator --firmware "$elf" --tcp 127.0.0.1:0 --gyro "$gyro" >"$work/emulator.out" 2>"$work/emulator.err" &
fi
emulator=$!
for _ in $(seq 100); do grep -q "listening on" "$work/emulator.out" && break; sleep 0.1; done
address=$(sed -n 's/^listening on //p' "$work/emulator.out")
[ -n "$address" ] || { cat "$work/emulator.err" >&2; exit 1; }
backend="tcp:$address"
[ "$link" = pty ] && backend="serial:$address"

start=$(date +%s.%N)
# the base is turned by hand on a real stand: one Enter confirms it
echo | "$dtgcal" run --plan data/plans/eight-position.yaml --lat 55.75 --backend "$backend" \
  --archive "$work/a.db" --session full --operator "${USER:-hil_plan.sh}" 2>"$work/run.err"
end=$(date +%s.%N)
tail -1 "$work/run.err"
"$dtgcal" export "$work/a.db" --session full --csv "$work/m.csv" >/dev/null
"$dtgcal" solve "$work/m.csv" --lat 55.75
device_s=$(python3 -c "
import csv
rows = [r for r in csv.reader(l for l in open('$work/m.csv') if not l.startswith('#'))]
h = rows[0]; last = rows[-1]
print(float(last[h.index('t_start_s')]) + float(last[h.index('duration_s')]))")
python3 -c "
wall = $end - $start
print(f'device time to the last sample {$device_s:.0f} s, wall {wall:.1f} s: {$device_s / wall:.0f} chip-s per wall-s (host included)')"
