#!/usr/bin/env python3
"""Tables for README.md: the friction curve (curve/fidelity.csv) and the
replicated μ pairs (conditioned/, unconditioned/: design.json, results.csv,
model.json of `ft4cal sweep` + `ft4cal fit --select all`).

Usage: python3 validation/thesis-none/friction-1200/summarize.py [DIR]
"""
import csv, json, os, statistics, sys

here = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
KEYS = ["pre_shear_stress", "yield_slope", "bulk_density"]
PUBLISHED = {"pre_shear_stress": 0.219, "yield_slope": 0.079}

print("## Friction curve (one seed each)\n")
print("| μ | pre_shear_stress [kPa] | τ_pre/σ_pre | yield_slope | bulk_density [kg/m³] | particles |")
print("|---|---|---|---|---|---|")
rows = list(csv.DictReader(open(os.path.join(here, "curve", "fidelity.csv"))))
for r in sorted(rows, key=lambda r: float(r["value"] or 0.125)):
    mu = r["value"] or "0.125 (reference)"
    tau = float(r["pre_shear_stress"])
    print(f"| {mu} | {tau:.3f} | {tau / 3.0:.3f} | {float(r['yield_slope']):.3f} | {float(r['bulk_density']):.1f} | {r['particles']} |")

for case in ["conditioned", "unconditioned"]:
    d = os.path.join(here, case)
    if not os.path.exists(os.path.join(d, "results.csv")):
        continue
    res = [r for r in csv.DictReader(open(os.path.join(d, "results.csv"))) if r["status"] == "ok"]
    model = {r["name"]: r for r in json.load(open(os.path.join(d, "model.json")))["responses"]}
    print(f"\n## {case}: {len(res)} runs\n")
    print("| response | μ = 0.10: mean ± SD | μ = 0.15: mean ± SD | friction coefficient ± SE (pure error) | SE paired by seed (df) | r of same-seed pairs | Eq. 14/15 | pure-error SD (df) |")
    print("|---|---|---|---|---|---|---|---|")
    for k in KEYS:
        lo_by = {r["seed"]: float(r[k]) for r in res if float(r["friction"]) < 0.125}
        hi_by = {r["seed"]: float(r[k]) for r in res if float(r["friction"]) > 0.125}
        seeds = sorted(set(lo_by) & set(hi_by))
        lo, hi = [lo_by[x] for x in seeds], [hi_by[x] for x in seeds]
        # Runs of one replicate share a seed: the paired SE treats the seed
        # as a block (coefficient = mean difference / 2).
        d = [b - a for a, b in zip(lo, hi)]
        paired = statistics.stdev(d) / 2 / len(d) ** 0.5
        r = statistics.correlation(lo, hi)
        m = model[k]
        se = m["fit"]["standard_errors"]
        pe = m["quality"]["pure_error"]
        pub = PUBLISHED.get(k)
        print(f"| {k} | {statistics.mean(lo):.4g} ± {statistics.stdev(lo):.2g} | {statistics.mean(hi):.4g} ± {statistics.stdev(hi):.2g} | "
              f"{m['terms']['friction']:+.4g} ± {se['terms']['friction']:.2g} | {paired:.2g} ({len(d) - 1}) | {r:+.2f} | {'+%g' % pub if pub else '-'} | {pe['sd']:.3g} ({pe['df']}) |")
