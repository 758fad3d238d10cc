"""Benchmark: one whole flexible/porous case (steady state, creep, fits, spectra).

Run:  .venv/bin/python benchmarks/bench_flexible.py [CASE.toml] [KEY=VALUE ...] [--repeat N] [--warm] [--accuracy]
      .venv/bin/python benchmarks/bench_flexible.py --study          (mesh and time-step convergence)
      .venv/bin/python benchmarks/bench_flexible.py --perturbations  (storage and loss against ΔW/W)
      .venv/bin/python benchmarks/bench_flexible.py --time-study [CASE ...]  (integrators and tolerances)

It runs the steps of :func:`porolube.run` for a flexible pad one by one, with the
same arguments, and prints the wall-clock time of each: build (mesh, operators), steady
(flexible and rigid steady states), set-up (the pad's modal reduction, or its first
factorisation), creep (the time steps), fit, spectra; and the step and solve counts.  Each run
starts cold (the set-up cache emptied) unless ``--warm``, which keeps it: the second and later
runs then reuse the operators and the modal set-up, as a sweep over W, U or μ does.
``--accuracy`` adds, after the timed runs, the creep by BDF3 at time_tol = 1e-8 (the
time-converged reference; BDF3 and BDF2 at 1e-7 against it as the check) and prints the
largest |C/C_ref − 1| for t ≥ 1e-5 s of the timed run.  With ``--repeat N`` the median, min and max
wall time are printed with the load average, because the machine is shared.
docs/performance.md ("Flexible bearing") records the numbers.
"""
from __future__ import annotations

import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from porolube.io.case import load_case
from porolube.io.ranges import FLEXIBLE_T_END

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str]) -> None:
    repeat = 1
    if "--repeat" in argv:
        i = argv.index("--repeat")
        repeat = int(argv[i + 1])
        argv = argv[:i] + argv[i + 2:]
    warm, accuracy = "--warm" in argv, "--accuracy" in argv
    path = argv[0] if argv and not argv[0].startswith("--") and "=" not in argv[0] else \
        str(ROOT / "cases" / "flexible_porous_k1e-15.toml")
    overrides = [a for a in argv if "=" in a and not a.startswith("--")]
    case = load_case(path, overrides)
    walls, last = [], None
    for k in range(repeat):
        load_before = os.getloadavg()[0]
        wall, last = _one(case, cold=not warm or k == 0)
        walls.append(wall)
        print(f"run {k + 1}/{repeat}: wall {wall:.2f} s, load average {load_before:.2f} -> {os.getloadavg()[0]:.2f}",
              flush=True)
    if repeat > 1:
        print(f"median wall of {repeat} runs: {statistics.median(walls):.2f} s "
              f"(min {min(walls):.2f}, max {max(walls):.2f})")
    if accuracy:
        _accuracy(case, *last)


