#!/usr/bin/env python3
"""Peak memory and time of `dtgcal solve` on large measurements files (docs/benchmarks.md,
"Memory of solve"), run by hand: it is too long for CI's ctest.

For each kind of file (scripts/make_large_csv.py: `repeated`, the example's eight rows over many
starts; `simulated`, distinct simulated rows), each size and each method it writes the file once
(kept in --workdir), runs
  dtgcal solve FILE --lat 55.75 --method METHOD
and reads the child's peak resident set size from the kernel (os.wait4's rusage, ru_maxrss) and
its wall time. It prints one markdown row per file and method: rows, file MB, peak RSS MB, RSS /
file size, peak bytes per row, wall s, exit status; a run that exits outside 0/2/3, or whose error
is `cli.unexpected`, is marked. With --runs N each is run N times and the median peak and the
fastest wall time are printed (the allocator's huge pages make one run's peak vary by up to 10 %).
--json writes the figures too.

Usage: benchmarks/solve_memory.py [--dtgcal build/dtgcal] [--sizes 5 10 25 50]
         [--kinds repeated simulated] [--methods analytic iterative joint] [--runs 1]
         [--workdir /tmp/dtg-solve-memory] [--json OUT]
"""
import argparse
import json
import os
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MAKE = os.path.join(ROOT, "scripts", "make_large_csv.py")


def make_input(kind, mb, workdir, dtgcal):
    path = os.path.join(workdir, "%s-%gMB.csv" % (kind, mb))
    if not os.path.exists(path):
        subprocess.run([sys.executable, MAKE, kind, path, "--mb", str(mb), "--dtgcal", dtgcal],
                       check=True, stdout=subprocess.DEVNULL)
    with open(path) as f:
        rows = sum(1 for line in f if line.strip() and not line.startswith("#")) - 1
    return path, rows


def run(cmd):
    """Exit status, peak RSS (bytes), wall seconds and stderr of one child."""
    t0 = time.monotonic()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    err = p.stderr.read().decode(errors="replace")
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.monotonic() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    return p.returncode, usage.ru_maxrss * 1024, wall, err  # ru_maxrss: KiB on Linux


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dtgcal", default=os.path.join(ROOT, "build", "dtgcal"))
    ap.add_argument("--sizes", type=float, nargs="+", default=[5, 10, 25, 50], help="MB (1e6 B)")
    ap.add_argument("--kinds", nargs="+", default=["repeated", "simulated"],
                    choices=["repeated", "simulated", "one-start", "one-row"])
    ap.add_argument("--methods", nargs="+", default=["analytic", "iterative", "joint"],
                    choices=["analytic", "iterative", "joint"])
    ap.add_argument("--runs", type=int, default=1, help="runs per file and method (median peak)")
    ap.add_argument("--workdir", default="/tmp/dtg-solve-memory")
    ap.add_argument("--json", help="write the figures here as well")
    a = ap.parse_args()
    if not os.access(a.dtgcal, os.X_OK):
        ap.error("--dtgcal %s: no such executable" % a.dtgcal)
    os.makedirs(a.workdir, exist_ok=True)
    results, bad = [], 0
    print("| kind | file MB | rows | method | peak RSS MB | RSS / file | B / row | wall s | exit |")
    print("|---|---:|---:|---|---:|---:|---:|---:|---|")
    for kind in a.kinds:
        for mb in a.sizes:
            path, rows = make_input(kind, mb, a.workdir, a.dtgcal)
            size_mb = os.path.getsize(path) / 1e6
            for method in a.methods:
                runs = [run([a.dtgcal, "solve", path, "--lat", "55.75", "--method", method])
                        for _ in range(max(1, a.runs))]
                code, _, _, err = runs[-1]
                rss = sorted(r[1] for r in runs)[len(runs) // 2]
                wall = min(r[2] for r in runs)
                unexpected = code not in (0, 2, 3) or "cli.unexpected" in err
                bad += unexpected
                last = err.strip().splitlines()[-1] if err.strip() else ""
                exit_text = str(code) + (" UNEXPECTED: " + last[:120] if unexpected else
                                         " (" + last[last.rfind("[") + 1:-1] + ")" if code else "")
                print("| %s | %.1f | %d | %s | %.0f | %.1f | %.0f | %.2f | %s |" %
                      (kind, size_mb, rows, method, rss / 1e6, rss / 1e6 / size_mb, rss / rows,
                       wall, exit_text))
                sys.stdout.flush()
                results.append(dict(kind=kind, file_mb=size_mb, rows=rows, method=method,
                                    peak_rss_mb=rss / 1e6, bytes_per_row=rss / rows,
                                    wall_s=wall, runs=len(runs), exit=code,
                                    unexpected=unexpected))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(results, f, indent=1)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
