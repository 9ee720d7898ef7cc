#!/usr/bin/env python3
"""Figures of an uavrelay-experiment output directory (cf. paper Fig. 4-7).

usage: experiment_figures.py OUT_DIR FIG4_SCENARIO STEP_S

Reads OUT_DIR/summary.csv, outages.csv, provenance.csv and traces/, writes into OUT_DIR:
  fig4_trajectories.png   trackers, relay and centre of mass, one panel per planner
  fig5_connectivity.png   connected share of the run vs range
  fig6_relative.png       relative connectivity (connected / feasible) vs range
  fig7_relative_box.png   relative multi-hop connectivity over scenarios (box plot)
  fig8_outage_timeline.png  FIG4_SCENARIO: when the network was connected, and which
                          trackers the relay heard, per planner (outages in red)
  fig9_reconnect.png      time to reconnect: the distribution of regained outages'
                          durations per planner, and how many outages never ended
"""
import csv
import glob
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

ORDER = ["center-of-mass", "single-hop", "nearest-point", "midpoint", "hybrid", "bridge", "regain"]
COLORS = {a: c for a, c in zip(ORDER, ["tab:gray", "tab:blue", "tab:green", "tab:orange", "tab:red", "tab:purple",
                                       "tab:brown"])}
MULTI_HOP = ["nearest-point", "midpoint", "hybrid", "bridge", "regain"]


def radio_of(out):
    """The radio model from provenance.csv ("ideal" when there is none)."""
    try:
        with open(os.path.join(out, "provenance.csv"), newline="") as f:
            return {r["key"]: r["value"] for r in csv.DictReader(f)}.get("radio", "ideal")
    except FileNotFoundError:
        return "ideal"


def trace_path(out, scenario, range_m, algorithm, horizon):
    """As sim::trace_name: _<radio> before .csv when the radio is not ideal; with several
    relays the experiment adds _K<k> (or _K2-joint), so take the one trace of that run."""
    radio = radio_of(out)
    suffix = "" if radio == "ideal" else f"_{radio}"
    base = f"{scenario}_{range_m / 1000:g}_{algorithm}_F{horizon}"
    path = os.path.join(out, "traces", f"{base}{suffix}.csv")
    if not os.path.exists(path):
        fleet = sorted(glob.glob(os.path.join(glob.escape(os.path.join(out, "traces")), f"{glob.escape(base + suffix)}_K*.csv")))
        if len(fleet) == 1:
            return fleet[0]
    return path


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
    # Several relays: relay<k> columns for k >= 2 (sim::trace_header).
    others = []
    k = 2
    while rows and f"relay{k}_x_m" in rows[0]:
        others.append([(float(r[f"relay{k}_x_m"]) / 1000, float(r[f"relay{k}_y_m"]) / 1000) for r in rows])
        k += 1
    trackers = [[(float(r[f"tracker{i}_x_m"]) / 1000, float(r[f"tracker{i}_y_m"]) / 1000) for r in rows]
                for i in range(1, n + 1)]
    com = []
    for r in rows:
        xs = [float(r[f"est{i}_x_m"]) for i in range(1, n + 1)]
        ys = [float(r[f"est{i}_y_m"]) for i in range(1, n + 1)]
        com.append((sum(xs) / n / 1000, sum(ys) / n / 1000))
    return relay, trackers, com, others


def trajectories_figure(out, rows, scenario, dst):
    rng = figure_range(rows, scenario)
    if rng is None:
        return
    horizon = max(int(r["horizon"]) for r in rows)
    algs = [a for a in algorithms_in(rows) if a != "center-of-mass"]
    if not algs:
        return
    cols = 1 if len(algs) == 1 else (2 if len(algs) <= 4 else 3)
    nrows = (len(algs) + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5 * cols, 4.5 * nrows), squeeze=False)
    for ax, a in zip(axes.flat, algs):
        path = trace_path(out, scenario, rng, a, horizon)
        if not os.path.exists(path):
            print(f"experiment_figures: fig4: no trace {path}", file=sys.stderr)
            ax.set_visible(False)
            continue
        relay, trackers, com, others = read_trace(path)
        for i, t in enumerate(trackers):
            ax.plot([p[0] for p in t], [p[1] for p in t], lw=1, label=f"tracker {i + 1}")
        ax.plot([p[0] for p in com], [p[1] for p in com], "k:", lw=1, label="centre of mass")
        ax.plot([p[0] for p in relay], [p[1] for p in relay], color=COLORS.get(a, "k"), lw=1.5,
                label="relay 1" if others else "relay")
        for k, o in enumerate(others, start=2):
            ax.plot([p[0] for p in o], [p[1] for p in o], color=COLORS.get(a, "k"), lw=1.5, ls=["--", "-.", ":"][(k - 2) % 3],
                    label=f"relay {k}")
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


