"""The closed-loop walk from Python, mirroring tests/walking/test_closed_loop.cpp and
test_walk_cli.cpp: the same scenario walked from Python and by `zmpc walk` gives the same
columns, a walk reaches the end with every QP solved (checked from the columns), and a
scenario can be read from YAML, from a dict or changed in code."""

import csv
import json
import subprocess

import numpy as np
import pytest

from zmpc import walking
import zmpc
from conftest import SCENARIOS

STRAIGHT = {
    "name": "straight",
    "robot": {"com_height": 0.8, "mass": 40, "foot": {"length": 0.2, "width": 0.1},
              "safety_margin": 0.01},
    "footsteps": {"steps": 10, "step_length": 0.2, "step_width": 0.2, "first_swing": "left"},
    "timing": {"single_support": 0.7, "double_support": 0.1, "initial_double_support": 1.0,
               "final_double_support": 3.0},
    "control_period": 0.02,
    "preview": {"samples": 75, "period": 0.02, "sampling": "uniform"},
    "weights": {"zmp": 2000, "velocity": 150, "acceleration": 0.02, "jerk": 1},
    "solver": {"name": "as", "mode": "exact", "hot_start": True},
}  # examples/straight.yaml as a dict

TIMES = {"time_us"}  # columns that differ from run to run


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, rows = rows[0], rows[1:]
    return {name: [r[i] for r in rows] for i, name in enumerate(header)}


def assert_same_columns(python, cli_csv, skip=()):
    assert list(python) == list(cli_csv)
    for name, values in cli_csv.items():
        if name in skip:
            continue
        got = python[name]
        assert len(got) == len(values), name
        if got.dtype.kind == "U":
            assert list(got) == values, name
        else:  # the CSV writes the shortest round-trip form: parsing gives the same double
            np.testing.assert_array_equal(got, np.array(values, dtype=float), err_msg=name)


