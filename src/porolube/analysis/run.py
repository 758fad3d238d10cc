"""``porolube.run``: one entry point for every bearing and every analysis.

    result = porolube.run(case, analyses=("creep",))          # or ("harmonic",), both, ("load_curve",)

It picks the model for ``case.pad.kind`` from :data:`porolube.coupled.models.MODELS`,
then runs, in order, what the analyses need: the load curve; the steady state and the
model's companion results; the linear coefficients; the creep test and its fits; the
spectra; the direct impedance.  It writes no file and draws no figure
(:func:`porolube.io.outputs.write_outputs` does that from the returned record).

Nothing computed is thrown away.  A step that fails is recorded in the result's
``failures`` and the run goes on with what does not depend on it: a creep test that does
not settle, or a creep curve that no positive chain represents, still gets storage, loss
and damping from the direct impedance, labelled as such.  A bad case raises
:class:`porolube.errors.UserInputError`; SIGINT (or SIGTERM, where the caller turns it
into KeyboardInterrupt) raises :class:`porolube.errors.RunInterrupted` carrying the
partial result.

References
----------
docs/theory.md, "Steady state", "Creep test", "Fractional Kelvin–Voigt models" (fits and spectra), "Closed-form checks"; docs/architecture.md.
"""
from __future__ import annotations

import time
from collections.abc import Callable, Sequence

from porolube.analysis.harmonic import harmonic_analysis
from porolube.analysis.results import ANALYSES, ROUTE_DIRECT, ROUTE_FIT, RunResult, StepFailure, Timings
from porolube.coupled.film_check import check_film_mesh
from porolube.coupled.models import model_for
from porolube.errors import ConvergenceError, RunInterrupted, UserInputError

__all__ = ["run", "resolve_analyses"]

#: ``porolube run --method``: the analyses each stands for.
METHODS = {"creep": ("creep",), "harmonic": ("harmonic",), "both": ("creep", "harmonic"), "history": ("history",)}


def resolve_analyses(analyses: str | Sequence[str]) -> tuple[str, ...]:
    """The analyses as a tuple in :data:`ANALYSES` order; a method name ("both") is accepted.

    Raises
    ------
    UserInputError — an unknown analysis, or none
    """
    if isinstance(analyses, str):
        items = METHODS.get(analyses, (analyses,))
    else:
        items = tuple(analyses)
    unknown = [a for a in items if a not in ANALYSES]
    if unknown or not items:
        raise UserInputError(
            f"analyses must be chosen from {', '.join(ANALYSES)} (or a method: {', '.join(METHODS)}), "
            f"got {unknown[0] if unknown else 'none'!r}"
        )
    return tuple(a for a in ANALYSES if a in items)


def _as_case(case):
    """A Case from a Case, a case-file path or a reference-case name."""
    from pathlib import Path

    from porolube.io.case import Case, load_case, reference_case

    if isinstance(case, Case):
        return case
    if isinstance(case, (str, Path)) and (Path(case).suffix == ".toml" or Path(case).exists()):
        return load_case(case)
    if isinstance(case, str):
        return reference_case(case)
    raise UserInputError(f"run: expected a Case, a case file or a reference-case name, got {type(case).__name__}")


class _Run:
    """The pieces of a run as they are computed (so an interrupt or a failure keeps them)."""

    def __init__(self, case, analyses, inputs):
        self.fields: dict = dict(case=case, analyses=analyses, inputs=dict(inputs or {}))
        self.failures: list[StepFailure] = []
        self.times: dict[str, float] = {}
        self.current = "set-up"

    def timed(self, part: str, fn, *args, **kwargs):
        self.current = part
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            self.times[part] = self.times.get(part, 0.0) + time.perf_counter() - t0

    def fail(self, step: str, message: str, kind: str = "solver", diagnostics: dict | None = None) -> None:
        self.failures.append(StepFailure(step, message, kind, dict(diagnostics or {})))

    def result(self) -> RunResult:
        return RunResult(**self.fields, failures=tuple(self.failures), timings=Timings(**self.times))


