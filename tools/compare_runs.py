#!/usr/bin/env python3
"""Compare two studies' runs.csv: the same rows, keys and statuses, and per metric column the
largest relative difference |a - b| / max(|a|, |b|, 1e-6) (an empty "never" must stay empty).

    python3 tools/compare_runs.py A/runs.csv B/runs.csv [--tolerance 1e-9]

Exits 1 if a row, key or status differs or a metric differs by more than the tolerance.
Standard library only.
"""
import argparse
import csv
import sys


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--tolerance", type=float, default=1e-9)
    args = ap.parse_args()
    with open(args.a, newline="") as fa, open(args.b, newline="") as fb:
        a, b = list(csv.reader(fa)), list(csv.reader(fb))
    if not a or not b or a[0] != b[0]:
        sys.exit("the headers differ")
    header = a[0]
    status = header.index("status")
    if len(a) != len(b):
        sys.exit(f"{len(a) - 1} rows against {len(b) - 1}")
    worst = {}
    for ra, rb in zip(a[1:], b[1:]):
        if ra[: status + 1] != rb[: status + 1]:
            sys.exit(f"run {ra[0]}: keys or status differ: {ra[: status + 1]} vs {rb[: status + 1]}")
        for i in range(status + 1, len(header)):
            x, y = ra[i], rb[i]
            if x == "" or y == "":
                if x != y:
                    sys.exit(f"run {ra[0]} {header[i]}: {x!r} vs {y!r}")
                continue
            x, y = float(x), float(y)
            rel = abs(x - y) / max(abs(x), abs(y), 1e-6)
            if rel >= worst.get(header[i], (-1.0,))[0]:
                worst[header[i]] = (rel, ra[0], x, y)
    for key, (rel, run, x, y) in worst.items():
        print(f"{key:24s} max relative {rel:.3e} (run {run}: {x!r} vs {y!r})")
    largest = max([w[0] for w in worst.values()] + [0.0])
    print(f"largest relative difference: {largest:.3e}" + (" (identical)" if largest == 0 else ""))
    if largest > args.tolerance:
        sys.exit(f"above the tolerance {args.tolerance:g}")


if __name__ == "__main__":
    main()
