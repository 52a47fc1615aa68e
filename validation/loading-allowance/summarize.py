#!/usr/bin/env python3
"""The quick study's loosest corner (design point 3: SJKR2 90 kJ/m³,
friction 0.10, smoke scene) under compression, before and after the loading
allowance: per run its status and compressibility; per compression step the
windows it ran, σ of its last window against the set point, and how far the
piston travelled from its first contact with the bed (% of the vessel
height H).

Usage: python3 validation/loading-allowance/summarize.py [DIR]
DIR (default: this folder) holds NAME/responses.json and
NAME/compress/series.txt per run, as `ft4cal run` leaves them.
"""
import glob, json, math, os, sys

here = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
ROWS_PER_WINDOW = 20  # rows `fix print` writes per window (Planner::rows_per_window)

print("| run | engine | status | compressibility [%] | step | windows | σ of the last window / set point | piston travel from first contact [% of H] |")
print("|---|---|---|---|---|---|---|---|")
for d in sorted(glob.glob(os.path.join(here, "*", "responses.json"))):
    run = os.path.dirname(d)
    r = json.load(open(d))
    g = r["details"]["geometry"]
    area, h = math.pi * g["tool_radius_m"] ** 2, g["vessel_height_m"]
    with open(os.path.join(run, "compress", "series.txt")) as f:
        header = f.readline().lstrip("#").split()
        rows = [dict(zip(header, map(float, l.split()))) for l in f if l.strip() and not l.startswith("#")]
    contact = next(x["z"] for x in rows if x["fz"] > 0)
    c = r["responses"].get("compressibility")
    first = True
    for target in dict.fromkeys(x["target_pa"] for x in rows):
        step = [x for x in rows if x["target_pa"] == target]
        last = step[-ROWS_PER_WINDOW:]
        sigma = sum(x["fz"] for x in last) / len(last) / area
        cells = [os.path.basename(run), r["provenance"]["engine"], r["status"], "—" if c is None else f"{c:.2f}"] if first else ["", "", "", ""]
        cells += [f"{target:.0f} Pa", str(len(step) // ROWS_PER_WINDOW), f"{sigma / target:.2f}", f"{100 * (contact - step[-1]['z']) / h:.1f}"]
        print("| " + " | ".join(cells) + " |")
        first = False
