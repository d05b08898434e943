"""pickle of the value types (docs/python.md, "Pickle"): every field comes back bit for bit
(-0.0, NaN, infinite bounds), a pickled problem solves to the same bits in process and in a
multiprocessing pool, and malformed states give a one-line TypeError / ValueError naming
the type and the field, never a crash."""

import copy
import math
import multiprocessing
import pickle
import struct

import numpy as np
import pytest

import zmpc
from conftest import random_problem

INF = math.inf


def fingerprint(v):
    """Every field of a value, recursively, as exact data: floats as their 8 bytes, arrays
    as dtype, shape and bytes, zmpc objects as all their properties."""
    if isinstance(v, float):
        return ("float", struct.pack("<d", v))
    if isinstance(v, (bool, int, str)) or v is None:
        return (type(v).__name__, v)
    if isinstance(v, np.ndarray):
        return ("array", v.dtype.str, v.shape, v.tobytes())
    if isinstance(v, (list, tuple)):
        return (type(v).__name__, tuple(fingerprint(x) for x in v))
    if hasattr(type(v), "__members__"):  # a zmpc enum
        return (type(v).__name__, int(v))
    names = sorted(n for n in dir(type(v)) if isinstance(getattr(type(v), n), property))
    assert names, type(v)
    return (type(v).__name__, tuple((n, fingerprint(getattr(v, n))) for n in names))


def is_plain(state):
    """Only floats, ints, bools, str, tuples, lists and numeric numpy arrays."""
    if isinstance(state, (tuple, list)):
        return all(is_plain(x) for x in state)
    if isinstance(state, np.ndarray):
        return state.dtype.kind in "biuf"
    return isinstance(state, (bool, int, float, str))


def footstep_problem(seed=11, samples=30):
    """A valid problem with two footstep variables (one double support), -0.0 entries and
    infinite (unbounded) bounds."""
    p = random_problem(seed, samples=samples, outside=0.3)
    p.footsteps = [
        zmpc.FootstepVariable(weight=500.0, theta=-0.0, shift_min=(-INF, -0.05),
                              shift_max=(0.05, INF)),
        zmpc.FootstepVariable(weight=1e3 / 3, theta=0.3, shift_min=(-0.1, -0.0),
                              shift_max=(0.1, 0.2))]
    index = np.full((samples, 2), -1)
    share = np.zeros((samples, 2))
    index[10:20, 0], share[10:20, 0] = 0, 1.0
    index[20:, 0], share[20:, 0] = 1, 1.0
    index[20, 1], share[20, :] = 0, (0.25, 0.75)
    p.footstep_index, p.footstep_share = index, share
    lo, hi, theta, ref = p.zmp_min, p.zmp_max, p.theta, p.zmp_ref
    lo[3] = -INF
    hi[4] = INF
    theta[5] = -0.0
    ref[6, 1] = -0.0
    p.zmp_min, p.zmp_max, p.theta, p.zmp_ref = lo, hi, theta, ref
    assert p.check() is None
    return p


def solved(solver, problem):
    assert solver.solve(problem) == zmpc.SolveStatus.solved
    return solver


