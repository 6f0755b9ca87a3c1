#!/usr/bin/env bash
# The main job on the embedded default data: plan the paper's paths, fly them in the simulated
# plant at the paper's five densities with every primitive, and print the comparison.
set -euo pipefail
cd "$(dirname "$0")"
scripts/deps.sh
cmake -S . -B build/run -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DTETHERPLAN_BUILD_TESTS=OFF -DTETHERPLAN_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build/run --target tetherplan_cli >/dev/null
bin=build/run/bin/tetherplan

out=${TETHERPLAN_OUT:-out}
mkdir -p "$out"
# The paper's paths planned the way a user would (composite executor, 1 m density): path 1 as it
# is; path 2 flown as the paper flew it (over the reel) and as the planner routes it (round the
# singular cone).
"$bin" plan data/paths/path1.csv --spacing uniform:1 -o "$out/path1_plan.json"
"$bin" plan data/paths/path2.csv --spacing uniform:1 --planning off -o "$out/path2_over_the_reel.json"
"$bin" plan data/paths/path2.csv --spacing uniform:1 -o "$out/path2_detour.json"
"$bin" simulate "$out/path1_plan.json" --trials 3 --seed 1
"$bin" simulate "$out/path2_over_the_reel.json" --trials 3 --seed 1
"$bin" simulate "$out/path2_detour.json" --trials 3 --seed 1
echo
# The paper's experiments: every primitive at the five densities (figures in $out/bench/).
"$bin" bench --suite paper --trials 3 --out "$out/bench"
