"""optimize_plan (issue 16) against `dtgcal plan optimize`: the same request gives the same plan
and report; the plan it returns is one `dtgcal plan` reads; bad input raises dtgcal.Error with
the command's id; the search releases the GIL."""
import pytest

from conftest import (LAT, assert_documents_close, assert_releases_the_gil, dtgcal, read_json,
                      run_cli)

SMALL = dict(theta_deg=[0, 90], phi_deg=[0, 90, 180, 270], max_starts=2, restarts=4)


def test_optimize_plan_matches_the_cli(tmp_path):
    run_cli("plan", "optimize", "--lat", LAT, "--theta-deg", "0,90", "--phi-deg", "0,90,180,270",
            "--max-starts", 2, "--restarts", 4, "--out", tmp_path / "o.yaml", "--json",
            tmp_path / "o.json")
    got = dtgcal.optimize_plan(LAT, **SMALL)
    assert got["plan"] == (tmp_path / "o.yaml").read_text()
    expected = read_json(tmp_path / "o.json")
    expected["file"] = ""  # the command names its --out, the call has none
    # Where the reference plan was found: the installed data beside the command, the compiled-in
    # copy in a Python process (the same plan).
    expected["reference"]["file"] = got["report"]["reference"]["file"]
    assert_documents_close(got["report"], expected)
    assert got["svg"].startswith("<svg")
    # The plan is a dtg-test-plan/1 that `dtgcal plan` takes as it is.
    (tmp_path / "p.yaml").write_text(got["plan"])
    run_cli("plan", tmp_path / "p.yaml", "--lat", LAT)


def test_optimize_plan_bad_input_raises_the_commands_id():
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.optimize_plan(LAT, criterion="E")
    assert e.value.id == "request.criterion"
    assert run_cli("plan", "optimize", "--lat", LAT, "--criterion", "E",
                   check=False).stderr.count("[request.criterion]") == 1
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.optimize_plan(LAT, target_sigma={"Kz": 0.01})
    assert e.value.id == "request.target_sigma"
    assert "target_sigma: 'Kz'" in str(e.value) and "wh needs fit_wh=True" in str(e.value)


def test_optimize_plan_lets_other_threads_run():
    assert_releases_the_gil(
        lambda: dtgcal.optimize_plan(LAT, restarts=6, azimuths_deg=[0, 90, 180, 270]))
