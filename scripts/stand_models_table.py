#!/usr/bin/env python3
"""Free vs kinematic passport (docs/plans.md): for each plan, the number of stand parameters, the
rank and the Cramer-Rao 1-sigma of every gyro parameter with the passport estimated from the
plan's own data, free and kinematic, without and with a 900-arcsec level prior. Every column is
one `dtgcal plan PLAN --lat 55.75 --estimate-passport --stand-model M [--level-prior-arcsec 900]
[--fit-wh] --json OUT` call; the script prints the calls and a markdown table.

  /usr/bin/python3 scripts/stand_models_table.py [--dtgcal build/dtgcal]
"""
import argparse
import json
import os
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PLANS = [("eight-position.yaml", False), ("four-azimuths.yaml", False), ("tilted-45.yaml", True)]
NAMES = ["Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy", "wh"]


def column(dtgcal, plan, fit_wh, model, prior):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "r.json")
        cmd = [dtgcal, "plan", os.path.join(ROOT, "data", "plans", plan), "--lat", "55.75",
               "--estimate-passport", "--stand-model", model]
        if prior:
            cmd += ["--level-prior-arcsec", "900"]
        if fit_wh:
            cmd += ["--fit-wh"]
        subprocess.run(cmd + ["--json", out], check=True, stdout=subprocess.DEVNULL)
        shown = " ".join(["dtgcal"] + cmd[1:2] + ["data/plans/" + plan] + cmd[3:])
        return shown, json.load(open(out))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dtgcal", default=os.path.join(ROOT, "build", "dtgcal"))
    a = ap.parse_args()
    rows = []
    for plan, fit_wh in PLANS:
        for prior in (False, True):
            for model in ("free", "kinematic"):
                shown, j = column(a.dtgcal, plan, fit_wh, model, prior)
                print(shown)
                rows.append((plan.replace(".yaml", ""), "900" if prior else "none", model, j))
    print()
    head = "| plan | level prior | model | stand params | rank | " + " | ".join(NAMES) + " |"
    print(head)
    print("|" + "---|" * (head.count("|") - 1))
    for plan, prior, model, j in rows:
        cells = []
        for n in NAMES:
            p = j["parameters"].get(n)
            s = p["sigma"] if p else None
            cells.append("-" if p is None else ("unobs." if s is None else "%.4g" % s))
        print("| %s | %s | %s | %d | %d/%d | %s |" % (plan, prior, model, j["stand_parameter_count"],
              j["rank"], j["parameter_count"], " | ".join(cells)))


if __name__ == "__main__":
    main()
