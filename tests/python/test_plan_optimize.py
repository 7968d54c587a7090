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


def test_optimize_plan_reads_the_specification_as_the_cli(tmp_path):
    spec = tmp_path / "spec.yaml"
    spec.write_text("format: dtg-gyro-spec/1\nparameters:\n  Kx: {nominal: 75, tolerance: 0.5}\n"
                    "  wgx: {nominal: 2, tolerance: 0.1}\n")
    run_cli("plan", "optimize", "--lat", LAT, "--theta-deg", "0,90", "--phi-deg", "0,90,180,270",
            "--max-starts", 2, "--restarts", 4, "--spec", spec, "--json", tmp_path / "o.json")
    got = dtgcal.optimize_plan(LAT, spec=str(spec), **SMALL)
    factor = got["report"]["optimize"]["scale_factor"]
    assert factor["Kx"] == 1 / 0.5 and factor["Ky"] == 0.0
    assert factor == read_json(tmp_path / "o.json")["optimize"]["scale_factor"]
    # The same tolerances by name give the same search.
    by_name = dtgcal.optimize_plan(LAT, scale={"Kx": 0.5, "wgx": 0.1}, **SMALL)
    assert by_name["plan"] == got["plan"]
    # A mistake in the file is named with its line, as on the command line.
    spec.write_text("format: dtg-gyro-spec/1\nparameters:\n  Kz: {nominal: 1, tolerance: 1}\n")
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.optimize_plan(LAT, spec=spec, **SMALL)
    assert e.value.id == "spec.parameter" and "%s:3:3: 'Kz'" % spec in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.optimize_plan(LAT, spec=spec, scale={"Kx": 0.5})
    assert (e.value.id, e.value.field) == ("request.spec", "spec")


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
