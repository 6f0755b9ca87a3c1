#!/usr/bin/env bash
# The command line as the contract fixes it: exit codes, one `error:` line, no partial output,
# inputs never overwritten, byte-identical reruns.  Usage: contract_test.sh TETHERPLAN SOURCE_DIR
set -u
source "$(dirname "${BASH_SOURCE[0]}")/harness.sh"
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
cp "$src/data/paths/path1.csv" p1.csv
cp "$src/data/paths/path2.csv" p2.csv
printf 'x,y,z\n1,1,1\n' > one.csv
printf '' > empty.csv
printf '# nothing\n' > comments.csv
printf 'x,y,z\n' > header.csv
printf 'x,y,z\n1,1,1\n1,1\n' > fields.csv
printf 'x,y,z\n1,1,1\nabc,1,1\n' > junk.csv
printf 'x,y,z\n1,1,1\nnan,1,1\n' > nan.csv
printf 'x,y,z\n1,1,1\n1e400,1,1\n' > big.csv
printf 'x,y,z\n1,1,1\n0,1,52.3\n' > far.csv
printf 'x,y,z\n1,1,1\n2,0.1,1\n' > low.csv
printf '\xef\xbb\xbfx,y,z\r\n1.5,1.0,-1.5\r\n1.5,1.0,1.5  \r\n' > crlf.csv
head -c 3000 /dev/urandom > binary.csv
printf '{"tether": {"min_length": 5, "max_length": 2}}' > bad_scene.json
printf '{"wind": 3}' > bad_plant.json

P=(--spacing uniform:1 --planning off)
expect 0 "plan path1" -- "$bin" plan p1.csv "${P[@]}" -o plan1.json
check "plan1.json written" test -s plan1.json
expect 0 "plan CRLF+BOM" -- "$bin" plan crlf.csv "${P[@]}" -o crlf.json
expect 66 "missing input" -- "$bin" plan missing.csv "${P[@]}"
expect 65 "empty file" -- "$bin" plan empty.csv "${P[@]}"
expect 65 "only comments" -- "$bin" plan comments.csv "${P[@]}"
expect 65 "header only" -- "$bin" plan header.csv "${P[@]}"
expect 65 "one waypoint" -- "$bin" plan one.csv "${P[@]}"
expect 65 "wrong field count" -- "$bin" plan fields.csv "${P[@]}"
expect 65 "junk number" -- "$bin" plan junk.csv "${P[@]}"
expect 65 "nan" -- "$bin" plan nan.csv "${P[@]}"
expect 65 "1e400" -- "$bin" plan big.csv "${P[@]}"
expect 65 "binary junk" -- "$bin" plan binary.csv "${P[@]}"
head -c $((17 * 1024 * 1024)) /dev/zero | tr '\0' '1' > huge.csv
expect 65 "a 17 MB file" -- "$bin" plan huge.csv "${P[@]}"
check "size limit named" grep -q "larger than the limit" err.txt
rm -f huge.csv
expect 3 "beyond max_length" -- "$bin" plan far.csv "${P[@]}"
check "message names value and limit" grep -q "waypoint needs tether length 52.3[0-9]* m > max_length 45 m" err.txt
expect 3 "below min_height" -- "$bin" plan low.csv "${P[@]}"
expect 65 "malformed scene" -- "$bin" plan p1.csv "${P[@]}" --scene bad_scene.json
check "scene error names the key" grep -q "tether.max_length" err.txt
expect 64 "unknown flag" -- "$bin" plan p1.csv --frobnicate
expect 64 "missing argument" -- "$bin" plan
expect 64 "bad spacing" -- "$bin" plan p1.csv --spacing uniform:abc --planning off
expect 64 "bad controller" -- "$bin" plan p1.csv --controller warp "${P[@]}"
# The optimised plan (the default --spacing optimized): Ipopt's solve, verified in flight.
expect 0 "optimized plan (the default)" -- "$bin" plan p1.csv -o opt.json --seed 2
check "optimized spacing recorded" grep -q '"kind": "optimized"' opt.json
check "solver status recorded" grep -q '"status": "Solve_Succeeded"' opt.json
check "prediction over the band" python3 -c "
import json; p = json.load(open('opt.json'))['predicted']
assert p['band']['plants'] == 8 and p['completion_rate'] == 1.0 and p['band']['objective_min'] <= p['objective']"
check "no wall time in the plan" python3 -c "import json; assert json.load(open('opt.json'))['solver']['time_s'] == 0"
"$bin" plan p1.csv --seed 2 > opt_a.json 2>/dev/null
check "optimized plan byte-identical for a seed" cmp -s opt.json opt_a.json
expect 0 "simulate the optimized plan" -- "$bin" simulate opt.json --trials 5 --seed 1 --metrics mopt.json
check "optimized plan completes" grep -q '"completed": 1.0' mopt.json
expect 0 "verbose report on stderr only" -- "$bin" plan p1.csv --seed 2 --verbose -o optv.json
check "report names Ipopt" grep -q "optimizer: Ipopt Solve_Succeeded" err.txt
check "verbose plan is the same plan" cmp -s opt.json optv.json
for w in 0 -0.5 nan 2 1e9; do
  expect 64 "smoothness weight $w" -- "$bin" plan p1.csv --smoothness-weight "$w"
