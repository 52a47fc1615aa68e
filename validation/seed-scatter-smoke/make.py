#!/usr/bin/env python3
"""Write the six scenes of this measurement into DIR (argument, default
/tmp/seed-scatter): the shipped smoke scene made cohesionless (model none),
seeds 1-3, with conditioning as shipped (c30: one cycle, 0.06 m/s tip on a
30 deg helix) and without (c0: cycles = 0, the fill split at once), and the
stage time-out raised to 5400 s. Then run each with
    ft4cal run --runner liggghts --scene DIR/NAME.toml --out DIR/NAME
(two at a time on two cores) and tabulate with summarize.py DIR."""
import os, re, sys

repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/seed-scatter"
os.makedirs(out, exist_ok=True)
base = open(os.path.join(repo, "examples/scenes/smoke.toml")).read()
base = base.replace("stage_timeout_s = 900.0", "stage_timeout_s = 5400.0")
assert 'model = "sjkr2"' in base and "seed = 4242" in base and "cycles = 1 " in base
base = base.replace('model = "sjkr2"', 'model = "none"')
base = re.sub(r"\ncohesion_energy_density\s*=.*", "\n", base)
for cond in ["c30", "c0"]:
    for seed in [1, 2, 3]:
        s = base.replace("seed = 4242", f"seed = {seed}")
        if cond == "c0":
            s = s.replace("cycles = 1 ", "cycles = 0 ")
        name = f"none-{cond}-s{seed}"
        open(os.path.join(out, name + ".toml"), "w").write(s)
        print(name)
