#!/usr/bin/env bash
# Installs the build tree into a temporary prefix and builds a consumer against it with only
# CMAKE_PREFIX_PATH.  Usage: consume.sh BUILD_DIR TESTS_INSTALL_DIR
set -euo pipefail
build=$1
here=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/usr" >/dev/null
# A consumer of a sanitized build must be built with the same flags (the static libraries carry
# the sanitizer's references).
cxx_flags=$(sed -n 's/^CMAKE_CXX_FLAGS:STRING=//p' "$build/CMakeCache.txt")
ld_flags=$(sed -n 's/^CMAKE_EXE_LINKER_FLAGS:STRING=//p' "$build/CMakeCache.txt")
cmake -S "$here/consumer" -B "$prefix/build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix/usr" \
  -DCMAKE_CXX_FLAGS="$cxx_flags" -DCMAKE_EXE_LINKER_FLAGS="$ld_flags" >/dev/null
cmake --build "$prefix/build" >/dev/null
"$prefix/build/consumer"
# The Python module, installed beside the libraries, imports from there (when it was built).
if [[ -n $(find "$prefix/usr" -name 'tetherplan*.so' -path '*dist-packages*' -print -quit) ]]; then
  moddir=$(dirname "$(find "$prefix/usr" -name 'tetherplan*.so' -path '*dist-packages*' -print -quit)")
  PYTHONPATH="$moddir" /usr/bin/python3 -c "import tetherplan; p = tetherplan.to_cartesian(2.0, 0.5, 1.0); assert abs(sum(v * v for v in p) - 4.0) < 1e-12"
  echo "python module imports from $moddir"
fi
