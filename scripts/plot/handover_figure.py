#!/usr/bin/env python3
"""The handover grid as a figure (issue 35; docs/results.md, "Losing a relay").

usage: handover_figure.py [--png FILE] [--step-s S] LABEL=CSV ...

Each CSV is `uavrelay-handover --format csv` output (one radio, say); LABEL names it.
Draws, per range, the connected minutes after relay 1's death summed over the
scenarios and deaths: the survivor, its reference (one relay from the survivor's
state at the death), both relays alive and one relay all along; one panel per CSV.
"""
import argparse
import csv
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

KINDS = [("survivor_connected_steps", "survivor", "tab:red"),
         ("reference_connected_steps", "reference (one relay from the survivor's state)", "tab:orange"),
         ("both_connected_steps", "both relays alive", "tab:blue"),
         ("lone_connected_steps", "one relay all along", "tab:gray")]


def sums(path):
    out = defaultdict(lambda: defaultdict(int))
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            key = float(r["range_m"]) / 1000
            for k, _, _ in KINDS + [("steps_after", "", "")]:
                out[key][k] += int(r[k])
    return dict(sorted(out.items()))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", metavar="LABEL=CSV")
    ap.add_argument("--png", default="handover.png")
    ap.add_argument("--step-s", type=float, default=2.0, help="the scenarios' step (default 2 s)")
    a = ap.parse_args()
    panels = []
    for item in a.runs:
        label, sep, path = item.partition("=")
        if not sep:
            sys.exit(f"handover_figure: {item}: expected LABEL=CSV")
        panels.append((label, sums(path)))
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 4.2), squeeze=False)
    for ax, (label, s) in zip(axes[0], panels):
        ranges = list(s)
        width = 0.8 / len(KINDS)
        for i, (k, name, color) in enumerate(KINDS):
            xs = [j + (i - (len(KINDS) - 1) / 2) * width for j in range(len(ranges))]
            ax.bar(xs, [s[r][k] * a.step_s / 60 for r in ranges], width, label=name, color=color)
        ax.set_xticks(range(len(ranges)), [f"{r:g} km" for r in ranges])
        ax.set_ylabel("connected after the death [min], summed")
        ax.set_title(label)
        ax.grid(axis="y", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Relay 1 of 2 dies: what the survivor keeps connected")
    fig.tight_layout()
    fig.savefig(a.png, dpi=110)
    print(f"handover_figure: wrote {a.png}")


if __name__ == "__main__":
    main()
