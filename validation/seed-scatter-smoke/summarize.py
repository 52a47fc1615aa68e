#!/usr/bin/env python3
"""Seed scatter of every response with (c30) and without (c0) conditioning,
cohesionless smoke scene, 3 seeds; Markdown to stdout."""
import json, os, statistics as st, sys
d = sys.argv[1] if len(sys.argv) > 1 else '.'
keys = ["pre_shear_stress", "yield_slope", "yield_intercept", "compressibility", "wall_friction_angle", "bulk_density"]
units = {"pre_shear_stress": "kPa", "yield_slope": "-", "yield_intercept": "kPa", "compressibility": "%", "wall_friction_angle": "°", "bulk_density": "kg/m³"}
rows = {}
for cond in ["c0", "c30"]:
    for s in [1, 2, 3]:
        p = os.path.join(d, f"none-{cond}-s{s}", "responses.json")
        if os.path.exists(p):
            rows[(cond, s)] = json.load(open(p))
print("| conditioning | seed | " + " | ".join(f"{k} [{units[k]}]" for k in keys) + " | particles | plateau yields | min compressibility step [%] | wall time [min] |")
print("|---" * (len(keys) + 6) + "|")
for (cond, s), r in sorted(rows.items()):
    resp = r["responses"]
    det = r["details"]
    plate = sum(1 for y in det["shear"]["yield_stages"] if y.get("detection", {}).get("kind") == "plateau") if det.get("shear") else "-"
    curve = [p["percent"] for p in det["compress"]["curve"]["points"]] if det.get("compress") else []
    wall = sum(st_["wall_time_s"] for st_ in r["stages"]) / 60
    print(f"| {cond} | {s} | " + " | ".join(f"{resp[k]:.4g}" if k in resp else "–" for k in keys)
          + f" | {r['provenance']['particle_count']} | {plate}/{len(det['shear']['yield_stages']) if det.get('shear') else 0} | {min(curve):.3f} | {wall:.1f} |")
print()
print("| response | c0 mean | c0 SD | c0 CV | c30 mean | c30 SD | c30 CV |")
print("|---|---|---|---|---|---|---|")
for k in keys:
    line = f"| {k} [{units[k]}] |"
    for cond in ["c0", "c30"]:
        v = [r["responses"][k] for (c, _), r in rows.items() if c == cond and k in r["responses"]]
        if len(v) >= 2:
            m, sd = st.mean(v), st.stdev(v)
            line += f" {m:.4g} | {sd:.2g} | {abs(sd/m)*100:.1f} % |"
        else:
            line += " – | – | – |"
    print(line)
