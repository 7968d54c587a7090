#!/usr/bin/env python3
"""Fault campaign for dtgcal's acquisition (issue 14, item 8). Not part of ctest: it runs the
built dtgcal for minutes.

Each session runs a short plan with one random fault (sim faults: wrong position code, stuck
motor, rotor at its stop; emulator faults: link drops, garbled replies; kill -9 of the client,
SIGINT, SIGTERM at random moments; a full disk, via a small tmpfs when run as root; another
program holding the archive's write lock for 3-25 s mid-run; a second writer, a `certify` on the
same archive at once; pages of the archive zeroed after the run), then resumes it until it is
complete, and checks the archive from outside with Python's own sqlite3 (opened
read-only): every planned sample stored exactly once (lost = gaps and missing samples,
duplicated = overlaps and extra samples), PRAGMA integrity_check, the gyro left safe after every
stop that was not a kill (read back over the protocol), no firmware interlock refusal (-221, the
host tried to turn the frame with the drive on or the loop closed) and no exit status outside
0, 2, 4, 130. Also counted: complete positions measured again without cause (a complete
measurement superseded although its opposite partner had its own complete measurement in the
same turn-on: the resume rule re-measures a complete position only with a partner that must share
its turn-on), archive.busy stops that do not name the holder's process, and damaged archives a
writer did not refuse (SQLite's own integrity_check fails, yet the writer ran or changed the
file). The fault and its moment come from --seed and the session number, so a session's
fault is reproducible; the moment a signal lands in the run is wall-clock timing.

  tests/faults/campaign.py --dtgcal build/dtgcal --sessions 200 --seed 1 --out /tmp/campaign.md
"""
import argparse
import concurrent.futures
import datetime
import os
import random
import select
import signal
import socket
import sqlite3
import subprocess
import sys
import tempfile
import threading
import time

# The seed's eight positions (data/plans/eight-position.yaml) with short dwell and settle.
PLAN = """format: dtg-test-plan/1
name: campaign
description: short plan of the fault campaign (tests/faults/campaign.py)
sample_rate_hz: 20
dwell_s: 4
settle_s: 2
base_azimuths_deg: [0]
repeats: 1
starts:
""" + "".join(
    "  - id: s%d\n    positions:\n" % start + "".join(
        "      - {label: %d%s, theta_deg: %d, phi_deg: %d}\n" % (start, "ABCD"[k], theta, 90 * k)
        for k in range(4))
    for start, theta in ((1, 0), (2, 90)))

# Weighted scenario list: (name, weight). Disk-full only as root (it mounts a tmpfs).
SCENARIOS = [("kill-9", 4), ("sigint", 2), ("sigterm", 2), ("wrong-code", 1), ("stuck", 1),
             ("rotor-stop", 1), ("link-drop", 2), ("garble", 2), ("emulator-kill-9", 2),
             ("disk-full", 1), ("lock-held", 2), ("second-writer", 2), ("damaged", 2)]
ALLOWED_EXITS = {0, 2, 4, 130}
MAX_RESUMES = 6


def crc16(data):
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) if crc & 0x8000 else (crc << 1)
            crc &= 0xFFFF
    return crc


def gyro_status(address):
    """GYRO:STAT? over the protocol (docs/protocol.md): (drive_on, loop_closed), or None."""
    host, port = address.rsplit(":", 1)
    for _ in range(50):
        try:
            with socket.create_connection((host, int(port)), timeout=5) as s:
                s.sendall(b"GYRO:STAT?\n")
                data = b""
                while not data.endswith(b"\n"):
                    chunk = s.recv(4096)
                    if not chunk:
                        break
                    data += chunk
            line = data.strip()
            if b"*" not in line:
                raise OSError("no reply")
            payload, crc = line.rsplit(b"*", 1)
            if payload.startswith(b"ERR") or int(crc, 16) != crc16(payload):
                raise OSError("busy or garbled")
            fields = payload.decode().split(",")
            return fields[0] == "1", fields[2] == "1"
        except (OSError, ValueError):
            time.sleep(0.1)
    return None


