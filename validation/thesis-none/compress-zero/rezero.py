#!/usr/bin/env python3
"""A compression sweep's results read with other zeros of piston travel,
from each run's own series (analyse.py's `curves`), without running a stage
again.

Usage: python3 validation/thesis-none/compress-zero/rezero.py SWEEP OUT
SWEEP is a finished sweep folder made with `compress.contact_fraction =
0.1` (the default): design.json, results.csv and
runs/run-NNN/ with responses.json and compress/series.txt. Writes
OUT/contact-0.3, OUT/contact-0.5 and OUT/rim, each a copy of SWEEP's
design.json and results.csv with the compressibility of that zero, ready
for `ft4cal fit --results OUT/ZERO --select all`. Every run's recomputed
value at 0.1 must equal its results.csv entry (to 1e-9, relative).

The tool itself gives the same numbers: a sweep of a scene with `[compress]
contact_fraction = 0.3`, `--rerun-changed`, read run 1 of the thesis-none
sweep at 4.4700805728732425 %, this script's value to 1e-12. That sweep ran
the run's stages again (they had been run by a binary at another path, and
a native stage is reused only by the same binary at the same path; its
series came out bit for bit the same), so the tool was not used for the
other 62 readings.
"""
import csv, os, shutil, sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from analyse import curves  # noqa: E402

sweep, out = sys.argv[1], sys.argv[2]
ZEROS = {"contact-0.3": "f=0.3", "contact-0.5": "f=0.5", "rim": "rim"}
KEY = "compressibility"

with open(os.path.join(sweep, "results.csv")) as f:
    reader = csv.DictReader(f)
    fields, rows = reader.fieldnames, list(reader)
tops = {}
for row in rows:
    if not row[KEY]:
        continue
    run_dir = os.path.join(sweep, "runs", f"run-{int(row['run']):03d}")
    _, c = curves(run_dir, fractions=[0.1, 0.3, 0.5], own_fraction=0.1)
    own = float(row[KEY])
    if abs(c["f=0.1"][-1] - own) > 1e-9 * abs(own):
        sys.exit(f"{run_dir}: the zero at 0.1 gives {c['f=0.1'][-1]} %, results.csv {own} %")
    tops[row["run"]] = c
for name, zero in ZEROS.items():
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    shutil.copy(os.path.join(sweep, "design.json"), d)
    with open(os.path.join(d, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for row in rows:
            if row["run"] in tops:
                row = dict(row, **{KEY: repr(tops[row["run"]][zero][-1])})
            w.writerow(row)
    print(f"{d}: {len(tops)} runs")
