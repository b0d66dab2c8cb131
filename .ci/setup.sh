#!/usr/bin/env bash
# Installs everything mps2d needs from Debian 12 packages. Idempotent and
# non-interactive: safe to run again on a machine that already has them.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
PKGS=(build-essential cmake libeigen3-dev libsundials-dev libboost-program-options-dev libhypre-dev libsuitesparse-dev
      libhdf5-dev libgtest-dev python3-matplotlib python3-h5py python3-numpy python3-scipy python3-venv python3-pip python3-setuptools
      parallel  # the Table 1 sweep's split-run-collect test (GNU parallel)
      procps  # pgrep/pkill in studies/test_compare_bodies.sh (not in a minimal Debian image)
      paraview python3-paraview xvfb xauth  # tests/test_paraview.sh: pvpython (python3-paraview, only recommended by paraview) reads the XDMF, renders under xvfb-run
      clang libclang-rt-14-dev libomp-dev)  # fuzz build: clang, libFuzzer + sanitizer runtimes, clang's OpenMP
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
