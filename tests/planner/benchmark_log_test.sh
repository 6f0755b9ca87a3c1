#!/usr/bin/env bash
# The planner benchmark writes OMPL benchmark logs that Debian's ompl_benchmark_statistics turns
# into its SQLite database.  Usage: benchmark_log_test.sh PLANNER_BENCHMARK
set -euo pipefail
bench=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$bench" --runs 1 --time-limit 0.1 --out "$work" > "$work/out.txt"
grep -q "path2 detour" "$work/out.txt"
ompl_benchmark_statistics "$work"/*.log -d "$work/db.sqlite" > "$work/stats.txt"
# Three queries x four planners x one run.
runs=$(/usr/bin/python3 -c "import sqlite3, sys; print(sqlite3.connect(sys.argv[1]).execute('select count(*) from runs').fetchone()[0])" "$work/db.sqlite")
planners=$(/usr/bin/python3 -c "import sqlite3, sys; print(len({r[0] for r in sqlite3.connect(sys.argv[1]).execute('select name from plannerConfigs')}))" "$work/db.sqlite")
if [[ "$runs" -eq 12 && "$planners" -eq 4 ]]; then
  echo "1 passed, 0 failed"
else
  echo "benchmark database has $runs runs of $planners planners (expected 12 of 4)"
  echo "0 passed, 1 failed"
  exit 1
fi
