"""The solvers from Python, mirroring tests/solvers/test_active_set.cpp and test_dense.cpp:
KKT conditions recomputed from the problem, the solvers agree, hot start reaches the cold
optimum, limits and bad input are statuses, and the GIL is released while solving."""

import threading
import time

import numpy as np
import pytest

import zmpc
from conftest import KKT_TOLERANCE, check_solution, random_problem, straight_walk

CASES = [(n, outside, push) for n in (1, 2, 5, 30, 75, 150)
         for outside, push in ((0.0, 0.0), (0.3, 0.0), (0.3, 0.5))]


@pytest.mark.parametrize("n, outside, push", CASES)
def test_active_set_and_dense_solve_random_problems_to_the_same_optimum(n, outside, push):
    for seed in range(3):
        p = random_problem(1000 * n + seed, samples=n, outside=outside, push=push)
        p.validate()
        a = zmpc.ActiveSetSolver(n)
        assert a.solve(p) == zmpc.SolveStatus.solved, a.info.message
        check_solution(p, a.solution)
        d = zmpc.DenseSolver(n)
        assert d.solve(p) == zmpc.SolveStatus.solved, d.info.message
        check_solution(p, d.solution)
        fa = zmpc.objective(p, a.solution)
        fd = zmpc.objective(p, d.solution)
        assert abs(fa - fd) <= 1e-8 * max(1.0, abs(fa))
        assert abs(a.info.objective - fa) <= 1e-9 * max(1.0, abs(fa))
        np.testing.assert_allclose(a.solution.zmp, d.solution.zmp, atol=1e-7)
        # The active set agrees with the signs of the bound multipliers (solution.hpp).
        states = a.active_set.states
        mu = a.solution.bound_multiplier
        assert np.all(mu[states == 0] == 0.0)
        assert np.all(mu[states == 1] >= 0.0) and np.all(mu[states == 2] <= 0.0)
        assert a.info.active_set_size == a.active_set.count() == np.count_nonzero(states)


def test_approximate_mode_is_feasible_and_never_better_than_exact():
    differs = 0
    for seed in range(20):
        p = random_problem(200 + seed, samples=60, outside=0.4)
        exact = zmpc.ActiveSetSolver(60)
        approx = zmpc.ActiveSetSolver(60, zmpc.ActiveSetSettings.paper_approximate())
        assert approx.settings.mode == zmpc.ActiveSetSettings.Mode.approximate
        assert exact.solve(p) == zmpc.SolveStatus.solved
        assert approx.solve(p) == zmpc.SolveStatus.solved, approx.info.message
        r = zmpc.compute_kkt_residuals(p, approx.solution)
        assert r.bound_violation < 1e-9 and r.dynamics_relative < 1e-9
        fe, fa = exact.info.objective, approx.info.objective
        assert fa >= fe - 1e-9 * abs(fe)
        differs += fa > fe + 1e-9 * abs(fe)
    assert differs > 0  # else this sweep does not test the difference


def test_dense_qp_matrices_reproduce_the_objective():
    # f = 1/2 u^T H u + g^T u + constant with u = (u^x_0..u^x_{N-1}, u^y_0..u^y_{N-1}),
    # eq. (D.10): checks the layout of the jerk array against the condensed QP.
    n = 20
    p = random_problem(5, samples=n, outside=0.3)
    d = zmpc.DenseSolver(n)
    assert d.solve(p) == zmpc.SolveStatus.solved
    H, g = d.hessian(), d.gradient()
    assert H.shape == (2 * n, 2 * n) and g.shape == (2 * n,)
    np.testing.assert_allclose(H, H.T, rtol=1e-12, atol=1e-12 * np.abs(H).max())
    u = d.solution.jerk.T.reshape(-1)  # x axis first, then y
    f = 0.5 * u @ H @ u + g @ u + d.constant()
    assert abs(f - zmpc.objective(p, d.solution)) <= 1e-8 * abs(f)
    C = d.constraint_matrix()
    lo, hi = d.constraint_lower(), d.constraint_upper()
    assert C.shape == (2 * n, 2 * n) and lo.shape == hi.shape == (2 * n,)
    assert np.all(C @ u >= lo - 1e-9) and np.all(C @ u <= hi + 1e-9)
    info = d.dense_info
    assert info.form_time_us > 0 and info.qp_time_us > 0