done
check "weight message names the limit" grep -q "must be within (0, 1\]" err.txt
expect 0 "pareto front" -- "$bin" plan p1.csv --pareto front.csv -o optp.json
check "pareto csv has 7 weights" bash -c "test \$(tail -n +2 front.csv | wc -l) -eq 7"
check "pareto svg beside it" grep -q "<svg" front.svg
expect 64 "pareto needs optimized" -- "$bin" plan p1.csv --spacing uniform:1 --pareto f2.csv
printf '{"airframe_time_constant_s": 0.45, "gust_std_mps": 0.05}' > slow.json
expect 0 "optimise for a given plant" -- "$bin" plan p1.csv --plant slow.json --plant-band 0 -o opt_slow.json
check "one plant, no band" python3 -c "import json; assert json.load(open('opt_slow.json'))['predicted']['band']['plants'] == 1"
expect 65 "bad plant for plan" -- "$bin" plan p1.csv --plant bad_plant.json
expect 64 "bad plant band" -- "$bin" plan p1.csv --plant-band 1.5
expect 64 "bad max speed" -- "$bin" plan p1.csv --max-speed 0
expect 0 "tune (a small budget)" -- "$bin" tune --evaluations 3 --trials 1 --evaluation-trials 2 -o tune.json
check "tuning record" python3 -c "
import json; d = json.load(open('tune.json')); assert d['format'] == 'tetherplan-tuning' and len(d['parameters']) == 7"
expect 64 "tune with no budget" -- "$bin" tune --evaluations 0
expect 64 "no subcommand" -- "$bin"
expect 0 "help" -- "$bin" --help
expect 0 "version" -- "$bin" --version
check "version printed" grep -q "^tetherplan " out.txt

# Output safety: a directory, the input itself, an unwritable place: 73 and nothing written.
mkdir outdir
expect 73 "output is a directory" -- "$bin" plan p1.csv "${P[@]}" -o outdir
cp p1.csv keep.csv
expect 73 "output is the input" -- "$bin" plan keep.csv "${P[@]}" -o keep.csv
check "input untouched" cmp -s keep.csv p1.csv
expect 73 "output directory missing" -- "$bin" plan p1.csv "${P[@]}" -o nodir/plan.json
check "no temporary files left" bash -c '! ls | grep -q "\.tmp\."'
# An error after the output was named leaves no file behind.
expect 3 "infeasible with -o" -- "$bin" plan far.csv "${P[@]}" -o far.json
check "no partial plan" test ! -e far.json