class Emulator:
    def __init__(self, dtgcal, faults, seed, workdir, time_scale):
        args = [dtgcal, "emulator", "--tcp", "127.0.0.1:0", "--sim-model", "first-order",
                "--sample-rate", "20", "--seed", str(seed), "--time-scale", time_scale]
        if faults:
            args += ["--faults", faults]
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE,
                                     stderr=open(os.path.join(workdir, "emulator.err"), "w"))
        ready, _, _ = select.select([self.proc.stdout], [], [], 20)
        line = self.proc.stdout.readline().decode() if ready else ""
        if not line.startswith("listening on "):
            self.close()
            raise RuntimeError("emulator did not start: %r" % line)
        self.address = line.split()[-1]

    def close(self):
        if self.proc.poll() is None:
            self.proc.kill()  # our own child, by its pid
        self.proc.wait()


def run_dtgcal(dtgcal, args, log, signal_after=None, sig=None):
    """Runs dtgcal ARGS; with signal_after, sends `sig` after that many seconds (if it still
    runs). Returns (exit status as the shell reports it, stderr text, wall seconds)."""
    t0 = time.monotonic()
    err_path = log + ".err"
    with open(err_path, "w") as err:
        proc = subprocess.Popen([dtgcal] + args, stdin=subprocess.DEVNULL,
                                stdout=subprocess.DEVNULL, stderr=err)
        if signal_after is not None:
            try:
                proc.wait(timeout=signal_after)
            except subprocess.TimeoutExpired:
                proc.send_signal(sig)
        try:
            proc.wait(timeout=300)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    code = proc.returncode
    code = 128 - code if code < 0 else code
    with open(err_path) as f:
        text = f.read()
    return code, text, time.monotonic() - t0


def check_archive(db, session):
    """Independent read of the archive: counts, overlaps, gaps, integrity."""
    con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
    try:
        integrity = con.execute("PRAGMA integrity_check").fetchone()[0]
        fk = con.execute("PRAGMA foreign_key_check").fetchall()
        row = con.execute("SELECT id, state FROM sessions WHERE name = ?",
                          (session,)).fetchone()
        if row is None:  # never created: every run stopped before its session existed
            return {"integrity": integrity, "state": "none", "lost": 0, "dup": 0,
                    "incomplete": 8, "rode_out": 0}
        sid, state = row
        lost = dup = 0
        incomplete = 0
        for pid, planned in con.execute(
                "SELECT id, planned_samples FROM positions WHERE session_id = ?", (sid,)):
            ms = con.execute("SELECT id FROM measurements WHERE position_id = ? AND "
                             "state = 'complete'", (pid,)).fetchall()
            if len(ms) != 1:
                incomplete += 1
                lost += planned if not ms else 0
                if len(ms) > 1:
                    dup += (len(ms) - 1) * planned
                continue
            chunks = con.execute("SELECT first_seq, count, length(data) FROM sample_chunks "
                                 "WHERE measurement_id = ? ORDER BY first_seq",
                                 (ms[0][0],)).fetchall()
            stored = 0
            expect = None
            for first, count, nbytes in chunks:
                if nbytes != 24 * count:
                    lost += count
                if expect is not None and first < expect:
                    dup += expect - first
                elif expect is not None and first > expect:
                    lost += first - expect
                expect = first + count
                stored += count
            if stored > planned:
                dup += stored - planned
            elif stored < planned:
                lost += planned - stored
        # Faults the run rode out without stopping: reconnections, repeated commands.
        rode_out = con.execute("SELECT count(*) FROM events WHERE session_id = ? AND kind IN "
                               "('link', 'retry')", (sid,)).fetchone()[0]
        return {"integrity": integrity + ("" if not fk else " fk:%d" % len(fk)),
                "state": state, "lost": lost, "dup": dup, "incomplete": incomplete,
                "rode_out": rode_out}
    finally:
        con.close()


def has_session(db, name):
    if not os.path.exists(db):
        return False
    try:
        con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
        try:
            return con.execute("SELECT count(*) FROM sessions WHERE name = ?",
                               (name,)).fetchone()[0] > 0
        finally:
            con.close()
    except sqlite3.Error:
        return False


def listed_state(dtgcal, db, name):
    listed = subprocess.run([dtgcal, "sessions", db], capture_output=True, text=True)
    return next((l.split()[1] for l in listed.stdout.splitlines() if l.startswith(name + " ")),
                "?")


def mount_tmpfs(path, size):
    return subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%s" % size, "tmpfs", path],
                          capture_output=True).returncode == 0


