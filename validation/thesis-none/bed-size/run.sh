#!/bin/bash
# The thesis-none centre point's shear test at several bed sizes, natively,
# one core per run, two runs at a time:
#
#   validation/thesis-none/bed-size/run.sh OUT "1200 2400 4000" "1 2 3"
#
# For each size N it writes OUT/nN.toml, examples/scenes/thesis-none.toml
# with `particles = N` and the shear test only, and runs it for each seed
# into OUT/nN-sSEED (FT4CAL names the binary, default target/release/ft4cal).
# Then: python3 validation/thesis-none/bed-size/summarize.py OUT
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
out=${1:?usage: run.sh OUT SIZES SEEDS}; sizes=${2:?}; seeds=${3:?}
ft4cal=${FT4CAL:-$root/target/release/ft4cal}
mkdir -p "$out"
for n in $sizes; do
  sed "s/^particles = .*/particles = $n/; s/^tests = .*/tests = [\"shear\"]/" "$root/examples/scenes/thesis-none.toml" > "$out/n$n.toml"
  grep -q "^particles = $n$" "$out/n$n.toml" || { echo "run.sh: no 'particles =' line in the scene" >&2; exit 1; }
  for s in $seeds; do echo "$n $s"; done
done | xargs -P 2 -L 1 bash -c '"$0" run --scene "$1/n$2.toml" --seed "$3" --runner native --ranks 1 --jobs 1 --quiet --out "$1/n$2-s$3" > "$1/n$2-s$3.log" 2>&1; echo "n=$2 seed=$3 exit=$?"' "$ft4cal" "$out"
