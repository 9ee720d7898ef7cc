#!/usr/bin/env python3
"""Connectivity with K relays (issue 14; docs/results.md, "With K relays").

usage: relays_figure.py [--png FILE] [--csv FILE] LABEL=OUT_DIR ...

Each LABEL=OUT_DIR is one uavrelay-experiment output of the same scenarios and ranges,
flown with a number of relays: LABEL is K ("1", "2", "3") or "joint" (the centralised
reference, two relays). Reads OUT_DIR/summary.csv and writes:
  --csv (default relays.csv): per label, range and horizon, the mean connected and
        feasible minutes (the K-relay bound of each run) over the scenarios and the
        relative connectivity (mean, min, max over the scenarios);
  --png (default relays.png): connected minutes vs range per K and horizon, with the
        bound dashed, and relative connectivity vs range.
"""
import argparse
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def cells(out, step_s):
    """(range_km, horizon) -> [connected_min, feasible_min, relatives] over the scenarios."""
    acc = defaultdict(lambda: [0.0, 0.0, []])
    with open(os.path.join(out, "summary.csv"), newline="") as f:
        for r in csv.DictReader(f):
            key = (float(r["range_m"]) / 1000, int(r["horizon"]))
            conn, feas = int(r["graph_connected_steps"]), int(r["graph_feasible_steps"])
            a = acc[key]
            a[0] += conn * step_s / 60
            a[1] += feas * step_s / 60
            a[2].append(conn / feas if feas > 0 else 1.0)
    return {k: (c / len(rel), f / len(rel), rel) for k, (c, f, rel) in acc.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+", metavar="LABEL=OUT_DIR")
    ap.add_argument("--png", default="relays.png")
    ap.add_argument("--csv", default="relays.csv")
    ap.add_argument("--step-s", type=float, default=2.0, help="the scenarios' step (default 2 s)")
    ap.add_argument("--title", default="")
    a = ap.parse_args()
    runs = []
    for item in a.runs:
        label, sep, out = item.partition("=")
        if not sep or not os.path.exists(os.path.join(out, "summary.csv")):
            sys.exit(f"relays_figure: {item}: expected LABEL=OUT_DIR with a summary.csv")
        runs.append((label, cells(out, a.step_s)))
    with open(a.csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["relays", "range_km", "horizon", "connected_min", "feasible_min", "relative_mean",
                    "relative_min", "relative_max", "scenarios"])
        for label, c in runs:
            for (rk, h), (conn, feas, rel) in sorted(c.items()):
                w.writerow([label, f"{rk:g}", h, f"{conn:.1f}", f"{feas:.1f}", f"{sum(rel) / len(rel):.4f}",
                            f"{min(rel):.4f}", f"{max(rel):.4f}", len(rel)])
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(12, 4.6))
    colors = {"1": "tab:gray", "2": "tab:blue", "3": "tab:green", "joint": "tab:red"}
    styles = ["-", "-.", ":", "--"]
    bound_drawn = set()
    for label, c in runs:
        horizons = sorted({h for _, h in c})
        for i, h in enumerate(horizons):
            ks = sorted(rk for rk, hh in c if hh == h)
            name = ("K = " + label) if label != "joint" else "K = 2, joint"
            ax1.plot(ks, [c[(k, h)][0] for k in ks], styles[i % len(styles)], marker="o", color=colors.get(label, "k"),
                     label=f"{name}, F = {h}")
            ax2.plot(ks, [100 * sum(c[(k, h)][2]) / len(c[(k, h)][2]) for k in ks], styles[i % len(styles)], marker="o",
                     color=colors.get(label, "k"), label=f"{name}, F = {h}")
        bound_key = "2" if label == "joint" else label
        if bound_key not in bound_drawn:
            bound_drawn.add(bound_key)
            ks = sorted({rk for rk, _ in c})
            h0 = min(h for _, h in c)
            ax1.plot(ks, [c[(k, h0)][1] for k in ks], "--", lw=2.5, alpha=0.35, color=colors.get(bound_key, "k"),
                     label=f"bound K = {bound_key}" + (" (upper)" if bound_key not in ("1", "2", "3") else ""))  # K = 3: exact to 16 trackers
    ax1.set_xlabel("range R [km]")
    ax1.set_ylabel("connected time [min] (mean over scenarios)")
    ax1.grid(alpha=0.3)
    ax1.legend(fontsize=7)
    ax2.set_xlabel("range R [km]")
    ax2.set_ylabel("relative connectivity [%] (connected / feasible)")
    ax2.grid(alpha=0.3)
    ax2.legend(fontsize=7)
    fig.suptitle(a.title or "Connectivity with K relays (bridge planner)")
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    plt.close(fig)
    print(f"relays_figure: wrote {a.csv} and {a.png}")


if __name__ == "__main__":
    main()
