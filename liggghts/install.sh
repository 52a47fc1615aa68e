#!/usr/bin/env bash
# Install Debian's LIGGGHTS 3.8 (binary, library, headers) and MPI headers,
# then build the ft4cal cohesion-model plugins and driver. Idempotent: a
# second run installs nothing and rebuilds only what changed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
"$here/../scripts/apt-ensure.sh" liggghts libliggghts-dev mpi-default-dev g++ make
command -v liggghts >/dev/null || { echo "liggghts/install.sh: liggghts is still not on PATH" >&2; exit 1; }
if [[ -x "$here/build-plugins.sh" ]]; then
  "$here/build-plugins.sh"
fi
