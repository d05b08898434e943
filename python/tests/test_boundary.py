"""The Python API at its input boundary (issue 7, docs/robustness.md Sec. 1): sizes, numbers,
arrays, guesses and paths that are wrong give a ValueError or TypeError whose one-line
message names the field and the value; bad values inside a problem give a ValueError from
validate() and status invalid_problem from every solver, with finite output; never a
crash, an abort, a giant allocation or a silent NaN."""

import math

import numpy as np
import pytest

import zmpc
from zmpc import walking
from conftest import PROBLEMS, SCENARIOS, random_problem, straight_walk

SOLVERS = [("as", lambda n: zmpc.ActiveSetSolver(n)), ("dense", lambda n: zmpc.DenseSolver(n))]
if zmpc.HAVE_INTERIOR_POINT:
    SOLVERS.append(("ip", lambda n: zmpc.InteriorPointSolver(n)))


def one_line_error(kind, call, *parts):
    """Runs call(), which must raise `kind` with a one-line message containing every part."""
    with pytest.raises(kind) as e:
        call()
    message = str(e.value)
    assert "\n" not in message, message
    for part in parts:
        assert part in message, (part, message)
    return message


# ---- sizes --------------------------------------------------------------------------------

SIZE_CASES = [
    # (constructor, field, bad value, exception)
    (lambda v: zmpc.Solution(n=v), "n", -1, ValueError),
    (lambda v: zmpc.Solution(n=v), "n", 10 ** 6, ValueError),  # past max_samples
    (lambda v: zmpc.Solution(n=v), "n", 2 ** 40, ValueError),  # past a C int
    (lambda v: zmpc.Solution(n=v), "n", 2.5, TypeError),
    (lambda v: zmpc.Solution(n=v), "n", "3", TypeError),
    (lambda v: zmpc.Solution(n=v), "n", True, TypeError),
    (lambda v: zmpc.Solution(3, footsteps=v), "footsteps", 17, ValueError),
    (lambda v: zmpc.ActiveSet(v), "n", 2 ** 31, ValueError),
    (lambda v: zmpc.ActiveSet(v), "n", 10 ** 7, ValueError),
    (lambda v: zmpc.ActiveSet(4, footsteps=v), "footsteps", -1, ValueError),
    (lambda v: zmpc.ActiveSet(4).shift(v), "shift", 2 ** 33, ValueError),
    (lambda v: zmpc.ActiveSet(4).shift(1, v), "n", -1, ValueError),
    (lambda v: zmpc.ActiveSet(4).shift(1, v), "n", 10 ** 9, ValueError),
    (lambda v: zmpc.ActiveSet(4, 2).drop_footsteps(v, 2), "count", -1, ValueError),
    (lambda v: zmpc.ActiveSet(4, 2).drop_footsteps(1, v), "footsteps", 10 ** 9, ValueError),
    (lambda v: zmpc.ActiveSetSolver(v), "max_samples", 0, ValueError),
    (lambda v: zmpc.ActiveSetSolver(v), "max_samples", -5, ValueError),
    (lambda v: zmpc.ActiveSetSolver(v), "max_samples", 10 ** 6, ValueError),
    (lambda v: zmpc.ActiveSetSolver(v), "max_samples", 2 ** 63, ValueError),
    (lambda v: zmpc.ActiveSetSolver(v), "max_samples", 5.0, TypeError),
    (lambda v: zmpc.ActiveSetSolver(v), "max_samples", None, TypeError),
    (lambda v: zmpc.ActiveSetSolver(5, max_footsteps=v), "max_footsteps", 9, ValueError),
    (lambda v: zmpc.DenseSolver(v), "max_samples", 2001, ValueError),  # 490 MiB at 2000
    (lambda v: zmpc.DenseSolver(v), "max_samples", 100000, ValueError),
    (lambda v: zmpc.DenseSolver(5, max_footsteps=v), "max_footsteps", -1, ValueError),
]
if zmpc.HAVE_INTERIOR_POINT:
    SIZE_CASES += [
        (lambda v: zmpc.InteriorPointSolver(v), "max_samples", 10 ** 6, ValueError),
        (lambda v: zmpc.InteriorPointSolver(v), "max_samples", "10", TypeError),
        (lambda v: zmpc.InteriorPointSolver(5, max_footsteps=v), "max_footsteps", 100,
         ValueError),
    ]


