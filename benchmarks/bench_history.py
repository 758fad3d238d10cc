"""Benchmark history runs: five 1 s gait cycles on the flexible reference case, a rigid start–stop to contact.

    .venv/bin/python benchmarks/bench_history.py              # both, 3 repeats each
    .venv/bin/python benchmarks/bench_history.py --repeats 5

Targets (docs/performance.md, "Transient operation"): the gait in at most 30 s, the rigid
start–stop to contact in at most 3 s.  Each is :func:`porolube.run` with the case's
``[history]`` (steady state, linear coefficients, the history and its analysis; no files).
The gait's first run in a process also builds the pad's modal set-up (cached for later runs
with the same mesh and moduli); it is timed on its own as "cold", the repeats as "warm".
"""
from __future__ import annotations

import argparse
import statistics
import time

GAIT = ("flexible_porous_k1e-15", ["history.kind=gait", "history.cycles=5", "history.period=1 s"])
STOP = ("rigid_nonporous", ["history.kind=start_stop"])
TARGETS = {"gait": 30.0, "stop": 3.0}


def _once(name: str, settings: list[str]) -> tuple[float, object]:
    import porolube
    from porolube.io.case import apply_overrides, reference_case

    case = apply_overrides(reference_case(name), settings)
    t0 = time.perf_counter()
    r = porolube.run(case)
    return time.perf_counter() - t0, r


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    for label, (name, settings) in (("gait", GAIT), ("stop", STOP)):
        cold, r = _once(name, settings)
        warm = [_once(name, settings)[0] for _ in range(args.repeats)]
        h = r.history
        print(f"{label}: {name} {' '.join(settings)}")
        print(f"  cold {cold:.2f} s; warm median {statistics.median(warm):.2f} s (min {min(warm):.2f}, "
              f"max {max(warm):.2f}) over {args.repeats}; target {TARGETS[label]:g} s")
        print(f"  {h.result.steps} steps ({h.result.rejected_steps} rejected); history part "
              f"{r.timings.history:.2f} s; {h.summary()}")


if __name__ == "__main__":
    main()
