#!/usr/bin/python3
"""Plots of a `zmpc bench` output directory (docs/bench.md, Sec. 6).

usage: plot_bench.py DIR [--format png|svg]

Reads DIR/bench.json; writes
  fig1.png       the paper's Fig. 1: time per QP along the walk (N = 75) for each solver, and
                 the number of active constraints at each QP (right axis);
  scaling.png    median time per QP against N (log-log) for each solver, p90 as the upper
                 whisker, with the fitted slope in the legend;
  scenarios.png  median time per QP per solver for uniform T / constant height and the
                 nonuniform-T and varying-height variants (the dense bars split into forming
                 and solving).
Exit codes: 0 done, 2 bad usage or unreadable input, 3 matplotlib (or numpy) missing.
"""

import json
import math
import os
import sys


def fail(message, code=2):
    sys.stderr.write("plot_bench.py: %s\n" % message)
    sys.exit(code)


STYLE = {  # the paper's Fig. 1: red diamonds (sparse, its solver), blue circles (dense)
    "as-paper": dict(color="tab:red", marker="D"),
    "as-cold": dict(color="tab:orange", marker="v"),
    "as-hot": dict(color="tab:purple", marker="^"),
    "ip": dict(color="tab:brown", marker="s"),
    "ip-paper": dict(color="tab:olive", marker="P"),
    "dense": dict(color="tab:blue", marker="o"),
}


def style(name):
    return STYLE.get(name, dict(color=None, marker="x"))


def machine_line(bench):
    m = bench.get("machine", {})
    ls, le = m.get("load_average_start", [0] * 3), m.get("load_average_end", [0] * 3)
    return "%s, %s cores, load %.1f -> %.1f (shared machine)%s" % (
        m.get("cpu", "?"), m.get("cores", "?"), ls[0], le[0],
        ", --quick" if bench.get("quick") else "")


