#!/usr/bin/env python3
"""Compare two mission traces (docs/formats.md) column by column, by name.

Numbers may differ by at most --abs-tol (the traces print millimetres; an arm64 build's
libm and fused multiply-add move the last digit); every other field (flags, counts,
`missing`) must be equal. Prints how many rows are byte-identical and each column's
largest difference; exit 1 on any difference beyond the tolerance, or other rows/columns.
"""
import argparse
import csv
import sys


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reference")
    ap.add_argument("candidate")
    ap.add_argument("--abs-tol", type=float, default=0.01, help="largest difference of a number (default 0.01)")
    ap.add_argument("--exact", default="step,star_connected,graph_connected,star_feasible,graph_feasible,complete,missing",
                    help="comma-separated columns that must be equal (default: step, connectivity flags, completeness)")
    a = ap.parse_args()
    with open(a.reference, newline="") as f:
        ref = list(csv.DictReader(f))
    with open(a.candidate, newline="") as f:
        reader = csv.DictReader(f)
        got = list(reader)
        got_cols = reader.fieldnames
    cols = list(ref[0].keys()) if ref else []
    if got_cols != cols:
        print(f"columns differ: {got_cols} vs {cols}")
        return 1
    if len(ref) != len(got):
        print(f"{len(got)} rows, reference has {len(ref)}")
        return 1
    exact = set(a.exact.split(","))
    worst = {c: 0.0 for c in cols}
    bad = []
    identical = 0
    for i, (r, g) in enumerate(zip(ref, got)):
        identical += r == g
        for c in cols:
            if r[c] == g[c]:
                continue
            try:
                d = abs(float(r[c]) - float(g[c]))
            except ValueError:
                d = float("inf")
            if c in exact or d > a.abs_tol:
                bad.append(f"row {i} {c}: {g[c]} vs {r[c]}")
            worst[c] = max(worst[c], d)
    moved = {c: w for c, w in worst.items() if w > 0}
    print(f"{identical} of {len(ref)} rows identical; largest differences: "
          + (", ".join(f"{c} {w:g}" for c, w in moved.items()) if moved else "none"))
    for b in bad[:20]:
        print("  beyond tolerance:", b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