def values():
    """(name, value) of every picklable type, with unusual values in every field."""
    p = footstep_problem()
    as_solver = solved(zmpc.ActiveSetSolver(p.samples), p)
    dense = solved(zmpc.DenseSolver(p.samples), p)
    odd = as_solver.solution
    state, jerk = odd.state, odd.jerk
    state[0, 0], state[1, 2], jerk[2, 1] = -0.0, math.nan, -INF
    odd.state, odd.jerk = state, jerk
    invalid = random_problem(2, samples=8)
    invalid.T = -1.0
    failed = zmpc.ActiveSetSolver(8)
    failed.solve(invalid)
    with_footsteps = zmpc.ActiveSet([[0, 1], [2, 0], [1, 1]])
    with_footsteps.footstep_states = [[1, 0], [0, 2]]
    out = [
        ("Weights", zmpc.Weights(zmp=-0.0, velocity=5e-324, acceleration=math.nan, jerk=1e300)),
        ("Weights.inf", zmpc.Weights(zmp=INF, velocity=-INF)),
        ("InitialState", zmpc.InitialState(h=0.07, zmp=(-0.0, 1e-310), velocity=(INF, -INF),
                                           acceleration=(math.nan, 0.1))),
        ("FootstepVariable", zmpc.FootstepVariable(weight=123.5, theta=-0.0,
                                                   shift_min=(-INF, -0.2), shift_max=(INF, 0.0))),
        ("FootstepShare", zmpc.FootstepShare(3, -0.0)),
        ("PreviewSample", zmpc.PreviewSample(
            T=0.1, h=0.08, theta=-0.0, zmp_ref=(0.1, -0.0), zmp_min=(-INF, -0.1),
            zmp_max=(INF, 0.1), footsteps=[zmpc.FootstepShare(1, 0.25),
                                           zmpc.FootstepShare(0, 0.75)])),
        ("ProblemLimits", zmpc.ProblemLimits(max_samples=50, max_footsteps=3, min_T=1e-3,
                                             max_T=2.5, min_h=-0.0, max_h=INF,
                                             min_relative_b1=1e-9, max_abs_coordinate=1e3,
                                             max_weight=1e9)),
        ("KktResiduals", zmpc.compute_kkt_residuals(p, as_solver.solution)),
        ("KktResiduals.default", zmpc.KktResiduals()),
        ("Problem", p),
        ("Problem.plain", random_problem(4, samples=12)),
        ("Solution", odd),
        ("Solution.dense", dense.solution),
        ("Solution.empty", zmpc.Solution()),
        ("Solution.footsteps", zmpc.Solution(3, footsteps=16)),
        ("ActiveSet", as_solver.active_set),
        ("ActiveSet.footsteps", with_footsteps),
        ("ActiveSet.empty", zmpc.ActiveSet()),
        ("SolveInfo", as_solver.info),
        ("SolveInfo.failed", failed.info),
        ("SolveInfo.default", zmpc.SolveInfo()),
        ("DenseInfo", dense.dense_info),
        ("ActiveSetSettings", zmpc.ActiveSetSettings(
            mode=zmpc.ActiveSetSettings.Mode.approximate, max_iterations=17,
            multiplier_tolerance=1e-7, step_tolerance=-0.0, refinement_steps=0,
            refinement_tolerance=3e-12, accuracy_tolerance=2e-9, guess_violation_peaks=False,
            check_kkt=False, kkt_tolerance=5e-7, regularization=1e-5)),
        ("ActiveSetSettings.paper", zmpc.ActiveSetSettings.paper_approximate()),
        ("DenseSettings", zmpc.DenseSettings(max_iterations=99, feasibility_tolerance=1e-9,
                                             dependence_tolerance=-0.0, refinement_steps=5,
                                             check_kkt=False, kkt_tolerance=1e-4)),
    ]
    assert failed.info.status == zmpc.SolveStatus.invalid_problem and failed.info.message
    if zmpc.HAVE_INTERIOR_POINT:
        s = zmpc.InteriorPointSettings.paper_barrier()
        for i, name in enumerate(n for n in dir(s) if isinstance(getattr(type(s), n), property)
                                 and isinstance(getattr(s, n), float)):
            setattr(s, name, getattr(s, name) * (1 + 2 ** -40) + i * 1e-17)
        s.max_iterations, s.refinement_steps, s.max_backtracking, s.check_kkt = 33, 0, 7, False
        s.validate()
        out.append(("InteriorPointSettings", s))
        out.append(("InteriorPointSettings.fast", zmpc.InteriorPointSettings.fast()))
        ip = solved(zmpc.InteriorPointSolver(p.samples), p)
        out.append(("SolveInfo.ip", ip.info))
        out.append(("Solution.ip", ip.solution))
    return out


VALUES = values()
PICKLED_TYPES = {type(v).__name__ for _, v in VALUES}


