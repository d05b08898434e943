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
    if "footsteps" in problem:
        lines.append('  "footsteps": [')
        steps = [json.dumps(f) for f in problem["footsteps"]]
        lines += ["    " + f + ("," if i + 1 < len(steps) else "") for i, f in enumerate(steps)]
        lines.append("  ],")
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


def pushed_footsteps(push=(0.6, 0.2)):
    """Footstep adaptation (paper Sec. IV-C, docs/io.md "Footstep variables"): the straight
    walk's setting (T = 20 ms, N = 75, h = 0.8 / 9.81), in mid single support on the right
    foot at (0, -0.05) when a push leaves the CoM at the foot with `push` [m/s]. The next
    three footsteps (left at (0.15, 0.05), right at (0.30, -0.05), left at (0.45, 0.05), 0.4 s
    each) are variables: mu = 1000, shifts within [-0.10, 0.15] x [-0.05, 0.10] m (forward, and
    outward); each 0.4 s starts with 80 ms of double support whose rectangle and shares
    interpolate between the two feet. The push is more than the fixed steps can absorb:
    the first two adapted footsteps reach their forward limit (the second its outward one
    too), the third stays within its bounds."""
    h = 0.8 / G
    weights = {"zmp": 2000.0, "velocity": 150.0, "acceleration": 0.02, "jerk": 1.0}
    initial = {"h": h, "com": [0.0, -0.05], "velocity": list(push), "acceleration": [0.0, 0.0]}
    feet = [(0.0, -0.05), (0.15, 0.05), (0.30, -0.05), (0.45, 0.05)]  # feet[i+1]: variable i
    footsteps = [{"weight": 1000.0, "theta": 0.0, "shift_min": [-0.10, -0.05],
                  "shift_max": [0.15, 0.10]} for _ in feet[1:]]
    preview = []
    for k in range(1, 76):
        if k <= 10:  # the rest of the single support on the right foot (fixed)
            preview.append(sample(0.02, h, 0.0, feet[0]))
            continue
        step = min((k - 11) // 20, 2)  # variable governing the single support
        j = (k - 11) - 20 * step  # samples into this step
        if j < 4:  # double support: from feet[step] to feet[step + 1]
            t = (j + 1) / 5.0
            a, b = feet[step], feet[step + 1]
            centre = (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
            half = (HALF_FOOT[0] + 0.5 * abs(b[0] - a[0]) * (1 - abs(2 * t - 1)),
                    HALF_FOOT[1] + 0.5 * abs(b[1] - a[1]) * (1 - abs(2 * t - 1)))
            s = sample(0.02, h, 0.0, centre, half)
            shares = [{"index": step, "share": round(t, 12)}]
            if step > 0:
                shares.append({"index": step - 1, "share": round(1.0 - t, 12)})
            s["footsteps"] = shares
        else:
            s = sample(0.02, h, 0.0, feet[step + 1])
            s["footsteps"] = [{"index": step, "share": 1.0}]
        preview.append(s)
    return {"weights": weights, "initial_state": initial, "footsteps": footsteps,
            "preview": preview}


if __name__ == "__main__":
    OUT.mkdir(parents=True, exist_ok=True)
    write("straight_walk.json", straight_walk())
    write("turning_walk.json", turning_walk())
    write("footsteps.json", pushed_footsteps())
