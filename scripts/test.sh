#!/usr/bin/env bash
# The test command of the README: installs what the tests need (LIGGGHTS,
# the plugin build, headless Chromium for the report test), then runs every
# test.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
. scripts/require-rust.sh
liggghts/install.sh
scripts/apt-ensure.sh chromium-headless-shell
cargo test --locked "$@"