def test_every_value_type_is_covered():
    expected = {"Weights", "InitialState", "FootstepVariable", "FootstepShare", "PreviewSample",
                "ProblemLimits", "KktResiduals", "Problem", "Solution", "ActiveSet", "SolveInfo",
                "DenseInfo", "ActiveSetSettings", "DenseSettings"}
    if zmpc.HAVE_INTERIOR_POINT:
        expected.add("InteriorPointSettings")
    assert PICKLED_TYPES == expected


def test_the_fingerprint_sees_every_bit():
    assert fingerprint(zmpc.Weights(zmp=0.0)) != fingerprint(zmpc.Weights(zmp=-0.0))
    a, b = zmpc.Solution(2), zmpc.Solution(2)
    b.state = np.where(np.arange(12).reshape(2, 6) == 7, -0.0, 0.0)
    assert fingerprint(a) != fingerprint(b)
    assert fingerprint(zmpc.ActiveSet(2)) != fingerprint(zmpc.ActiveSet(2, footsteps=1))


@pytest.mark.parametrize("name, value", VALUES, ids=[n for n, _ in VALUES])
@pytest.mark.parametrize("protocol", range(pickle.HIGHEST_PROTOCOL + 1))
def test_round_trips_are_bit_exact(name, value, protocol):
    data = pickle.dumps(value, protocol=protocol)
    back = pickle.loads(data)
    assert type(back) is type(value) and back is not value
    assert fingerprint(back) == fingerprint(value), name
    assert pickle.dumps(back, protocol=protocol) == data  # a stable state


@pytest.mark.parametrize("name, value", VALUES, ids=[n for n, _ in VALUES])
def test_copy_and_deepcopy_still_work(name, value):
    for c in (copy.copy(value), copy.deepcopy(value)):
        assert type(c) is type(value) and c is not value
        assert fingerprint(c) == fingerprint(value), name


@pytest.mark.parametrize("name, value", VALUES, ids=[n for n, _ in VALUES])
def test_states_are_versioned_plain_data(name, value):
    state = value.__getstate__()
    assert isinstance(state, tuple) and state[0] == 1 and type(state[0]) is int
    assert is_plain(state), (name, state)


SOLVERS = [("as", zmpc.ActiveSetSolver), ("dense", zmpc.DenseSolver)]
if zmpc.HAVE_INTERIOR_POINT:
    SOLVERS.append(("ip", zmpc.InteriorPointSolver))


@pytest.mark.parametrize("label, make", SOLVERS, ids=[s for s, _ in SOLVERS])
def test_a_pickled_problem_solves_to_the_same_bits(label, make):
    p = footstep_problem()
    q = pickle.loads(pickle.dumps(p))
    a, b = make(p.samples), make(p.samples)
    assert a.solve(p) == b.solve(q) == zmpc.SolveStatus.solved
    assert struct.pack("<d", a.info.objective) == struct.pack("<d", b.info.objective)
    assert fingerprint(a.solution) == fingerprint(b.solution)
    assert fingerprint(a.active_set) == fingerprint(b.active_set)
    settings = pickle.loads(pickle.dumps(a.settings))
    assert fingerprint(make(p.samples, settings).settings) == fingerprint(a.settings)


def pushed(push):
    """A straight walk pushed at sample 0 (initial velocity) by `push` m/s sideways."""
    p = random_problem(21, samples=40, rotate=False)
    init = p.initial
    init.velocity = (0.1, push)
    p.initial = init
    return p


def solve_in_worker(task):
    """Runs in a pool worker: the problem and settings arrive pickled, the results return
    pickled."""
    problem, settings = task
    solver = zmpc.ActiveSetSolver(problem.samples, settings)
    solver.solve(problem)
    return solver.info, solver.solution, solver.active_set, solver.info.objective


