"""zmpc: sparse MPC walking motion generation (Dimitrov, Sherikov, Wieber 2011).

The C++ library with numpy arrays in and out (docs/python.md):

    import zmpc
    problem = zmpc.Problem.read("examples/problems/straight_walk.json")
    solver = zmpc.ActiveSetSolver(problem.samples)
    status = solver.solve(problem)              # zmpc.SolveStatus.solved
    zmp = solver.solution.zmp                   # (N, 2)
    zmpc.compute_kkt_residuals(problem, solver.solution).max_relative()

    zmpc.solve(json.load(open("walk.json")))    # the dict `zmpc solve walk.json` prints

    from zmpc import walking
    walk = walking.simulate(walking.load_scenario("examples/straight.yaml"))
    walk["trajectory"]["com_x"], walk["summary"]["solved"]

Bad input raises ValueError with the C++ one-line message naming the field, the sample
index and the value. Solvers and the simulation release the GIL while they run.
"""

import json as _json

from . import _zmpc
from ._zmpc import (  # noqa: F401  (re-exported)
    GRAVITY,
    HAVE_BENCH,
    HAVE_INTERIOR_POINT,
    MAX_JSON_BYTES,
    ActiveSet,
    ActiveSetSettings,
    ActiveSetSolver,
    BoundState,
    DenseInfo,
    DenseSettings,
    DenseSolver,
    FootstepShare,
    FootstepVariable,
    InitialState,
    KktResiduals,
    PreviewSample,
    Problem,
    ProblemLimits,
    Solution,
    SolveInfo,
    SolveStatus,
    Weights,
    compute_kkt_residuals,
    objective,
    problem_from_json,
    problem_to_json,
    read_problem_file,
    solution_to_json,
    to_string,
)

if HAVE_INTERIOR_POINT:
    from ._zmpc import (  # noqa: F401
        InteriorPointSettings,
        InteriorPointSolver,
    )

__version__ = getattr(_zmpc, "__version__", "unknown")


# ---- one-line TypeErrors ------------------------------------------------------------------
# pybind11 reports arguments that no overload of a function takes in a TypeError of several
# lines (the signatures, then the arguments). The functions, constructors and methods of the
# extension raise it on one line instead, with the same content. `solve` converts its own
# arguments (one-line messages naming them) and is left unwrapped: it is the call a loop
# makes.

def _one_line_type_error(error, name=None):
    """pybind11's "incompatible arguments" TypeError on one line (`name` instead of the
    function's, e.g. "Weights()" for "__init__()"); None for other errors."""
    text = str(error)
    if "incompatible function arguments" not in text and \
            "incompatible constructor arguments" not in text:
        return None
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    name = name or lines[0].split(": ", 1)[0]
    signatures = [line.split(". ", 1)[1] for line in lines[1:]
                  if line.split(". ", 1)[0].isdigit()]
    invoked = next((line for line in lines if line.startswith("Invoked with")), "")
    message = "%s: no overload takes these arguments (supported: %s)%s" % (
        name, " | ".join(signatures), "; invoked with" + invoked[len("Invoked with"):]
        if invoked else "")
    return message.replace("zmpc._zmpc.", "")


def _one_line_errors(function, name=None):
    import functools

    @functools.wraps(function)
    def call(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except TypeError as e:
            short = _one_line_type_error(e, name)
            if short is None:
                raise
            raise TypeError(short) from None
    return call


def _wrap_class(cls, seen):
    if cls in seen:  # a class reachable twice is wrapped once
        return
    seen.add(cls)
    for attr, member in list(vars(cls).items()):
        if isinstance(member, type) and member.__module__.startswith("zmpc"):
            _wrap_class(member, seen)  # nested: ActiveSetSettings.Mode
        elif attr != "__init__" and (attr.startswith("_") or attr == "solve"):
            continue
        elif isinstance(member, staticmethod):
            setattr(cls, attr, staticmethod(_one_line_errors(member.__func__)))
        elif type(member).__name__ == "instancemethod":
            label = cls.__name__ + "()" if attr == "__init__" else None
            setattr(cls, attr, _one_line_errors(member.__func__, label))


def _wrap_extension():
    module, seen = globals(), set()
    for name, value in vars(_zmpc).items():
        if name.startswith("_") or not callable(value):
            continue
        if isinstance(value, type):
            _wrap_class(value, seen)
        elif module.get(name) is value:
            module[name] = _one_line_errors(value)


_wrap_extension()

from . import bench, walking  # noqa: E402,F401


def solve_json(problem, solver="as", mode=None, max_iterations=None, indent=2,
               guess_violation_peaks=True):
    """The JSON text that `zmpc solve` prints for `problem` (see solve())."""
    return _zmpc._solve_json(problem, solver, mode, max_iterations, indent,
                             guess_violation_peaks)


def solve(problem, solver="as", mode=None, max_iterations=None, guess_violation_peaks=True):
    """Solve one walking QP exactly as `zmpc solve` does and return the dict it prints.

    problem: the JSON problem of `zmpc solve` as a dict (json.load) or a JSON string, or a
        zmpc.Problem, or an os.PathLike naming a problem file. A dict or string is read
        strictly (docs/io.md): ValueError with the reader's message otherwise.
    solver: "as" (ActiveSetSolver, default settings, cold start), "ip"
        (InteriorPointSolver) or "dense" (DenseSolver), the names of `zmpc solve --solver`
        (available_solvers()).
    mode: for "as", "exact" (default) or "approximate"; for "ip", "primal-dual" (default)
        or "barrier" (--mode).
    max_iterations: the iteration limit (--max-iterations), for "as" and "ip".
    guess_violation_peaks: False is --no-guess, for "as": one bound per iteration from the
        feasible start instead of the violation-peak guess (the same optimum).

    Returns {"status", "solver", "objective", "iterations", "added", "removed",
    "active_set_size", "kkt": {...}, "time_us", ["message",] "samples": [{"jerk", "zmp",
    "com", "velocity", "acceleration"}, ...]}, built by the same C++ writer as the CLI's
    output. A solve that does not reach status "solved" still returns its dict (the CLI
    exits 1 then); check result["status"].
    """
    return _json.loads(solve_json(problem, solver, mode, max_iterations, indent=-1,
                                  guess_violation_peaks=guess_violation_peaks))


def available_solvers():
    """The solver names solve() accepts."""
    return _zmpc._available_solvers().split(", ")


__all__ = [name for name in dir() if not name.startswith("_")]
