#!/usr/bin/python3
"""bench_assign_scipy - time scipy.optimize.linear_sum_assignment on the matrices that
examples/bench_assign.cpp writes (build/bench-assign-<kind>-<n>.f32: raw float32, row-major,
n x n), with the same repetitions (15 for n <= 100, else 5). Matrices are loaded and
converted to float64 before timing, so the time is the solver's alone.

Prints one line per file: kind n median_ms total_cost (total = sum of the chosen float32
entries, in float64). build/bench-assign --scipy runs this itself and merges the tables.

Run from the repository root, with Debian's python3-scipy:
    build/bench-assign --write
    /usr/bin/python3 examples/bench_assign_scipy.py [build/bench-assign-*.f32 ...]
"""
import glob
import os
import re
import statistics
import sys
import time

import numpy as np
from scipy.optimize import linear_sum_assignment


def main(paths):
    paths = paths or sorted(glob.glob("build/bench-assign-*.f32"))
    if not paths:
        sys.exit("no build/bench-assign-*.f32 files: run build/bench-assign --write first")
    print("# kind n scipy_median_ms total_cost")
    for path in paths:
        m = re.fullmatch(r"bench-assign-(\w+)-(\d+)\.f32", os.path.basename(path))
        if not m:
            sys.exit(f"{path}: name is not bench-assign-<kind>-<n>.f32")
        kind, n = m.group(1), int(m.group(2))
        cost32 = np.fromfile(path, dtype=np.float32)
        if cost32.size != n * n:
            sys.exit(f"{path}: {cost32.size} floats, expected {n * n}")
        cost32 = cost32.reshape(n, n)
        cost = cost32.astype(np.float64)
        times = []
        for _ in range(15 if n <= 100 else 5):
            t0 = time.perf_counter()
            rows, cols = linear_sum_assignment(cost)
            times.append((time.perf_counter() - t0) * 1e3)
        total = float(cost32[rows, cols].astype(np.float64).sum())
        print(f"{kind} {n} {statistics.median(times):.4f} {total:.10f}")


if __name__ == "__main__":
    main(sys.argv[1:])
