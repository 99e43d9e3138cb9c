#!/usr/bin/env bash
# Installs every build, test and plotting dependency of the project from Debian packages.
# Idempotent: re-running it installs nothing new. Needs root (or sudo).
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libgsl-dev libnlopt-dev libnlopt-cxx-dev libhdf5-dev libsqlite3-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev libssl-dev libmuparser-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libopenmpi-dev openmpi-bin
  clang clang-14 libclang-rt-14-dev llvm-14   # the sanitizer + libFuzzer build of .ci/run (llvm-symbolizer)
  gnuplot-nox python3 python3-matplotlib python3-numpy python3-h5py hdf5-tools sqlite3
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PKGS[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: installed ${missing[*]}"
