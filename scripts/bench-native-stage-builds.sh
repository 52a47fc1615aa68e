#!/bin/bash
# Builds of the native engine against each other on whole shear stages
# (issue 14): each round reruns the native shear test (pre-shear and yield
# stages) from one prepared run directory with every given ft4cal binary in
# turn, so a drift of the machine's speed touches them all alike.
#
#   scripts/bench-native-stage-builds.sh THREADS ROUNDS RUN_DIR BIN...
#
# RUN_DIR is the output of a native run of SCENE (default
# examples/scenes/smoke.toml) whose fill and conditioning finished, e.g.
#
#   target/release/ft4cal run --scene examples/scenes/smoke.toml --runner native --tests shear --out DIR
#
# Its shear stages are removed and run again each time; the fill and the
# conditioning are reused. An older commit's binary comes from a worktree
# of it (see scripts/bench-native-builds.sh). Prints one line per run:
# round, binary, and each shear stage's atom-steps per second.
set -euo pipefail
threads=${1:?usage: scripts/bench-native-stage-builds.sh THREADS ROUNDS RUN_DIR BIN...}
rounds=${2:?}; dir=${3:?}; shift 3
[ $# -ge 1 ] || { echo "name at least one ft4cal binary" >&2; exit 1; }
[ -f "$dir/condition/stage.json" ] || { echo "$dir: no finished conditioning stage to start from" >&2; exit 1; }
root=$(cd "$(dirname "$0")/.." && pwd)
scene=${SCENE:-$root/examples/scenes/smoke.toml}
for round in $(seq 1 "$rounds"); do
  for bin in "$@"; do
    rm -rf "$dir"/shear_pre "$dir"/shear_yield_*
    "$bin" run --scene "$scene" --runner native --ranks "$threads" --jobs "$threads" --tests shear --quiet --out "$dir" >/dev/null 2>&1 || { echo "$bin failed in round $round (see $dir)" >&2; exit 1; }
    python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); print(sys.argv[2], sys.argv[3], " ".join("%s=%.3g" % (s["name"], s["atom_steps_per_s"]) for s in r["stages"] if s["name"].startswith("shear") and not s["reused"]))' "$dir/responses.json" "$round" "$bin"
  done
done
