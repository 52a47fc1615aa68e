#!/usr/bin/env python3
"""Table for README.md: the friction curve of the thesis-none centre point at
1 200 particles without rolling resistance (../friction-1200/curve/) and with
EPSD2 rolling resistance μ_r = 0.1 and 0.3 (curve-mur0.1/, curve-mur0.3/:
fidelity.json of `ft4cal fidelity`), beside Eq. 14/15 at the centre.

Usage: python3 validation/thesis-none/rolling-1200/summarize.py
"""
import json, os

here = os.path.dirname(os.path.abspath(__file__))
curves = [("0 (none)", os.path.join(here, "..", "friction-1200", "curve")),
          ("0.1", os.path.join(here, "curve-mur0.1")),
          ("0.3", os.path.join(here, "curve-mur0.3"))]

def rows(d):
    out = {}
    for r in json.load(open(os.path.join(d, "fidelity.json"))):
        mu = 0.125 if r["value"] is None else r["value"]
        out[mu] = r
    return out

data = [(name, rows(d)) for name, d in curves]
mus = sorted(data[0][1])
print("| μ | " + " | ".join(f"μ_r = {n}: τ_pre [kPa] / slope / ρ_b [kg/m³]" for n, _ in data) + " |")
print("|---|" + "---|" * len(data))
for mu in mus:
    cells = []
    for _, rs in data:
        r = rs.get(mu)
        if r is None or r["status"] != "ok":
            cells.append("–")
            continue
        v = r["responses"]
        cells.append(f"{v['pre_shear_stress']:.3f} / {v['yield_slope']:.3f} / {v['bulk_density']:.1f}")
    print(f"| {mu} | " + " | ".join(cells) + " |")

# Secant sensitivities against Eq. 14/15: Eq. 14's friction coefficient is
# +0.219 kPa per coded unit over μ 0.10–0.15 (0.025 per unit), i.e. a slope
# dτ_pre/dμ = 0.219/0.025 = 8.76 kPa; Eq. 15's 0.079 → 3.16.
print("\n| μ_r | dτ_pre/dμ, 0.05→0.125 [kPa] | dτ_pre/dμ, 0.125→0.3 [kPa] | d slope/dμ, 0.05→0.125 | τ_pre(0.6)/τ_pre(0.05) |")
print("|---|---|---|---|---|")
for name, rs in data:
    t = {mu: rs[mu]["responses"]["pre_shear_stress"] for mu in rs if rs[mu]["status"] == "ok"}
    s = {mu: rs[mu]["responses"]["yield_slope"] for mu in rs if rs[mu]["status"] == "ok"}
    lo = (t[0.125] - t[0.05]) / 0.075
    hi = (t[0.3] - t[0.125]) / 0.175
    sl = (s[0.125] - s[0.05]) / 0.075
    print(f"| {name} | {lo:.2f} | {hi:.2f} | {sl:.2f} | {t[0.6] / t[0.05]:.2f} |")
print("| Eq. 14/15 (μ 0.10–0.15) | 8.76 | – | 3.16 | – |")