@pytest.mark.parametrize("make, field, value, kind", SIZE_CASES)
def test_sizes_must_be_integers_within_the_limits(make, field, value, kind):
    one_line_error(kind, lambda: make(value), f"{field} = {value!r}")


def test_sizes_at_the_limits_are_accepted():
    assert zmpc.Solution(n=100000).samples == 100000
    assert zmpc.Solution(n=np.int64(3), footsteps=16).footstep_count == 16
    assert zmpc.ActiveSet(np.int32(4), footsteps=2).footsteps == 2
    assert zmpc.ActiveSet([[0, 1], [2, 0]]).count() == 2  # a list of rows is a states array
    assert zmpc.ActiveSetSolver(np.int16(7), max_footsteps=8).capacity == 7
    assert zmpc.DenseSolver(3).capacity == 3


def test_problem_with_more_samples_than_the_limit_is_refused_before_allocating():
    one_line_error(ValueError, lambda: zmpc.Problem(T=np.full(100001, 0.02), h=0.08, theta=0,
                                                    zmp_ref=[0, 0], zmp_min=[-1, -1],
                                                    zmp_max=[1, 1]),
                   "T: 100001 samples: more than max_samples = 100000")
    p = zmpc.Problem(T=np.full(100000, 0.02), h=0.08, theta=0, zmp_ref=[0, 0],
                     zmp_min=[-1, -1], zmp_max=[1, 1], initial=zmpc.InitialState(h=0.08))
    assert p.samples == 100000 and p.check() is None


# ---- numbers and arrays -------------------------------------------------------------------

FIELD_CASES = [
    # (assignment, field label, bad value, exception)
    (lambda v: zmpc.Weights(zmp=v), "Weights.zmp", "x", TypeError),
    (lambda v: zmpc.Weights(jerk=v), "Weights.jerk", 1 + 2j, TypeError),
    (lambda v: zmpc.Weights(velocity=v), "Weights.velocity", [1.0], TypeError),
    (lambda v: setattr(zmpc.Weights(), "acceleration", v), "Weights.acceleration", None,
     TypeError),
    (lambda v: zmpc.InitialState(zmp=v), "InitialState.zmp", [1, 2, 3], ValueError),
    (lambda v: zmpc.InitialState(velocity=v), "InitialState.velocity", "ab", TypeError),
    (lambda v: zmpc.InitialState(h=v), "InitialState.h", "0.08", TypeError),
    (lambda v: zmpc.FootstepVariable(shift_min=v), "FootstepVariable.shift_min",
     np.zeros((2, 2)), ValueError),
    (lambda v: zmpc.ActiveSetSettings(max_iterations=v), "ActiveSetSettings.max_iterations",
     2.5, TypeError),
    (lambda v: zmpc.ActiveSetSettings(max_iterations=v), "ActiveSetSettings.max_iterations",
     2 ** 40, ValueError),
    (lambda v: zmpc.ActiveSetSettings(check_kkt=v), "ActiveSetSettings.check_kkt", "yes",
     TypeError),
    (lambda v: zmpc.ActiveSetSettings(mode=v), "ActiveSetSettings.mode", "exact", TypeError),
    (lambda v: zmpc.DenseSettings(refinement_steps=v), "DenseSettings.refinement_steps", -2 ** 40,
     ValueError),
    (lambda v: zmpc.ProblemLimits(max_samples=v), "ProblemLimits.max_samples", 1e5, TypeError),
    (lambda v: zmpc.PreviewSample(T=v), "PreviewSample.T", "0.02", TypeError),
    (lambda v: walking.PreviewSettings(samples=v), "PreviewSettings.samples", 2 ** 40,
     ValueError),
    (lambda v: walking.PreviewSettings(period=v), "PreviewSettings.period", 0.02, TypeError),
    (lambda v: walking.Timing(single_support=v), "Timing.single_support", "0.7", TypeError),
]
if zmpc.HAVE_INTERIOR_POINT:
    FIELD_CASES.append((lambda v: zmpc.InteriorPointSettings(max_iterations=v),
                        "InteriorPointSettings.max_iterations", 1.5, TypeError))


@pytest.mark.parametrize("assign, label, value, kind", FIELD_CASES)
def test_fields_refuse_wrong_types_on_one_line(assign, label, value, kind):
    one_line_error(kind, lambda: assign(value), f"{label} = ")


