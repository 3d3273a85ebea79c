#!/usr/bin/env bash
# rfekit quick start (README "Quick start"):
#   bash tools/quickstart.sh        install what is missing, build (Release), run the main job:
#                                   the onshore-crane study on the built-in default model
#   bash tools/quickstart.sh test   install what is missing, build (Release), run every test
#   bash tools/quickstart.sh deps   only install what is missing
# Works on a fresh Debian 12 (bookworm) machine with nothing installed: dependencies are Debian
# packages, installed by name with apt-get (as root, or through sudo when it is there).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

mode="${1:-run}"
case "$mode" in
  run|test|deps) ;;
  *) echo "usage: bash tools/quickstart.sh [run|test|deps]" >&2; exit 2 ;;
esac

# Build tools, the libraries rfekit links (as listed in the README), the test and benchmark
# frameworks, gnuplot for the figures of the study, the Python module's build and tests
# (pybind11, Debian's python3 with numpy, pytest and matplotlib: docs/python.md), HDF5 and OpenMPI
# for maps of base functions (docs/map.md), and h5py for the test that reads a map as a user's
# script would.
packages=(
  g++ cmake ninja-build
  libeigen3-dev libsuitesparse-dev libspectra-dev libboost-program-options-dev
  libtomlplusplus-dev libsundials-dev libnlopt-cxx-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
  libhdf5-dev libopenmpi-dev openmpi-bin python3-h5py
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "rfekit: installing missing Debian packages: ${missing[*]}" >&2
  as_root=()
  if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      as_root=(sudo)
    else
      echo "rfekit: need root (or sudo) to install: ${missing[*]}" >&2
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -q
  "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "rfekit: all required Debian packages are installed" >&2
fi

[ "$mode" = "deps" ] && exit 0

jobs="$(nproc 2>/dev/null || echo 2)"
cmake --preset release
if [ "$mode" = "test" ]; then
  cmake --build --preset release -j "$jobs"
  ctest --preset release -j "$jobs"
else
  cmake --build --preset release -j "$jobs" --target rfekit
  ./build/release/tools/rfekit optimize --out out/optimize
fi
