#!/usr/bin/python3
"""Walk a scenario in closed loop with zmpc and plot it with matplotlib (docs/python.md).

usage: walk_and_plot.py [SCENARIO.yaml] [--out walk.png]

Default scenario: examples/straight.yaml. Writes one PNG: the top view (feet, ZMP, CoM and
capture point), x and y against time with the support's extent, and the solve time and
iterations of every QP. Exits 1 if the walk fell or a QP was not solved.
Run from the build tree with PYTHONPATH=BUILD/python, or after `cmake --install`.
"""

import argparse
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from zmpc import walking  # noqa: E402

EXAMPLES = pathlib.Path(__file__).resolve().parents[1]


def rectangle(cx, cy, theta, hx, hy):
    """The closed outline of a rectangle (centre, angle, half sizes)."""
    local = np.array([[hx, -hy], [hx, hy], [-hx, hy], [-hx, -hy], [hx, -hy]])
    c, s = np.cos(theta), np.sin(theta)
    return local @ np.array([[c, s], [-s, c]]) + [cx, cy]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(EXAMPLES / "straight.yaml"))
    parser.add_argument("--out", default="walk.png", help="the PNG to write")
    args = parser.parse_args()

    scenario = walking.load_scenario(args.scenario)
    walk = walking.simulate(scenario)
    tr, steps, qp, summary = walk["trajectory"], walk["footsteps"], walk["solver"], \
        walk["summary"]
    print(walk["summary_text"], end="")

    fig = plt.figure(figsize=(12, 10), constrained_layout=True)
    grid = fig.add_gridspec(3, 2, height_ratios=[1.2, 1, 0.8])
    top = fig.add_subplot(grid[0, :])
    foot = scenario.robot.foot
    for i in range(len(steps["x"])):
        outline = rectangle(steps["x"][i], steps["y"][i], steps["theta"][i],
                            foot.length / 2, foot.width / 2)
        colour = "tab:blue" if steps["side"][i] == "left" else "tab:red"
        top.fill(outline[:, 0], outline[:, 1], color=colour, alpha=0.12)
        top.plot(outline[:, 0], outline[:, 1], color=colour, lw=0.8)
        top.annotate(str(i), (steps["x"][i], steps["y"][i]), ha="center", va="center",
                     fontsize=7, color=colour)
    top.plot(tr["zmp_x"], tr["zmp_y"], color="tab:green", lw=1.2, label="ZMP")
    top.plot(tr["com_x"], tr["com_y"], color="black", lw=1.5, label="CoM")
    top.plot(tr["capture_x"], tr["capture_y"], color="tab:purple", lw=0.8, ls=":",
             label="capture point")
    top.set_aspect("equal", adjustable="datalim")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title(f"{summary['scenario'] or args.scenario}: top view "
                  f"({'fell' if summary['fell'] else 'walked to the end'}); "
                  "left feet blue, right feet red")
    top.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)

    t = tr["t"]
    for column, axis in enumerate("xy"):
        ax = fig.add_subplot(grid[1, column])
        # The support rectangle's extent along the world axis (the range of its corners).
        c, s = np.abs(np.cos(tr["support_theta"])), np.abs(np.sin(tr["support_theta"]))
        hx, hy = tr["support_max_x"], tr["support_max_y"]
        reach = c * hx + s * hy if axis == "x" else s * hx + c * hy
        centre = tr[f"support_{axis}"]
        ax.fill_between(t, centre - reach, centre + reach, step="post", color="0.85",
                        label="support (safety margin in)")
        ax.plot(t, tr[f"zmp_{axis}"], color="tab:green", lw=1.0, label="ZMP")
        ax.plot(t, tr[f"com_{axis}"], color="black", lw=1.3, label="CoM")
        ax.set_xlabel("t [s]")
        ax.set_ylabel(f"{axis} [m]")
        ax.legend(loc="best", fontsize=7)
        ax.grid(alpha=0.3)
    ax = fig.add_subplot(grid[2, :])
    ax.semilogy(qp["t"], qp["time_us"], color="tab:orange", lw=0.8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("solve time [us]", color="tab:orange")
    ax.grid(alpha=0.3)
    twin = ax.twinx()
    twin.step(qp["t"], qp["iterations"], where="post", color="tab:blue", lw=0.6)
    twin.set_ylabel("iterations", color="tab:blue")
    ax.set_title(f"{summary['qps']} QPs ({summary['solver']}, N = "
                 f"{summary['preview']['samples']}): solve time median "
                 f"{summary['solve_time_us']['median']:.0f} us, p90 "
                 f"{summary['solve_time_us']['p90']:.0f} us; iterations mean "
                 f"{summary['iterations']['mean']:.2f}", fontsize=9)
    pathlib.Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=110)
    print(f"wrote {args.out}")
    return 0 if summary["failures"] == 0 and not summary["fell"] else 1


if __name__ == "__main__":
    sys.exit(main())