def run(
    case,
    analyses: str | Sequence[str] | None = None,
    progress: Callable[[float, float], None] | None = None,
    *,
    history=None,
    inputs: dict | None = None,
    model_options: dict | None = None,
    accuracy: float | None = None,
    estimate: bool = True,
) -> RunResult:
    """Run the analyses of one case: pure computation, no files written.

    Parameters
    ----------
    case : Case, or a case-file path, or a reference-case name ("rigid_porous_k1e-14")
    analyses : sequence of "creep", "harmonic", "load_curve", "history", or a method name
        ("creep", "harmonic", "both", "history"); default "history" when the case has a
        ``[history]`` (or ``history`` is given), else "creep"
    progress : callable, optional — ``progress(t, t_expected)`` after each creep step (s, s)
    inputs : dict, optional — how the case was given (case file, overrides as typed), kept
        verbatim in the result
    model_options : dict, optional — passed to the model's ``from_case`` (e.g. shared pad
        operators)
    history : History or mapping, optional — a ``[history]`` section for this run (keys as in a
        case file, docs/transient.md), replacing the case's
    accuracy : float, optional — a relative accuracy (0.01 = 1 %) every headline number's
        error estimate must meet: the mesh (and the time steps) are refined until it is, or
        until the solvers' limits, which records a failed check (default the case's
        ``numerics.accuracy``; docs/trust.md)
    estimate : bool — estimate the numerical error of the headline numbers
        (:mod:`porolube.analysis.accuracy`; ``result.accuracy``); False skips it

    Returns
    -------
    RunResult — ``status`` "complete", "partial" (a step failed; what came before is kept) or
    "failed" (no steady state; the diagnostics say why, with the load capacity where known)

    Raises
    ------
    UserInputError — a bad case or analysis, or a film mesh that does not resolve the load
        (:mod:`porolube.coupled.film_check`)
    RunInterrupted — SIGINT during the run; ``.partial`` holds what was computed

    References
    ----------
    docs/theory.md, "Steady state", "Creep test", "Fractional Kelvin–Voigt models"; module docstring.
    """
    case = _as_case(case)
    if history is not None:
        case = _with_history(case, history)
    if analyses is None:
        analyses = ("history",) if case.history.kind != "none" else ("creep",)
    analyses = resolve_analyses(analyses)
    if case.geometry.width is not None:  # a finite pad: the steady state and K, B (docs/finite-width.md)
        from porolube.coupled.width_model import finite_analyses

        analyses = finite_analyses(analyses, flexible=case.pad.kind == "flexible")
        if accuracy is not None or case.numerics.accuracy is not None:
            raise UserInputError("numerics.accuracy: refining a finite pad (geometry.width set) to an accuracy is not "
                                 "available yet (its error estimates are reported); leave numerics.accuracy (and "
                                 "--accuracy) out")
    if "history" in analyses and case.history.kind == "none":
        raise UserInputError("history: the case has no [history] (set history.kind, or pass history=...)")
    if "history" in analyses:
        from porolube.analysis.history import load_history

        load_history(case, _case_dir(inputs))  # a bad table file is named before anything is computed
    check_film_mesh(case)  # the one case check that needs a (film) solve: not run on reading a case
    target = case.numerics.accuracy if accuracy is None else check_accuracy(accuracy)
    if target is not None:
        from porolube.analysis.refine import run_to_accuracy

        return run_to_accuracy(case, analyses, target, run_once, progress=progress, inputs=inputs,
                               model_options=model_options)
    return run_once(case, analyses, progress, inputs=inputs, model_options=model_options, estimate=estimate)


