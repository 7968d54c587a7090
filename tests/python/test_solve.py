"""dtgcal.solve against `dtgcal solve --json` on the shipped examples: every method and the
joint fit's options give the same document, from a file path or from a dict of numpy columns
read here with the csv module (not through dtgcal)."""
import csv
import os

import numpy as np
import pytest

from conftest import EXAMPLES, LAT, assert_documents_close, dtgcal, read_json, run_cli

IDEAL = os.path.join(EXAMPLES, "table2-ideal.csv")
TURNED = os.path.join(EXAMPLES, "table2-turned-base.csv")
PASSPORT = os.path.join(EXAMPLES, "table3-passport.json")

# (file, passport, method, python keyword options, the same as CLI options)
CASES = [
    (IDEAL, None, "analytic", {}, []),
    (IDEAL, None, "iterative", {}, []),
    (IDEAL, None, "joint", {}, []),
    (TURNED, PASSPORT, "analytic", {}, []),
    (TURNED, PASSPORT, "iterative", {"tolerance": 1e-12, "max_iterations": 500},
     ["--tolerance", "1e-12", "--max-iterations", "500"]),
    (TURNED, PASSPORT, "joint", {}, []),
    (TURNED, PASSPORT, "joint", {"loss": "huber", "loss_scale": 2.0},
     ["--loss", "huber", "--loss-scale", "2"]),
    (TURNED, PASSPORT, "joint", {"fit_wh": True, "allow_unobservable": True,
                                 "accept_inconsistent": True, "threads": 2},
     ["--fit-wh", "--allow-unobservable", "--accept-inconsistent", "--threads", "2"]),
    (IDEAL, None, "joint", {"consistency_alpha": 1e-4, "drift_walk_deg_h_rth": 0.0},
     ["--consistency-alpha", "1e-4", "--drift-walk-deg-h-rth", "0"]),
    (IDEAL, None, "joint", {"estimate_passport": True, "level_prior_arcsec": 10.0,
                            "azimuth_prior_arcsec": 10.0, "allow_unobservable": True},
     ["--estimate-passport", "--level-prior-arcsec", "10", "--azimuth-prior-arcsec", "10",
      "--allow-unobservable"]),
]


def cli_solve(tmp_path, path, passport, method, cli_options):
    out = tmp_path / "cli.json"
    args = ["solve", path, "--lat", LAT, "--method", method, "--json", out, *cli_options]
    if passport:
        args += ["--passport", passport]
    run_cli(*args)
    return read_json(out)


def columns_of(path):
    """The CSV's columns as numpy arrays, read without dtgcal."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    out = {}
    for name in rows[0]:
        values = [r[name] for r in rows]
        try:
            out[name] = np.array([float(v) for v in values])
        except ValueError:
            out[name] = np.array(values)
    return out


def without_lines(result):
    for row in result.get("rows", []):
        row.pop("line", None)
    return result


@pytest.mark.parametrize("path,passport,method,options,cli_options", CASES)
def test_solve_matches_the_cli(tmp_path, path, passport, method, options, cli_options):
    expected = cli_solve(tmp_path, path, passport, method, cli_options)
    got = dtgcal.solve(path, lat_deg=LAT, method=method, passport=passport,
                       json=tmp_path / "py.json", **options)
    assert_documents_close(got, expected)
    assert_documents_close(read_json(tmp_path / "py.json"), expected)


@pytest.mark.parametrize("method", ["analytic", "iterative", "joint"])
def test_dict_of_columns_solves_as_the_file(tmp_path, method):
    expected = without_lines(cli_solve(tmp_path, TURNED, PASSPORT, method, []))
    # The file's result names the passport file it held; a dict has no file to name.
    assert expected["fit"].pop("passport")["file"] == str(PASSPORT)
    passport = read_json(PASSPORT)  # and the passport as a dict
    got = dtgcal.solve(columns_of(TURNED), lat_deg=LAT, method=method, passport=passport)
    assert "passport" not in got["fit"]
    assert_documents_close(without_lines(got), expected)


def test_recovers_the_examples_truth(truth):
    for path, passport in ((IDEAL, None), (TURNED, PASSPORT)):
        r = dtgcal.solve(path, lat_deg=truth["latitude_deg"], passport=passport)
        p = r["gyros"][0]["parameters"]
        for name, value in truth["gyro"].items():
            assert p[name]["value"] == pytest.approx(value, rel=1e-9, abs=1e-9), name
        for start, (w0x, w0y) in truth["w0_deg_h"].items():
            d = r["gyros"][0]["drift"][start]
            assert d["w0x"]["value"] == pytest.approx(w0x, abs=1e-9)
            assert d["w0y"]["value"] == pytest.approx(w0y, abs=1e-9)


def test_measurements_round_trip(tmp_path):
    cols = dtgcal.read_measurements(TURNED)
    assert cols["position"].tolist()[:2] == ["1A", "1B"]
    assert cols["Jx_mA"].dtype == np.float64
    np.testing.assert_array_equal(cols["Jx_mA"], columns_of(TURNED)["Jx_mA"])
    dtgcal.write_measurements(tmp_path / "m.csv", cols)
    back = dtgcal.read_measurements(tmp_path / "m.csv")
    for name in cols:
        np.testing.assert_array_equal(back[name], cols[name])


def test_site_file_and_dict_equal_lat(tmp_path):
    site = tmp_path / "site.yaml"
    site.write_text("latitude_deg: 55.75\nheight_m: 0\n")
    a = dtgcal.solve(IDEAL, lat_deg=LAT)
    b = dtgcal.solve(IDEAL, site=site)
    c = dtgcal.solve(IDEAL, site={"latitude_deg": 55.75, "height_m": 0})
    a, b, c = (dtgcal.as_document(x) for x in (a, b, c))
    assert a["gyros"] == b["gyros"] == c["gyros"]
