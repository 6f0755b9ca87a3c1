#!/usr/bin/env bash
# Records what the command writes for a fixed set of inputs, so that a refactor can be checked to
# leave behaviour byte for byte as it was:
#   scripts/goldens.sh BIN OUT_DIR      # then: diff -r before/ after/
# Plans (the paper's paths, the box scene; seeds 0, 1, 7; optimised and uniform; both plants),
# simulate --metrics, bench --suite paper (both plants), optimizer and safety, a campaign's rows, tune.  Timings and the "in N ms"
# figures of --verbose are not recorded (they are the only bytes that may differ).
set -euo pipefail
bin=${1:?usage: goldens.sh BIN OUT_DIR}
out=${2:?usage: goldens.sh BIN OUT_DIR}
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
cd "$here"

plan() {  # plan NAME ARGS...
  local name=$1
  shift
  local rc=0
  "$bin" plan "$@" -o "$out/$name.json" >"$out/$name.stdout" 2>"$out/$name.stderr" || rc=$?
  echo "$rc" >"$out/$name.rc"
  # Drop the timings from the verbose log.
  sed -i -E 's/ in [0-9.e+-]+ ms//g; s/[0-9.]+ s of flights//g' "$out/$name.stderr"
  # The plan file records no time; keep it as written.
}

for seed in 0 1 7; do
  plan p1_opt_s$seed data/paths/path1.csv --seed $seed --verbose
  plan p1_u05_s$seed data/paths/path1.csv --seed $seed --spacing uniform:0.5
  plan p2_off_s$seed data/paths/path2.csv --planning off --seed $seed --spacing uniform:1
  plan box_s$seed data/paths/box_across.csv --scene data/scenes/box_across.json --seed $seed --spacing uniform:0.5
done
plan p2_opt_s1 data/paths/path2.csv --seed 1
plan p2_dyn_s1 data/paths/path2.csv --planning off --seed 1 --spacing uniform:1 --plant data/plants/dynamic.json
plan p1_pareto_s1 data/paths/path1.csv --seed 1 --pareto "$out/p1_pareto_front.csv"
plan p1_dynopt_s1 data/paths/path1.csv --seed 1 --plant data/plants/dynamic.json --safety-trials 50

for p in p1_opt_s1 p1_u05_s1 box_s1 p2_off_s1; do
  "$bin" simulate "$out/$p.json" --trials 10 --seed 9 --metrics "$out/sim_$p.metrics.json" \
    --trajectory "$out/sim_$p.csv" >"$out/sim_$p.stdout"
  "$bin" simulate "$out/$p.json" --trials 5 --seed 3 --plant data/plants/dynamic.json \
    --metrics "$out/simdyn_$p.metrics.json" >"$out/simdyn_$p.stdout"
done

"$bin" bench --suite paper --trials 2 --seed 1 --out "$out/bench_paper" >"$out/bench_paper.stdout"
"$bin" bench --suite paper --trials 1 --seed 1 --plant data/plants/dynamic.json --out "$out/bench_paper_dyn" \
  >"$out/bench_paper_dyn.stdout"
"$bin" bench --campaign paper --flights 3000 --out "$out/camp_paper" >"$out/camp_paper.stdout"
"$bin" bench --suite optimizer --trials 2 --out "$out/bench_opt" --quiet 2>/dev/null
"$bin" bench --suite safety --trials 2 --out "$out/bench_saf" --quiet 2>/dev/null
"$bin" tune -o "$out/tune.json" --evaluations 6 >"$out/tune.stdout" 2>&1 || true
find "$out" -name '*.json' -o -name '*.csv' -o -name '*.md' -o -name '*.stdout' | sort >/dev/null
echo "goldens in $out"