# Determinism: same input and seed, same bytes.
"$bin" plan p1.csv "${P[@]}" --seed 7 > a.json 2>/dev/null
"$bin" plan p1.csv "${P[@]}" --seed 7 > b.json 2>/dev/null
check "plan byte-identical" cmp -s a.json b.json
expect 0 "simulate" -- "$bin" simulate plan1.json --trials 3 --seed 5 --trajectory t1.csv --metrics m1.json
"$bin" simulate plan1.json --trials 3 --seed 5 --trajectory t2.csv --metrics m2.json 2>/dev/null
check "trajectory byte-identical" cmp -s t1.csv t2.csv
check "metrics byte-identical" cmp -s m1.json m2.json
check "trajectory header" bash -c "head -1 t1.csv | grep -q '^trial,t,x,y,z,x_sensed,y_sensed,z_sensed,length,elevation,azimuth,mode,waypoint'"
check "trajectory 120 Hz" bash -c "awk -F, 'NR==3{print \$2}' t1.csv | grep -q '^0.00833[0-9]*'"
check "metrics fields" bash -c "grep -q cross_track_error_mean_m m1.json && grep -q angular_difference_mean_deg m1.json && grep -q '\"aggregate\"' m1.json"
"$bin" simulate plan1.json --trials 3 --seed 6 --trajectory t3.csv 2>/dev/null
check "another seed, another flight" bash -c "! cmp -s t1.csv t3.csv"
expect 0 "simulate summary on stdout" -- "$bin" simulate plan1.json
check "summary printed" grep -q "^simulated 1 trial" out.txt
expect 65 "bad plant config" -- "$bin" simulate plan1.json --plant bad_plant.json
check "plant error names the key" grep -q 'unknown key "wind"' err.txt
expect 65 "plan is not a plan" -- "$bin" simulate p1.csv
expect 64 "bad trial count" -- "$bin" simulate plan1.json --trials 0
expect 66 "missing plan" -- "$bin" simulate nothere.json
printf '{"sensor_fault": "non_finite", "sensor_fault_time_s": 1.0}' > fault.json
expect 0 "sensor fault is a trial status, not a crash" -- "$bin" simulate plan1.json --plant fault.json --metrics mf.json
check "fault recorded" grep -q '"status": "fault"' mf.json

# The dynamic plant: every command that takes --plant accepts either model.
cp "$src/data/plants/dynamic.json" dyn.json
expect 0 "simulate in the dynamic plant" -- "$bin" simulate plan1.json --trials 3 --seed 2 --plant dyn.json --metrics md1.json
"$bin" simulate plan1.json --trials 3 --seed 2 --plant dyn.json --metrics md2.json 2>/dev/null
check "dynamic plant: same seed, same bytes" cmp -s md1.json md2.json
check "dynamic plant flies another flight" bash -c "! cmp -s md1.json m1.json"
printf '{"model": "dynamic", "max_elevation_deg": 80}' > dyn_kin_key.json
expect 65 "a kinematic key in a dynamic plant" -- "$bin" simulate plan1.json --plant dyn_kin_key.json
check "the key and the model named" grep -q 'max_elevation_deg" applies to the kinematic model only' err.txt
printf '{"mass_kg": 2}' > kin_dyn_key.json
expect 65 "a dynamic key in a kinematic plant" -- "$bin" simulate plan1.json --plant kin_dyn_key.json
printf '{"model": "dynamic", "thrust_to_weight": 1.2}' > dyn_weak.json
expect 65 "a dynamic airframe that cannot lift itself" -- "$bin" simulate plan1.json --plant dyn_weak.json
check "the limit named" grep -q 'thrust_to_weight = 1.2 must be >' err.txt
expect 0 "plan for the dynamic plant" -- "$bin" plan p1.csv --plant dyn.json --plant-band 0 --safety-trials 20 -o opt_dyn.json

