#!/usr/bin/env bash
# Installs the Debian 12 packages that cspz's build, tests, benchmarks and experiments need.
# Idempotent: packages already installed are skipped, and apt is not touched when none is missing.
#   scripts/install-deps.sh          the build's packages
#   scripts/install-deps.sh --fuzz   the same (clang and libFuzzer, which scripts/fuzz.sh needs,
#                                    are in the build's packages: test.sh --sanitize uses clang)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config time lld
  libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libfmt-dev
  libzstd-dev libxxhash-dev liblzma-dev libhdf5-dev libeigen3-dev libfftw3-dev
  liburdfdom-dev libtinyxml-dev libassimp-dev liborocos-kdl-dev libfcl-dev libompl-dev libtbb-dev
  libzfp-dev libroaring-dev libqhull-dev
  python3 python3-dev python3-matplotlib python3-numpy python3-scipy python3-h5py python3-pytest pybind11-dev python3-pybind11
  clang-format-14
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
