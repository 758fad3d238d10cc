"""Runs refined until every headline number's error estimate meets a requested accuracy.

    result = porolube.run(case, accuracy=0.01)        # or `porolube run CASE --accuracy 1%`

The run starts on the case's own mesh and time tolerance, with the estimates of
:mod:`porolube.analysis.accuracy` (its companion one level coarser).  While the largest
estimate is above the target it refines what that estimate is made of: the mesh (every
cell divided by √2, so each level has about twice the vertices) when the mesh part
dominates, the creep's time tolerance (÷ 10) when the time-step part does.  Each new level
takes the previous one as its companion, so no solve is wasted.  It stops when the target
is met, or when the next level would pass the solvers' limits (:data:`MAX_VERTICES`, the
creep's modal basis :data:`MAX_CREEP_VERTICES`, :data:`MAX_LEVELS`): the result then
carries a failed check (exit status 1) naming the worst quantity and its estimate, with
everything computed kept.

References
----------
docs/trust.md; docs/theory.md, "Error estimates".
"""
from __future__ import annotations

from dataclasses import replace

from porolube.analysis import accuracy as acc
from porolube.analysis.results import RunResult, StepFailure
from porolube.errors import UserInputError

__all__ = ["run_to_accuracy", "MAX_VERTICES", "MAX_CREEP_VERTICES", "MAX_LEVELS", "STEP"]

#: One refinement step, as a level (cells divided by 2^STEP = √2).
STEP = 0.5
#: Most pad mesh vertices a refined flexible steady state, K, B and K*(ω) may use.
MAX_VERTICES = 40_000
#: Most pad mesh vertices of a flexible creep test (its modal basis is dense).
MAX_CREEP_VERTICES = 8_000
#: Most refinements of one run (mesh and time tolerance together).
MAX_LEVELS = 8
#: Refinements in a row that may leave the largest estimate above 0.9 of the previous one.
MAX_STALLED = 2
#: Tightest time tolerance a refinement may ask for.
MIN_TIME_TOL = 1e-7


def _companion_of(previous: RunResult, level: float, loose=None) -> acc.Companion:
    """A finished run as the companion of the next one (``level`` relative to it)."""
    h = previous.harmonic
    return acc.Companion(case=previous.case, level=level, steady=previous.steady, linear=previous.linear,
                         creep=previous.creep, creep_loose=loose,
                         impedance=None if h is None else h.direct.impedance)


def _level_record(result: RunResult, report) -> dict:
    key, value = _targeted(report) if report is not None else (None, None)
    n = result.case.numerics
    return {"nx": n.nx, "ny": n.ny, "time_tol": n.time_tolerance(result.case.pad.kind),
            "vertices": acc.vertices_of(result.case), "worst": key, "worst_estimate": value,
            "seconds": result.timings.total}


def _dominant(report, key: str) -> str:
    """The part ("mesh", "time", "settle", "fit") that makes up most of ``key``'s estimate."""
    parts = report.components.get(key, {})
    if not parts:
        return "mesh"
    return max(parts, key=lambda k: acc.largest(parts[k]))


def _targeted(report) -> tuple[str | None, float]:
    """The worst estimate among those the target applies to: not the fitted chain's spectra when
    the direct ones are the headline (the chain's departure is a modelling limit, not numerics)."""
    best_key, best = None, -1.0
    for key in report.estimates:
        if not report.is_headline(key):
            continue
        v = acc.largest(report.held(key))
        if v > best:
            best_key, best = key, v
    return best_key, max(best, 0.0)


