#!/usr/bin/env python3
"""Write the scenes of the SJKR2 bed measurement into DIR (argument, default
/tmp/sjkr2-bed): the shipped smoke scene (SJKR2, 60 kJ/m3, seed 4242), the
compressibility test only, under four conditions:
    c30-fill   conditioning as shipped, cohesion on while filling (default)
    c30-nofill conditioning as shipped, cohesion off while filling and settling
    c0-fill    no conditioning (cycles = 0), cohesion on while filling
    c0-nofill  no conditioning, cohesion off while filling and settling
(the cohesionless reference is validation/seed-scatter-smoke/). Run each with
    ft4cal run --runner liggghts --scene DIR/NAME.toml --out DIR/NAME
(two at a time on two cores) and tabulate with summarize.py DIR."""
import os, sys

repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/sjkr2-bed"
os.makedirs(out, exist_ok=True)
base = open(os.path.join(repo, "examples/scenes/smoke.toml")).read()
for needle in ['model = "sjkr2"', "cycles = 1 ", 'tests = ["shear", "compress", "wallfric"]', "stage_timeout_s = 900.0"]:
    assert needle in base, needle
base = base.replace('tests = ["shear", "compress", "wallfric"]', 'tests = ["compress"]')
base = base.replace("stage_timeout_s = 900.0", "stage_timeout_s = 5400.0")
for cond in ["c30", "c0"]:
    for fill in ["fill", "nofill"]:
        s = base
        if cond == "c0":
            s = s.replace("cycles = 1 ", "cycles = 0 ")
        if fill == "nofill":
            s = s.replace('model = "sjkr2"', 'model = "sjkr2"\nduring_fill = false')
        name = f"sjkr2-{cond}-{fill}"
        open(os.path.join(out, name + ".toml"), "w").write(s)
        print(name)
