"""Benchmark: one whole flexible/porous case (steady state, creep, fits, spectra).

Run:  .venv/bin/python benchmarks/bench_flexible.py [CASE.toml] [KEY=VALUE ...] [--repeat N]
      .venv/bin/python benchmarks/bench_flexible.py --study          (mesh and time-step convergence)
      .venv/bin/python benchmarks/bench_flexible.py --perturbations  (storage and loss against ΔW/W)

Prints the wall-clock time of each part, the per-step cost of the creep test and the
Newton iteration counts; docs/performance.md ("Flexible bearing") records the numbers.
With ``--repeat N`` the whole case is run N times in one process (a fresh bearing each time)
and the median wall time is printed with the load average before and after, because the
machine is shared and single runs vary by a factor of two.
Target (issue 5): under 30 s on the 2-core reference machine at converged resolution.
"""
from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from porolube import run as run_case
from porolube.io.case import load_case

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str]) -> None:
    repeat = 1
    if "--repeat" in argv:
        i = argv.index("--repeat")
        repeat = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    path = argv[0] if argv and not argv[0].startswith("--") else str(ROOT / "cases" / "flexible_porous_k1e-15.toml")
    overrides = [a for a in argv if "=" in a and not a.startswith("--")]
    case = load_case(path, overrides)
    walls = []
    for k in range(repeat):
        load_before = os.getloadavg()[0]
        walls.append(_one(case))
        print(f"run {k + 1}/{repeat}: wall {walls[-1]:.2f} s, load average {load_before:.2f} -> {os.getloadavg()[0]:.2f}",
              flush=True)
    if repeat > 1:
        print(f"median wall of {repeat} runs: {statistics.median(walls):.2f} s "
              f"(min {min(walls):.2f}, max {max(walls):.2f})")


def _one(case) -> float:
    """Run the whole case once, print its parts and counters; returns the wall time (s)."""
    t0, cpu0 = time.perf_counter(), time.process_time()
    run = run_case(case)
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    c, s = run.creep, run.steady
    print(f"case {case.name}: nx = {case.numerics.nx}, ny = {case.numerics.ny}, "
          f"film nodes = {s.x.size}, pad DOFs = {run.model.bearing.pad.n_full}")
    for key, value in run.timings.to_dict().items():
        print(f"  {key:10s} {value:8.2f}")
    print(f"  wall       {wall:8.2f}")
    # the machine is shared: CPU time of this process is the steadier figure
    print(f"  cpu        {cpu:8.2f}")
    print(f"steady: h_o = {s.h_o:.6e} m, {s.iterations} Newton iterations ({s.strategy})")
    print(f"creep: {c.steps} steps ({c.rejected_steps} rejected), {c.newton_iterations} Newton iterations "
          f"(mean {np.mean(c.newton_per_step):.2f}, max {np.max(c.newton_per_step)} per step), "
          f"{c.pad_factorizations} pad LU factorisations, {c.pad_solves} pad solves; "
          f"{1e3 * run.timings.creep / max(c.steps, 1):.1f} ms per accepted step")
    print(f"creep balances: max |mass| = {np.max(np.abs(c.mass_imbalance)):.2e}, "
          f"max |load| = {np.max(np.abs(c.load_imbalance)):.2e}")
    print(f"fit: {run.fit.n_elements} elements, {run.fit.message}")
    print("C(t) at t = " + ", ".join(f"{t:g}" for t in TIMES) + " s: "
          + ", ".join(f"{v:.6e}" for v in _compliance_at(c)) + " m^2/N")
    return wall


TIMES = (1e-5, 1e-2, 1.0, 100.0)


def _compliance_at(c, times=TIMES):
    return [float(np.interp(np.log(t), np.log(c.t[1:]), c.C[1:])) if t <= c.t[-1] else float(c.C[-1])
            for t in times]


def study(names=("flexible_nonporous", "flexible_porous_k1e-15")) -> None:
    """Mesh convergence (graded family) and time-step convergence of h_o and C(t)."""
    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.flexible_creep import flexible_creep

    for name in names:
        path = ROOT / "cases" / f"{name}.toml"
        print(f"== {name}: mesh (time_tol 1e-3)")
        for nx, ny in ((20, 6), (40, 12), (80, 24)):
            case = load_case(path, [f"numerics.nx={nx}", f"numerics.ny={ny}"])
            b = flexible_bearing_from_case(case)
            t0 = time.perf_counter()
            s = solve_flexible_steady(b, case.operation.load)
            c = flexible_creep(b, s, case.load_step, time_tol=1e-3, t_end=1e6)
            C = _compliance_at(c)
            print(f"  {nx:4d} x {ny:3d}  h_o = {s.h_o:.6e}  C = " + " ".join(f"{v:.5e}" for v in C)
                  + f"  C_end = {c.C[-1]:.5e}  steps {c.steps}  {time.perf_counter() - t0:.1f} s", flush=True)
        print(f"== {name}: time_tol (40 x 12)")
        case = load_case(path, ["numerics.nx=40", "numerics.ny=12"])
        b = flexible_bearing_from_case(case)
        s = solve_flexible_steady(b, case.operation.load)
        for tol in (1e-2, 1e-3, 1e-4):
            c = flexible_creep(b, s, case.load_step, time_tol=tol, t_end=1e6)
            C = _compliance_at(c)
            print(f"  tol {tol:.0e}  C = " + " ".join(f"{v:.5e}" for v in C) + f"  steps {c.steps}", flush=True)


def perturbations() -> None:
    """Storage and loss at a few frequencies against ΔW/W for each flexible reference case (40 × 12)."""
    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.flexible_creep import flexible_creep
    from porolube.rheology.fitting import fit_chain

    omega = np.array([1e-2, 1.0, 1e2, 1e4])
    for name in ("flexible_nonporous", "flexible_porous_k1e-16", "flexible_porous_k1e-15", "flexible_porous_k1e-14"):
        case = load_case(ROOT / "cases" / f"{name}.toml", ["numerics.nx=40", "numerics.ny=12"])
        b = flexible_bearing_from_case(case)
        s = solve_flexible_steady(b, case.operation.load)
        print(f"== {name}: h_o = {s.h_o:.5e} m; K' and K'' (N/m^2) at omega = {omega.tolist()} rad/s")
        for frac in (0.01, 0.02, 0.05, 0.1, 0.2):
            c = flexible_creep(b, s, frac * case.operation.load, time_tol=1e-3)
            fit = fit_chain(c.t, c.C, "auto")
            k = fit.chain.impedance(omega)
            print(f"  dW/W = {frac:4.2f}: C_end = {c.C[-1]:.5e}  {fit.n_elements} el. {'ok ' if fit.success else 'BAD'}"
                  f"  K' = " + " ".join(f"{v:.4e}" for v in k.real) + "  K'' = " + " ".join(f"{v:.4e}" for v in k.imag),
                  flush=True)


if __name__ == "__main__":
    if "--study" in sys.argv:
        names = [a for a in sys.argv[1:] if not a.startswith("--")]
        study(*([names] if names else []))
    elif "--perturbations" in sys.argv:
        perturbations()
    else:
        main(sys.argv[1:])
