#!/bin/bash
# Native engine against LIGGGHTS on the same bed, side by side (issue 14).
#
#   scripts/bench-native-bed.sh SCENE [STEPS] [ROUNDS]
#
# 1. Renders SCENE's decks (ft4cal gen-deck) and runs its fill deck in
#    LIGGGHTS once (kept in OUT/decks for later rounds).
# 2. A bench deck: the compress deck's set-up and physics include (vessel,
#    gravity, contact law, time step, skin) started from the fill's restart;
#    it dumps the bed, then runs STEPS steps with nothing else (no tool).
# 3. ROUNDS rounds, each alternating LIGGGHTS on 1 rank, native on 1
#    thread, LIGGGHTS on 2 ranks, native on 2 threads, on the same bed.
#    LIGGGHTS's rate is from its "Loop time" line, the native one from its
#    own loop timer: atom-steps per second of the time-step loop alone.
#
# Writes OUT/results.tsv (one line per run) and prints the medians and the
# native/LIGGGHTS ratios. OUT defaults to target/bench-native/<scene name>.
# Needs target/release/{ft4cal,ft4cal-native-bench} (cargo build --release
# --bins) and LIGGGHTS (liggghts/install.sh).
set -euo pipefail
scene=${1:?usage: scripts/bench-native-bed.sh SCENE [STEPS] [ROUNDS]}
steps=${2:-20000}
rounds=${3:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
ft4cal=$root/target/release/ft4cal
bench=$root/target/release/ft4cal-native-bench
out=${OUT:-$root/target/bench-native/$(basename "$scene" .toml)}
mpirun_args=(-np 2 --oversubscribe)
[ "$(id -u)" = 0 ] && mpirun_args+=(--allow-run-as-root)
for p in "$ft4cal" "$bench"; do
  [ -x "$p" ] || { echo "missing $p: run cargo build --release --bins" >&2; exit 1; }
done
command -v liggghts >/dev/null || { echo "missing liggghts: run liggghts/install.sh" >&2; exit 1; }

mkdir -p "$out"
for ranks in 1 2; do
  "$ft4cal" gen-deck --scene "$scene" --ranks $ranks --out "$out/decks$ranks" >/dev/null
done
if [ ! -f "$out/decks1/fill/fill.restart" ]; then
  echo "filling the bed with LIGGGHTS (once)…" >&2
  (cd "$out/decks1/fill" && liggghts -in in.deck -log log.lammps >screen.txt)
fi
for ranks in 1 2; do
  dir=$out/liggghts$ranks
  mkdir -p "$dir"
  # The compress deck up to and including its integrator: set-up + physics.
  sed -n '1,/^fix integr all nve\/sphere/p' "$out/decks$ranks/compress/in.deck" |
    sed "s#^read_restart .*#read_restart $out/decks1/fill/fill.restart#" >"$dir/in.deck"
  cat >>"$dir/in.deck" <<EOF
dump bed all custom 1 bed.dump id radius x y z vx vy vz omegax omegay omegaz
run 0
undump bed
thermo_style custom step atoms ke cpu
thermo $((steps / 4))
run $steps
EOF
done

results=$out/results.tsv
printf 'round\tengine\tcores\tparticles\tsteps\tatom_steps_per_s\n' >"$results"
liggghts_run() { # ranks round
  local dir=$out/liggghts$1
  if [ "$1" = 1 ]; then (cd "$dir" && liggghts -in in.deck -log log.lammps >screen.txt)
  else (cd "$dir" && mpirun "${mpirun_args[@]}" liggghts -in in.deck -log log.lammps >screen.txt); fi
  # "Loop time of T on P procs for N steps with M atoms" (the last run's)
  awk -v r="$2" -v c="$1" '/^Loop time of/ {t=$4; n=$9; m=$12} END {printf "%s\tliggghts\t%s\t%d\t%d\t%.6g\n", r, c, m, n, n*m/t}' "$dir/log.lammps" >>"$results"
}
native_run() { # threads round
  local line
  line=$("$bench" --scene "$scene" --bed "$out/liggghts1/bed.dump" --steps "$steps" --threads "$1")
  python3 -c 'import json, sys; d = json.loads(sys.argv[1]); print("\t".join([sys.argv[2], "native", str(d["threads"]), str(d["particles"]), str(d["steps"]), "%.6g" % d["atom_steps_per_s"]]))' "$line" "$2" >>"$results"
}
# The bed dump comes from the first LIGGGHTS run.
for round in $(seq 1 "$rounds"); do
  echo "round $round/$rounds…" >&2
  liggghts_run 1 "$round"
  native_run 1 "$round"
  liggghts_run 2 "$round"
  native_run 2 "$round"
done
python3 - "$results" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
med = {}
for e in ("liggghts", "native"):
    for c in ("1", "2"):
        v = [float(r["atom_steps_per_s"]) for r in rows if r["engine"] == e and r["cores"] == c]
        med[e, c] = statistics.median(v)
n = rows[0]["particles"]
print(f"| cores | LIGGGHTS atom-steps/s | native atom-steps/s | native / LIGGGHTS |")
print(f"|---|---|---|---|")
for c in ("1", "2"):
    print(f"| {c} | {med['liggghts', c]:.3g} | {med['native', c]:.3g} | {med['native', c] / med['liggghts', c]:.2f} |")
print(f"\n{n} particles, medians of {len(rows) // 4} rounds ({sys.argv[1]})")
EOF
