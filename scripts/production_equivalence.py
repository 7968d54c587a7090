#!/usr/bin/env python3
"""Production equivalence (docs/plans.md, section 8): how many one-azimuth production
certifications, all in one joint `passport estimate`, know the stand as well as one four-azimuth
calibration? "As well" is judged where it matters: the `stand` budget line (and the total sigma)
of a LATER certification of a new gyro on the seed plan that uses the estimated passport.

Pipeline, all through the CLI (latitude 55.75, the stand of data/examples/kinematic-stand.yaml):
  1. `dtgcal simulate` N production sessions on data/plans/eight-position.yaml (azimuth 0), each
     a different gyro (the Table 2 gyro with production spreads), and one four-azimuth session;
  2. `dtgcal passport estimate SESSIONS --model free|kinematic --level-prior-arcsec 900
     --azimuth-prior-arcsec 900` (one joint fit);
  3. `dtgcal solve LATER.csv --passport P.json --json R.json`: the budget of the later
     certification (analytic method, as certify), read from gyros[0].parameters[*].budget.

  /usr/bin/python3 scripts/production_equivalence.py [--dtgcal build/dtgcal]
"""
import argparse
import json
import os
import re
import subprocess
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "data")
SEED_PLAN = os.path.join(DATA, "plans", "eight-position.yaml")
FOUR_AZ = os.path.join(DATA, "plans", "four-azimuths.yaml")
GYRO = os.path.join(DATA, "gyros", "table2.yaml")
STAND = os.path.join(DATA, "examples", "kinematic-stand.yaml")
# Stops at 200: the curve is flat from N = 1, and the joint fit's cost grows as N^2..N^3
# (N = 200: 10 s; N = 1000 did not finish in 5 min, 1.8 GB, with one thread).
NS = [1, 2, 3, 5, 10, 20, 50, 100, 200]
PRIOR_SCAN = ["900", "300", "100", "30"]  # arcsec, level = azimuth prior, at N = 10
GYRO_PARAMS = ["Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"]
# 1-sigma spread of a production batch around the Table 2 gyro (deg/h/mA, deg/h/g, deg/h): each
# session is its own gyro, so the stand is seen through different K and Wn.
SPREAD = {"Kx": 3, "Ky": 3, "Kxy": 1.5, "Kyx": 1.5, "wgx": 2, "wgy": 2, "wkvx": 0.3,
          "wkvy": 0.3, "w0x": 1, "w0y": 1}


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stderr))
    return p


def simulate(dtgcal, plan, gyro, seed, csv):
    # --level means: each mean drawn from its exact distribution. The sigma columns are the
    # noise model's, not the draw's, so the covariances below hardly depend on the seed.
    run([dtgcal, "simulate", "--plan", plan, "--gyro", gyro, "--passport", STAND, "--lat", "55.75",
         "--seed", str(seed), "--csv", csv, "--level", "means"])


def production_gyros(d, n):
    """n gyro descriptions G1..Gn: Table 2 with every parameter drawn from SPREAD (seeded)."""
    base = open(GYRO).read()
    rng = np.random.default_rng(1)
    paths = []
    for i in range(1, n + 1):
        text = re.sub(r"^id:.*$", "id: G%d" % i, base, flags=re.M)
        for key, s in SPREAD.items():
            v = float(re.search(r"^%s:\s*(\S+)" % key, text, re.M).group(1)) + rng.normal(0, s)
            text = re.sub(r"^%s:\s*\S+" % key, "%s: %.4f" % (key, v), text, flags=re.M)
        paths.append(os.path.join(d, "G%d.yaml" % i))
        open(paths[-1], "w").write(text)
    return paths


def passport(dtgcal, sessions, model, out, priors):
    cmd = [dtgcal, "passport", "estimate"] + sessions + ["--lat", "55.75", "--model", model,
                                                         "--out", out] + priors
    return run(cmd)


def later_budget(dtgcal, later_csv, passport_json, out):
    """{param: (stand, measurement, sigma)} of the later seed-plan certification."""
    run([dtgcal, "solve", later_csv, "--lat", "55.75", "--passport", passport_json, "--json", out])
    ps = json.load(open(out))["gyros"][0]["parameters"]
    return {n: (ps[n]["budget"]["stand"], ps[n]["budget"]["measurement"], ps[n]["sigma"])
            for n in GYRO_PARAMS}


