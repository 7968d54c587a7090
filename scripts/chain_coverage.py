#!/usr/bin/env python3
"""Coverage of the whole stand-to-gyro chain as an operator runs it (docs/uncertainty.md,
"The whole chain").

Each chain is three CLI commands on the physics simulator, with a stand truth the estimators do
not see:
  1. dtgcal run --backend sim --plan data/plans/four-azimuths.yaml --stand-passport TRUTH
       --archive A.db --session cal --seed 2s            (gyro 1, the Table 2 gyro)
  2. dtgcal passport estimate --archive A.db --session cal --lat 55.75 --model M --store
       [--level-prior-arcsec P]
  3. dtgcal certify --backend sim --gyro G2 --stand-passport TRUTH --archive A.db --seed 2s+1
       (gyro 2, another gyro, on the seed's eight-position plan; the stored passport applied)
and z = (estimate - truth) / sigma of gyro 2's parameters, whose mean square is 1 where the
stated sigmas are honest and whose mean is 0 where the transfer is unbiased. A clean chain that a
step refuses (exit 3) is counted: the consistency gate's alpha (1e-3) is the rate it allows.

Stand truths (--stand, repeatable; each chain draws its own stand from the kind):
  passport:LO-HI     every angle of every position LO..HI arcsec in size, random sign
  kinematic:LO-HI    a kinematic stand (dtg-stand-kinematic/1) with every error source LO..HI
                     arcsec in size, random sign
  file:PATH          this stand for every chain (a passport JSON or a kinematic YAML)

Usage: scripts/chain_coverage.py [--dtgcal build/dtgcal] [--chains 1000] [--jobs 2]
         [--model free] [--model kinematic] [--stand passport:100-400] [--stand ...]
         [--level-prior-arcsec P] [--gauge-prior-arcsec G] [--first-seed 1] [--markdown]
         [--json OUT]
The chains of every (stand, model) pair run in parallel (--jobs processes); at about 1 s per
chain on one core, 1,000 chains take 8-9 minutes on two.
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PARAMS = ["Kx", "Ky", "Kxy", "Kyx", "wgx", "wgy", "wkvx", "wkvy"]
LABELS = ["1A", "1B", "1C", "1D", "2A", "2B", "2C", "2D"]
# Gyro 2: another gyro than the stand was calibrated with (other scale factors, cross terms of
# the other sign, other g-drifts), the Table 2 gyro's noise.
GYRO2 = {"Kx": 81.37, "Ky": 68.95, "Kxy": -0.874, "Kyx": 1.215, "wgx": -1.63, "wgy": 3.12,
         "wkvx": 0.52, "wkvy": -0.41}


def gyro2_file(directory):
    out = []
    for line in open(os.path.join(ROOT, "data", "gyros", "table2.yaml")):
        m = re.match(r"^(\w+):(\s*)([-+0-9.eE]+)(.*)$", line)
        if m and m.group(1) in GYRO2:
            line = "%s:%s%r%s\n" % (m.group(1), m.group(2), GYRO2[m.group(1)], m.group(4))
        elif line.startswith("id:"):
            line = "id: CHAIN-G2\n"
        out.append(line)
    path = os.path.join(directory, "gyro2.yaml")
    open(path, "w").write("".join(out))
    return path


def sized(rng, lo, hi):
    return rng.choice((-1.0, 1.0)) * rng.uniform(lo, hi)


def stand_kind(kind):
    """(name, lo, hi) of a random kind, or ("file", path); SystemExit naming the option."""
    name, _, arg = kind.partition(":")
    if name == "file":
        if not os.path.isfile(arg):
            raise SystemExit("--stand %s: no such file" % kind)
        return name, os.path.abspath(arg)
    m = re.fullmatch(r"([0-9.]+)-([0-9.]+)", arg)
    if name not in ("passport", "kinematic") or not m or float(m.group(1)) > float(m.group(2)):
        raise SystemExit("--stand %s: expected passport:LO-HI, kinematic:LO-HI (arcsec, LO <= HI) "
                         "or file:PATH" % kind)
    return name, float(m.group(1)), float(m.group(2))


def stand_truth(kind, rng, directory):
    """The chain's stand truth file."""
    parsed = stand_kind(kind)
    if parsed[0] == "file":
        return parsed[1]
    name, lo, hi = parsed
    if name == "passport":
        stand = {"format": "dtg-stand-passport/1", "stand": "CHAIN-STAND",
                 "positions": {l: {k: sized(rng, lo, hi) / 3600.0
                                   for k in ("alpha_deg", "beta_deg", "gamma_deg")}
                               for l in LABELS}}
        path = os.path.join(directory, "stand.json")
        json.dump(stand, open(path, "w"))
        return path
    if name == "kinematic":
        def pair():
            return "[%.3f, %.3f]" % (sized(rng, lo, hi), sized(rng, lo, hi))
        stops = lambda: "{%s}" % ", ".join("%d: %.3f" % (s, sized(rng, lo, hi))
                                            for s in range(0, 360, 45))
        text = ("format: dtg-stand-kinematic/1\nstand: CHAIN-STAND\n"
                "base_level_arcsec: %s\nframe_axis_arcsec: %s\nplatform_axis_arcsec: %s\n"
                "frame_index_arcsec: %s\nplatform_index_arcsec: %s\n"
                "mounting_arcsec: [%.3f, %.3f, %.3f]\n"
                % (pair(), pair(), pair(), stops(), stops(), sized(rng, lo, hi),
                   sized(rng, lo, hi), sized(rng, lo, hi)))
        path = os.path.join(directory, "stand.yaml")
        open(path, "w").write(text)
        return path