def test_fields_take_numpy_scalars_and_keep_their_values():
    w = zmpc.Weights(zmp=np.float32(1.5), velocity=np.int64(3), jerk=2)
    assert (w.zmp, w.velocity, w.jerk) == (1.5, 3.0, 2.0)
    s = zmpc.ActiveSetSettings(max_iterations=np.int64(7), check_kkt=np.bool_(False))
    assert s.max_iterations == 7 and s.check_kkt is False
    i = zmpc.InitialState(h=0.08, zmp=(0.1, -0.2))
    np.testing.assert_array_equal(i.zmp, [0.1, -0.2])
    # Infinite shift limits are legal (unbounded), so infinities pass the setters.
    f = zmpc.FootstepVariable(shift_max=[0.05, np.inf])
    assert f.shift_max[1] == np.inf


PROBLEM_ARRAY_CASES = [
    ("T", np.zeros((20, 2)), ValueError, "T: expected an array of shape (20,) or a scalar"),
    ("zmp_ref", np.zeros((20, 3)), ValueError, "zmp_ref: expected an array of shape (20, 2)"),
    ("h", "abc", ValueError, "h: expected an array of numbers"),
    ("theta", [None] * 20, TypeError, "theta: expected an array of numbers"),
    ("zmp_min", {"a": 1}, TypeError, "zmp_min: expected an array of numbers"),
]


@pytest.mark.parametrize("field, value, kind, message", PROBLEM_ARRAY_CASES)
def test_problem_arrays_of_the_wrong_shape_or_type(field, value, kind, message):
    p = random_problem(3, samples=20)
    one_line_error(kind, lambda: setattr(p, field, value), message)
    args = dict(T=p.T, h=p.h, theta=p.theta, zmp_ref=p.zmp_ref, zmp_min=p.zmp_min,
                zmp_max=p.zmp_max)
    args[field] = value
    with pytest.raises((ValueError, TypeError)) as e:
        zmpc.Problem(**args)
    assert "\n" not in str(e.value) and field in str(e.value)


def set_field(p, field, value):
    """Sets one entry (sample 4, axis 1 where there are two) of a problem field."""
    if field.startswith("weights."):
        w = p.weights
        setattr(w, field.split(".")[1], value)
        p.weights = w
    elif field.startswith("initial."):
        init = p.initial
        name = field.split(".")[1]
        if name == "h":
            init.h = value
        else:
            v = np.array(getattr(init, name))
            v[1] = value
            setattr(init, name, v)
        p.initial = init
    else:
        a = getattr(p, field).copy()
        if a.ndim == 1:
            a[4] = value
        else:
            a[4, 1] = value
        setattr(p, field, a)


NON_FINITE_FIELDS = ["T", "h", "theta", "zmp_ref", "zmp_min", "zmp_max", "weights.zmp",
                     "weights.velocity", "weights.acceleration", "weights.jerk", "initial.h",
                     "initial.zmp", "initial.velocity", "initial.acceleration"]


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, 1e300])
@pytest.mark.parametrize("field", NON_FINITE_FIELDS)
def test_non_finite_or_absurd_values_are_a_status_never_nan(field, value):
    p = random_problem(5, samples=12)
    set_field(p, field, value)
    if (field == "zmp_min" and value == -math.inf) or (field == "zmp_max" and value == math.inf):
        assert p.check() is None  # unbounded: legal
        return
    message = p.check()
    assert message is not None and "\n" not in message
    name = field.split(".")[-1]
    assert name in message, message
    one_line_error(ValueError, p.validate, name)
    for label, make in SOLVERS:
        s = make(12)
        assert s.solve(p) == zmpc.SolveStatus.invalid_problem, label
        assert s.info.message == message, label
        for array in (s.solution.state, s.solution.jerk, s.solution.bound_multiplier):
            assert np.all(np.isfinite(array)), label


def test_footstep_variable_values_are_checked():
    p = random_problem(6, samples=12)
    p.footsteps = [zmpc.FootstepVariable(weight=math.nan)]
    p.footstep_index = np.where(np.arange(12) >= 6, 0, -1)
    p.footstep_share = np.where(np.arange(12) >= 6, 1.0, 0.0)
    message = p.check()
    assert message is not None and "footsteps[0].weight" in message, message
    s = zmpc.ActiveSetSolver(12, max_footsteps=1)
    assert s.solve(p) == zmpc.SolveStatus.invalid_problem
    assert np.all(np.isfinite(s.solution.state))
    one_line_error(ValueError, lambda: setattr(p, "footstep_index", np.full(12, 0.5)),
                   "footstep_index[0, 0] = 0.5: must be an integer")
    one_line_error(ValueError, lambda: setattr(p, "footstep_index", np.full(12, np.nan)),
                   "footstep_index[0, 0] = nan")


