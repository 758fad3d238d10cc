"""Time ``porolube.rheology.mittag_leffler`` on 1e6 real negative arguments.

z is log-spaced over [−1e4, −1e-6]; α = 0.5 and 0.8; β = 1.  Prints the median,
minimum and maximum wall-clock time over several repeats (after one warm-up
call), and the throughput at the median.

Run:  .venv/bin/python benchmarks/bench_mittag_leffler.py [--n 1000000] [--repeats 5]
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from porolube.rheology import mittag_leffler


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="number of points")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats per alpha")
    parser.add_argument("--alphas", type=float, nargs="+", default=[0.5, 0.8])
    args = parser.parse_args()

    z = -np.logspace(-6, 4, args.n)
    print(f"mittag_leffler: {args.n} real points, z in [-1e4, -1e-6] (log-spaced), "
          f"{args.repeats} repeats")
    for alpha in args.alphas:
        mittag_leffler(z[:1000], alpha)  # warm-up (imports, first-call setup)
        times = []
        for _ in range(args.repeats):
            start = time.perf_counter()
            values = mittag_leffler(z, alpha)
            times.append(time.perf_counter() - start)
        assert values.dtype == np.float64 and np.all(np.isfinite(values))
        med = statistics.median(times)
        print(f"alpha={alpha:<4}  median {med:.3f} s  min {min(times):.3f} s  "
              f"max {max(times):.3f} s  ({args.n / med / 1e6:.2f} Mpoints/s)")


if __name__ == "__main__":
    main()
