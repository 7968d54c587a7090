"""dtgcal.apply and dtgcal.coefficients (docs/python.md): the compensated rates of numpy currents
against the model and its covariance propagation written here in numpy from the result's
document, against the installed CLI's `apply` on the same samples, and the coefficients' formats
against each other (the YAML read by PyYAML, as Kalibr reads its files)."""
import csv
import json
import os

import numpy as np
import pytest

from conftest import GYROS, PLANS, assert_releases_the_gil, dtgcal, run_cli

LAT = 55.75


@pytest.fixture(scope="module")
def session(tmp_path_factory):
    d = tmp_path_factory.mktemp("compensation")
    run_cli("simulate", "--plan", os.path.join(PLANS, "eight-position.yaml"), "--gyro",
            os.path.join(GYROS, "table2.yaml"), "--lat", LAT, "--csv", d / "m.csv",
            "--samples-out", d / "s.csv", "--seed", 11)
    run_cli("solve", d / "m.csv", "--lat", LAT, "--json", d / "r.json")
    return d


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def model(result, J, n, start):
    """w = K J + w0 + Wn n + wh nz n (docs/physics.md section 7), and its covariance G C G^T with
    G = dw/dp written out per parameter, both from the result document alone."""
    g = result["gyros"][0]
    p = {k: v["value"] for k, v in g["parameters"].items()}
    K = np.array([[p["Kx"], p["Kxy"]], [p["Kyx"], p["Ky"]]])
    Wn = np.array([[p["wgx"], -p["wkvx"]], [p["wkvy"], p["wgy"]]])
    w0 = np.array([g["drift"][start]["w0x"]["value"], g["drift"][start]["w0y"]["value"]])
    w = J @ K.T + w0 + n[:, :2] @ Wn.T + p["wh"] * n[:, 2:3] * n[:, :2]
    cov = g["covariance"]
    C = np.array(cov["matrix"])
    columns = {
        "Kx": lambda: (J[:, 0], 0 * J[:, 0]), "Kxy": lambda: (J[:, 1], 0 * J[:, 0]),
        "Kyx": lambda: (0 * J[:, 0], J[:, 0]), "Ky": lambda: (0 * J[:, 0], J[:, 1]),
        "wgx": lambda: (n[:, 0], 0 * n[:, 0]), "wkvx": lambda: (-n[:, 1], 0 * n[:, 0]),
        "wkvy": lambda: (0 * n[:, 0], n[:, 0]), "wgy": lambda: (0 * n[:, 0], n[:, 1]),
        "wh": lambda: (n[:, 0] * n[:, 2], n[:, 1] * n[:, 2]),
    }
    G = np.zeros((len(J), 2, len(cov["labels"])))
    for i, label in enumerate(cov["labels"]):
        if label in columns:
            G[:, 0, i], G[:, 1, i] = columns[label]()
        elif label == "w0x[%s]" % start:
            G[:, 0, i] = 1
        elif label == "w0y[%s]" % start:
            G[:, 1, i] = 1
    return w, np.einsum("nai,ij,nbj->nab", G, C, G)