# Planning (--planning auto, the default): the cone detour for path 2, OMPL kept off stdout.
expect 0 "auto-planned path 2" -- "$bin" plan p2.csv --spacing uniform:0.5 --seed 3 -o auto2.json
check "detour recorded" grep -q '"detours"' auto2.json
check "detour warned on stderr" grep -q "replaced by a" err.txt
"$bin" plan p2.csv --spacing uniform:0.5 --seed 3 > auto_a.json 2>/dev/null
"$bin" plan p2.csv --spacing uniform:0.5 --seed 3 > auto_b.json 2>/dev/null
check "auto plan on stdout is pure JSON" python3 -c "import json,sys; json.load(open('auto_a.json'))"
check "auto plan byte-identical for a seed" cmp -s auto_a.json auto_b.json
expect 0 "simulate the detour" -- "$bin" simulate auto2.json --trials 2
for planner in rrtstar bitstar prmstar; do
  expect 0 "plan with $planner" -- "$bin" plan p2.csv --spacing uniform:1 --planner $planner --planning-time 0.5
done
expect 64 "unknown planner" -- "$bin" plan p2.csv --spacing uniform:1 --planner astar
expect 64 "bad planning time" -- "$bin" plan p2.csv --spacing uniform:1 --planning-time -1
expect 64 "no planning iterations" -- "$bin" plan p2.csv --spacing uniform:1 --planning-iterations 0
check "planning iterations message" grep -q "^error: --planning-iterations: 0 must be within \[1, 100000000\]" err.txt
expect 64 "too many planning iterations" -- "$bin" plan p2.csv --spacing uniform:1 --planning-iterations 100000001
printf 'x,y,z\n1,1,1\n0.05,2,0.05\n' > cone.csv
expect 3 "waypoint inside the cone" -- "$bin" plan cone.csv --spacing uniform:1
check "cone message" grep -q "inside the singular cone" err.txt
expect 0 "the same flown as it is" -- "$bin" plan cone.csv --spacing uniform:1 --planning off
printf 'x,y,z\n2.5,1,0\n0,1,3\n' > walled.csv
expect 4 "walled-off goal" -- "$bin" plan walled.csv --spacing uniform:1 --scene "$src/data/scenes/walled_goal.json" --planning-time 0.2 -o walled.json
check "no plan written for exit 4" test ! -e walled.json
# The iteration budget, not the clock, ends the search: the same refusal with the clock far off.
expect 4 "walled-off goal, iteration budget" -- "$bin" plan walled.csv --spacing uniform:1 --scene "$src/data/scenes/walled_goal.json" --planning-iterations 5000 --planning-time 600 -o walled.json
check "the budget named" grep -q "in 5000 iterations" err.txt
cp err.txt walled_err_a.txt
"$bin" plan walled.csv --spacing uniform:1 --scene "$src/data/scenes/walled_goal.json" --planning-iterations 5000 --planning-time 300 -o walled.json 2> walled_err_b.txt
check "the same refusal whatever the clock's guard" cmp -s walled_err_a.txt walled_err_b.txt
printf 'x,y,z\n-5,2.2,4\n5,2.2,4\n' > behind.csv
expect 0 "tether-only collision detoured" -- "$bin" plan behind.csv --spacing uniform:1 --scene "$src/data/scenes/tether_wall.json" -o behind.json
check "tether reason recorded" grep -q "tether sweeps through" behind.json

# A plan is input too: limits before flying (3), typos and disagreeing fields (65).
python3 -c "
import json; p = json.load(open('plan1.json')); w = p['waypoints'][-1]
w.update({'x': 0.0, 'y': 1.0, 'z': 100.0}); w.pop('length'); w.pop('elevation'); w.pop('azimuth')
json.dump(p, open('far_plan.json', 'w'))
p = json.load(open('plan1.json')); p['waypoints'][1]['acceptance_radis'] = p['waypoints'][1].pop('acceptance_radius')
json.dump(p, open('typo_plan.json', 'w'))
p = json.load(open('plan1.json')); p['waypoints'][1]['length'] += 0.5
json.dump(p, open('disagree_plan.json', 'w'))"
expect 3 "plan waypoint beyond the tether" -- "$bin" simulate far_plan.json --metrics mfar.json
check "names waypoint, value and limit" grep -q "waypoints\[.*\] (0, 1, 100): waypoint needs tether length 100 m > max_length 45 m" err.txt
check "nothing flown, nothing written" test ! -e mfar.json
expect 65 "typo in a plan key" -- "$bin" simulate typo_plan.json
check "typo named" grep -q 'unknown key "waypoints\[1\].acceptance_radis"' err.txt
expect 65 "redundant fields disagree" -- "$bin" simulate disagree_plan.json
check "disagreement named" grep -q "disagrees with the length" err.txt

