#!/usr/bin/env python3
"""An independent numpy implementation of `dtgcal allan` (docs/allan.md), and its check.

Written apart from the C++ (src/dtg/allan/) from the same references, so that the two can be
compared number by number: the overlapping Allan deviation (NIST SP 1065 eq. 11), the lag-1
autocorrelation noise identification (Riley & Greenhall 2004) with Barnes' B1 ratio below 30
averages, the equivalent degrees of freedom of Greenhall & Riley (2003), chi-square intervals
(scipy.stats.chi2, not Boost) and the IEEE 952 term reading.

  scripts/allan_reference.py check --dtgcal build/dtgcal [--workdir DIR]

writes a raw-samples file of series of known noise (white rate, white phase, random-walk rate,
flicker rate, a quantized mixture), runs `dtgcal allan --json` on it with each tau selection,
and compares every point: tau, adev, n, edf, ci68, ci95 (relative 1e-9), noise_alpha (equal),
and every term (relative 1e-9, resolved equal).

Then the units people compare (docs/allan.md, section 5): six visits of a gyro whose rates carry
white noise (angle random walk N) and a rate random walk (K) of known size, as currents through
the K of a result, analysed in deg/h (`--calibration`, `--kalibr`). Checked: the pooled curve of
each axis and its terms against the same pooling written here (EDF-weighted variances, relative
1e-9), Bartlett's p (1e-9); N and K against the textbook reading of the numpy curve (a slope -1/2
line through tau <= 1 s read at tau = 1 s, a slope +1/2 line through the longest taus read at
tau = 3 s; 3 % and 15 %) and against the truth; the datasheet units from the terms by hand
(deg/sqrt(h) = deg/h*s^0.5 / 60, rad/s/sqrt(Hz) = deg/sqrt(h) * pi/180 / 60, deg/h/sqrt(h) =
deg/h/s^0.5 * 60, rad/s^2/sqrt(Hz) = deg/h/s^0.5 * pi/180 / 3600; 1e-12); the imu.yaml of
`allan --kalibr` and of `coefficients --format kalibr` (the same numbers: the larger axis).
Exit 0 when all agree, 1 otherwise.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy.stats import chi2

ONE_SIGMA = math.erf(1 / math.sqrt(2))


# ---- the statistic -------------------------------------------------------------------------

def averaging_factors(n, taus):
    top = n // 4
    if taus == "all":
        return list(range(1, top + 1))
    if taus == "octave":
        return [2 ** k for k in range(0, 64) if 2 ** k <= top]
    out = []
    decade = 1
    while decade <= top:
        out += [f * decade for f in (1, 2, 4) if f * decade <= top]
        decade *= 10
    return out


def oadev(y, m):
    """Overlapping ADEV from the m-sample running means (extended precision running sum)."""
    y = np.asarray(y, dtype=np.longdouble)
    c = np.concatenate(([0], np.cumsum(y - y.mean())))
    means = (c[m:] - c[:-m]) / m          # mean of y[i .. i+m-1], i = 0 .. N-m
    d = means[m:] - means[:-m]            # adjacent means, N - 2m + 1 of them
    return float(np.sqrt(np.mean(d * d) / 2)), len(d)


# ---- noise identification ------------------------------------------------------------------

def b1(n, mu):
    if mu == 0:
        return n * math.log(n) / (2 * (n - 1) * math.log(2))
    return n * (1 - n ** mu) / (2 * (n - 1) * (1 - 2 ** mu))


def noise_alpha(y, m):
    k = len(y) // m
    z = np.asarray(y[:k * m], dtype=float).reshape(k, m).mean(axis=1)
    if k >= 30:
        t = np.arange(k, dtype=float)
        z = z - np.polyval(np.polyfit(t, z, 1), t)
        d = 0
        while True:
            zc = z - z.mean()
            den = np.dot(zc, zc)
            r1 = np.dot(zc[:-1], zc[1:]) / den if den > 0 else 0.0
            delta = r1 / (1 + r1)
            if delta < 0.25 or d >= 2:
                return int(max(-2, min(2, -round(2 * delta) - 2 * d))), "lag1-acf"
            z = np.diff(z)
            d += 1
    var = np.var(z, ddof=1)
    avar = np.sum(np.diff(z) ** 2) / (2 * (k - 1))
    ratio = var / avar if avar > 0 else 1.0
    for mu in (1, 0, -1):
        if ratio > math.sqrt(b1(k, mu) * b1(k, mu - 1)):
            return -mu - 1, "b1"
    return 2, "b1"


# ---- Greenhall & Riley EDF, d = 2, F = S = m -----------------------------------------------

def sw(t, alpha):
    a = abs(t)
    if alpha == 2:
        return -a
    if alpha == 0:
        return a ** 3
    if alpha == -2:
        return a ** 5
    if a == 0:
        return 0.0
    power = {1: 2, -1: 4, -3: 6}[alpha]
    return t ** power * math.log(a)


def sx(t, F, alpha):
    if math.isinf(F):
        return sw(t, alpha + 2)
    return F * F * (2 * sw(t, alpha) - sw(t - 1 / F, alpha) - sw(t + 1 / F, alpha))


def sz(t, F, alpha):
    return sum(c * sx(t + k, F, alpha) for k, c in ((-2, 1), (-1, -4), (0, 6), (1, -4), (2, 1)))


def basic_sum(J, M, S, F, alpha):
    total = sz(0, F, alpha) ** 2 + (1 - J / M) * sz(J / S, F, alpha) ** 2
    for j in range(1, int(J)):
        total += 2 * (1 - j / M) * sz(j / S, F, alpha) ** 2
    return total


TABLE2 = {2: (35 / 18, 1.0), 1: (790.0, 410.0), 0: (2 / 3, 1 / 3), -1: (0.852, 0.375),
          -2: (1.079, 0.368)}


def edf(alpha, m, samples):
    N = samples + 1
    M = N - 2 * m                      # 1 + floor(S (N - L) / m) with L = 1 + 2m, S = m
    J = min(M, 3 * m)
    r = M / m
    jmax = 100
    if alpha <= 0:
        if J <= jmax:
            F = m if 3 * m <= jmax else math.inf
            inv = basic_sum(J, M, m, F, alpha) / (sz(0, F, alpha) ** 2 * M)
        elif r > 3:
            a0, a1 = TABLE2[alpha]
            inv = (a0 - a1 / r) / r
        else:
            inv = basic_sum(jmax, jmax, jmax / r, math.inf, alpha) / (
                sz(0, math.inf, alpha) ** 2 * jmax)
    elif alpha == 1:
        if J <= jmax:
            inv = basic_sum(J, M, m, m, 1) / (sz(0, m, 1) ** 2 * M)
        else:
            b = 15.23 + 12.0 * math.log(m)
            if r > 3:
                a0, a1 = TABLE2[1]
                inv = (a0 - a1 / r) / (b * b * r)
            else:
                inv = basic_sum(jmax, jmax, jmax / r, jmax / r, 1) / (b * b * jmax)
    else:
        if math.ceil(r) > 2:
            a0, a1 = TABLE2[2]
            inv = (a0 - a1 / r) / M
        else:
            inv = basic_sum(J, M, m, m, 2) / (sz(0, m, 2) ** 2 * M)
    return 1 / inv


def interval(dev, e, level):
    return [dev * math.sqrt(e / chi2.ppf((1 + level) / 2, e)),
            dev * math.sqrt(e / chi2.ppf((1 - level) / 2, e))]


# ---- IEEE 952 terms ------------------------------------------------------------------------

TERMS = {  # name: (slope, shape g(tau))
    "quantization": (-1.0, lambda t: math.sqrt(3) / t),
    "angle_random_walk": (-0.5, lambda t: 1 / math.sqrt(t)),
    "bias_instability": (0.0, lambda t: math.sqrt(2 * math.log(2) / math.pi)),
    "rate_random_walk": (0.5, lambda t: math.sqrt(t / 3)),
    "rate_ramp": (1.0, lambda t: t / math.sqrt(2)),
}


def local_slope(points, k):
    lo, hi = max(0, k - 1), min(len(points) - 1, k + 1)
    x = np.log([p["tau_s"] for p in points[lo:hi + 1]])
    y = np.log([p["adev"] for p in points[lo:hi + 1]])
    return float(np.polyfit(x, y, 1)[0])


def terms(points):
    """Each term over its region (30 EDF or more, local slope within 1/8 of the term's): the EDF-weighted
    geometric mean of adev / g, with the relative interval of the region's point of most EDF;
    without a region, the bound min adev / g."""
    slopes = [local_slope(points, k) if points[k]["adev"] > 0 else float("nan")
              for k in range(len(points))]
    out = {}
    for name, (slope, g) in TERMS.items():
        region = [k for k in range(len(points))
                  if abs(slopes[k] - slope) <= 0.125 and points[k]["edf"] >= 30]
        if region:
            w = np.array([points[k]["edf"] for k in region])
            logs = np.array([math.log(points[k]["adev"] / g(points[k]["tau_s"])) for k in region])
            value = math.exp(np.sum(w * logs) / np.sum(w))
            best = region[int(np.argmax(w))]
            fit_range = [points[region[0]]["tau_s"], points[region[-1]]["tau_s"]]
        else:
            ratios = [p["adev"] / g(p["tau_s"]) for p in points]
            best = int(np.argmin(ratios))
            value = ratios[best]
            fit_range = [points[best]["tau_s"]] * 2
        scale = value / points[best]["adev"]
        out[name] = {"value": value, "ci68": [v * scale for v in points[best]["ci68"]],
                     "ci95": [v * scale for v in points[best]["ci95"]],
                     "tau_s": points[best]["tau_s"], "fit_range_s": fit_range,
                     "resolved": bool(region)}
    return out


def bottom(points):
    k = int(np.argmin([p["ci68"][1] for p in points]))
    reached = any(p["adev"] > points[k]["ci68"][1] for p in points[k + 1:])
    return {"tau_s": points[k]["tau_s"], "adev": points[k]["adev"], "reached": reached}


def analyse(y, rate_hz, taus):
    points = []
    for m in averaging_factors(len(y), taus):
        dev, n = oadev(y, m)
        alpha, method = noise_alpha(y, m)
        if points:  # no bluer than the tau before (a sum of power laws reddens with tau)
            alpha = min(alpha, points[-1]["noise_alpha"])
        e = edf(alpha, m, len(y))
        points.append({"tau_s": m / rate_hz, "m": m, "adev": dev, "n": n, "edf": e,
                       "ci68": interval(dev, e, ONE_SIGMA), "ci95": interval(dev, e, 0.95),
                       "noise_alpha": alpha, "noise_id": method})
    return points, terms(points), bottom(points)


# ---- series of known noise -----------------------------------------------------------------

def flicker(n, rng):
    """1/f noise by shaping white noise in the frequency domain."""
    spectrum = np.fft.rfft(rng.standard_normal(2 * n))
    f = np.arange(len(spectrum), dtype=float)
    f[0] = 1.0
    spectrum /= np.sqrt(f)
    spectrum[0] = 0.0
    return np.fft.irfft(spectrum)[:n]


def known_series(rng):
    n = 6000
    white = 0.02 * rng.standard_normal(n)
    return {
        "white": 12.0 + white,
        "white-phase": np.diff(0.01 * rng.standard_normal(n + 1)),
        "random-walk": -3.0 + np.cumsum(1e-3 * rng.standard_normal(n)),
        "flicker": 0.05 * flicker(n, rng),
        # A 16-bit ADC's steps (quantization) on white noise plus a slow walk and a ramp.
        "mixed": np.round((white + np.cumsum(2e-4 * rng.standard_normal(n)) +
                           1e-6 * np.arange(n)) / 3e-4) * 3e-4,
    }


def write_samples(path, series, rate_hz):
    with open(path, "w") as f:
        f.write("# series of known noise written by scripts/allan_reference.py\n")
        f.write("start,position,t_s,Jx_mA,Jy_mA\n")
        for name, y in series.items():
            other = y[::-1]
            for i in range(len(y)):
                f.write("s1,%s,%r,%r,%r\n" % (name, 10.0 + i / rate_hz, float(y[i]),
                                              float(other[i])))


# ---- the comparison ------------------------------------------------------------------------

def rel(a, b):
    return abs(a - b) / max(abs(b), 1e-300)


def check(args):
    rng = np.random.default_rng(20240613)
    rate_hz = 50.0
    series = known_series(rng)
    os.makedirs(args.workdir, exist_ok=True)
    csv = os.path.join(args.workdir, "known_noise.csv")
    write_samples(csv, series, rate_hz)
    worst = {}
    failures = []

    def note(key, value):
        worst[key] = max(worst.get(key, 0.0), value)

    for taus in ("octave", "decade", "all"):
        out = os.path.join(args.workdir, "allan_%s.json" % taus)
        p = subprocess.run([args.dtgcal, "allan", csv, "--taus", taus, "--json", out],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            print("dtgcal allan failed (exit %d): %s" % (p.returncode, p.stderr))
            return 1
        doc = json.load(open(out))
        if doc["format"] != "dtg-allan/1":
            failures.append("format is %r" % doc["format"])
        for s in doc["series"]:
            y = series[s["position"]] if s["axis"] == "x" else series[s["position"]][::-1]
            if abs(s["rate_hz"] / rate_hz - 1) > 1e-9:
                failures.append("%s: rate_hz %r" % (s["position"], s["rate_hz"]))
            points, reference_terms, reference_bottom = analyse(y, rate_hz, taus)
            label = "%s/%s/%s" % (taus, s["position"], s["axis"])
            if [p["m"] for p in points] != [p["m"] for p in s["points"]]:
                failures.append("%s: averaging factors differ" % label)
                continue
            for mine, theirs in zip(points, s["points"]):
                where = "%s tau %g" % (label, mine["tau_s"])
                if mine["n"] != theirs["n"]:
                    failures.append("%s: n %d vs %d" % (where, mine["n"], theirs["n"]))
                if mine["noise_alpha"] != theirs["noise_alpha"] or \
                        mine["noise_id"] != theirs["noise_id"]:
                    failures.append("%s: noise %d (%s) vs %d (%s)" % (
                        where, mine["noise_alpha"], mine["noise_id"], theirs["noise_alpha"],
                        theirs["noise_id"]))
                    continue
                for key in ("tau_s", "adev", "edf"):
                    note(key, rel(theirs[key], mine[key]))
                for key in ("ci68", "ci95"):
                    for k in range(2):
                        note(key, rel(theirs[key][k], mine[key][k]))
            note("bottom", rel(s["bottom"]["tau_s"], reference_bottom["tau_s"]))
            if s["bottom"]["reached"] != reference_bottom["reached"]:
                failures.append("%s: bottom reached %s vs %s" % (label, s["bottom"]["reached"],
                                                                 reference_bottom["reached"]))
            for name, t in reference_terms.items():
                theirs = s["terms"][name]
                note("terms", rel(theirs["value"], t["value"]))
                for key in ("ci68", "ci95", "fit_range_s"):
                    for k in range(2):
                        note("terms", rel(theirs[key][k], t[key][k]))
                if theirs["resolved"] != t["resolved"]:
                    failures.append("%s: %s resolved %s vs %s" % (label, name, theirs["resolved"],
                                                                  t["resolved"]))
    check_datasheet(args, failures)
    print("worst relative difference, dtgcal vs numpy (scipy chi2):")
    for key in sorted(worst):
        print("  %-6s %.3g" % (key, worst[key]))
        if worst[key] > args.rel:
            failures.append("%s differs by %.3g (> %g)" % (key, worst[key], args.rel))
    for f in failures:
        print("MISMATCH:", f)
    print("OK" if not failures else "%d mismatch(es)" % len(failures))
    return 0 if not failures else 1


# ---- the units people compare: pooled curves, datasheet units, Kalibr -------------------------

def pooled(curves):
    """The EDF-weighted mean of the series' Allan variances at each factor m; edf the sum."""
    by_m = {}
    for points in curves:
        for p in points:
            by_m.setdefault(p["m"], []).append(p)
    out = []
    for m in sorted(by_m):
        ps = by_m[m]
        e = sum(p["edf"] for p in ps)
        dev = math.sqrt(sum(p["edf"] * p["adev"] ** 2 for p in ps) / e)
        out.append({"m": m, "adev": dev, "edf": e, "n": sum(p["n"] for p in ps),
                    "ci68": interval(dev, e, ONE_SIGMA), "ci95": interval(dev, e, 0.95),
                    "series": len(ps)})
    return out


def bartlett_p(avar, nu):
    """Bartlett's test of equal variances from variances and their degrees of freedom."""
    avar, nu = np.asarray(avar, float), np.asarray(nu, float)
    k, total = len(avar), nu.sum()
    pooled_var = np.sum(nu * avar) / total
    M = total * math.log(pooled_var) - np.sum(nu * np.log(avar))
    C = 1 + (np.sum(1 / nu) - 1 / total) / (3 * (k - 1))
    return float(chi2.sf(max(M / C, 0.0), k - 1))


def line_at(points, lo, hi, slope, tau_read):
    """The line of the given log-log slope fitted (least squares in log adev) through the
    points with lo <= tau <= hi, read at tau_read."""
    chosen = [p for p in points if lo <= p["tau_s"] <= hi]
    logs = [math.log(p["adev"]) - slope * math.log(p["tau_s"] / tau_read) for p in chosen]
    return math.exp(sum(logs) / len(logs)), len(chosen)


def yaml_value(text, key):
    for line in text.splitlines():
        if line.startswith(key + ":"):
            return float(line.split(":", 1)[1].split("#")[0])
    raise KeyError(key)


def check_datasheet(args, failures):
    rng = np.random.default_rng(20260311)
    rate_hz, n, visits = 10.0, 20000, 6
    N_true = np.array([0.10, 0.12])    # deg/h*s^0.5: white rate of PSD N^2
    K_true = np.array([0.010, 0.008])  # deg/h/s^0.5: E b(t)^2 = K^2 t
    data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")
    work = args.workdir
    result = os.path.join(work, "result.json")
    subprocess.run([args.dtgcal, "solve", os.path.join(data, "examples", "table2-ideal.csv"),
                    "--lat", "55.75", "--json", result], check=True, stdout=subprocess.DEVNULL)
    p = json.load(open(result))["gyros"][0]["parameters"]
    K = np.array([[p["Kx"]["value"], p["Kxy"]["value"]], [p["Kyx"]["value"], p["Ky"]["value"]]])
    Kinv = np.linalg.inv(K)
    rates = {}
    csv = os.path.join(work, "datasheet_samples.csv")
    with open(csv, "w") as f:
        f.write("start,position,t_s,Jx_mA,Jy_mA\n")
        for v in range(visits):
            w = (rng.standard_normal((n, 2)) * N_true * math.sqrt(rate_hz) +
                 np.cumsum(rng.standard_normal((n, 2)) * K_true / math.sqrt(rate_hz), axis=0))
            w += np.array([30.0, -12.0]) * (v + 1)  # each visit its own offset
            J = w @ Kinv.T
            label = "P%d" % (v + 1)
            rates[label] = J @ K.T  # what dtgcal's K J gives, to round-off
            for i in range(n):
                f.write("s1,%s,%r,%r,%r\n" % (label, i / rate_hz, float(J[i, 0]), float(J[i, 1])))
    out, imu, imu2 = (os.path.join(work, x) for x in ("datasheet.json", "imu.yaml", "imu2.yaml"))
    run = subprocess.run([args.dtgcal, "allan", csv, "--calibration", result, "--json", out,
                          "--kalibr", imu], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    if run.returncode != 0:
        failures.append("dtgcal allan --kalibr failed: " + run.stderr)
        return
    run = subprocess.run([args.dtgcal, "coefficients", result, "--format", "kalibr", "--allan",
                          out, "--out", imu2], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                         text=True)
    if run.returncode != 0:
        failures.append("dtgcal coefficients --format kalibr failed: " + run.stderr)
        return
    doc = json.load(open(out))
    worst = {}

    def close(what, got, expected, tol):
        r = rel(got, expected)
        worst[what] = max(worst.get(what, 0.0), r)
        if r > tol:
            failures.append("%s: %r vs %r (relative %.3g > %g)" % (what, got, expected, r, tol))

    rad = math.pi / 180 / 3600  # deg/h -> rad/s
    larger = {"arw": 0.0, "rrw": 0.0}
    for axis, a in (("x", 0), ("y", 1)):
        curves = [analyse(rates[label][:, a], rate_hz, "octave")[0]
                  for label in sorted(rates)]
        ref = pooled(curves)
        pool = [q for q in doc["pooled"] if q["axis"] == axis]
        if len(pool) != 1 or pool[0]["unit"] != "deg/h" or len(pool[0]["series"]) != visits:
            failures.append("axis %s: not one pool of %d series in deg/h" % (axis, visits))
            continue
        pool = pool[0]
        for mine, theirs in zip(ref, pool["points"]):
            close("pooled adev", theirs["adev"], mine["adev"], 1e-9)
            close("pooled edf", theirs["edf"], mine["edf"], 1e-9)
            close("pooled ci68", theirs["ci68"][1], mine["ci68"][1], 1e-9)
        for q in ref:
            q["tau_s"] = q["m"] / rate_hz
        t = terms(ref)
        for name in ("angle_random_walk", "bias_instability", "rate_random_walk"):
            close("pooled terms", pool["terms"][name]["value"], t[name]["value"], 1e-9)
            if pool["terms"][name]["resolved"] != t[name]["resolved"]:
                failures.append("axis %s %s: resolved differs" % (axis, name))
        arw, rrw = pool["terms"]["angle_random_walk"], pool["terms"]["rate_random_walk"]
        if not (arw["resolved"] and rrw["resolved"]):
            failures.append("axis %s: the pool does not resolve N and K" % axis)
        # Bartlett's p where the angle random walk is read.
        at = [p for c in curves for p in c if abs(p["tau_s"] - pool["homogeneity"]["tau_s"]) < 1e-12]
        close("bartlett p", pool["homogeneity"]["bartlett_p"],
              bartlett_p([p["adev"] ** 2 for p in at], [p["edf"] for p in at]), 1e-9)
        # The textbook reading of the numpy curve.
        N_line, used = line_at(ref, 0.0, 1.0, -0.5, 1.0)
        K_line, used_k = line_at(ref, 100.0, 1e9, 0.5, 3.0)
        if used < 3 or used_k < 2:
            failures.append("axis %s: too few points for the line fits" % axis)
        close("N vs the slope -1/2 line at 1 s", arw["value"], N_line, 0.03)
        close("K vs the slope +1/2 line at 3 s", rrw["value"], K_line, 0.15)
        close("N vs the truth", arw["value"], N_true[a], 0.05)
        close("K vs the truth", rrw["value"], K_true[a], 0.3)
        # The datasheet units, by hand.
        d = pool["datasheet"]
        N, B, Kr = arw["value"], pool["terms"]["bias_instability"]["value"], rrw["value"]
        close("datasheet", d["angle_random_walk_deg_rth"]["value"], N / 60, 1e-12)
        close("datasheet", d["angle_random_walk_rad_s_rthz"]["value"], N * rad, 1e-12)
        close("datasheet", d["angle_random_walk_rad_s_rthz"]["value"],
              d["angle_random_walk_deg_rth"]["value"] * math.pi / 180 / 60, 1e-12)
        close("datasheet", d["bias_instability_deg_h"]["value"], B, 1e-12)
        close("datasheet", d["rate_random_walk_deg_h_rth"]["value"], Kr * 60, 1e-12)
        close("datasheet", d["rate_random_walk_rad_s2_rthz"]["value"], Kr * rad, 1e-12)
        close("datasheet", d["angle_random_walk_deg_rth"]["ci68"][1], arw["ci68"][1] / 60, 1e-12)
        larger["arw"] = max(larger["arw"], N_line * rad)
        larger["rrw"] = max(larger["rrw"], K_line * rad)
        for s in doc["series"]:
            if s["axis"] == axis and s["datasheet"] is not None:
                close("datasheet", s["datasheet"]["angle_random_walk_deg_rth"]["value"],
                      s["terms"]["angle_random_walk"]["value"] / 60, 1e-12)
    text, text2 = open(imu).read(), open(imu2).read()
    pool_rad = max(q["datasheet"]["angle_random_walk_rad_s_rthz"]["value"] for q in doc["pooled"])
    walk_rad = max(q["datasheet"]["rate_random_walk_rad_s2_rthz"]["value"] for q in doc["pooled"])
    close("kalibr", yaml_value(text, "gyroscope_noise_density"), pool_rad, 1e-12)
    close("kalibr", yaml_value(text, "gyroscope_random_walk"), walk_rad, 1e-12)
    close("kalibr", yaml_value(text, "update_rate"), rate_hz, 1e-9)
    close("kalibr vs the line fits", yaml_value(text, "gyroscope_noise_density"), larger["arw"],
          0.03)
    close("kalibr vs the line fits", yaml_value(text, "gyroscope_random_walk"), larger["rrw"],
          0.15)
    for key in ("gyroscope_noise_density", "gyroscope_random_walk", "update_rate"):
        if yaml_value(text, key) != yaml_value(text2, key):
            failures.append("%s: allan --kalibr %r, coefficients --format kalibr %r" % (
                key, yaml_value(text, key), yaml_value(text2, key)))
    print("units people compare, worst relative difference:")
    for key in sorted(worst):
        print("  %-34s %.3g" % (key, worst[key]))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="command", required=True)
    c = sub.add_parser("check", help="compare dtgcal allan with this implementation")
    c.add_argument("--dtgcal", default=os.path.join(os.path.dirname(__file__), "..", "build",
                                                     "dtgcal"))
    c.add_argument("--workdir", default=None)
    c.add_argument("--rel", type=float, default=1e-9)
    args = ap.parse_args()
    if args.workdir is None:
        args.workdir = tempfile.mkdtemp(prefix="allan_reference_")
    sys.exit(check(args))


if __name__ == "__main__":
    main()
