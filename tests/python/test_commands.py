"""simulate, evaluate_plan, run_study and Archive against the commands they mirror: the same
inputs give the same documents and numbers as `dtgcal simulate`, `plan --json`, `study run`,
`certify` + `export`."""
import csv
import os

import numpy as np
import pytest

from conftest import GYROS, LAT, PLANS, assert_documents_close, dtgcal, read_json, run_cli

PLAN = os.path.join(PLANS, "eight-position.yaml")
GYRO = os.path.join(GYROS, "table2.yaml")


def assert_columns_equal(a, b):
    assert list(a) == list(b)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.mark.parametrize("level", ["samples", "means"])
def test_simulate_matches_the_cli(tmp_path, level):
    run_cli("simulate", "--plan", PLAN, "--gyro", GYRO, "--lat", LAT, "--seed", 7, "--level",
            level, "--csv", tmp_path / "m.csv", "--truth-json", tmp_path / "t.json")
    s = dtgcal.simulate(PLAN, GYRO, lat_deg=LAT, seed=7, level=level)
    assert_columns_equal(s["measurements"], dtgcal.read_measurements(tmp_path / "m.csv"))
    assert s["truth"] == read_json(tmp_path / "t.json")


def test_simulate_with_dicts_and_samples(tmp_path):
    gyro = {"Kx": 74.932, "Ky": 74.437, "w0x": -1.1, "noise_current_sigma_mA": 0.001,
            "lock_repeatability_arcsec": 0}
    plan = {"format": "dtg-test-plan/1", "name": "two", "sample_rate_hz": 10, "dwell_s": 2,
            "settle_s": 1, "starts": [{"id": "s1", "positions": [
                {"label": "1A", "theta_deg": 0, "phi_deg": 0},
                {"label": "1B", "theta_deg": 0, "phi_deg": 90}]}]}
    s = dtgcal.simulate(plan, gyro, lat_deg=LAT, samples=True, samples_out=tmp_path / "raw.csv")
    raw = s["samples"]
    assert list(raw) == ["start", "position", "t_s", "Jx_mA", "Jy_mA"]
    assert (raw["position"] == "1A").sum() == 20 and (raw["position"] == "1B").sum() == 20
    # Each row's mean is the mean of its samples.
    m = s["measurements"]
    for k, label in enumerate(m["position"]):
        np.testing.assert_allclose(m["Jx_mA"][k], raw["Jx_mA"][raw["position"] == label].mean(),
                                   rtol=1e-12)
    assert os.path.getsize(tmp_path / "raw.csv") > 0


def test_evaluate_plan_matches_the_cli(tmp_path):
    for plan in ("eight-position.yaml", "four-azimuths.yaml"):
        path = os.path.join(PLANS, plan)
        run_cli("plan", path, "--lat", LAT, "--estimate-passport", "--level-prior-arcsec", 10,
                "--json", tmp_path / "p.json")
        got = dtgcal.evaluate_plan(path, lat_deg=LAT, estimate_passport=True,
                                   level_prior_arcsec=10)
        assert_documents_close(got, read_json(tmp_path / "p.json"))
        assert got["format"] == "dtg-plan-report/1" and got["duration_s"] > 0


