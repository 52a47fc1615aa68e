#!/usr/bin/env bash
# The test command of the README: installs what the tests need (LIGGGHTS,
# the plugin build, headless Chromium for the report test, a single-node
# Slurm for the Slurm executor's tests), then runs every test. A Slurm
# cluster this script started is stopped again at the end.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
. scripts/require-rust.sh
liggghts/install.sh
scripts/apt-ensure.sh chromium-headless-shell
if ! scripts/slurm-local.sh status >/dev/null 2>&1; then
  trap 'scripts/slurm-local.sh stop || true' EXIT
  scripts/slurm-local.sh start
fi
cargo test --locked "$@"