def shifted(solution):
    """The previous solution moved by one sample, the last row repeated."""
    s = solution.copy()
    s.state = np.vstack([solution.state[1:], solution.state[-1:]])
    return s


def test_hot_start_gives_the_cold_optimum_with_fewer_iterations():
    # As ActiveSet.HotStartGivesTheColdOptimumWithFewerIterations: each window is the
    # previous one moved by one sample, started from the state reached after one sample.
    n, steps = 75, 60
    hot, cold = zmpc.ActiveSetSolver(n), zmpc.ActiveSetSolver(n)
    p = straight_walk(n, 8, 0.1, 0.1, 0.1, 0)
    assert hot.solve(p) == zmpc.SolveStatus.solved
    hot_iterations = cold_iterations = one_iteration = 0
    for t in range(1, steps + 1):
        nxt = straight_walk(n, 8, 0.1, 0.1, 0.1, t)
        prev = hot.solution
        nxt.initial.zmp = prev.zmp[0]
        nxt.initial.velocity = prev.velocity[0]
        nxt.initial.acceleration = prev.acceleration[0]
        guess = hot.active_set
        guess.shift(1)
        assert guess.samples == n
        assert hot.solve(nxt, guess, shifted(prev)) == zmpc.SolveStatus.solved, t
        assert cold.solve(nxt) == zmpc.SolveStatus.solved, t
        assert abs(hot.info.objective - cold.info.objective) <= \
            1e-9 * abs(cold.info.objective), t
        check_solution(nxt, hot.solution)
        hot_iterations += hot.info.iterations
        cold_iterations += cold.info.iterations
        one_iteration += hot.info.iterations == 1
    # As in the C++ test: a cold start needs two EQPs (bounds are active in every window),
    # the shifted set is right except near the step boundaries (8 samples per step).
    assert hot_iterations < cold_iterations
    assert one_iteration > steps // 2


def test_violation_peaks_keep_the_optimum_in_fewer_iterations():
    # docs/formulation.md eq. 6.3, from Python: the setting reaches the solver.
    plain = zmpc.ActiveSetSettings(guess_violation_peaks=False)
    with_peaks = without = 0
    for seed in range(10):
        p = random_problem(2000 + seed, samples=75, outside=0.3)
        a, b = zmpc.ActiveSetSolver(75), zmpc.ActiveSetSolver(75, plain)
        assert a.solve(p) == zmpc.SolveStatus.solved, a.info.message
        assert b.solve(p) == zmpc.SolveStatus.solved, b.info.message
        check_solution(p, a.solution)
        assert abs(a.info.objective - b.info.objective) <= 1e-9 * abs(b.info.objective)
        with_peaks += a.info.iterations
        without += b.info.iterations
    assert with_peaks < without


def test_wrong_hot_start_is_corrected_by_removals():
    n = 50
    for seed in range(300, 310):
        p = random_problem(seed, samples=n, outside=0.2)
        cold, hot = zmpc.ActiveSetSolver(n), zmpc.ActiveSetSolver(n)
        assert cold.solve(p) == zmpc.SolveStatus.solved
        k, a = np.meshgrid(np.arange(1, n + 1), np.arange(2), indexing="ij")
        guess = np.where((k + a) % 2 == 1, 1, 2).astype(np.int8)  # every bound fixed
        assert hot.solve(p, guess) == zmpc.SolveStatus.solved  # an array works as a guess
        assert hot.info.removed > 0
        assert abs(hot.info.objective - cold.info.objective) <= \
            1e-9 * abs(cold.info.objective)
        check_solution(p, hot.solution)


def test_iteration_limit_returns_a_feasible_point():
    p = random_problem(400, samples=75, outside=0.5)
    solver = zmpc.ActiveSetSolver(75, zmpc.ActiveSetSettings(max_iterations=3))
    assert solver.settings.max_iterations == 3
    assert solver.solve(p) == zmpc.SolveStatus.iteration_limit
    assert solver.status == zmpc.SolveStatus.iteration_limit
    r = zmpc.compute_kkt_residuals(p, solver.solution)
    assert r.bound_violation < KKT_TOLERANCE and r.dynamics_relative < KKT_TOLERANCE
    assert solver.info.iterations == 3


