#!/usr/bin/env bash
# The view page in Debian's Chromium (headless), end to end from the command line: plans made and
# flown by tetherplan, pages written by `simulate --view` and `view`, each opened from file:// and
# checked by browser_check.py (no console error, no request, the scene's objects counted in the
# page, the slider, the pixels).  The expected counts come from the plan and metrics files.
# Usage: browser_test.sh TETHERPLAN SOURCE_DIR       Exit 77 (skipped) without Chromium.
set -uo pipefail
bin=$1 src=$2
check=(/usr/bin/python3 "$src/tests/viewer/browser_check.py")
if [[ ! -x /usr/bin/chromium ]]; then
  echo "skip: /usr/bin/chromium is not installed (scripts/deps.sh --test installs Debian's chromium)"
  exit 77
fi
if ! /usr/bin/python3 -c 'import websocket' 2>/dev/null; then
  echo "skip: python3-websocket is not installed (scripts/deps.sh --test installs it)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failed=0
pass() { echo "ok: $1"; }
fail() { echo "FAIL: $1"; failed=1; }
count() {  # count FILE PYTHON-EXPRESSION-ON-d
  /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$1"
}
browse() {  # browse NAME PAGE PLAN METRICS TRAJECTORY [extra args]
  local name=$1 page=$2 plan=$3 metrics=$4 trajectory=$5
  shift 5
  local waypoints obstacles trials incomplete
  waypoints=$(count "$plan" 'len(d["waypoints"])')
  obstacles=$(count "$plan" 'len(d.get("scene", {}).get("obstacles", []))')
  trials=$(count "$metrics" 'len(d["trials"])')
  incomplete=$(count "$metrics" 'sum(1 for t in d["trials"] if not t["completed"])')
  if "${check[@]}" "$page" --expect "waypoint=$waypoints" --expect "acceptance=$waypoints" \
    --expect "obstacle=$obstacles" --expect "trial=$trials" --expect "incomplete=$incomplete" \
    --expect reference=1 --expect singular-cone=1 --expect length-limit=2 --expect reel=1 \
    --trajectory "$trajectory" "$@" >"$work/$name.out" 2>"$work/$name.err"; then
    pass "$name: $waypoints waypoints, $obstacles obstacles, $trials trials ($incomplete incomplete) $(cat "$work/$name.out")"
  else
    fail "$name: $(cat "$work/$name.out") $(tail -5 "$work/$name.err")"
  fi
}

# 1. The paper's path 1, composite, five trials, written by simulate --view.
"$bin" plan "$src/data/paths/path1.csv" --spacing uniform:0.5 --seed 1 -o "$work/p1.json" 2>/dev/null
"$bin" simulate "$work/p1.json" --trials 5 --seed 3 --trajectory "$work/p1.csv" --metrics "$work/p1m.json" \
  --view "$work/p1.html" 2>/dev/null
browse "path 1 (simulate --view)" "$work/p1.html" "$work/p1.json" "$work/p1m.json" "$work/p1.csv"

# 2. The same flights through `tetherplan view` with --metrics: the same page but its title.
"$bin" view "$work/p1.json" --trajectory "$work/p1.csv" --metrics "$work/p1m.json" -o "$work/p1v.html" 2>/dev/null
browse "path 1 (view)" "$work/p1v.html" "$work/p1.json" "$work/p1m.json" "$work/p1.csv"

# 3. Obstacles: a box across the path and a cylinder, in the plan's scene.
printf '{"singular_cone_half_angle_deg": 12, "uav_radius": 0.2, "obstacles": [{"type": "box", "min": [-0.4, 0, 0.6], "max": [0.4, 1.8, 1.4]}, {"type": "cylinder", "base": [-2.5, 0, -1.5], "radius": 0.3, "height": 2.5}]}\n' >"$work/scene.json"
printf 'x,y,z\n-1.5,1,1\n1.5,1,1\n' >"$work/box.csv"
"$bin" plan "$work/box.csv" --scene "$work/scene.json" --spacing uniform:0.5 --seed 1 -o "$work/box.json" 2>/dev/null
"$bin" simulate "$work/box.json" --trials 6 --seed 2 --trajectory "$work/boxt.csv" --metrics "$work/boxm.json" \
  --view "$work/box.html" 2>/dev/null
browse "a box and a cylinder" "$work/box.html" "$work/box.json" "$work/boxm.json" "$work/boxt.csv"

