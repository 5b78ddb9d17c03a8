#!/usr/bin/env bash
# @file scripts/setup.sh
# @brief Installs, from Debian's packages, everything the build, the tests and the ParaView checks need.
# Idempotent: packages already installed are skipped, and apt is not touched when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake ccache git
  libdeal.ii-dev        # FE solid (later issues), ParameterHandler, PVD records
  libeigen3-dev         # small fixed-size tensors in materials/ and sph/
  libhdf5-dev           # checkpoints
  paraview-dev          # VTK (from ParaView's own build) for VTP output
  python3-paraview      # pvbatch for the rendering test
  xvfb xauth            # pvbatch runs under xvfb-run
  libgtest-dev          # unit tests
  nlohmann-json3-dev    # summary.json
  libcli11-dev          # command line of the impact executable
  python3-matplotlib    # plots of the studies
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
