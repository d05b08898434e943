"""The benchmark runner from Python, mirroring tests/bench/: its QP sequences are valid
walking QPs that the solvers solve, run_sequence checks every solver against the exact
active set, and run_bench gives the bench.json of `zmpc bench` (timings aside)."""

import json
import subprocess

import numpy as np
import pytest

import zmpc
from conftest import check_solution

pytestmark = pytest.mark.skipif(not zmpc.HAVE_BENCH, reason="the bench runner is not built")
if zmpc.HAVE_BENCH:
    from zmpc import bench


def test_walk_sequences_are_solvable_walking_qps():
    setup = bench.paper_walk(steps=1)
    assert (setup.samples, setup.preview, setup.control_period) == (75, 1500000, 20000)
    seq = bench.make_walk_sequence(setup)
    assert len(seq) == len(seq.qps) == len(seq.problems) > 10
    assert seq.excluded_initial > 0  # the initial double support is left out
    assert seq.T_min == seq.T_max == pytest.approx(0.02)
    solver = zmpc.ActiveSetSolver(75)
    previous_t = -1
    for qp in seq.qps[::5]:
        qp.problem.validate()
        assert qp.t > previous_t
        previous_t = qp.t
        times = qp.times
        assert times.dtype == np.int64 and times.shape == (75,)
        np.testing.assert_array_equal(np.diff(np.concatenate([[qp.t], times])), 20000)
        np.testing.assert_allclose(qp.problem.T, 0.02)
        assert solver.solve(qp.problem) == zmpc.SolveStatus.solved
        check_solution(qp.problem, solver.solution)
    # The nonuniform grid of Sec. IV: the same preview, finer near now.
    variants = bench.discretisation_scenarios(steps=1)
    assert [v.scenario for v in variants] == ["uniform", "nonuniform_T", "varying_h",
                                              "nonuniform_T+varying_h"]
    nonuniform = bench.make_walk_sequence(variants[1])
    T = nonuniform.qps[0].problem.T
    assert T[0] < T[-1] and T.sum() == pytest.approx(1.5, abs=1e-6)
    with pytest.raises(ValueError, match="samples"):
        bench.make_walk_sequence(bench.WalkSetup(samples=0))


def test_run_sequence_checks_every_solver_against_the_exact_active_set():
    seq = bench.make_walk_sequence(bench.paper_walk(steps=1))
    lines = []
    r = bench.run_sequence(seq, ["as-cold", "as-hot", "as-paper", "dense"], repeats=2,
                           progress=lines.append)
    assert r["qps"] == len(seq) and len(r["t"]) == len(seq)
    assert list(r["solvers"]) == ["as-cold", "as-hot", "as-paper", "dense"]
    for name, s in r["solvers"].items():
        assert s["failures"] == 0 and s["agrees"], (name, s["first_failure"])
        assert len(s["time_us"]) == len(s["iterations"]) == len(seq), name
        assert np.all(s["time_us"] > 0)
        if s["accuracy"] == "exact":
            assert np.all(np.abs(s["objective_error"]) <= bench.OBJECTIVE_TOLERANCE), name
        else:
            assert np.all(s["objective_error"] >= -bench.OBJECTIVE_TOLERANCE), name
    np.testing.assert_array_equal(r["solvers"]["as-cold"]["active_set"],
                                  r["reference_active_set"])
    assert r["solvers"]["as-hot"]["iterations_mean"] < r["solvers"]["as-cold"]["iterations_mean"]
    assert r["solvers"]["dense"]["has_phases"]
    assert lines  # progress was reported
    with pytest.raises(ValueError, match="qp"):
        bench.run_sequence(seq, ["qp"])
    table = bench.solver_table()
    assert [s["name"] for s in table] == bench.solver_names()
    default = [s["name"] for s in table if s["by_default"]]
    assert list(bench.run_sequence(seq, repeats=1)["solvers"]) == default


def strip_timings(x):
    """bench.json without what depends on the clock or the machine."""
    if isinstance(x, dict):
        return {k: strip_timings(v) for k, v in x.items()
                if not k.endswith("_us") and k not in
                {"elapsed_s", "machine", "slopes", "aims", "crossovers",
                  "median_ratio_to_uniform"}}
    if isinstance(x, list):
        return [strip_timings(v) for v in x]
    return x


def test_run_bench_gives_the_bench_json_of_the_cli(cli, tmp_path):
    args = ["--quick", "--sizes", "10,25", "--solvers", "as-cold,as-hot", "--steps", "1",
            "--repeat", "1"]
    run = subprocess.run([cli, "bench", *args, "--no-plots", "-q", "--out", str(tmp_path)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    expected = json.loads((tmp_path / "bench.json").read_text())
    result = bench.run_bench(quick=True, sizes=[10, 25], solvers=["as-cold", "as-hot"],
                             steps=1, repeats=1)
    got = result.to_dict()
    assert strip_timings(got) == strip_timings(expected)
    assert json.loads(result.to_json()) == got
    assert "as-hot" in result.table()
    assert [s["setup"].samples for s in result.sweep] == [10, 25]
    assert result.walk["solvers"]["as-hot"]["agrees"]
    assert len(result.scenarios) == 4 and len(got["scenarios"]) > 0
    path = result.write_json(str(tmp_path / "py"))
    assert json.loads(open(path).read()) == got
    with pytest.raises(ValueError):
        bench.run_bench(sizes=[25, 10])  # not increasing
    with pytest.raises(TypeError):
        bench.run_bench(bench.BenchOptions(), quick=True)


def test_statistics_follow_numpy():
    rng = np.random.default_rng(1)
    x = rng.uniform(0, 10, 101)
    for q in (0.0, 0.1, 0.5, 0.9, 1.0):
        assert bench.quantile(list(x), q) == pytest.approx(np.percentile(x, 100 * q),
                                                           rel=1e-15)
    s = bench.summarize(list(x))
    assert s["median"] == pytest.approx(np.median(x)) and s["count"] == 101
    assert bench.log_log_slope([1, 10, 100], [2, 200, 20000]) == pytest.approx(2.0)
    with pytest.raises(ValueError):
        bench.quantile([], 0.5)
