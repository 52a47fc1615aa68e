#!/usr/bin/env python3
"""Side by side: the study's published cohesionless equations (Eq. 14-17,
examples/data/published-model.json) against the sweep in this folder
(design.json, results.csv) and its fit (model.json, written by
`ft4cal fit --results validation/thesis-none --select all --out validation/thesis-none/model.json`).

Prints Markdown tables: the range of each response over the factorial
runs, ours against the range Eq. 14-17 span over the same runs; every
coefficient of the published equations against ours with its standard error
(the fit's own from model.json where it gives one; otherwise the residual
standard deviation s of our fit over sqrt(N) for a +-1 column of the N
factorial runs, s/sqrt(N + centre runs) for the intercept) -- in a
fractional design each of our terms against the sum of the published
coefficients of its alias chain, up to two-factor words, and published
terms outside every chain listed as not estimated; the centre points and
their scatter; and the coefficients again as one row per term (the
README's table). Optional arguments: the folder (default: this one) and a
factor by which to multiply our shear stresses and the locus slope (4/3 converts the uniform
torque convention to the linear one).

    python3 validation/thesis-none/compare.py [FOLDER [SCALE]]
"""
import csv, json, math, os, statistics, sys

repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
here = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
scale = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
published = json.load(open(os.path.join(repo, "examples/data/published-model.json")))
ours = json.load(open(os.path.join(here, "model.json")))
design = json.load(open(os.path.join(here, "design.json")))
rows = list(csv.DictReader(open(os.path.join(here, "results.csv"))))
# Responses proportional to the shear stress τ (the slope is dτ/dσ), which
# the torque convention scales.
stress_keys = {"pre_shear_stress", "yield_slope", "yield_intercept"}
# The study's short factor names, in the order of our factors.
short = {"young_pa": "Young", "diameter_m": "dia", "friction": "mu", "restitution": "e"}
names = design["factors"]


def value(row, key):
    v = row.get(key, "")
    if v == "":
        return None
    x = float(v)
    return x * scale if key in stress_keys else x


def coded(run):
    return [run["coded"][n] for n in names]


def published_eval(resp, x):
    y = 0.0
    for term, c in resp["terms"].items():
        if term == "1":
            y += c
            continue
        p = 1.0
        for f in term.split("*"):
            p *= x[[short[n] for n in names].index(f)]
        y += c * p
    return y


runs = {r["run"]: r for r in design["runs"]}
factorial = [r for r in rows if not runs[int(r["run"])]["center"]]
# Centre points not yet run are listed as pending in results.csv.
centre = [r for r in rows if runs[int(r["run"])]["center"] and r.get("status") != "pending"]
print(f"Runs: {len(factorial)} factorial, {len(centre)} centre; shear stresses × {scale:g}\n")
print(f"| response | ours: min … max over the {len(factorial)} factorial runs | Eq. 14–17: min … max | ours: centre | Eq.: centre |")
print("|---|---|---|---|---|")
for resp in published["responses"]:
    key = resp["name"]
    mine = [value(r, key) for r in factorial]
    mine = [v for v in mine if v is not None]
    eq = [published_eval(resp, coded(runs[int(r["run"])])) for r in factorial]
    c = [value(r, key) for r in centre]
    c = [v for v in c if v is not None]
    cs = ", ".join(f"{v:.4g}" for v in c) if c else "–"
    print(f"| {key} | {min(mine):.4g} … {max(mine):.4g} | {min(eq):.4g} … {max(eq):.4g} | {cs} | {published_eval(resp, [0, 0, 0, 0]):.4g} |")

# The seed scatter at this bed size, from the centre points (own seeds),
# against the residual SD of our fit (which also holds lack of fit).
fits = {r["name"]: r.get("fit", {}) for r in ours["responses"]}
print("\n| response | SD of the centre points | n | residual SD of our fit |")
print("|---|---|---|---|")
for resp in published["responses"] + [{"name": "wall_friction_angle"}, {"name": "bulk_density"}]:
    key = resp["name"]
    c = [v for v in (value(r, key) for r in centre) if v is not None]
    sd = f"{statistics.stdev(c):.3g}" if len(c) >= 2 else "–"
    res = fits.get(key, {}).get("residual_sd")
    k = scale if key in stress_keys else 1.0
    print(f"| {key} | {sd} | {len(c)} | {k * res:.3g} |" if res is not None else f"| {key} | {sd} | {len(c)} | – |")

