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
SPEC §6 (steady state), §7 (creep test), §8 (fits and spectra), §10; issue 12.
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
METHODS = {"creep": ("creep",), "harmonic": ("harmonic",), "both": ("creep", "harmonic")}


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
    analyses: str | Sequence[str] = ("creep",),
    progress: Callable[[float, float], None] | None = None,
    *,
    inputs: dict | None = None,
    model_options: dict | None = None,
) -> RunResult:
    """Run the analyses of one case: pure computation, no files written.

    Parameters
    ----------
    case : Case, or a case-file path, or a reference-case name ("rigid_porous_k1e-14")
    analyses : sequence of "creep", "harmonic", "load_curve", or a method name
        ("creep", "harmonic", "both")
    progress : callable, optional — ``progress(t, t_expected)`` after each creep step (s, s)
    inputs : dict, optional — how the case was given (case file, overrides as typed), kept
        verbatim in the result
    model_options : dict, optional — passed to the model's ``from_case`` (e.g. shared pad
        operators)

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
    SPEC §6–§8; module docstring.
    """
    case = _as_case(case)
    analyses = resolve_analyses(analyses)
    check_film_mesh(case)  # the one case check that needs a (film) solve: not run on reading a case
    r = _Run(case, analyses, inputs)
    try:
        _compute(r, case, analyses, progress, model_options or {})
    except KeyboardInterrupt:
        r.fail("interrupted", f"stopped by SIGINT or SIGTERM during the {r.current.replace('_', ' ')} step; "
               "what was computed before it is kept", kind="interrupted")
        raise RunInterrupted(r.result()) from None
    return r.result()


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
    needs_spectra = "creep" in analyses
    if needs_spectra:
        creep = r.timed("creep", model.creep, steady, progress, linear)
        r.fields["creep"] = creep
        fit = None
        if not creep.success:
            r.fail("creep", creep.message, diagnostics={
                "steps": creep.steps, "rejected_steps": creep.rejected_steps, "t_last_s": float(creep.t[-1])})
        else:
            r.fields["fit_one"] = r.timed("fit", fit_chain, creep.t, creep.C, 1)
            fit = r.timed("fit", fit_chain, creep.t, creep.C, "auto")
            r.fields["fit"] = fit
            if fit.success:
                r.fields["spectra"] = r.timed("spectra", tabulate, fit.chain)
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
            h = r.timed("harmonic", harmonic_analysis, model, steady, creep=creep if creep is not None
                        and creep.success else None, fit=fit if fit is not None and fit.success else None)
        except ConvergenceError as exc:
            r.fail("harmonic", str(exc), diagnostics=exc.diagnostics)
            return
        except UserInputError as exc:
            if analyses == ("harmonic",):
                raise  # the harmonic analysis was all that was asked for: a usage error
            r.fail("harmonic", str(exc), kind="check")
            return
        r.fields["harmonic"] = h
        if r.fields.get("spectra") is None:
            r.fields["spectra"] = h.direct.spectra()
            r.fields["spectra_route"] = ROUTE_DIRECT

