"""The model from Python: Problem from numpy arrays and back, validation messages (those of
src/model/problem.cpp), Solution arrays, KKT residuals and the objective."""

import copy
import math

import numpy as np
import pytest

import zmpc
from conftest import PROBLEMS, random_problem, simulate_states, straight_walk


def test_problem_from_arrays_keeps_every_value():
    n = 7
    rng = np.random.default_rng(3)
    T = rng.uniform(0.01, 0.03, n)
    h = rng.uniform(0.05, 0.09, n)
    theta = rng.uniform(-1, 1, n)
    ref = rng.uniform(-1, 1, (n, 2))
    lo = ref - 0.05
    hi = ref + 0.05
    lo[2, 1] = -np.inf  # unbounded
    w = zmpc.Weights(zmp=10.0, velocity=2.0, acceleration=0.5, jerk=3.0)
    init = zmpc.InitialState(h=0.08, zmp=[0.1, 0.2], velocity=[0.3, 0.4],
                             acceleration=[0.5, 0.6])
    p = zmpc.Problem(T, h, theta, ref, lo, hi, weights=w, initial=init)
    assert p.samples == len(p) == n
    for name, value in [("T", T), ("h", h), ("theta", theta), ("zmp_ref", ref),
                        ("zmp_min", lo), ("zmp_max", hi)]:
        got = getattr(p, name)
        assert got.dtype == np.float64 and got.shape == value.shape, name
        np.testing.assert_array_equal(got, value, err_msg=name)
    assert (p.weights.zmp, p.weights.velocity, p.weights.acceleration, p.weights.jerk) == \
        (10.0, 2.0, 0.5, 3.0)
    np.testing.assert_array_equal(p.initial.velocity, [0.3, 0.4])
    assert p.initial.h == 0.08
    # The same values sample by sample.
    s = p.preview[4]
    assert (s.T, s.h, s.theta) == (T[4], h[4], theta[4])
    np.testing.assert_array_equal(s.zmp_ref, ref[4])
    assert p.check() is None
    p.validate()


def test_scalars_and_pairs_are_broadcast():
    p = zmpc.Problem(T=0.02, h=0.08, theta=0.0, zmp_ref=np.zeros((5, 2)),
                     zmp_min=[-0.1, -0.05], zmp_max=[0.1, 0.05])
    assert p.samples == 5
    np.testing.assert_array_equal(p.T, np.full(5, 0.02))
    np.testing.assert_array_equal(p.zmp_max, np.tile([0.1, 0.05], (5, 1)))


def test_setters_check_the_shape():
    p = straight_walk(10)
    p.T = np.full(10, 0.05)
    np.testing.assert_array_equal(p.T, np.full(10, 0.05))
    with pytest.raises(ValueError, match=r"^T: expected an array of shape \(10,\) or a scalar, "
                                         r"got shape \(9,\)$"):
        p.T = np.ones(9)
    with pytest.raises(ValueError, match=r"^zmp_ref: .*got shape \(10, 3\)$"):
        p.zmp_ref = np.zeros((10, 3))
    with pytest.raises(ValueError, match="^h: expected an array of numbers"):
        p.h = "abc"
    with pytest.raises(TypeError, match="^h: expected an array of numbers"):
        p.h = object()
    with pytest.raises(ValueError, match="zmp_min: 4 samples, but T has 3"):
        zmpc.Problem([0.02] * 3, 0.08, 0.0, [0, 0], np.zeros((4, 2)), [1, 1])
    with pytest.raises(ValueError, match="cannot tell the number of samples"):
        zmpc.Problem(0.02, 0.08, 0.0, [0, 0], [-1, -1], [1, 1])
    # Writing through nested objects changes the problem; their vectors are read-only
    # views (assign a whole vector instead).
    p.weights.zmp = 123.0
    assert p.weights.zmp == 123.0
    with pytest.raises(ValueError, match="read-only"):
        p.initial.zmp[0] = 1.0
    p.initial.zmp = [1.0, 2.0]
    np.testing.assert_array_equal(p.initial.zmp, [1.0, 2.0])
    # Arrays are copies: changing one leaves the problem alone.
    a = p.zmp_ref
    a[:] = 99.0
    assert not np.any(p.zmp_ref == 99.0)


