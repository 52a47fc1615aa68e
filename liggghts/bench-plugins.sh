#!/usr/bin/env bash
# Contact-kernel speed of the plugin's models against Debian's stock sjkr2,
# side by side in one run (the README's plugin speed table).
#
#   liggghts/bench-plugins.sh [ROUNDS] [OUT.tsv]
#
# Deck: liggghts/verify/kernel.in (4096 spheres on a lattice, 11 520 fixed
# contacts, no integrator, 3000 steps: the pair kernel is ~99 % of the time).
# Each round runs every model A and then stock sjkr2 B, in turn, so a drift
# of the machine's speed hits both; a pair's ratio is B's CPU time (user +
# system, bash's `time`) over A's, and the table gives each model's median
# ratio over the rounds with its range: the speed-up over stock sjkr2
# (> 1: faster). ROUNDS defaults to 5; OUT.tsv, if given, gets every run's
# times. On a shared machine quote the median, and rerun if the range is
# wide.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
rounds=${1:-5}
out=${2:-}
driver="$here/build/liggghts-ft4"
command -v liggghts >/dev/null || { echo "bench-plugins.sh: liggghts not found (run liggghts/install.sh)" >&2; exit 1; }
[[ -x "$driver" ]] || { echo "bench-plugins.sh: $driver missing (run liggghts/build-plugins.sh)" >&2; exit 1; }
[[ "$rounds" =~ ^[1-9][0-9]*$ ]] || { echo "bench-plugins.sh: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# "label|program|cohesion model|rolling model"; the last row is the yardstick B.
rows=(
  "stock off (Debian's compiled variant)|liggghts|off|off"
  "ft4 sjkr2 (optimised)|$driver|sjkr2|off"
  "ft4 sjkr2, rolling cdt|$driver|sjkr2|cdt"
  "ft4 sjkr3|$driver|sjkr3|off"
  "ft4 sjkr_hys|$driver|sjkr_hys|off"
  "ft4 hvdw|$driver|hvdw|off"
  "ft4 hsf|$driver|hsf|off"
)
yardstick="stock sjkr2 (generic path)|liggghts|sjkr2|off"

# CPU seconds (user + system) of one kernel-deck run.
cpu_seconds() {
  local program=$1 model=$2 rolling=$3 t
  TIMEFORMAT='%U %S'
  t=$( { time "$program" -in "$here/verify/kernel.in" -log none -echo none -var dir "$here/verify" \
        -var model "$model" -var rolling "$rolling" -var n 16 -var nsteps 3000 >"$work/screen" 2>&1; } 2>&1 ) \
    || { echo "bench-plugins.sh: $program ($model, rolling $rolling) failed:" >&2; tail -5 "$work/screen" >&2; exit 1; }
  awk -v t="$t" 'BEGIN { split(t, a, " "); printf "%.3f", a[1] + a[2] }'
}

IFS='|' read -r _ bprog bmodel brolling <<<"$yardstick"
[[ -n "$out" ]] && printf 'round\tlabel\tA_cpu_s\tB_cpu_s\n' >"$out"
declare -A ratios
for ((r = 1; r <= rounds; r++)); do
  for row in "${rows[@]}"; do
    IFS='|' read -r label prog model rolling <<<"$row"
    a=$(cpu_seconds "$prog" "$model" "$rolling")
    b=$(cpu_seconds "$bprog" "$bmodel" "$brolling")
    ratios[$label]+="$(awk -v a="$a" -v b="$b" 'BEGIN { printf "%.4f ", b / a }')"
    [[ -n "$out" ]] && printf '%d\t%s\t%s\t%s\n' "$r" "$label" "$a" "$b" >>"$out"
  done
  echo "bench-plugins.sh: round $r of $rounds done" >&2
done

echo "| A (kernel deck, 11 520 contacts, 3000 steps) | speed-up over stock sjkr2, median | min – max |"
echo "|---|---|---|"
for row in "${rows[@]}"; do
  IFS='|' read -r label _ _ _ <<<"$row"
  echo "${ratios[$label]}" | tr ' ' '\n' | grep . | sort -g | awk -v label="$label" '
    { v[NR] = $1 }
    END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2
          printf "| %s | %.2f× | %.2f – %.2f |\n", label, m, v[1], v[NR] }'
done
echo
echo "($rounds rounds, A and B in turn; $(date -u +%Y-%m-%d), $(nproc) cores, $(uname -m))"