def test_a_family_of_pushed_walks_solves_in_a_pool_of_two_workers():
    settings = zmpc.ActiveSetSettings(kkt_tolerance=1e-8)
    tasks = [(pushed(v), settings) for v in (-0.3, -0.1, 0.0, 0.2, 0.4)]
    with multiprocessing.get_context("fork").Pool(2) as pool:
        results = pool.map_async(solve_in_worker, tasks).get(timeout=120)
    assert len(results) == len(tasks)
    for (problem, _), (info, solution, active_set, objective) in zip(tasks, results):
        local = zmpc.ActiveSetSolver(problem.samples, settings)
        assert local.solve(problem) == info.status == zmpc.SolveStatus.solved
        assert struct.pack("<d", objective) == struct.pack("<d", local.info.objective)
        assert struct.pack("<d", info.objective) == struct.pack("<d", local.info.objective)
        assert fingerprint(solution) == fingerprint(local.solution)
        assert fingerprint(active_set) == fingerprint(local.active_set)
        assert info.iterations == local.info.iterations


def test_an_invalid_problem_is_refused_in_the_parent_not_in_a_worker():
    p = pushed(0.0)
    p.T = np.where(np.arange(p.samples) == 3, -1.0, p.T)
    with pytest.raises(ValueError) as e:
        pickle.dumps(p)
    assert str(e.value).startswith("cannot pickle Problem: preview[3].T = -1: must lie in")
    with multiprocessing.get_context("fork").Pool(2) as pool:
        with pytest.raises(ValueError, match=r"cannot pickle Problem: preview\[3\]\.T = -1"):
            pool.map_async(solve_in_worker, [(p, zmpc.ActiveSetSettings())]).get(timeout=120)
    assert p.check() is not None and copy.deepcopy(p).check() == p.check()  # copies still work
    with pytest.raises(ValueError, match="cannot pickle ActiveSetSettings: "
                                         "ActiveSetSettings.max_iterations = 0"):
        pickle.dumps(zmpc.ActiveSetSettings(max_iterations=0))


def test_solvers_are_not_picklable():
    for _, make in SOLVERS:
        with pytest.raises(TypeError, match="cannot pickle"):
            pickle.dumps(make(5))


def zmpc_classes():
    """Every class of the extension module, nested ones (ActiveSetSettings.Mode) too."""
    found, todo = [], [zmpc._zmpc]
    while todo:
        for v in list(vars(todo.pop()).values()):
            if isinstance(v, type) and v.__module__.startswith("zmpc") and v not in found:
                found.append(v)
                todo.append(v)
    return found


# Protocols 0 and 1 made pybind11 abort (copyreg._reduce_ex) on any class without
# __reduce__: run in a child, so that an abort is a failure and not the end of the run.
# Every enum member round-trips at every protocol; the solvers are refused at every one.
PROTOCOL_CHECK = """
import pickle, sys, zmpc
sys.path.insert(0, %r)
from test_pickle import SOLVERS, zmpc_classes
enums = [c for c in zmpc_classes() if hasattr(c, "__members__")]
assert len(enums) >= 4, enums
for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
    for cls in enums:
        for member in cls.__members__.values():
            back = pickle.loads(pickle.dumps(member, protocol))
            assert type(back) is cls and int(back) == int(member), (cls, member, protocol)
    for _, make in SOLVERS:
        try:
            pickle.dumps(make(5), protocol)
        except TypeError as e:
            assert "cannot pickle" in str(e), e
        else:
            raise AssertionError("pickled a solver at protocol %%d" %% protocol)
print("ok", len(enums))
"""


def test_every_protocol_pickles_enums_and_refuses_solvers_without_aborting():
    import os
    import subprocess
    import sys
    here = os.path.dirname(os.path.abspath(__file__))
    r = subprocess.run([sys.executable, "-c", PROTOCOL_CHECK % here], capture_output=True,
                       text=True, timeout=120, env=dict(os.environ))
    assert r.returncode == 0, (r.returncode, r.stderr[-2000:])
    assert r.stdout.startswith("ok")


# ---- malformed states -----------------------------------------------------------------------

def state_of(name, change=None, cut=None, extra=(), **items):
    """A function giving the state of VALUES' `name`, items _i=value replaced, `change`
    applied, cut to `cut` items, `extra` appended (a function: so that this module loads
    even without pickle support)."""
    def make():
        state = list(dict(VALUES)[name].__getstate__())
        for key, v in items.items():
            state[int(key[1:])] = v
        if change:
            change(state)
        return tuple(state[:cut]) + extra
    return make


