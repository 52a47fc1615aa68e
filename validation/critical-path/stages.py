#!/usr/bin/env python3
"""The schedule of one ft4cal run: per stage its start, wall time, ranks and
steps (against its cost bound), then the run's wall time against its stage
core-seconds (issue 17's figure of merit: wall / (core-seconds / cores)).

    python3 validation/critical-path/stages.py RUN_DIR
"""
import json
import sys
from pathlib import Path

run = Path(sys.argv[1])
r = json.loads((run / "responses.json").read_text())
m = json.loads((run / "manifest.json").read_text())
bound = {s["name"]: s["max_steps"] for s in m["stages"]}
prio = {s["name"]: s["priority"] for s in m["stages"]}
p = r["provenance"]
cores = p.get("cores") or 1
print("| stage | ranks | priority [steps] | started [s] | wall [s] | ended [s] | core-s | steps / bound |")
print("|---|---|---|---|---|---|---|---|")
core_s = 0.0
for s in sorted(r["stages"], key=lambda s: (s.get("started_at_s") is None, s.get("started_at_s") or 0)):
    start = s.get("started_at_s")
    c = s["wall_time_s"] * s["ranks"]
    if not s.get("reused"):
        core_s += c
    st = f"{start:.0f}" if start is not None else ("reused" if s.get("reused") else "not recorded")
    end = f"{start + s['wall_time_s']:.0f}" if start is not None else ""
    print(f"| {s['name']} | {s['ranks']} | {prio[s['name']]:.0f} | {st} | {s['wall_time_s']:.0f} | {end} | {c:.0f} | {s['steps']} / {bound[s['name']]} |")
wall = p["wall_time_s"]
print()
print(f"wall time {wall:.0f} s on {cores} cores; stage core-seconds {core_s:.0f}; "
      f"wall / (core-s / cores) = {wall / (core_s / cores):.3f}; utilisation {p.get('utilisation', float('nan')):.3f}")
