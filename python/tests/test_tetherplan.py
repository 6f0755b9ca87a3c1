"""The Python module against the command line and the paper's kinematics (run by CTest)."""
import json
import math
import os
import subprocess
import threading

import numpy as np
import pytest

import tetherplan

SRC = os.environ["TETHERPLAN_SOURCE_DIR"]
BIN = os.environ["TETHERPLAN_BIN"]
PATH1 = os.path.join(SRC, "data", "paths", "path1.csv")


def test_kinematics_round_trip_and_jacobian_against_finite_differences():
    rng = np.random.default_rng(3)
    for _ in range(200):
        q = (rng.uniform(0.5, 45), rng.uniform(0.05, 1.45), rng.uniform(-3.1, 3.1))
        p = tetherplan.to_cartesian(*q)
        assert p.shape == (3,)
        back = tetherplan.to_tether(p)
        assert np.allclose(back, q, atol=1e-9)
        j = tetherplan.jacobian(*q)
        h = 1e-6
        for k in range(3):
            dq = list(q)
            dq[k] += h
            plus = tetherplan.to_cartesian(*dq)
            dq[k] -= 2 * h
            minus = tetherplan.to_cartesian(*dq)
            assert np.allclose(j[:, k], (plus - minus) / (2 * h), atol=1e-6)


def test_kinematics_take_and_return_arrays_point_or_rows():
    rng = np.random.default_rng(5)
    points = np.column_stack([rng.uniform(-5, 5, 50), rng.uniform(0.2, 5, 50), rng.uniform(-5, 5, 50)])
    # The round trip a newcomer writes first, for one point and for N.
    assert np.allclose(tetherplan.to_cartesian(tetherplan.to_tether(points[0])), points[0], atol=1e-12)
    states = tetherplan.to_tether(points)
    assert states.shape == (50, 3)
    assert np.allclose(tetherplan.to_cartesian(states), points, atol=1e-12)
    # Row by row, the same numbers as the one-point form, and as the three-float form.
    for p, q in zip(points, states):
        assert np.array_equal(tetherplan.to_tether(p), q)
        assert np.array_equal(tetherplan.to_cartesian(q), tetherplan.to_cartesian(*q))
    assert tetherplan.to_tether([1.0, 2.0, 3.0]).shape == (3,)
    j = tetherplan.jacobian(states)
    assert j.shape == (50, 3, 3)
    for k in (0, 17, 49):
        assert np.array_equal(j[k], tetherplan.jacobian(*states[k]))
    assert tetherplan.jacobian(states[3]).shape == (3, 3)
    assert tetherplan.to_tether(np.zeros((0, 3))).shape == (0, 3)
    # Wrong shapes and non-finite rows are errors that say what a row must be.
    for bad in (np.zeros((4, 2)), np.zeros(4), np.zeros((2, 3, 3))):
        with pytest.raises(tetherplan.Error, match="one row"):
            tetherplan.to_tether(bad)
    with pytest.raises(tetherplan.Error, match="row 1 is not finite"):
        tetherplan.to_cartesian(np.array([[1.0, 0.5, 0.0], [np.nan, 0.5, 0.0]]))


def test_plan_from_an_array_is_the_command_lines_plan(tmp_path):
    corners = np.loadtxt(PATH1, delimiter=",", comments="#", skiprows=2)
    plan = tetherplan.plan(corners, spacing="uniform:1", seed=2, safety_trials=0)
    assert len(plan) == plan.waypoints.shape[0] > 2
    assert plan.waypoints.shape[1] == 3
    assert set(plan.modes) <= {"position", "velocity"}
    assert any("not verified" in w for w in plan.warnings)
    out = tmp_path / "p.json"
    subprocess.run([BIN, "plan", PATH1, "--spacing", "uniform:1", "--seed", "2", "--safety-trials", "0",
                    "-o", str(out)], check=True, capture_output=True)
    # The CLI names its source file; the array has none: the rest is the same plan.
    cli = json.loads(out.read_text())
    ours = json.loads(plan.to_json())
    assert cli["waypoints"] == ours["waypoints"]
    assert cli["reference"] == ours["reference"]
    # From a file name, the same bytes as the command line.
    assert tetherplan.plan(PATH1, spacing="uniform:1", seed=2, safety_trials=0).to_json() == out.read_text()


def test_simulate_flies_the_same_flights_as_the_command_line(tmp_path):
    plan_file = tmp_path / "p.json"
    subprocess.run([BIN, "plan", PATH1, "--spacing", "uniform:0.5", "--seed", "1", "-o", str(plan_file)],
                   check=True, capture_output=True)
    metrics_file = tmp_path / "m.json"
    subprocess.run([BIN, "simulate", str(plan_file), "--trials", "8", "--seed", "4", "--metrics",
                    str(metrics_file)], check=True, capture_output=True)
    cli = json.loads(metrics_file.read_text())
    result = tetherplan.simulate(tetherplan.Plan.load(str(plan_file)), trials=8, seed=4)
    assert len(result["trials"]) == 8
    for ours, theirs in zip(result["trials"], cli["trials"]):
        assert ours["status"] == theirs["status"]
        assert ours["cross_track_error_mean_m"] == pytest.approx(theirs["cross_track_error_mean_m"], abs=1e-12)
        assert ours["time_s"] == pytest.approx(theirs["time_s"], abs=1e-12)
    traj = result["trajectories"][0]
    assert traj.shape[1] == 4 and traj.shape[0] > 100
    assert np.all(np.diff(traj[:, 0]) > 0)
    assert result["sensed"][0].shape == traj.shape
    # metrics() of the ground truth against the reference is the trial's own.
    m = tetherplan.metrics(traj[:, 1:], tetherplan.Plan.load(str(plan_file)).reference)
    assert m["cross_track_error_mean_m"] == pytest.approx(result["trials"][0]["cross_track_error_mean_m"], abs=1e-12)


