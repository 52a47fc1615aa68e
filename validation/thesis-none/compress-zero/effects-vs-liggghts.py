#!/usr/bin/env python3
"""The compressibility coefficients of the thesis-none sweep, LIGGGHTS against native.

Reads the committed fits of the same 2^4 + 1 design (five centre seeds each):
the LIGGGHTS sweep's (`validation/thesis-none/model.json`) and the native sweep's
read at the default zero, 0.1 of the first step (`zeros/contact-0.1/model.json`).
Prints every term (a coefficient in coded units: half the effect of a factor
going from its low to its high level) with its standard error (from each fit's covariance, whose
noise is the five centre points' pure error, 4 df) and their difference in
combined standard errors, z = (native − LIGGGHTS) / sqrt(se_L² + se_N²).

    python3 validation/thesis-none/compress-zero/effects-vs-liggghts.py
"""
import json
import math
import os

here = os.path.dirname(os.path.abspath(__file__))


def terms(path, response="compressibility"):
    fit = json.load(open(path))["responses"]
    fits = fit.values() if isinstance(fit, dict) else fit
    r = next(f for f in fits if f["name"] == response)
    cov = r["quality"]["covariance"]
    return {t: (r["terms"][t], math.sqrt(cov["matrix"][k][k])) for k, t in enumerate(cov["terms"])}


liggghts = terms(os.path.join(here, "..", "model.json"))
native = terms(os.path.join(here, "zeros", "contact-0.1", "model.json"))
print("| term | LIGGGHTS | native (zero 0.1) | z |")
print("|---|---|---|---|")
for t, (a, sa) in liggghts.items():
    b, sb = native[t]
    print(f"| {t} | {a:+.3f} ± {sa:.3f} | {b:+.3f} ± {sb:.3f} | {(b - a) / math.hypot(sa, sb):+.2f} |")
