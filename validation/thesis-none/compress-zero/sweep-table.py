#!/usr/bin/env python3
"""The thesis-none compression sweep read with each zero of piston travel
(sweep.sh): per zero, the compressibility's level, range and noise, and its
main effects beside Eq. 17.

Usage: python3 validation/thesis-none/compress-zero/sweep-table.py OUT
OUT holds one sweep folder per zero (contact-0.1, contact-0.3,
contact-0.5, rim), each with results.csv and model.json (`ft4cal fit
--select all`). Prints Markdown tables:
- level and noise: the centre points' mean and SD (5 seeds), the range over
  the 16 factorial runs, the fit's residual SD;
- main effects: each half-effect (the coded coefficient) ± its standard
  error as the fit reports it (from the pure error of the centre points
  when there are some), beside Eq. 17's.
"""
import csv, json, os, statistics, sys

out = sys.argv[1]
ZEROS = ["contact-0.1", "contact-0.3", "contact-0.5", "rim"]
FACTORS = [("young_pa", "E", -0.35), ("diameter_m", "d", -0.08), ("friction", "μ", -0.07), ("restitution", "e", -0.06)]
EQ17_CENTRE, EQ17_RANGE = 3.57, "2.99 … 4.11"
KEY = "compressibility"


def load(zero):
    d = os.path.join(out, zero)
    # Every run that measured the compressibility (a run may fail on another test).
    rows = [r for r in csv.DictReader(open(os.path.join(d, "results.csv"))) if r[KEY]]
    model = next(m for m in json.load(open(os.path.join(d, "model.json")))["responses"] if m["name"] == KEY)
    return rows, model


def is_centre(r):
    # A centre point sits between every factor's two levels.
    return all(lo < float(r[f]) < hi for (f, _, _), (lo, hi) in zip(FACTORS, levels))


zeros = [z for z in ZEROS if os.path.isdir(os.path.join(out, z))]
if not zeros:
    sys.exit(f"{out}: none of {', '.join(ZEROS)} is there (sweep.sh OUT makes them)")
loaded = {z: load(z) for z in zeros}
first_rows = loaded[zeros[0]][0]
levels = [(min(float(r[f]) for r in first_rows), max(float(r[f]) for r in first_rows)) for f, _, _ in FACTORS]

print("| zero of travel | runs | centre mean ± SD (n) [%] | factorial min … max [%] | residual SD of the fit |")
print("|---|---|---|---|---|")
for z in zeros:
    rows, model = loaded[z]
    centre = [float(r[KEY]) for r in rows if is_centre(r)]
    fact = [float(r[KEY]) for r in rows if not is_centre(r)]
    if len(centre) < 2 or not fact:
        sys.exit(f"{z}: {len(centre)} centre and {len(fact)} factorial runs measured the compressibility; the table needs two and one at least")
    resid = model["fit"]["residual_sd"]
    print(f"| {z} | {len(rows)} ({len(fact)} factorial) | {statistics.mean(centre):.3f} ± {statistics.stdev(centre):.3f} ({len(centre)}) | {min(fact):.3f} … {max(fact):.3f} | {resid:.3f} |")
print(f"| Eq. 17 | | {EQ17_CENTRE} | {EQ17_RANGE} | |")
print()
print("| zero of travel | " + " | ".join(f"{n} (Eq. 17 {c:+.2f})" for _, n, c in FACTORS) + " |")
print("|---|" + "---|" * len(FACTORS))
noises = set()
for z in zeros:
    model = loaded[z][1]
    se = model["fit"]["standard_errors"]
    noises.add(f"{se['noise']['source']}, {se['noise']['df']} df")
    print(f"| {z} | " + " | ".join(f"{model['terms'][f]:+.3f} ± {se['terms'][f]:.3f}" for f, _, _ in FACTORS) + " |")
print(f"\nStandard errors from the fit's noise: {'; '.join(sorted(noises))}.")
