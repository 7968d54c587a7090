#!/usr/bin/env python3
"""Runs every command of the README's "Using it" block as a newcomer would, in a fresh
directory, and checks each one's exit status: 0, or the status its comment announces ("# exit 3:
why", a refusal shown on purpose, which must then print "dtgcal: error:" and an id); for every
solve or certify that succeeds, a converged, consistent result (no NO_CONVERGENCE, no
INCONSISTENT, a consistency line). A command left running in the background (the emulator, "&")
must still be running when the block ends. Placeholders are filled from earlier output: PORT
from the emulator's "listening on" line, NAME from the first certify's "session NAME" line.

Usage: readme_commands_test.py --dtgcal BUILD/dtgcal --root SOURCE_DIR
"""
import argparse
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile


def readme_commands(readme):
    """The block's commands as (command, expected exit status), continuation lines joined."""
    text = open(readme).read()
    block = re.search(r"## Using it\s+```sh\n(.*?)```", text, re.S)
    if not block:
        sys.exit("README.md: no ```sh block under '## Using it'")
    commands, current, expected = [], "", 0
    for raw in block.group(1).splitlines():
        line, comment = (raw.split("  #", 1) if "  #" in raw else (raw, ""))
        line = line.rstrip()
        m = re.match(r"\s*exit (\d+)\b", comment)
        if m:
            expected = int(m.group(1))
        if line.endswith("\\"):
            current += line[:-1] + " "
            continue
        current += line
        if current.strip():
            commands.append((current.strip(), expected))
        current, expected = "", 0
    return commands


def check_result(cmd, out):
    problems = []
    if "NO_CONVERGENCE" in out:
        problems.append("did not converge")
    if "INCONSISTENT" in out:
        problems.append("inconsistent")
    if "consistency:" not in out:
        problems.append("no consistency line")
    if "unobservable direction" in out:
        problems.append("unobservable directions")
    return problems


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", required=True)
    ap.add_argument("--root", required=True)
    args = ap.parse_args()
    commands = readme_commands(os.path.join(args.root, "README.md"))
    failures = []
    emulator = None
    port, name = None, None
    with tempfile.TemporaryDirectory() as work:
        os.symlink(os.path.join(args.root, "data"), os.path.join(work, "data"))
        try:
            for cmd, expected in commands:
                if port:
                    cmd = cmd.replace("PORT", port)
                if name:
                    cmd = cmd.replace("--session NAME", "--session " + name)
                argv = shlex.split(cmd.rstrip("&").strip())
                if argv[0] == "build/dtgcal":
                    argv[0] = args.dtgcal
                # A simulated session draws its seed: pinned here, so that the test cannot meet
                # the consistency gate's 1e-3 of honest refusals.
                if argv[1] in ("run", "certify") and "--seed" not in argv:
                    argv += ["--seed", "1"]
                if cmd.endswith("&"):
                    emulator = subprocess.Popen(argv, cwd=work, stdout=subprocess.PIPE, text=True)
                    first = emulator.stdout.readline()
                    m = re.search(r"listening on \S+:(\d+)", first)
                    if not m:
                        failures.append("%s: no 'listening on' line: %r" % (cmd, first))
                        break
                    port = m.group(1)
                    continue
                p = subprocess.run(argv, cwd=work, capture_output=True, text=True, timeout=600)
                out = p.stdout + p.stderr
                if p.returncode != expected:
                    failures.append("%s: exit %d, the README says %d\n%s"
                                    % (cmd, p.returncode, expected, out[-1500:]))
                    continue
                if expected != 0:
                    # A refusal shown on purpose must be one: an error line with its id.
                    if not re.search(r"^dtgcal: error: .*\[[a-z-]+\.[a-z-]+\]\s*$", p.stderr,
                                     re.M | re.S):
                        failures.append("%s: exit %d without an error line and id\n%s"
                                        % (cmd, p.returncode, p.stderr[-1500:]))
                    print("ok   %s  (exit %d, as the README says)" % (cmd, expected))
                    continue
                if argv[1] in ("solve", "certify") and "--help" not in argv:
                    for problem in check_result(cmd, out):
                        failures.append("%s: %s\n%s" % (cmd, problem, p.stdout[-2500:]))
                if argv[1] == "certify" and not name:
                    m = re.search(r"^session (\S+) \(archive", p.stdout, re.M)
                    name = m.group(1) if m else None
                print("ok   %s" % cmd)
        finally:
            if emulator:
                # The background command must have lasted the whole block.
                if emulator.poll() is not None:
                    failures.append("the emulator exited early, status %d" % emulator.returncode)
                emulator.terminate()
                emulator.wait(timeout=10)
    for f in failures:
        print("FAIL " + f)
    run = len(commands) - (1 if emulator else 0)
    print("%d of %d README commands passed" % (run - len(failures), run))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