@pytest.mark.parametrize("change, message", [
    (lambda p: setattr(p, "T", np.where(np.arange(20) == 12, -0.01, p.T)),
     "preview[12].T = -0.01: must lie in [min_T, max_T] seconds"),
    (lambda p: setattr(p, "h", np.where(np.arange(20) == 3, np.nan, p.h)),
     "preview[3].h = nan: must be finite"),
    (lambda p: setattr(p.weights, "jerk", 0.0),
     "weights.jerk = 0: must be positive (and at most max_weight)"),
    (lambda p: setattr(p.initial, "h", -1.0),
     "initial_state.h = -1: must lie in [min_h, max_h] (h = c^z / g, in s^2)"),
    (lambda p: setattr(p, "zmp_max", np.where(np.arange(20)[:, None] == 5, -1.0, p.zmp_max)),
     "preview[5].zmp_min.x = %.17g: must be below zmp_max (the rectangle is empty)"
     % (0.0 - 0.045)),
])
def test_validate_raises_value_error_with_the_cpp_message(change, message):
    p = straight_walk(20)
    p.validate()
    change(p)
    assert p.check() == message
    with pytest.raises(ValueError) as e:
        p.validate()
    assert str(e.value) == message


def test_empty_problem_and_limits():
    with pytest.raises(ValueError, match=r"^preview.size = 0: the preview needs at least one"):
        zmpc.Problem().validate()
    p = straight_walk(20)
    with pytest.raises(ValueError, match=r"^preview.size = 20: exceeds max_samples$"):
        p.validate(zmpc.ProblemLimits(max_samples=10))
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_sample'"):
        zmpc.ProblemLimits(max_sample=10)


def test_json_round_trip_is_exact():
    p = random_problem(7, samples=40, outside=0.3)
    lo = p.zmp_min
    lo[3, 0] = -np.inf
    p.zmp_min = lo
    for text in [p.to_json(), p.to_json(indent=-1), p.to_dict()]:
        q = zmpc.Problem.from_json(text)
        for name in ["T", "h", "theta", "zmp_ref", "zmp_min", "zmp_max"]:
            np.testing.assert_array_equal(getattr(q, name), getattr(p, name), err_msg=name)
        assert q.to_json() == p.to_json()
    d = p.to_dict()
    assert d["preview"][3]["zmp_min"][0] is None  # unbounded: null
    assert zmpc.problem_from_json(zmpc.problem_to_json(p)).to_json() == p.to_json()


def test_json_errors_name_the_field():
    d = zmpc.Problem.read(PROBLEMS / "straight_walk.json").to_dict()
    d["weights"]["jrek"] = d["weights"].pop("jerk")
    with pytest.raises(ValueError, match=r"^weights.jrek: unknown key"):
        zmpc.Problem.from_json(d)
    d = zmpc.Problem.read(PROBLEMS / "straight_walk.json").to_dict()
    d["preview"][12]["T"] = -0.01
    with pytest.raises(ValueError) as e:
        zmpc.Problem.from_json(d)
    assert str(e.value) == "preview[12].T = -0.01: must lie in [min_T, max_T] seconds"
    with pytest.raises(ValueError, match=r"^invalid JSON"):
        zmpc.Problem.from_json('{"weights": ')
    with pytest.raises(TypeError):
        zmpc.Problem.from_json(42)
    with pytest.raises(ValueError, match=r"nope.json: cannot open"):
        zmpc.Problem.read("nope.json")


