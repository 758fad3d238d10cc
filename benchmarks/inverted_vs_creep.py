"""Validation study: the inverted compliance against the time-stepped creep in the linear regime.

    .venv/bin/python benchmarks/inverted_vs_creep.py                       # the four flexible cases
    .venv/bin/python benchmarks/inverted_vs_creep.py flexible_porous_k1e-15 --ratio 2e-3

For each reference case (default: the flexible ones that have a steady state) at its own
mesh and numerics, this runs the creep test at a small step ΔW = ratio · W (default 2e-4)
and inverts 1/(sK*(s)) of the linearised bearing (Talbot, `inverted_compliance`) at up to
80 of the creep's sampled times after 1e-6 s, the times `porolube run --method both` uses.
It prints the largest and the median |C_creep/C_inv − 1| (issue 6: within 1 %).  At the
reference step (2 % of W) the same comparison measures the bearing's nonlinearity, not the
inversion (docs/validation.md, "Inverted compliance vs the time-stepped creep").
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FLEXIBLE = ["flexible_nonporous", "flexible_porous_k1e-16", "flexible_porous_k1e-15", "flexible_porous_k1e-14"]


def check(name: str, ratio: float) -> None:
    from porolube.analysis.harmonic import CREEP_CHECK_AFTER_S, CREEP_CHECK_SAMPLES
    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.coupled.flexible_creep import flexible_creep
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.harmonic import inverted_compliance, linearise_flexible
    from porolube.io.case import load_case

    t0 = time.perf_counter()
    case = load_case(ROOT / "cases" / f"{name}.toml")
    if case.pad.kind != "flexible":
        raise SystemExit(f"{name}: a rigid case (the rigid cases are checked by the tests)")
    num, W = case.numerics, case.operation.load
    bearing = flexible_bearing_from_case(case)
    steady = solve_flexible_steady(bearing, W, tol=num.newton_tol, max_iter=num.max_newton)
    creep = flexible_creep(bearing, steady, ratio * W, time_tol=num.time_tolerance("flexible"))
    late = np.flatnonzero(creep.t > CREEP_CHECK_AFTER_S)
    late = late[np.unique(np.linspace(0, late.size - 1, CREEP_CHECK_SAMPLES).round().astype(int))]
    inverted = inverted_compliance(linearise_flexible(bearing, steady).impedance, creep.t[late])
    dev = np.abs(creep.C[late] / inverted - 1.0)
    j = int(np.argmax(dev))
    print(f"{name} ({num.nx} x {num.ny}, dW/W = {ratio:g}): creep to {creep.t[-1]:.3g} s "
          f"({'settled' if creep.settled else 'not settled'}), {late.size} times; "
          f"max |C_creep/C_inv - 1| = {dev.max():.2e} at t = {creep.t[late][j]:.3g} s, "
          f"median {np.median(dev):.1e}; {time.perf_counter() - t0:.0f} s", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("cases", nargs="*", help="case names in cases/ (default: the flexible cases)")
    parser.add_argument("--ratio", type=float, default=2e-4, help="ΔW/W of the creep step (default 2e-4)")
    args = parser.parse_args()
    for name in args.cases or FLEXIBLE:
        check(name, args.ratio)


if __name__ == "__main__":
    main()