def _one(case, cold: bool = True):
    """Run the case's steps once, print their times and counters; returns (wall (s), (bearing, steady, creep))."""
    from porolube.coupled.flexible import flexible_bearing_from_case, rigid_counterpart
    from porolube.coupled.flexible_creep import flexible_creep
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.linear import flexible_linear_coefficients as flexible_linear
    from porolube.coupled.steady import solve_steady
    from porolube.pad.cache import clear_setup_cache
    from porolube.rheology.fitting import fit_chain
    from porolube.rheology.spectrum import spectra as tabulate

    if cold:
        clear_setup_cache()
    num = case.numerics
    clock = time.perf_counter
    cpu0 = time.process_time()
    t = [clock()]
    bearing = flexible_bearing_from_case(case)
    t.append(clock())
    steady = solve_flexible_steady(bearing, case.operation.load, tol=num.newton_tol, max_iter=num.max_newton)
    solve_steady(rigid_counterpart(bearing), case.operation.load)
    flexible_linear(bearing, steady)
    t.append(clock())
    pad = bearing.pad
    if pad.step_method == "modal":
        pad.modal_pieces()  # what the creep's first step would build
    set_up = pad.counters
    t.append(clock())
    creep = flexible_creep(bearing, steady, case.load_step, t_start=num.t_start,
                           t_end=num.t_end if num.t_end is not None else FLEXIBLE_T_END,
                           time_tol=num.time_tolerance("flexible"), newton_tol=num.newton_tol,
                           max_newton=num.max_newton)
    t.append(clock())
    fit_chain(creep.t, creep.C, 1)
    fit = fit_chain(creep.t, creep.C, "auto")
    t.append(clock())
    tabulate(fit.chain)
    t.append(clock())
    wall, cpu = t[-1] - t[0], time.process_time() - cpu0
    print(f"case {case.name}: nx = {num.nx}, ny = {num.ny}, film nodes = {steady.x.size}, pad DOFs = {pad.n_full}, "
          f"{'cold' if cold else 'warm'} set-up cache")
    for label, a, b in (("build", 0, 1), ("steady", 1, 2), ("set-up", 2, 3), ("creep", 3, 4), ("fit", 4, 5),
                        ("spectra", 5, 6)):
        print(f"  {label:10s} {t[b] - t[a]:8.2f}")
    print(f"  wall       {wall:8.2f}")
    print(f"  cpu        {cpu:8.2f}")   # the machine is shared: CPU time of this process is the steadier figure
    print(f"steady: h_o = {steady.h_o:.6e} m, {steady.iterations} Newton iterations ({steady.strategy}); "
          f"pad work up to the creep (set-up included): {set_up.factorizations} factorisations, {set_up.solves} solves")
    print(f"creep ({creep.integrator}, time_tol {num.time_tolerance('flexible'):g}): {creep.steps} steps "
          f"({creep.rejected_steps} rejected; {creep.steps + creep.rejected_steps} in all), "
          f"{creep.newton_iterations} Newton iterations (mean {np.mean(creep.newton_per_step):.2f}, "
          f"max {np.max(creep.newton_per_step)} per step), {creep.pad_factorizations} pad factorisations, "
          f"{creep.pad_solves} pad solves; {1e3 * (t[4] - t[3]) / max(creep.steps, 1):.1f} ms per accepted step")
    print(f"creep balances: max |mass| = {np.max(np.abs(creep.mass_imbalance)):.2e}, "
          f"max |load| = {np.max(np.abs(creep.load_imbalance)):.2e}")
    print(f"fit: {fit.n_elements} elements, {fit.message}")
    print("C(t) at t = " + ", ".join(f"{x:g}" for x in TIMES) + " s: "
          + ", ".join(f"{v:.6e}" for v in _compliance_at(creep)) + " m^2/N")
    return wall, (bearing, steady, creep)


def _accuracy(case, bearing, steady, creep) -> None:
    """The largest |C/C_ref − 1| for t ≥ 1e-5 s against the time-converged C_ref: BDF3 at
    time_tol 1e-8, with BDF3 and BDF2 at 1e-7 printed against it as the check that it has converged."""
    from porolube.coupled.flexible_creep import flexible_creep

    num = case.numerics
    runs = {}
    for integrator, tol in (("bdf3", 1e-8), ("bdf3", 1e-7), ("bdf2", 1e-7)):
        t0 = time.perf_counter()
        r = flexible_creep(bearing, steady, case.load_step, t_start=num.t_start, t_end=1e6, time_tol=tol,
                           newton_tol=num.newton_tol, max_newton=num.max_newton, max_steps=50000,
                           integrator=integrator)
        runs[integrator, tol] = r
        print(f"{integrator} at time_tol {tol:g}: {r.steps} steps, {r.message} ({time.perf_counter() - t0:.1f} s)")
    ref = runs["bdf3", 1e-8]
    for key in (("bdf3", 1e-7), ("bdf2", 1e-7)):
        print(f"  {key[0]} at {key[1]:g} against the reference (bdf3 at 1e-8): max |C/C_ref - 1| = "
              f"{max_relative_error(runs[key], ref):.2e} (t >= 1e-5 s)")
    print(f"accuracy of the timed run: max |C/C_ref - 1| = {max_relative_error(creep, ref):.2e} for t >= 1e-5 s")