def hold_write_lock(db, after_s, for_s, held):
    """Another program's write transaction: waits for the archive to exist, then holds
    BEGIN IMMEDIATE for `for_s` seconds. Sets held["t"] when the lock is taken."""
    deadline = time.monotonic() + after_s + 10
    time.sleep(after_s)
    while not os.path.exists(db) and time.monotonic() < deadline:
        time.sleep(0.02)
    try:
        # mode=rw: never create the file; a wait for the run's own short transactions.
        con = sqlite3.connect("file:%s?mode=rw" % db, uri=True, timeout=8,
                              isolation_level=None)
        con.execute("BEGIN IMMEDIATE")
        held["t"] = time.monotonic()
        time.sleep(for_s)
        con.execute("ROLLBACK")
        con.close()
    except sqlite3.Error as e:
        held["error"] = str(e)


def unexplained_remeasures(db, session):
    """Complete measurements superseded although the position's opposite partner (same start,
    theta, phi + 180) had its own complete (or later superseded) measurement in the same turn-on:
    those were measured again for nothing."""
    con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
    try:
        rows = con.execute(
            "SELECT m.id, m.turn_on_id, p.id, p.start_id, p.theta_deg, p.phi_deg FROM measurements"
            " m JOIN positions p ON p.id = m.position_id JOIN sessions s ON s.id = p.session_id"
            " WHERE s.name = ? AND m.state = 'superseded'", (session,)).fetchall()
        bad = 0
        for mid, turn_on, pid, start, theta, phi in rows:
            partner_done = con.execute(
                "SELECT count(*) FROM measurements m JOIN positions q ON q.id = m.position_id"
                " WHERE m.turn_on_id = ? AND q.session_id = (SELECT session_id FROM positions"
                " WHERE id = ?) AND q.start_id = ? AND q.theta_deg = ? AND q.id != ? AND"
                " abs(abs(q.phi_deg - ?) - 180) < 1e-9 AND m.state IN ('complete', 'superseded')",
                (turn_on, pid, start, theta, pid, phi)).fetchone()[0]
            bad += partner_done > 0
        return len(rows), bad
    finally:
        con.close()


def zero_pages(db, rng):
    """Zeroes 8 KiB at a random page-aligned offset past the header page, after folding the WAL
    into the file. Returns whether SQLite's own integrity_check then fails."""
    con = sqlite3.connect(db)
    con.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    con.close()
    size = os.path.getsize(db)
    pages = size // 4096
    if pages < 4:
        return False
    offset = 4096 * rng.randrange(1, pages - 1)
    with open(db, "r+b") as f:
        f.seek(offset)
        f.write(b"\0" * min(8192, size - offset))
    con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
    try:
        return con.execute("PRAGMA integrity_check").fetchone()[0] != "ok"
    except sqlite3.DatabaseError:
        return True
    finally:
        con.close()