def read_csv_columns(path):
    """A CSV's columns, numbers as float64 (empty cells as nan), read without dtgcal."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    out = {}
    for name in rows[0]:
        values = [r[name] for r in rows]
        try:
            out[name] = np.array([float(v) if v != "" else np.nan for v in values])
        except ValueError:
            out[name] = np.array(values)
    return out


def small_study(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(
        "format: dtg-study/1\nname: small\nseed: 3\ntrials: 6\n"
        "plan: %s\ngyro: %s\nlatitude_deg: 55.75\n"
        "methods: [analytic-ideal, joint]\nvary:\n  misalignment_deg: [0, 2]\n"
        % (PLAN, GYRO))
    return path


def test_run_study_matches_the_cli(tmp_path):
    study = small_study(tmp_path)
    run_cli("study", "run", study, "--out", tmp_path / "cli", "--no-plots")
    r = dtgcal.run_study(study, out=tmp_path / "py")
    assert_documents_close(r["summary"], read_json(tmp_path / "cli" / "summary.json"))
    cli_trials = read_csv_columns(tmp_path / "cli" / "trials.csv")
    assert list(r["trials"]) == list(cli_trials)
    for name, column in cli_trials.items():
        if column.dtype.kind == "f":
            np.testing.assert_allclose(r["trials"][name], column, rtol=1e-9, atol=1e-12)
        else:
            np.testing.assert_array_equal(r["trials"][name], column)
    assert len(r["trials"]["trial"]) == 6 * 2 * 2  # trials x grid points x methods
    # Two shards merged give the whole study.
    for k in (1, 2):
        dtgcal.run_study(study, out=tmp_path / ("s%d" % k), shard_k=k, shard_n=2)
    dtgcal.merge_studies([str(tmp_path / "s1"), str(tmp_path / "s2")], tmp_path / "merged")
    assert_documents_close(read_json(tmp_path / "merged" / "summary.json"), r["summary"])


def test_archive_read_access(tmp_path):
    db = tmp_path / "a.db"
    run_cli("certify", "--seed", "1", "--plan", PLAN, "--lat", LAT, "--backend", "sim", "--archive", db,
            "--session", "c1")
    run_cli("export", db, "--session", "c1", "--csv", tmp_path / "m.csv")
    a = dtgcal.Archive(db)
    sessions = a.sessions()
    assert [s["name"] for s in sessions] == ["c1"]
    assert sessions[0]["state"] == "complete"
    assert sessions[0]["site"]["latitude_deg"] == pytest.approx(LAT)
    positions = a.positions("c1")
    assert len(positions) == 8 and {p["position"] for p in positions} >= {"1A", "2D"}
    measurements = [m for m in a.measurements("c1") if m["state"] == "complete"]
    assert len(measurements) == 8
    for m in measurements:
        s = a.samples(m["id"])
        assert len(s["t_s"]) == len(s["Jx_mA"]) == m["samples"] > 0
        assert np.all(np.diff(s["t_s"]) > 0)
    assert_columns_equal(a.export("c1"), dtgcal.read_measurements(tmp_path / "m.csv"))
    results = a.results("c1")
    assert len(results) == 1 and results[0]["result"]["format"] == "dtg-calibration/1"
    # The stored result is what solve gives on the exported means, with the seed's method.
    again = dtgcal.solve(a.export("c1"), lat_deg=LAT, method=results[0]["method"])
    stored = results[0]["result"]["gyros"][0]["parameters"]
    for name, p in again["gyros"][0]["parameters"].items():
        assert p["value"] == pytest.approx(stored[name]["value"], rel=1e-9, abs=1e-12), name
    with pytest.raises(dtgcal.Error) as e:
        a.positions("nope")
    assert (e.value.kind, e.value.id) == (2, "archive.no-session")
    # export's keywords are its request's fields: the files written are the CLI's, byte for byte;
    # a bad value names the keyword.
    assert a.export("c1", batches=8, csv=tmp_path / "py.csv", samples=tmp_path / "py-raw.csv")
    run_cli("export", db, "--session", "c1", "--batches", "8", "--csv", tmp_path / "cli.csv",
            "--samples", tmp_path / "cli-raw.csv")
    assert (tmp_path / "py.csv").read_text() == (tmp_path / "cli.csv").read_text()
    assert (tmp_path / "py-raw.csv").read_text() == (tmp_path / "cli-raw.csv").read_text()
    assert a.export("c1", samples=tmp_path / "only-raw.csv") is None
    for kwargs, field in (({"batches": 1}, "batches"),
                          ({"lock_repeatability_arcsec": -2.0}, "lock_repeatability_arcsec")):
        with pytest.raises(dtgcal.Error) as e:
            a.export("c1", **kwargs)
        assert (e.value.kind, e.value.id, e.value.field) == (2, "request." + field, field)
        assert str(e.value).startswith(field + "=") and "--" not in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        a.export("c1", csv=db)
    assert e.value.id == "request.output-clash" and "csv" in str(e.value)
    with pytest.raises(TypeError):
        a.export("c1", batch=8)


def test_estimate_passport_matches_the_cli(tmp_path):
    m = tmp_path / "az4.csv"
    run_cli("simulate", "--plan", os.path.join(PLANS, "four-azimuths.yaml"), "--gyro", GYRO,
            "--lat", LAT, "--seed", 3, "--csv", m)
    run_cli("passport", "estimate", m, "--lat", LAT, "--level-prior-arcsec", 900, "--out",
            tmp_path / "cli.json")
    p = dtgcal.estimate_passport([str(m)], lat_deg=LAT, level_prior_arcsec=900,
                                 out=str(tmp_path / "py.json"))
    cli = read_json(tmp_path / "cli.json")
    assert p["format"] == "dtg-stand-passport/1" and p["model"] == "free"
    for doc in (p, read_json(tmp_path / "py.json")):
        doc["estimation"].pop("created_utc")
    cli["estimation"].pop("created_utc")
    assert_documents_close(p, cli)
    assert len(p["covariance"]["matrix"]) == 3 * len(p["positions"])
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.estimate_passport([str(m)], lat_deg=LAT, level_prior_arcsec=-1)
    assert e.value.kind == 2 and e.value.id == "request.prior"
