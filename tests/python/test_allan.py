"""dtgcal.allan (docs/python.md): the Allan deviation of numpy samples against a numpy
implementation of the overlapping Allan deviation written here, against the closed form of white
noise (sigma / sqrt(tau f)), and against the installed CLI's --json on the same samples; its
points as numpy columns and dtgcal.oadev in AllanTools' (taus, adev, adev_error, n) shape."""
import json
import math

import numpy as np
import pytest

from conftest import assert_releases_the_gil, dtgcal, run_cli

RATE_HZ = 100.0


def overlapping_adev(y, m):
    """IEEE 1139 / Riley's overlapping Allan deviation of rate samples y at tau = m / f, through
    the phase x (the running sum of y / f): sigma^2 = sum (x[i+2m] - 2 x[i+m] + x[i])^2 /
    (2 tau^2 (N - 2m + 1)) over the N + 1 phase points."""
    x = np.concatenate([[0.0], np.cumsum(y)]) / RATE_HZ
    tau = m / RATE_HZ
    d = x[2 * m:] - 2.0 * x[m:-m] + x[:-2 * m]
    return np.sqrt(np.sum(d * d) / (2.0 * tau * tau * d.size))


@pytest.fixture(scope="module")
def white():
    rng = np.random.default_rng(7)
    return rng.normal(0.0, 0.01, size=(1 << 15, 2))  # mA, white, 100 Hz


def test_array_against_numpy_and_white_noise_closed_form(white):
    doc = dtgcal.allan(white, RATE_HZ)
    assert doc["format"] == "dtg-allan/1"
    assert [s["axis"] for s in doc["series"]] == ["x", "y"]
    for series, column in zip(doc["series"], (0, 1)):
        assert series["unit"] == "mA"
        assert series["rate_hz"] == pytest.approx(RATE_HZ, rel=1e-12)
        points = series["points"]
        # Numpy columns, numbers typed as numbers (AllanTools' arrays).
        for key in ("tau_s", "adev", "edf"):
            assert isinstance(points[key], np.ndarray) and points[key].dtype == np.float64, key
        for key in ("m", "n", "noise_alpha"):
            assert points[key].dtype == np.int64, key
        assert points["ci68"].shape == (len(points["tau_s"]), 2)
        assert points["noise_id"].dtype.kind == "U"
        taus = points["tau_s"]
        # Octave taus m = 1, 2, 4, ... up to at least N/4.
        ms = [round(t * RATE_HZ) for t in taus]
        assert ms == points["m"].tolist()
        assert ms[:4] == [1, 2, 4, 8] and ms[-1] >= (1 << 15) // 4 // 2
        inside95 = 0
        for adev, (lo68, hi68), (lo, hi), m in zip(points["adev"], points["ci68"], points["ci95"],
                                                  ms):
            assert adev == pytest.approx(overlapping_adev(white[:, column], m), rel=1e-9)
            # White noise: sigma / sqrt(tau f) = sigma / sqrt(m), within 4 of the 68 % interval's
            # half-widths (about 4 standard deviations) at every tau.
            expected = 0.01 / np.sqrt(m)
            assert lo68 <= adev <= hi68
            assert adev - 4 * (adev - lo68) <= expected <= adev + 4 * (hi68 - adev)
            inside95 += lo <= expected <= hi
        assert points["adev"][0] == pytest.approx(0.01, rel=0.02)
        # 95 % intervals: about 0.7 of 14 expected to miss (the overlapping estimates are
        # correlated across taus, so misses come in runs); 3 or more would be rare.
        assert inside95 >= len(ms) - 2, (inside95, len(ms))
        # mA has no rate unit: no datasheet units.
        assert series["datasheet"] is None
    # The pooled curve of each axis: one series each here, so its own curve.
    assert [p["axis"] for p in doc["pooled"]] == ["x", "y"]
    np.testing.assert_allclose(doc["pooled"][0]["points"]["adev"],
                               doc["series"][0]["points"]["adev"], rtol=1e-14)


def test_oadev_in_allantools_shape(white):
    taus, adev, adev_error, n = dtgcal.oadev(white[:, 0], RATE_HZ)
    for a in (taus, adev, adev_error, n):
        assert isinstance(a, np.ndarray) and a.shape == taus.shape
    assert taus.dtype == np.float64 and n.dtype == np.int64
    ms = np.rint(taus * RATE_HZ).astype(int)
    N = white.shape[0]
    np.testing.assert_array_equal(n, N - 2 * ms + 1)  # second differences averaged
    for t, m, d, e, k in zip(taus, ms, adev, adev_error, n):
        assert d == pytest.approx(overlapping_adev(white[:, 0], m), rel=1e-9)
        assert e == pytest.approx(d / math.sqrt(k), rel=1e-15)  # AllanTools' adev / sqrt(n)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.oadev(white, RATE_HZ)  # two columns: allan() analyses those
    assert e.value.id == "request.samples"


def test_one_column_is_axis_x_alone(white):
    one = dtgcal.allan(white[:, 0], RATE_HZ)
    two = dtgcal.allan(white, RATE_HZ)
    assert [s["axis"] for s in one["series"]] == ["x"]
    a, b = one["series"][0]["points"], two["series"][0]["points"]
    assert list(a) == list(b)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key])


