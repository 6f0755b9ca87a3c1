#!/usr/bin/env bash
# Campaigns as a user meets them (docs/campaigns.md): shards merged, and MPI ranks, give the bytes
# of one run whatever their number; an interrupted run resumes without flying anything twice; a
# row replays to itself; bad input gets one error line and the contract's exit code.
# Usage: campaign_test.sh TETHERPLAN [TETHERPLAN_MPI] SOURCE_DIR
set -u
source "$(dirname "${BASH_SOURCE[0]}")/harness.sh"
bin=$1 mpi=$2 src=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cp "$src/data/paths/path1.csv" p1.csv
cat > c.json <<'JSON'
{
  "name": "test", "seed": 5, "trials": 3,
  "paths": [{"file": "p1.csv"},
            {"generate": {"count": 3, "seed": 2, "corners": [2, 3], "length_m": [1.5, 5], "elevation_deg": [15, 60], "leg_m": [1, 2.5]}}],
  "controllers": ["velocity", "composite"],
  "spacings": ["uniform:0.5", "uniform:1"],
  "plants": [{"name": "default"}, {"name": "dynamic", "model": "dynamic"},
             {"sample": {"model": "kinematic", "count": 2, "seed": 3, "fraction": 0.3}}]
}
JSON
files="flights.csv summary.json summary.md error_by_controller.svg"

expect 0 "one run" -- "$bin" bench --campaign c.json --out full --quiet
check "every flight a row" bash -c "test \$(tail -n +2 full/flights.csv | wc -l) -eq 192"
check "rows in flight order" bash -c "tail -n +2 full/flights.csv | cut -d, -f1 | sort -n -c"
check "summary counts the flights" python3 -c "import json; d = json.load(open('full/summary.json')); assert d['flights'] == 192 and d['groups'][0]['completed']['count'] + sum(d['groups'][0][s]['count'] for s in ('timeout','stuck','fault','collision','no_plan')) == 192"
check "checks are zero" python3 -c "import json; c = json.load(open('full/summary.json'))['checks']; assert c == {'non_finite': 0, 'tether_limit_violations': 0, 'unnamed_status': 0}, c"
check "completion against a varied field" bash -c "ls full/completion_vs_*.svg >/dev/null"
expect 0 "the same again" -- "$bin" bench --campaign c.json --out again --quiet --threads 1
for f in $files; do check "same bytes on one thread: $f" cmp -s full/$f again/$f; done

for n in 2 5; do
  dirs=()
  for ((k = 0; k < n; k++)); do
    "$bin" bench --campaign c.json --shard $k/$n --out s$n.$k --quiet 2>/dev/null
    dirs+=(s$n.$k)
  done
  expect 0 "merge $n shards" -- "$bin" merge --out m$n "${dirs[@]}"
  for f in $files; do check "$n shards merge to the same bytes: $f" cmp -s full/$f m$n/$f; done
done
expect 65 "merge with a shard missing" -- "$bin" merge --out bad s5.0 s5.1 s5.3 s5.4
check "the missing flights named" grep -q "are in no shard given" err.txt
expect 65 "merge with a shard twice" -- "$bin" merge --out bad s5.0 s5.0 s5.1 s5.2 s5.3 s5.4
expect 64 "a shard out of range" -- "$bin" bench --campaign c.json --shard 3/3 --out x
expect 64 "a shard that is not K/N" -- "$bin" bench --campaign c.json --shard 1of3 --out x

# Interrupted: a partial file with the first 40 rows and a cut line; resuming flies the rest only.
mkdir -p res
cp full/manifest.json full/campaign.json res/
head -n 41 full/flights.csv | tail -n +2 > res/flights.partial.csv
printf '41,gen1_0,velo' >> res/flights.partial.csv
expect 0 "resume" -- "$bin" bench --campaign c.json --out res --quiet --resume
check "resumed: 40 kept" grep -q "resuming: 40 flights kept" err.txt
for f in $files; do check "resumed to the same bytes: $f" cmp -s full/$f res/$f; done
check "the partial file is gone" test ! -e res/flights.partial.csv
expect 0 "resume a finished run" -- "$bin" bench --campaign c.json --out res --quiet --resume
check "finished: still the same" cmp -s full/flights.csv res/flights.csv
expect 65 "resume another campaign's run" -- "$bin" bench --campaign c.json --out res --quiet --resume --seed 6
check "the manifest named" grep -q "manifest.json: not this campaign" err.txt

# Replay: a row flies to itself; its trajectory is written.
expect 0 "replay" -- "$bin" replay full/flights.csv 77 --trajectory t77.csv
check "replayed row printed" bash -c "grep -q '^77,' out.txt && grep -q -F -x -f out.txt full/flights.csv"
check "trajectory written" bash -c "head -1 t77.csv | grep -q '^trial,t,x,y,z'"
expect 0 "replay to a plan and a view page" -- "$bin" replay full/flights.csv 77 --plan p77.json --view v77.html
check "the replayed plan reads back and views with the trajectory" "$bin" view p77.json --trajectory t77.csv -o v77b.html
check "the replay's page holds its one trial" python3 -c "
import json, re
page = open('v77.html').read()
data = json.loads(re.search(r'id=\"tetherplan-data\">(.*?)</script>', page, re.S).group(1))
assert len(data['trials']) == 1 and data['trials'][0]['status'] is not None, data['trials']"
expect 64 "replay a flight that is not there" -- "$bin" replay full/flights.csv 100000
expect 66 "replay without a campaign" -- "$bin" replay nothere/flights.csv 1

