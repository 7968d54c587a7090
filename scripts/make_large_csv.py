#!/usr/bin/env python3
"""Writes a large measurements CSV (dtg-measurements/1, docs/formats.md) that `dtgcal solve`
reads, for the memory and time benchmarks (benchmarks/solve_memory.py, docs/benchmarks.md) and
for checks of large inputs (docs/reliability.md). The same arguments give the same bytes.

Kinds:
  repeated   the eight rows of data/examples/table2-turned-base.csv (noise-free, sigma 2e-4 mA)
             repeated over many starts: start s1 becomes s1-r1, s1-r2, ... (and s2 likewise), so
             that every repeat is a start of its own (~76 bytes a row at 17 digits)
  simulated  distinct rows with plausible currents: `dtgcal simulate --level means` of the Table 2
             gyro with white noise (data/gyros/table2-white.yaml) on the seed's eight positions at
             125 base azimuths, 100 repeats (100,000 visits a run), run with seeds 1, 2, ... as
             needed, start ids prefixed c1-, c2-, ...; sigma, samples and duration columns
             (~139 bytes a row)
  one-start  the eight example rows repeated, all in one start s1 (one w0 for every row)
  one-row    the eight example rows repeated, each row a start of its own (no opposite pairs:
             the seed's methods refuse it, the joint fit finds K unobservable)

The file ends at the first whole start (one row for one-row, whole repeats otherwise) at or past
--mb megabytes (1e6 bytes), or after --rows rows. --digits rounds the currents of the example's
rows (default 17: as written); 6 digits make a row of ~50 bytes, so that a million rows fit the
reader's 64 MiB limit.

Usage: scripts/make_large_csv.py KIND OUT.csv (--mb 50 | --rows 1000000) [--digits 17]
         [--dtgcal build/dtgcal]
"""
import argparse
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
EXAMPLE = os.path.join(ROOT, "data", "examples", "table2-turned-base.csv")
WHITE_GYRO = os.path.join(ROOT, "data", "gyros", "table2-white.yaml")

# The seed's eight positions (data/plans/eight-position.yaml) at 125 base azimuths, 100 repeats:
# the plan reader's 100,000 visits.
PLAN = """format: dtg-test-plan/1
name: eight-position-large
description: the seed's eight positions at 125 base azimuths, 100 repeats (scripts/make_large_csv.py)
sample_rate_hz: 100
dwell_s: 60
settle_s: 30
base_azimuths_deg: [{azimuths}]
repeats: 100
starts:
  - id: s1
    positions:
      - {{label: 1A, theta_deg: 0, phi_deg: 0}}
      - {{label: 1B, theta_deg: 0, phi_deg: 90}}
      - {{label: 1C, theta_deg: 0, phi_deg: 180}}
      - {{label: 1D, theta_deg: 0, phi_deg: 270}}
  - id: s2
    positions:
      - {{label: 2A, theta_deg: 90, phi_deg: 0}}
      - {{label: 2B, theta_deg: 90, phi_deg: 90}}
      - {{label: 2C, theta_deg: 90, phi_deg: 180}}
      - {{label: 2D, theta_deg: 90, phi_deg: 270}}
"""


class Limit:
    """Whether the file is long enough: bytes written or rows written."""

    def __init__(self, mb, rows):
        self.bytes = int(mb * 1e6) if mb is not None else None
        self.rows = rows

    def reached(self, out, rows):
        if self.rows is not None:
            return rows >= self.rows
        return out.tell() >= self.bytes


def example_rows(digits):
    """The example's header and its rows as field lists, currents rounded to `digits`."""
    header, rows = None, []
    with open(EXAMPLE) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            fields = line.split(",")
            if header is None:
                header = fields
                continue
            if digits < 17:
                for name in ("Jx_mA", "Jy_mA"):
                    k = header.index(name)
                    fields[k] = "%.*g" % (digits, float(fields[k]))
            rows.append(fields)
    return header, rows


