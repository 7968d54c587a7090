"""The requests of plan, plan optimize, simulate and study run (dtg/app/) refuse a bad field
with the id `request.<field>`; Python names the keyword (and gives the facts), the command line
its option, for the same check in the library."""
import os

import pytest

from conftest import GYROS, LAT, PLANS, SOURCE, dtgcal, read_json, run_cli

PLAN = os.path.join(PLANS, "eight-position.yaml")
GYRO = os.path.join(GYROS, "table2.yaml")
STUDY = os.path.join(SOURCE, "data", "studies", "misalignment.yaml")


def raised(call, **kwargs):
    with pytest.raises(dtgcal.Error) as e:
        call(**kwargs)
    assert e.value.kind == 2
    return e.value


def cli_refusal(*args):
    p = run_cli(*args, check=False)
    assert p.returncode == 2, p.stderr
    return p.stderr


def test_evaluate_plan_names_the_keyword():
    e = raised(lambda **k: dtgcal.evaluate_plan(PLAN, LAT, **k), sigma_current_mA=0)
    assert (e.id, e.field, e.value, e.unit) == ("request.sigma_current_mA", "sigma_current_mA",
                                                "0", "mA")
    assert "sigma_current_mA=0 is outside (0, 1000] mA" in str(e)
    err = cli_refusal("plan", PLAN, "--lat", LAT, "--sigma-current-mA", 0)
    assert "[request.sigma_current_mA]" in err and "--sigma-current-mA=0" in err
    e = raised(lambda **k: dtgcal.evaluate_plan(PLAN, LAT, **k), stand_model="kinematic")
    assert e.id == "request.stand_model"
    assert "stand_model needs estimate_passport=True" in str(e)
    assert e.remedies == ["estimate_passport=True"]


def test_evaluate_plan_reads_the_allan_file_as_the_cli(tmp_path):
    allan = tmp_path / "a.json"
    allan.write_text('{"format": "dtg-allan/1", "dwell": {"recommended_s": 120, '
                     '"bottom_reached": true, "series": "1/1A/x"}}')
    run_cli("plan", PLAN, "--lat", LAT, "--allan", allan, "--json", tmp_path / "p.json")
    got = dtgcal.evaluate_plan(PLAN, LAT, allan=allan)
    assert got["dwell"]["recommended_s"] == 120
    assert got["dwell"] == read_json(tmp_path / "p.json")["dwell"]
    allan.write_text('{"format": "dtg-plan-report/1"}')
    e = raised(lambda **k: dtgcal.evaluate_plan(PLAN, LAT, **k), allan=str(allan))
    assert e.id == "allan.format" and str(allan) in str(e)
    assert "[allan.format]" in cli_refusal("plan", PLAN, "--lat", LAT, "--allan", allan)


def test_optimize_plan_names_the_keyword():
    e = raised(lambda **k: dtgcal.optimize_plan(LAT, **k), max_stand_time_h=0)
    assert (e.id, e.field) == ("request.max_stand_time_h", "max_stand_time_h")
    assert "max_stand_time_h=0 is outside" in str(e)
    err = cli_refusal("plan", "optimize", "--lat", LAT, "--max-stand-time-h", 0)
    assert "[request.max_stand_time_h]" in err and "--max-stand-time-h=0" in err
    e = raised(lambda **k: dtgcal.optimize_plan(LAT, **k), max_positions_per_start=9)
    assert e.id == "request.max_positions_per_start"
    assert "max_positions_per_start=9 is outside [1, 8]" in str(e)
    e = raised(lambda **k: dtgcal.optimize_plan(LAT, **k), theta_deg=[0, 30])
    assert (e.id, e.value) == ("request.theta_deg", "30")
    e = raised(lambda **k: dtgcal.optimize_plan(LAT, **k), restarts="many")
    assert (e.id, e.field) == ("request.type", "restarts")


def test_simulate_names_the_keyword(tmp_path):
    e = raised(lambda **k: dtgcal.simulate(PLAN, GYRO, LAT, level="means", **k), samples=True)
    assert e.id == "request.level"
    assert "samples needs level='samples'" in str(e)
    err = cli_refusal("simulate", "--plan", PLAN, "--gyro", GYRO, "--lat", LAT, "--csv",
                      tmp_path / "m.csv", "--level", "means", "--samples-out", tmp_path / "raw.csv")
    assert "[request.level]" in err and "--samples-out needs --level samples" in err
    assert not os.listdir(tmp_path)
    e = raised(lambda **k: dtgcal.simulate(PLAN, GYRO, LAT, **k), gyro_id="a,b")
    assert (e.id, e.field, e.value) == ("request.gyro_id", "gyro_id", "a,b")
    assert str(e).startswith("gyro_id 'a,b'")


def test_run_study_names_the_keyword(tmp_path):
    e = raised(lambda **k: dtgcal.run_study(STUDY, **k), threads=-1)
    assert (e.id, e.field, e.value) == ("request.threads", "threads", "-1")
    assert "threads=-1 is outside [0, 1024]" in str(e)
    err = cli_refusal("study", "run", STUDY, "--out", tmp_path / "o", "--threads", -1)
    assert "[request.threads]" in err and "--threads=-1" in err
    assert not os.listdir(tmp_path)
    e = raised(lambda **k: dtgcal.run_study(STUDY, **k), shard_k=3, shard_n=2)
    assert (e.id, e.field) == ("request.shard_k", "shard_k")
    assert "shard_k=3 is outside [1, 2]" in str(e)
