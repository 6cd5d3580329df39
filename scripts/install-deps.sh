#!/usr/bin/env bash
# Installs the Debian packages hydroarc needs, only those that are missing.
# Run as root (CI and the project's machines are root); otherwise sudo is tried.
set -euo pipefail
pkgs=(cmake make g++ libeigen3-dev libtomlplusplus-dev libcli11-dev libgtest-dev libgmock-dev
      libbenchmark-dev pybind11-dev python3-dev python3-numpy python3-scipy python3-matplotlib python3-pytest
      clang-14 libclang-rt-14-dev pkgconf libhdf5-dev python3-h5py python3-pandas openmpi-bin
      libopenmpi-dev octave octave-dev python3-nbclient python3-nbconvert python3-ipykernel
      python3-nbformat chromium)
# chromium: tests/python/test_report_browser.py lays out each report.html in headless Chromium.
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
