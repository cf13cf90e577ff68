#!/usr/bin/env bash
# Install kron's build and run dependencies from Debian packages (Debian 12).
# Idempotent: does nothing when everything is already installed.
set -euo pipefail
packages=(
  cmake g++ make ccache binutils
  libboost-graph-dev libeigen3-dev libsuitesparse-dev libsundials-dev
  libgtest-dev libtomlplusplus-dev nlohmann-json3-dev libsimdjson-dev libabsl-dev libcli11-dev libspectra-dev
  coinor-libipopt-dev pkg-config
  python3 python3-matplotlib
  python3-dev pybind11-dev python3-numpy python3-pandas python3-pytest
  libopenmpi-dev openmpi-bin libhdf5-dev python3-h5py
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all dependencies are installed"
  exit 0
fi
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