def test_simulate_in_the_dynamic_plant_is_the_command_lines_too(tmp_path):
    plan_file = tmp_path / "p.json"
    subprocess.run([BIN, "plan", PATH1, "--spacing", "uniform:1", "--seed", "1", "-o", str(plan_file)],
                   check=True, capture_output=True)
    plant = os.path.join(SRC, "data", "plants", "dynamic.json")
    metrics_file = tmp_path / "m.json"
    subprocess.run([BIN, "simulate", str(plan_file), "--trials", "4", "--seed", "2", "--plant", plant,
                    "--metrics", str(metrics_file)], check=True, capture_output=True)
    cli = json.loads(metrics_file.read_text())
    plan = tetherplan.Plan.load(str(plan_file))
    dynamic = tetherplan.simulate(plan, trials=4, seed=2, plant=plant)
    kinematic = tetherplan.simulate(plan, trials=4, seed=2)
    for ours, theirs, other in zip(dynamic["trials"], cli["trials"], kinematic["trials"]):
        assert ours["cross_track_error_mean_m"] == pytest.approx(theirs["cross_track_error_mean_m"], abs=1e-12)
        assert ours["cross_track_error_mean_m"] != other["cross_track_error_mean_m"]


def test_errors_carry_the_contracts_exit_code(tmp_path):
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.plan(np.array([[1.0, 1.0, 1.0], [math.nan, 1.0, 1.0]]))
    assert e.value.exit_code == 65 and "row 1" in str(e.value)
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.plan(np.array([[1.0, 1.0, 1.0], [0.0, 1.0, 52.3]]), spacing="uniform:1", safety_trials=0)
    assert e.value.exit_code == 3 and "max_length" in str(e.value)
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.plan(str(tmp_path / "missing.csv"))
    assert e.value.exit_code == 66
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.plan(PATH1, controller="fast")
    assert e.value.exit_code == 64
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.Plan.from_json('{"waypoints": [{"x": 1, "y": 1, "z": 1, "acceptance_radis": 0.4}]}')
    assert e.value.exit_code == 65
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.plan(np.zeros((3, 2)))
    assert e.value.exit_code == 65


def test_the_gil_is_released_while_flying():
    plan = tetherplan.plan(PATH1, spacing="uniform:1", safety_trials=0)
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=tick)
    t.start()
    tetherplan.simulate(plan, trials=400, seed=1, trajectories=False)
    done.set()
    t.join()
    assert len(ticks) > 5  # the other thread ran while the flights did


def test_campaigns_shard_resume_merge_and_replay_to_the_command_lines_bytes(tmp_path):
    whole = tmp_path / "cli"
    subprocess.run([BIN, "bench", "--campaign", "paper", "--flights", "30", "--out", str(whole), "--quiet"],
                   check=True, capture_output=True)
    a = tetherplan.run_campaign("paper", str(tmp_path / "s0"), shard="0/2", flights=30)
    b = tetherplan.run_campaign("paper", str(tmp_path / "s1"), shard="1/2", flights=30)
    assert a["flights"] + b["flights"] == 30 and a["resumed"] == 0
    merged = tetherplan.merge_campaign([str(tmp_path / "s0"), str(tmp_path / "s1")], str(tmp_path / "m"))
    assert merged["flights"] == 30
    for f in ["campaign.json", "manifest.json", "flights.csv", "summary.json", "summary.md"]:
        assert (tmp_path / "m" / f).read_bytes() == (whole / f).read_bytes(), f
    assert merged["summary"] == (whole / "summary.md").read_text()
    # A shard interrupted after four rows (and a line cut short) resumes to its bytes.
    done = (tmp_path / "s0" / "flights.csv").read_text().splitlines(keepends=True)
    cut = tmp_path / "cut"
    cut.mkdir()
    (cut / "manifest.json").write_bytes((tmp_path / "s0" / "manifest.json").read_bytes())
    (cut / "flights.partial.csv").write_text("".join(done[1:5]) + done[5][:9])
    r = tetherplan.run_campaign("paper", str(cut), shard="0/2", flights=30, resume=True)
    assert r["resumed"] == 4 and not r["already_finished"]
    assert (cut / "flights.csv").read_bytes() == (tmp_path / "s0" / "flights.csv").read_bytes()
    assert tetherplan.run_campaign("paper", str(cut), shard="0/2", flights=30, resume=True)["already_finished"]
    # The recorded flight flown again.
    replayed = tetherplan.replay_flight(str(whole / "flights.csv"), 3)
    assert replayed["row"] + "\n" in (whole / "flights.csv").read_text()
    assert replayed["planned"] and replayed["trajectory"].shape[1] == 4 and len(replayed["plan"]) > 1
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.run_campaign("paper", str(tmp_path / "x"), shard="2/2")
    assert e.value.exit_code == 64
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.run_campaign("paper", str(cut), shard="1/2", flights=30, resume=True)
    assert e.value.exit_code == 65 and "manifest.json" in str(e.value)
    with pytest.raises(tetherplan.Error) as e:
        tetherplan.merge_campaign([str(tmp_path / "s0")], str(tmp_path / "y"))
    assert e.value.exit_code == 65
