"""Time ``porolube.rheology.mittag_leffler`` on 1e6 real negative arguments, against Garrappa's
algorithm alone, and the creep shape the fitter uses.

z is log-spaced over [−1e4, −1e-6]; α = 0.5 and 0.8; β = 1.  For each α prints the
median, minimum and maximum wall-clock time over several repeats (after one warm-up
call) of

* ``mittag_leffler(z, α)`` — the series and asymptotic branches, Garrappa's algorithm between;
* pymittagleffler directly on the same points (what ``mittag_leffler`` did before issue 14);
* ``creep_shape(y, α)`` and ``creep_shape(y, α, derivatives=True)`` on y = (−z)^(1/α)
  (G = 1 − E_α(−y^α); the tanh–sinh rule between the branches).

Run:  PYTHONPATH=src .venv/bin/python benchmarks/bench_mittag_leffler.py [--n 1000000] [--repeats 5]
"""
from __future__ import annotations

import argparse
import importlib
import statistics
import time

import numpy as np


def _timed(f, repeats: int) -> list[float]:
    f()  # warm-up
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1_000_000, help="number of points")
    parser.add_argument("--repeats", type=int, default=5, help="timed repeats per alpha")
    parser.add_argument("--alphas", type=float, nargs="+", default=[0.5, 0.8])
    args = parser.parse_args()

    ml = importlib.import_module("porolube.rheology.mittag_leffler")
    z = -np.logspace(-6, 4, args.n)
    print(f"mittag_leffler: {args.n} real points, z in [-1e4, -1e-6] (log-spaced), {args.repeats} repeats")
    for alpha in args.alphas:
        y = (-z) ** (1.0 / alpha)
        cases = {
            "mittag_leffler (branches)": lambda: ml.mittag_leffler(z, alpha),
            "Garrappa alone": lambda: ml._garrappa(z.astype(complex), alpha, 1.0),
            "creep_shape G": lambda: ml.creep_shape(y, alpha),
            "creep_shape G + derivatives": lambda: ml.creep_shape(y, alpha, derivatives=True),
        }
        for label, f in cases.items():
            times = _timed(f, args.repeats)
            med = statistics.median(times)
            print(f"alpha={alpha:<4} {label:28s} median {med:.3f} s  min {min(times):.3f} s  "
                  f"max {max(times):.3f} s  ({args.n / med / 1e6:.2f} Mpoints/s)", flush=True)
        values = ml.mittag_leffler(z, alpha)
        assert values.dtype == np.float64 and np.all(np.isfinite(values))


if __name__ == "__main__":
    main()