def test_bad_input_is_a_status_with_a_message():
    solver = zmpc.ActiveSetSolver(10)
    assert solver.capacity == 10
    assert solver.status == zmpc.SolveStatus.not_run
    p = random_problem(1, samples=75)
    assert solver.solve(p) == zmpc.SolveStatus.invalid_problem
    assert "preview.size" in solver.info.message
    p = random_problem(1, samples=5)
    T = p.T
    T[3] = np.nan
    p.T = T
    assert solver.solve(p) == zmpc.SolveStatus.invalid_problem
    assert "preview[3].T" in solver.info.message
    dense = zmpc.DenseSolver(10)
    assert dense.solve(p) == zmpc.SolveStatus.invalid_problem
    assert "preview[3].T" in dense.info.message
    with pytest.raises(ValueError):
        zmpc.ActiveSetSolver(0)
    with pytest.raises(ValueError, match="max_iterations"):
        zmpc.ActiveSetSolver(5, zmpc.ActiveSetSettings(max_iterations=0))
    with pytest.raises(ValueError, match="max_iterations"):
        zmpc.ActiveSetSettings(max_iterations=0).validate()
    with pytest.raises(ValueError, match="max_iterations"):
        zmpc.DenseSolver(5, zmpc.DenseSettings(max_iterations=0))
    with pytest.raises(TypeError, match="unexpected keyword argument 'max_iteration'"):
        zmpc.ActiveSetSettings(max_iteration=5)
    with pytest.raises(TypeError, match="^previous_solution: expected a zmpc.Solution"):
        zmpc.ActiveSetSolver(5).solve(p, zmpc.ActiveSet(5), np.zeros((5, 6)))


def test_deterministic_results():
    p = random_problem(500, samples=100, outside=0.3)
    a, b = zmpc.ActiveSetSolver(100), zmpc.ActiveSetSolver(100)
    assert a.solve(p) == b.solve(p) == zmpc.SolveStatus.solved
    np.testing.assert_array_equal(a.solution.state, b.solution.state)
    np.testing.assert_array_equal(a.solution.bound_multiplier, b.solution.bound_multiplier)
    assert a.active_set == b.active_set


def test_active_set_arrays_and_shift():
    s = zmpc.ActiveSet(np.array([[0, 1], [2, 0], [1, 1]]))
    a = s.states
    assert a.dtype == np.int8 and a.shape == (3, 2)
    np.testing.assert_array_equal(a, [[0, 1], [2, 0], [1, 1]])
    assert s.count() == 4 and s.samples == len(s) == 3
    s.shift(1)  # sample k takes sample k + 1, the last becomes free
    np.testing.assert_array_equal(s.states, [[2, 0], [1, 1], [0, 0]])
    s.shift(1, 5)  # grows to 5 samples
    np.testing.assert_array_equal(s.states, [[1, 1], [0, 0], [0, 0], [0, 0], [0, 0]])
    s.shift(-1)  # backwards: the first sample becomes free
    np.testing.assert_array_equal(s.states[:2], [[0, 0], [1, 1]])
    with pytest.raises(ValueError, match=r"^active_set\[1, 0\] = 3: must be 0 \(free\)"):
        zmpc.ActiveSet(np.array([[0, 0], [3, 0]]))
    with pytest.raises(ValueError, match=r"^states: expected an array of shape \(N, 2\)"):
        s.states = np.zeros(4)
    with pytest.raises(ValueError):
        s.shift(1, -1)
    assert zmpc.ActiveSet(4).count() == 0
    assert [m for m in zmpc.BoundState.__members__] == ["free", "lower", "upper"]


def test_active_set_remap():
    # Sample k takes sample from_[k-1] + 1; -1 and maps backwards give free samples.
    s = zmpc.ActiveSet(np.array([[1, 0], [2, 1], [0, 2], [1, 1], [2, 2]]))
    s.remap([1, 1, 4, -1, 0, 2])
    np.testing.assert_array_equal(
        s.states, [[2, 1], [2, 1], [2, 2], [0, 0], [0, 0], [0, 0]])
    t = zmpc.ActiveSet(np.array([[1, 0], [2, 1], [0, 2]]))
    u = zmpc.ActiveSet(np.array([[1, 0], [2, 1], [0, 2]]))
    t.shift(1)
    u.remap([1, 2, -1])  # the same as shift(1)
    assert t == u
    with pytest.raises(ValueError, match=r"^from"):
        u.remap([0, -2])
    with pytest.raises(TypeError, match=r"^from"):
        u.remap([0, 1.5])


