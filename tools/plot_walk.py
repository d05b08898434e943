#!/usr/bin/python3
"""Plots of a `zmpc walk` output directory (docs/walking.md, Sec. 9).

usage: plot_walk.py DIR [--format png|svg]

Reads DIR/trajectory.csv, footsteps.csv, solver.csv and summary.json; writes
  top_view.png     footprints (full foot and the safety-margin rectangle), ZMP, CoM and
                   capture point paths; with footstep adaptation, the planned footprints
                   (grey) and arrows to where the feet landed;
  time_series.png  x and y of the CoM and the ZMP against time with the support
                   rectangle's extent along each world axis, the ZMP in the support
                   rectangle's own frame against its bounds, and c^z when it varies;
  solve_time.png   solve time, iterations and active-set size per QP.
Exit codes: 0 done, 2 bad usage or unreadable input, 3 matplotlib (or numpy) missing.
"""

import csv
import json
import math
import os
import sys


def fail(message, code=2):
    sys.stderr.write("plot_walk.py: %s\n" % message)
    sys.exit(code)


def read_csv(path):
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        fail("%s: %s" % (path, e.strerror))
    if not rows:
        fail("%s: no rows" % path)
    return rows


def column(rows, name, convert=float):
    return [convert(r[name]) for r in rows]


def rectangle_outline(cx, cy, theta, hx, hy):
    c, s = math.cos(theta), math.sin(theta)
    pts = [(hx, -hy), (hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy)]
    return ([cx + c * x - s * y for x, y in pts], [cy + s * x + c * y for x, y in pts])


