"""Benchmark: a whole default run with its error estimates, against the same run without them.

    .venv/bin/python benchmarks/bench_estimates.py CASE.toml [--no-estimates] [--mesh walls|corner]
                     [--method creep|harmonic|both] [--accuracy REL] [KEY=VALUE ...]

One ``porolube.run`` of the case (no files), in a fresh process so that the pad's set-up
cache starts empty, as a user's first run does; it prints the run's own timings
(``result.timings``: build, steady, creep, fit, harmonic, accuracy, ...), the headline numbers
with their estimates, and the peak resident memory.  Time it as a whole process, in pairs
against the baseline, e.g. ``--mesh walls --no-estimates`` for the run as it was before the
estimates and the corner mesh (docs/performance.md, "Error estimates").
"""
from __future__ import annotations

import argparse
import resource
import sys
import time


def main(argv: list[str]) -> int:
    import porolube
    from porolube.io.case import load_case

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("case")
    ap.add_argument("settings", nargs="*", help="KEY=VALUE overrides")
    ap.add_argument("--no-estimates", action="store_true")
    ap.add_argument("--mesh", default=None, choices=("walls", "corner"))
    ap.add_argument("--method", default="creep", choices=("creep", "harmonic", "both"))
    ap.add_argument("--accuracy", type=float, default=None)
    args = ap.parse_args(argv)
    settings = list(args.settings) + ([f"numerics.mesh={args.mesh}"] if args.mesh else [])
    case = load_case(args.case, settings)
    t0 = time.perf_counter()
    result = porolube.run(case, args.method, estimate=not args.no_estimates, accuracy=args.accuracy)
    wall = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    parts = {k: round(v, 3) for k, v in result.timings.to_dict().items() if v}
    print(f"{case.name}: {result.status}, {wall:.2f} s, peak {peak:.0f} MiB; {parts}")
    print(result.summary())
    if result.accuracy is not None and result.accuracy.levels:
        for lv in result.accuracy.levels:
            print(f"  level {lv['nx']} x {lv['ny']}: {lv['vertices']} vertices, worst {lv['worst']} "
                  f"{100 * (lv['worst_estimate'] or 0):.3g} %, {lv['seconds']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