# ---- solves with guesses of the wrong size ------------------------------------------------

def expect_sane(solver, problem):
    """Whatever the status, the output is finite; solved means the KKT residuals hold."""
    status = solver.status
    assert status in (zmpc.SolveStatus.solved, zmpc.SolveStatus.iteration_limit,
                      zmpc.SolveStatus.numerical_failure, zmpc.SolveStatus.invalid_problem)
    sol = solver.solution
    assert np.all(np.isfinite(sol.state)) and np.all(np.isfinite(sol.jerk))
    if status == zmpc.SolveStatus.solved:
        assert zmpc.compute_kkt_residuals(problem, sol).max_relative() < 1e-6


@pytest.mark.parametrize("guess_samples", [0, 1, 11, 13, 40])
def test_hot_and_warm_starts_with_wrong_sized_guesses(guess_samples):
    p = random_problem(7, samples=12, outside=0.3)
    hot = zmpc.ActiveSetSolver(40)
    hot.solve(p, zmpc.ActiveSet(guess_samples))
    expect_sane(hot, p)
    hot.solve(p, np.ones((guess_samples, 2)))
    expect_sane(hot, p)
    previous = zmpc.Solution(guess_samples)
    hot.solve(p, zmpc.ActiveSet(12), previous)
    expect_sane(hot, p)
    if zmpc.HAVE_INTERIOR_POINT:
        warm = zmpc.InteriorPointSolver(40)
        warm.solve(p, zmpc.Solution(guess_samples))
        expect_sane(warm, p)


def test_warm_start_from_non_finite_guesses():
    p = random_problem(8, samples=12, outside=0.3)
    guess = zmpc.Solution(12)
    guess.state = np.full((12, 6), np.nan)
    guess.jerk = np.full((12, 2), np.inf)
    hot = zmpc.ActiveSetSolver(12)
    hot.solve(p, zmpc.ActiveSet(12), guess)
    expect_sane(hot, p)
    if zmpc.HAVE_INTERIOR_POINT:
        warm = zmpc.InteriorPointSolver(12)
        warm.solve(p, guess)
        expect_sane(warm, p)


def test_solve_arguments_of_the_wrong_type():
    s = zmpc.ActiveSetSolver(5)
    one_line_error(TypeError, lambda: s.solve({"T": 1}), "problem = {'T': 1}")
    one_line_error(TypeError, lambda: s.solve(None), "problem = None")
    one_line_error(TypeError, lambda: zmpc.ActiveSetSolver(5, settings="fast"),
                   "settings = 'fast'")
    one_line_error(ValueError, lambda: s.solve(random_problem(1, samples=5), np.zeros((5, 3))),
                   "active_set: expected an array of shape (N, 2)")
    if zmpc.HAVE_INTERIOR_POINT:
        ip = zmpc.InteriorPointSolver(5)
        one_line_error(TypeError, lambda: ip.solve(random_problem(1, samples=5), np.zeros(3)),
                       "guess = array(")


def test_solve_options_of_the_wrong_type():
    text = (PROBLEMS / "straight_walk.json").read_text()
    one_line_error(TypeError, lambda: zmpc.solve(text, mode=3), "mode = 3")
    one_line_error(TypeError, lambda: zmpc.solve(text, max_iterations=2.5),
                   "max_iterations = 2.5")
    one_line_error(ValueError, lambda: zmpc.solve(text, max_iterations=2 ** 40),
                   f"max_iterations = {2 ** 40}")
    one_line_error(ValueError, lambda: zmpc.solve(text, max_iterations=0),
                   "max_iterations = 0: must be at least 1")
    assert zmpc.solve(text, max_iterations=np.int64(50))["status"] in ("solved",
                                                                      "iteration_limit")


# ---- paths --------------------------------------------------------------------------------