# 4. Trials that do not complete: velocity control straight over the reel (the apex trap, about one
# flight in four: 24 trials leave all complete with probability ~0.1 %).
"$bin" plan "$src/data/paths/path2.csv" --planning off --controller velocity --spacing uniform:0.5 \
  -o "$work/p2.json" 2>/dev/null
"$bin" simulate "$work/p2.json" --trials 24 --seed 1 --trajectory "$work/p2.csv" --metrics "$work/p2m.json" \
  --view "$work/p2.html" 2>/dev/null
n=$(count "$work/p2m.json" 'sum(1 for t in d["trials"] if not t["completed"])')
[[ $n -gt 0 ]] && pass "path 2 over the reel: $n of 24 trials did not complete" || fail "path 2 over the reel: every trial completed; the incomplete markers are untested"
browse "stuck trials" "$work/p2.html" "$work/p2.json" "$work/p2m.json" "$work/p2.csv"

# 5. A large flight: 100 trials at 120 Hz, decimated; under 10 MB; still loads and renders.
"$bin" simulate "$work/p1.json" --trials 100 --seed 5 --trajectory "$work/big.csv" --metrics "$work/bigm.json" \
  --view "$work/big.html" 2>"$work/big.err"
size=$(stat -c %s "$work/big.html")
rows=$(($(wc -l <"$work/big.csv") - 1))
[[ $size -lt 10000000 ]] && pass "100 trials ($rows samples at 120 Hz): the page is $size bytes ($(grep -o '1 in [0-9]* of [0-9]* samples drawn' "$work/big.err"))" ||
  fail "100 trials: the page is $size bytes (limit 10 MB)"
browse "100 trials" "$work/big.html" "$work/p1.json" "$work/bigm.json" "$work/big.csv" --timing

# 6. A plan alone: no flights, nothing to slide, still a scene.
"$bin" view "$work/box.json" -o "$work/plan_only.html" 2>/dev/null
if "${check[@]}" "$work/plan_only.html" --expect trial=0 --expect obstacle=2 --expect "waypoint=$(count "$work/box.json" 'len(d["waypoints"])')" \
  >"$work/po.out" 2>&1; then pass "a plan alone"; else fail "a plan alone: $(cat "$work/po.out")"; fi

# 7. A contact plan (issue 22): a goal behind a box, the tether round its edge; the contact points
# drawn, the planned tether where its chain changes, every flight's tether through its contact.
printf '{"tether": {"max_length": 12}, "obstacles": [{"type": "box", "min": [-0.5, 0, 3], "max": [0.5, 3, 4]}]}\n' >"$work/wall.json"
printf 'x,y,z\n2,2,3.5\n0,2,6\n' >"$work/behind.csv"
"$bin" plan "$work/behind.csv" --scene "$work/wall.json" --tether-contact allow --spacing uniform:0.5 --seed 1 \
  --safety-trials 0 -o "$work/wrap.json" 2>/dev/null
"$bin" simulate "$work/wrap.json" --trials 4 --seed 2 --trajectory "$work/wrapt.csv" --metrics "$work/wrapm.json" \
  --view "$work/wrap.html" 2>/dev/null
contacts=$(count "$work/wrap.json" 'sum(len(w.get("contacts", [])) for w in d["waypoints"])')
changes=$(count "$work/wrap.json" 'sum(1 for i, w in enumerate(d["waypoints"]) if w.get("contacts") and (i + 1 == len(d["waypoints"]) or len(d["waypoints"][i + 1].get("contacts", [])) != len(w["contacts"])))')
edges=$(count "$work/wrap.json" 'len({c["edge"] for w in d["waypoints"] for c in w.get("contacts", [])})')
browse "a contact plan (simulate --view)" "$work/wrap.html" "$work/wrap.json" "$work/wrapm.json" "$work/wrapt.csv" \
  --expect "contact=$contacts" --expect "planned-tether=$changes" --expect "contact-edge=$edges" --wrapped
# The same flights read back from the trajectory alone: the chain replayed, judged wrapped.
"$bin" view "$work/wrap.json" --trajectory "$work/wrapt.csv" -o "$work/wrapv.html" 2>/dev/null
browse "a contact plan (view, trajectory alone)" "$work/wrapv.html" "$work/wrap.json" "$work/wrapm.json" "$work/wrapt.csv" \
  --expect "contact=$contacts" --expect "planned-tether=$changes" --expect "contact-edge=$edges" --wrapped

exit $failed
