"""Benchmark a whole rigid/porous case, and the rigid-pad mesh study.

    .venv/bin/python benchmarks/bench_rigid.py                 # timing, 7 repeats
    .venv/bin/python benchmarks/bench_rigid.py --repeats 11 --case rigid_porous_k1e-13
    .venv/bin/python benchmarks/bench_rigid.py --mesh-study    # h_o vs mesh (minutes)

The timing runs :func:`porolube.run` (pad assembly and
condensation, steady state, linearisation, creep test, one-element and automatic
fits, spectra; no file output) at the case's default mesh, which is within 0.1 %
of the finest mesh in h_o (see ``--mesh-study`` and docs/validation.md), after
one warm-up run that pays for imports.  It prints the median, min and max of the
total and of each part.
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def bench(case_name: str, repeats: int) -> None:
    from porolube import run as run_rigid
    from porolube.io.case import load_case

    case = load_case(ROOT / "cases" / f"{case_name}.toml")
    run_rigid(case)  # warm-up: imports, first-call costs
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run = run_rigid(case)
        runs.append((time.perf_counter() - t0, run.timings))
    totals = [r[0] for r in runs]
    print(f"case {case_name}: nx = {case.numerics.nx}, ny = {case.numerics.ny}, {repeats} repeats")
    print(f"  h_o = {run.steady.h_o * 1e6:.5f} µm, creep steps = {run.creep.steps}, "
          f"Newton iterations = {run.creep.newton_iterations}, LU = {run.creep.lu_factorizations}, "
          f"fit elements = {run.fit.n_elements}")
    print(f"  {'part':<10} {'median':>9} {'min':>9} {'max':>9}  (s)")
    print(f"  {'total':<10} {statistics.median(totals):9.3f} {min(totals):9.3f} {max(totals):9.3f}")
    for part in ("build", "steady", "linear", "creep", "fit", "spectra"):
        values = [getattr(r[1], part) for r in runs]
        print(f"  {part:<10} {statistics.median(values):9.3f} {min(values):9.3f} {max(values):9.3f}")


def mesh_study(permeability: float, finest: tuple[int, int]) -> None:
    from porolube.coupled.rigid import rigid_bearing
    from porolube.coupled.steady import solve_steady
    from porolube.io.case import reference_case

    case = reference_case("rigid_porous", permeability)
    g = case.geometry

    def h_o(nx: int, ny: int) -> float:
        b = rigid_bearing(length=g.length, pad_height=g.pad_height, tilt=g.tilt,
                          viscosity=case.lubricant.viscosity, speed=case.operation.speed,
                          permeability=permeability, slip_coefficient=case.pad.slip_coefficient, nx=nx, ny=ny)
        return solve_steady(b, case.operation.load).h_o

    nx_f, ny_f = finest
    ref = h_o(nx_f, ny_f)
    print(f"k = {permeability:g} m^2: finest nx = {nx_f}, ny = {ny_f}: h_o = {ref * 1e6:.6f} µm")
    print("| refined | nx | ny | h_o (µm) | h_o / h_o(finest) − 1 |")
    print("|---|---|---|---|---|")
    for nx in (20, 40, 80, 160, 320):
        v = h_o(nx, ny_f)
        print(f"| x | {nx} | {ny_f} | {v * 1e6:.6f} | {v / ref - 1:+.2e} |")
    for ny in (6, 12, 24, 48, 96):
        v = h_o(nx_f, ny)
        print(f"| y | {nx_f} | {ny} | {v * 1e6:.6f} | {v / ref - 1:+.2e} |")
    v = h_o(case.numerics.nx, case.numerics.ny)
    print(f"| default | {case.numerics.nx} | {case.numerics.ny} | {v * 1e6:.6f} | {v / ref - 1:+.2e} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", default="rigid_porous_k1e-14")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--mesh-study", action="store_true")
    args = parser.parse_args()
    if args.mesh_study:
        for k in (1e-13, 1e-16):
            mesh_study(k, (640, 160))
    else:
        bench(args.case, args.repeats)


if __name__ == "__main__":
    main()