print("\n| response | term | Eq. 14–17 | ours | ± SE |")
print("|---|---|---|---|---|")


def key_of(term):
    """A term as a sorted tuple of our factor names ('1' -> ())."""
    return () if term == "1" else tuple(sorted(term.split("*")))


to_ours = {v: k for k, v in short.items()}
# Alias chains of the design, up to two-factor words: in a fraction an
# estimated term carries the sum of its chain's true coefficients.
chains = {key_of(t): [key_of(t)] + [key_of(a) for a in al if a.count("*") <= 1] for t, al in design.get("aliases", {}).items()}
for resp in published["responses"]:
    key = resp["name"]
    mine = next((r for r in ours["responses"] if r["name"] == key), None)
    if mine is None:
        continue
    pub = {() if t == "1" else tuple(sorted(to_ours[f] for f in t.split("*"))): c for t, c in resp["terms"].items()}
    fit = mine.get("fit", {})
    s = fit.get("residual_sd")
    k = scale if key in stress_keys else 1.0
    n_runs = len(fit.get("runs_used", []))
    n_fact = len([r for r in fit.get("runs_used", []) if not runs[r]["center"]])
    covered = set()
    for t, c in mine["terms"].items():
        kt = key_of(t)
        chain = chains.get(kt, [kt])
        covered.update(chain)
        p_sum = sum(pub.get(m, 0.0) for m in chain)
        label = " = ".join("*".join(short[f] for f in m) or "1" for m in chain)
        fitted_se = fit.get("standard_errors", {}).get("terms", {}).get(t)
        if fitted_se is not None:
            se = k * fitted_se
        else:
            se = k * s / math.sqrt(n_runs if kt == () else max(n_fact, 1)) if s is not None else None
        ses = f"{se:.2g}" if se is not None else "–"
        print(f"| {key} | {label} | {p_sum:+.4g} | {c * k:+.4g} | {ses} |")
    for m, c in pub.items():
        if m not in covered:
            label = "*".join(short[f] for f in m) or "1"
            print(f"| {key} | {label} | {c:+.4g} | not estimated | |")

# The same coefficients, one row per term and two columns per response
# (the README's table), with the fit's SE of a ±1 term under each.
print("\n| term | " + " | ".join(f"{r['name']}: Eq. | ours" for r in published["responses"]) + " |")
print("|---|" + "---|---|" * len(published["responses"]))
order = ["1"] + [n for n in names] + [f"{a}*{b}" for i, a in enumerate(names) for b in names[i + 1:]]
for t in order:
    kt = key_of(t)
    cells = []
    for resp in published["responses"]:
        pub = {() if p == "1" else tuple(sorted(to_ours[f] for f in p.split("*"))): c for p, c in resp["terms"].items()}
        mine = next((r for r in ours["responses"] if r["name"] == resp["name"]), {"terms": {}})
        k = scale if resp["name"] in stress_keys else 1.0
        c = next((v for m, v in mine["terms"].items() if key_of(m) == kt), None)
        cells += [f"{pub.get(kt, 0.0):+.3g}", f"{c * k:+.3g}" if c is not None else "–"]
    label = "*".join(short[f] for f in kt) or "1"
    print(f"| {label} | " + " | ".join(cells) + " |")
ses = []
for resp in published["responses"]:
    mine = next((r for r in ours["responses"] if r["name"] == resp["name"]), {})
    k = scale if resp["name"] in stress_keys else 1.0
    se = mine.get("fit", {}).get("standard_errors", {}).get("terms", {}).get(names[0])
    ses += ["", f"{se * k:.2g}" if se is not None else "–"]
print("| SE of a ±1 term | " + " | ".join(ses) + " |")
