"""Trackers in the Python package: `fractrack.run` of a `[tracker]` scenario (the lagged
unicycle's tracker run and the full robot's), and `fractrack.trackers.Tracker` stepped from
Python, checked against the simulator's executor bit for bit."""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import fractrack
from fractrack import trackers

TRACKER_COLUMNS = ["t", "x", "y", "yaw", "v", "w", "cmd_v", "cmd_w", "cte"]
PATH_METRICS = [
    "rms_cte",
    "max_cte",
    "time",
    "success",
    "final_xy_error",
    "final_yaw_error",
    "start_overshoot",
    "goal_overshoot",
    "goal_rotation_reversals",
]


def _cli(root):
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    for exe in (target / "release" / "fractrack", target / "debug" / "fractrack"):
        if exe.exists():
            return exe
    pytest.skip("no fractrack binary built")


def lagged(kind, preset="d0.25_tau0.20", path="s_curve", **keys):
    return {
        "robot": {"model": "lagged-unicycle", "response": {"preset": preset}},
        "trajectory": {"kind": path},
        "tracker": {"kind": kind, **keys},
        "limits": {"v_max": 0.5, "omega_max": 1.5, "a_max": 2.5, "alpha_max": 3.2},
        "disturbances": {"seed": 3},
    }


def test_a_lagged_unicycle_run_has_the_tracker_columns_and_path_metrics():
    r = fractrack.run(lagged("rpp"))
    assert list(r.timeseries) == TRACKER_COLUMNS
    assert r.units["cmd_w"] == "rad/s" and r.units["cte"] == "m"
    assert list(r.metrics) == PATH_METRICS
    assert r.metrics["success"] == 1.0, r.metrics
    assert 0.0 <= r.metrics["rms_cte"] <= r.metrics["max_cte"] < 0.5
    assert r.trajectory == "s_curve" and r.controller == "rpp" and r.incomplete is None
    assert r.scenario["simulation"]["protocol"] == "path"
    t = r.timeseries["t"]
    assert t[0] == 0.0 and np.all(np.diff(t) > 0)
    # the filled-in scenario runs again to the same result
    again = fractrack.run(r.scenario)
    for k in TRACKER_COLUMNS:
        np.testing.assert_array_equal(again.timeseries[k], r.timeseries[k], err_msg=k)
    assert again.metrics == r.metrics


def test_a_duration_protocol_run_has_no_path_metrics():
    s = lagged("pure-pursuit")
    s["simulation"] = {"protocol": "duration", "duration": 1.0}
    r = fractrack.run(s)
    assert len(r.timeseries["t"]) == 21 and r.metrics == {}


def test_the_lagged_unicycle_run_equals_the_cli(tmp_path, root):
    exe = _cli(root)
    scenario = root / "scenarios" / "trackers" / "s-curve-lyapunov-legged.toml"
    subprocess.run([str(exe), "run", str(scenario), "--out", str(tmp_path / "o")], check=True, capture_output=True)
    r = fractrack.run(scenario)
    lines = (tmp_path / "o" / "timeseries.csv").read_text().splitlines()
    assert lines[0].split(",") == list(r.timeseries)
    cols = np.array([line.split(",") for line in lines[1:]], dtype=float).T
    for name, col in zip(TRACKER_COLUMNS, cols):
        np.testing.assert_array_equal(col, r.timeseries[name], err_msg=name)
    m = json.loads((tmp_path / "o" / "metrics.json").read_text())
    for key in PATH_METRICS:
        assert m[key] == r.metrics[key], key
    assert m["runs"][0]["controller"] == r.controller == "lyapunov"


def test_a_tracker_on_the_full_robot_runs_as_the_cli_runs_it(tmp_path, root):
    s = {
        "trajectory": {"kind": "circle"},
        "controller": {"kind": "pid"},
        "tracker": {"kind": "pure-pursuit"},
        # the duration protocol: a tracker's default is now the path protocol (stop at the
        # goal, then settle 2 s), which would run this circle to its end
        "simulation": {"duration": 1.0, "output_every": 10, "protocol": "duration"},
    }
    r = fractrack.run(s)
    assert "tau_r" in r.timeseries and len(r.timeseries["t"]) == 101
    assert len(r.metrics) == 13 and r.incomplete is None
    assert r.trajectory == "circle"
    # the robot moves off under the tracker's command
    assert r.timeseries["v"][-1] > 0.1
    p = tmp_path / "s.toml"
    p.write_text(r.scenario_toml)
    subprocess.run([str(_cli(root)), "run", str(p), "--out", str(tmp_path / "o")], check=True, capture_output=True)
    lines = (tmp_path / "o" / "timeseries.csv").read_text().splitlines()
    assert lines[0].split(",") == list(r.timeseries)
    cols = np.array([line.split(",") for line in lines[1:]], dtype=float).T
    for name, col in zip(lines[0].split(","), cols):
        np.testing.assert_array_equal(col, r.timeseries[name], err_msg=name)
    m = json.loads((tmp_path / "o" / "metrics.json").read_text())["runs"][0]["metrics"]
    assert m == r.metrics