def nested(index, item, value):
    """A change replacing item `item` of the state's nested tuple at `index`."""
    def change(state):
        inner = list(state[index])
        inner[item] = value
        state[index] = tuple(inner)
    return change


def resize(index, rows):
    def change(state):
        state[index] = state[index][:rows]
    return change


P = footstep_problem().samples
MALFORMED = [
    # (type, state, exception, message parts)
    ("Weights", state_of("Weights", _0=2), ValueError,
     ["Weights state: format 2 is not supported (this zmpc reads format 1)"]),
    ("Weights", state_of("Weights", _0="1"), TypeError, ["Weights state: format = '1'"]),
    ("Weights", state_of("Weights", cut=4), ValueError,
     ["Weights state: 4 items, expected 5 (format, zmp, velocity, acceleration, jerk)"]),
    ("Weights", state_of("Weights", extra=(1.0,)), ValueError, ["Weights state: 6 items"]),
    ("Weights", {"zmp": 1.0}, TypeError, ["Weights state: expected a tuple (format, zmp"]),
    ("Weights", None, TypeError, ["Weights state: expected a tuple"]),
    ("Weights", state_of("Weights", _1="x"), TypeError,
     ["Weights.zmp = 'x': expected a real number, got str"]),
    ("Weights", state_of("Weights", _4=None), TypeError, ["Weights.jerk = None"]),
    ("InitialState", state_of("InitialState", _2=(1.0, 2.0, 3.0)), ValueError,
     ["InitialState.zmp = (1.0, 2.0, 3.0): expected an array of shape (2,)"]),
    ("InitialState", state_of("InitialState", _1=1j), TypeError, ["InitialState.h = 1j"]),
    ("FootstepVariable", state_of("FootstepVariable", _3="ab"), TypeError,
     ["FootstepVariable.shift_min = 'ab'"]),
    ("FootstepShare", state_of("FootstepShare", _1=0.5), TypeError,
     ["FootstepShare.index = 0.5: expected an integer"]),
    ("FootstepShare", state_of("FootstepShare", _1=2 ** 40), ValueError,
     ["FootstepShare.index = 1099511627776: must be in"]),
    ("PreviewSample", state_of("PreviewSample", _7=((0, 1.0),) * 3), ValueError,
     ["PreviewSample.footsteps: expected 2 items, got 3"]),
    ("PreviewSample", state_of("PreviewSample", _7=((0, 1.0), (1, "a"))), TypeError,
     ["PreviewSample.footsteps[1].share = 'a'"]),
    ("PreviewSample", state_of("PreviewSample", _7=5), TypeError,
     ["PreviewSample.footsteps = 5: expected a tuple of 2 items"]),
    ("ProblemLimits", state_of("ProblemLimits", _1=1.5), TypeError,
     ["ProblemLimits.max_samples = 1.5"]),
    ("KktResiduals", state_of("KktResiduals", _1="0"), TypeError,
     ["KktResiduals.stationarity = '0'"]),
    ("KktResiduals", state_of("KktResiduals", cut=-1), ValueError,
     ["KktResiduals state: 7 items, expected 8"]),
    # Problem: the constructor's checks, then validate()'s.
    ("Problem", state_of("Problem", _3=np.full(P, -1.0)), ValueError,
     ["Problem state: preview[0].T = -1: must lie in [min_T, max_T] seconds"]),
    ("Problem", state_of("Problem", _3=-1.0), ValueError, ["Problem state: preview[0].T = -1"]),
    ("Problem", state_of("Problem", nested(1, 1, math.nan)), ValueError,
     ["Problem state: weights.zmp = nan"]),
    ("Problem", state_of("Problem", nested(1, 4, -1.0)), ValueError,
     ["Problem state: weights.jerk = -1"]),
    ("Problem", state_of("Problem", nested(1, 2, "x")), TypeError,
     ["Problem.weights.velocity = 'x'"]),
    ("Problem", state_of("Problem", nested(1, 0, 3)), ValueError,
     ["Problem.weights state: format 3 is not supported"]),
    ("Problem", state_of("Problem", resize(2, 3)), ValueError,
     ["Problem.initial state: 3 items, expected 5 (format, h, zmp, velocity, acceleration)"]),
    ("Problem", state_of("Problem", resize(4, P - 1)), ValueError,
     ["Problem state: h: %d samples, but T has %d" % (P - 1, P)]),
    ("Problem", state_of("Problem", _4=np.zeros((P, 3))), ValueError,
     ["Problem state: h: expected an array of shape (%d,) or a scalar, got shape (%d, 3)"
      % (P, P)]),
    ("Problem", state_of("Problem", resize(6, P - 1)), ValueError,
     ["Problem state: zmp_ref: %d samples, but theta has %d" % (P - 1, P)]),
    ("Problem", state_of("Problem", _5="abc"), ValueError,
     ["Problem state: theta: expected an array of numbers"]),
    ("Problem", state_of("Problem", _7=[None] * P), TypeError,
     ["Problem state: zmp_min: expected an array of numbers"]),
    ("Problem", state_of("Problem", _9=5), TypeError,
     ["Problem.footsteps = 5: expected a list of FootstepVariable states"]),
    ("Problem", state_of("Problem", _9=[(1, 1.0, 0.0, (0, 0))]), ValueError,
     ["Problem.footsteps[0] state: 4 items, expected 5"]),
    ("Problem", state_of("Problem", _9=[]), ValueError,
     ["Problem state: preview[10].footsteps[0].index = 0"]),
    ("Problem", state_of("Problem", _9=[(1, 1e3, 0.0, (0.0, 0.0), (0.0, 0.0))] * 17), ValueError,
     ["Problem.footsteps: 17 variables: more than 16"]),
    ("Problem", state_of("Problem", _10=np.full((P, 2), 0.5)), ValueError,
     ["Problem state: footstep_index[0, 0] = 0.5: must be an integer >= -1"]),
    ("Problem", state_of("Problem", _11=None), ValueError,
     ["Problem state: footstep_share: required with footstep_index"]),
    ("Problem", state_of("Problem", _3=np.zeros(0), _4=np.zeros(0), _5=np.zeros(0),
                         _6=np.zeros((0, 2)), _7=np.zeros((0, 2)), _8=np.zeros((0, 2)),
                         _10=np.zeros((0, 2)), _11=np.zeros((0, 2))), ValueError,
     ["Problem state: preview.size = 0"]),
    ("Problem", state_of("Problem", _0=0), ValueError, ["Problem state: format 0"]),
    ("Problem", state_of("Problem", cut=-1), ValueError,
     ["Problem state: 11 items, expected 12 (format, weights, initial, T, h, theta"]),
    # Solution: the sizes of N and m must agree across the arrays.
    ("Solution", state_of("Solution", resize(2, P - 1)), ValueError,
     ["Solution.state: expected an array of shape (%d, 6), got shape (%d, 6)" % (P, P - 1)]),
    ("Solution", state_of("Solution", resize(4, 1)), ValueError,
     ["Solution.bound_multiplier: expected an array of shape (%d, 2)" % P]),
    ("Solution", state_of("Solution", resize(6, 1)), ValueError,
     ["Solution.footstep_multiplier: expected an array of shape (2, 2), got shape (1, 2)"]),
    ("Solution", state_of("Solution", _3=np.zeros((P, 2))), ValueError,
     ["Solution.dynamics_multiplier: expected an array of shape (%d, 6)" % P]),
    ("Solution", state_of("Solution", _5=np.zeros((17, 2)), _6=np.zeros((17, 2))), ValueError,
     ["Solution.footstep_shift: 17 footstep variables: more than 16"]),
    ("Solution", state_of("Solution", _1="jerk"), ValueError,
     ["Solution.jerk: expected an array of numbers"]),
    ("Solution", state_of("Solution", _1=np.zeros((100001, 2))), ValueError,
     ["Solution.jerk: 100001 samples: more than max_samples = 100000"]),
    ("ActiveSet", state_of("ActiveSet", _1=np.full((3, 2), 3)), ValueError,
     ["ActiveSet.states[0, 0] = 3: must be 0 (free), 1 (lower) or 2 (upper)"]),
    ("ActiveSet", state_of("ActiveSet", _2=np.zeros((2, 3))), ValueError,
     ["ActiveSet.footstep_states: expected an array of shape (N, 2), got shape (2, 3)"]),
    ("SolveInfo", state_of("SolveInfo", _1="fine"), ValueError,
     ["SolveInfo.status = 'fine': expected one of solved, iteration_limit"]),
    ("SolveInfo", state_of("SolveInfo", _1=0), TypeError,
     ["SolveInfo.status = 0: expected a name"]),
    ("SolveInfo", state_of("SolveInfo", _2=1.5), TypeError, ["SolveInfo.iterations = 1.5"]),
    ("SolveInfo", state_of("SolveInfo", _8=(1, 0.0)), ValueError,
     ["SolveInfo.kkt state: 2 items, expected 8"]),
    ("SolveInfo", state_of("SolveInfo", _9=3), TypeError,
     ["SolveInfo.message = 3: expected a str, got int"]),
    ("DenseInfo", state_of("DenseInfo", _0=-1), ValueError, ["DenseInfo state: format -1"]),
    # Settings: the setters' conversions, then validate().
    ("ActiveSetSettings", state_of("ActiveSetSettings", _1="fast"), ValueError,
     ["ActiveSetSettings.mode = 'fast': expected one of exact, approximate"]),
    ("ActiveSetSettings", state_of("ActiveSetSettings", _2=0), ValueError,
     ["ActiveSetSettings.max_iterations = 0: must be at least 1"]),
    ("ActiveSetSettings", state_of("ActiveSetSettings", _8="yes"), TypeError,
     ["ActiveSetSettings.guess_violation_peaks = 'yes': expected True or False"]),
    ("DenseSettings", state_of("DenseSettings", _6=math.nan), ValueError,
     ["DenseSettings.kkt_tolerance = nan"]),
    ("DenseSettings", state_of("DenseSettings", _1=2 ** 40), ValueError,
     ["DenseSettings.max_iterations = 1099511627776: must be in"]),
]
if zmpc.HAVE_INTERIOR_POINT:
    MALFORMED += [
        ("InteriorPointSettings", state_of("InteriorPointSettings", _1="newton"), ValueError,
         ["InteriorPointSettings.method = 'newton': expected one of primal_dual, barrier"]),
        ("InteriorPointSettings", state_of("InteriorPointSettings", _8=1.5), ValueError,
         ["InteriorPointSettings.step_fraction = 1.5"]),
        ("InteriorPointSettings", state_of("InteriorPointSettings", cut=-2), ValueError,
         ["InteriorPointSettings state: 20 items, expected 22"]),
    ]


