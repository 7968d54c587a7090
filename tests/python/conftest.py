"""Shared fixtures: the dtgcal module and CLI installed in DTG_PYTHON_PREFIX (tests/package), and
the source tree's data (DTG_SOURCE_DIR). Run by CTest (tests/python/CMakeLists.txt); by hand:

  DTG_PYTHON_PREFIX=build/package-test/prefix DTG_SOURCE_DIR=$PWD /usr/bin/python3 -m pytest tests/python
"""
import glob
import threading
import time
import json
import os
import subprocess
import sys
import threading
import time

import pytest

PREFIX = os.environ["DTG_PYTHON_PREFIX"]
SOURCE = os.environ["DTG_SOURCE_DIR"]
# The installed package, never a copy elsewhere on the path.
sys.path.insert(0, glob.glob(os.path.join(PREFIX, "lib", "python3*", "dist-packages"))[0])

import dtgcal  # noqa: E402

DTGCAL = os.path.join(PREFIX, "bin", "dtgcal")
EXAMPLES = os.path.join(SOURCE, "data", "examples")
PLANS = os.path.join(SOURCE, "data", "plans")
GYROS = os.path.join(SOURCE, "data", "gyros")
LAT = 55.75  # the examples' site (data/examples/table2-truth.json)


def run_cli(*args, check=True):
    """Runs the installed dtgcal; returns the CompletedProcess."""
    p = subprocess.run([DTGCAL, *map(str, args)], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("dtgcal %s: exit %d\n%s" % (" ".join(map(str, args)), p.returncode,
                                                          p.stderr))
    return p


def assert_releases_the_gil(call):
    """Runs call() in a thread while this one keeps time: with the GIL released inside the call,
    marks fall inside its window (held, they could only fall before it enters C++ and after it
    returns)."""
    window, marks, done = {}, [], threading.Event()

    def worker():
        window["enter"] = time.perf_counter()
        call()
        window["exit"] = time.perf_counter()
        done.set()

    t = threading.Thread(target=worker)
    t.start()
    while not done.is_set():
        marks.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    duration = window["exit"] - window["enter"]
    inside = [m for m in marks
              if window["enter"] + 0.1 * duration < m < window["exit"] - 0.1 * duration]
    assert duration > 0.02  # long enough for a thread switch (5 ms) to matter
    assert len(inside) >= 5, (duration, len(marks))


def read_json(path):
    with open(path) as f:
        return json.load(f)


@pytest.fixture(scope="session")
def truth():
    return read_json(os.path.join(EXAMPLES, "table2-truth.json"))


def assert_documents_close(got, expected, rel=1e-9, abs_=1e-12, path=""):
    """got == expected, numbers within rel (or abs_ near 0). The fits' last digits depend on the
    process's history (a dtgcal process always starts fresh; a Python session does not: measured
    at 1e-16 relative after an earlier simulate in the same process), so the round trips
    compare documents to 1e-9, far below any stated sigma and far above round-off. A result
    as Python holds it (numpy matrices and columns, math.inf) is compared as its document
    (dtgcal.as_document), the JSON the CLI writes."""
    if path == "":
        got, expected = dtgcal.as_document(got), dtgcal.as_document(expected)
    if isinstance(expected, dict):
        assert isinstance(got, dict) and list(got) == list(expected), path
        for k in expected:
            assert_documents_close(got[k], expected[k], rel, abs_, path + "/" + k)
    elif isinstance(expected, list):
        assert isinstance(got, list) and len(got) == len(expected), path
        for i, (g, e) in enumerate(zip(got, expected)):
            assert_documents_close(g, e, rel, abs_, "%s/%d" % (path, i))
    elif isinstance(expected, float) and not isinstance(got, bool):
        assert got == pytest.approx(expected, rel=rel, abs=abs_), path
    else:
        assert got == expected, path
