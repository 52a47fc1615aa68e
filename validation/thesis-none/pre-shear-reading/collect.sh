#!/bin/bash
# Copy a sweep of study.toml (OUT, as `ft4cal sweep ... --out OUT` leaves it)
# into sweep/ here: design.json, results.csv and each finished point's
# responses.json. Stage files stay in OUT.
#
#   validation/thesis-none/pre-shear-reading/collect.sh OUT
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
out=${1:?usage: collect.sh OUT}
mkdir -p "$here/sweep/runs"
cp "$out/design.json" "$out/results.csv" "$here/sweep/"
for r in "$out"/runs/run-*/responses.json; do
  [ -f "$r" ] || continue
  d="$here/sweep/runs/$(basename "$(dirname "$r")")"
  mkdir -p "$d" && cp "$r" "$d/"
done
echo "collected $(ls "$here/sweep/runs" | wc -l) point(s) into $here/sweep"
