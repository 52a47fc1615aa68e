#!/bin/bash
# Builds of the native engine against each other on one bed (issue 14):
# each round runs every given ft4cal-native-bench binary once, in turn, so
# a drift of the machine's speed touches them all alike.
#
#   scripts/bench-native-builds.sh THREADS ROUNDS STEPS BED BIN...
#
# BED is a LIGGGHTS dump as scripts/bench-native-bed.sh leaves it
# (target/bench-native/smoke/liggghts1/bed.dump for the smoke scene); the
# scene is SCENE (default examples/scenes/smoke.toml). A binary of an
# older commit comes from a worktree of it:
#
#   git worktree add /tmp/old COMMIT && (cd /tmp/old && cargo build --release --bin ft4cal-native-bench)
#
# Prints one line per run (round, binary, threads, atom-steps per second,
# final kinetic energy [J]) and then, per binary, the median rate and its ratio
# to the first binary's, taken round by round. Equal kinetic energies say
# the builds computed the same bits.
set -euo pipefail
threads=${1:?usage: scripts/bench-native-builds.sh THREADS ROUNDS STEPS BED BIN...}
rounds=${2:?}; steps=${3:?}; bed=${4:?}; shift 4
[ $# -ge 1 ] || { echo "name at least one ft4cal-native-bench binary" >&2; exit 1; }
root=$(cd "$(dirname "$0")/.." && pwd)
scene=${SCENE:-$root/examples/scenes/smoke.toml}
runs=$(mktemp)
trap 'rm -f "$runs"' EXIT
for round in $(seq 1 "$rounds"); do
  for bin in "$@"; do
    line=$("$bin" --scene "$scene" --bed "$bed" --steps "$steps" --threads "$threads")
    python3 -c 'import json, sys; d = json.loads(sys.argv[1]); print(sys.argv[2], sys.argv[3], d["threads"], "%.6g" % d["atom_steps_per_s"], repr(d["ke_j"]), sep="\t")' "$line" "$round" "$bin" | tee -a "$runs"
  done
done
python3 - "$runs" "$@" <<'PY'
import statistics, sys
rows = [l.rstrip("\n").split("\t") for l in open(sys.argv[1])]
bins = sys.argv[2:]
rate = {(r[0], r[1]): float(r[3]) for r in rows}
rounds = sorted({r[0] for r in rows}, key=int)
for b in bins:
    mine = [rate[k, b] for k in rounds]
    ratio = [rate[k, b] / rate[k, bins[0]] for k in rounds]
    print(f"{b}: median {statistics.median(mine):.4g} atom-steps/s (min {min(mine):.4g}, max {max(mine):.4g}); "
          f"/ first, round by round: median {statistics.median(ratio):.3f} (range {min(ratio):.3f}-{max(ratio):.3f})")
PY