@pytest.mark.parametrize("name", ["straight", "turning", "variable_height"])
def test_walk_gives_the_outputs_of_the_cli(cli, tmp_path, name):
    path = str(SCENARIOS / f"{name}.yaml")
    run = subprocess.run([cli, "walk", path, "--out", str(tmp_path), "--no-plots", "--quiet"],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    walk = walking.simulate(walking.load_scenario(path))
    assert_same_columns(walk["trajectory"], read_csv(tmp_path / "trajectory.csv"))
    assert_same_columns(walk["footsteps"], read_csv(tmp_path / "footsteps.csv"))
    assert_same_columns(walk["solver"], read_csv(tmp_path / "solver.csv"), skip=TIMES)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert set(walk["summary"]) == set(summary)
    for key in summary:
        if key != "solve_time_us":
            assert walk["summary"][key] == summary[key], key
    assert list(walk["trajectory"]) == walking.TRAJECTORY_COLUMNS


def check_walk(walk, dt):
    """Every QP solved and applied, and the columns consistent with the model."""
    s = walk["summary"]
    assert s["finished_plan"] and not s["fell"] and s["at_rest"]
    assert s["qps"] == s["solved"] == len(walk["solver"]["t"]) and s["failures"] == 0
    q = walk["solver"]
    assert np.all(q["status"] == "solved") and np.all(q["applied"] == "solution")
    assert np.all(q["kkt_relative"] < 1e-9) and np.all(q["bound_violation"] < 1e-9)
    tr = walk["trajectory"]
    n = len(tr["t"])
    assert n == s["qps"] + 1
    np.testing.assert_allclose(np.diff(tr["t"]), dt, rtol=0, atol=1e-12)
    # The ZMP of the record is c - (c^z / g) cddot (eq. 1.1) ...
    h = tr["com_z"] / zmpc.GRAVITY
    np.testing.assert_allclose(tr["zmp_x"], tr["com_x"] - h * tr["com_ax"], atol=1e-12)
    np.testing.assert_allclose(tr["zmp_y"], tr["com_y"] - h * tr["com_ay"], atol=1e-12)
    # ... inside the support rectangle in force (bounds along its axes, safety margin in).
    c, s_ = np.cos(tr["support_theta"]), np.sin(tr["support_theta"])
    dx, dy = tr["zmp_x"] - tr["support_x"], tr["zmp_y"] - tr["support_y"]
    lx, ly = c * dx + s_ * dy, -s_ * dx + c * dy
    tol = 1e-6  # the QP's first sample lies one preview period ahead of the next tick
    assert np.all(lx >= tr["support_min_x"] - tol) and np.all(lx <= tr["support_max_x"] + tol)
    assert np.all(ly >= tr["support_min_y"] - tol) and np.all(ly <= tr["support_max_y"] + tol)
    # The CoM follows the applied jerk exactly over each control period (no pushes here).
    for a in "xy":
        c0, v0, a0 = tr[f"com_{a}"][:-1], tr[f"com_v{a}"][:-1], tr[f"com_a{a}"][:-1]
        j = tr[f"jerk_{a}"][:-1]
        np.testing.assert_allclose(tr[f"com_{a}"][1:],
                                   c0 + dt * v0 + dt**2 / 2 * a0 + dt**3 / 6 * j, atol=1e-12)
        np.testing.assert_allclose(tr[f"com_v{a}"][1:], v0 + dt * a0 + dt**2 / 2 * j,
                                   atol=1e-12)
        np.testing.assert_allclose(tr[f"com_a{a}"][1:], a0 + dt * j, atol=1e-12)


@pytest.mark.parametrize("name", ["straight", "turning", "variable_height", "nonuniform",
                                  "fast_control"])
def test_walks_run_to_the_end_with_every_qp_solved(name):
    scenario = walking.load_scenario(SCENARIOS / f"{name}.yaml")
    walk = walking.simulate(scenario)
    check_walk(walk, walking.to_seconds(scenario.control_period))
    # The walk ends over the middle of the last two footsteps.
    f = walk["footsteps"]
    final = walk["summary"]["final_com"]["position"]
    np.testing.assert_allclose(final[:2], [f["x"][-2:].mean(), f["y"][-2:].mean()], atol=5e-3)


def test_columns_have_the_documented_types():
    walk = walking.simulate(SCENARIOS / "straight.yaml")  # a path works too
    assert set(walk) == {"trajectory", "footsteps", "solver", "summary", "summary_text"}
    tr, q, f = walk["trajectory"], walk["solver"], walk["footsteps"]
    assert list(q) == walking.SOLVER_COLUMNS and list(f) == walking.FOOTSTEP_COLUMNS
    for name, a in tr.items():
        assert a.shape == tr["t"].shape, name
    assert tr["com_x"].dtype == np.float64 and tr["phase"].dtype == np.int64
    assert tr["phase_kind"].dtype.kind == "U"
    assert set(tr["phase_kind"]) == {"single", "double"}
    assert q["iterations"].dtype == np.int64 and q["time_us"].dtype == np.float64
    assert set(q["hot"]) <= {0, 1} and f["side"][0] in ("left", "right")
    assert len(f["x"]) == walk["summary"]["footsteps"] == 12
    assert walk["summary_text"].startswith("straight: walked to the end")


def test_a_scenario_from_a_dict_walks_as_the_yaml():
    from_yaml = walking.simulate(walking.load_scenario(SCENARIOS / "straight.yaml"))
    scenario = walking.parse_scenario(STRAIGHT, source="dict")
    assert scenario.source == "dict" and scenario.name == "straight"
    from_dict = walking.simulate(scenario)
    for name in walking.TRAJECTORY_COLUMNS:
        np.testing.assert_array_equal(from_dict["trajectory"][name],
                                      from_yaml["trajectory"][name], err_msg=name)


def test_bad_scenarios_raise_value_error_naming_the_field():
    bad = json.loads(json.dumps(STRAIGHT))
    bad["timing"]["single_support"] = -0.1
    with pytest.raises(ValueError, match=r"^bad:\d+: timing.single_support = -0.1: "):
        walking.parse_scenario(bad, source="bad")
    bad = json.loads(json.dumps(STRAIGHT))
    bad["weights"]["jrek"] = 1
    with pytest.raises(ValueError, match=r"weights.jrek"):
        walking.parse_scenario(bad)
    with pytest.raises(ValueError, match=r"^<string>:1:.*YAML error"):
        walking.parse_scenario("robot: [")
    with pytest.raises(ValueError, match="nope.yaml"):
        walking.load_scenario("nope.yaml")
    with pytest.raises(TypeError):
        walking.parse_scenario(42)
    # Changed in code: the simulation still refuses what cannot run.
    s = walking.parse_scenario(STRAIGHT)
    s.footsteps = s.footsteps[:1]
    with pytest.raises(ValueError, match="footsteps"):
        walking.simulate(s)
    s = walking.parse_scenario(STRAIGHT)
    s.solver.active_set.max_iterations = 0
    with pytest.raises(ValueError, match="max_iterations"):
        walking.simulate(s)


def test_cold_start_walk_reaches_the_hot_start_optimum():
    # Mirrors "hot start gives the cold optimum" in closed loop: the same QPs, solved from
    # the shifted previous working set or from scratch, give the same walk.
    hot = walking.parse_scenario(STRAIGHT)
    cold = hot.copy()
    cold.solver.hot_start = False
    assert hot.solver.hot_start  # the copy is independent
    wh, wc = walking.simulate(hot), walking.simulate(cold)
    assert np.all(wc["solver"]["hot"] == 0) and np.any(wh["solver"]["hot"] == 1)
    check_walk(wc, 0.02)
    for name in ("com_x", "com_y", "zmp_x", "zmp_y"):
        np.testing.assert_allclose(wh["trajectory"][name], wc["trajectory"][name], rtol=0,
                                   atol=1e-9, err_msg=name)
    assert wh["solver"]["iterations"].sum() < wc["solver"]["iterations"].sum()


def test_a_scenario_built_in_code():
    s = walking.Scenario()
    s.name = "code"
    s.footsteps = walking.generate_footsteps(
        walking.FootstepGenerator(steps=4, step_length=0.15, step_width=0.2, turn=0.1))
    assert len(s.footsteps) == 6
    s.timing = walking.Timing(single_support=600000, double_support=100000,
                              initial_double_support=800000, final_double_support=2000000)
    s.height = walking.HeightProfile(0.75)
    s.robot.com_height = 0.75
    s.preview = walking.PreviewSettings(samples=60, period=20000)
    s.control_period = 20000
    walk = walking.simulate(s)
    check_walk(walk, 0.02)
    np.testing.assert_allclose(walk["trajectory"]["com_z"], 0.75)
    plan = s.plan()
    # 6 footsteps: initial double support, single supports on footsteps 1..4 with a double
    # support after each but the last, whose double support is the final one.
    assert plan.end == 800000 + 4 * 600000 + 3 * 100000 + 2000000
    assert walk["trajectory"]["t"][-1] == walking.to_seconds(plan.end)
    # The support columns are the plan's rectangles.
    for i in (0, 40, 80, 120):
        r = plan.support(int(round(walk["trajectory"]["t"][i] * walking.TICKS_PER_SECOND)))
        assert r.centre[0] == walk["trajectory"]["support_x"][i]
        assert r.half_size[1] == walk["trajectory"]["support_max_y"][i]
        assert r.corners().shape == (4, 2)


def test_a_push_is_applied_and_reported():
    # push.yaml: an impulse at 2.96 s; the walk recovers or falls, either is reported.
    scenario = walking.load_scenario(SCENARIOS / "push.yaml")
    walk = walking.simulate(scenario)
    tr = walk["trajectory"]
    pushed = np.flatnonzero(np.hypot(tr["push_vx"], tr["push_vy"]) > 0)
    assert len(pushed) == 1 and tr["t"][pushed[0]] == pytest.approx(2.96, abs=1e-12)
    assert tr["push_vy"][pushed[0]] == pytest.approx(4 / 40)  # 4 N s on 40 kg
    assert walk["summary"]["fell"] == bool(np.max(tr["fall_distance"]) > 0.05)


def test_hot_start_maps_match_the_nearest_old_sample():
    # docs/walking.md W6.2-W6.3. A uniform grid moved by one sample: sample k takes k + 1,
    # the last one is past the old window (-1); keep_terminal then gives it the old last one.
    n, T = 6, 20000
    old = [T * (k + 1) for k in range(n)]
    new = [t + T for t in old]
    m = walking.match_samples(old, new)
    assert m == [1, 2, 3, 4, 5, -1]
    assert walking.keep_terminal(m, n) == [1, 2, 3, 4, 4, 5]
    assert walking.match_samples(old, old) == list(range(n))
    # A nonuniform grid moving with the clock: every matched sample is the nearest in time,
    # checked against every old sample (ties to the later one).
    rng = np.random.default_rng(5)
    for _ in range(50):
        old = np.cumsum(rng.integers(5000, 30000, 40))
        new = old[0] + np.cumsum(rng.integers(5000, 30000, 40)) + int(rng.integers(0, 40000))
        m = walking.match_samples(old, new)
        assert len(m) == len(new)
        for t, j in zip(new, m):
            if j < 0:
                assert t > old[-1]
                continue
            d = np.abs(old - t)
            assert d[j] == d.min()
            assert j == np.flatnonzero(d == d.min())[-1]
        kept = walking.keep_terminal(m, len(old))
        assert kept[-1] == len(old) - 1
        assert all(k != len(old) - 1 for k in kept[:-1])
        guess = zmpc.ActiveSet(len(old))
        guess.remap(kept)  # the map is what remap takes
        assert guess.samples == len(new)


def test_hot_start_maps_reject_bad_input():
    with pytest.raises(ValueError, match=r"old_times\[2\] = 3: must be later than"):
        walking.match_samples([1, 5, 3], [1, 2])
    with pytest.raises(ValueError, match=r"new_times\[1\] = 1"):
        walking.match_samples([1, 2], [1, 1])
    with pytest.raises(ValueError, match="old_samples = -1"):
        walking.keep_terminal([0, 1], -1)
    with pytest.raises(TypeError):
        walking.match_samples([0.5, 1.0], [1, 2])  # ticks are integers
