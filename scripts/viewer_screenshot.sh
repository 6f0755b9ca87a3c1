#!/usr/bin/env bash
# The README's screenshot of a view page (docs/viewer.md): a path straight through a box, planned
# round it by `tetherplan plan` (default options), flown 10 times by `simulate --view`, and
# photographed in headless Chromium by tests/viewer/browser_check.py.
# Usage: scripts/viewer_screenshot.sh [OUT.png]     (default docs/figures/viewer.png; after a build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/release/bin/tetherplan
out=${1:-$root/docs/figures/viewer.png}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '{"singular_cone_half_angle_deg": 12, "uav_radius": 0.2, "obstacles": [{"type": "box", "min": [-0.4, 0, 0.6], "max": [0.4, 1.8, 1.4]}]}\n' >"$work/scene.json"
printf 'x,y,z\n-1.5,1,1\n1.5,1,1\n' >"$work/path.csv"
"$bin" plan "$work/path.csv" --scene "$work/scene.json" --seed 1 -o "$work/plan.json"
"$bin" simulate "$work/plan.json" --trials 10 --seed 9 --view "$work/box.html"
/usr/bin/python3 "$root/tests/viewer/browser_check.py" "$work/box.html" --screenshot "$out"
echo "wrote $out"
