#!/usr/bin/env python3
"""Check ft4cal fit's noise statistics against statsmodels.

Synthetic data with known noise: the published response equations
(examples/data/published-model.json) plus Gaussian noise, on a replicated
2^4 design (2 replicates + 3 centre points) written by `ft4cal design`.
`ft4cal fit --select all` fits it; statsmodels fits the same terms
independently. Compared, per response:

- coefficients and their standard errors (pure-error scale);
- pure error (SS, df): the residual of statsmodels' cell-means model;
- lack of fit (SS, df, F, p): statsmodels' anova_lm of the model against
  the cell-means model;
- PRESS and the leave-one-out relative prediction error (OLSInfluence).

Two cases: the complete design, and the same with two runs failed
(non-orthogonal columns, so the covariance is not diagonal).

Usage: python3 validation/fit-statistics/check.py [FT4CAL]   (default:
target/release/ft4cal); prints a table and exits 1 if any relative
difference exceeds 1e-9.
"""
import csv, json, subprocess, sys, tempfile
from pathlib import Path

import numpy as np
import pandas as pd
import statsmodels
import statsmodels.formula.api as smf
from statsmodels.stats.anova import anova_lm
from statsmodels.stats.outliers_influence import OLSInfluence

REPO = Path(__file__).resolve().parents[2]
FT4CAL = sys.argv[1] if len(sys.argv) > 1 else str(REPO / "target/release/ft4cal")
MODEL = json.loads((REPO / "examples/data/published-model.json").read_text())
NAMES = [f["name"] for f in MODEL["factors"]]
# Noise SDs, roughly the seed scatter of a smoke-size bed (response units).
NOISE = {"pre_shear_stress": 0.05, "yield_slope": 0.015, "yield_intercept": 0.02, "compressibility": 0.15}
TOL = 1e-9


def truth(resp, coded):
    y = 0.0
    for term, c in resp["terms"].items():
        if term == "1":
            y += c
        else:
            y += c * np.prod([coded[n] for n in term.split("*")])
    return y


def make_sweep(d, failed):
    args = [FT4CAL, "design", "--format", "json", "--replicates", "2", "--center", "3", "--seed", "11"]
    for f in MODEL["factors"]:
        args += ["--factor", f"{f['name']}={f['low']}:{f['high']}"]
    doc = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)
    (d / "design.json").write_text(json.dumps(doc))
    rng = np.random.default_rng(20261218)
    keys = [r["name"] for r in MODEL["responses"]]
    with open(d / "results.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["run"] + NAMES + keys + ["status", "replicate", "seed"])
        for run in doc["runs"]:
            ys = [truth(r, run["coded"]) + rng.normal(0.0, NOISE[r["name"]]) for r in MODEL["responses"]]
            status = "failed" if run["run"] in failed else "ok"
            cells = ["" if status == "failed" else repr(float(y)) for y in ys]
            w.writerow([run["run"]] + [repr(run["physical"][n]) for n in NAMES] + cells + [status, run["replicate"], run["seed"]])
    return doc


def frame(d, doc):
    rows = list(csv.DictReader(open(d / "results.csv")))
    coded = {r["run"]: r["coded"] for r in doc["runs"]}
    recs = []
    for r in rows:
        c = coded[int(r["run"])]
        rec = {n: float(c[n]) for n in NAMES}
        rec["point"] = ",".join(str(c[n]) for n in NAMES)
        for k in NOISE:
            rec[k] = float(r[k]) if r[k] else np.nan
        recs.append(rec)
    return pd.DataFrame(recs)


def rel(a, b):
    return abs(a - b) / max(abs(a), abs(b), 1e-300)


def compare(case, failed):
    worst = 0.0
    with tempfile.TemporaryDirectory() as t:
        d = Path(t)
        doc = make_sweep(d, failed)
        r = subprocess.run([FT4CAL, "fit", "--results", str(d), "--select", "all", "--out", str(d / "model.json")], capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"ft4cal fit failed: {r.stderr}")
        ours = {r["name"]: r for r in json.loads((d / "model.json").read_text())["responses"]}
        df = frame(d, doc)
    for key in NOISE:
        o = ours[key]
        terms = [t for t in o["terms"] if t != "1"]
        data = df.dropna(subset=[key])
        formula = f"{key} ~ " + " + ".join(t.replace("*", ":") for t in terms)
        fit = smf.ols(formula, data).fit()
        cells = smf.ols(f"{key} ~ C(point)", data).fit()
        pe_ss, pe_df = cells.ssr, int(cells.df_resid)
        lof = anova_lm(fit, cells)
        infl = OLSInfluence(fit)
        cov = fit.cov_params(scale=pe_ss / pe_df)
        sm_names = {"Intercept": "1", **{t.replace("*", ":"): t for t in terms}}
        q = o["quality"]
        pairs = [
            ("pure_error.ss", q["pure_error"]["ss"], pe_ss),
            ("pure_error.df", q["pure_error"]["df"], pe_df),
            ("lack_of_fit.ss", q["lack_of_fit"]["ss"], lof["ss_diff"].iloc[1]),
            ("lack_of_fit.df", q["lack_of_fit"]["df"], lof["df_diff"].iloc[1]),
            ("lack_of_fit.f", q["lack_of_fit"]["f"], lof["F"].iloc[1]),
            ("lack_of_fit.p", q["lack_of_fit"]["p"], lof["Pr(>F)"].iloc[1]),
            ("press", q["press"], infl.ess_press),
            ("prediction_error_loo", q["prediction_error_loo"], float(np.mean(np.abs(infl.resid_press / data[key])))),
            ("residual_sd", o["fit"]["residual_sd"], float(np.sqrt(fit.mse_resid))),
        ]
        for sm, t in sm_names.items():
            pairs.append((f"coef {t}", o["terms"][t], fit.params[sm]))
            pairs.append((f"se {t}", o["fit"]["standard_errors"]["terms"][t], float(np.sqrt(cov.loc[sm, sm]))))
        ci = [sm_names[s] for s in cov.index]
        cov_ours = o["quality"]["covariance"]
        idx = [cov_ours["terms"].index(t) for t in ci]
        m = np.array(cov_ours["matrix"])[np.ix_(idx, idx)]
        scale = np.max(np.abs(cov.values))
        cov_err = float(np.max(np.abs(m - cov.values)) / scale)
        err = max(max(rel(a, b) for _, a, b in pairs), cov_err)
        worst = max(worst, err)
        print(f"| {case} | {key} | {len(data)} | {len(terms) + 1} | {pe_df} | {q['lack_of_fit']['p']:.4g} | {q['press']:.6g} | {err:.1e} |")
    return worst


print(f"statsmodels {statsmodels.__version__}, numpy {np.__version__}, pandas {pd.__version__}; ft4cal: {FT4CAL}\n")
print("| case | response | runs | coefficients | pure-error df | lack-of-fit p | PRESS | largest relative difference |")
print("|---|---|---|---|---|---|---|---|")
worst = max(compare("complete", set()), compare("runs 5 and 22 failed", {5, 22}))
print(f"\nlargest relative difference over every figure: {worst:.2e} (tolerance {TOL:g})")
sys.exit(0 if worst <= TOL else 1)
