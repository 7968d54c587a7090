#!/usr/bin/python3
"""dtgcal's joint fit against the same problem written naively with scipy (issue 3).

The problem: the seed's 8-position plan run 4 times at each of 8 base azimuths (0, 45, ..., 315
deg): 256 rows, one gyro, 64 starts, the passport of the 8 position labels estimated with
10-arcsec priors on the tilts (alpha, beta) and the gauge mean(gamma) = 0: 8 + 128 + 24 = 160
parameters.

Everything on the scipy side is independent of the C++ code: the measurements are generated here
with numpy from docs/physics.md (sections 2-3), and the fit is scipy.optimize.least_squares with its
default finite-difference Jacobian on the same whitened residuals; the gauge is imposed exactly by
parameterisation (gamma of the last label = -sum of the others) rather than by a soft constraint.

Reported: wall time of scipy's fit vs the whole `dtgcal solve` process (best of --repeat runs of
each), the speed ratio, and max |dtgcal - scipy| / sigma_dtgcal over all 160 parameters.

Usage: /usr/bin/python3 benchmarks/compare_scipy.py [--dtgcal build/dtgcal] [--repeat 5]
"""
import argparse
import csv
import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.optimize import least_squares

W_DEG_H = 7.292115e-5 * 180.0 / math.pi * 3600.0  # WGS84 Earth rate, deg/h (docs/physics.md section 5)
LAT_DEG, HEIGHT_M = 55.75, 150.0
SIGMA_J_MA = 2e-4
TILT_SIGMA_RAD = 10.0 / 3600.0 * math.pi / 180.0
LABELS = ["1A", "1B", "1C", "1D", "2A", "2B", "2C", "2D"]


# Passive rotations of docs/physics.md section 5.
def r1(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, s], [0, -s, c]])


def r2(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])


def r3(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])


def case_from_geo(theta, phi, psi, alpha, beta, gamma):
    return r3(gamma) @ r2(beta) @ r1(alpha) @ r3(phi) @ r1(theta) @ r3(psi)


def earth_rate_enu():
    lat = math.radians(LAT_DEG)
    return np.array([0.0, W_DEG_H * math.cos(lat), W_DEG_H * math.sin(lat)])


def currents(K, Wn, w0, At):
    """Seed eq. 2 solved for J: K J = w_case - w0 - Wn n (wh = 0)."""
    w = At @ earth_rate_enu()
    n = At[:, 2]
    return np.linalg.solve(K, w[:2] - w0 - Wn @ n[:2])


def plan_rows():
    rows = []
    for a in range(8):
        for run in range(4):
            for i, label in enumerate(LABELS):
                group = 1 if label[0] == "1" else 2
                rows.append(dict(start=f"s{group}a{a}r{run}", position=label,
                                 theta_deg=0.0 if group == 1 else 90.0, phi_deg=90.0 * (i % 4),
                                 base_azimuth_deg=45.0 * a))
    return rows


def simulate(seed):
    rng = np.random.default_rng(seed)
    K = np.array([[74.932, 1.502], [-1.436, 74.437]])  # Table 2 gyro (docs/physics.md section 14)
    wg = dict(wgx=2.050, wgy=2.070, wkvx=0.279, wkvy=0.260)
    Wn = np.array([[wg["wgx"], -wg["wkvx"]], [wg["wkvy"], wg["wgy"]]])
    angles = {l: np.array([rng.normal(0, TILT_SIGMA_RAD), rng.normal(0, TILT_SIGMA_RAD),
                           rng.uniform(-1e-3, 1e-3)]) for l in LABELS}
    mean_gamma = np.mean([angles[l][2] for l in LABELS])
    for l in LABELS:
        angles[l][2] -= mean_gamma
    rows = plan_rows()
    w0 = {}
    for r in rows:
        if r["start"] not in w0:
            w0[r["start"]] = rng.uniform(-2, 2, 2)
        a = angles[r["position"]]
        At = case_from_geo(math.radians(r["theta_deg"]), math.radians(r["phi_deg"]),
                           math.radians(r["base_azimuth_deg"]), *a)
        J = currents(K, Wn, w0[r["start"]], At) + rng.normal(0, SIGMA_J_MA, 2)
        r.update(Jx_mA=J[0], Jy_mA=J[1], sigma_Jx_mA=SIGMA_J_MA, sigma_Jy_mA=SIGMA_J_MA)
    return rows


