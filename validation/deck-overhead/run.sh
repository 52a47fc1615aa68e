#!/bin/bash
# The tool decks' controller overhead in LIGGGHTS: one compress-only scene
# (d = 100 µm, no conditioning, steps 1 and 4 kPa) at N particles, run by two
# ft4cal builds alternately, ROUNDS rounds each, on 1 rank; prints one TSV
# row per run: build, particles, round, fill s, compress s, compress steps,
# compress µs per step (the stage ends on its creep rule, so its steps vary).
#
#   validation/deck-overhead/run.sh OLD_FT4CAL NEW_FT4CAL "300 1440" 2 > runs.tsv
set -euo pipefail
old=$1 new=$2 sizes=${3:-300} rounds=${4:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf 'build\tparticles\tround\tfill_s\tcompress_s\tcompress_steps\tcompress_us_per_step\n'
for n in $sizes; do
  cat >"$work/scene.toml" <<SCENE
tests = ["compress"]
[material]
diameter_m = 100e-6
[conditioning]
cycles = 0
[numerics]
particles = $n
[compress]
steps_pa = [1000.0, 4000.0]
SCENE
  for round in $(seq 1 "$rounds"); do
    for build in old new; do
      bin=$old; [ $build = new ] && bin=$new
      rm -rf "$work/out"
      "$bin" run --scene "$work/scene.toml" --runner liggghts --out "$work/out" --ranks 1 --quiet >/dev/null 2>&1
      python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
t = {s["name"]: s["wall_time_s"] for s in r["stages"]}
n = {s["name"]: s["steps"] for s in r["stages"]}
print("\t".join([sys.argv[2], sys.argv[3], sys.argv[4], "%.2f" % t["fill"], "%.2f" % t["compress"], str(n["compress"]), "%.1f" % (1e6 * t["compress"] / n["compress"])]))' "$work/out/responses.json" $build $n $round
    done
  done
done
