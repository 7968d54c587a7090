"""Passports in Python as on the command line (one rule, PassportForFit/PassportAtPositions): a
kinematic stand truth (.yaml) is predicted at the plan's positions, a free passport must list
every position it is used for, and solve/simulate give the CLI's documents."""
import json
import os

import numpy as np
import pytest

from conftest import EXAMPLES, GYROS, LAT, PLANS, assert_documents_close, dtgcal, read_json, run_cli

PLAN = os.path.join(PLANS, "four-azimuths.yaml")
GYRO = os.path.join(GYROS, "table2.yaml")
STAND = os.path.join(EXAMPLES, "kinematic-stand.yaml")
TURNED = os.path.join(EXAMPLES, "table2-turned-base.csv")
PASSPORT = os.path.join(EXAMPLES, "table3-passport.json")


def test_simulate_predicts_a_kinematic_stand_like_the_cli(tmp_path):
    run_cli("simulate", "--plan", PLAN, "--gyro", GYRO, "--passport", STAND, "--lat", LAT,
            "--seed", 3, "--level", "means", "--csv", tmp_path / "m.csv", "--truth-json",
            tmp_path / "t.json")
    s = dtgcal.simulate(PLAN, GYRO, passport=STAND, lat_deg=LAT, seed=3, level="means")
    cli = dtgcal.read_measurements(tmp_path / "m.csv")
    np.testing.assert_array_equal(s["measurements"]["Jx_mA"], cli["Jx_mA"])
    assert s["truth"] == read_json(tmp_path / "t.json")
    # The stand's errors are arcminutes: the truth's angles are not the ideal stand's zeros.
    angles = [a for p in s["truth"]["passport"]["positions"].values()
              for a in (p["alpha_deg"], p["beta_deg"])]
    assert max(abs(a) for a in angles) > 10 / 3600


def test_solve_with_a_kinematic_stand_matches_the_cli(tmp_path):
    run_cli("simulate", "--plan", PLAN, "--gyro", GYRO, "--passport", STAND, "--lat", LAT,
            "--seed", 4, "--level", "means", "--csv", tmp_path / "m.csv")
    run_cli("solve", tmp_path / "m.csv", "--lat", LAT, "--method", "joint", "--passport", STAND,
            "--json", tmp_path / "cli.json")
    got = dtgcal.solve(tmp_path / "m.csv", lat_deg=LAT, method="joint", passport=STAND)
    assert_documents_close(got, read_json(tmp_path / "cli.json"))


def test_a_free_passport_must_list_the_positions(tmp_path):
    doc = read_json(PASSPORT)
    label = sorted(doc["positions"])[0]
    del doc["positions"][label]
    doc.pop("covariance", None)
    short = tmp_path / "short.json"
    short.write_text(json.dumps(doc))
    p = run_cli("solve", TURNED, "--lat", LAT, "--passport", short, check=False)
    assert p.returncode == 2 and "passport.missing-position" in p.stderr
    for call in (lambda: dtgcal.solve(TURNED, lat_deg=LAT, passport=short),
                 lambda: dtgcal.solve(TURNED, lat_deg=LAT, passport=doc),
                 lambda: dtgcal.evaluate_plan(os.path.join(PLANS, "eight-position.yaml"),
                                              passport=short, lat_deg=LAT)):
        with pytest.raises(dtgcal.Error) as e:
            call()
        assert e.value.kind == 2 and e.value.id == "passport.missing-position"
        assert label in str(e.value)
    # Estimating the angles, the missing position simply starts at zero (as `solve`).
    run_cli("solve", TURNED, "--lat", LAT, "--method", "joint", "--passport", short,
            "--estimate-passport", "--allow-unobservable", "--accept-inconsistent", "--json",
            tmp_path / "cli.json")
    got = dtgcal.solve(TURNED, lat_deg=LAT, method="joint", passport=short,
                       estimate_passport=True, allow_unobservable=True, accept_inconsistent=True)
    assert_documents_close(got, read_json(tmp_path / "cli.json"))


def test_a_passport_without_priors_states_the_held_directions_with_the_gauge_prior(tmp_path):
    # Four azimuths, no prior: the fit holds the mean gamma and the tilt common to each start's
    # positions (physics.md 12); gauge_prior_arcsec is the sigma the passport states them with,
    # as --gauge-prior-arcsec on the command line.
    run_cli("simulate", "--plan", PLAN, "--gyro", GYRO, "--passport", STAND, "--lat", LAT,
            "--seed", 5, "--csv", tmp_path / "m.csv")
    run_cli("passport", "estimate", tmp_path / "m.csv", "--lat", LAT, "--gauge-prior-arcsec",
            300, "--out", tmp_path / "cli.json")
    p = dtgcal.estimate_passport([str(tmp_path / "m.csv")], lat_deg=LAT, gauge_prior_arcsec=300)
    held = p["estimation"]["held_directions"]
    assert held == read_json(tmp_path / "cli.json")["estimation"]["held_directions"]
    assert held["source"] == "gauge_prior_arcsec"
    assert held["sigma_arcsec"] == [300.0] * 5
    # The common rotation's 1-sigma is 300 arcsec: it turns every gamma alike, so each gamma's
    # own variance grows by 300^2 (not 300^2 / 8, a mean of eight independent errors).
    g = [e["sigma_gamma_deg"] * 3600 for e in p["positions"].values()]
    assert min(g) > 300