# Flights judged against the scene on the ground truth (issue 9's box across the path).
printf '{"singular_cone_half_angle_deg": 12, "uav_radius": 0.2, "obstacles": [{"type": "box", "min": [-0.4, 0, 0.6], "max": [0.4, 1.8, 1.4]}]}' > box.json
printf 'x,y,z\n-1.5,1,1\n1.5,1,1\n' > boxpath.csv
# Unverified (--safety-trials 0), the RRTConnect detour keeps uav_radius from the box and no more:
# its flights hit it (issue 9's figures).
expect 0 "unverified plan round the box" -- "$bin" plan boxpath.csv --scene box.json --spacing uniform:0.5 --seed 1 --safety-trials 0 -o boxplan.json
check "unverified plan warns" grep -q "not verified in flight" err.txt
check "the plan carries its scene" python3 -c "import json; assert len(json.load(open('boxplan.json'))['scene']['obstacles']) == 1"
expect 0 "simulate against the plan's scene" -- "$bin" simulate boxplan.json --trials 20 --seed 5 --metrics mbox.json
check "collisions reported" python3 -c "
import json; d = json.load(open('mbox.json'))
c = [t for t in d['trials'] if t['status'] == 'collision']
assert d['aggregate']['collisions'] == len(c) > 0 and all('collision' in t and t['completed'] is False for t in c)
assert all('clearance' in t for t in d['trials'])"
check "summary names the collisions" grep -q "collided; clearance min UAV" err.txt
# Verified (the default): tracking margins, 200 flights, a safety block; its flights do not collide.
expect 0 "verified plan round the box" -- "$bin" plan boxpath.csv --scene box.json --spacing uniform:0.5 --seed 1 -o safeplan.json
check "safety block: 200 flights, 0 collisions, a margin" python3 -c "
import json; s = json.load(open('safeplan.json'))['safety']
assert s['trials'] == 200 and s['collisions'] == 0 and s['legs'][0]['margin_m'] > 0.2, s"
check "the summary line says it was verified" grep -q "200 safety flights, 0 collisions" err.txt
expect 0 "simulate the verified plan" -- "$bin" simulate safeplan.json --trials 200 --seed 5 --metrics msafe.json
check "no collisions in 200 flights" python3 -c "import json; assert json.load(open('msafe.json'))['aggregate']['collisions'] == 0"
expect 64 "--safety-trials out of range" -- "$bin" plan boxpath.csv --scene box.json --safety-trials -1 -o neg.json
check "safety-trials limit named" grep -q "safety-trials -1 must be within \[0, 100000\]" err.txt
# Tether contacts (issue 22): a goal behind a box, refused by default, planned round its edges with
# --tether-contact allow, the chain on the waypoints, flown in either plant.
printf '{"tether": {"max_length": 12}, "obstacles": [{"type": "box", "min": [-0.5, 0, 3], "max": [0.5, 3, 4]}]}' > wall_box.json
printf 'x,y,z\n2,2,3.5\n0,2,6\n' > behind_box.csv
expect 3 "a goal behind the box, contacts forbidden (the default)" -- "$bin" plan behind_box.csv --scene wall_box.json --spacing uniform:0.5
check "the refusal says how to allow contacts" grep -q "tether-contact allow" err.txt
expect 64 "bad --tether-contact" -- "$bin" plan behind_box.csv --scene wall_box.json --tether-contact maybe
expect 0 "a contact plan" -- "$bin" plan behind_box.csv --scene wall_box.json --tether-contact allow --spacing uniform:0.5 --seed 1 -o contact.json
check "the waypoints carry their chains, verified" python3 -c "
import json; p = json.load(open('contact.json'))
assert p['waypoints'][-1]['contacts'] and not p['waypoints'][0].get('contacts'), p['waypoints'][-1]
assert all(set(c) == {'edge', 'x', 'y', 'z'} for w in p['waypoints'] for c in w.get('contacts', []))
assert p['safety']['trials'] == 200 and p['safety']['collisions'] == 0"
expect 0 "the same contact plan again" -- "$bin" plan behind_box.csv --scene wall_box.json --tether-contact allow --spacing uniform:0.5 --seed 1 -o contact2.json
check "byte-identical contact plans" cmp contact.json contact2.json
expect 0 "simulate the contact plan" -- "$bin" simulate contact.json --trials 20 --seed 9 --metrics mcontact.json
check "its flights complete" python3 -c "import json; a = json.load(open('mcontact.json'))['aggregate']; assert a['collisions'] == 0 and a['completed'] == 1.0, a"
expect 0 "a contact plan in the dynamic plant" -- "$bin" simulate contact.json --trials 6 --seed 9 --plant "$src/data/plants/dynamic.json" --edge-friction 0.3 --metrics mcontactd.json
check "its dynamic flights complete" python3 -c "import json; a = json.load(open('mcontactd.json'))['aggregate']; assert a['collisions'] == 0 and a['completed'] == 1.0, a"
expect 64 "--edge-friction out of range" -- "$bin" simulate contact.json --plant "$src/data/plants/dynamic.json" --edge-friction 2.5
check "edge-friction limit named" grep -q "edge-friction 2.5 must be within \[0, 2\]" err.txt
expect 0 "a contact plan made for the dynamic plant" -- "$bin" plan behind_box.csv --scene wall_box.json --tether-contact allow --spacing uniform:0.5 --seed 1 --plant "$src/data/plants/dynamic.json" --safety-trials 40 -o contactd.json
expect 64 "a contact plan among other obstacles" -- "$bin" simulate contact.json --scene box.json
printf '{}' > empty_scene.json
expect 0 "simulate --scene overrides the plan's" -- "$bin" simulate boxplan.json --trials 3 --seed 5 --scene empty_scene.json --metrics mnone.json
check "no obstacles, no collisions" python3 -c "import json; assert json.load(open('mnone.json'))['aggregate']['collisions'] == 0"

