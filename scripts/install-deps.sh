#!/usr/bin/env bash
# Installs every Debian package gnssguard builds, tests or reports with. Idempotent: installs only
# what is missing, so a second run is fast and changes nothing. Uses sudo when not root.
#   scripts/install-deps.sh            build + test + report packages (and clang-format: make format-check)
#   scripts/install-deps.sh --clang    also clang, its libFuzzer/sanitizer runtimes and clang-tidy (make test-fuzz, make tidy)
#   scripts/install-deps.sh --extras   also the optional tools (PyTorch comparison, clang fuzzing, clang-tidy)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libhdf5-dev hdf5-tools libeigen3-dev libnlopt-dev libnlopt-cxx-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev libssl-dev
  libtomlplusplus-dev libcli11-dev libpugixml-dev libboost-math-dev
  gnuplot-nox python3 python3-numpy python3-h5py chromium
  pybind11-dev python3-dev python3-pytest python3-matplotlib
  clang-format
)
clang_packages=(clang libclang-rt-14-dev libomp-dev clang-tidy)
if [[ "${1:-}" == "--clang" ]]; then
  packages+=("${clang_packages[@]}")
elif [[ "${1:-}" == "--extras" ]]; then
  packages+=(python3-torch "${clang_packages[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [[ ${#missing[@]} -eq 0 ]]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
