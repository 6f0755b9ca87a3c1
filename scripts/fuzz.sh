#!/usr/bin/env bash
# Fuzzes every parser with libFuzzer under ASan + UBSan (Clang 14 from Debian).
# Usage: scripts/fuzz.sh [RUNS]   (default 1000000 executions per target)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-1000000}
scripts/deps.sh --test
if ! command -v clang++-14 >/dev/null || [[ ! -d /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux ]]; then
  sudo=(); [[ $(id -u) -ne 0 ]] && sudo=(sudo)
  "${sudo[@]}" apt-get install -y -qq clang-14 libclang-rt-14-dev
fi
san="-fsanitize=address,undefined,float-divide-by-zero,float-cast-overflow -fno-sanitize-recover=all"
# The libraries get libFuzzer's coverage instrumentation too (fuzzer-no-link), not only the
# harnesses: without it the fuzzer sees a handful of edges and cannot steer into the parsers.
cmake -S . -B build/fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DTETHERPLAN_BUILD_FUZZERS=ON -DTETHERPLAN_BUILD_BENCHMARKS=OFF -DTETHERPLAN_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS="$san -fsanitize=fuzzer-no-link" -DCMAKE_EXE_LINKER_FLAGS="$san" >/dev/null
cmake --build build/fuzz --target fuzz_path fuzz_scene fuzz_plan fuzz_plant fuzz_mission fuzz_flights
for target in path scene plan plant mission flights; do
  corpus=$(mktemp -d)
  cp data/fuzz/$target/* "$corpus/"
  echo "== fuzz_$target: $runs runs"
  ASAN_OPTIONS=halt_on_error=1:detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
    build/fuzz/tests/fuzz_$target -runs="$runs" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix=build/fuzz/crash-$target- "$corpus" 2>&1 | grep -E "^#[0-9]+ +DONE|^Done|ERROR|SUMMARY|crash" || true
  rm -rf "$corpus"
done
