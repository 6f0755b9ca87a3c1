#!/usr/bin/env bash
# Campaign throughput and MPI scaling (docs/reliability.md, "Campaigns"): the paper's paths as a
# campaign, FLIGHTS flights, on one rank and on two (one thread each), alternated REPS times so
# that the machine's drift falls on both; prints every wall time, the medians and their ratio.
# Usage: benchmarks/campaign_scaling.sh [FLIGHTS] [REPS]   (from a build: build/release/bin)
set -euo pipefail
flights=${1:-20000} reps=${2:-5}
bin=$(cd "$(dirname "$0")/.." && pwd)/build/release/bin
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run=(mpirun --oversubscribe)
[[ $(id -u) -eq 0 ]] && run+=(--allow-run-as-root)
declare -a one two
for ((r = 0; r < reps; r++)); do
  for n in 1 2; do
    rm -rf "$work/out$n"
    start=$(date +%s.%N)
    "${run[@]}" -n $n "$bin/tetherplan-mpi" bench --campaign paper --flights "$flights" --threads 1 --out "$work/out$n" --quiet 2>/dev/null
    t=$(echo "$(date +%s.%N) - $start" | bc)
    [[ $n -eq 1 ]] && one+=("$t") || two+=("$t")
  done
  cmp -s "$work/out1/flights.csv" "$work/out2/flights.csv" || { echo "ranks disagree"; exit 1; }
done
median() { printf '%s\n' "$@" | sort -n | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2] + a[NR/2+1]) / 2}'; }
m1=$(median "${one[@]}") m2=$(median "${two[@]}")
echo "1 rank (s): ${one[*]}"
echo "2 ranks (s): ${two[*]}"
echo "median 1 rank $m1 s, 2 ranks $m2 s, speed-up $(echo "scale=2; $m1 / $m2" | bc)x; the same flights.csv every time"
