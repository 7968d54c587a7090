"""Python as a first-class front end (issue 27, item 6; docs/python.md): numbers as numbers and
numpy where one computes (matrices, math.inf for an infinite dof), held parameters None as the
JSON's null, a result dict going back in, a clear ImportError without numpy; and certify
(simulator and a real stand over TCP, the emulator), report, history and the archive's listings
through the same requests as the CLI, compared with the installed CLI on the same inputs."""
import json
import math
import os
import signal
import subprocess
import sys

import numpy as np
import pytest

from conftest import (DTGCAL, EXAMPLES, LAT, PREFIX, assert_documents_close, dtgcal, read_json,
                      run_cli)

IDEAL = os.path.join(EXAMPLES, "table2-ideal.csv")


def test_numbers_are_numbers_and_matrices_numpy(tmp_path):
    run_cli("solve", IDEAL, "--lat", LAT, "--method", "joint", "--json", tmp_path / "cli.json")
    cli = read_json(tmp_path / "cli.json")
    r = dtgcal.solve(IDEAL, lat_deg=LAT, method="joint")
    g, c = r["gyros"][0], cli["gyros"][0]
    cov = g["covariance"]["matrix"]
    n = len(c["covariance"]["labels"])
    assert isinstance(cov, np.ndarray) and cov.dtype == np.float64 and cov.shape == (n, n)
    np.testing.assert_allclose(cov, np.array(c["covariance"]["matrix"]), rtol=1e-9, atol=1e-15)
    for name, p in g["parameters"].items():
        q = c["parameters"][name]
        if "dof" in q:  # the JSON's "inf" (every noise level known) is math.inf, a float
            assert q["dof"] == "inf" and p["dof"] == math.inf and isinstance(p["dof"], float)
    # A held parameter: sigma None here as null in the JSON, on both sides; no dof, not fitted,
    # not in the covariance.
    assert c["parameters"]["wh"]["sigma"] is None and c["parameters"]["wh"]["fitted"] is False
    assert g["parameters"]["wh"]["sigma"] is None and g["parameters"]["wh"]["fitted"] is False
    assert "dof" not in g["parameters"]["wh"] and "wh" not in g["covariance"]["labels"]
    assert all(isinstance(p["sigma"], float) for n, p in g["parameters"].items() if n != "wh")
    assert_documents_close(r, cli)


def test_a_result_as_python_holds_it_goes_back_in(tmp_path):
    run_cli("solve", IDEAL, "--lat", LAT, "--json", tmp_path / "r.json")
    r = dtgcal.solve(IDEAL, lat_deg=LAT)  # numpy matrices, math.inf
    J = np.array([[0.0122, 0.1258], [0.0154, 0.1512]])
    from_dict = dtgcal.apply(r, J, theta_deg=[0, 90], phi_deg=0, start=["s1", "s2"])
    from_file = dtgcal.apply(tmp_path / "r.json", J, theta_deg=[0, 90], phi_deg=0,
                             start=["s1", "s2"])
    for key in ("wx_deg_h", "wy_deg_h", "sigma_wx_deg_h", "corr_wx_wy"):
        np.testing.assert_allclose(from_dict[key], from_file[key], rtol=1e-12)
    # as_document is json.dump-able and the CLI's document.
    doc = dtgcal.as_document(r)
    assert json.loads(json.dumps(doc)) == doc
    assert doc["gyros"][0]["parameters"]["Kx"]["dof"] == "inf"
    assert_documents_close(doc, read_json(tmp_path / "r.json"))


def test_import_without_numpy_is_a_clear_import_error():
    site = os.path.dirname(os.path.dirname(dtgcal.__file__))
    code = ("import sys; sys.modules['numpy'] = None; sys.path.insert(0, %r)\n"
            "try:\n    import dtgcal\nexcept ImportError as e:\n    print('ImportError:', e)\n"
            "else:\n    print('imported')\n" % site)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.startswith("ImportError: dtgcal needs numpy"), out.stdout
    assert sys.executable in out.stdout  # names the interpreter to install it for


def certify_both(tmp_path, name, **options):
    """certify through Python and through the CLI, same seed: the Python result and the CLI's
    --json."""
    py = dtgcal.certify(backend="sim", sim_model="first-order", archive=tmp_path / "py.db",
                        session=name, seed=5, lat_deg=LAT, **options)
    run_cli("certify", "--backend", "sim", "--sim-model", "first-order", "--archive",
            tmp_path / "cli.db", "--session", name, "--seed", "5", "--lat", LAT, "--json",
            tmp_path / (name + ".json"))
    return py, read_json(tmp_path / (name + ".json"))


def parameters(result):
    return {k: v["value"] for k, v in result["gyros"][0]["parameters"].items()}