def run_to_accuracy(case, analyses, target: float, run_once, *, progress=None, inputs=None,
                    model_options=None) -> RunResult:
    """Refine ``case`` until every headline estimate is at most ``target`` (module docstring).

    Parameters
    ----------
    case, analyses : as :func:`porolube.run`
    target : float — the relative accuracy (0.01 = 1 %)
    run_once : callable — ``porolube.analysis.run.run_once``: one level's run and estimates

    Returns
    -------
    RunResult — the finest level's result, its ``accuracy`` with the target, whether it was met
    and every level tried; a target not met is a failed check ("accuracy")
    """
    current = case
    level = 0.0  # of the mesh, relative to ``case``: cells divided by 2^level
    stalled = 0
    result = run_once(current, analyses, progress, inputs=inputs, model_options=model_options)
    report = result.accuracy
    levels = [_level_record(result, report)]
    why = ""
    while report is not None:
        key, worst = _targeted(report)
        if key is None or worst <= target or result.steady is None:
            break
        if len(levels) > MAX_LEVELS:
            why = f"{MAX_LEVELS} refinements made"
            break
        part = _dominant(report, key)
        n = current.numerics
        if part == "time":
            tol = n.time_tolerance(current.pad.kind) / 10.0
            if tol < MIN_TIME_TOL:
                why = f"the time tolerance would fall below {MIN_TIME_TOL:g}"
                break
            try:
                nxt = acc.apply_settings(current, [f"numerics.time_tol={tol!r}"])
            except UserInputError as exc:
                why = str(exc)
                break
            # a fresh coarse companion at the new tolerance measures both parts again
            new = run_once(nxt, analyses, progress, inputs=inputs)
        elif part == "fit":
            why = f"{key} is limited by how well the fitted chain represents the response, not by the numerics"
            break
        elif part == "settle":
            why = (f"{key} is limited by how far the creep test has settled; a later numerics.t_end lets it "
                   f"settle further")
            break
        else:
            try:
                # every level from the case itself, so that √2 steps do not compound their rounding
                nxt = acc.level_case(case, level + STEP)
                if current.numerics.time_tol is not None:  # a tolerance tightened earlier stays
                    nxt = acc.apply_settings(nxt, [f"numerics.time_tol={n.time_tolerance(case.pad.kind)!r}"])
            except UserInputError as exc:
                why = f"the next mesh is outside the solvers' ranges ({exc})"
                break
            vertices = acc.vertices_of(nxt)
            creep_limited = result.creep is not None and current.pad.kind == "flexible"
            limit = MAX_CREEP_VERTICES if creep_limited else MAX_VERTICES
            if vertices > limit:
                what = ("a flexible creep test (its modal basis is dense; --method harmonic refines further)"
                        if creep_limited else "this machine's memory and time budget")
                why = f"the next mesh would have {vertices} vertices, more than the {limit} of {what}"
                break
            new = run_once(nxt, analyses, progress, inputs=inputs, companion=_companion_of(result, -STEP))
            level += STEP
            if new.accuracy is not None and report is not None:
                new = replace(new, accuracy=acc.carry_time(new.accuracy, report))
        new_report = new.accuracy
        if new_report is None:
            result, report, current = new, None, nxt
            break
        levels.append(_level_record(new, new_report))
        stalled = 0 if _targeted(new_report)[1] < 0.9 * worst else stalled + 1
        result, report, current = new, new_report, nxt
        if stalled >= MAX_STALLED and _targeted(report)[1] > target:
            why = f"{MAX_STALLED} refinements of the {part} in a row did not lower the largest estimate ({key})"
            break
    if report is None:
        return result
    final = report.with_target(target, tuple(levels))
    key, worst = _targeted(final)
    met = worst <= target
    final = replace(final, met=met)
    result = replace(result, accuracy=final, inputs={**result.inputs, "accuracy_target": target})
    if not met:
        message = (f"accuracy {acc._percent(target)} not reached: {key} is estimated at {acc._percent(worst)} "
                   f"on the finest mesh tried ({levels[-1]['nx']} x {levels[-1]['ny']}, "
                   f"{levels[-1]['vertices']} vertices){'; ' + why if why else ''}")
        result = replace(result, failures=result.failures + (StepFailure("accuracy", message, "check", {
            "worst": key, "worst_estimate": worst, "target": target, "levels": levels}),))
    return result
