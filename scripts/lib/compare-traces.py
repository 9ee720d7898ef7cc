#!/usr/bin/env python3
"""Compare two mission traces (docs/formats.md) column by column, by name.

Numbers may differ by at most --abs-tol (the traces print millimetres; another
architecture's libm and fused multiply-add move the last digit); other fields must be
equal. Columns that do not depend on the relay (step, the trackers' true positions,
the feasibility flags, completeness) must agree on every row. With --diverge-ok the
relay's columns may part ways once: another architecture can break a near-tie between
two plans differently, and from there the relay flies another path. The first such row
is reported, and the mission's outcome (the fraction of steps connected, star and
graph) must then agree within --outcome-tol. Exit 1 on any other difference.
"""
import argparse
import csv
import re
import sys

INDEPENDENT = re.compile(r"^(step|t_s|tracker\d+_[xy]_m|star_feasible|graph_feasible|complete|missing)$")
OUTCOME = ("star_connected", "graph_connected")


def differs(a: str, b: str, tol: float) -> float:
    if a == b:
        return 0.0
    try:
        d = abs(float(a) - float(b))
    except ValueError:
        return float("inf")
    return d if d > tol else 0.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reference")
    ap.add_argument("candidate")
    ap.add_argument("--abs-tol", type=float, default=0.01, help="largest difference of a number (default 0.01)")
    ap.add_argument("--diverge-ok", action="store_true", help="the relay's path may part from the reference's")
    ap.add_argument("--outcome-tol", type=float, default=0.02,
                    help="with --diverge-ok: largest difference of the connected fractions (default 0.02)")
    a = ap.parse_args()
    with open(a.reference, newline="") as f:
        reader = csv.DictReader(f)
        ref, cols = list(reader), reader.fieldnames
    with open(a.candidate, newline="") as f:
        reader = csv.DictReader(f)
        got, got_cols = list(reader), reader.fieldnames
    if got_cols != cols:
        print(f"columns differ: {got_cols} vs {cols}")
        return 1
    if len(ref) != len(got):
        print(f"{len(got)} rows, reference has {len(ref)}")
        return 1
    identical = sum(r == g for r, g in zip(ref, got))
    bad, diverged = [], None
    for i, (r, g) in enumerate(zip(ref, got)):
        for c in cols:
            if not differs(r[c], g[c], a.abs_tol):
                continue
            if INDEPENDENT.match(c) or not a.diverge_ok:
                bad.append(f"row {i} {c}: {g[c]} vs {r[c]}")
            elif diverged is None:
                diverged = (i, c, g[c], r[c])
    print(f"{identical} of {len(ref)} rows identical")
    ok = not bad
    if diverged is not None:
        i, c, gv, rv = diverged
        print(f"the relay's path parts from the reference's at row {i} ({c}: {gv} vs {rv})")
        for c in OUTCOME:
            fr = sum(r[c] == "1" for r in ref) / len(ref)
            fg = sum(g[c] == "1" for g in got) / len(got)
            within = abs(fr - fg) <= a.outcome_tol
            print(f"  {c}: {fg:.4f} of the steps vs {fr:.4f} (tolerance {a.outcome_tol}): {'ok' if within else 'BEYOND'}")
            ok = ok and within
    else:
        print(f"every row within {a.abs_tol}")
    for b in bad[:20]:
        print("  beyond tolerance:", b)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
