#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds a consumer against it with only
# CMAKE_PREFIX_PATH.  Usage: consume.sh BUILD_DIR TESTS_INSTALL_DIR
set -euo pipefail
build=$1
here=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/usr" >/dev/null
cmake -S "$here/consumer" -B "$prefix/build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix/usr" >/dev/null
cmake --build "$prefix/build" >/dev/null
"$prefix/build/consumer"
