#!/usr/bin/env python3
"""Spearman rank correlation of I1, I2, I3 between channel runs of the same mesh.

    python3 tests/bench/compare_polygonal.py REFERENCE/polygonal.csv RUN/polygonal.csv [...]

prints, for each RUN, its Spearman against REFERENCE for I1, I2, I3 over the triangles both runs
see (the `seen` column), as `terrainfo converge` compares resolutions (ties ranked by their mean
rank). Used by tests/bench/view_count_study.sh.
"""
import csv
import sys

import numpy as np


def read(path):
    with open(path, newline="") as f:
        rows = csv.DictReader(f)
        cols = {"seen": [], "i1": [], "i2": [], "i3": []}
        for r in rows:
            for k in cols:
                cols[k].append(float(r[k]) if r[k] != "" else np.nan)
    return {k: np.asarray(v) for k, v in cols.items()}


def ranks(x):
    order = np.argsort(x, kind="mergesort")
    r = np.empty(len(x))
    sorted_x = x[order]
    # Mean rank of each run of ties.
    starts = np.r_[0, np.flatnonzero(np.diff(sorted_x)) + 1]
    ends = np.r_[starts[1:], len(x)]
    for s, e in zip(starts, ends):
        r[order[s:e]] = 0.5 * (s + e - 1)
    return r


def spearman(a, b):
    ra, rb = ranks(a), ranks(b)
    ra -= ra.mean()
    rb -= rb.mean()
    return float((ra * rb).sum() / np.sqrt((ra * ra).sum() * (rb * rb).sum()))


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    ref = read(argv[1])
    for path in argv[2:]:
        run = read(path)
        if len(run["seen"]) != len(ref["seen"]):
            sys.exit(f"{path}: {len(run['seen'])} triangles, the reference has {len(ref['seen'])}")
        both = (ref["seen"] > 0) & (run["seen"] > 0)
        figures = [spearman(ref[k][both], run[k][both]) for k in ("i1", "i2", "i3")]
        print(f"{path},{int(both.sum())}," + ",".join(f"{x:.4f}" for x in figures))


if __name__ == "__main__":
    main(sys.argv)
