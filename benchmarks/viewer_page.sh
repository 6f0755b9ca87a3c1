#!/usr/bin/env bash
# The view page at scale (docs/viewer.md, docs/performance.md): TRIALS flights of the paper's
# path 1 at 120 Hz through `tetherplan view`: the time to read the trajectory and write the page,
# the page's size, and in headless Chromium the time until the page is ready and the time of a
# frame (the slider moved and the scene drawn, software WebGL), each the median of REPS runs.
# Usage: benchmarks/viewer_page.sh [TRIALS] [REPS]     (after a build: build/release/bin)
set -euo pipefail
trials=${1:-100} reps=${2:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/release/bin/tetherplan
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bin" plan "$root/data/paths/path1.csv" --spacing uniform:0.5 --seed 1 -o "$work/plan.json" 2>/dev/null
"$bin" simulate "$work/plan.json" --trials "$trials" --seed 1 --trajectory "$work/t.csv" --metrics "$work/m.json" 2>/dev/null
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
declare -a write ready frame
for ((r = 0; r < reps; r++)); do
  start=$(date +%s.%N)
  "$bin" view "$work/plan.json" --trajectory "$work/t.csv" --metrics "$work/m.json" -o "$work/v.html" 2>"$work/view.err"
  write+=("$(echo "$(date +%s.%N) - $start" | bc)")
  json=$(/usr/bin/python3 "$root/tests/viewer/browser_check.py" "$work/v.html" --timing 2>/dev/null | head -1)
  ready+=("$(echo "$json" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["ready_s"])')")
  frame+=("$(echo "$json" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["frame_ms"])')")
done
echo "$trials trials: $(($(wc -l <"$work/t.csv") - 1)) samples, trajectory $(stat -c %s "$work/t.csv") bytes; $(cat "$work/view.err")"
echo "page $(stat -c %s "$work/v.html") bytes; view (read + write) median $(median "${write[@]}") s of ${write[*]}"
echo "Chromium: ready median $(median "${ready[@]}") s of ${ready[*]}; frame median $(median "${frame[@]}") ms of ${frame[*]}"