def test_paths():
    straight = SCENARIOS / "straight.yaml"
    assert walking.load_scenario(straight).name == "straight"
    assert walking.load_scenario(str(straight).encode()).name == "straight"  # bytes: a path
    one_line_error(ValueError, lambda: walking.load_scenario(str(straight) + "\0.txt"),
                   "path = ", "contains a NUL character")
    one_line_error(TypeError, lambda: walking.load_scenario(42), "path = 42",
                   "expected a str or os.PathLike")
    one_line_error(ValueError, lambda: walking.load_scenario(str(straight) + ".missing"),
                   "cannot open")
    problem = next(PROBLEMS.glob("*.json"))
    assert zmpc.read_problem_file(str(problem).encode()).samples > 0
    one_line_error(ValueError, lambda: zmpc.read_problem_file(str(problem) + "\0"),
                   "contains a NUL character")
    one_line_error(ValueError, lambda: zmpc.solve(problem.with_name(problem.name + "\0")),
                   "problem = ", "contains a NUL character")


def test_scenario_text_with_control_characters_gives_one_line():
    text = (SCENARIOS / "straight.yaml").read_text()
    one_line_error(ValueError, lambda: walking.parse_scenario(
        text.replace("com_height: 0.8", 'com_height: "0.8\\nx"')),
                   "robot.com_height = 0.8\\nx: must be a number")


def test_a_scenario_changed_in_code_is_still_checked_by_the_simulation():
    sc = walking.load_scenario(SCENARIOS / "straight.yaml")
    sc.preview.samples = 10 ** 8  # a giant preview: refused, not allocated
    with pytest.raises(ValueError) as e:
        walking.simulate(sc)
    assert "\n" not in str(e.value) and "samples" in str(e.value), str(e.value)


# ---- indices and values that would read or write past what they name -----------------------

def with_footsteps(count):
    p = straight_walk(10)
    p.footsteps = [zmpc.FootstepVariable() for _ in range(count)]
    return p


@pytest.mark.parametrize("count,index", [(0, 0), (2, 2), (2, 7), (1, 10 ** 8)])
def test_footstep_indices_naming_no_variable_are_refused(count, index):
    # support_shift, compute_kkt_residuals and objective sum over the named variables: an
    # index past them was a read out of bounds (garbage, or a segfault).
    p = with_footsteps(count)
    index_array = np.full((len(p), 2), -1)
    index_array[3, 1] = index
    p.footstep_index = index_array
    p.footstep_share = np.where(index_array >= 0, 0.5, 0.0)
    s = zmpc.Solution(len(p), footsteps=count)
    part = "footstep_index[3, 1] = %d" % index
    one_line_error(ValueError, lambda: p.support_shift(np.zeros((count, 2))), part)
    one_line_error(ValueError, lambda: zmpc.compute_kkt_residuals(p, s), part)
    one_line_error(ValueError, lambda: zmpc.objective(p, s), part)


@pytest.mark.parametrize("method", ["foot_rectangle", "landing", "lift_off"])
@pytest.mark.parametrize("i", [-1, 12, -10 ** 8, 10 ** 8])
def test_plan_footstep_indices_are_checked(method, i):
    plan = walking.load_scenario(SCENARIOS / "straight.yaml").plan()
    assert len(plan.footsteps) == 12
    one_line_error(IndexError, lambda: getattr(plan, method)(i), "%s: i = %d" % (method, i),
                   "[0, 12)")
    getattr(plan, method)(11)  # the last one is fine


def test_solve_of_an_empty_problem_gives_the_readers_message():
    p = zmpc.Problem(T=np.zeros(0), h=0.08, theta=0, zmp_ref=np.zeros((0, 2)),
                     zmp_min=(-1, -1), zmp_max=(1, 1))
    for solver in zmpc.available_solvers():
        one_line_error(ValueError, lambda: zmpc.solve(p, solver=solver),
                       "preview.size = 0: the preview needs at least one sample")


@pytest.mark.parametrize("field,value,name", [
    ("T", math.nan, "preview[4].T = nan"), ("h", math.inf, "preview[4].h = inf"),
    ("zmp_ref", math.nan, "preview[4].zmp_ref.x = nan"),
    ("zmp_min", math.nan, "preview[4].zmp_min.x = nan")])
def test_problems_json_cannot_hold_are_not_written(field, value, name):
    # JSON has no NaN: written as null it read back as another problem, or not at all.
    p = straight_walk(10)
    values = getattr(p, field)
    values[4] = value  # (N,) or, a row, (N, 2)
    if values.ndim == 2:
        values[4, 1] = 0.0
    setattr(p, field, values)
    one_line_error(ValueError, lambda: p.to_json(), name, "not finite")
    one_line_error(ValueError, lambda: p.to_dict(), name, "not finite")


