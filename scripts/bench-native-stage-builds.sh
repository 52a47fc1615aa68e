#!/bin/bash
# Builds of the native engine against each other on whole shear stages
# (issue 14): each round reruns the native shear test (pre-shear and yield
# stages) with every given ft4cal binary in turn, each from its own copy of
# one prepared run directory, so a drift of the machine's speed touches them
# all alike.
#
#   scripts/bench-native-stage-builds.sh THREADS ROUNDS RUN_DIR BIN...
#
# RUN_DIR is the output of a native run of SCENE (default
# examples/scenes/smoke.toml) whose fill and conditioning finished, e.g.
#
#   target/release/ft4cal run --scene examples/scenes/smoke.toml --runner native --tests shear --out DIR
#
# Each binary works in its own copy of it, RUN_DIR.bin1, RUN_DIR.bin2, …
# (made once): a native stage is reused only by the binary that ran it
# (its key holds the program's path and content), so a binary that did
# not make RUN_DIR fills and conditions its copy in the first round and
# reuses them after. The copies are kept for later calls (delete them
# when RUN_DIR is made anew). The shear stages are removed and run again
# each time. An older commit's binary comes from a worktree
# of it (see scripts/bench-native-builds.sh). Prints one line per run:
# round, binary, and each shear stage's atom-steps per second.
set -euo pipefail
threads=${1:?usage: scripts/bench-native-stage-builds.sh THREADS ROUNDS RUN_DIR BIN...}
rounds=${2:?}; dir=${3:?}; shift 3
dir=${dir%/}
[ $# -ge 1 ] || { echo "name at least one ft4cal binary" >&2; exit 1; }
[ -f "$dir/condition/stage.json" ] || { echo "$dir: no finished conditioning stage to start from" >&2; exit 1; }
root=$(cd "$(dirname "$0")/.." && pwd)
scene=${SCENE:-$root/examples/scenes/smoke.toml}
k=0
for bin in "$@"; do
  k=$((k + 1))
  [ -d "$dir.bin$k" ] || { rm -rf "$dir.bin$k.tmp" && cp -r "$dir" "$dir.bin$k.tmp" && mv "$dir.bin$k.tmp" "$dir.bin$k"; }
done
for round in $(seq 1 "$rounds"); do
  k=0
  for bin in "$@"; do
    k=$((k + 1))
    work=$dir.bin$k
    rm -rf "$work"/shear_pre "$work"/shear_yield_*
    "$bin" run --scene "$scene" --runner native --ranks "$threads" --jobs "$threads" --tests shear --quiet --out "$work" >/dev/null 2>&1 || { echo "$bin failed in round $round (see $work)" >&2; exit 1; }
    python3 -c 'import json, sys; r = json.load(open(sys.argv[1])); print(sys.argv[2], sys.argv[3], " ".join("%s=%.3g" % (s["name"], s["atom_steps_per_s"]) for s in r["stages"] if s["name"].startswith("shear") and not s["reused"]))' "$work/responses.json" "$round" "$bin"
  done
done