def test_statuses_and_settings_carry_the_cpp_names():
    assert list(zmpc.SolveStatus.__members__) == [
        "solved", "iteration_limit", "numerical_failure", "invalid_problem", "not_run"]
    assert zmpc.to_string(zmpc.SolveStatus.iteration_limit) == "iteration_limit"
    s = zmpc.ActiveSetSettings()
    for name in ["mode", "max_iterations", "multiplier_tolerance", "step_tolerance",
                 "refinement_steps", "refinement_tolerance", "accuracy_tolerance",
                 "guess_violation_peaks", "check_kkt", "kkt_tolerance", "regularization"]:
        assert hasattr(s, name), name
    assert s.guess_violation_peaks is True
    assert s.mode == zmpc.ActiveSetSettings.Mode.exact and s.max_iterations == 1000
    d = zmpc.DenseSettings(refinement_steps=0)
    assert d.refinement_steps == 0 and d.max_iterations == 10000
    info = zmpc.ActiveSetSolver(3).info
    assert info.status == zmpc.SolveStatus.not_run and info.message == ""


def test_the_gil_is_released_while_solving():
    # One long C++ call in a thread (a dense solve of N = 400, about 0.5 s); the main thread
    # keeps running meanwhile only if the call released the GIL.
    n = 400
    p = random_problem(1, samples=n)
    solver = zmpc.DenseSolver(n)
    result = {}

    def work():
        start = time.perf_counter()
        result["status"] = solver.solve(p)
        result["duration"] = time.perf_counter() - start

    beats = []
    thread = threading.Thread(target=work)
    thread.start()
    while thread.is_alive():
        beats.append(time.perf_counter())
        time.sleep(0.002)
    thread.join()
    assert result["status"] == zmpc.SolveStatus.solved
    assert result["duration"] > 0.1, "the solve is too short to tell"
    gaps = np.diff(beats)
    assert len(beats) > 10 and gaps.max() < 0.5 * result["duration"], \
        (gaps.max(), result["duration"])


def test_concurrent_solves_on_one_solver_are_serialised():
    n = 75
    problems = [random_problem(seed, samples=n, outside=0.3) for seed in range(8)]
    reference = []
    for p in problems:
        s = zmpc.ActiveSetSolver(n)
        assert s.solve(p) == zmpc.SolveStatus.solved
        reference.append(s.info.objective)
    shared = zmpc.ActiveSetSolver(n)
    errors = []

    def work(i):
        for _ in range(20):
            if shared.solve(problems[i]) != zmpc.SolveStatus.solved:
                errors.append(i)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(problems))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    # The last solve's results belong together: its solution is the optimum of one problem.
    f = shared.info.objective
    i = int(np.argmin([abs(f - r) for r in reference]))
    assert abs(f - reference[i]) <= 1e-9 * abs(reference[i])
    check_solution(problems[i], shared.solution)


@pytest.mark.skipif(not zmpc.HAVE_INTERIOR_POINT, reason="the interior-point solver is not built")
def test_interior_point_reaches_the_active_set_optimum():
    for seed in range(5):
        p = random_problem(700 + seed, samples=75, outside=0.3)
        a = zmpc.ActiveSetSolver(75)
        assert a.solve(p) == zmpc.SolveStatus.solved
        for settings in (zmpc.InteriorPointSettings(),
                         zmpc.InteriorPointSettings.paper_barrier()):
            ip = zmpc.InteriorPointSolver(75, settings)
            assert ip.solve(p) == zmpc.SolveStatus.solved, ip.info.message
            r = zmpc.compute_kkt_residuals(p, ip.solution)
            assert r.max_relative() <= settings.kkt_tolerance, r
            f = zmpc.objective(p, ip.solution)
            assert abs(f - a.info.objective) <= 1e-7 * abs(a.info.objective)
            # Warm start from the answer converges too.
            assert ip.solve(p, ip.solution) == zmpc.SolveStatus.solved
            assert ip.active_set.states.shape == (75, 2)
