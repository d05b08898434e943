#!/usr/bin/env python3
"""Writes the example problems of examples/problems/ (the input format of `zmpc solve`,
docs/io.md). Run from anywhere: python3 tools/make_example_problems.py"""

import json
import math
import pathlib

G = 9.81
HALF_FOOT = (0.045, 0.025)  # half length, half width of a foot rectangle [m]
OUT = pathlib.Path(__file__).resolve().parent.parent / "examples" / "problems"


def rectangle(centre, theta, half):
    """Bounds on R(theta)^T z for a rectangle of half sizes `half` centred at `centre`."""
    c, s = math.cos(theta), math.sin(theta)
    local = (c * centre[0] + s * centre[1], -s * centre[0] + c * centre[1])
    return ([local[0] - half[0], local[1] - half[1]], [local[0] + half[0], local[1] + half[1]])


def sample(T, h, theta, centre, half=HALF_FOOT):
    zmp_min, zmp_max = rectangle(centre, theta, half)
    return {"T": T, "h": h, "theta": theta, "zmp_ref": list(centre), "zmp_min": zmp_min,
            "zmp_max": zmp_max}


def write(name, problem):
    lines = ["{"]
    lines.append('  "weights": ' + json.dumps(problem["weights"]) + ",")
    lines.append('  "initial_state": ' + json.dumps(problem["initial_state"]) + ",")
    lines.append('  "preview": [')
    samples = [json.dumps(s) for s in problem["preview"]]
    lines += ["    " + s + ("," if i + 1 < len(samples) else "") for i, s in enumerate(samples)]
    lines += ["  ]", "}"]
    (OUT / name).write_text("\n".join(lines) + "\n")


def straight_walk():
    """N = 75, T = 20 ms, constant CoM height 0.8 m (the setting of the paper's Sec. VI):
    0.2 s of double support from rest, then single-support steps of 0.4 s and 0.15 m."""
    h = 0.8 / G
    weights = {"zmp": 2000.0, "velocity": 150.0, "acceleration": 0.02, "jerk": 1.0}
    initial = {"h": h, "zmp": [0.0, 0.0], "velocity": [0.0, 0.0], "acceleration": [0.0, 0.0]}
    preview = []
    for k in range(1, 76):
        if k <= 10:  # both feet: one rectangle around them
            preview.append(sample(0.02, h, 0.0, (0.0, 0.0), (HALF_FOOT[0], 0.075)))
            continue
        step = (k - 11) // 20  # 0: right foot at x = 0, 1: left foot at 0.15, ...
        y = -0.05 if step % 2 == 0 else 0.05
        preview.append(sample(0.02, h, 0.0, (0.15 * step, y)))
    return {"weights": weights, "initial_state": initial, "preview": preview}


def turning_walk():
    """A walk in progress along a left turn (a circle of radius 1 m around (0, 1)): steps of
    0.15 m every 0.5 s, the paper's variable sampling (10 samples of 20 ms, then 100 ms), and
    a CoM that lowers from 0.80 m to 0.76 m. The initial state is given by its CoM ("com"):
    at the start of the stance on the left foot, with the velocity and acceleration of a
    periodic LIPM gait (tau = sqrt(h), half step 0.075 m ahead, 0.05 m aside)."""
    h0 = 0.8 / G
    tau, a = math.sqrt(h0), 0.5 / (2.0 * math.sqrt(h0))
    velocity = [0.075 / (tau * math.tanh(a)), 0.05 / tau * math.tanh(a)]
    acceleration = [-0.075 / h0, -0.05 / h0]  # cddot = (c - z) / h, z at the foot centre
    weights = {"zmp": 2000.0, "velocity": 150.0, "acceleration": 0.02, "jerk": 1.0}
    initial = {"h": h0, "com": [0.0, 0.0], "velocity": velocity, "acceleration": acceleration}
    preview = []
    t = 0.0
    for k in range(1, 41):
        T = 0.02 if k <= 10 else 0.1
        t += T
        step = int(round(t, 9) // 0.5)  # a step every 0.5 s; a sample at 0.5 s is the next
        angle = 0.15 * step + 0.075  # foot position along the circle, and its heading
        side = 1.0 if step % 2 == 0 else -1.0  # left foot first
        radius = 1.0 - side * 0.05
        centre = (radius * math.sin(angle), 1.0 - radius * math.cos(angle))
        height = 0.80 - 0.04 * min(t / 2.0, 1.0)
        preview.append(sample(T, height / G, angle, centre))
    return {"weights": weights, "initial_state": initial, "preview": preview}


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    write("straight_walk.json", straight_walk())
    write("turning_walk.json", turning_walk())