def test_same_document_as_the_cli_on_the_same_samples(white, tmp_path):
    csv = tmp_path / "samples.csv"
    n = white.shape[0]
    with open(csv, "w") as f:
        f.write("start,position,t_s,Jx_mA,Jy_mA\n")
        for i in range(n):
            f.write("s1,1A,%r,%r,%r\n" % (i / RATE_HZ, white[i, 0], white[i, 1]))
    out = tmp_path / "cli.json"
    run_cli("allan", csv, "--json", out)
    cli = json.loads(out.read_text())
    from_file = dtgcal.allan(str(csv))
    from_array = dtgcal.allan(white, RATE_HZ)
    # as_document turns the columns back into the JSON's records, number for number.
    assert dtgcal.as_document(from_file)["series"] == cli["series"]
    assert dtgcal.as_document(from_file)["pooled"] == cli["pooled"]
    for a, c in zip(dtgcal.as_document(from_array)["series"], cli["series"]):
        assert len(a["points"]) == len(c["points"])
        for pa, pc in zip(a["points"], c["points"]):
            for key in ("tau_s", "adev", "edf"):
                assert pa[key] == pytest.approx(pc[key], rel=1e-9), key
            assert pa["n"] == pc["n"] and pa["noise_alpha"] == pc["noise_alpha"]
            assert pa["ci95"] == pytest.approx(pc["ci95"], rel=1e-9)


def test_deg_h_through_a_calibration_dict(white):
    K = [[75.0, 1.5], [-1.4, 74.0]]
    result = {"format": "dtg-calibration/1", "method": "analytic", "gyros": [{"id": "gyro",
              "parameters": {"Kx": {"value": K[0][0]}, "Kxy": {"value": K[0][1]},
                             "Kyx": {"value": K[1][0]}, "Ky": {"value": K[1][1]}}}]}
    doc = dtgcal.allan(white, RATE_HZ, calibration=result)
    rate = white @ np.array(K).T  # seed eq. 2: the commanded rate is K J
    x = doc["series"][0]
    assert x["unit"] == "deg/h"
    for tau, adev in zip(x["points"]["tau_s"][:6], x["points"]["adev"][:6]):
        m = round(tau * RATE_HZ)
        assert adev == pytest.approx(overlapping_adev(rate[:, 0], m), rel=1e-9)
    # The terms in datasheet units, converted here by hand: N [deg/h*s^0.5] / 60 = deg/sqrt(h),
    # deg/sqrt(h) * pi/180 / 60 = rad/s/sqrt(Hz); K [deg/h/s^0.5] * 60 = deg/h/sqrt(h).
    for part in (x, doc["pooled"][0]):
        N = part["terms"]["angle_random_walk"]["value"]
        K = part["terms"]["rate_random_walk"]["value"]
        d = part["datasheet"]
        assert d["angle_random_walk_deg_rth"]["value"] == pytest.approx(N / 60, rel=1e-14)
        assert d["angle_random_walk_rad_s_rthz"]["value"] == pytest.approx(
            N / 60 * math.pi / 180 / 60, rel=1e-14)
        assert d["rate_random_walk_deg_h_rth"]["value"] == pytest.approx(K * 60, rel=1e-14)
        assert d["rate_random_walk_rad_s2_rthz"]["value"] == pytest.approx(
            K * math.pi / 180 / 3600, rel=1e-14)
        assert isinstance(d["bias_instability_deg_h"]["value"], float)
    # White current noise of 0.01 mA at 100 Hz through K: rate x 0.001 mA*s^0.5 *
    # hypot(75, 1.5) deg/h*s^0.5.
    assert doc["pooled"][0]["terms"]["angle_random_walk"]["value"] == pytest.approx(
        0.001 * math.hypot(75.0, 1.5), rel=0.03)


def test_bad_input_raises_the_contract_errors(white, tmp_path):
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(white)  # no rate
    assert e.value.kind == 2 and e.value.id == "request.rate_hz"
    assert e.value.field == "rate_hz" and "rate_hz" in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(white, RATE_HZ, taus="weekly")
    assert e.value.id == "request.taus"
    assert (e.value.field, e.value.value) == ("taus", "weekly")
    assert "taus='weekly' is not one of all, octave, decade" in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(white, -1.0)
    assert e.value.id == "request.rate_hz" and "rate_hz=-1 is outside (0, inf) Hz" in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(np.zeros((10, 3)), RATE_HZ)
    assert e.value.id == "request.samples" and e.value.field == "samples"
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(white, RATE_HZ, positions=["1A"])
    assert e.value.id == "request.positions" and "positions" in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(white, RATE_HZ, session="s1")
    assert e.value.id == "request.session" and "--" not in str(e.value)
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(white, RATE_HZ, unit="deg/h")
    assert e.value.id == "allan.no-calibration"
    assert "unit='deg/h'" in str(e.value) and e.value.remedies == ["calibration"]
    with pytest.raises(TypeError):
        dtgcal.allan(white, RATE_HZ, tau="octave")  # not a keyword: the known ones are listed
    assert not list(tmp_path.iterdir())


def test_allan_releases_the_gil():
    y = np.random.default_rng(1).normal(size=(1 << 22, 2))
    assert_releases_the_gil(lambda: dtgcal.allan(y, RATE_HZ))


def test_archive_session_as_the_cli_reads_it(tmp_path):
    db = tmp_path / "a.db"
    run_cli("certify", "--backend", "sim", "--sim-model", "first-order", "--archive", db,
            "--session", "run1", "--seed", "2")
    out = tmp_path / "cli.json"
    run_cli("allan", db, "--session", "run1", "--position", "1A", "--unit", "deg/h",
            "--json", out)
    cli = json.loads(out.read_text())
    doc = dtgcal.allan(db, session="run1", positions=["1A"], unit="deg/h")
    assert dtgcal.as_document(doc)["series"] == cli["series"]
    assert {s["position"] for s in doc["series"]} == {"1A"}
    assert all(s["unit"] == "deg/h" for s in doc["series"])
    with pytest.raises(dtgcal.Error) as e:
        dtgcal.allan(db, session="no-such-session")
    assert e.value.kind == 2 and e.value.id == "archive.no-session"
