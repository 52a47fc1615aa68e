#!/bin/bash
# The thesis-none sweep over several sessions: its 19 points need 6–9 h of
# this 2-core machine, more than one session, and a session's scratch files
# do not outlive it. Finished points are committed here
# (runs/run-NNN/responses.json with design.json and results.csv); this script carries them
# between a scratch sweep directory and this folder.
#
#   validation/thesis-none/resume.sh start [SCRATCH]    # seed SCRATCH, resume the sweep there
#   validation/thesis-none/resume.sh collect [SCRATCH]  # copy finished points back here
#
# FT4CAL names the ft4cal binary (default target/release/ft4cal): a copy of
# the build that started a sweep resumes it after the decks have changed.
#
# THESIS_STUDY and THESIS_DIR name another study and its folder (default
# examples/studies/thesis-none.toml and this folder; SCRATCH defaults to
# /work/runs/<the folder's name>), e.g. the replicated study:
#
#   THESIS_STUDY=examples/studies/thesis-none-2rep.toml THESIS_DIR=validation/thesis-none-2rep \
#     validation/thesis-none/resume.sh start
#
# `start` first runs the sweep without --keep-changed: it refuses, naming
# what differs for each committed point. Unless the only difference named
# is the ft4cal binary (a new build of the same decks, scene and LIGGGHTS),
# it stops: mixing points computed from other decks or another LIGGGHTS
# would be wrong. Otherwise it resumes with --keep-changed, in the
# background at nice 19, logging to SCRATCH.log.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
here=$(cd "$root" && cd "${THESIS_DIR:-validation/thesis-none}" && pwd)
scratch=${2:-/work/runs/$(basename "$here")}
ft4cal=${FT4CAL:-$root/target/release/ft4cal}
study=$(cd "$root" && realpath "${THESIS_STUDY:-examples/studies/thesis-none.toml}")
case "${1:-}" in
start)
  mkdir -p "$scratch/runs"
  [ -f "$scratch/design.json" ] || [ ! -f "$here/design.json" ] || cp "$here/design.json" "$scratch/design.json"
  for r in "$here"/runs/run-*/; do
    n=$(basename "$r")
    mkdir -p "$scratch/runs/$n"
    [ -f "$scratch/runs/$n/responses.json" ] || cp "$r/responses.json" "$scratch/runs/$n/"
  done
  if ! out=$("$ft4cal" sweep --study "$study" --runner liggghts --out "$scratch" --jobs 2 2>&1 >/dev/null); then
    echo "$out" | tail -2 >&2
    # Every "run(s) N, M–K: ..." clause must name the ft4cal binary and nothing else.
    others=$(echo "$out" | grep -oE 'runs? [0-9, –]+: [^;.]*' | grep -v ': the ft4cal binary$' || true)
    if [ -n "$others" ] || ! echo "$out" | grep -q 'computed from other inputs'; then
      echo "resume.sh: not resuming; differences beyond the ft4cal binary:" >&2
      echo "$others" >&2
      exit 1
    fi
  fi
  cd "$root"
  nohup nice -n 19 "$ft4cal" sweep --study "$study" --runner liggghts --out "$scratch" --jobs 2 --keep-changed </dev/null >"$scratch.log" 2>&1 &
  echo "resume.sh: sweep resumed in $scratch (log $scratch.log)"
  ;;
collect)
  cp "$scratch/design.json" "$here/design.json"
  cp "$scratch/results.csv" "$here/results.csv"
  for f in "$scratch"/runs/run-*/responses.json; do
    n=$(basename "$(dirname "$f")")
    mkdir -p "$here/runs/$n"
    cp "$f" "$here/runs/$n/responses.json"
  done
  echo "resume.sh: $(ls "$here"/runs/*/responses.json | wc -l) finished point(s) in $here/runs"
  ;;
*)
  echo "usage: validation/thesis-none/resume.sh start|collect [SCRATCH]" >&2
  exit 2
  ;;
esac
