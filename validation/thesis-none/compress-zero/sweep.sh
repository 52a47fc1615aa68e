#!/bin/bash
# The thesis-none study's compression test (2^4 + 5 centre points,
# examples/studies/thesis-none.toml) natively, then the same runs read with
# other zeros of piston travel:
#
#   validation/thesis-none/compress-zero/sweep.sh OUT
#
# 1. OUT/contact-0.1: the sweep with `compress.contact_fraction = 0.1` (the
#    default, written out), the compression test only, one core per
#    point, two points at a time; fitted with `ft4cal fit --select all`.
# 2. rezero.py: OUT/zeros/contact-0.3, contact-0.5 and rim, the same runs
#    with the compressibility of that zero recomputed from each run's series
#    (no stage runs again), each fitted; OUT/zeros/contact-0.1 is step 1's.
# 3. sweep-table.py OUT/zeros tabulates every zero beside Eq. 17;
#    python3 validation/thesis-none/compare.py OUT/zeros/ZERO sets one
#    model beside Eq. 14–17.
#
# FT4CAL names the binary (default target/release/ft4cal). Copy it first
# (cp target/release/ft4cal /tmp/ft4cal-frozen; FT4CAL=/tmp/ft4cal-frozen):
# the native runner runs each stage in a child process of that file, so a
# rebuild during the sweep stops it (it resumes), and a stage is reused only
# by a binary at the same path.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
out=${1:?usage: sweep.sh OUT}
ft4cal=${FT4CAL:-$root/target/release/ft4cal}
mkdir -p "$out"
scene=$root/examples/scenes/thesis-none.toml
sed 's/^tests = .*/tests = ["compress"]/' "$scene" > "$out/contact-0.1.toml"
grep -q '^tests = \["compress"\]$' "$out/contact-0.1.toml" || { echo "sweep.sh: no 'tests =' line in $scene" >&2; exit 1; }
! grep -q '^\[compress\]' "$out/contact-0.1.toml" || { echo "sweep.sh: $scene has a [compress] table already" >&2; exit 1; }
printf '\n[compress]\ncontact_fraction = 0.1\n' >> "$out/contact-0.1.toml"
sed 's#^scene = .*#scene = "contact-0.1.toml"#' "$root/examples/studies/thesis-none.toml" > "$out/contact-0.1-study.toml"
grep -q '^scene = "contact-0.1.toml"$' "$out/contact-0.1-study.toml" || { echo "sweep.sh: no 'scene =' line in the study" >&2; exit 1; }
"$ft4cal" sweep --study "$out/contact-0.1-study.toml" --runner native --ranks 1 --jobs 2 --out "$out/contact-0.1"
"$ft4cal" fit --results "$out/contact-0.1" --select all --out "$out/contact-0.1/model.json"
python3 "$here/rezero.py" "$out/contact-0.1" "$out/zeros"
for z in contact-0.3 contact-0.5 rim; do
  "$ft4cal" fit --results "$out/zeros/$z" --select all --out "$out/zeros/$z/model.json"
done
mkdir -p "$out/zeros/contact-0.1"
cp "$out/contact-0.1/design.json" "$out/contact-0.1/results.csv" "$out/contact-0.1/model.json" "$out/zeros/contact-0.1/"
python3 "$here/sweep-table.py" "$out/zeros"