def test_certify_report_history_and_listings_on_the_simulator(tmp_path):
    steps = []
    out, cli = certify_both(tmp_path, "run1", out_dir=tmp_path / "cert", pdf=False,
                            progress=steps.append)
    assert out["outcome"] == "complete" and out["session"] == "run1"
    assert out["result_id"] == 1 and isinstance(out["result_id"], int)
    for name, value in parameters(cli).items():  # the same session, the same numbers
        assert parameters(out["result"])[name] == pytest.approx(value, rel=1e-9, abs=1e-12), name
    assert isinstance(out["result"]["gyros"][0]["covariance"]["matrix"], np.ndarray)
    # The progress callback saw every position of the plan.
    assert {s["label"] for s in steps} == {"1A", "1B", "1C", "1D", "2A", "2B", "2C", "2D"}
    assert all(s["positions"] == 8 for s in steps)
    # The certificate written with it, and again by report (a new directory).
    assert out["report"]["pdf"] is None and os.path.exists(out["report"]["html"])
    rep = dtgcal.report(tmp_path / "py.db", session="latest", out_dir=tmp_path / "again",
                        pdf=False)
    assert rep["certificate_number"] == out["report"]["certificate_number"]
    cert = rep["certificate"]
    assert cert["format"] == "dtg-certificate/1"
    assert_documents_close(cert, read_json(rep["json"]))
    lines = {p["name"]: p["value"] for p in cert["parameters"]}
    for name, value in parameters(out["result"]).items():
        assert lines[name] == pytest.approx(value, rel=1e-12), name
    noise = cert["allan_noise"]
    assert [p["axis"] for p in noise] == ["x", "y"]
    assert isinstance(noise[0]["points"]["adev"], np.ndarray)
    # history: the CLI's dtg-gyro-history/1 of the same archive.
    gyro = out["result"]["gyros"][0]["id"]
    history = dtgcal.history(tmp_path / "py.db", gyro)
    run_cli("history", tmp_path / "py.db", "--gyro", gyro, "--json", tmp_path / "h.json")
    assert_documents_close(history, read_json(tmp_path / "h.json"))
    # The listings, as `dtgcal sessions` counts them: 8 of 8 positions, one result.
    listing = dtgcal.sessions(tmp_path / "py.db")
    assert [(s["name"], s["complete_positions"], s["planned_positions"], s["results"])
            for s in listing] == [("run1", 8, 8, 1)]
    table = run_cli("sessions", tmp_path / "py.db").stdout
    assert "run1" in table and " 8/8 " in table and "1 calibration result(s)" in table
    assert dtgcal.Archive(tmp_path / "py.db").sessions(events=True)[0]["events"]
    assert dtgcal.passports(tmp_path / "py.db") == []
    # Refusals name the keywords.
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.report(tmp_path / "py.db", session="run1", out_dir=tmp_path / "cert", pdf=False)
    assert e.value.id == "report.exists"
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.certify(backend="sim", archive=tmp_path / "x.db", temperature_c=95.0,
                       out_dir=tmp_path / "c")
    assert e.value.id == "request.temperature_c" and "temperature_c=95" in str(e.value)
    with pytest.raises(TypeError):
        dtgcal.certify(backend="sim", archive=tmp_path / "x.db", report=tmp_path / "c")
    assert not os.path.exists(tmp_path / "x.db")


@pytest.fixture
def emulator():
    """`dtgcal emulator` as a real stand whose base is turned by hand, on a free port."""
    p = subprocess.Popen([DTGCAL, "emulator", "--tcp", "127.0.0.1:0", "--manual-base",
                          "--sim-model", "first-order", "--seed", "3"],
                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        line = p.stdout.readline()
        assert line.startswith("listening on "), line
        yield "tcp:" + line.split()[-1]
    finally:
        p.kill()
        p.wait()


def test_certify_on_a_real_stand_asks_the_operator(tmp_path, emulator):
    # Nobody to turn the base: the run stops (hardware, exit 4), resumable.
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.certify(backend=emulator, operator="tester", lat_deg=LAT,
                       archive=tmp_path / "a.db", session="stand1")
    assert e.value.kind == 4 and e.value.id == "hw.no-operator"
    asked = []

    def operator(instruction):
        asked.append(instruction)
        return True

    out = dtgcal.certify(backend=emulator, operator="tester", lat_deg=LAT,
                         archive=tmp_path / "a.db", resume="stand1", prompt=operator)
    assert asked == ["turn the stand's base to 0 deg azimuth"]
    assert out["outcome"] == "complete" and out["session"] == "stand1"
    s = dtgcal.sessions(tmp_path / "a.db")[0]
    assert s["backend"] == emulator and s["operator"] == "tester" and s["results"] == 1
    assert out["result"]["gyros"][0]["id"] == s["gyro"]


def test_ctrl_c_stops_certify_resumable(tmp_path):
    db = tmp_path / "k.db"

    def ctrl_c_while_sampling(step):  # as the operator pressing Ctrl-C during the third position
        if step["position"] == 3 and step["phase"] == "sampling":
            os.kill(os.getpid(), signal.SIGINT)

    with pytest.raises(KeyboardInterrupt):
        dtgcal.certify(backend="sim", sim_model="first-order", archive=db, session="k1", seed=3,
                       lat_deg=LAT, progress=ctrl_c_while_sampling)
    s = dtgcal.sessions(db)[0]
    assert (s["name"], s["state"], s["results"]) == ("k1", "interrupted", 0)
    assert 2 <= s["complete_positions"] < 8
    out = dtgcal.certify(archive=db, resume="k1")
    assert out["outcome"] == "complete" and out["result_id"] == 1