def file_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def one_session(index, opts, can_mount):
    rng = random.Random(opts.seed * 1000003 + index)
    names = [n for n, w in SCENARIOS for _ in range(w) if n != "disk-full" or can_mount]
    scenario = rng.choice(names)
    work = tempfile.mkdtemp(prefix="dtgfault-%03d-" % index, dir=opts.workdir)
    plan = os.path.join(work, "plan.yaml")
    with open(plan, "w") as f:
        f.write(PLAN)
    db_dir = work
    mounted = False
    if scenario == "disk-full":
        db_dir = os.path.join(work, "disk")
        os.mkdir(db_dir)
        mounted = mount_tmpfs(db_dir, "%dk" % rng.choice([16, 24, 32, 48, 64]))
    db = os.path.join(db_dir, "a.db")
    name = "f%03d" % index
    seed = str(rng.randrange(1, 1 << 30))
    emulator = None
    backend = ["--backend", "sim"]
    first = ["run", "--plan", plan, "--archive", db, "--session", name, "--seed", seed,
             "--sim-model", "first-order"]
    signal_after = sig = None
    faults = ""
    if scenario in ("link-drop", "garble", "emulator-kill-9"):
        if scenario == "link-drop":
            faults = "link-drop:after=%d:for=%.1f" % (rng.randrange(5, 250),
                                                       rng.uniform(0.3, 4.0))
        elif scenario == "garble":
            faults = "garble:p=%.3f:seed=%d" % (rng.uniform(0.005, 0.08), rng.randrange(1, 999))
        # At 300x the plan's ~6 device minutes take ~1.5 wall s: time for a kill to land mid-run.
        emulator = Emulator(opts.dtgcal, faults, int(seed), work,
                            "300" if scenario == "emulator-kill-9" else "max")
        # A real backend has no default site: the first run names it, resumes take the
        # archive's.
        first[1:1] = ["--lat", "55.75"]  # before --sim-model: kept by the fresh rerun below
        # A real backend's session names its operator (no $USER in a CI container).
        backend = ["--backend", "tcp:" + emulator.address, "--operator", "campaign",
                   "--link-timeout",
                   "%.1f" % rng.uniform(1.0, 5.0), "--reply-timeout", "5"]
        if scenario == "emulator-kill-9":
            signal_after, sig = rng.uniform(0.05, 1.4), signal.SIGKILL
    elif scenario == "wrong-code":
        first += ["--faults", "wrong-code:move=%d" % rng.randrange(1, 12)]
    elif scenario == "stuck":
        first += ["--faults", "stuck:move=%d" % rng.randrange(1, 12)]
    elif scenario == "rotor-stop":
        first += ["--faults", "rotor-stop:at=%.1f" % rng.uniform(5.0, 250.0)]
    elif scenario in ("lock-held", "second-writer"):
        first += ["--time-scale", "300"]
    elif scenario in ("kill-9", "sigint", "sigterm"):
        sig = {"kill-9": signal.SIGKILL, "sigint": signal.SIGINT,
               "sigterm": signal.SIGTERM}[scenario]
        # At 300x the run takes ~1.5 wall s (at max 0.15 s: most signals would come too late).
        first += ["--time-scale", "300"]
        signal_after = rng.uniform(0.05, 1.4)
    result = {"index": index, "scenario": scenario, "faults": faults, "exits": [],
              "violations": 0, "bad_exits": 0, "message_missing": 0, "recovery_s": 0.0,
              "disk_full_hit": False, "skipped": "", "unsafe_after_link_loss": 0,
              "running_after_kill": 0, "superseded": 0, "remeasured_for_nothing": 0,
              "holder_unnamed": 0, "damaged_taken": 0, "damage_seen": 0}
    if scenario == "disk-full" and not mounted:
        result["skipped"] = "tmpfs mount failed"
    try:
        helper = None
        held = {}
        second = {}
        if scenario == "lock-held":
            helper = threading.Thread(target=hold_write_lock, args=(
                db, rng.uniform(0.1, 1.2), rng.uniform(3.0, 25.0), held))
        elif scenario == "second-writer":
            def second_writer():
                second["result"] = run_dtgcal(opts.dtgcal, [
                    "certify", "--backend", "sim", "--archive", db, "--seed",
                    str(rng.randrange(1, 1 << 30))], os.path.join(work, "second"))
            helper = threading.Thread(target=second_writer)
        if helper:
            helper.start()
        code, err, _ = run_dtgcal(opts.dtgcal, first + backend, os.path.join(work, "run0"),
                                  signal_after, sig)
        if helper:
            helper.join()
        if scenario == "lock-held" and "[archive.busy]" in err and \
                "by process %d" % os.getpid() not in err:
            result["holder_unnamed"] += 1
        if scenario == "second-writer":
            second_code, second_err, _ = second["result"]
            result["exits"].append(second_code)
            if second_code != 0:
                result["violations"] += 1
                print("second writer: exit %d: %s" % (second_code, second_err.strip()[-300:]),
                      file=sys.stderr)
        t_fault = time.monotonic()
        result["exits"].append(code)
        logs = [err]
        if scenario in ("sigint", "sigterm") and code == 130 and "interrupted;" not in err:
            result["message_missing"] += 1
        if scenario == "disk-full":
            result["disk_full_hit"] = code != 0
            if mounted:  # free space: the operator grows the disk
                subprocess.run(["mount", "-o", "remount,size=64m", db_dir], check=False)
        # A stop that was not a kill must leave the gyro safe (read back over the protocol),
        # except when the link itself was down at the end: then making it safe is best effort
        # (docs/hardware.md), and the next run makes it safe first; counted apart.
        if emulator and code not in (0, 128 + signal.SIGKILL):
            st = gyro_status(emulator.address)
            unsafe = st is None or st[0] or st[1]
            if unsafe and scenario == "link-drop" and "link.lost" in err:
                result["unsafe_after_link_loss"] += 1
            elif unsafe:
                result["violations"] += 1
        # A killed run's session must read interrupted at once (its process is gone), not
        # running: what `dtgcal sessions` lists before anything resumes it.
        if code == 128 + signal.SIGKILL and has_session(db, name):
            state = listed_state(opts.dtgcal, db, name)
            result["after_kill"] = state
            if state not in ("interrupted", "complete"):
                result["running_after_kill"] += 1
        complete = code == 0
        fresh = first[:first.index("--sim-model") + 2]  # without faults or a time scale
        for attempt in range(MAX_RESUMES):
            if complete:
                break
            # A run stopped before its session existed (a full disk at creation) starts again.
            args = (["run", "--resume", name, "--archive", db] if has_session(db, name)
                    else fresh)
            rc, err, _ = run_dtgcal(opts.dtgcal, args + backend,
                                    os.path.join(work, "resume%d" % attempt))
            result["exits"].append(rc)
            logs.append(err)
            complete = rc == 0
        if code != 0:
            result["recovery_s"] = time.monotonic() - t_fault
        for c in result["exits"]:
            if c not in ALLOWED_EXITS and not (c == 128 + signal.SIGKILL and sig == signal.SIGKILL):
                result["bad_exits"] += 1
        for text in logs:
            if "device.interlock" in text or "ERR -221" in text or "-221," in text:
                result["violations"] += 1
        if scenario == "damaged" and complete:
            # The archive is damaged after the run; a writer (a new session) must refuse it
            # whenever SQLite's own check fails, and leave the file as it was.
            damaged = zero_pages(db, rng)
            before = file_bytes(db)
            rc, err, _ = run_dtgcal(opts.dtgcal, ["run", "--plan", plan, "--archive", db,
                                                  "--session", name + "-after", "--seed", seed,
                                                  "--sim-model", "first-order"] + backend,
                                    os.path.join(work, "after-damage"))
            result["exits"].append(rc)
            if damaged:
                result["damage_seen"] += 1
                if rc != 2 or "[archive.damaged]" not in err or file_bytes(db) != before:
                    result["damaged_taken"] += 1
                    print("damaged archive: exit %d: %s" % (rc, err.strip()[-300:]),
                          file=sys.stderr)
            # The damaged file is not the session's: its check below would read garbage.
            result.update({"integrity": "ok", "state": "complete", "lost": 0, "dup": 0,
                           "incomplete": 0, "rode_out": 0, "listed_state": "complete"})
            result["completed"] = True
        elif os.path.exists(db):
            result["superseded"], result["remeasured_for_nothing"] = \
                unexplained_remeasures(db, name)
            result.update(check_archive(db, name))
            result["listed_state"] = listed_state(opts.dtgcal, db, name)
        else:
            result.update({"integrity": "no archive", "state": "none", "lost": 0, "dup": 0,
                           "incomplete": 8, "listed_state": "?", "rode_out": 0})
        if scenario != "damaged" or not complete:
            result["completed"] = complete and result["state"] == "complete" and \
                result["incomplete"] == 0
    finally:
        if emulator:
            emulator.close()
        if mounted:
            subprocess.run(["umount", db_dir], check=False)
        if not opts.keep:
            subprocess.run(["rm", "-rf", work], check=False)
    return result


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dtgcal", default="build/dtgcal")
    ap.add_argument("--sessions", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="", help="also write the table (Markdown) to this file")
    ap.add_argument("--workdir", default=None, help="where session directories go (temp dir)")
    ap.add_argument("--keep", action="store_true", help="keep every session's directory")
    opts = ap.parse_args()
    opts.dtgcal = os.path.abspath(opts.dtgcal)
    can_mount = False
    if os.geteuid() == 0:
        probe = tempfile.mkdtemp(prefix="dtgfault-probe-", dir=opts.workdir)
        can_mount = mount_tmpfs(probe, "64k")
        if can_mount:
            subprocess.run(["umount", probe], check=False)
        os.rmdir(probe)
    t0 = time.monotonic()
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=opts.jobs) as pool:
        futures = [pool.submit(one_session, i, opts, can_mount) for i in range(opts.sessions)]
        for f in concurrent.futures.as_completed(futures):
            r = f.result()
            results.append(r)
            if not r["completed"] or r["lost"] or r["dup"] or r["violations"] or \
                    r["bad_exits"] or r["remeasured_for_nothing"] or r["holder_unnamed"] or \
                    r["damaged_taken"]:
                print("session %d (%s %s): completed=%s lost=%d dup=%d violations=%d exits=%s "
                      "integrity=%s" % (r["index"], r["scenario"], r["faults"], r["completed"],
                                        r["lost"], r["dup"], r["violations"], r["exits"],
                                        r["integrity"]), file=sys.stderr)
    wall = time.monotonic() - t0
    results.sort(key=lambda r: r["index"])
    by = {}
    for r in results:
        by.setdefault(r["scenario"], []).append(r)
    rows = []
    for scenario, rs in sorted(by.items()):
        rows.append((scenario, len(rs), sum(r["completed"] for r in rs),
                     sum(r["exits"][0] != 0 for r in rs), sum(r["rode_out"] > 0 for r in rs),
                     sum(r["lost"] for r in rs),
                     sum(r["dup"] for r in rs), sum(r["violations"] for r in rs),
                     sum(r["bad_exits"] for r in rs), sum(r["message_missing"] for r in rs),
                     sum(r["integrity"] == "ok" for r in rs),
                     sum(r["superseded"] for r in rs), sum(r["remeasured_for_nothing"] for r in rs),
                     sum(r["holder_unnamed"] for r in rs),
                     "%d/%d" % (sum(r["damaged_taken"] for r in rs),
                                sum(r["damage_seen"] for r in rs)),
                     max(r["recovery_s"] for r in rs)))
    total = ("all", len(results), sum(r["completed"] for r in results),
             sum(r["exits"][0] != 0 for r in results), sum(r["rode_out"] > 0 for r in results),
             sum(r["lost"] for r in results),
             sum(r["dup"] for r in results), sum(r["violations"] for r in results),
             sum(r["bad_exits"] for r in results), sum(r["message_missing"] for r in results),
             sum(r["integrity"] == "ok" for r in results),
             sum(r["superseded"] for r in results),
             sum(r["remeasured_for_nothing"] for r in results),
             sum(r["holder_unnamed"] for r in results),
             "%d/%d" % (sum(r["damaged_taken"] for r in results),
                        sum(r["damage_seen"] for r in results)),
             max(r["recovery_s"] for r in results) if results else 0.0)
    head = ("scenario", "sessions", "completed", "first run stopped", "rode out in run",
            "samples lost", "duplicated",
            "safety violations", "bad exits", "no interrupt msg", "integrity ok",
            "complete re-measured (partner rule)", "re-measured for nothing",
            "busy without holder", "damaged taken/seen", "worst recovery s")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in rows + [total]:
        lines.append("| " + " | ".join(("%.2f" % v) if isinstance(v, float) else str(v)
                                       for v in row) + " |")
    orphan = sum(r.get("listed_state") == "running" for r in results) + \
        sum(r["running_after_kill"] for r in results)
    kills = [r for r in results if "after_kill" in r]
    notes = ["", "date: %s UTC; %d sessions, seed %d, %d jobs, %.0f s wall" %
             (datetime.datetime.utcnow().strftime("%Y-%m-%d %H:%M"), len(results), opts.seed,
              opts.jobs, wall),
             "killed runs whose session `dtgcal sessions` listed before the resume: %d, as "
             "interrupted: %d, complete: %d, running: %d" % (
                 len(kills), sum(r["after_kill"] == "interrupted" for r in kills),
                 sum(r["after_kill"] == "complete" for r in kills),
                 sum(r["running_after_kill"] for r in results)),
             "sessions listed as running at the end: %d" % sum(
                 r.get("listed_state") == "running" for r in results),
             "link-drop stops (link.lost) that left the gyro running, the link being down: %d"
             % sum(r["unsafe_after_link_loss"] for r in results),
             "disk full: " + ("tmpfs of 16-64 KiB, remounted at 64 MiB before the resume"
                              if can_mount else "skipped (needs root to mount a tmpfs)")]
    disk = by.get("disk-full", [])
    if disk:
        notes.append("disk-full sessions whose first run failed: %d of %d; their first exit "
                     "statuses: %s" % (sum(r["disk_full_hit"] for r in disk), len(disk),
                                       sorted({r["exits"][0] for r in disk})))
    text = "\n".join(lines + [notes[0]] + ["- " + n for n in notes[1:]]) + "\n"
    print(text)
    if opts.out:
        with open(opts.out, "w") as f:
            f.write(text)
    bad = total[1] - total[2] + sum(total[5:10]) + orphan + (total[1] - total[10]) + \
        total[12] + total[13] + sum(r["damaged_taken"] for r in results)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
