#!/usr/bin/env python3
"""Figures of an uavrelay-experiment output directory (cf. paper Fig. 4-7).

usage: experiment_figures.py OUT_DIR FIG4_SCENARIO STEP_S

Reads OUT_DIR/summary.csv and OUT_DIR/traces/, writes into OUT_DIR:
  fig4_trajectories.png   trackers, relay and centre of mass, one panel per planner
  fig5_connectivity.png   connected share of the run vs range
  fig6_relative.png       relative connectivity (connected / feasible) vs range
  fig7_relative_box.png   relative multi-hop connectivity over scenarios (box plot)
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["center-of-mass", "single-hop", "nearest-point", "midpoint", "hybrid", "bridge"]
COLORS = {a: c for a, c in zip(ORDER, ["tab:gray", "tab:blue", "tab:green", "tab:orange", "tab:red", "tab:purple"])}
MULTI_HOP = ["nearest-point", "midpoint", "hybrid", "bridge"]


def read_summary(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def relative(row):
    if row["algorithm"] == "single-hop":
        conn, feas = int(row["star_connected_steps"]), int(row["star_feasible_steps"])
    else:
        conn, feas = int(row["graph_connected_steps"]), int(row["graph_feasible_steps"])
    return conn / feas if feas > 0 else 1.0


def algorithms_in(rows):
    present = {r["algorithm"] for r in rows}
    return [a for a in ORDER if a in present] + sorted(present - set(ORDER))


def per_range(rows, value):
    """{(algorithm, horizon): {range_km: mean over scenarios}}"""
    acc = defaultdict(lambda: defaultdict(list))
    for r in rows:
        acc[(r["algorithm"], int(r["horizon"]))][float(r["range_m"]) / 1000.0].append(value(r))
    return {k: {rk: sum(v) / len(v) for rk, v in d.items()} for k, d in acc.items()}


def line_figure(rows, value, ylabel, title, dst):
    data = per_range(rows, value)
    horizons = sorted({int(r["horizon"]) for r in rows})
    fig, ax = plt.subplots(figsize=(8, 5))
    styles = ["--", "-", ":", "-."]
    for a in algorithms_in(rows):
        for hi, h in enumerate(horizons):
            d = data.get((a, h))
            if not d:
                continue
            xs = sorted(d)
            ax.plot(xs, [100.0 * d[x] for x in xs], styles[hi % len(styles)], marker="o", ms=4,
                    color=COLORS.get(a), label=f"{a} F={h}")
    if value is not relative:
        bound = per_range(rows, lambda r: int(r["graph_feasible_steps"]) / int(r["steps"]))
        any_key = next(iter(bound))
        xs = sorted(bound[any_key])
        ax.plot(xs, [100.0 * bound[any_key][x] for x in xs], "k-", lw=2, alpha=0.4, label="multi-hop bound")
    ax.set_xlabel("communication range R [km]")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    plt.close(fig)


def box_figure(rows, dst):
    horizons = sorted({int(r["horizon"]) for r in rows})
    algs = [a for a in algorithms_in(rows) if a in MULTI_HOP]
    if not algs:
        return
    fig, ax = plt.subplots(figsize=(8, 5))
    data, labels, colors = [], [], []
    for a in algs:
        for h in horizons:
            vals = [100.0 * relative(r) for r in rows if r["algorithm"] == a and int(r["horizon"]) == h]
            if vals:
                data.append(vals)
                labels.append(f"{a}\nF={h}")
                colors.append(COLORS.get(a, "tab:gray"))
    box = ax.boxplot(data, labels=labels, patch_artist=True)
    for patch, c in zip(box["boxes"], colors):
        patch.set_facecolor(c)
        patch.set_alpha(0.5)
    ax.set_ylabel("relative multi-hop connectivity [%]")
    ax.set_title("Relative connectivity over scenarios and ranges (cf. paper Fig. 7)")
    ax.grid(alpha=0.3, axis="y")
    plt.setp(ax.get_xticklabels(), fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    plt.close(fig)


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    n = 0
    while rows and f"tracker{n + 1}_x_m" in rows[0]:
        n += 1
    relay = [(float(r["relay_x_m"]) / 1000, float(r["relay_y_m"]) / 1000) for r in rows]
    trackers = [[(float(r[f"tracker{i}_x_m"]) / 1000, float(r[f"tracker{i}_y_m"]) / 1000) for r in rows]
                for i in range(1, n + 1)]
    com = []
    for r in rows:
        xs = [float(r[f"est{i}_x_m"]) for i in range(1, n + 1)]
        ys = [float(r[f"est{i}_y_m"]) for i in range(1, n + 1)]
        com.append((sum(xs) / n / 1000, sum(ys) / n / 1000))
    return relay, trackers, com


def trajectories_figure(out, rows, scenario, dst):
    ranges = sorted({float(r["range_m"]) for r in rows if r["scenario"] == scenario})
    if not ranges:
        return
    rng = min(ranges, key=lambda x: abs(x - 100000.0))
    horizon = max(int(r["horizon"]) for r in rows)
    algs = [a for a in algorithms_in(rows) if a != "center-of-mass"]
    if not algs:
        return
    cols = 2 if len(algs) <= 4 else 3
    nrows = (len(algs) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5 * cols, 4.5 * nrows), squeeze=False)
    for ax, a in zip(axes.flat, algs):
        path = os.path.join(out, "traces", f"{scenario}_{rng / 1000:g}_{a}_F{horizon}.csv")
        if not os.path.exists(path):
            ax.set_visible(False)
            continue
        relay, trackers, com = read_trace(path)
        for i, t in enumerate(trackers):
            ax.plot([p[0] for p in t], [p[1] for p in t], lw=1, label=f"tracker {i + 1}")
        ax.plot([p[0] for p in com], [p[1] for p in com], "k:", lw=1, label="centre of mass")
        ax.plot([p[0] for p in relay], [p[1] for p in relay], color=COLORS.get(a, "k"), lw=1.5, label="relay")
        ax.set_title(f"{a}, F={horizon}")
        ax.set_xlabel("east [km]")
        ax.set_ylabel("north [km]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(algs):]:
        ax.set_visible(False)
    fig.suptitle(f"Scenario {scenario}, R = {rng / 1000:g} km (cf. paper Fig. 4)")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    plt.close(fig)


def main(out, scenario, step_s):
    del step_s  # shares are step counts; kept for a stable command line
    rows = read_summary(os.path.join(out, "summary.csv"))
    if not rows:
        return
    trajectories_figure(out, rows, scenario, os.path.join(out, "fig4_trajectories.png"))
    line_figure(rows, lambda r: int(r["graph_connected_steps"]) / int(r["steps"]),
                "connected share of the run [%]", "Connectivity vs range (cf. paper Fig. 5)",
                os.path.join(out, "fig5_connectivity.png"))
    line_figure(rows, relative, "relative connectivity [%]", "Relative connectivity vs range (cf. paper Fig. 6)",
                os.path.join(out, "fig6_relative.png"))
    box_figure(rows, os.path.join(out, "fig7_relative_box.png"))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]))