def check_accuracy(value) -> float:
    """A requested relative accuracy: a number in (0, 0.5] (0.01 = 1 %).

    Raises
    ------
    UserInputError — zero, negative, above 50 % or not a number
    """
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise UserInputError(f"accuracy: expected a relative accuracy such as 0.01 or 1%, got {value!r}") from None
    if not (0.0 < v <= MAX_ACCURACY) or v != v:
        raise UserInputError(f"accuracy: must be in (0, {MAX_ACCURACY:g}] (0.01 = 1 %), got {value!r}")
    return v


#: Loosest accuracy a run may be asked for (50 %): above it an estimate means nothing.
MAX_ACCURACY = 0.5


def run_once(case, analyses, progress=None, *, inputs=None, model_options=None, estimate: bool = True,
             companion=None) -> RunResult:
    """One run on the case's own mesh: the analyses, then (``estimate``) the error estimates
    from ``companion`` (default: the same solves on the mesh family's coarser level)."""
    r = _Run(case, analyses, inputs)
    try:
        _compute(r, case, analyses, progress, model_options or {})
        if estimate and r.fields.get("steady") is not None:
            r.fields["accuracy"] = r.timed("accuracy", _estimate, r, companion)
    except KeyboardInterrupt:
        r.fail("interrupted", f"stopped by SIGINT or SIGTERM during the {r.current.replace('_', ' ')} step; "
               "what was computed before it is kept", kind="interrupted")
        raise RunInterrupted(r.result()) from None
    return r.result()


def _estimate(r: "_Run", companion=None):
    """The accuracy report of what ``r`` computed, with a coarser companion (a finer one where the
    coarser level is outside the solvers' ranges)."""
    from porolube.analysis import accuracy as acc

    partial = r.result()
    if getattr(partial.model, "finite_width", False):  # a finite pad's own mesh family
        from porolube.analysis.width_accuracy import width_estimate

        return width_estimate(partial)
    creep_companion = None
    if companion is None:
        creep = partial.creep is not None and partial.creep.success
        omega = partial.harmonic.direct.omega if partial.harmonic is not None else None
        # the coarser level: the creep curve's errors, and a second two-level estimate of the rest
        creep_companion = acc.companion_run(partial.case, acc.CREEP_LEVEL, creep=creep, time_error=creep,
                                            omega=omega, secant=creep)
        if creep_companion.case is None:
            creep_companion = None  # outside the solvers' ranges: the nearer level gives the creep's errors
        nearer_creep = creep and creep_companion is None
        companion = acc.companion_run(partial.case, acc.STEADY_LEVEL, creep=nearer_creep, time_error=nearer_creep,
                                      omega=omega, secant=creep)
        if companion.case is None:
            companion = acc.companion_run(partial.case, -acc.STEADY_LEVEL, creep=nearer_creep,
                                          time_error=nearer_creep, omega=omega, secant=creep)
    return acc.estimate(partial, companion, creep_companion)


def _case_dir(inputs: dict):
    """The folder of the case file a run was given (where a relative history table is also looked for)."""
    from pathlib import Path

    source = (inputs or {}).get("source")
    return Path(source).parent if isinstance(source, str) and source and source != "<dict>" else None


def _with_history(case, history):
    """``case`` with its ``[history]`` replaced by ``history`` (a History, or a mapping of its keys)."""
    from porolube.io.case import History, parse_case

    data = history.model_dump(mode="json") if isinstance(history, History) else dict(history)
    return parse_case({**case.to_dict(), "history": data})


def _history_step(r: _Run, model, case, steady, progress) -> None:
    """The history analysis; an interrupt keeps its series (then re-raised), a failure is recorded."""
    from pathlib import Path

    from porolube.analysis.history import history_analysis, interrupted_analysis, load_history
    from porolube.coupled.history import HistoryInterrupted

    case_dir = _case_dir(r.fields["inputs"])
    end = load_history(case, case_dir).t_end or 1e3
    tick = None if progress is None else (lambda t: progress(t, end))
    try:
        h = r.timed("history", history_analysis, model, case, steady=steady, case_dir=case_dir, progress=tick)
    except HistoryInterrupted as exc:
        r.fields["history"] = interrupted_analysis(exc, case)
        raise KeyboardInterrupt from None
    except ConvergenceError as exc:
        r.fail("history", str(exc), diagnostics=exc.diagnostics)
        return
    r.fields["history"] = h
    if h.result.status == "failed":
        r.fail("history", h.result.message, diagnostics={"steps": h.result.steps, "t_last_s": float(h.result.t[-1])})


