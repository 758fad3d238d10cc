"""Benchmark an automatic fit of a two-element chain to 300 points.

    .venv/bin/python benchmarks/bench_fit.py               # 7 repeats
    .venv/bin/python benchmarks/bench_fit.py --repeats 11 --profile

The data are the bundled example (porolube/data/example_creep.csv: two
fractional Kelvin–Voigt elements, ν = 2e-5 s and 50 s, 300 log-spaced samples
from 1e-7 s to 1e6 s, 0.5 % noise).  After one warm-up fit that pays for
imports it prints the median, min and max wall time of ``fit_chain(t, C,
"auto")``, the residual evaluations and starts it spent, and how many
Mittag-Leffler evaluations it made and what share of the time they took.  The
target is under 1 s on the project's 2-core reference machine.
"""
from __future__ import annotations

import argparse
import statistics
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--profile", action="store_true", help="print the top of a cProfile of one fit")
    args = parser.parse_args()

    import importlib

    from importlib.metadata import version

    from porolube.rheology.examples import example_creep
    from porolube.rheology.fitting import fit_chain

    data = example_creep()
    t, C = data.time_s, data.compliance_m_per_N
    fit = fit_chain(t, C, "auto")  # warm-up

    # the package re-exports the function under the module's name: fetch the module itself
    ml_module = importlib.import_module("porolube.rheology.mittag_leffler")
    calls = {"n": 0, "s": 0.0}
    garrappa = ml_module._garrappa

    def counted(*a):
        t0 = time.perf_counter()
        out = garrappa(*a)
        calls["n"] += 1
        calls["s"] += time.perf_counter() - t0
        return out

    ml_module._garrappa = counted
    times = []
    try:
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            fit = fit_chain(t, C, "auto")
            times.append(time.perf_counter() - t0)
    finally:
        ml_module._garrappa = garrappa
    total = sum(times)
    print(f"auto fit of the bundled example ({t.size} points), {args.repeats} repeats, "
          f"pymittagleffler {version('pymittagleffler')}")
    print(f"  wall time (s): median {statistics.median(times):.3f}  min {min(times):.3f}  max {max(times):.3f}")
    print(f"  chosen N = {fit.n_elements}, success = {fit.success}, residual evaluations = {fit.nfev}, "
          f"starts = {fit.starts}")
    print(f"  Mittag-Leffler calls per fit = {calls['n'] / args.repeats:.0f}, "
          f"{1e3 * calls['s'] / calls['n']:.3f} ms each, {100 * calls['s'] / total:.0f} % of the time")
    if args.profile:
        import cProfile
        import pstats

        profiler = cProfile.Profile()
        profiler.runcall(fit_chain, t, C, "auto")
        pstats.Stats(profiler).sort_stats("tottime").print_stats(8)


if __name__ == "__main__":
    main()
