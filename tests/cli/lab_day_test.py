#!/usr/bin/env python3
"""Runs every command of docs/lab-day.md, in the page's order, in a fresh directory on the
simulator, and checks each one's exit status: 0, or the status its comment announces ("# exit 2:
why", a refusal shown on purpose, which must then print one "dtgcal: error: ... [id]" line). Every
certify must give a converged, consistent result. Then what the day left is read back from the
archive with sqlite3 and from the files, independently of dtgcal's own report: the gyros are
recorded by the serials given, each simulated session has a seed of its own, the stand has two
passport versions, the certificate of "latest" is that of the newest session by creation time,
and the gyro certified twice has a repeatability that is not 0.

The page's sessions draw their seeds; here each run and certify without --seed is given one
(1001, 1002, ... in page order), so that the test is the same every time (a drawn seed fails the
consistency gate at its level, 1e-3, now and then, as a real session does).

Usage: lab_day_test.py --dtgcal BUILD/dtgcal --root SOURCE_DIR
"""
import argparse
import json
import os
import re
import shlex
import sqlite3
import subprocess
import sys
import tempfile


def page_commands(page):
    """Every ```sh block's commands as (command, expected exit), continuation lines joined."""
    text = open(page).read()
    commands = []
    for block in re.findall(r"```sh\n(.*?)```", text, re.S):
        current, expected = "", 0
        for raw in block.splitlines():
            line, comment = (raw.split("  #", 1) if "  #" in raw else (raw, ""))
            m = re.match(r"\s*exit (\d+)\b", comment)
            if m:
                expected = int(m.group(1))
            line = line.rstrip()
            if line.endswith("\\"):
                current += line[:-1] + " "
                continue
            current += line
            if current.strip():
                commands.append((current.strip(), expected))
            current, expected = "", 0
    return commands


def check_facts(work):
    """What the day must have left, read without dtgcal."""
    problems = []
    db = sqlite3.connect(os.path.join(work, "lab.db"))
    rows = db.execute(
        "SELECT s.name, s.created_utc, s.id, g.serial, s.backend_options_json FROM sessions s "
        "JOIN gyros g ON g.id = s.gyro_id ORDER BY s.id").fetchall()
    serials = [r[3] for r in rows]
    for serial in ("REF-01", "GVK6-0101", "GVK6-0102", "GVK6-0103"):
        if serial not in serials:
            problems.append("no session of gyro %s (sessions: %s)" % (serial, serials))
    options = [json.loads(r[4]) for r in rows]
    if any(o.get("reported_gyro_serial") != "GVK6-T2" for o in options):
        problems.append("the simulator's own serial is not kept beside the given one: %s"
                        % [o.get("reported_gyro_serial") for o in options])
    seeds = [o.get("seed") for o in options]
    if len(set(seeds)) != len(seeds):
        problems.append("simulated sessions share seeds: %s" % seeds)
    versions = db.execute("SELECT version FROM stand_passports ORDER BY version").fetchall()
    if [v[0] for v in versions] != [1, 2]:
        problems.append("stand passport versions %s, expected [1, 2]" % versions)
    # The certificate of `latest` (section 4) is of the newest session when it was written: the
    # third gyro's certification, the last session created before it.
    certify_rows = [r for r in rows if r[3] == "GVK6-0103"]
    latest = json.load(open(os.path.join(work, "cert/latest/certificate.json")))
    newest_then = max((r for r in rows if r[2] <= certify_rows[0][2]), key=lambda r: (r[1], r[2]))
    if latest["session"]["name"] != newest_then[0]:
        problems.append("report --session latest certified %s, the newest session was %s"
                        % (latest["session"]["name"], newest_then[0]))
    for serial in ("GVK6-0101", "GVK6-0102"):
        c = json.load(open(os.path.join(work, "cert", serial, "certificate.json")))
        if c["session"]["gyro"] != serial:
            problems.append("report --gyro %s certified gyro %s" % (serial, c["session"]["gyro"]))
    # The approval (section 4): stored once, by the signatory whose key keygen made and wrote into
    # the lab file's copy, which is the shipped example with that one line more.
    approvals = db.execute("SELECT number, signatory, public_key FROM approvals").fetchall()
    key_file = open(os.path.join(work, "a-n-example.key")).read()
    lab_copy = open(os.path.join(work, "lab.yaml")).read().splitlines()
    shipped = open(os.path.join(work, "data", "labs", "example-lab.yaml")).read().splitlines()
    added = [line for line in lab_copy if line not in shipped]
    if len(approvals) != 1 or approvals[0][1] != "A. N. Example":
        problems.append("approvals stored: %s, expected one by A. N. Example" % approvals)
    elif (len(lab_copy) != len(shipped) + 1 or len(added) != 1
          or added[0].strip() != "public_key: " + approvals[0][2]):
        problems.append("lab.yaml is not the example with the approval's key added: %s" % added)
    elif "\npublic_key: " + approvals[0][2] + "\n" not in key_file:
        problems.append("the key file does not hold the approval's public key")
    history = json.load(open(os.path.join(work, "history-0101.json")))
    if len(history["results"]) != 2:
        problems.append("GVK6-0101 has %d results, expected 2" % len(history["results"]))
    sd = history["repeatability"]["parameters"]["Kx"]["sd"]
    if not sd or sd <= 0:
        problems.append("GVK6-0101's Kx repeatability is %r: the sessions were not independent" % sd)
    return problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", required=True)
    ap.add_argument("--root", required=True)
    args = ap.parse_args()
    commands = page_commands(os.path.join(args.root, "docs", "lab-day.md"))
    failures = []
    seeds = 0
    with tempfile.TemporaryDirectory() as work:
        os.symlink(os.path.join(args.root, "data"), os.path.join(work, "data"))
        for cmd, expected in commands:
            argv = shlex.split(cmd)
            if argv[0] != "build/dtgcal":
                failures.append("%s: not a dtgcal command" % cmd)
                continue
            argv[0] = args.dtgcal
            if argv[1] in ("run", "certify") and "--seed" not in argv:
                seeds += 1
                argv += ["--seed", str(1000 + seeds)]
            p = subprocess.run(argv, cwd=work, capture_output=True, text=True, timeout=600)
            if p.returncode != expected:
                failures.append("%s: exit %d, the page says %d\n%s"
                                % (cmd, p.returncode, expected, (p.stdout + p.stderr)[-2000:]))
                continue
            if argv[1] == "verify":
                word = "VALID" if expected == 0 else "INVALID"
                if not p.stdout.startswith(word):
                    failures.append("%s: exit %d without %s first\n%s"
                                    % (cmd, p.returncode, word, p.stdout[-1500:]))
            elif expected != 0:
                if not re.fullmatch(r"dtgcal: error: .*\[[a-z_-]+\.[a-z_.-]+\]\n", p.stderr):
                    failures.append("%s: exit %d without one error line and id\n%s"
                                    % (cmd, p.returncode, p.stderr[-1500:]))
            elif argv[1] == "certify":
                out = p.stdout
                if "INCONSISTENT" in out or "NO_CONVERGENCE" in out or "consistency:" not in out:
                    failures.append("%s: not a consistent, converged result\n%s" % (cmd, out))
            print("ok   %s%s" % (cmd, "" if expected == 0 else "  (exit %d)" % expected))
        if not failures:
            failures += check_facts(work)
    for f in failures:
        print("FAIL " + f)
    print("%d commands of docs/lab-day.md, %d failure(s)" % (len(commands), len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