def _compute(r: _Run, case, analyses, progress, model_options) -> None:
    from porolube.rheology.fitting import fit_chain
    from porolube.rheology.spectrum import spectra as tabulate

    model = r.timed("build", model_for, case, **model_options)
    r.fields["model"] = model
    if "load_curve" in analyses:
        curve = r.timed("load_curve", model.load_curve)
        r.fields["load_curve"] = curve
        if not curve.success:
            r.fail("load_curve", curve.message, diagnostics=curve.diagnostics())
    try:
        steady = r.timed("steady", model.steady)
    except ConvergenceError as exc:
        r.fail("steady", str(exc), diagnostics=exc.diagnostics)
        return
    r.fields["steady"] = steady
    r.fields["companions"] = r.timed("companions", model.companions, steady)
    linear = r.timed("linear", model.linear, steady)  # cheap, and every analysis reports K and B
    r.fields["linear"] = linear
    if "history" in analyses:
        _history_step(r, model, case, steady, progress)
    # a finite rigid pad runs its steady state, K and B only (its response is exactly K + iωB)
    finite = getattr(model, "finite_width", False)
    needs_spectra = "creep" in analyses and not (finite and model.kind == "rigid")
    units = "m/N" if finite else "m2/N"  # a finite pad's totals, a plane pad's per unit depth
    if needs_spectra:
        creep = r.timed("creep", model.creep, steady, progress, linear)
        r.fields["creep"] = creep
        fit = None
        if not creep.success:
            r.fail("creep", creep.message, diagnostics={
                "steps": creep.steps, "rejected_steps": creep.rejected_steps, "t_last_s": float(creep.t[-1])})
        else:
            # C(t) per unit depth (m²/N; a finite pad's m/N): stiffnesses in N/m² (N/m), the scaled objective
            r.fields["fit_one"] = r.timed("fit", fit_chain, creep.t, creep.C, 1, units=units)
            fit = r.timed("fit", fit_chain, creep.t, creep.C, "auto", units=units)
            r.fields["fit"] = fit
            if fit.success:
                r.fields["spectra"] = r.timed("spectra", tabulate, fit.chain, case.numerics.omega_grid())
                r.fields["spectra_route"] = ROUTE_FIT
            else:
                # a chain of positive stiffnesses cannot represent every response (an overshoot,
                # say): the fit is refused with its reason, and the spectra come from K*(ω)
                r.fail("fit", f"automatic fit failed its checks: {fit.message}", kind="check",
                       diagnostics={"n_elements": fit.n_elements, "rms_residual": fit.rms_residual})
    if "harmonic" in analyses or (needs_spectra and r.fields.get("spectra") is None):
        creep = r.fields.get("creep")
        fit = r.fields.get("fit")
        try:
            h = r.timed("harmonic", harmonic_analysis, model, steady, omega=case.numerics.omega_grid(),
                        creep=creep if creep is not None and creep.success else None,
                        fit=fit if fit is not None and fit.success else None)
        except ConvergenceError as exc:
            r.fail("harmonic", str(exc), diagnostics=exc.diagnostics)
            return
        except UserInputError as exc:
            if analyses == ("harmonic",):
                raise  # the harmonic analysis was all that was asked for: a usage error
            r.fail("harmonic", str(exc), kind="check")
            return
        r.fields["harmonic"] = h
        # where the direct impedance was computed it is the headline spectrum; the fitted
        # chain is reported beside it (spectra_fitted_vs_direct.csv, fit_error.csv)
        r.fields["spectra"] = h.direct.spectra()
        r.fields["spectra_route"] = ROUTE_DIRECT