# The ground is an obstacle for the UAV: a path 0.4 m up (within min_height 0.3) whose flights
# come down on it is refused (4), naming the ground, and nothing is written.
printf 'x,y,z\n2,0.4,-1.5\n2,0.4,1.5\n-1,0.4,2.5\n' > low.csv
expect 4 "a path too low for its flights" -- "$bin" plan low.csv -o low.json
check "the ground named" grep -q "touched the ground" err.txt
check "no plan written" test ! -e low.json
expect 0 "the same path unverified" -- "$bin" plan low.csv --safety-trials 0 -o lowu.json
expect 0 "simulate it" -- "$bin" simulate lowu.json --trials 100 --seed 3 --metrics mlow.json
check "its flights hit the ground" python3 -c "
import json; d = json.load(open('mlow.json'))
assert d['aggregate']['collisions'] > 0 and d['aggregate']['ground_clearance_min_m'] <= 0, d['aggregate']
assert any(t['status'] == 'collision' and t['collision']['obstacle'] == -2 for t in d['trials'])"

# Export for ground stations: the reel's place is required (64), plan files are checked as simulate
# checks them, output is whole or absent, and the same plan gives the same bytes.
R=(--reel-lat 47.3977 --reel-lon 8.5456 --reel-alt 488)
for f in qgc mavlink-csv geojson csv; do
  expect 0 "export $f" -- "$bin" export plan1.json --format $f "${R[@]}" -o "e1.$f"
  "$bin" export plan1.json --format $f "${R[@]}" -o "e2.$f" 2>/dev/null
  check "export $f byte-identical" cmp -s "e1.$f" "e2.$f"