def worst(b):
    # The parameters have different units: "worst" is the largest stand share, stand/measurement.
    return max(GYRO_PARAMS, key=lambda n: b[n][0] / b[n][1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", default=os.path.join(ROOT, "build", "dtgcal"))
    ap.add_argument("--level-prior-arcsec", default="900")
    ap.add_argument("--azimuth-prior-arcsec", default="900")
    ap.add_argument("--figure", default=os.path.join(ROOT, "docs", "plans",
                                                     "production-equivalence.png"))
    a = ap.parse_args()
    level = ["--level-prior-arcsec", a.level_prior_arcsec]
    both = level + ["--azimuth-prior-arcsec", a.azimuth_prior_arcsec]
    with tempfile.TemporaryDirectory() as d:
        sessions = []
        for i, g in enumerate(production_gyros(d, max(NS)), start=1):
            sessions.append(os.path.join(d, "s%d.csv" % i))
            simulate(a.dtgcal, SEED_PLAN, g, i, sessions[-1])
        four, later = os.path.join(d, "four.csv"), os.path.join(d, "later.csv")
        simulate(a.dtgcal, FOUR_AZ, GYRO, 100001, four)
        simulate(a.dtgcal, SEED_PLAN, GYRO, 100002, later)
        pj, rj = os.path.join(d, "p.json"), os.path.join(d, "r.json")

        # One azimuth cannot do without both priors: say how it fails without each.
        for name, priors in (("no prior", []), ("level prior only", level),
                             ("azimuth prior only", both[2:])):
            for model in ("free", "kinematic"):
                try:
                    passport(a.dtgcal, sessions[:10], model, pj, priors)
                    print("N=10, %s, %s: estimated" % (name, model))
                except RuntimeError as e:
                    code = re.findall(r"\[([a-z.-]+)\]", str(e))
                    print("N=10, %s, %s: exit 3 %s" % (name, model, code[-1] if code else ""))

        ref, rows, scan = {}, {}, {}
        for model in ("free", "kinematic"):
            # The four-azimuth reference with its own gauge (mean gamma = 0) and with the same
            # priors as production (the azimuth prior then fixes the gauge instead).
            for tag, priors in (("level", level), ("level+azimuth", both)):
                passport(a.dtgcal, [four], model, pj, priors)
                ref[model, tag] = later_budget(a.dtgcal, later, pj, rj)
            for n in NS:
                passport(a.dtgcal, sessions[:n], model, pj, both)
                rows[model, n] = later_budget(a.dtgcal, later, pj, rj)
            for s in PRIOR_SCAN:
                passport(a.dtgcal, sessions[:10], model, pj,
                         ["--level-prior-arcsec", s, "--azimuth-prior-arcsec", s])
                scan[model, s] = later_budget(a.dtgcal, later, pj, rj)

    # "Worst" is fixed per model at the largest N, so that every row shows the same parameter.
    w = {m: worst(rows[m, NS[-1]]) for m in ("free", "kinematic")}
    print("\nlater seed-plan certification: stand line / total sigma (deg/h/mA); worst = largest "
          "stand/measurement: free %s, kinematic %s" % (w["free"], w["kinematic"]))
    print("| passport from | free Kx stand | free Kx sigma | free %s stand | free %s sigma | "
          "kinematic Kx stand | kinematic Kx sigma | kinematic %s stand | kinematic %s sigma |"
          % (w["free"], w["free"], w["kinematic"], w["kinematic"]))
    print("|---|---|---|---|---|---|---|---|---|")

    def cells(b, model):
        return " | ".join("%.4f | %.4f" % (b[n][0], b[n][2]) for n in ("Kx", w[model]))

    def row(label, get):
        print("| %s | %s | %s |" % (label, cells(get("free"), "free"),
                                    cells(get("kinematic"), "kinematic")))

    for n in NS:
        row("%d one-azimuth" % n, lambda m: rows[m, n])
    for tag in ("level", "level+azimuth"):
        row("one four-azimuth (%s prior)" % tag, lambda m: ref[m, tag])
    print("| ideal stand (measurement line) | - | %.4f | - | %.4f | - | %.4f | - | %.4f |" % (
        rows["free", 1]["Kx"][1], rows["free", 1][w["free"]][1], rows["kinematic", 1]["Kx"][1],
        rows["kinematic", 1][w["kinematic"]][1]))
    print("\nboth priors at S arcsec, N = 10 (one azimuth): the stand line is the priors'")
    print("| S (arcsec) | free Kx stand | free Kx sigma | free %s stand | free %s sigma | "
          "kinematic Kx stand | kinematic Kx sigma | kinematic %s stand | kinematic %s sigma |"
          % (w["free"], w["free"], w["kinematic"], w["kinematic"]))
    print("|---|---|---|---|---|---|---|---|---|")
    for s in PRIOR_SCAN:
        row(s, lambda m: scan[m, s])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, pick in zip(axes, ("Kx", "worst")):
        for model, colour in (("free", "C0"), ("kinematic", "C1")):
            name = "Kx" if pick == "Kx" else w[model]
            ax.plot(NS, [rows[model, n][name][0] for n in NS], "o-", color=colour,
                    label="%s: N one-azimuth gyros (%s)" % (model, name))
            for tag, style in (("level", "--"), ("level+azimuth", ":")):
                ax.axhline(ref[model, tag][name][0], color=colour, ls=style,
                           label="%s: one four-azimuth (%s prior)" % (model, tag))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("N production certifications at azimuth 0 in the passport fit")
        ax.set_ylabel("stand line of the later certification")
        ax.set_title("Kx" if pick == "Kx" else "worst parameter (stand/measurement): free %s, "
                     "kinematic %s" % (w["free"], w["kinematic"]), fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("level prior %s arcsec, azimuth prior %s arcsec" %
                 (a.level_prior_arcsec, a.azimuth_prior_arcsec), fontsize=9)
    fig.tight_layout()
    fig.savefig(a.figure, dpi=100)
    print("wrote", os.path.relpath(a.figure, ROOT))


if __name__ == "__main__":
    main()