def main():
    args = sys.argv[1:]
    fmt = "png"
    if "--format" in args:
        i = args.index("--format")
        if i + 1 >= len(args) or args[i + 1] not in ("png", "svg"):
            fail("--format takes png or svg")
        fmt = args[i + 1]
        del args[i:i + 2]
    if len(args) != 1:
        fail("usage: plot_walk.py DIR [--format png|svg]")
    out = args[0]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail("matplotlib is not available (%s): no plots" % e, 3)

    traj = read_csv(os.path.join(out, "trajectory.csv"))
    steps = read_csv(os.path.join(out, "footsteps.csv"))
    solver = read_csv(os.path.join(out, "solver.csv"))
    try:
        with open(os.path.join(out, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        fail("summary.json: %s" % e)
    title = summary.get("scenario") or os.path.basename(os.path.normpath(out))
    if summary.get("fell"):
        title += "  (FELL at t = %.2f s)" % summary["fall"]["time_s"]

    t = column(traj, "t")
    com_x, com_y = column(traj, "com_x"), column(traj, "com_y")
    zmp_x, zmp_y = column(traj, "zmp_x"), column(traj, "zmp_y")
    cap_x, cap_y = column(traj, "capture_x"), column(traj, "capture_y")
    sx, sy, st = column(traj, "support_x"), column(traj, "support_y"), column(traj,
                                                                             "support_theta")
    hx, hy = column(traj, "support_max_x"), column(traj, "support_max_y")

    # Top view. The foot size is recovered from the single-support rows' margin rectangle
    # and the summary-free footsteps.csv positions; the full foot is drawn from the scenario
    # numbers when present in the summary, else only the margin rectangle.
    fig, ax = plt.subplots(figsize=(10, 6))
    single = [i for i, r in enumerate(traj) if r["phase_kind"] == "single"]
    margin_half = (hx[single[0]], hy[single[0]]) if single else (hx[0], hy[0])
    foot = summary.get("foot")
    # Footstep adaptation: the planned footprints in grey, an arrow to where each landed.
    adapted = "planned_x" in steps[0] and any(
        abs(float(r["x"]) - float(r["planned_x"])) > 1e-9 or
        abs(float(r["y"]) - float(r["planned_y"])) > 1e-9 for r in steps)
    if adapted:
        for k, r in enumerate(steps):
            px, py, pth = float(r["planned_x"]), float(r["planned_y"]), float(r["planned_theta"])
            half = (foot["length"] / 2, foot["width"] / 2) if foot else margin_half
            ox, oy = rectangle_outline(px, py, pth, *half)
            ax.plot(ox, oy, color="0.55", lw=0.9, ls=(0, (2, 2)),
                    label="planned footprint" if k == 0 else None)
            x, y = float(r["x"]), float(r["y"])
            if math.hypot(x - px, y - py) > 1e-3:
                ax.annotate("", (x, y), (px, py),
                            arrowprops=dict(arrowstyle="->", color="0.35", lw=0.8))
    for r in steps:
        x, y, th = float(r["x"]), float(r["y"]), float(r["theta"])
        color = "tab:blue" if r["side"] == "left" else "tab:red"
        if foot:
            ox, oy = rectangle_outline(x, y, th, foot["length"] / 2, foot["width"] / 2)
            ax.plot(ox, oy, color=color, lw=1.2)
        ox, oy = rectangle_outline(x, y, th, *margin_half)
        ax.plot(ox, oy, color=color, lw=0.8, ls="--")
        ax.annotate(r["index"], (x, y), fontsize=7, ha="center", va="center", color=color)
    ax.plot(zmp_x, zmp_y, color="tab:green", lw=1.2, label="ZMP")
    ax.plot(com_x, com_y, color="black", lw=1.5, label="CoM")
    ax.plot(cap_x, cap_y, color="tab:orange", lw=0.8, ls=":", label="capture point")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title + ": top view (left blue, right red; dashed: ZMP constraint" +
                 ("; grey: planned)" if adapted else ")"))
    ax.legend(loc="best", fontsize=8)
    ax.grid(True, lw=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "top_view." + fmt), dpi=130)
    plt.close(fig)

    # Time series.
    com_z = column(traj, "com_z")
    varying_height = max(com_z) - min(com_z) > 1e-9
    rows = 3 if varying_height else 2
    fig, axes = plt.subplots(rows, 2, figsize=(13, 3.2 * rows), sharex=True)
    for col, (name, com, zmp, centre) in enumerate(
            (("x", com_x, zmp_x, sx), ("y", com_y, zmp_y, sy))):
        a = axes[0][col]
        # The rectangle's extent along the world axis: a necessary bound on the ZMP.
        ext = [abs(math.cos(th)) * ax_ + abs(math.sin(th)) * ay_ if col == 0 else
               abs(math.sin(th)) * ax_ + abs(math.cos(th)) * ay_
               for th, ax_, ay_ in zip(st, hx, hy)]
        lo = [c - e for c, e in zip(centre, ext)]
        hi = [c + e for c, e in zip(centre, ext)]
        a.fill_between(t, lo, hi, color="0.85", step=None, label="support extent")
        a.plot(t, zmp, color="tab:green", lw=1.0, label="ZMP")
        a.plot(t, com, color="black", lw=1.3, label="CoM")
        a.set_ylabel(name + " [m]")
        a.set_title("world " + name)
        a.grid(True, lw=0.3)
        a.legend(loc="best", fontsize=7)
    # The ZMP in the support rectangle's frame, relative to its centre: the constraint.
    local = []
    for zx, zy, cx, cy, th in zip(zmp_x, zmp_y, sx, sy, st):
        c, s = math.cos(th), math.sin(th)
        dx, dy = zx - cx, zy - cy
        local.append((c * dx + s * dy, -s * dx + c * dy))
    for col, (name, half) in enumerate((("x", hx), ("y", hy))):
        a = axes[1][col]
        a.fill_between(t, [-h for h in half], half, color="0.85", label="bounds")
        a.plot(t, [p[col] for p in local], color="tab:green", lw=1.0, label="ZMP")
        a.set_ylabel("support-frame " + name + " [m]")
        a.set_title("ZMP in the support rectangle's frame, " + name)
        a.grid(True, lw=0.3)
        a.legend(loc="best", fontsize=7)
    if varying_height:
        axes[2][0].plot(t, com_z, color="black")
        axes[2][0].set_ylabel("c^z [m]")
        axes[2][0].set_title("CoM height")
        axes[2][0].grid(True, lw=0.3)
        speed = [math.hypot(vx, vy) for vx, vy in zip(column(traj, "com_vx"),
                                                       column(traj, "com_vy"))]
        axes[2][1].plot(t, speed, color="black")
        axes[2][1].set_ylabel("|cdot| [m/s]")
        axes[2][1].set_title("CoM horizontal speed")
        axes[2][1].grid(True, lw=0.3)
    for a in axes[-1]:
        a.set_xlabel("t [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "time_series." + fmt), dpi=110)
    plt.close(fig)

    # Solve time per QP.
    qt = column(solver, "t")
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.plot(qt, column(solver, "time_us"), ".", ms=2.5, color="tab:red", label="solve time")
    bad = [i for i, r in enumerate(solver) if r["status"] != "solved"]
    if bad:
        ax.plot([qt[i] for i in bad], [float(solver[i]["time_us"]) for i in bad], "x",
                color="black", label="not solved (%d)" % len(bad))
    ax.set_xlabel("t [s]")
    ax.set_ylabel("solve time [us]")
    ax.grid(True, lw=0.3)
    ax2 = ax.twinx()
    ax2.plot(qt, column(solver, "active_set_size", int), color="0.4", lw=0.8,
             label="active set size")
    ax2.plot(qt, column(solver, "iterations", int), color="tab:blue", lw=0.6,
             label="iterations")
    ax2.set_ylabel("count")
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="upper right", fontsize=8)
    st_ = summary.get("solve_time_us", {})
    ax.set_title("%s: %s, N = %s; median %.0f us, p90 %.0f us, max %.0f us" % (
        title, summary.get("solver"), summary.get("preview", {}).get("samples"),
        st_.get("median", 0), st_.get("p90", 0), st_.get("max", 0)))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "solve_time." + fmt), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
