"""Footstep variables from Python (paper Sec. IV-C; docs/formulation.md Sec. 7; docs/python.md):
FootstepVariable and the per-sample shares as arrays, the Solution's shifts and multipliers,
solves checked against the problem data in numpy, and zmpc.solve() against `zmpc solve`."""

import importlib.util
import json
import subprocess

import numpy as np
import pytest

import zmpc
from conftest import KKT_TOLERANCE, SOURCE_DIR, random_problem, rotation, simulate_states


def pushed_footsteps_document():
    """The document of examples/problems/footsteps.json, from the generator itself
    (tools/make_example_problems.py), so that the tests do not depend on the file."""
    spec = importlib.util.spec_from_file_location(
        "make_example_problems", SOURCE_DIR / "tools" / "make_example_problems.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.pushed_footsteps()


@pytest.fixture
def footsteps_file(tmp_path):
    path = tmp_path / "footsteps.json"
    path.write_text(json.dumps(pushed_footsteps_document()))
    return path


def with_footsteps(problem, seed, count):
    """Footstep variables on contiguous runs of samples from a random start, the first two
    samples of each run a double support with the previous footstep (shares 1 - t, t)."""
    rng = np.random.default_rng(seed)
    n = problem.samples
    first = int(rng.integers(1, max(2, n // 3)))
    cuts = np.linspace(first, n, count + 1).astype(int)
    index = np.full((n, 2), -1)
    share = np.zeros((n, 2))
    for i in range(count):
        for k in range(cuts[i], cuts[i + 1]):
            j = k - cuts[i]
            if j < 2 and i > 0:
                t = (j + 1) / 3
                index[k] = [i, i - 1]
                share[k] = [t, 1 - t]
            else:
                index[k, 0], share[k, 0] = i, 1.0
    theta = problem.theta
    problem.footsteps = [
        zmpc.FootstepVariable(weight=float(10 ** rng.uniform(1, 4)),
                              theta=float(theta[min(cuts[i], n - 1)] + rng.uniform(-0.2, 0.2)),
                              shift_min=-rng.uniform(0.02, 0.3, 2),
                              shift_max=rng.uniform(0.02, 0.3, 2))
        for i in range(count)]
    problem.footstep_index = index
    problem.footstep_share = share
    return problem


def support_shift(problem, shifts):
    """sum_i a_ki R(theta_i) s_i per sample, in numpy (eq. 7.1)."""
    out = np.zeros((problem.samples, 2))
    for k in range(problem.samples):
        for i, a in zip(problem.footstep_index[k], problem.footstep_share[k]):
            if i >= 0:
                out[k] += a * rotation(problem.footsteps[i].theta) @ shifts[i]
    return out


def check_footstep_solution(problem, solution, tolerance=1e-8):
    """From the problem data alone: the dynamics, the shifted rectangles, the shift bounds;
    then the C++ KKT residuals (which include the footstep stationarity, eq. 7.4)."""
    states = simulate_states(problem, solution.jerk)
    assert np.max(np.abs(states - solution.state)) < tolerance * max(1, np.max(np.abs(states)))
    shift = support_shift(problem, solution.footstep_shift)
    local = np.array([rotation(t).T @ (z - d)
                      for t, z, d in zip(problem.theta, solution.zmp, shift)])
    assert np.all(local >= problem.zmp_min - tolerance)
    assert np.all(local <= problem.zmp_max + tolerance)
    for f, s in zip(problem.footsteps, solution.footstep_shift):
        assert np.all(s >= f.shift_min - tolerance) and np.all(s <= f.shift_max + tolerance)
    np.testing.assert_allclose(problem.support_shift(solution.footstep_shift), shift,
                               rtol=0, atol=1e-14)
    r = zmpc.compute_kkt_residuals(problem, solution)
    assert r.max_relative() < KKT_TOLERANCE, r


def test_footstep_variable_and_shares_round_trip():
    f = zmpc.FootstepVariable(weight=50.0, theta=0.3, shift_min=[-0.1, -0.2],
                              shift_max=[0.05, np.inf])
    assert (f.weight, f.theta) == (50.0, 0.3)
    np.testing.assert_array_equal(f.shift_max, [0.05, np.inf])
    c, s = np.cos(0.3), np.sin(0.3)
    np.testing.assert_allclose(f.world_shift([1.0, 2.0]), [c - 2 * s, s + 2 * c], atol=1e-15)
    with pytest.raises(TypeError, match="wieght"):
        zmpc.FootstepVariable(wieght=1.0)

    p = with_footsteps(random_problem(3, samples=30), 3, 2)
    assert p.footstep_count == 2 and len(p.footsteps) == 2
    index, share = p.footstep_index, p.footstep_share
    assert index.shape == (30, 2) and share.shape == (30, 2)
    assert p.check() is None
    # The arrays are the per-sample slots.
    for k in range(30):
        slots = p.preview[k].footsteps
        assert [q.index for q in slots] == list(index[k])
        assert [q.share for q in slots] == list(share[k])
    # An (N,) array sets the first slot only; the second is cleared.
    q = p.copy()
    q.footstep_index = index[:, 0]
    q.footstep_share = share[:, 0]
    assert np.all(q.footstep_index[:, 1] == -1) and np.all(q.footstep_share[:, 1] == 0)
    # The constructor takes the same.
    r = zmpc.Problem(p.T, p.h, p.theta, p.zmp_ref, p.zmp_min, p.zmp_max, weights=p.weights,
                     initial=p.initial, footsteps=p.footsteps, footstep_index=index,
                     footstep_share=share)
    assert r.to_json() == p.to_json()
    assert "2 footstep variables" in repr(r)


def test_bad_footstep_input_names_the_field():
    p = with_footsteps(random_problem(4, samples=20), 4, 1)
    with pytest.raises(ValueError, match=r"footstep_index: expected an array of shape \(20, 2\)"):
        p.footstep_index = np.zeros((3, 2))
    with pytest.raises(ValueError, match=r"footstep_index\[2, 0\] = 0.5: must be an integer"):
        bad = p.footstep_index.astype(float)
        bad[2, 0] = 0.5
        p.footstep_index = bad
    with pytest.raises(ValueError, match="footstep_share: required with footstep_index"):
        zmpc.Problem(p.T, p.h, p.theta, p.zmp_ref, p.zmp_min, p.zmp_max,
                     footstep_index=p.footstep_index)
    q = p.copy()
    share = q.footstep_share
    k = int(np.argmax(q.footstep_index[:, 0] >= 0))
    share[k, 0] = 1.5
    q.footstep_share = share
    assert q.check() == f"preview[{k}].footsteps[0].share = 1.5: must lie in (0, 1]"
    with pytest.raises(ValueError, match=r"must lie in \(0, 1\]"):
        q.validate()
    q = p.copy()
    fs = q.footsteps
    fs[0].shift_min = [0.1, -0.1]
    q.footsteps = fs
    assert q.check().startswith("footsteps[0].shift_min.x = 0.1")
    # A solver reports it as a status, never an exception.
    s = zmpc.DenseSolver(20)
    assert s.solve(q) == zmpc.SolveStatus.invalid_problem
    assert "footsteps[0].shift_min.x" in s.info.message


def test_solution_footstep_arrays():
    s = zmpc.Solution(5, footsteps=3)
    assert s.footstep_count == 3
    assert s.footstep_shift.shape == (3, 2) and s.footstep_multiplier.shape == (3, 2)
    s.footstep_shift = np.arange(6.0).reshape(3, 2)
    np.testing.assert_array_equal(s.footstep_shift, [[0, 1], [2, 3], [4, 5]])
    with pytest.raises(ValueError, match=r"footstep_shift: expected an array of shape \(3, 2\)"):
        s.footstep_shift = np.zeros((2, 3))
    assert zmpc.Solution(4).footstep_shift.shape == (0, 2)
    p = with_footsteps(random_problem(5, samples=5), 5, 2)
    with pytest.raises(ValueError, match="3 footstep shifts, the problem has 2"):
        zmpc.compute_kkt_residuals(p, s)


@pytest.mark.parametrize("n,count", [(20, 1), (75, 2), (150, 3)])
def test_dense_and_active_set_agree_with_footsteps(n, count):
    hit = 0
    for seed in range(4):
        p = with_footsteps(random_problem(seed, samples=n, push=1.0, outside=0.2), seed, count)
        assert p.check() is None
        dense = zmpc.DenseSolver(n)
        assert dense.solve(p) == zmpc.SolveStatus.solved, dense.info.message
        check_footstep_solution(p, dense.solution)
        active = zmpc.ActiveSetSolver(n, max_footsteps=count)
        assert active.solve(p) == zmpc.SolveStatus.solved, active.info.message
        check_footstep_solution(p, active.solution)
        fd, fa = zmpc.objective(p, dense.solution), zmpc.objective(p, active.solution)
        assert abs(fd - fa) <= 1e-9 * max(1.0, abs(fd))
        # The footstep states say which shift bounds hold, with the multipliers' signs.
        states = dense.active_set.footstep_states
        nu = dense.solution.footstep_multiplier
        assert states.shape == (count, 2)
        assert np.all(states[nu > 0] == 1) and np.all(states[nu < 0] == 2)
        hit += int(np.count_nonzero(states))
    assert hit > 0  # some shift reached its bound


def test_active_set_hot_start_with_footstep_states():
    p = zmpc.Problem.from_json(pushed_footsteps_document())
    s = zmpc.ActiveSetSolver(p.samples, max_footsteps=p.footstep_count)
    assert s.solve(p) == zmpc.SolveStatus.solved
    cold = s.info.iterations
    guess = s.active_set
    assert guess.footsteps == p.footstep_count and np.count_nonzero(guess.footstep_states) > 0
    assert s.solve(p, guess) == zmpc.SolveStatus.solved
    assert s.info.iterations < cold
    copy = zmpc.ActiveSet(p.samples, footsteps=p.footstep_count)
    assert copy != guess
    copy.states = guess.states
    copy.footstep_states = guess.footstep_states
    assert copy == guess
    with pytest.raises(ValueError, match=r"footstep_states\[0, 1\] = 3"):
        copy.footstep_states = [[0, 3]]
    copy.drop_footsteps(1, p.footstep_count)
    np.testing.assert_array_equal(copy.footstep_states[:-1], guess.footstep_states[1:])
    np.testing.assert_array_equal(copy.footstep_states[-1], [0, 0])


def test_dense_capacity_and_condensed_sizes():
    p = zmpc.Problem.from_json(pushed_footsteps_document())
    s = zmpc.DenseSolver(p.samples, max_footsteps=2)
    assert s.footstep_capacity == 2
    assert s.solve(p) == zmpc.SolveStatus.invalid_problem
    assert "footsteps.size = 3" in s.info.message
    s = zmpc.DenseSolver(p.samples, max_footsteps=3)
    assert s.form(p) == zmpc.SolveStatus.solved
    nv = 2 * p.samples + 2 * p.footstep_count
    assert s.hessian().shape == (nv, nv) and s.constraint_matrix().shape == (nv, nv)


def test_example_problem_reads_and_pushes_the_first_footstep_to_its_limit(footsteps_file):
    p = zmpc.Problem.read(footsteps_file)
    assert p.footstep_count == 3
    assert p.to_json() == zmpc.Problem.from_json(p.to_json()).to_json()
    d = zmpc.solve(footsteps_file, solver="dense")
    assert d["status"] == "solved"
    first = d["footsteps"][0]
    limit = p.footsteps[0].shift_max[0]
    assert first["shift"][0] == pytest.approx(limit, abs=1e-12)
    assert first["multiplier"][0] < 0  # the upper bound holds
    assert d["kkt"]["stationarity_relative"] < KKT_TOLERANCE


def run_cli(cli, *args):
    return subprocess.run([cli, "solve", *map(str, args)], capture_output=True, text=True,
                          timeout=120)


@pytest.mark.parametrize("solver", ["as", "dense"] + (["ip"] if zmpc.HAVE_INTERIOR_POINT else []))
def test_solve_gives_the_dict_the_cli_prints(cli, footsteps_file, solver):
    run = run_cli(cli, footsteps_file, "--solver", solver)
    assert run.returncode == 0, run.stderr
    expected = json.loads(run.stdout)
    got = zmpc.solve(json.loads(footsteps_file.read_text()), solver=solver)
    expected.pop("time_us")
    got.pop("time_us")
    assert got == expected
    assert len(got["footsteps"]) == 3
    p = zmpc.Problem.read(footsteps_file)
    for f, v in zip(got["footsteps"], p.footsteps):
        np.testing.assert_allclose(f["world_shift"], v.world_shift(f["shift"]), atol=1e-15)
    # Every solver finds the same shifts (the first two at their forward limits).
    dense = zmpc.solve(footsteps_file, solver="dense")
    np.testing.assert_allclose([f["shift"] for f in got["footsteps"]],
                               [f["shift"] for f in dense["footsteps"]], rtol=0, atol=1e-6)


