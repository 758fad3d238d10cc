"""The whole-case pipeline for rigid pads: steady state, linear coefficients, creep, fits, spectra.

:func:`run_rigid` computes (no files); :func:`write_outputs` writes
``result.json``, ``profiles.csv``, ``creep.csv``, ``spectra.csv`` and the plots,
every one atomically and with provenance.  :func:`run_case` does both and is what
``porolube run`` calls.  A failure (no steady state, creep not settled, fit
failed) raises :class:`porolube.errors.ConvergenceError`; :func:`run_case` then
writes only ``result.json`` with ``"status": "failed"`` and the diagnostics (so a
stale result in the folder can never pass for this run's) and re-raises.

References
----------
SPEC §6 (steady state), §7 (creep test), §8 (fits and spectra), §10 (rigid checks).
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from porolube.coupled.creep import CreepResult, creep
from porolube.coupled.linear import LinearCoefficients, linear_coefficients
from porolube.coupled.rigid import RigidBearing, rigid_bearing
from porolube.coupled.steady import SteadyResult, solve_steady
from porolube.errors import ConvergenceError, UserInputError
from porolube.io.provenance import atomic_savefig, atomic_write_json, atomic_write_text, csv_text, provenance

#: How long the creep test is expected to run, in units of the linear τ = B/K, for the progress bar.
_PROGRESS_SPAN_TAU = 100.0


@dataclass(frozen=True)
class Timings:
    """Wall-clock seconds spent in each part of a run."""

    build: float
    steady: float
    linear: float
    creep: float
    fit: float
    spectra: float

    @property
    def total(self) -> float:
        return self.build + self.steady + self.linear + self.creep + self.fit + self.spectra

    def to_dict(self) -> dict:
        return {f"{k}_s": v for k, v in self.__dict__.items()} | {"total_s": self.total}


@dataclass(frozen=True, eq=False)
class RigidRun:
    """Everything computed for one rigid-pad case.

    Attributes
    ----------
    case : porolube.io.case.Case
    bearing : RigidBearing
    steady : SteadyResult — at W
    linear : LinearCoefficients — K and B at the steady state
    creep : CreepResult — after the step W → W + ΔW
    fit_one : ChainFit — one fractional Kelvin–Voigt element
    fit : ChainFit — the element count chosen automatically (BIC)
    spectra : Spectra — storage, loss and damping of ``fit.chain``
    timings : Timings
    """

    case: object
    bearing: RigidBearing
    steady: SteadyResult
    linear: LinearCoefficients
    creep: CreepResult
    fit_one: object
    fit: object
    spectra: object
    timings: Timings


def build_bearing(geometry, lubricant, operation, pad, numerics) -> RigidBearing:
    """A :class:`RigidBearing` from the case's sections (SI floats).

    Parameters
    ----------
    geometry : Geometry — length L, pad_height H (m) and tilt m (m)
    lubricant : Lubricant — viscosity μ (Pa·s)
    operation : Operation — speed U (m/s)
    pad : Pad — kind (must be "rigid"), permeability k (m²), slip_coefficient α_BJ
    numerics : Numerics — nx, ny, first_dx, first_dy (m), cavitation

    Raises
    ------
    UserInputError — a flexible pad (not yet supported)
    """
    if pad.kind != "rigid":
        raise UserInputError(
            f"pad.kind = {pad.kind!r}: flexible pads are not yet supported by `porolube run` (use pad.kind = \"rigid\")"
        )
    return rigid_bearing(
        length=geometry.length,
        pad_height=geometry.pad_height,
        tilt=geometry.tilt,
        viscosity=lubricant.viscosity,
        speed=operation.speed,
        permeability=pad.permeability,
        slip_coefficient=pad.slip_coefficient,
        nx=numerics.nx,
        ny=numerics.ny,
        first_dx=numerics.first_dx,
        first_dy=numerics.first_dy,
        cavitation=numerics.cavitation,
    )


def run_rigid(case, progress: Callable[[float, float], None] | None = None) -> RigidRun:
    """Run steady state, linearisation, creep test, fits and spectra for a rigid-pad case.

    Parameters
    ----------
    case : porolube.io.case.Case
    progress : callable, optional — ``progress(t, t_expected)`` after each creep step (s, s);
        ``t_expected`` is 100 τ of the linearised film, roughly where C(t) settles

    Returns
    -------
    RigidRun

    Raises
    ------
    UserInputError — a flexible pad
    NoSteadyStateError — the steady state did not converge
    ConvergenceError — the creep did not settle, or a fit failed
    """
    from porolube.rheology.fitting import fit_chain
    from porolube.rheology.spectrum import spectra as tabulate

    num = case.numerics
    clock = time.perf_counter
    t0 = clock()
    bearing = build_bearing(case.geometry, case.lubricant, case.operation, case.pad, num)
    t1 = clock()
    steady = solve_steady(bearing, case.operation.load, tol=num.newton_tol, max_iter=num.max_newton)
    t2 = clock()
    lin = linear_coefficients(bearing, steady)
    t3 = clock()
    expected = _PROGRESS_SPAN_TAU * lin.tau
    response = creep(
        bearing,
        steady,
        case.load_step,
        t_start=num.t_start,
        t_end=num.t_end if num.t_end is not None else max(1e4 * lin.tau, 10.0 * num.t_start),
        time_tol=num.time_tolerance("rigid"),
        newton_tol=num.newton_tol,
        max_newton=num.max_newton,
        progress=None if progress is None else (lambda t: progress(t, expected)),
    )
    t4 = clock()
    if not response.success:
        raise ConvergenceError(
            response.message,
            diagnostics={"steps": response.steps, "t_last_s": float(response.t[-1]),
                         "rejected_steps": response.rejected_steps},
        )
    fit_one = fit_chain(response.t, response.C, 1)
    fit = fit_chain(response.t, response.C, "auto")
    t5 = clock()
    for label, f in (("one-element", fit_one), ("automatic", fit)):
        if not f.success:
            raise ConvergenceError(f"{label} fit failed: {f.message}", diagnostics={"n_elements": f.n_elements})
    table = tabulate(fit.chain)
    t6 = clock()
    return RigidRun(
        case=case,
        bearing=bearing,
        steady=steady,
        linear=lin,
        creep=response,
        fit_one=fit_one,
        fit=fit,
        spectra=table,
        timings=Timings(build=t1 - t0, steady=t2 - t1, linear=t3 - t2, creep=t4 - t3, fit=t5 - t4, spectra=t6 - t5),
    )


def _provenance(case) -> dict:
    from porolube.io.case import case_hash

    return provenance(input_hash=case_hash(case), case_name=case.name, case_hash=case_hash(case))


def result_record(run: RigidRun, harmonic=None) -> dict:
    """The content of ``result.json`` (SI, unit-suffixed keys, per unit bearing depth).

    ``harmonic`` (a :class:`porolube.coupled.harmonic.HarmonicRun`, ``--method both``)
    adds the ``harmonic`` block.
    """
    record = {
        "status": "complete",
        "case": run.case.name,
        "configuration": run.case.configuration,
        "steady": run.steady.to_dict(),
        "linear": run.linear.to_dict(),
        "creep": run.creep.to_dict(),
        "fit": run.fit.to_dict(),
        "fit_one_element": run.fit_one.to_dict(),
        "timings": run.timings.to_dict(),
        "provenance": _provenance(run.case),
    }
    if harmonic is not None:
        from porolube.coupled.harmonic import harmonic_record

        record["harmonic"] = harmonic_record(harmonic)
    return record


def write_outputs(
    run: RigidRun, out_dir: str | Path, plots: bool = True, vtu: bool = False, harmonic=None
) -> list[Path]:
    """Write the run's files into ``out_dir``; ``result.json`` is written last.

    ``harmonic`` (``--method both``) adds the direct and fitted spectra side by side,
    the fit-error table and the comparison figure
    (:func:`porolube.coupled.harmonic.write_harmonic_outputs`).

    ``vtu`` adds ``pore_pressure.vtu`` (the steady pore pressure on the pad mesh) for a
    porous pad; an impermeable rigid pad has no pad field to write.

    Returns
    -------
    list of Path — the files written
    """
    out = Path(out_dir)
    prov = _provenance(run.case)
    comment = {k: prov[k] for k in ("package", "version", "git_revision", "date_utc", "case_hash")}
    s, c, sp = run.steady, run.creep, run.spectra
    files = [
        atomic_write_text(out / "profiles.csv", csv_text(["x_m", "h_m", "P_Pa"], [s.x, s.h, s.P], comment)),
        atomic_write_text(out / "creep.csv", csv_text(["t_s", "D_m", "C_m_per_N"], [c.t, c.D, c.C], comment)),
        atomic_write_text(
            out / "spectra.csv",
            csv_text(
                ["omega_rad_s", "storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m"],
                [sp.omega, sp.storage, sp.loss, sp.damping],
                comment,
            ),
        ),
    ]
    if plots:
        files += _write_plots(run, out)
    if vtu and run.steady.pore_pressure is not None:
        files.append(_write_pore_pressure_vtu(run, out / "pore_pressure.vtu"))
    if harmonic is not None:
        from porolube.coupled.harmonic import write_harmonic_outputs

        files += write_harmonic_outputs(harmonic, out, comment, plots=plots)
    files.append(atomic_write_json(out / "result.json", result_record(run, harmonic)))
    return files


def _write_pore_pressure_vtu(run: RigidRun, path: Path) -> Path:
    """The steady pore pressure on the pad mesh as VTU (temporary file + rename: atomic)."""
    import os
    import tempfile

    import meshio

    mesh = run.bearing.pad.pad_mesh.mesh
    points = np.column_stack([mesh.p[0], mesh.p[1], np.zeros(mesh.p.shape[1])])
    data = meshio.Mesh(points, [("quad", mesh.t.T)], point_data={"pore_pressure_Pa": run.steady.pore_pressure})
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".vtu", dir=path.parent)
    os.close(fd)
    try:
        meshio.write(tmp, data, file_format="vtu")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def _write_plots(run: RigidRun, out: Path) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from porolube.report import bearing_plots as bp
    from porolube.report.rheology_plots import write_fit_figures

    figures = {"profiles": bp.profiles_figure(run.steady)}
    if run.steady.pore_pressure is not None:
        fig, ax = plt.subplots(figsize=(7, 3))
        bp.plot_pore_pressure(run.steady, run.bearing.pad.pad_mesh, ax=ax)
        figures["pore_pressure"] = fig
    written = []
    for name, fig in figures.items():
        for ext in ("png", "pdf"):
            written.append(atomic_savefig(fig, out / f"{name}.{ext}", dpi=150, bbox_inches="tight"))
        plt.close(fig)
    # compliance with its fit (and residuals), storage and loss, damping
    return written + write_fit_figures(run.fit, out)


def failure_record(case, exc: Exception) -> dict:
    """A ``result.json`` that says the run failed (and holds no results)."""
    diagnostics = getattr(exc, "diagnostics", {})
    safe = {}
    for key, value in diagnostics.items():
        try:
            safe[key] = np.asarray(value, dtype=float).tolist()
        except (TypeError, ValueError):
            safe[key] = str(value)
    return {
        "status": "failed",
        "error": f"{type(exc).__name__}: {exc}",
        "diagnostics": safe,
        "provenance": _provenance(case),
    }


#: ``porolube run --method``: the creep test (default), the direct impedance, or both.
METHODS = ("creep", "harmonic", "both")


def run_case(
    case,
    out_dir: str | Path | None = None,
    progress: Callable[[float, float], None] | None = None,
    method: str = "creep",
) -> tuple[RigidRun, list[Path]]:
    """Run a case and write its outputs (default folder ``case.output.directory``).

    ``method`` is one of :data:`METHODS`: "harmonic" computes the direct K*(ω) only
    (and returns a :class:`porolube.coupled.harmonic.HarmonicRun` instead of a
    RigidRun); "both" runs the creep test too and adds the comparison.

    On a :class:`ConvergenceError` only a failure record ``result.json`` is written,
    then the error is re-raised.
    """
    if method not in METHODS:
        raise UserInputError(f"--method must be one of {', '.join(METHODS)}, got {method!r}")
    out = Path(out_dir if out_dir is not None else case.output.directory)
    harmonic = None
    try:
        if method == "harmonic":
            from porolube.coupled.harmonic import run_harmonic

            harmonic = run_harmonic(case)
            return harmonic, _write_harmonic_only(harmonic, out)
        if case.pad.kind == "flexible":  # issue 5: the coupled flexible pad
            from porolube.coupled.flexible_run import run_flexible

            run = run_flexible(case, progress=progress)
        else:
            run = run_rigid(case, progress=progress)
        if method == "both":
            from porolube.coupled.harmonic import run_harmonic

            harmonic = run_harmonic(case, rigid_run=run)
    except ConvergenceError as exc:
        atomic_write_json(out / "result.json", failure_record(case, exc))
        raise
    extras = []
    if case.pad.kind == "flexible":  # film against the rigid pad, pad fields, per-step balances
        from porolube.coupled.flexible_run import write_flexible_extras

        extras = write_flexible_extras(run, out, plots=case.output.plots, vtu=case.output.vtu)
    return run, extras + write_outputs(run, out, plots=case.output.plots, vtu=case.output.vtu, harmonic=harmonic)


def _write_harmonic_only(harmonic, out: Path) -> list[Path]:
    """``--method harmonic``: profiles.csv, spectra_direct.csv and result.json (no creep, no fit)."""
    from porolube.coupled.harmonic import harmonic_record, write_harmonic_outputs

    prov = _provenance(harmonic.case)
    comment = {k: prov[k] for k in ("package", "version", "git_revision", "date_utc", "case_hash")}
    s = harmonic.steady
    files = [atomic_write_text(out / "profiles.csv", csv_text(["x_m", "h_m", "P_Pa"], [s.x, s.h, s.P], comment))]
    files += write_harmonic_outputs(harmonic, out, comment, plots=harmonic.case.output.plots)
    record = {
        "status": "complete",
        "case": harmonic.case.name,
        "configuration": harmonic.case.configuration,
        "method": "harmonic",
        "steady": s.to_dict(),
        "harmonic": harmonic_record(harmonic),
        "provenance": prov,
    }
    files.append(atomic_write_json(out / "result.json", record))
    return files
