#!/usr/bin/env python3
"""Self-check of compare.py and `ft4cal fit`: writes into DIR (argument) a
design.json (from `ft4cal design --study examples/studies/thesis-none.toml`,
given as the second argument) and a results.csv whose responses are the
study's Eq. 14-17 at each run's coded factors, times (1 + 0.2 % Gaussian
noise, seed 3); wall friction angle and bulk density are constants plus
noise. Fitting DIR with `--select all` and running compare.py on it must
give back the published coefficients within a few standard errors.

    ft4cal design --study examples/studies/thesis-none.toml --format json > /tmp/d.json
    python3 validation/thesis-none/synthetic.py /tmp/syn /tmp/d.json
    ft4cal fit --results /tmp/syn --select all --out /tmp/syn/model.json
    python3 validation/thesis-none/compare.py /tmp/syn
"""
import csv, json, os, random, sys

here = os.path.dirname(os.path.abspath(__file__))
repo = os.path.dirname(os.path.dirname(here))
out, design_path = sys.argv[1], sys.argv[2]
random.seed(3)
published = json.load(open(os.path.join(repo, "examples/data/published-model.json")))
design = json.load(open(design_path))
short = {"young_pa": "Young", "diameter_m": "dia", "friction": "mu", "restitution": "e"}
keys = ["pre_shear_stress", "yield_slope", "yield_intercept", "compressibility", "wall_friction_angle", "bulk_density"]
os.makedirs(out, exist_ok=True)
json.dump(design, open(os.path.join(out, "design.json"), "w"), indent=2)
with open(os.path.join(out, "results.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["run"] + design["factors"] + keys + ["status", "wall_time_s", "particles", "message"])
    for r in design["runs"]:
        x = {short[n]: r["coded"][n] for n in design["factors"]}
        v = {}
        for resp in published["responses"]:
            y = 0.0
            for term, c in resp["terms"].items():
                p = 1.0
                if term != "1":
                    for n in term.split("*"):
                        p *= x[n]
                y += c * p
            v[resp["name"]] = y * (1 + random.gauss(0, 0.002))
        v["wall_friction_angle"] = 14.0 + random.gauss(0, 0.1)
        v["bulk_density"] = 900.0 + random.gauss(0, 3.0)
        w.writerow([r["run"]] + [r["physical"][n] for n in design["factors"]] + [v[k] for k in keys] + ["ok", "1.0", "4000", ""])
