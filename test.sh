#!/usr/bin/env bash
# The whole test suite: installs what it needs, builds (release), runs every test with CTest.
set -euo pipefail
cd "$(dirname "$0")"
scripts/deps.sh --test
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release -j "$(nproc)"