def _replay(tracker, r):
    """Steps `tracker` over the tracking rows of the run `r` (t = k · period; the settling
    rows after the goal command 0 without the tracker); returns how many it checked."""
    ts = r.timeseries
    n = 0
    for k, t in enumerate(ts["t"]):
        if t != k * 0.05:
            break
        v, w = tracker.command(t, (ts["x"][k], ts["y"][k], ts["yaw"][k]), (ts["v"][k], ts["w"][k]))
        assert (v, w) == (ts["cmd_v"][k], ts["cmd_w"][k]), (k, t)
        # bit for bit, not only equal as floats (-0.0 == 0.0)
        assert math.copysign(1.0, v) == math.copysign(1.0, ts["cmd_v"][k]), (k, t)
        n += 1
    return n


@pytest.mark.parametrize("kind", trackers.KINDS)
def test_a_tracker_stepped_from_python_reproduces_the_run_commands(kind):
    s = lagged(kind)
    r = fractrack.run(s)
    p = trackers.scenario_path(s)
    tr = trackers.Tracker(kind, period=0.05, speed=0.5, limits=s["limits"], seed=3, response=s["robot"]["response"])
    tr.path(p["x"], p["y"], p["phi"], goal=p["goal"])
    n = _replay(tr, r)
    rows = len(r.timeseries["t"])
    assert n > 50, n
    if r.metrics["success"] == 1.0:
        # 40 settling rows of zero command after the goal
        assert rows - n == 40
        assert np.all(r.timeseries["cmd_v"][n:] == 0.0)
    # reset(): the same commands again
    tr.reset()
    assert _replay(tr, r) == n
    # path() starts afresh too
    tr.path(p["x"], p["y"], p["phi"], goal=p["goal"])
    assert _replay(tr, r) == n


def test_params_reach_the_tracker():
    s = lagged("lyapunov", kx=3.0, ky=20.0)
    r = fractrack.run(s)
    p = trackers.scenario_path(s)
    tr = trackers.Tracker("lyapunov", {"kx": 3.0, "ky": 20.0}, limits=s["limits"], seed=3, response={"preset": "d0.25_tau0.20"})
    tr.path(p["x"], p["y"], p["phi"])  # the s_curve's goal is its last pose
    assert _replay(tr, r) > 50
    default = trackers.Tracker("lyapunov", limits=s["limits"], response={"preset": "d0.25_tau0.20"})
    default.path(p["x"], p["y"], p["phi"])
    with pytest.raises(AssertionError):
        _replay(default, r)


def test_a_straight_path_from_numpy():
    xs = np.linspace(0.0, 2.0, 41)
    tr = trackers.Tracker("pure-pursuit", limits={"v_max": 0.4})
    tr.path(xs, np.zeros_like(xs), np.zeros_like(xs))
    v, w = tr.command(0.0, (0.0, 0.1, 0.0), (0.0, 0.0))
    # towards the path (to the right, ω < 0) and within v_max
    assert 0.0 < v <= 0.4 and w < 0.0
    assert tr.kind == "pure-pursuit" and "pure-pursuit" in repr(tr)
    x, y, phi, goal = tr.path_poses
    np.testing.assert_array_equal(x, xs)
    assert goal == (2.0, 0.0, 0.0)


def test_errors_name_the_key_and_value():
    with pytest.raises(fractrack.ScenarioError, match="spiral"):
        trackers.Tracker("spiral")
    with pytest.raises(fractrack.ScenarioError, match="kx") as e:
        trackers.Tracker("lyapunov", {"kx": -1.0})
    assert "-1" in str(e.value)
    with pytest.raises(fractrack.ScenarioError, match="lookahead"):
        trackers.Tracker("rpp", {"lookahead": 1.0})
    with pytest.raises(fractrack.ScenarioError, match="tracker.period"):
        trackers.Tracker("lqr", period=0.0)
    with pytest.raises(fractrack.ScenarioError, match="v_max"):
        trackers.Tracker("lqr", limits={"v_max": -1.0})
    with pytest.raises(fractrack.ScenarioError, match="preset"):
        trackers.Tracker("mppi", response={"preset": "slow"})
    with pytest.raises(fractrack.ArgumentError, match="params.period"):
        trackers.Tracker("lqr", {"period": 0.1})
    tr = trackers.Tracker("lyapunov")
    with pytest.raises(fractrack.ArgumentError, match="path"):
        tr.command(0.0, (0.0, 0.0, 0.0), (0.0, 0.0))
    with pytest.raises(fractrack.ArgumentError, match="ys"):
        tr.path([0.0, 1.0], [0.0], [0.0, 0.0])
    with pytest.raises(fractrack.ScenarioError, match="path"):
        tr.path([0.0], [0.0], [0.0])
    tr.path([0.0, 1.0], [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(fractrack.ArgumentError, match="pose.y = NaN"):
        tr.command(0.0, (0.0, float("nan"), 0.0), (0.0, 0.0))
    # a scenario that is not a lagged-unicycle tracker run has no tracker path
    with pytest.raises(fractrack.ScenarioError, match="lagged"):
        trackers.scenario_path({"trajectory": {"kind": "line"}, "controller": {"kind": "pid"}})