def test_arrays_against_numpy_model_and_its_covariance(session):
    result = json.load(open(session / "r.json"))
    rng = np.random.default_rng(3)
    J = rng.normal(0.0, 0.15, size=(50, 2))
    theta = rng.choice([0.0, 45.0, 90.0], size=50)
    phi = rng.choice([0.0, 90.0, 180.0, 270.0], size=50)
    out = dtgcal.apply(result, J, theta_deg=theta, phi_deg=phi, start="s2")
    # n = A(theta, phi) (0, 0, 1) = (sin phi sin theta, cos phi sin theta, cos theta) on an ideal
    # stand (docs/physics.md section 8).
    t, f = np.radians(theta), np.radians(phi)
    n = np.stack([np.sin(f) * np.sin(t), np.cos(f) * np.sin(t), np.cos(t)], axis=1)
    np.testing.assert_allclose(np.stack([out["nx_g"], out["ny_g"], out["nz_g"]], 1), n,
                               atol=1e-15)
    w, cov = model(result, J, n, "s2")
    np.testing.assert_allclose(out["wx_deg_h"], w[:, 0], rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(out["wy_deg_h"], w[:, 1], rtol=1e-12, atol=1e-13)
    np.testing.assert_allclose(out["sigma_wx_deg_h"], np.sqrt(cov[:, 0, 0]), rtol=1e-10)
    np.testing.assert_allclose(out["sigma_wy_deg_h"], np.sqrt(cov[:, 1, 1]), rtol=1e-10)
    np.testing.assert_allclose(out["corr_wx_wy"],
                               cov[:, 0, 1] / np.sqrt(cov[:, 0, 0] * cov[:, 1, 1]), atol=1e-10)
    assert out["wx_deg_h"].dtype == np.float64 and out["start"].tolist() == ["s2"] * 50
    # rad/s is deg/h times pi / 180 / 3600.
    rad = dtgcal.apply(result, J, specific_force_g=n, start="s2", unit="rad/s")
    np.testing.assert_allclose(rad["wx_rad_s"], w[:, 0] * np.pi / 180 / 3600, rtol=1e-12,
                               atol=1e-18)


def test_arrays_match_the_cli_on_the_same_samples(session, tmp_path):
    run_cli("apply", session / "r.json", session / "s.csv", "--measurements", session / "m.csv",
            "--out", tmp_path / "rates.csv")
    rows = read_rows(tmp_path / "rates.csv")[::37]
    samples = read_rows(session / "s.csv")[::37]
    J = np.array([[float(s["Jx_mA"]), float(s["Jy_mA"])] for s in samples])
    n = np.array([[float(r["nx_g"]), float(r["ny_g"]), float(r["nz_g"])] for r in rows])
    out = dtgcal.apply(str(session / "r.json"), J, specific_force_g=n,
                       start=[r["start"] for r in rows])
    for key in ("wx_deg_h", "wy_deg_h", "sigma_wx_deg_h", "sigma_wy_deg_h", "corr_wx_wy"):
        assert out[key].tolist() == [float(r[key]) for r in rows], key  # the same doubles
    # The file given as the CLI gets it: the same columns.
    whole = dtgcal.apply(session / "r.json", session / "s.csv", measurements=session / "m.csv")
    assert whole["wx_deg_h"][::37].tolist() == [float(r["wx_deg_h"]) for r in rows]
    assert whole["position"][::37].tolist() == [r["position"] for r in rows]


def test_turn_on_mean_for_a_new_turn_on(session):
    result = json.load(open(session / "r.json"))
    d = result["gyros"][0]["drift"]
    J = np.array([[0.0, 0.0]])
    out = dtgcal.apply(result, J, specific_force_g=[0.0, 0.0, 1.0], w0="mean")
    mean_x = (d["s1"]["w0x"]["value"] + d["s2"]["w0x"]["value"]) / 2
    assert out["wx_deg_h"][0] == pytest.approx(mean_x, rel=1e-15)
    # Its sigma holds the starts' scatter: at least the half-difference of the two starts.
    spread = abs(d["s1"]["w0x"]["value"] - d["s2"]["w0x"]["value"]) / np.sqrt(2)
    assert out["sigma_wx_deg_h"][0] >= spread


def test_errors_name_keywords(session):
    J = np.zeros((3, 2))
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.apply(session / "r.json", J, theta_deg=0.0, phi_deg=0.0, start="s7")
    assert e.value.id == "apply.start" and e.value.remedies == ["w0='mean'"]
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.apply(session / "r.json", J, theta_deg=[0.0, 1.0], phi_deg=0.0, start="s1")
    assert e.value.id == "request.theta_deg"
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.apply(session / "r.json", np.zeros((3, 3)), theta_deg=0.0, phi_deg=0.0, start="s1")
    assert e.value.id == "request.type"
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.apply(session / "s.csv", J, theta_deg=0.0, phi_deg=0.0, start="s1")
    assert e.value.id == "calibration.not-a-result" and "raw-samples file" in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.apply(session / "r.json", session / "s.csv")
    assert e.value.id == "request.measurements" and "or plan" in str(e.value)
    with pytest.raises(TypeError):
        dtgcal.apply(session / "r.json", J, thetadeg=0.0)


def test_coefficients_formats_are_one_document(session, tmp_path):
    doc = dtgcal.coefficients(session / "r.json")
    run_cli("coefficients", session / "r.json", "--format", "json", "--out", tmp_path / "c.json")
    # K, K^-1, Wn, the turn-on scatter and the covariance are numpy matrices.
    assert isinstance(doc["deg_h"]["K_deg_h_per_mA"], np.ndarray)
    assert doc["deg_h"]["K_deg_h_per_mA"].shape == (2, 2)
    n = len(doc["deg_h"]["covariance"]["labels"])
    assert doc["deg_h"]["covariance"]["matrix"].shape == (n, n)
    doc = dtgcal.as_document(doc)
    assert doc == json.load(open(tmp_path / "c.json"))
    yaml = pytest.importorskip("yaml")
    text = dtgcal.coefficients(session / "r.json", "yaml")
    assert yaml.safe_load(text) == doc  # PyYAML (YAML 1.1) reads every float as the same float
    header = dtgcal.coefficients(json.load(open(session / "r.json")), "c-header", c_prefix="g1")
    assert "static inline void g1_compensate_deg_h(" in header
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.coefficients(session / "r.json", "kalibr")
    assert e.value.id == "request.allan"


def test_apply_releases_the_gil(session):
    assert_releases_the_gil(lambda: dtgcal.apply(session / "r.json", session / "s.csv",
                                                 measurements=session / "m.csv"))
