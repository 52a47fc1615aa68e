#!/usr/bin/env bash
# Install Debian's LIGGGHTS 3.8 (binary, library, headers) and MPI headers,
# then build the ft4cal cohesion-model plugins and driver. Idempotent: a
# second run installs nothing and rebuilds only what changed.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
pkgs=(liggghts libliggghts-dev mpi-default-dev g++ make)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""; [[ $(id -u) -eq 0 ]] || sudo="sudo"
  echo "liggghts/install.sh: installing ${missing[*]}" >&2
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
command -v liggghts >/dev/null || { echo "liggghts/install.sh: liggghts is still not on PATH" >&2; exit 1; }
if [[ -x "$here/build-plugins.sh" ]]; then
  "$here/build-plugins.sh"
fi
