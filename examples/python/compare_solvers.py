#!/usr/bin/python3
"""Compare the zmpc solvers on the same walking QPs (docs/python.md).

usage: compare_solvers.py [--repeat R] [--samples N ...] [PROBLEM.json ...]

Problems: the given JSON files (default examples/problems/*.json) and regular straight walks
of N samples (default N = 25 75 150 300; T = 1.5 s / N). Each solver solves each problem R
times from scratch; the table shows its status, iterations, the median solve time
(info.solve_time_us), the KKT residual recomputed from the problem data and how far its
objective lies above the best one. Then the closed loop of examples/straight.yaml, hot- and
cold-started. Exits 1 if a solver fails or misses the best objective by more than 1e-6
(relative); the approximate active set (the paper's Algorithm 1) is reported, not judged.
"""

import argparse
import pathlib
import statistics
import sys

import numpy as np

import zmpc
from zmpc import walking

EXAMPLES = pathlib.Path(__file__).resolve().parents[1]


def straight_walk(n, step=0.2, width=0.2, duration=1.5):
    """A regular forward walk seen by one preview window: a footstep every 0.8 s,
    alternating sides, the reference at the rectangle centres (as in the paper, Sec. VI)."""
    T = duration / n
    t = T * np.arange(1, n + 1)
    footstep = np.floor(t / 0.8).astype(int)
    side = np.where(footstep % 2 == 1, 0.5, -0.5) * width
    centre = np.column_stack([step * footstep, np.where(footstep == 0, 0.0, side)])
    half = np.array([0.09, 0.04])
    h = 0.8 / zmpc.GRAVITY
    return zmpc.Problem(T=T, h=h, theta=0.0, zmp_ref=centre, zmp_min=centre - half,
                        zmp_max=centre + half, initial=zmpc.InitialState(h=h))


def solvers(n):
    """(label, solver object, judged) for problems of n samples."""
    out = [("as exact", zmpc.ActiveSetSolver(n), True),
           ("as approximate",
            zmpc.ActiveSetSolver(n, zmpc.ActiveSetSettings.paper_approximate()), False),
           ("dense (Goldfarb-Idnani)", zmpc.DenseSolver(n), True)]
    if zmpc.HAVE_INTERIOR_POINT:
        out += [("ip primal-dual", zmpc.InteriorPointSolver(n), True),
                ("ip barrier (paper)",
                 zmpc.InteriorPointSolver(n, zmpc.InteriorPointSettings.paper_barrier()), True)]
    return out


def compare(name, problem, repeat):
    problem.validate()
    rows = []
    for label, solver, judged in solvers(problem.samples):
        times = []
        for _ in range(repeat):
            status = solver.solve(problem)
            times.append(solver.info.solve_time_us)
        solution = solver.solution
        rows.append((label, judged, status, solver.info.iterations, statistics.median(times),
                     zmpc.compute_kkt_residuals(problem, solution).max_relative(),
                     zmpc.objective(problem, solution)))
    best = min(r[6] for r in rows if r[2] == zmpc.SolveStatus.solved)
    print(f"\n{name} (N = {problem.samples})")
    print(f"  {'solver':<24} {'status':<17} {'iter':>5} {'time [us]':>10} {'kkt rel':>9} "
          f"{'f - f_best':>11}")
    ok = True
    for label, judged, status, iterations, time_us, kkt, f in rows:
        gap = (f - best) / max(1.0, abs(best))
        print(f"  {label:<24} {status.name:<17} {iterations:>5} {time_us:>10.1f} {kkt:>9.1e} "
              f"{gap:>11.1e}")
        if judged and (status != zmpc.SolveStatus.solved or gap > 1e-6):
            print(f"  ^ {label} failed or missed the optimum", file=sys.stderr)
            ok = False
    return ok


def closed_loop():
    print("\nclosed loop, examples/straight.yaml (active set, exact)")
    for hot in (True, False):
        scenario = walking.load_scenario(EXAMPLES / "straight.yaml")
        scenario.solver.hot_start = hot
        s = walking.simulate(scenario)["summary"]
        print(f"  {'hot ' if hot else 'cold'} start: {s['solved']}/{s['qps']} QPs solved, "
              f"iterations mean {s['iterations']['mean']:.2f} (max {s['iterations']['max']}), "
              f"solve time median {s['solve_time_us']['median']:.1f} us "
              f"(p90 {s['solve_time_us']['p90']:.1f})")
        if s["failures"] or s["fell"]:
            return False
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problems", nargs="*", type=pathlib.Path,
                        default=sorted((EXAMPLES / "problems").glob("*.json")))
    parser.add_argument("--samples", nargs="*", type=int, default=[25, 75, 150, 300])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    print("solvers:", ", ".join(label for label, _, _ in solvers(1)))
    ok = True
    for path in args.problems:
        ok &= compare(path.name, zmpc.Problem.read(path), args.repeat)
    for n in args.samples:
        ok &= compare("straight walk", straight_walk(n), args.repeat)
    ok &= closed_loop()
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
