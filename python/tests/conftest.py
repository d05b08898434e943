"""Shared helpers of the Python tests: paths, the CLI, seeded problems, and an independent
numpy check of a solution against the problem data (the dynamics of eq. 1.3 and the
bounds), so that array layouts are checked without trusting the C++ residuals alone."""

import os
import pathlib

import numpy as np
import pytest

import zmpc

SOURCE_DIR = pathlib.Path(os.environ.get("ZMPC_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
PROBLEMS = SOURCE_DIR / "examples" / "problems"
SCENARIOS = SOURCE_DIR / "examples"
KKT_TOLERANCE = 1e-9  # as tests/solvers/test_active_set.cpp


@pytest.fixture
def cli():
    """The built `zmpc` executable (CTest passes ZMPC_CLI), else the test is skipped."""
    path = os.environ.get("ZMPC_CLI")
    if not path or not os.access(path, os.X_OK):
        pytest.skip("ZMPC_CLI is not set to the zmpc executable")
    return path


def straight_walk(samples, samples_per_step=8, step=0.1, width=0.1, T=0.1, offset=0):
    """tests/support/random_problem.cpp's straight_walk: a regular forward walk."""
    k = np.arange(1, samples + 1)
    footstep = (k + offset) // samples_per_step
    side = np.where(footstep % 2 == 1, 0.5, -0.5) * width
    centre = np.column_stack([step * footstep, np.where(footstep == 0, 0.0, side)])
    half = np.array([0.045, 0.025])
    h = 0.8 / zmpc.GRAVITY
    return zmpc.Problem(T=T, h=h, theta=0.0, zmp_ref=centre, zmp_min=centre - half,
                        zmp_max=centre + half, initial=zmpc.InitialState(h=h))


def random_problem(seed, samples=75, outside=0.0, push=0.0, rotate=True):
    """A seeded random walking problem in the spirit of tests/support/random_problem.cpp:
    footstep-like rotated rectangles lasting a random number of samples, random T and h,
    references that with probability `outside` lie far outside their rectangle."""
    rng = np.random.default_rng(seed)
    u = rng.uniform
    weights = zmpc.Weights(zmp=u(100, 5000), velocity=u(10, 300), acceleration=0.02,
                           jerk=u(0.2, 5))
    h0 = u(0.02, 0.1)
    initial = zmpc.InitialState(h=h0, zmp=u(-0.02, 0.02, 2), velocity=push * u(-1, 1, 2),
                                acceleration=u(-0.1, 0.1, 2))
    T = np.empty(samples)
    h = np.empty(samples)
    theta = np.empty(samples)
    ref = np.empty((samples, 2))
    lo = np.empty((samples, 2))
    hi = np.empty((samples, 2))
    centre = initial.zmp.copy()
    angle = u(-np.pi, np.pi) if rotate else 0.0
    half = np.array([0.06, 0.04])
    remaining = 0
    height = h0
    nominal = np.clip(1.6 / samples, 0.005, 0.1)
    for k in range(samples):
        if remaining == 0:
            remaining = 1 + int(u(0, 12))
            if k > 0:
                centre = centre + [u(-0.05, 0.25), u(-0.15, 0.15)]
                if rotate:
                    angle += u(-0.6, 0.6)
            half = np.array([u(0.005, 0.1), u(0.005, 0.08)])
        remaining -= 1
        T[k] = nominal * u(0.5, 1.5)
        height = np.clip(height + 0.02 * T[k] * u(-1, 1), 0.02, 0.1)
        h[k] = height
        theta[k] = angle
        R = rotation(angle)
        local_centre = R.T @ centre
        lo[k] = local_centre - half
        hi[k] = local_centre + half
        local_ref = local_centre + u(-1, 1, 2) * half
        if u() < outside:
            local_ref = local_ref + u(-0.5, 0.5, 2)
        ref[k] = R @ local_ref
    return zmpc.Problem(T, h, theta, ref, lo, hi, weights=weights, initial=initial)


def rotation(theta):
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def simulate_states(problem, jerk):
    """The states x_1..x_N reached from problem.initial under `jerk` (N, 2), by the
    ZMP-form dynamics of eq. (1.3) written out here in numpy (include/zmpc/model/lipm.hpp):
    z' = z + T cd + (T^2/2 - (h' - h)) cdd + (T^3/6 - h' T) u, cd' = cd + T cdd + T^2/2 u,
    cdd' = cdd + T u. Returns (N, 6) rows (z_x, cd_x, cdd_x, z_y, cd_y, cdd_y)."""
    n = problem.samples
    T, h = problem.T, problem.h
    init = problem.initial
    x = np.array([[init.zmp[a], init.velocity[a], init.acceleration[a]] for a in range(2)])
    h_prev = init.h
    out = np.empty((n, 6))
    for k in range(n):
        t, hn = T[k], h[k]
        for a in range(2):
            z, cd, cdd = x[a]
            u = jerk[k, a]
            x[a] = [z + t * cd + (t * t / 2 - (hn - h_prev)) * cdd + (t ** 3 / 6 - hn * t) * u,
                    cd + t * cdd + t * t / 2 * u, cdd + t * u]
        out[k, :3], out[k, 3:] = x[0], x[1]
        h_prev = hn
    return out


def bound_violation(problem, zmp):
    """How far R(theta_k)^T z_k leaves [zmp_min, zmp_max] (largest, >= 0)."""
    local = np.array([rotation(t).T @ z for t, z in zip(problem.theta, zmp)])
    below = problem.zmp_min - local
    above = local - problem.zmp_max
    return max(0.0, float(np.max(below)), float(np.max(above)))


def check_solution(problem, solution, tolerance=1e-8):
    """Asserts, from the problem data alone, that the solution follows the dynamics and
    keeps the ZMP within its bounds, and that the C++ KKT residuals are small."""
    states = simulate_states(problem, solution.jerk)
    scale = max(1.0, float(np.max(np.abs(states))))
    assert np.max(np.abs(states - solution.state)) < tolerance * scale
    assert bound_violation(problem, solution.zmp) < tolerance
    r = zmpc.compute_kkt_residuals(problem, solution)
    assert r.max_relative() < KKT_TOLERANCE, r