done
check "qgc: a Plan whose waypoints keep the plan's" python3 -c "
import json; d = json.load(open('e1.qgc')); p = json.load(open('plan1.json'))
wp = [i for i in d['mission']['items'] if i['command'] == 16]
assert d['fileType'] == 'Plan' and len(wp) == len(p['waypoints']), (len(wp), len(p['waypoints']))
assert all(abs(i['params'][1] - w['acceptance_radius']) < 1e-12 for i, w in zip(wp, p['waypoints']))"
check "mavlink-csv header" bash -c "head -1 e1.mavlink-csv | grep -qx 'QGC WPL 110'"
expect 0 "export to stdout" -- "$bin" export plan1.json --format csv "${R[@]}"
check "stdout is the csv" bash -c "cmp -s out.txt e1.csv"
expect 64 "export without the reel's position" -- "$bin" export plan1.json --format qgc -o nopos.qgc
check "no file written without the reel" test ! -e nopos.qgc
expect 64 "export with a latitude out of range" -- "$bin" export plan1.json --format qgc --reel-lat 90.5 --reel-lon 0 --reel-alt 0
check "latitude limit named" grep -q "reel-lat 90.5 must be within \[-90, 90\]" err.txt
expect 64 "export an unknown format" -- "$bin" export plan1.json --format kml "${R[@]}"
expect 3 "export a plan with a waypoint beyond the tether" -- "$bin" export far_plan.json --format qgc "${R[@]}" -o far.qgc
check "no partial export" test ! -e far.qgc
expect 65 "export a plan with a typo" -- "$bin" export typo_plan.json --format qgc "${R[@]}"
expect 66 "export a missing plan" -- "$bin" export missing.json --format qgc "${R[@]}"
expect 73 "export over its own input" -- "$bin" export plan1.json --format qgc "${R[@]}" -o plan1.json

# The 3-D view page (docs/viewer.md; in a browser: tests/viewer/browser_test.sh).
expect 0 "view a plan and its flights" -- "$bin" view plan1.json --trajectory t1.csv --metrics m1.json -o v1.html
"$bin" view plan1.json --trajectory t1.csv --metrics m1.json -o v2.html 2>/dev/null
check "view byte-identical" cmp -s v1.html v2.html
check "view: one self-contained page" bash -c "grep -q 'id=\"tetherplan-data\"' v1.html && ! grep -q '<script src' v1.html"
expect 0 "view a plan alone" -- "$bin" view plan1.json -o v3.html
expect 0 "simulate --view" -- "$bin" simulate plan1.json --trials 3 --seed 5 --view v4.html
check "simulate --view wrote a page" test -s v4.html
expect 64 "view without -o" -- "$bin" view plan1.json --trajectory t1.csv
expect 66 "view a missing trajectory" -- "$bin" view plan1.json --trajectory missing.csv -o vm.html
check "no page for a missing trajectory" test ! -e vm.html
head -5 t1.csv >t_bad.csv
sed -n 5p t1.csv | awk -F, -v OFS=, '{$4 = "nan"; print}' >>t_bad.csv  # y of a sixth line
expect 65 "view a trajectory with a NaN" -- "$bin" view plan1.json --trajectory t_bad.csv -o vb.html
check "the NaN's line and column named" grep -q "t_bad.csv:6: y 'nan' is not a finite number" err.txt
check "no page for a bad trajectory" test ! -e vb.html
printf '{"trials": [{"trial": 0, "completed": true, "status": "lost"}]}\n' >m_bad.json
expect 65 "view bad metrics" -- "$bin" view plan1.json --metrics m_bad.json -o vb.html
expect 65 "view a malformed plan" -- "$bin" view typo_plan.json -o vb.html
expect 73 "view over its own input" -- "$bin" view plan1.json --trajectory t1.csv -o t1.csv
expect 73 "view into a missing directory" -- "$bin" view plan1.json -o no/such/dir/v.html
expect 64 "bench --view outside the paper suite" -- "$bin" bench --suite optimizer --view --out bv