def figure_range(rows, scenario):
    """The range fig. 4 and fig. 8 show: the scenario's range nearest 100 km."""
    ranges = sorted({float(r["range_m"]) for r in rows if r["scenario"] == scenario})
    return min(ranges, key=lambda x: abs(x - 100000.0)) if ranges else None


def outage_timeline_figure(out, rows, scenario, step_s, dst):
    rng = figure_range(rows, scenario)
    if rng is None:
        return
    horizon = max(int(r["horizon"]) for r in rows)
    panels = []
    for a in algorithms_in(rows):
        path = trace_path(out, scenario, rng, a, horizon)
        if not os.path.exists(path):
            print(f"experiment_figures: fig8: no trace {path}", file=sys.stderr)
            continue
        with open(path, newline="") as f:
            panels.append((a, list(csv.DictReader(f))))
    if not panels:
        return
    n = 0
    while f"tracker{n + 1}_heard" in panels[0][1][0]:
        n += 1
    fig, ax = plt.subplots(figsize=(10, 0.9 + 0.35 * len(panels) * (n + 1.5)))
    y, ticks, labels = 0.0, [], []
    for a, trace in reversed(panels):
        minutes = [float(r["t_s"]) / 60.0 for r in trace]
        width = step_s / 60.0
        for i in range(n, 0, -1):  # heard: one thin line per tracker
            spans = [(minutes[k], width) for k, r in enumerate(trace) if r[f"tracker{i}_heard"] == "1"]
            ax.broken_barh(spans, (y, 0.7), color="tab:blue", alpha=0.45, linewidth=0)
            ticks.append(y + 0.35)
            labels.append(f"{a}: tracker {i} heard")
            y += 1.0
        up = [(minutes[k], width) for k, r in enumerate(trace) if r["graph_connected"] == "1"]
        down = [(minutes[k], width) for k, r in enumerate(trace) if r["graph_connected"] == "0"]
        ax.broken_barh(up, (y, 0.9), color=COLORS.get(a, "k"), linewidth=0)
        ax.broken_barh(down, (y, 0.9), color="tab:red", alpha=0.8, linewidth=0)
        ticks.append(y + 0.45)
        labels.append(f"{a}: network connected")
        y += 1.6
    ax.set_yticks(ticks)
    ax.set_yticklabels(labels, fontsize=7)
    ax.set_xlabel("mission time [min]")
    ax.set_title(f"Scenario {scenario}, R = {rng / 1000:g} km, F = {horizon}, radio {radio_of(out)}: "
                 "outages (red) and telemetry heard (blue)")
    ax.grid(alpha=0.3, axis="x")
    fig.tight_layout()
    fig.savefig(dst, dpi=110)
    plt.close(fig)


def reconnect_figure(out, step_s, dst):
    path = os.path.join(out, "outages.csv")
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        outages = list(csv.DictReader(f))
    if not outages:
        return
    keys = sorted({(o["algorithm"], int(o["horizon"])) for o in outages},
                  key=lambda k: (ORDER.index(k[0]) if k[0] in ORDER else len(ORDER), k[0], k[1]))
    fig, ax = plt.subplots(figsize=(8, 5))
    styles = ["--", "-", ":", "-."]
    horizons = sorted({h for _, h in keys})
    for a, h in keys:
        mine = [o for o in outages if o["algorithm"] == a and int(o["horizon"]) == h]
        regained = sorted(int(o["steps"]) * step_s / 60.0 for o in mine if o["regained"] == "1")
        never = len(mine) - len(regained)
        if not regained:
            continue
        ys = [(i + 1) / len(mine) for i in range(len(regained))]  # share of all outages: the curve ends below 1
        ax.step(regained, [100.0 * v for v in ys], styles[horizons.index(h) % len(styles)], where="post",
                color=COLORS.get(a), label=f"{a} F={h}: {len(regained)} regained, {never} never")
    ax.set_xscale("log")
    ax.set_xlabel("time to reconnect [min] (log)")
    ax.set_ylabel("outages regained within that time [% of all outages]")
    ax.set_title(f"Time to reconnect, radio {radio_of(out)} (over every scenario and range)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    plt.close(fig)


def main(out, scenario, step_s):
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
    outage_timeline_figure(out, rows, scenario, step_s, os.path.join(out, "fig8_outage_timeline.png"))
    reconnect_figure(out, step_s, os.path.join(out, "fig9_reconnect.png"))


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], float(sys.argv[3]))
