#!/usr/bin/env python3
"""compare_csv.py A.csv B.csv [--rel 1e-12] [--columnwise]: the two tables agree cell by cell.

Text cells must be equal; numeric cells must agree within a relative tolerance
(|a - b| <= rel * max(|a|, |b|); --rel 0 asks for the same text; --columnwise measures the
difference against the largest |value| of the column instead, for results whose order of
additions differs, where a value near 0 carries the rounding of its larger terms). An undefined
cell (empty, or nan) must be undefined in both. Prints the largest relative difference; exits 1 on the first disagreement.
"""
import csv
import math
import sys


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def undefined(text):
    """The empty field (or the "nan" of files written by earlier versions): no value."""
    f = number(text)
    return text == "" or (f is not None and math.isnan(f))


def main():
    args = sys.argv[1:]
    rel = 1e-12
    columnwise = "--columnwise" in args
    if columnwise:
        args.remove("--columnwise")
    if "--rel" in args:
        i = args.index("--rel")
        rel = float(args[i + 1])
        del args[i:i + 2]
    a_path, b_path = args
    with open(a_path, newline="") as fa, open(b_path, newline="") as fb:
        a_rows, b_rows = list(csv.reader(fa)), list(csv.reader(fb))
    if len(a_rows) != len(b_rows):
        sys.exit(f"{b_path}: {len(b_rows)} lines, {a_path} has {len(a_rows)}")
    scale = {}
    for row in a_rows[1:]:
        for col, x in enumerate(row):
            fx = number(x)
            if fx is not None and math.isfinite(fx):
                scale[col] = max(scale.get(col, 0.0), abs(fx))
    worst, where, cells = 0.0, None, 0
    for n, (ra, rb) in enumerate(zip(a_rows, b_rows), start=1):
        if len(ra) != len(rb):
            sys.exit(f"{b_path}:{n}: {len(rb)} fields, {a_path} has {len(ra)}")
        for col, (x, y) in enumerate(zip(ra, rb)):
            cells += 1
            if x == y or (undefined(x) and undefined(y)):
                continue
            fx, fy = number(x), number(y)
            if rel == 0 or n == 1 or fx is None or fy is None or math.isnan(fx) or math.isnan(fy):
                sys.exit(f"{b_path}:{n}: field {col + 1} is {y!r}, {a_path} has {x!r}")
            d = abs(fx - fy) / max(abs(fx), abs(fy), scale.get(col, 0.0) if columnwise else 0.0)
            if d > worst:
                worst, where = d, f"line {n} field {col + 1} ({a_rows[0][col]}): {x} vs {y}"
            if d > rel:
                sys.exit(f"{b_path}:{n}: field {col + 1} ({a_rows[0][col]}) is {y}, {a_path} has {x}: "
                         f"relative difference {d:.3g} > {rel:g}")
    print(f"{b_path}: {len(a_rows)} lines, {cells} cells agree; largest relative difference "
          f"{worst:.3g}" + (f" at {where}" if where else ""))


if __name__ == "__main__":
    main()