def fig1(plt, bench, path):
    walk = bench["walk"]
    t = walk["t_s"]
    fig, ax = plt.subplots(figsize=(10, 6.5))
    for name, s in walk["solvers"].items():
        ts = [t[i] for i in s["qp_index"]]
        ax.plot(ts, s["time_us"], linestyle="none", markersize=3.5, markerfacecolor="none",
                label="%s (median %.3g us)" % (name, sorted(s["time_us"])[len(s["time_us"]) // 2]),
                **style(name))
        if "qp_us" in s:
            ax.plot(ts, s["qp_us"], linestyle="none", marker=".", markersize=2.5,
                    color=style(name)["color"], alpha=0.5, label="%s, QP solve only" % name)
    ax.set_yscale("log")
    ax.set_xlabel("time along the walk [s]")
    ax.set_ylabel("time per QP [us] (median over the passes)")
    ax.grid(True, which="both", alpha=0.3)
    ax2 = ax.twinx()
    ax2.plot(t, walk["active_set_exact"], "o", color="black", markersize=3,
             markerfacecolor="none", label="active constraints at the solution")
    paper = walk["solvers"].get("as-paper")
    if paper:
        ax2.plot([t[i] for i in paper["qp_index"]], paper["active_set"], "+", color="tab:green",
                 markersize=5, label="constraints activated by as-paper")
    ax2.set_ylabel("number of active constraints")
    ax2.set_ylim(bottom=0, top=max(4, 3 * max(walk["active_set_exact"] + [1])))
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper center", ncol=3,
              bbox_to_anchor=(0.5, -0.12))
    ax.set_title("The paper's walk, N = %d, T = 20 ms (cf. its Fig. 1)\n%s"
                 % (walk["N"], machine_line(bench)), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def scaling(plt, bench, path):
    figs = [f for f in bench["figures"] if f["scenario"] == "uniform"]
    slopes = {s["solver"]: s for s in bench["sweep"]["slopes"]}
    solvers = [s["name"] for s in bench["solvers"]]
    fig, ax = plt.subplots(figsize=(8, 6))
    for name in solvers:
        rows = sorted((f for f in figs if f["solver"] == name), key=lambda f: f["N"])
        if not rows:
            continue
        n = [f["N"] for f in rows]
        med = [f["median_us"] for f in rows]
        p90 = [f["p90_us"] for f in rows]
        sl = slopes.get(name, {})
        ax.errorbar(n, med, yerr=[[0] * len(med), [max(0, b - a) for a, b in zip(med, p90)]],
                    capsize=3, linewidth=1.2, markersize=5,
                    label="%s: slope %.2f (N >= 75: %.2f)"
                    % (name, sl.get("slope", float("nan")), sl.get("slope_N_ge_75", float("nan"))),
                    **style(name))
        if name == "dense" and all(f["qp_median_us"] for f in rows):
            ax.plot(n, [f["qp_median_us"] for f in rows], linestyle=":", marker="o",
                    markerfacecolor="none", color=style(name)["color"],
                    label="dense, QP solve only (what the paper timed)")
    ref_n = [min(f["N"] for f in figs), max(f["N"] for f in figs)]
    ax.set_xscale("log")
    ax.set_yscale("log")
    lo, hi = ax.get_ylim()
    for p, lab in ((1, "slope 1"), (3, "slope 3")):  # reference slopes from the lowest point
        base = lo * 1.5
        end = base * (ref_n[1] / ref_n[0]) ** p
        n_end = ref_n[1] if end <= hi else ref_n[0] * (hi / base) ** (1.0 / p)
        ax.plot([ref_n[0], n_end], [base, base * (n_end / ref_n[0]) ** p], color="gray",
                linewidth=0.6, linestyle="--")
        ax.text(n_end, base * (n_end / ref_n[0]) ** p, lab, fontsize=7, color="gray",
                ha="right", va="top")
    ax.set_ylim(lo, hi)
    for c in bench.get("crossovers", []):
        if c["N"] and c["sparse"] == "as-paper":
            ax.axvline(c["N"], color="gray", linewidth=0.6,
                       linestyle="-" if c["dense"] == "dense" else ":")
            ax.text(c["N"], lo * 1.1, " as-paper = %s\n at N = %.1f\n (%s)"
                    % (c["dense"], c["N"], c["method"]), fontsize=6, va="bottom")
    ax.set_xlabel("N (preview 1.5 s, T = 1.5 s / N)")
    ax.set_ylabel("time per QP [us]: median, whisker to p90")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title("Scaling over N\n%s" % machine_line(bench), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


def scenarios(plt, bench, path):
    names = [s["scenario"] for s in bench.get("scenarios", [])]
    if not names:
        return
    figs = {(f["scenario"], f["solver"]): f for f in bench["figures"] if f["N"] == 75}
    solvers = [s["name"] for s in bench["solvers"]]
    fig, ax = plt.subplots(figsize=(9, 5))
    width = 0.8 / len(names)
    colors = ["tab:gray", "tab:cyan", "tab:olive", "tab:pink", "tab:green"]
    for j, sc in enumerate(names):
        xs, ys, forms = [], [], []
        for i, name in enumerate(solvers):
            f = figs.get((sc, name))
            if not f:
                continue
            xs.append(i + (j - (len(names) - 1) / 2) * width)
            ys.append(f["median_us"])
            forms.append(f["form_median_us"])
        ax.bar(xs, ys, width, color=colors[j % len(colors)], label=sc)
        for x, y, fm in zip(xs, ys, forms):
            if fm:
                ax.bar([x], [fm], width, color="none", edgecolor="black", hatch="///",
                       linewidth=0.5)
            ax.text(x, y, "%.3g" % y, ha="center", va="bottom", fontsize=6, rotation=90)
    ax.bar([0], [0], color="none", edgecolor="black", hatch="///", label="dense: forming")
    ax.set_yscale("log")
    ax.set_xticks(range(len(solvers)))
    ax.set_xticklabels(solvers)
    ax.set_ylabel("median time per QP [us]")
    ax.legend(fontsize=7)
    ax.grid(True, axis="y", which="both", alpha=0.3)
    ax.set_title("Nonuniform T and varying CoM height (paper Sec. IV), N = 75\n%s"
                 % machine_line(bench), fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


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
        fail("usage: plot_bench.py DIR [--format png|svg]")
    out = args[0]
    try:
        with open(os.path.join(out, "bench.json")) as f:
            bench = json.load(f)
    except (OSError, ValueError) as e:
        fail("bench.json: %s" % e)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        fail("matplotlib is not available (%s): no plots" % e, 3)
    try:
        fig1(plt, bench, os.path.join(out, "fig1." + fmt))
        scaling(plt, bench, os.path.join(out, "scaling." + fmt))
        scenarios(plt, bench, os.path.join(out, "scenarios." + fmt))
    except (KeyError, TypeError, IndexError) as e:
        fail("bench.json lacks or garbles a field: %r" % (e,))
    return 0


if __name__ == "__main__":
    sys.exit(main())