# Bad campaigns: one error line naming the key; nothing written.
printf '{"paths": [{"file": "p1.csv"}], "trials": 0}' > bad.json
expect 65 "bad trials" -- "$bin" bench --campaign bad.json --out nothing
check "the key and its limit named" grep -q 'bad.json: key "trials" = 0 must be within' err.txt
check "nothing written" test ! -e nothing
printf '{"paths": [{"file": "missing.csv"}]}' > bad2.json
expect 66 "a path file that is not there" -- "$bin" bench --campaign bad2.json --out nothing
expect 64 "--trials with a campaign" -- "$bin" bench --campaign c.json --trials 3 --out nothing

# --flights sets the size exactly (issue 20): 64 combinations, 2 trials, the first 36 fly both.
expect 0 "--flights" -- "$bin" bench --campaign c.json --flights 100 --out small --quiet
check "--flights 100 flies 100 flights" bash -c "test \$(tail -n +2 small/flights.csv | wc -l) -eq 100"
check "campaign.json keeps \"flights\": 100" grep -q '"flights": 100' small/campaign.json
check "every combination flies 1 or 2 trials" bash -c "test \$(cut -d, -f8 small/flights.csv | grep -c '^1\$') -eq 36"
expect 0 "--flights 100, shard 0/3" -- "$bin" bench --campaign c.json --flights 100 --shard 0/3 --out small0 --quiet
expect 0 "--flights 100, shard 1/3" -- "$bin" bench --campaign c.json --flights 100 --shard 1/3 --out small1 --quiet
expect 0 "--flights 100, shard 2/3" -- "$bin" bench --campaign c.json --flights 100 --shard 2/3 --out small2 --quiet
expect 0 "merge the --flights 100 shards" -- "$bin" merge --out smallm small0 small1 small2
for f in campaign.json flights.csv summary.json; do
  check "--flights 100's shards merge to the same bytes: $f" cmp -s small/$f smallm/$f
done

if [[ -n "$mpi" ]] && ! command -v mpirun >/dev/null; then
  echo "SKIP: tetherplan-mpi built but mpirun not found (scripts/deps.sh installs openmpi-bin)"
  mpi=""
fi
if [[ -n "$mpi" ]]; then
  # In containers without ptrace rights Open MPI's shared-memory single copy (CMA) fails; plain
  # copies work everywhere.
  export OMPI_MCA_btl_vader_single_copy_mechanism=none
  # Under ASan, Open MPI's own allocations outlive MPI_Finalize: leak checking is for our code,
  # which the single-process runs above cover.
  [[ -n "${ASAN_OPTIONS:-}" ]] && export ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0"
  run=(mpirun --oversubscribe -n 2)
  [[ $(id -u) -eq 0 ]] && run+=(--allow-run-as-root)
  # mpirun itself must be able to start two processes here (a sandbox may forbid it): that is the
  # machine, not tetherplan, and is skipped with its message; everything after it is tested.
  if ! "${run[@]}" true >mpi_probe.txt 2>&1; then
    echo "SKIP: mpirun cannot start 2 processes on this machine:"
    head -5 mpi_probe.txt
    mpi=""
  fi
fi
if [[ -n "$mpi" ]]; then
  expect 0 "2 MPI ranks" -- "${run[@]}" "$mpi" bench --campaign c.json --out mpi2 --quiet
  for f in $files; do check "2 ranks write the same bytes: $f" cmp -s full/$f mpi2/$f; done
  "${run[@]}" "$mpi" bench --campaign c.json --out /proc/no/such --quiet >out.txt 2>err.txt
  check "an MPI rank that cannot write stops the job with 73" test $? -eq 73
  check "one error line" bash -c "test \$(grep -c '^error: ' err.txt) -eq 1"
  # tetherplan-mpi calibrate: the ranks fly their slices of a calibration campaign and rank 0 fits
  # the model: the bytes of the single-process run.
  printf '{"calibration": "kinematic", "flights": 40, "seed": 5, "network": {"hidden": 4, "epochs": 2}}' > cal.json
  expect 0 "calibrate, one process" -- "$bin" calibrate cal.json -o cal1.json
  expect 0 "calibrate on 2 MPI ranks" -- "${run[@]}" "$mpi" calibrate cal.json -o cal2.json
  check "2 ranks fit the same model bytes" cmp -s cal1.json cal2.json
  "${run[@]}" "$mpi" calibrate cal.json -o /proc/no/such.json >out.txt 2>err.txt
  check "calibrate: an MPI rank that cannot write stops the job with 73" test $? -eq 73
  check "calibrate: one error line" bash -c "test \$(grep -c '^error: ' err.txt) -eq 1"
  "${run[@]}" "$mpi" calibrate cal.json --shard 0/2 -o s.csv >out.txt 2>err.txt
  check "calibrate: --shard on MPI ranks is a usage error (64)" test $? -eq 64
else
  echo "SKIP: no MPI runs (tetherplan-mpi not built, or mpirun unusable: see above)"
fi

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