def test_numpy_values_in_a_dict_are_accepted():
    p = straight_walk(5)
    d = p.to_dict()
    d["weights"]["zmp"] = np.float64(d["weights"]["zmp"])
    d["initial_state"]["zmp"] = np.array(d["initial_state"]["zmp"])
    d["preview"][0]["T"] = np.float32(0.25)
    q = zmpc.Problem.from_json(d)
    assert q.T[0] == 0.25
    np.testing.assert_array_equal(q.zmp_ref, p.zmp_ref)


def test_initial_state_from_com():
    s = zmpc.InitialState.from_com(0.08, np.array([0.1, 0.2]), np.zeros(2),
                                   np.array([1.0, -1.0]))
    np.testing.assert_allclose(s.zmp, [0.1 - 0.08, 0.2 + 0.08])
    np.testing.assert_allclose(s.com(), [0.1, 0.2])
    assert s.stacked().shape == (6,)


def test_solution_arrays_have_the_documented_shapes():
    s = zmpc.Solution(4)
    assert s.samples == 4
    for name, width in [("jerk", 2), ("state", 6), ("zmp", 2), ("velocity", 2),
                        ("acceleration", 2), ("dynamics_multiplier", 6),
                        ("bound_multiplier", 2)]:
        a = getattr(s, name)
        assert a.shape == (4, width) and a.dtype == np.float64, name
        assert not np.any(a)
    state = np.arange(24.0).reshape(4, 6)
    s.state = state
    np.testing.assert_array_equal(s.state, state)
    np.testing.assert_array_equal(s.zmp, state[:, [0, 3]])
    np.testing.assert_array_equal(s.velocity, state[:, [1, 4]])
    np.testing.assert_array_equal(s.acceleration, state[:, [2, 5]])
    with pytest.raises(ValueError, match=r"^jerk: expected an array of shape \(4, 2\)"):
        s.jerk = np.zeros((5, 2))
    with pytest.raises(AttributeError):
        s.zmp = np.zeros((4, 2))
    t = copy.copy(s)
    t.state = np.zeros((4, 6))
    assert s.state[3, 5] == 23.0  # the copy is independent
    with pytest.raises(ValueError):
        zmpc.Solution(-1)


def test_kkt_residuals_and_objective_from_python_data():
    # The solution of an unconstrained direction: zero jerk from rest at the reference.
    p = straight_walk(10, samples_per_step=100)  # one footstep: reference constant at 0
    s = zmpc.Solution(10)
    s.state = simulate_states(p, s.jerk)
    r = zmpc.compute_kkt_residuals(p, s)
    assert r.dynamics == 0.0 and r.bound_violation == 0.0
    # At rest on the reference every term of f vanishes.
    assert zmpc.objective(p, s) == 0.0
    # A defect in the dynamics shows.
    s.state = s.state + 1e-3
    r = zmpc.compute_kkt_residuals(p, s)
    assert math.isclose(r.dynamics, 1e-3, rel_tol=1e-9)
    assert set(r.as_dict()) >= {"stationarity", "dynamics", "max_relative"}
    # Other weights than the problem's: the optimum of the problem is not stationary for
    # them.
    q = straight_walk(30)
    solver = zmpc.ActiveSetSolver(30)
    assert solver.solve(q) == zmpc.SolveStatus.solved
    same = zmpc.compute_kkt_residuals(q, solver.solution, q.weights)
    assert same.stationarity == zmpc.compute_kkt_residuals(q, solver.solution).stationarity
    other = zmpc.compute_kkt_residuals(q, solver.solution, zmpc.Weights(zmp=1.0))
    assert other.stationarity_relative > 1e-3 > same.stationarity_relative
    with pytest.raises(ValueError, match="solution: has 3 samples, the problem has 10"):
        zmpc.compute_kkt_residuals(p, zmpc.Solution(3))
    with pytest.raises(ValueError):
        zmpc.objective(p, zmpc.Solution(3))
    with pytest.raises(ValueError):
        s.com(straight_walk(3))
