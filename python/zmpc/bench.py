"""The benchmark runner of `zmpc bench` (docs/bench.md) from Python.

    from zmpc import bench
    result = bench.run_bench(quick=True, progress=print)    # what `zmpc bench --quick` runs
    result.to_dict()        # bench.json as a dict
    print(result.table())   # the tables the CLI prints

    sequence = bench.make_walk_sequence(bench.paper_walk(steps=3))
    sequence.problems       # the QPs as zmpc.Problem objects, to try other solvers on
    bench.run_sequence(sequence, ["as-cold", "as-hot"], repeats=3)

Both runs release the GIL; Ctrl-C stops them at the next progress line (KeyboardInterrupt).
Empty when the library was built without the runner (zmpc.HAVE_BENCH is False).
"""

from . import _zmpc

if _zmpc.HAVE_BENCH:
    from ._zmpc.bench import (  # noqa: F401  (re-exported)
        OBJECTIVE_TOLERANCE,
        Accuracy,
        BenchOptions,
        BenchResult,
        Grid,
        QpCase,
        RunOptions,
        WalkSequence,
        WalkSetup,
        discretisation_scenarios,
        log_log_slope,
        make_walk_sequence,
        paper_walk,
        quantile,
        sample_times,
        solver_names,
        solver_table,
        summarize,
    )

    def run_bench(options=None, progress=None, **fields):
        """The whole benchmark of `zmpc bench`: a BenchOptions, or its fields as keywords
        (quick, repeats, sizes, solvers, steps, scenarios). `progress` is called with each
        progress line (the CLI prints them on stderr). Returns a BenchResult."""
        if options is None:
            options = BenchOptions(**fields)
        elif fields:
            raise TypeError("run_bench: give either options or fields, not both")
        return _zmpc.bench._run_bench(options, progress)

    def run_sequence(sequence, solvers=None, options=None, progress=None, **fields):
        """Times and checks solvers (names of solver_names(); None: those of solver_table()
        marked by_default, as `zmpc bench` without --solvers) on a WalkSequence,
        as the runner does for each sequence of `zmpc bench`. `options`: a RunOptions, or
        its fields as keywords. Returns a dict: setup, qps, t (per QP, s), the reference's
        active-set sizes and objectives, and "solvers": {name: {time_us, iterations,
        objective_error, ... per QP as arrays; time, best, cpu statistics; agrees}}."""
        if options is None:
            options = RunOptions(**fields)
        elif fields:
            raise TypeError("run_sequence: give either options or fields, not both")
        return _zmpc.bench._run_sequence(sequence, solvers, options, progress)