# The benchmark suite writes its files; same seed, same results.
expect 0 "bench" -- "$bin" bench --suite paper --trials 2 --out b1 --quiet
"$bin" bench --suite paper --trials 2 --out b2 --quiet 2>/dev/null
check "bench results byte-identical" cmp -s b1/results.csv b2/results.csv
for f in results.csv results.json results.md top_view_path1_position.svg top_view_path2_position.svg \
         accuracy_path1.svg accuracy_path2.svg smoothness_path1.svg; do
  check "bench wrote $f" test -s "b1/$f"
done
expect 0 "bench --view" -- "$bin" bench --suite paper --trials 2 --out b3 --quiet --view
check "bench --view: a page per run" bash -c "test \$(ls b3/views/*.html | wc -l) -eq 30"
check "bench --view flies the same flights" cmp -s b1/results.csv b3/results.csv
check "bench covers 30 configurations x 2 trials" bash -c "test \$(tail -n +2 b1/results.csv | wc -l) -eq 60"
check "no progress bar off a terminal" bash -c "! grep -q '\[#' err.txt"
expect 64 "unknown suite" -- "$bin" bench --suite nope
expect 0 "optimizer suite" -- "$bin" bench --suite optimizer --trials 2 --out ob --quiet
check "optimizer suite: 8 missions x 4 plants" python3 -c "import json; assert json.load(open('ob/results.json'))['summary']['cells'] == 32"
expect 0 "bench in the dynamic plant" -- "$bin" bench --suite paper --trials 2 --plant dyn.json --out bd --quiet
check "dynamic bench names its plant" python3 -c "import json; assert json.load(open('bd/results.json'))['plant']['model'] == 'dynamic'"
check "dynamic bench flies other flights" bash -c "! cmp -s b1/results.csv bd/results.csv"
expect 65 "bench with a bad plant" -- "$bin" bench --suite paper --plant bad_plant.json --out bbad
check "nothing written for a bad plant" test ! -e bbad

# The calibration campaign (the plant-aware prediction model): shards merged give the bytes of
# one run; its errors are the contract's.
printf '{"calibration": "kinematic", "flights": 40, "seed": 5, "network": {"hidden": 4, "epochs": 2}}' > cal.json
expect 0 "calibrate" -- "$bin" calibrate cal.json -o model.json
check "the model records its campaign and command" python3 -c "
import json; m = json.load(open('model.json'))
assert m['made_by']['campaign']['flights'] == 40 and m['made_by']['command'] == 'tetherplan calibrate cal.json'"
expect 0 "calibrate shard 0/2" -- "$bin" calibrate cal.json --shard 0/2 -o s0.csv
expect 0 "calibrate shard 1/2" -- "$bin" calibrate cal.json --shard 1/2 -o s1.csv
expect 0 "calibrate --merge" -- "$bin" calibrate cal.json --merge s1.csv s0.csv -o merged.json
check "merged shards give the model of one run" cmp -s model.json merged.json
expect 0 "plan with a given model" -- "$bin" plan p1.csv --model model.json --planning off --safety-trials 20 -o pm.json --verbose
check "the given model predicted" grep -q "predicted by the plant-aware model (given, kinematic)" err.txt
expect 65 "plan with a model of the other physics" -- "$bin" plan p1.csv --model model.json --plant dyn.json --planning off
check "the model's physics named" grep -q "a kinematic model, but the plant is dynamic" err.txt
printf '{"calibration": "kinematic", "flights": 40, "sed": 5}' > cal_typo.json
expect 65 "calibrate: unknown key" -- "$bin" calibrate cal_typo.json -o cm2.json
check "no model for a bad campaign" test ! -e cm2.json
expect 66 "calibrate: missing campaign" -- "$bin" calibrate nope.json -o m3.json
expect 64 "calibrate: bad shard" -- "$bin" calibrate cal.json --shard 2/2 -o m4.csv
expect 64 "calibrate without -o" -- "$bin" calibrate cal.json
expect 65 "calibrate: a shard merged twice" -- "$bin" calibrate cal.json --merge s0.csv s0.csv -o m5.json
expect 73 "calibrate over its own campaign" -- "$bin" calibrate cal.json -o cal.json

echo "$passed passed, $failed failed"
[[ $failed -eq 0 ]]
