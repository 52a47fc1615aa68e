#!/usr/bin/env python3
"""Swap test: the LIGGGHTS deck of one stage (STAGE: wallfric, the default,
compress, condition, ...) of a native run folder SRC, run on the native
engine's bed that the stage starts from (the restart its deck reads, e.g.
condition/condition.restart; read through read_data: positions, radii,
densities, velocities, spins; no contact history), in OUT/STAGE/ with
OUT/bed.data and OUT/meshes/. A later stage then runs on LIGGGHTS's result
with SRC's deck as it is (e.g. cp SRC/compress/in.deck OUT/compress/ after
STAGE condition).

    python3 validation/native-agreement/swap.py SRC OUT [STAGE] && (cd OUT/STAGE && liggghts -in in.deck > screen.txt)
"""
import json, sys, os, re, shutil
src, out = sys.argv[1], sys.argv[2]   # src: a native run folder; out: the experiment folder
stage = sys.argv[3] if len(sys.argv) > 3 else "wallfric"
deck = open(os.path.join(src, stage, "in.deck")).read()
restart = re.search(r"^read_restart \.\./(\S+)$", deck, re.M).group(1)
s = json.load(open(os.path.join(src, restart)))
fill = open(os.path.join(src, "fill/in.deck")).read()
b = [float(x) for x in re.search(r"region domain block (\S+) (\S+) (\S+) (\S+) (\S+) (\S+)", fill).groups()]
os.makedirs(os.path.join(out, stage), exist_ok=True)
with open(os.path.join(out, "bed.data"), "w") as f:
    f.write("native bed\n\n%d atoms\n3 atom types\n\n" % len(s["particles"]))
    f.write("%r %r xlo xhi\n%r %r ylo yhi\n%r %r zlo zhi\n\nAtoms\n\n" % tuple(b))
    for k, p in enumerate(s["particles"]):
        x = p["x"]
        f.write("%d 1 %r %r %r %r %r\n" % (k + 1, 2 * p["radius"], p["density"], x["x"], x["y"], x["z"]))
    f.write("\nVelocities\n\n")
    for k, p in enumerate(s["particles"]):
        v, w = p["v"], p["omega"]
        f.write("%d %r %r %r %r %r %r\n" % (k + 1, v["x"], v["y"], v["z"], w["x"], w["y"], w["z"]))
deck = deck.replace("read_restart ../" + restart, "read_data ../bed.data")
open(os.path.join(out, stage, "in.deck"), "w").write(deck)
shutil.copytree(os.path.join(src, "meshes"), os.path.join(out, "meshes"), dirs_exist_ok=True)
