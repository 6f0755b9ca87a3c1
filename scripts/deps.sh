#!/usr/bin/env bash
# Installs the Debian 12 packages tetherplan builds, tests and runs with (idempotent; through sudo
# when not root).  Usage: scripts/deps.sh [--test]
set -euo pipefail

packages=(g++ cmake ninja-build pkg-config libgeographiclib-dev
  libeigen3-dev coinor-libipopt-dev libnlopt-cxx-dev
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  nlohmann-json3-dev libcli11-dev pybind11-dev python3-dev python3-numpy
  libopenmpi-dev openmpi-bin)
if [[ "${1:-}" == "--test" ]]; then
  packages+=(libgtest-dev libgmock-dev libbenchmark-dev ompl-demos python3-pytest)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

sudo=()
if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
echo "tetherplan: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