def unpickle(type_name, state):
    """What pickle.loads does with a state: cls.__new__(cls), then __setstate__(state)."""
    cls = getattr(zmpc, type_name)
    obj = cls.__new__(cls)
    obj.__setstate__(state)
    return obj


@pytest.mark.parametrize("type_name, state, kind, parts", MALFORMED,
                         ids=["%s-%d" % (c[0], i) for i, c in enumerate(MALFORMED)])
def test_malformed_states_raise_one_line_errors_naming_the_field(type_name, state, kind, parts):
    with pytest.raises(kind) as e:
        unpickle(type_name, state() if callable(state) else state)
    message = str(e.value)
    assert "\n" not in message, message
    for part in parts:
        assert part in message, (part, message)


@pytest.mark.parametrize("name, value", VALUES, ids=[n for n, _ in VALUES])
def test_the_unchanged_states_restore(name, value):
    assert fingerprint(unpickle(type(value).__name__, value.__getstate__())) == fingerprint(value)


def test_a_state_may_come_as_lists_and_numpy_scalars():
    state = [np.int64(1), np.float64(-0.0), 2, np.float32(0.5), 1]
    w = unpickle("Weights", state)
    assert fingerprint(w) == fingerprint(zmpc.Weights(zmp=-0.0, velocity=2.0, acceleration=0.5,
                                                      jerk=1.0))
