"""docs/api.md's five steps in Python, run by the test suite: read a path, plan it in a scene,
check the result, simulate and read the metrics, export.

Usage: python3 mission_planner.py PATH.csv SCENE.json TETHERPLAN_BINARY OUT_DIR
"""
import os
import subprocess
import sys

import numpy as np

import tetherplan


def main(path_file, scene_file, binary, out_dir):
    # [step 1: read a path]
    corners = np.loadtxt(path_file, delimiter=",", comments="#", skiprows=2)  # N x 3, reel frame, m
    # [end]

    # [step 2: plan]
    try:
        plan = tetherplan.plan(corners, scene=scene_file, spacing="optimized", seed=1, safety_trials=200)
    except tetherplan.Error as e:  # e.exit_code is the command line's: 3 infeasible, 4 no safe plan, ...
        print(f"error: {e} (exit {e.exit_code})", file=sys.stderr)
        return e.exit_code
    # [end]

    # [step 3: check the result]
    for w in plan.warnings:
        print("warning:", w, file=sys.stderr)
    print(f"{len(plan)} waypoints; modes {sorted(set(plan.modes))}; first waypoint {plan.waypoints[0]}")
    # [end]

    # [step 4: simulate and read the metrics]
    result = tetherplan.simulate(plan, trials=20, seed=7)  # the same flights as `simulate --seed 7`
    done = sum(t["completed"] for t in result["trials"])
    collided = sum(t["collided"] for t in result["trials"])
    truth = result["trajectories"][0]  # T x 4: t, x, y, z (ground truth)
    m = tetherplan.metrics(truth[:, 1:], plan.reference)
    print(f"{done} of 20 completed, {collided} collided; trial 0 cross-track error {m['cross_track_error_mean_m']:.3f} m")
    # [end]

    # [step 5: export]
    plan_file = os.path.join(out_dir, "plan.json")
    plan.save(plan_file)
    subprocess.run([binary, "export", plan_file, "--format", "qgc", "--reel-lat", "47.397742", "--reel-lon",
                    "8.545594", "--reel-alt", "488", "-o", os.path.join(out_dir, "mission.plan")], check=True)
    # [end]
    return 0 if done == 20 and collided == 0 else 1


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:5]))