def write_example_kind(kind, out, limit, digits):
    header, rows = example_rows(digits)
    start = header.index("start")
    out.write("# dtg-measurements/1\n# %s: data/examples/table2-turned-base.csv, %s\n" %
              (kind, "each row its own start" if kind == "one-row" else
               "every repeat its own start" if kind == "repeated" else "one start"))
    out.write(",".join(header) + "\n")
    written, repeat = 0, 0
    while not limit.reached(out, written):
        repeat += 1
        for k, row in enumerate(rows):
            fields = list(row)
            if kind == "repeated":
                fields[start] = "%s-r%d" % (row[start], repeat)
            elif kind == "one-start":
                fields[start] = "s1"
            else:
                fields[start] = "r%d-%d" % (repeat, k + 1)
            out.write(",".join(fields) + "\n")
            written += 1
            if kind == "one-row" and limit.reached(out, written):
                return written
    return written


def write_simulated(out, limit, dtgcal):
    azimuths = ", ".join("%g" % round(360.0 * k / 125, 6) for k in range(125))
    written = 0
    with tempfile.TemporaryDirectory() as tmp:
        plan = os.path.join(tmp, "plan.yaml")
        with open(plan, "w") as f:
            f.write(PLAN.format(azimuths=azimuths))
        seed = 0
        header = None
        while not limit.reached(out, written):
            seed += 1
            csv = os.path.join(tmp, "sim.csv")
            subprocess.run([dtgcal, "simulate", "--plan", plan, "--gyro", WHITE_GYRO, "--lat",
                            "55.75", "--level", "means", "--seed", str(seed), "--csv", csv],
                           check=True, stdout=subprocess.DEVNULL)
            with open(csv) as f:
                lines = [l for l in f if not l.startswith("#")]
            if header is None:
                header = lines[0].rstrip("\n").split(",")
                out.write("# dtg-measurements/1\n# simulated: dtgcal simulate --level means of "
                          "data/gyros/table2-white.yaml, seeds 1..N, starts prefixed cN-\n")
                out.write(lines[0])
            start = header.index("start")
            previous = None
            for line in lines[1:]:
                fields = line.split(",")
                # Stop only between starts, so that every start keeps its opposite pairs.
                if fields[start] != previous and limit.reached(out, written):
                    return written
                previous = fields[start]
                fields[start] = "c%d-%s" % (seed, fields[start])
                out.write(",".join(fields))
                written += 1
    return written


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("kind", choices=["repeated", "simulated", "one-start", "one-row"])
    ap.add_argument("out")
    size = ap.add_mutually_exclusive_group(required=True)
    size.add_argument("--mb", type=float, help="size, megabytes (1e6 bytes)")
    size.add_argument("--rows", type=int, help="number of rows")
    ap.add_argument("--digits", type=int, default=17,
                    help="significant digits of the example's currents (1..17)")
    ap.add_argument("--dtgcal", default=os.path.join(ROOT, "build", "dtgcal"),
                    help="the dtgcal that simulates (kind simulated)")
    a = ap.parse_args()
    if (a.mb is not None and not a.mb > 0) or (a.rows is not None and a.rows < 1):
        ap.error("--mb must be above 0 and --rows at least 1")
    if not 1 <= a.digits <= 17:
        ap.error("--digits must be in 1..17")
    if a.kind == "simulated" and not os.access(a.dtgcal, os.X_OK):
        ap.error("--dtgcal %s: no such executable (build it, or name another)" % a.dtgcal)
    limit = Limit(a.mb, a.rows)
    with open(a.out, "w") as out:
        if a.kind == "simulated":
            rows = write_simulated(out, limit, a.dtgcal)
        else:
            rows = write_example_kind(a.kind, out, limit, a.digits)
        size = out.tell()
    print("%s: %d rows, %.1f MB" % (a.out, rows, size / 1e6))


if __name__ == "__main__":
    sys.exit(main())
