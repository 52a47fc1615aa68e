#!/bin/bash
# Peak resident memory of one run per engine on the same scene, one after
# the other, one core each (GNU time's "Maximum resident set size": for the
# LIGGGHTS engine the larger of ft4cal and its LIGGGHTS child).
#
#   validation/native-agreement/rss.sh SCENE OUT [EXTRA ft4cal run ARGS...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
scene=$1
out=$2
shift 2
mkdir -p "$out"
for e in native liggghts; do
  rm -rf "${out:?}/$e"
  RAYON_NUM_THREADS=1 /usr/bin/time -v "$root/target/release/ft4cal" run --scene "$scene" --runner "$e" --jobs 1 --ranks 1 --quiet --out "$out/$e" "$@" 2> "$out/$e.time" >/dev/null || true
  printf '%s\t%s\t%s\n' "$e" "$(grep 'Maximum resident' "$out/$e.time" | grep -o '[0-9]*$')" "$(grep 'Elapsed' "$out/$e.time" | grep -o '[0-9:.]*$')"
done
