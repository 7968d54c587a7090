#!/usr/bin/env python3
"""A bounded loopback load on `dtgcal serve` (issue 30, item 6; docs/benchmarks.md, "Web view"):
N reader threads, each signed in, each making M requests over the pages and the progress JSON,
while a `dtgcal run` session writes its samples into the same archive. Reports the latency
(p50, p95, p99, max) over every request and per page, and checks that no request failed and
that nothing was lost in the session: it completes, every planned position has one complete
measurement with every planned sample (read with sqlite3 here).

    python3 scripts/web_load.py --dtgcal build/dtgcal [--threads 16] [--requests 200]
        [--time-scale 60] [--json OUT.json]"""
import argparse
import http.client
import json
import os
import re
import sqlite3
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import urllib.parse

PAGES = ["/gyros", "/sessions", "/results", "/api/sessions", "/api/sessions/load/progress",
         "/sessions/load", "/audit", "/passports"]


def percentile(sorted_values, q):
    if not sorted_values:
        return float("nan")
    k = max(0, min(len(sorted_values) - 1, int(round(q / 100.0 * len(sorted_values) + 0.5)) - 1))
    return sorted_values[k]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dtgcal", default="build/dtgcal")
    ap.add_argument("--threads", type=int, default=16)
    ap.add_argument("--requests", type=int, default=200, help="per thread")
    ap.add_argument("--time-scale", default="60", help="the writing session's --time-scale")
    ap.add_argument("--json", help="write the figures here")
    a = ap.parse_args()

    def run(*args, stdin=None):
        r = subprocess.run([a.dtgcal, *args], capture_output=True, text=True, input=stdin)
        if r.returncode != 0:
            sys.exit(f"{args[0]} failed: {r.stderr}")
        return r

    with tempfile.TemporaryDirectory() as t:
        db = os.path.join(t, "a.db")
        users = os.path.join(t, "users.yaml")
        run("certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
            "--session", "done", "--seed", "3")
        run("serve", "--users", users, "--add-user", "reader", "--role", "viewer",
            stdin="r-pass\n")
        rid = sqlite3.connect(db).execute("SELECT max(id) FROM results").fetchone()[0]
        pages = PAGES + [f"/results/{rid}"]
        serve = subprocess.Popen([a.dtgcal, "serve", "--archive", db, "--users", users,
                                  "--listen", "127.0.0.1:0", "--threads", str(a.threads)],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        port = int(re.search(r":(\d+)/", serve.stdout.readline()).group(1))
        writer = subprocess.Popen([a.dtgcal, "run", "--backend", "sim", "--sim-model",
                                   "first-order", "--archive", db, "--session", "load",
                                   "--time-scale", a.time_scale],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        # The session exists before the readers start, so its pages answer 200 from the first.
        for _ in range(200):
            c = sqlite3.connect(db)
            if c.execute("SELECT count(*) FROM sessions WHERE name = 'load'").fetchone()[0]:
                break
            time.sleep(0.05)

        def sign_in():
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
            c.request("POST", "/signin", urllib.parse.urlencode(
                {"user": "reader", "password": "r-pass"}),
                {"Content-Type": "application/x-www-form-urlencoded"})
            r = c.getresponse()
            r.read()
            cookie = r.getheader("Set-Cookie", "").split(";")[0]
            c.close()
            return cookie

        lock = threading.Lock()
        latencies = {p: [] for p in pages}
        failures = []
        start_barrier = threading.Barrier(a.threads)

        def reader(k):
            cookie = sign_in()
            if not cookie:
                with lock:
                    failures.append((k, "sign-in", "no cookie"))
                return
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
            start_barrier.wait()
            for i in range(a.requests):
                path = pages[(k + i) % len(pages)]
                t0 = time.perf_counter()
                try:
                    conn.request("GET", path, headers={"Cookie": cookie})
                    r = conn.getresponse()
                    body = r.read()
                    ok = r.status == 200 and len(body) > 0
                    why = f"status {r.status}"
                except Exception as e:  # a refused or dropped connection is a failure
                    ok, why = False, repr(e)
                    conn.close()
                    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
                dt = time.perf_counter() - t0
                with lock:
                    latencies[path].append(dt)
                    if not ok:
                        failures.append((k, path, why))
            conn.close()

        t0 = time.perf_counter()
        threads = [threading.Thread(target=reader, args=(k,)) for k in range(a.threads)]
        for th in threads:
            th.start()
        for th in threads:
            th.join()
        wall_s = time.perf_counter() - t0
        writer_running_at_end = writer.poll() is None
        writer_code = writer.wait(timeout=1800)
        serve.terminate()
        serve_code = serve.wait(timeout=60)

        con = sqlite3.connect(db)
        sid = con.execute("SELECT id FROM sessions WHERE name = 'load'").fetchone()[0]
        state = con.execute("SELECT state FROM sessions WHERE id = ?", (sid,)).fetchone()[0]
        lost = con.execute(
            "SELECT count(*) FROM positions p WHERE p.session_id = ? AND p.planned_samples != "
            "(SELECT coalesce(sum(c.count), 0) FROM measurements m JOIN sample_chunks c ON "
            "c.measurement_id = m.id WHERE m.position_id = p.id AND m.state = 'complete')",
            (sid,)).fetchone()[0]
        positions, samples = con.execute(
            "SELECT count(*), sum(planned_samples) FROM positions WHERE session_id = ?",
            (sid,)).fetchone()
        con.close()

    every = sorted(x for v in latencies.values() for x in v)
    ms = lambda x: round(1000 * x, 2)  # noqa: E731
    figures = {
        "threads": a.threads, "requests_per_thread": a.requests, "requests": len(every),
        "failed": len(failures), "wall_s": round(wall_s, 2),
        "requests_per_s": round(len(every) / wall_s, 1),
        "p50_ms": ms(percentile(every, 50)), "p95_ms": ms(percentile(every, 95)),
        "p99_ms": ms(percentile(every, 99)), "max_ms": ms(every[-1]) if every else None,
        "per_page": {p: {"n": len(v), "p50_ms": ms(percentile(sorted(v), 50)),
                         "p95_ms": ms(percentile(sorted(v), 95)),
                         "p99_ms": ms(percentile(sorted(v), 99))} for p, v in latencies.items()},
        "writer": {"exit": writer_code, "still_writing_when_readers_ended": writer_running_at_end,
                   "state": state, "positions": positions, "planned_samples": samples,
                   "positions_missing_samples": lost},
        "serve_exit_on_sigterm": serve_code,
    }
    print(json.dumps(figures, indent=2))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(figures, f, indent=2)
    bad = (failures or writer_code != 0 or state != "complete" or lost != 0 or serve_code != 0
           or len(every) != a.threads * a.requests)
    for f in failures[:10]:
        print("failed:", f, file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
