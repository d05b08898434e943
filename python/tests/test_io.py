"""zmpc.solve() mirrors `zmpc solve`: the same problem gives the same dict from Python and
from the CLI (time_us aside), and bad input gives the same message."""

import json
import subprocess

import numpy as np
import pytest

import zmpc
from conftest import PROBLEMS, check_solution


def run_cli(cli, *args):
    return subprocess.run([cli, "solve", *map(str, args)], capture_output=True, text=True,
                          timeout=120)


def without_time(d):
    d = dict(d)
    assert isinstance(d.pop("time_us"), (int, float))
    return d


IP_OPTIONS = [{"solver": "ip"}, {"solver": "ip", "mode": "barrier"},
              {"solver": "ip", "mode": "primal-dual", "max_iterations": 3}]


@pytest.mark.parametrize("name", ["straight_walk.json", "turning_walk.json"])
@pytest.mark.parametrize("options", [{}, {"solver": "dense"}, {"mode": "approximate"},
                                     {"mode": "exact", "max_iterations": 2},
                                     {"guess_violation_peaks": False}] +
                         (IP_OPTIONS if zmpc.HAVE_INTERIOR_POINT else []))
def test_solve_gives_the_dict_the_cli_prints(cli, name, options):
    path = PROBLEMS / name
    args = [path]
    if "solver" in options:
        args += ["--solver", options["solver"]]
    if "mode" in options:
        args += ["--mode", options["mode"]]
    if "max_iterations" in options:
        args += ["--max-iterations", options["max_iterations"]]
    if options.get("guess_violation_peaks") is False:
        args += ["--no-guess"]
    run = run_cli(cli, *args)
    if run.returncode == 2 and "not available yet" in run.stderr:
        pytest.skip("this zmpc executable does not offer " + " ".join(map(str, args[1:])))
    expected = json.loads(run.stdout)
    got = zmpc.solve(json.loads(path.read_text()), **options)
    assert without_time(got) == without_time(expected)
    # The CLI exits 1 exactly when the status is not solved; the dict says which.
    assert run.returncode == (0 if got["status"] == "solved" else 1), run.stderr
    if "max_iterations" in options:
        assert got["status"] == "iteration_limit"
        assert got["iterations"] == options["max_iterations"]


def test_every_form_of_the_problem_gives_the_same_result():
    path = PROBLEMS / "straight_walk.json"
    text = path.read_text()
    forms = [text, json.loads(text), zmpc.Problem.read(path), path]
    results = [without_time(zmpc.solve(f)) for f in forms]
    assert all(r == results[0] for r in results[1:])
    assert results[0]["status"] == "solved" and results[0]["solver"] == "as"
    # The text is the CLI's layout.
    assert zmpc.solve_json(text).startswith('{\n  "status": "solved"')


def test_solve_dict_matches_the_solver_objects():
    p = zmpc.Problem.read(PROBLEMS / "straight_walk.json")
    d = zmpc.solve(p)
    s = zmpc.ActiveSetSolver(p.samples)
    assert s.solve(p) == zmpc.SolveStatus.solved
    check_solution(p, s.solution)
    samples = d["samples"]
    assert len(samples) == p.samples
    np.testing.assert_array_equal([q["jerk"] for q in samples], s.solution.jerk)
    np.testing.assert_array_equal([q["zmp"] for q in samples], s.solution.zmp)
    np.testing.assert_array_equal([q["com"] for q in samples], s.solution.com(p))
    np.testing.assert_array_equal([q["velocity"] for q in samples], s.solution.velocity)
    assert d["objective"] == zmpc.objective(p, s.solution)
    assert d["iterations"] == s.info.iterations
    assert d["kkt"]["stationarity"] == zmpc.compute_kkt_residuals(p, s.solution).stationarity
    # solution_to_json writes the same document.
    text = zmpc.solution_to_json(p, s.solution, s.info, "as")
    assert without_time(json.loads(text)) == without_time(d)


def test_bad_input_raises_the_message_the_cli_prints(cli, tmp_path):
    d = json.loads((PROBLEMS / "straight_walk.json").read_text())
    d["preview"][12]["T"] = -0.01
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(d))
    run = run_cli(cli, bad)
    assert run.returncode == 2
    with pytest.raises(ValueError) as e:
        zmpc.solve(bad)  # a path: messages prefixed by the file name, as the CLI's
    assert run.stderr.strip() == "zmpc: " + str(e.value)
    assert str(e.value) == f"{bad}: preview[12].T = -0.01: must lie in [min_T, max_T] seconds"
    with pytest.raises(ValueError) as e:
        zmpc.solve(d)
    assert str(e.value) == "preview[12].T = -0.01: must lie in [min_T, max_T] seconds"


@pytest.mark.parametrize("document, message", [
    ('{"weights": {}}', r"^weights.zmp: required key is missing"),
    ('{"weights": ', r"^invalid JSON"),
    ("[1, 2]", r"^top level: expected an object, got an array"),
    ("", r"^invalid JSON: the input is empty"),
])
def test_bad_documents_raise_value_error(document, message):
    with pytest.raises(ValueError, match=message):
        zmpc.solve(document)


def test_unbounded_and_non_finite_values_in_a_dict():
    d = json.loads((PROBLEMS / "straight_walk.json").read_text())
    d["preview"][0]["zmp_min"][0] = None  # null: unbounded, as in the file format
    assert zmpc.solve(d)["status"] == "solved"
    d["preview"][2]["h"] = float("nan")  # json.dumps writes NaN: not JSON, named
    with pytest.raises(ValueError, match=r"^invalid JSON .*preview\[2\]\.h"):
        zmpc.solve(d)


def test_solver_options_are_checked_as_the_cli_does():
    text = (PROBLEMS / "straight_walk.json").read_text()
    assert "as" in zmpc.available_solvers() and "dense" in zmpc.available_solvers()
    with pytest.raises(ValueError, match=r"^solver='qp': unknown solver \(available: as"):
        zmpc.solve(text, solver="qp")
    with pytest.raises(ValueError, match=r"^mode='exact': solver 'dense' has no modes"):
        zmpc.solve(text, solver="dense", mode="exact")
    with pytest.raises(ValueError, match=r"^mode='fast': unknown mode of solver 'as'"):
        zmpc.solve(text, mode="fast")
    with pytest.raises(ValueError, match=r"^max_iterations: solver 'dense' has no iteration"):
        zmpc.solve(text, solver="dense", max_iterations=3)
    with pytest.raises(ValueError, match=r"^max_iterations = 0: must be at least 1"):
        zmpc.solve(text, max_iterations=0)
    with pytest.raises(ValueError,
                       match=r"^guess_violation_peaks: solver 'dense' has no cold-start guess"):
        zmpc.solve(text, solver="dense", guess_violation_peaks=False)
    with pytest.raises(TypeError, match=r"^guess_violation_peaks = 0: expected True or False"):
        zmpc.solve(text, guess_violation_peaks=0)
    assert zmpc.solve(text, guess_violation_peaks=np.False_)["status"] == "solved"
    with pytest.raises(TypeError, match=r"^problem: expected a dict or a JSON string"):
        zmpc.solve(42)