def step(cmd):
    """(exit code, error id or None)."""
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    ids = re.findall(r"\[([a-z0-9_.-]+)\]\s*$", p.stderr.strip())
    return p.returncode, (ids[-1] if ids else p.stderr.strip()[-300:] or None)


def one_chain(args, kind, model, seed, gyro2, work):
    d = os.path.join(work, "%s-%s-%d" % (re.sub(r"[^a-z0-9]+", "_", kind), model, seed))
    os.makedirs(d)
    rng = random.Random("%s/%d" % (kind, seed))
    truth = stand_truth(kind, rng, d)
    db = os.path.join(d, "A.db")
    rc, why = step([args.dtgcal, "run", "--backend", "sim", "--plan",
                    os.path.join(ROOT, "data", "plans", "four-azimuths.yaml"),
                    "--stand-passport", truth, "--archive", db, "--session", "cal",
                    "--seed", str(2 * seed)])
    if rc:
        return {"seed": seed, "refused": "run", "rc": rc, "why": why}
    cmd = [args.dtgcal, "passport", "estimate", "--archive", db, "--session", "cal", "--lat",
           "55.75", "--model", model, "--store", "--out", os.path.join(d, "passport.json")]
    if args.level_prior_arcsec is not None:
        cmd += ["--level-prior-arcsec", str(args.level_prior_arcsec)]
    if args.gauge_prior_arcsec is not None:
        cmd += ["--gauge-prior-arcsec", str(args.gauge_prior_arcsec)]
    rc, why = step(cmd)
    if rc:
        return {"seed": seed, "refused": "passport", "rc": rc, "why": why}
    out = os.path.join(d, "g2.json")
    rc, why = step([args.dtgcal, "certify", "--backend", "sim", "--gyro", gyro2,
                    "--stand-passport", truth, "--archive", db, "--seed", str(2 * seed + 1),
                    "--session", "g2", "--json", out])
    if rc:
        return {"seed": seed, "refused": "certify", "rc": rc, "why": why}
    g = json.load(open(out))["gyros"][0]["parameters"]
    z = {p: (g[p]["value"] - GYRO2[p]) / g[p]["sigma"] for p in PARAMS}
    res = {"seed": seed, "z": z}
    # How the passport sized the directions it held (gauge_variance.h): the free model's choice.
    held = json.load(open(os.path.join(d, "passport.json")))["estimation"].get("held_directions")
    res["held_size"] = held.get("size", held.get("source")) if held else None
    res["stand_sigma"] = {p: g[p].get("budget", {}).get("stand") for p in ("Kxy", "Kyx")}
    res["sigma"] = {p: g[p]["sigma"] for p in PARAMS}
    # The stand's common rotation (the passport's gauge), arcsec: the truth's mean angles over
    # the plan's positions (a kinematic truth's, as the simulator places them).
    if truth.endswith(".json"):
        pos = list(json.load(open(truth))["positions"].values())
    else:
        tj = os.path.join(d, "truth.json")
        subprocess.run([args.dtgcal, "simulate", "--plan",
                        os.path.join(ROOT, "data", "plans", "four-azimuths.yaml"), "--gyro",
                        gyro2, "--passport", truth, "--lat", "55.75", "--csv",
                        os.path.join(d, "t.csv"), "--truth-json", tj], check=True,
                       capture_output=True)
        pos = list(json.load(open(tj))["passport"]["positions"].values())
    res["mean_arcsec"] = [3600.0 * sum(e[k] for e in pos) / len(pos)
                          for k in ("alpha_deg", "beta_deg", "gamma_deg")]
    if not args.keep:
        for f in os.listdir(d):
            os.remove(os.path.join(d, f))
        os.rmdir(d)
    return res


