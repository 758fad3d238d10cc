"""Benchmark the direct impedance K*(ω): 200 frequencies (issue 6, target < 5 s).

    .venv/bin/python benchmarks/bench_harmonic.py                       # both cases, 3 repeats
    .venv/bin/python benchmarks/bench_harmonic.py --case rigid_porous_k1e-14 --repeats 7

For each case (default: rigid_porous_k1e-14 and flexible_porous_k1e-15, at the case's
default mesh) it times, after the steady state (not counted, reported apart):

* ``setup``: the linearisation and, for a flexible pad, the first frequency, which pays
  for the modal set-up of the pad (one banded Cholesky of the instantaneous skeleton,
  the symmetric product Sᵀ K⁻¹ S of its chunked sweeps, a dense symmetric
  eigendecomposition of order n_p, and the projection on the film's rows; pad/modal.py);
* ``200 frequencies``: K*(iω) on 200 log-spaced ω over 1e-4 … 1e6 rad/s on the prepared
  system (a flexible modal pad: 16 frequencies per batched product; the rigid pads'
  factors of A are shared by every ω: A does not depend on ω).

It prints the median, min and max over the repeats.  Each repeat starts cold: the pad's
set-up cache (:mod:`porolube.pad.cache`) is emptied, so the set-up and steady state are redone.
``--warm`` keeps the cache: from the second repeat on the modal set-up is reused, as when the
same pad is evaluated again at another load, speed or viscosity.
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OMEGA = np.logspace(-4.0, 6.0, 200)


def one(case, warm: bool = False) -> tuple[float, float, float, dict]:
    from porolube.coupled.harmonic import harmonic_impedance, linearise_flexible, linearise_rigid
    from porolube.coupled.rigid import rigid_bearing_from_case
    from porolube.coupled.steady import solve_steady
    from porolube.pad.cache import clear_setup_cache

    if not warm:
        clear_setup_cache()
    clock = time.perf_counter
    t0 = clock()
    if case.pad.kind == "flexible":
        from porolube.coupled.flexible_steady import solve_flexible_steady
        from porolube.coupled.flexible import flexible_bearing_from_case

        bearing = flexible_bearing_from_case(case)
        steady = solve_flexible_steady(bearing, case.operation.load)
        t1 = clock()
        system = linearise_flexible(bearing, steady)
        system.impedance(np.array([1j * OMEGA[0]]))
        info = {"method": system.pad.method, "n_u": bearing.pad.n_u, "n_p": bearing.pad.n_p}
    else:
        bearing = rigid_bearing_from_case(case)
        steady = solve_steady(bearing, case.operation.load)
        t1 = clock()
        system = linearise_rigid(bearing, steady)
        info = {"n_film": bearing.grid.n_nodes}
    t2 = clock()
    result = harmonic_impedance(system, OMEGA)
    t3 = clock()
    info["K'(1e-4)"] = float(result.storage[0])
    return t1 - t0, t2 - t1, t3 - t2, info


def bench(case_name: str, repeats: int, warm: bool = False) -> None:
    from porolube.io.case import load_case

    case = load_case(ROOT / "cases" / f"{case_name}.toml")
    runs = [one(case, warm) for _ in range(repeats)]
    if warm and repeats > 1:
        print(f"  (warm: first repeat cold, set-up {runs[0][1]:.3f} s; the figures below are repeats 2 … {repeats})")
        runs = runs[1:]
    print(f"case {case_name}: nx = {case.numerics.nx}, ny = {case.numerics.ny}, {len(runs)} repeats "
          f"({'warm' if warm else 'cold'} set-up cache), {runs[-1][3]}")
    print(f"  {'part':<16} {'median':>9} {'min':>9} {'max':>9}  (s)")
    for i, label in enumerate(("steady state", "setup", "200 frequencies")):
        v = [r[i] for r in runs]
        print(f"  {label:<16} {statistics.median(v):9.3f} {min(v):9.3f} {max(v):9.3f}")
    v = [r[1] + r[2] for r in runs]
    print(f"  {'setup + 200':<16} {statistics.median(v):9.3f} {min(v):9.3f} {max(v):9.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", action="append", help="case name in cases/ (repeatable)")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--warm", action="store_true", help="keep the set-up cache between repeats")
    args = parser.parse_args()
    for name in args.case or ["rigid_porous_k1e-14", "flexible_porous_k1e-15"]:
        bench(name, args.repeats, args.warm)


if __name__ == "__main__":
    main()
