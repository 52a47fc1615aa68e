#!/usr/bin/env bash
# Seed corpora for the fuzz targets from the repository's own files: the
# captured LIGGGHTS outputs and bad output files for `outputs`; the shipped
# scenes, studies, targets and models and the bad-input corpus for `inputs`
# (first byte: 0 scene, 1 study, 2 targets, 3 model; a study's scene is
# pointed at the smoke scene the target puts beside it).
#   fuzz/seed-corpus.sh [DIR]     (default fuzz/corpus)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(dirname "$here")
out=${1:-$here/corpus}
mkdir -p "$out/outputs" "$out/inputs"
for f in "$repo"/tests/data/liggghts/* "$repo"/tests/data/bad/{print,dump,log}-*; do
  case $f in *.expected|*.in|*.sh|*.md|*.stl) continue;; esac
  [[ -f $f ]] && cp "$f" "$out/outputs/$(basename "$f")"
done
seed() { # selector file
  { printf "\\x$(printf %02x "$1")"; sed -e 's|^scene = .*|scene = "scene.toml"|' "$2"; } > "$out/inputs/$1-$(basename "$2")"
}
for f in "$repo"/examples/scenes/*.toml "$repo"/tests/data/bad/scene-*.toml; do seed 0 "$f"; done
for f in "$repo"/examples/studies/*.toml "$repo"/tests/data/bad/study-*.toml; do seed 1 "$f"; done
for f in "$repo"/examples/data/*.toml "$repo"/tests/data/bad/targets-*.toml; do seed 2 "$f"; done
for f in "$repo"/examples/data/*.json "$repo"/tests/data/bad/model-*.json; do seed 3 "$f"; done
echo "seed corpora: $(ls "$out/outputs" | wc -l) output files, $(ls "$out/inputs" | wc -l) input files in $out"
