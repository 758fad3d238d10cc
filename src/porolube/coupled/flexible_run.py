"""The whole-case pipeline for flexible pads: steady state, creep, fits, spectra (SPEC §6–§8).

:func:`run_flexible` mirrors :func:`porolube.coupled.run.run_rigid` and returns a
:class:`FlexibleRun` with the same attributes, so :func:`porolube.coupled.run.write_outputs`
writes the same files and ``result.json`` keys as for the rigid cases.  The extra
``comparison`` attribute holds the rigid steady state with the same k on the same grid.

References
----------
SPEC §6 (steady state), §7 (creep test), §8 (fits and spectra).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from porolube.coupled.flexible import (
    FlexibleBearing,
    FlexibleSteadyResult,
    flexible_bearing,
    rigid_counterpart,
    solve_flexible_steady,
)
from porolube.coupled.flexible_creep import FlexibleCreepResult, flexible_creep
from porolube.coupled.linear import LinearCoefficients
from porolube.errors import ConvergenceError
from porolube.film.reynolds import film_jacobian
from porolube.pad.poroviscoelastic import PadMaterial

#: expected end of a flexible creep test (s), for the progress bar only
_PROGRESS_SPAN_S = 1e3


def flexible_linear(bearing: FlexibleBearing, steady: FlexibleSteadyResult) -> LinearCoefficients:
    """K = −dW/dh_o of the relaxed pad (exact Jacobian) and B of the film on the frozen pad.

    For a flexible pad ``stiffness`` is the relaxed static stiffness along the steady
    branch (N/m²) and ``damping`` the squeeze damping of the film on the deformed pad
    held still (N·s/m²).

    References
    ----------
    SPEC §6, §10 (the rigid analogue).
    """
    from porolube.coupled.flexible import _scales, coupled_system

    op = bearing.pad.steady_operator()
    sc = _scales(bearing, steady.load, steady.h_o)
    s = coupled_system(bearing, op, steady.P[1:-1], steady.h_o, steady.load, sc)
    n = s.J.shape[0] - 1
    # [J_PP, J_Ph] δz = 0 with δh_o fixed: δP = −J_PP⁻¹ J_Ph δh; δW = vᵀ δP
    v = bearing.grid.volume[1:-1]
    dP = -np.linalg.solve(s.J[:n, :n], s.J[:n, n]) * sc.pressure / sc.height
    stiffness = -float(v @ dP)
    jac = film_jacobian(steady.P, steady.h, bearing.grid, bearing.film)
    rhs = bearing.grid.volume[1:-1]  # ∂R/∂ḣ_o with the pad frozen
    film_dP = jac.dP.toarray()
    damping = float(v @ np.linalg.solve(film_dP, rhs))
    return LinearCoefficients(stiffness=stiffness, damping=damping)


@dataclass(frozen=True, eq=False)
class FlexibleRun:
    """Everything computed for one flexible-pad case (attributes as :class:`RigidRun`).

    Attributes
    ----------
    case, bearing, steady, linear, creep, fit_one, fit, spectra, timings : as for rigid runs
    comparison : SteadyResult — the rigid pad with the same k on the same grid
    """

    case: object
    bearing: FlexibleBearing
    steady: FlexibleSteadyResult
    linear: LinearCoefficients
    creep: FlexibleCreepResult
    fit_one: object
    fit: object
    spectra: object
    timings: object
    comparison: object


def build_flexible_bearing(case) -> FlexibleBearing:
    """A :class:`FlexibleBearing` from a case (SI floats); the case's mesh, graded by default."""
    g, num = case.geometry, case.numerics
    return flexible_bearing(
        length=g.length,
        pad_height=g.pad_height,
        tilt=g.tilt,
        viscosity=case.lubricant.viscosity,
        speed=case.operation.speed,
        material=PadMaterial.from_case(case.pad, case.lubricant.viscosity),
        slip_coefficient=case.pad.slip_coefficient,
        nx=num.nx,
        ny=num.ny,
        first_dx=num.first_dx,
        first_dy=num.first_dy,
        cavitation=num.cavitation,
    )


def run_flexible(case, progress: Callable[[float, float], None] | None = None) -> FlexibleRun:
    """Steady state, creep test, fits and spectra of a flexible-pad case.

    Raises
    ------
    NoSteadyStateError — no steady state (capacity exceeded, or the film closes)
    ConvergenceError — the creep did not settle, or a fit failed
    """
    from porolube.coupled.run import Timings
    from porolube.coupled.steady import solve_steady
    from porolube.rheology.fitting import fit_chain
    from porolube.rheology.spectrum import spectra as tabulate

    num = case.numerics
    clock = time.perf_counter
    t0 = clock()
    bearing = build_flexible_bearing(case)
    t1 = clock()
    steady = solve_flexible_steady(bearing, case.operation.load, tol=num.newton_tol, max_iter=num.max_newton)
    comparison = solve_steady(rigid_counterpart(bearing), case.operation.load)
    t2 = clock()
    lin = flexible_linear(bearing, steady)
    t3 = clock()
    time_tol = num.time_tolerance("flexible")
    response = flexible_creep(
        bearing, steady, case.load_step,
        t_start=num.t_start,
        t_end=num.t_end if num.t_end is not None else 1e6,
        time_tol=time_tol,
        newton_tol=num.newton_tol,
        max_newton=num.max_newton,
        progress=None if progress is None else (lambda t: progress(t, _PROGRESS_SPAN_S)),
    )
    t4 = clock()
    if not response.success:
        raise ConvergenceError(response.message, diagnostics={"steps": response.steps,
                                                              "t_last_s": float(response.t[-1])})
    fit_one = fit_chain(response.t, response.C, 1)
    fit = fit_chain(response.t, response.C, "auto")
    t5 = clock()
    if not fit.success:
        # a chain of positive stiffnesses cannot represent every response (an overshoot, say):
        # say so with the residual instead of forcing the fit
        raise ConvergenceError(f"automatic fit failed: {fit.message}",
                               diagnostics={"n_elements": fit.n_elements, "rms_residual": fit.rms_residual})
    table = tabulate(fit.chain)
    t6 = clock()
    return FlexibleRun(
        case=case, bearing=bearing, steady=steady, linear=lin, creep=response, fit_one=fit_one, fit=fit,
        spectra=table,
        timings=Timings(build=t1 - t0, steady=t2 - t1, linear=t3 - t2, creep=t4 - t3, fit=t5 - t4, spectra=t6 - t5),
        comparison=comparison,
    )


