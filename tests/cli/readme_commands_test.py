#!/usr/bin/env python3
"""Runs every command of the README's "Using it" block as a newcomer would, in a fresh
directory, and checks each: exit 0, and for every solve or certify a converged, consistent
result (no NO_CONVERGENCE, no INCONSISTENT, a consistency line). Placeholders are filled from
earlier output: PORT from the emulator's "listening on" line, NAME from the first certify's
"session NAME" line.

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
    text = open(readme).read()
    block = re.search(r"## Using it\s+```sh\n(.*?)```", text, re.S)
    if not block:
        sys.exit("README.md: no ```sh block under '## Using it'")
    lines, current = [], ""
    for raw in block.group(1).splitlines():
        line = raw.split("  #")[0].rstrip() if "  #" in raw else raw.rstrip()
        if line.endswith("\\"):
            current += line[:-1] + " "
            continue
        current += line
        if current.strip():
            lines.append(current.strip())
        current = ""
    return lines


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
            for cmd in commands:
                if port:
                    cmd = cmd.replace("PORT", port)
                if name:
                    cmd = cmd.replace("--session NAME", "--session " + name)
                argv = shlex.split(cmd.rstrip("&").strip())
                if argv[0] == "build/dtgcal":
                    argv[0] = args.dtgcal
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
                if p.returncode != 0:
                    failures.append("%s: exit %d\n%s" % (cmd, p.returncode, out[-1500:]))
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
                emulator.terminate()
                emulator.wait(timeout=10)
    for f in failures:
        print("FAIL " + f)
    print("%d of %d README commands passed" % (len(commands) - 1 - len(failures), len(commands) - 1))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