def max_relative_error(run, ref, t_min: float = 1e-5) -> float:
    """max over the samples t ≥ t_min of ``run`` of |C(t)/C_ref(t) − 1|; C_ref by a cubic spline in
    ln t through its samples (linear interpolation would add ~(Δ ln t)² of its own), and beyond the
    reference's end its last value (it has settled)."""
    from scipy.interpolate import CubicSpline

    t, C = run.t[1:], run.C[1:]
    m = t >= t_min
    keep = ref.t[1:] >= 0.1 * t_min
    spline = CubicSpline(np.log(ref.t[1:][keep]), ref.C[1:][keep])
    return float(np.max(np.abs(C[m] / spline(np.log(np.minimum(t[m], ref.t[-1]))) - 1)))


TIMES = (1e-5, 1e-2, 1.0, 100.0)


def _compliance_at(c, times=TIMES):
    return [float(np.interp(np.log(t), np.log(c.t[1:]), c.C[1:])) if t <= c.t[-1] else float(c.C[-1])
            for t in times]


def time_study(names=("flexible_porous_k1e-15",)) -> None:
    """Each integrator and tolerance against the time-converged creep (BDF3 at 1e-8), at the case's
    mesh; then the automatic fit of the default run, of the reference, and of the reference at the
    default run's times (docs/validation.md, "Creep: time integration")."""
    from scipy.interpolate import CubicSpline

    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.coupled.flexible_creep import flexible_creep
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.rheology.fitting import fit_chain

    for name in names:
        case = load_case(ROOT / "cases" / f"{name}.toml")
        b = flexible_bearing_from_case(case)
        s = solve_flexible_steady(b, case.operation.load)
        runs = {}
        for integrator, tol in (("bdf3", 1e-8), ("bdf3", 1e-7), ("bdf2", 1e-7), ("euler", 1e-3), ("bdf2", 1e-3),
                                ("bdf3", 2e-3), ("bdf3", 1e-3), ("bdf3", 5e-4)):
            t0 = time.perf_counter()
            c = flexible_creep(b, s, case.load_step, t_start=case.numerics.t_start, t_end=1e6, time_tol=tol,
                               max_steps=50000, integrator=integrator)
            runs[integrator, tol] = c
            err = max_relative_error(c, runs["bdf3", 1e-8]) if (integrator, tol) != ("bdf3", 1e-8) else 0.0
            print(f"{name} {integrator} {tol:g}: {c.steps} + {c.rejected_steps} steps, {c.message}; "
                  f"max |C/C_ref - 1| (t >= 1e-5 s) {err:.2e}; max |mass| {np.max(np.abs(c.mass_imbalance)):.1e}; "
                  f"C(1e-5, 1e-2, 1, 100 s) = " + " ".join(f"{v:.6e}" for v in _compliance_at(c))
                  + f" ({time.perf_counter() - t0:.1f} s)", flush=True)
        ref, default = runs["bdf3", 1e-8], runs["bdf3", 1e-3]
        keep = ref.t > 0
        spline = CubicSpline(np.log(ref.t[keep]), ref.C[keep])
        at_default = np.concatenate([[0.0], spline(np.log(np.minimum(default.t[1:], ref.t[-1])))])
        for label, (t, C) in (("the default run (bdf3, 1e-3)", (default.t, default.C)),
                              ("the reference", (ref.t, ref.C)),
                              ("the reference at the default run's times", (default.t, at_default))):
            fit = fit_chain(t, C, "auto")
            print(f"  fit of {label} ({t.size} samples): " + ", ".join(
                f"{p.name} {p.value:.5g}" + (f" ± {p.stderr:.2g}" if p.stderr else "") for p in fit.params))


def study(names=("flexible_nonporous", "flexible_porous_k1e-15")) -> None:
    """Mesh convergence (graded family) and time-step convergence of h_o and C(t)."""
    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.coupled.flexible_creep import flexible_creep
    from porolube.coupled.flexible_steady import solve_flexible_steady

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
    from porolube.coupled.flexible_creep import flexible_creep
    from porolube.coupled.flexible_steady import solve_flexible_steady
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
    elif "--time-study" in sys.argv:
        names = [a for a in sys.argv[1:] if not a.startswith("--")]
        time_study(*([names] if names else []))
    else:
        main(sys.argv[1:])