def write_flexible_extras(run: FlexibleRun, out_dir, plots: bool = True, vtu: bool = False) -> list:
    """The files a flexible run writes besides the rigid set (call before ``write_outputs``).

    ``profiles_vs_rigid.csv``, ``creep_balances.csv`` (per-step mass and load balance) and,
    with ``plots``, ``film_vs_rigid`` and ``pad_fields`` figures; with ``vtu``,
    ``pad_steady.vtu`` (displacement, pore pressure, effective stress, Darcy flux).
    """
    from pathlib import Path

    from porolube.coupled.run import _provenance
    from porolube.io.provenance import atomic_savefig, atomic_write_text, csv_text
    from porolube.pad.fields import pad_fields

    out = Path(out_dir)
    prov = _provenance(run.case)
    comment = {k: prov[k] for k in ("package", "version", "git_revision", "date_utc", "case_hash")}
    s, r, c = run.steady, run.comparison, run.creep
    files = [
        atomic_write_text(out / "profiles_vs_rigid.csv", csv_text(
            ["x_m", "h_m", "P_Pa", "u_y_m", "h_rigid_m", "P_rigid_Pa"], [s.x, s.h, s.P, s.u_y, r.h, r.P], comment)),
        atomic_write_text(out / "creep_balances.csv", csv_text(
            ["t_s", "inlet_m2_per_s", "outlet_m2_per_s", "leakage_m2_per_s", "film_volume_rate_m2_per_s",
             "mass_imbalance", "load_imbalance", "newton_iterations"],
            [c.t[1:], c.inlet_flow, c.outlet_flow, c.leakage, c.film_volume_rate, c.mass_imbalance,
             c.load_imbalance, c.newton_per_step], comment)),
    ]
    fields = pad_fields(run.bearing.pad, s.pad_state)
    if plots:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from porolube.coupled import flexible_plots as fp

        fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
        fp.plot_pressure_against_rigid(s, r, ax=a)
        fp.plot_film_against_rigid(s, r, ax=b)
        figures = {"film_vs_rigid": fig, "pad_fields": fp.pad_fields_figure(fields)}
        for name, f in figures.items():
            for ext in ("png", "pdf"):
                files.append(atomic_savefig(f, out / f"{name}.{ext}", dpi=150, bbox_inches="tight"))
            plt.close(f)
    if vtu:
        from porolube.pad.vtu import write_vtu

        files.append(write_vtu(out / "pad_steady.vtu", fields, input_hash=prov.get("input_hash")))
    return files


def run_load_curve(case, out_dir, max_factor: float = 10.0):
    """Trace h_o(W) from light loads up to the load capacity and write it (``--load-curve``).

    Writes ``load_curve.csv`` (W, h_o, min h, max P), ``load_curve.json`` (capacity and how
    the trace ended) and, with plots, ``load_curve.png/pdf``.  The trace stops past the
    fold, when the film closes, or at ``max_factor`` × the case's load.

    Returns
    -------
    (LoadCurve, list of Path)
    """
    from pathlib import Path

    from porolube.coupled.continuation import load_curve
    from porolube.coupled.run import _provenance
    from porolube.io.provenance import atomic_savefig, atomic_write_json, atomic_write_text, csv_text

    bearing = build_flexible_bearing(case)
    load = case.operation.load
    curve = load_curve(bearing, load, max_load=max_factor * load, max_points=2000)
    out = Path(out_dir)
    prov = _provenance(case)
    comment = {k: prov[k] for k in ("package", "version", "git_revision", "date_utc", "case_hash")}
    files = [atomic_write_text(out / "load_curve.csv", csv_text(
        ["load_N_per_m", "h_o_m", "min_film_m", "max_pressure_Pa"],
        [curve.load, curve.h_o, curve.min_film, curve.max_pressure], comment))]
    if case.output.plots:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from porolube.coupled.flexible_plots import plot_load_curve

        fig, ax = plt.subplots(figsize=(6, 4), constrained_layout=True)
        plot_load_curve(curve, ax=ax)
        for ext in ("png", "pdf"):
            files.append(atomic_savefig(fig, out / f"load_curve.{ext}", dpi=150, bbox_inches="tight"))
        plt.close(fig)
    record = {"status": "complete" if curve.success else "failed", "case": case.name, **curve.to_dict(),
              "provenance": prov}
    files.append(atomic_write_json(out / "load_curve.json", record))
    if not curve.success:
        raise ConvergenceError(curve.message, diagnostics=curve.diagnostics())
    return curve, files
