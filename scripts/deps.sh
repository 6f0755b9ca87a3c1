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
  # The view page's browser test: Debian's Chromium, driven over the DevTools protocol.
  packages+=(libgtest-dev libgmock-dev libbenchmark-dev ompl-demos python3-pytest chromium python3-websocket)
fi

# three.js for the view pages (docs/viewer.md): npm ci from viewer/web/package-lock.json where
# the npm registry is reachable, and the vendored copy the build embeds (third_party/three/)
# checked against it; without npm or the registry, the vendored copy is checked by its SHA-256.
root=$(cd "$(dirname "$0")/.." && pwd)
if [[ ! -d $root/viewer/web/node_modules/three ]] && command -v npm >/dev/null; then
  if ! (cd "$root/viewer/web" && timeout 180 npm ci --ignore-scripts --no-audit --no-fund --fetch-retries=0 \
    --fetch-timeout=30000 >/dev/null 2>&1); then
    echo "tetherplan: npm ci failed (no npm registry?): the build embeds the vendored third_party/three" >&2
    rm -rf "$root/viewer/web/node_modules"
  fi
fi
"$root/scripts/vendor_three.sh" --check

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
