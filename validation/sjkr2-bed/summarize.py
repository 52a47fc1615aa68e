#!/usr/bin/env python3
"""The SJKR2 bed measurement (make.py) as a Markdown table: bulk density of
the tested bed, its solid fraction, the compressibility at each step, and
the share of the 15 kPa compressibility reached by 1 kPa."""
import json, os, sys
d = sys.argv[1] if len(sys.argv) > 1 else "/tmp/sjkr2-bed"
names = ["sjkr2-c0-fill", "sjkr2-c0-nofill", "sjkr2-c30-fill", "sjkr2-c30-nofill"]
print("| run | cohesion | conditioning | cohesion while filling | particles | bulk density [kg/m³] | solid fraction | CPS at 1 / 4 / 15 kPa [%] | share by 1 kPa | wall time [min] |")
print("|---|---|---|---|---|---|---|---|---|---|")
for n in names:
    p = os.path.join(d, n, "responses.json")
    if not os.path.exists(p):
        print(f"| {n} | not run | | | | | | | | |")
        continue
    r = json.load(open(p))
    if r["status"] != "ok":
        print(f"| {n} | {r['status']}: {r.get('message', '')} | | | | | | | | |")
        continue
    model, cond = n.split("-")[0], n.split("-")[1]
    fill = "no" if n.endswith("nofill") else "yes"
    rho = r["responses"]["bulk_density"]
    curve = [p["percent"] for p in r["details"]["compress"]["curve"]["points"]]
    wall = sum(s["wall_time_s"] for s in r["stages"]) / 60
    print(f"| {n} | {model} | {'1 cycle' if cond == 'c30' else 'none'} | {fill} | {r['provenance']['particle_count']} | {rho:.1f} | {rho / 1540:.3f} | "
          + " / ".join(f"{c:.2f}" for c in curve) + f" | {curve[0] / curve[-1]:.2f} | {wall:.1f} |")