def write_inputs(directory, rows):
    csv_path = os.path.join(directory, "m.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()})
    passport = {"format": "dtg-stand-passport/1", "stand": "scipy-comparison", "positions": {
        l: {"alpha_deg": 0.0, "beta_deg": 0.0, "gamma_deg": 0.0,
            "sigma_alpha_deg": math.degrees(TILT_SIGMA_RAD),
            "sigma_beta_deg": math.degrees(TILT_SIGMA_RAD)} for l in LABELS}}
    passport_path = os.path.join(directory, "p.json")
    with open(passport_path, "w") as f:
        json.dump(passport, f)
    return csv_path, passport_path


class NaiveProblem:
    """x = [Kx Kxy Kyx Ky, wgx wgy wkvx wkvy, w0 (2 per start), alpha beta gamma per label
    (the last label's gamma is -sum of the other gammas: the gauge, exactly)]."""

    def __init__(self, rows):
        self.rows = rows
        self.starts = sorted({r["start"] for r in rows})
        self.start_index = {s: i for i, s in enumerate(self.starts)}
        self.n = 8 + 2 * len(self.starts) + 3 * len(LABELS) - 1

    def unpack(self, x):
        K = np.array([[x[0], x[1]], [x[2], x[3]]])
        Wn = np.array([[x[4], -x[6]], [x[7], x[5]]])
        w0 = x[8:8 + 2 * len(self.starts)].reshape(-1, 2)
        a = list(x[8 + 2 * len(self.starts):]) + [0.0]
        ang = np.array(a).reshape(-1, 3)
        ang[-1, 2] = -np.sum(ang[:-1, 2])
        return K, Wn, w0, ang

    def residuals(self, x):
        K, Wn, w0, ang = self.unpack(x)
        res = []
        for r in self.rows:
            At = case_from_geo(math.radians(r["theta_deg"]), math.radians(r["phi_deg"]),
                               math.radians(r["base_azimuth_deg"]), *ang[LABELS.index(r["position"])])
            J = currents(K, Wn, w0[self.start_index[r["start"]]], At)
            res.append((J[0] - r["Jx_mA"]) / r["sigma_Jx_mA"])
            res.append((J[1] - r["Jy_mA"]) / r["sigma_Jy_mA"])
        for l in range(len(LABELS)):  # tilt priors, centred on 0
            res.append(ang[l, 0] / TILT_SIGMA_RAD)
            res.append(ang[l, 1] / TILT_SIGMA_RAD)
        return np.array(res)

    def start_point(self):
        x = np.zeros(self.n)
        x[0], x[3] = 75.0, 75.0
        return x


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--dtgcal", default=os.path.join(here, "..", "build", "dtgcal"))
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--seed", type=int, default=2026)
    args = ap.parse_args()

    rows = simulate(args.seed)
    with tempfile.TemporaryDirectory() as d:
        csv_path, passport_path = write_inputs(d, rows)
        out = os.path.join(d, "o.json")
        cmd = [args.dtgcal, "solve", csv_path, "--lat", str(LAT_DEG), "--height", str(HEIGHT_M),
               "--method", "joint", "--passport", passport_path, "--estimate-passport", "--json", out]
        t_dtgcal = cpu_dtgcal = math.inf
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            c0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            p = subprocess.run(cmd, capture_output=True, text=True)
            c1 = resource.getrusage(resource.RUSAGE_CHILDREN)
            t_dtgcal = min(t_dtgcal, time.perf_counter() - t0)
            cpu_dtgcal = min(cpu_dtgcal, (c1.ru_utime + c1.ru_stime) - (c0.ru_utime + c0.ru_stime))
            if p.returncode != 0:
                sys.exit(f"dtgcal failed ({p.returncode}): {p.stderr}")
        with open(out) as f:
            result = json.load(f)

    problem = NaiveProblem(rows)
    t_scipy = cpu_scipy = math.inf
    for _ in range(max(1, args.repeat // 2)):
        t0, c0 = time.perf_counter(), time.process_time()
        fit = least_squares(problem.residuals, problem.start_point(), x_scale="jac",
                            xtol=1e-12, ftol=1e-12, gtol=1e-12)
        t_scipy = min(t_scipy, time.perf_counter() - t0)
        cpu_scipy = min(cpu_scipy, time.process_time() - c0)
    K, Wn, w0, ang = problem.unpack(fit.x)

    g = result["gyros"][0]
    pairs = []  # (name, dtgcal value, dtgcal sigma, scipy value)
    scipy_gyro = dict(Kx=K[0, 0], Kxy=K[0, 1], Kyx=K[1, 0], Ky=K[1, 1], wgx=Wn[0, 0],
                      wgy=Wn[1, 1], wkvx=-Wn[0, 1], wkvy=Wn[1, 0])
    for name, v in scipy_gyro.items():
        e = g["parameters"][name]
        pairs.append((name, e["value"], e["sigma"], v))
    for s, i in problem.start_index.items():
        for c, comp in enumerate(("w0x", "w0y")):
            e = g["drift"][s][comp]
            pairs.append((f"{comp}[{s}]", e["value"], e["sigma"], w0[i, c]))
    for l, label in enumerate(LABELS):
        for k, comp in enumerate(("alpha_deg", "beta_deg", "gamma_deg")):
            e = result["passport"][label][comp]
            pairs.append((f"{comp}[{label}]", e["value"], e["sigma"], math.degrees(ang[l, k])))
    worst = max(pairs, key=lambda p: abs(p[1] - p[3]) / p[2])
    max_z = abs(worst[1] - worst[3]) / worst[2]
    print(f"problem: {len(rows)} rows, {len(pairs)} parameters "
          f"(dtgcal reports {result['observability']['parameters']}, rank {result['observability']['rank']})")
    print(f"scipy least_squares (2-point FD Jacobian, trf): {t_scipy * 1e3:.1f} ms, "
          f"{fit.nfev} evaluations, cost {fit.cost:.6g}")
    print(f"dtgcal solve (whole process, best of {args.repeat}): {t_dtgcal * 1e3:.1f} ms")
    print(f"speed ratio scipy / dtgcal: {t_scipy / t_dtgcal:.0f}x wall, "
          f"{cpu_scipy / cpu_dtgcal:.0f}x CPU ({cpu_scipy * 1e3:.0f} ms vs {cpu_dtgcal * 1e3:.0f} ms); "
          f"load average {os.getloadavg()[0]:.1f}")
    print(f"max |dtgcal - scipy| / sigma: {max_z:.3g} ({worst[0]})")
    print(f"dtgcal chi2 {result['fit']['chi2']:.6g}, dof {result['fit']['dof']}; scipy 2*cost {2 * fit.cost:.6g}")


if __name__ == "__main__":
    main()