def summary(results):
    ok = [r for r in results if "z" in r]
    n = len(ok)
    s = {"chains": len(results), "answered": n,
         "refused": [{k: r[k] for k in ("seed", "refused", "rc", "why")}
                     for r in results if "z" not in r], "params": {}}
    for p in PARAMS:
        zs = [r["z"][p] for r in ok]
        if not zs:
            continue
        z2 = [z * z for z in zs]
        mean_z2 = sum(z2) / n
        sd_z2 = math.sqrt(sum((v - mean_z2) ** 2 for v in z2) / max(n - 1, 1))
        mean_z = sum(zs) / n
        s["params"][p] = {"mean_z2": mean_z2, "se_z2": sd_z2 / math.sqrt(n), "mean_z": mean_z,
                          "se_z": math.sqrt(max(sum((v - mean_z) ** 2 for v in zs), 0.0)
                                            / max(n - 1, 1) / n)}
    if s["params"]:
        s["mean_z2_all"] = sum(v["mean_z2"] for v in s["params"].values()) / len(s["params"])
    return s


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--dtgcal", default=os.path.join(ROOT, "build", "dtgcal"))
    ap.add_argument("--chains", type=int, default=1000, help="chains per (stand, model)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--model", action="append", choices=["free", "kinematic"])
    ap.add_argument("--stand", action="append", help="stand truth kind (see above)")
    ap.add_argument("--level-prior-arcsec", type=float, default=None,
                    help="passport estimate's level prior, arcsec (default: none)")
    ap.add_argument("--gauge-prior-arcsec", type=float, default=None,
                    help="passport estimate's gauge prior: the lab's 1-sigma of the stand's "
                         "common rotation, arcsec (default: none, the positions' scatter)")
    ap.add_argument("--first-seed", type=int, default=1)
    ap.add_argument("--markdown", action="store_true", help="print the docs table")
    ap.add_argument("--json", help="write every chain's z and refusal here")
    ap.add_argument("--keep", action="store_true", help="keep each chain's files")
    args = ap.parse_args()
    args.dtgcal = os.path.abspath(args.dtgcal)
    models = args.model or ["free", "kinematic"]
    stands = args.stand or ["passport:100-400", "kinematic:100-400"]
    for kind in stands:  # refuse a bad --stand before any chain runs
        stand_kind(kind)
    work = tempfile.mkdtemp(prefix="dtg-chains-")
    gyro2 = gyro2_file(work)
    everything = {}
    with concurrent.futures.ProcessPoolExecutor(max_workers=args.jobs) as pool:
        for kind in stands:
            for model in models:
                seeds = range(args.first_seed, args.first_seed + args.chains)
                futures = [pool.submit(one_chain, args, kind, model, s, gyro2, work)
                           for s in seeds]
                results = []
                for k, f in enumerate(concurrent.futures.as_completed(futures), 1):
                    results.append(f.result())
                    if k % 50 == 0 or k == len(futures):
                        print("%s, %s: %d/%d chains" % (kind, model, k, len(futures)),
                              file=sys.stderr, flush=True)
                results.sort(key=lambda r: r["seed"])
                s = summary(results)
                everything["%s %s" % (kind, model)] = {"summary": s, "chains": results}
                report(kind, model, s, args.markdown)
    if args.json:
        json.dump(everything, open(args.json, "w"), indent=1)


def report(kind, model, s, markdown):
    refused = len(s["refused"])
    ids = sorted({str(r["why"]) for r in s["refused"]})
    if markdown:
        cells = " | ".join("%.2f (%+.2f)" % (v["mean_z2"], v["mean_z"])
                           for v in s["params"].values())
        print("| %s | %s | %d | %s | %.3f | %d (%s) |"
              % (kind, model, s["answered"], cells, s.get("mean_z2_all", float("nan")), refused,
                 ", ".join(ids) or "-"))
        return
    print("\n%s, model %s: %d chains answered, %d refused %s"
          % (kind, model, s["answered"], refused, ids))
    print("  param   mean z^2 (se)     mean z (se)")
    for p, v in s["params"].items():
        print("  %-6s  %.3f (%.3f)    %+.3f (%.3f)" % (p, v["mean_z2"], v["se_z2"], v["mean_z"],
                                                    v["se_z"]))
    if "mean_z2_all" in s:
        print("  mean z^2 over the parameters: %.3f" % s["mean_z2_all"])


if __name__ == "__main__":
    main()
