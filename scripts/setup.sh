#!/bin/bash
# Installs the Debian packages tidalfrag needs (only those missing) and builds it
# into build/. Safe to run again: it skips what is present and rebuilds incrementally.
# The build treats compiler warnings (-Wall -Wextra) as errors, as CI does (GCC 12 of
# Debian 12 builds it warning-free); TIDALFRAG_WERROR=OFF builds without for another
# compiler whose new warnings should not stop the build.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config git
          libeigen3-dev libsundials-dev libgsl-dev libhdf5-dev hdf5-tools libyaml-cpp-dev
          libgtest-dev libcli11-dev openmpi-bin libopenmpi-dev python3 python3-h5py python3-matplotlib python3-numpy
          python3-dev pybind11-dev python3-pip python3-setuptools python3-wheel)  # the Python package and its bindings
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTIDALFRAG_WERROR="${TIDALFRAG_WERROR:-ON}" > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$jobs" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "setup: built build/tidalfrag (log: build.log)"