def test_an_infinite_bound_is_still_written_as_null():
    p = straight_walk(3)
    p.zmp_min = np.full((3, 2), -math.inf)
    assert zmpc.Problem.from_json(p.to_json()).to_json() == p.to_json()
    assert p.to_dict()["preview"][0]["zmp_min"] == [None, None]


@pytest.mark.parametrize("height", [math.nan, -1.0, 0.0, math.inf])
def test_a_height_profile_must_be_positive_and_finite(height):
    one_line_error(ValueError, lambda: walking.HeightProfile(height),
                   "height must be positive and finite")


def test_dense_settings_bind_the_self_check():
    s = zmpc.DenseSettings(check_kkt=False, kkt_tolerance=1e-8)
    assert s.check_kkt is False and s.kkt_tolerance == 1e-8
    assert "kkt_tolerance" in repr(s)
    assert zmpc.DenseSolver(10, s).settings.kkt_tolerance == 1e-8


@pytest.mark.parametrize("change,field", [
    (lambda sc: setattr(sc.weights, "zmp", math.nan), "weights.zmp"),
    (lambda sc: setattr(sc.weights, "jerk", -1.0), "weights.jerk"),
    (lambda sc: setattr(sc.fall, "margin", math.nan), "fall.margin"),
    (lambda sc: setattr(sc.robot, "com_height", math.inf), "robot.com_height")])
def test_a_scenario_changed_in_code_gets_the_readers_ranges(change, field):
    # Before: a walk of invalid QPs reported as a fall, or a NaN fall test ("FELL").
    sc = walking.load_scenario(SCENARIOS / "straight.yaml")
    change(sc)
    one_line_error(ValueError, lambda: walking.simulate(sc), "scenario: " + field + " = ")


def test_value_types_copy_and_deepcopy():
    import copy
    values = [zmpc.Weights(zmp=3.0), zmpc.InitialState(h=0.05),
              zmpc.ActiveSetSettings(max_iterations=7), zmpc.DenseSettings(kkt_tolerance=1e-7),
              zmpc.ActiveSet(4)]
    if zmpc.HAVE_INTERIOR_POINT:
        values.append(zmpc.InteriorPointSettings(max_iterations=9))
    for v in values:
        for c in (copy.copy(v), copy.deepcopy(v)):
            assert type(c) is type(v) and c is not v
            assert repr(c) == repr(v)


# ---- pybind11's own argument errors ---------------------------------------------------------

def extension_callables():
    """(label, callable) for every public function and class of the extension, and every
    public method of an instance built without arguments, as `zmpc` exports them."""
    out = []
    for name in dir(zmpc._zmpc):
        value = getattr(zmpc, name, None)
        if name.startswith("_") or value is None or not callable(value):
            continue
        out.append((name, value))
        if isinstance(value, type) and not hasattr(value, "__members__"):
            try:
                instance = value()
            except TypeError:
                continue
            for attr in dir(value):
                member = getattr(instance, attr)
                if not attr.startswith("_") and callable(member) and attr != "solve":
                    out.append((name + "." + attr, member))
    return out


def test_arguments_no_overload_takes_give_one_line_type_errors():
    """pybind11 lists the signatures and the arguments on several lines; zmpc's wrappers put
    them on one line, naming the call (the solvers' solve() converts its own arguments)."""
    checked = 0
    for label, call in extension_callables():
        for args in [(object(),), (object(), object()), (None, None, None)]:
            try:
                call(*args)
            except TypeError as e:
                message = str(e)
                assert "\n" not in message, (label, message)
                if "no overload takes these arguments" in message:
                    checked += 1
                    assert "invoked with" in message, (label, message)
            except Exception:  # other errors are the subject of the tests above
                pass
    assert checked >= 40, checked
    one_line_error(TypeError, lambda: zmpc.compute_kkt_residuals(None, None),
                   "compute_kkt_residuals(): no overload takes these arguments (supported: "
                   "(problem: Problem, solution: Solution, weights: Optional[Weights] = None) "
                   "-> KktResiduals); invoked with: None, None")
    one_line_error(TypeError, lambda: zmpc.Weights(1.0), "Weights(): no overload", "1.0")
