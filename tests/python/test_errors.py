"""dtg::Error reaches Python as dtgcal.Error with the kind the CLI exits with and the same id."""
import os

import numpy as np
import pytest

from conftest import EXAMPLES, LAT, dtgcal, run_cli

IDEAL = os.path.join(EXAMPLES, "table2-ideal.csv")


def cli_error(*args):
    p = run_cli(*args, check=False)
    assert p.returncode != 0
    return p.returncode, p.stderr


def test_is_an_exception_class():
    assert issubclass(dtgcal.Error, Exception)


def test_missing_file_is_bad_input(tmp_path):
    code, err = cli_error("solve", tmp_path / "nothing.csv", "--lat", LAT)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(tmp_path / "nothing.csv", lat_deg=LAT)
    assert e.value.kind == code == 2
    assert e.value.id in err


def test_missing_column_in_a_dict():
    cols = dtgcal.read_measurements(IDEAL)
    del cols["Jy_mA"]
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(cols, lat_deg=LAT)
    assert (e.value.kind, e.value.id) == (2, "csv.missing-column")
    assert "Jy_mA" in str(e.value)


def test_ragged_columns():
    cols = dtgcal.read_measurements(IDEAL)
    cols["Jx_mA"] = cols["Jx_mA"][:-1]
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(cols, lat_deg=LAT)
    assert (e.value.kind, e.value.id) == (2, "python.columns")


def test_site_is_required_and_latitude_checked():
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL)
    assert (e.value.kind, e.value.id) == (2, "request.site")
    code, _ = cli_error("solve", IDEAL, "--lat", "95")
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL, lat_deg=95)
    assert e.value.kind == code == 2


def test_errors_speak_python_keywords_and_the_cli_its_flags():
    # One library check, worded by each front end: the keyword here, the flag on the command line
    # (dtg/error.h's field tokens), with the facts as attributes.
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL, lat_deg=200)
    assert str(e.value) == "lat_deg=200 is outside [-90, 90] deg"
    assert (e.value.field, e.value.value, e.value.allowed, e.value.unit) == (
        "lat_deg", "200", "[-90, 90]", "deg")
    code, err = cli_error("solve", IDEAL, "--lat", "200")
    assert code == 2 and "--lat=200 is outside [-90, 90] deg [site.latitude]" in err
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL, lat_deg=LAT, consistency_alpha=1.5)
    assert str(e.value) == "consistency_alpha=1.5 is outside (0, 1)"
    assert e.value.id == "request.consistency_alpha"
    code, err = cli_error("solve", IDEAL, "--lat", LAT, "--consistency-alpha", "1.5")
    assert "--consistency-alpha=1.5 is outside (0, 1)" in err
    # A remedy is a keyword with its value in Python, a flag with its value on the command line.
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL, lat_deg=LAT, fit_wh=True)
    assert str(e.value) == "fit_wh needs method='joint'"
    assert e.value.remedies == ["method='joint'"]
    code, err = cli_error("solve", IDEAL, "--lat", LAT, "--fit-wh")
    assert "--fit-wh needs --method joint" in err
    for text in (str(e.value), err):
        assert "cli." not in text


def test_bad_keywords_are_named():
    with pytest.raises(TypeError) as e:
        dtgcal.solve(IDEAL, lat_deg=LAT, consistency=0.1)
    assert "'consistency'" in str(e.value) and "consistency_alpha" in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL, lat_deg=LAT, max_iterations="many")
    assert (e.value.id, e.value.field) == ("request.type", "max_iterations")
    assert "max_iterations must be an integer, not str" in str(e.value)


def test_joint_only_options():
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL, lat_deg=LAT, method="analytic", fit_wh=True)
    assert (e.value.kind, e.value.id) == (2, "request.joint-only")
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(IDEAL, lat_deg=LAT, method="simplex")
    assert (e.value.kind, e.value.id) == (2, "request.method")


def test_inconsistent_data_is_unanswerable(tmp_path):
    # One current off by 50 of its stated sigmas: the consistency gate refuses (exit 3).
    cols = dtgcal.read_measurements(IDEAL)
    cols["Jx_mA"] = cols["Jx_mA"].copy()
    cols["Jx_mA"][2] += 50 * cols["sigma_Jx_mA"][2]
    path = tmp_path / "bad.csv"
    dtgcal.write_measurements(path, cols)
    code, err = cli_error("solve", path, "--lat", LAT, "--method", "joint")
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(cols, lat_deg=LAT, method="joint")
    assert e.value.kind == code == 3
    assert e.value.id == "fit.inconsistent" and e.value.id in err
    assert e.value.reason == "inconsistent"
    accepted = dtgcal.solve(cols, lat_deg=LAT, method="joint", accept_inconsistent=True)
    assert accepted["fit"]["consistent"] is False


def test_plan_without_the_seeds_structure(tmp_path):
    # Every position of the second start at one phi: no opposite pairs, which the seed's
    # method needs (exit 3, naming the unpaired positions).
    cols = dtgcal.read_measurements(IDEAL)
    rows = cols["start"] == "s2"
    cols["phi_deg"] = np.where(rows, 0.0, cols["phi_deg"])
    cols["position"] = np.where(rows, "2A", cols["position"])
    dtgcal.write_measurements(tmp_path / "one-phi.csv", cols)
    code, err = cli_error("solve", tmp_path / "one-phi.csv", "--lat", LAT)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(cols, lat_deg=LAT, method="analytic")
    assert (e.value.kind, e.value.id) == (code, "seed.structure") == (3, "seed.structure")
    assert "2A" in str(e.value) and e.value.id in err


def test_unknown_model_parameter():
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.predict_currents({"Kx": 75, "Ky": 75, "Kz": 1}, 0.0, 0.0, lat_deg=LAT)
    assert (e.value.kind, e.value.id) == (2, "python.parameter")


def test_archive_that_is_not_one(tmp_path):
    path = tmp_path / "not.db"
    path.write_text("hello\n")
    code, _ = cli_error("sessions", path)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.Archive(path)
    assert e.value.kind == code == 2
    assert path.read_text() == "hello\n"  # refused without a change


def test_spec_refuses_a_label_swap_worded_with_the_keyword(tmp_path):
    # The currents of 1B recorded as 1D's and the reverse: seed eq. 2 fits them exactly with
    # Kx' = -Kx and wgx' = 2 w_b - wgx (docs/physics.md section 12a), which the shipped
    # specification's plausible ranges refuse (Kx in [50, 100], wgx in [-10, 10]).
    cols = dtgcal.read_measurements(IDEAL)
    labels = list(cols["position"])
    b, d = labels.index("1B"), labels.index("1D")
    for name in ("Jx_mA", "Jy_mA", "sigma_Jx_mA", "sigma_Jy_mA"):
        cols[name][[b, d]] = cols[name][[d, b]]
    spec = os.path.join(os.environ["DTG_SOURCE_DIR"], "data", "specs", "gvk6.yaml")
    out = tmp_path / "r.json"
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.solve(cols, lat_deg=LAT, spec=spec, json=out)
    assert (e.value.kind, e.value.id, e.value.field) == (3, "fit.implausible", "spec")
    text = str(e.value)
    assert "the gyro of spec (" in text and "--spec" not in text
    assert "Kx = -74.932" in text and "1B and 1D" in text
    assert not out.exists()
    # Without the specification the swap is a result: no test of the residuals sees it.
    kx = dtgcal.solve(cols, lat_deg=LAT)["gyros"][0]["parameters"]["Kx"]["value"]
    assert kx == pytest.approx(-74.932, abs=1e-3)  # table2-truth.json: Kx 74.932
