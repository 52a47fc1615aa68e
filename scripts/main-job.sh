#!/usr/bin/env bash
# The README's main job. Installs LIGGGHTS (liggghts/install.sh), builds ft4cal,
# and runs the calibration path end to end on the shipped examples.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
liggghts/install.sh
cargo build --release --locked
ft4cal=target/release/ft4cal
[[ -n "${CARGO_TARGET_DIR:-}" ]] && ft4cal="$CARGO_TARGET_DIR/release/ft4cal"
out=${1:-out/main-job}
mkdir -p "$out"
"$ft4cal" design --study examples/studies/published.toml
"$ft4cal" invert --model examples/data/published-model.json \
  --targets examples/data/lactohale.toml --material "Lactohale 100"
