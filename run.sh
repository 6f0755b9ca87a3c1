#!/usr/bin/env bash
# The main job on the embedded default data: plan the paper's paths with the optimiser, fly them in
# the simulated plant against the paper's five densities, and run the paper's benchmark.
set -euo pipefail
cd "$(dirname "$0")"
scripts/deps.sh
cmake -S . -B build/run -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DTETHERPLAN_BUILD_TESTS=OFF -DTETHERPLAN_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build build/run --target tetherplan_cli >/dev/null
bin=build/run/bin/tetherplan

out=${TETHERPLAN_OUT:-out}
mkdir -p "$out"
trials=40
# The paper's paths as a user plans them (composite executor, --spacing optimized, the defaults):
# path 1 as it is; path 2 flown as the paper flew it (over the reel) and as the planner routes it
# (round the singular cone).  Each optimised plan is then flown beside the paper's five uniform
# densities, on the same seeds.
fly() {  # fly NAME PATH PLANNING
  local name=$1 path=$2 planning=$3
  echo "== $name (--planning $planning): the optimised plan against the paper's five densities, $trials trials each"
  "$bin" plan "$path" --planning "$planning" --seed 1 --verbose -o "$out/${name}_optimized.json" 2>"$out/${name}_optimizer.txt"
  grep -E "^optimizer: (Ipopt|\*)|^safety: [0-9]+ flights" "$out/${name}_optimizer.txt" | sed 's/^/  /'
  local reference=$out/${name}_optimized.json
  "$bin" simulate "$reference" --trials $trials --seed 9 | sed "s|^simulated|  optimized:   simulated|"
  for h in 0.2 0.5 1 1.5 3; do
    "$bin" plan "$path" --planning "$planning" --seed 1 --spacing "uniform:$h" -o "$out/${name}_uniform_$h.json" 2>/dev/null
    "$bin" simulate "$out/${name}_uniform_$h.json" --trials $trials --seed 9 | sed "s|^simulated|  uniform:$h: simulated|"
  done
  echo
}
fly path1 data/paths/path1.csv auto
fly path2_over_the_reel data/paths/path2.csv off
fly path2_detour data/paths/path2.csv auto

# Safe flights (docs/safety.md): issue 9's box straight across a path, planned without the
# verification (the detour keeps uav_radius and no more) and as `plan` makes it by default.
echo "== a box across the path: unverified (--safety-trials 0) against verified, $((trials * 5)) flights each"
printf '{"singular_cone_half_angle_deg": 12, "uav_radius": 0.2, "obstacles": [{"type": "box", "min": [-0.4, 0, 0.6], "max": [0.4, 1.8, 1.4]}]}\n' >"$out/box_scene.json"
printf 'x,y,z\n-1.5,1,1\n1.5,1,1\n' >"$out/box_path.csv"
"$bin" plan "$out/box_path.csv" --scene "$out/box_scene.json" --spacing uniform:0.5 --seed 1 --safety-trials 0 \
  -o "$out/box_unverified.json" 2>/dev/null
"$bin" simulate "$out/box_unverified.json" --trials $((trials * 5)) --seed 9 | sed -n "1s|^simulated|  unverified: simulated|p"
"$bin" plan "$out/box_path.csv" --scene "$out/box_scene.json" --spacing uniform:0.5 --seed 1 --verbose \
  -o "$out/box_verified.json" 2>"$out/box_safety.txt"
grep -E "^safety: [0-9]+ flights|^  leg|^  waypoint" "$out/box_safety.txt" | sed 's/^/  /'
"$bin" simulate "$out/box_verified.json" --trials $((trials * 5)) --seed 9 | sed -n "1s|^simulated|  verified:   simulated|p"
echo
# The paper's experiments: every primitive at the five densities (figures in $out/bench/).
"$bin" bench --suite paper --trials 3 --out "$out/bench"
