"""Numerical error estimates of a run's headline numbers (docs/trust.md, docs/theory.md "Error estimates").

Every run estimates the discretisation error of the numbers a user reads first, as a
relative error of each:

=========================================  =============================================
key (as in result.json)                    how
=========================================  =============================================
``steady.h_o_m``, ``steady.min_film_m``,   mesh: the same solve on the family's coarser
``steady.max_pressure_Pa``,                level (every cell twice as large),
``steady.friction_N_per_m``                F_s |Q − Q_c| / ((ρ − 1) |Q|), ρ = 4, F_s = 1.25
``linear.stiffness_N_per_m2``,             the same
``linear.damping_Ns_per_m2``
``creep.final_compliance_m2_per_N``        mesh as above, plus how far C(t_end) is from
                                           the settled value (h_o(W) − h_o(W+ΔW))/ΔW
``fit.elements[i].K_f_N_per_m2`` …         the creep curve's mesh and time-step errors
                                           propagated through the fit's linearisation
``harmonic.direct.storage_N_per_m2``,      mesh, per frequency (arrays over ω)
``harmonic.direct.loss_N_per_m2``
``spectra.storage_N_per_m2``,              the reported spectra: the direct ones' estimate,
``spectra.loss_N_per_m2``                  or the fitted chain's parameter errors plus its
                                           departure from the direct K*(ω) where computed
=========================================  =============================================

The time-step error of the creep test is the coarse level's creep at ten times the time
tolerance against the same at the tolerance, |C(10 tol) − C(tol)| / (R − 1) with R the
error ratio of that tolerance step (measured, :data:`TIME_ERROR_RATIO`).

ρ = 4 is the second-order convergence of the pad's Q2/Q1 elements and of the film's
finite volumes on the graded meshes; the geometric corner patch of a flexible pad keeps
the outlet-corner singularity from spoiling it.  docs/validation.md ("Error estimates:
effectivity") measures the estimates against converged values computed independently.

References
----------
P. J. Roache, "Perspective: a method for uniform reporting of grid refinement studies",
J. Fluids Eng. 116 (1994) 405–413 (the safety factor F_s); docs/theory.md, "Error
estimates"; docs/trust.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from porolube.analysis.estimate_parts import (
    ELEMENT_KEYS,
    chain_params,
    direct_mesh_parts,
    fit_parts,
    parameter_sensitivity,
    part_scale,
    reference_impedance,
    relative,
    sampled_impedance,
    spectra_parts,
    supported_band,
)
from porolube.errors import ConvergenceError, UserInputError

__all__ = ["AccuracyReport", "Companion", "level_case", "companion_run", "estimate", "headline_values",
           "REDUCTION", "SAFETY", "WARN_ABOVE", "STEADY_KEYS", "LINEAR_KEYS"]

#: Assumed ratio of a level's error to the next finer level's (second order, cells halved).
REDUCTION = 4.0
#: The companion level of the steady state, K, B, the settled compliance and K*(iω): cells √2 times
#: larger (closer to the asymptotic range on thin films than twice as large: docs/validation.md,
#: "Error estimates: effectivity").
STEADY_LEVEL = -0.5
#: The companion level of the creep curve (both time tolerances): cells twice as large.
CREEP_LEVEL = -1.0
#: Safety factor on the two-level estimate (Roache's F_s for an assumed order is 3; 1.25 is his
#: value when the order is confirmed, which docs/validation.md does across the design grid).
SAFETY = 1.25
#: A default run warns when an estimate of a headline number exceeds this.
WARN_ABOVE = 0.02
#: The time tolerance of the time-error companion, over the run's.
TIME_TOL_FACTOR = 10.0
#: Measured ratio of the creep's global error at TIME_TOL_FACTOR × tol to that at tol, per
#: integrator (docs/validation.md, "Error estimates: time steps").
TIME_ERROR_RATIO = {"rigid": 4.0, "flexible": 4.0}

STEADY_KEYS = ("h_o_m", "min_film_m", "max_pressure_Pa", "friction_N_per_m")
LINEAR_KEYS = ("stiffness_N_per_m2", "damping_Ns_per_m2")
_STEADY_ATTR = {"h_o_m": "h_o", "min_film_m": "min_film", "friction_N_per_m": "friction"}


# --------------------------------------------------------------------------- levels


def level_case(case, level: int):
    """``case`` on another level of its mesh family: every cell 2^−level times as large.

    Cell counts double per level; a wall cell, surface cell or corner cell the case sets is
    halved with them (unset ones follow the family's defaults, which scale the same way).

    Raises
    ------
    UserInputError — the level's case is outside the solvers' ranges (too coarse or too fine)
    """
    from porolube.io.case import apply_overrides

    if level == 0:
        return case
    import warnings

    from porolube.errors import InputWarning

    f = 2.0 ** level
    n = case.numerics
    sets = [f"numerics.nx={max(1, int(round(n.nx * f)))}"]
    if not (case.pad.kind == "rigid" and not case.pad.porous):
        sets.append(f"numerics.ny={max(1, int(round(n.ny * f)))}")
    for key in ("first_dx", "first_dy", "corner_cell"):
        value = getattr(n, key)
        if value is not None:
            sets.append(f"numerics.{key}={value / f!r}")
    sets.append(f"name={case.name}")
    with warnings.catch_warnings():  # the run's own case has warned already
        warnings.simplefilter("ignore", InputWarning)
        try:
            return apply_overrides(case, sets)
        except UserInputError as exc:
            # a wall cell the case sets may be too small for a coarser level's cell counts (its
            # cells would grow too fast): that level takes the family's own wall cells instead
            if level >= 0 or not any(f"numerics.{k}" in str(exc) for k in ("first_dx", "first_dy")):
                raise
            kept = [x for x in sets if not x.startswith(("numerics.first_dx=", "numerics.first_dy="))]
            return apply_overrides(_without(case, ("first_dx", "first_dy")), kept)


def _without(case, keys: tuple[str, ...]):
    """``case`` with the numerics ``keys`` unset (their defaults)."""
    from porolube.io.case import parse_case

    data = case.to_dict()
    for k in keys:
        data.get("numerics", {}).pop(k, None)
    return parse_case(data)


# --------------------------------------------------------------------------- the companion


@dataclass(frozen=True, eq=False)
class Companion:
    """What the estimates need from another level (or time tolerance) of the same case.

    Attributes
    ----------
    case : Case — the companion's case
    level : int — its level relative to the run (−1: cells twice as large)
    steady, linear : the steady state and K, B there (None if they failed)
    creep : CreepResult or None — at the run's ΔW
    creep_loose : CreepResult or None — at TIME_TOL_FACTOR × the time tolerance
    impedance : ndarray or None — K*(iω) at the run's ω (N/m²)
    secant : float or None — (h_o(W) − h_o(W + ΔW))/ΔW, the compliance a creep test settles to
        (m²/N), from one more steady solve
    seconds : float — wall-clock time spent on it
    message : str — what failed, "" when everything needed was computed
    """

    case: Any
    level: int
    steady: Any = None
    linear: Any = None
    creep: Any = None
    creep_loose: Any = None
    impedance: np.ndarray | None = None
    secant: float | None = None
    seconds: float = 0.0
    message: str = ""


def companion_run(case, level: float, *, creep: bool, omega: np.ndarray | None = None,
                  time_error: bool = False, secant: bool = False) -> Companion:
    """The steady state, K and B, the creep (and a loose-tolerance creep) and K*(iω) of
    ``case`` on ``level``, without fits: the estimates' companion.

    Raises nothing for a failed solve: the record's ``message`` says what is missing.
    """
    import time

    from porolube.coupled.models import model_for

    clock = time.perf_counter()
    try:
        c = level_case(case, level)
    except UserInputError as exc:
        return Companion(case=None, level=level, message=f"no level {level:+g} mesh for this case: {exc}")
    out: dict[str, Any] = {}
    message = ""
    try:
        model = model_for(c)
        out["steady"] = model.steady()
        out["linear"] = model.linear(out["steady"])
        if secant:
            out["secant"] = settled_compliance(model, out["steady"], c.load_step)
        if creep:
            out["creep"] = model.creep(out["steady"], None, out["linear"])
            if time_error:
                loose = _loosened(c)
                lmodel = model_for(loose) if loose is not c else model
                out["creep_loose"] = lmodel.creep(out["steady"], None, out["linear"])
        if omega is not None:
            from porolube.coupled.harmonic import harmonic_impedance

            system = model.linearise(out["steady"])
            out["impedance"] = harmonic_impedance(system, omega).impedance
    except (ConvergenceError, UserInputError) as exc:
        message = f"the level {level:+g} companion failed: {exc}"
    return Companion(case=c, level=level, seconds=time.perf_counter() - clock, message=message, **out)


def settled_compliance(model, steady, delta_W: float) -> float | None:
    """(h_o(W) − h_o(W + ΔW))/ΔW (m²/N): what a creep test settles to; None if W + ΔW has no
    steady state."""
    try:
        after = model.steady(steady.load + delta_W)
    except (ConvergenceError, UserInputError):
        return None
    return abs(after.h_o - steady.h_o) / delta_W


def companion_estimates(case, steady, impedance, omega) -> dict:
    """Quick estimates (the explorer's): h_o and the minimum film, and storage and loss over
    ``omega`` relative to |K*(ω)|, from the steady state and K*(ω) one level coarser; {} where
    that level cannot be solved.  No fits, no creep: the same rule as :func:`estimate`."""
    comp = companion_run(case, STEADY_LEVEL, creep=False, omega=np.asarray(omega))
    if comp.steady is None or comp.impedance is None:
        return {}
    f = _mesh_factor(comp.level)
    k, kc = np.asarray(impedance), np.asarray(comp.impedance)
    return {
        "steady.h_o_m": f * relative(steady.h_o, comp.steady.h_o),
        "steady.min_film_m": f * relative(steady.min_film, comp.steady.min_film),
        "storage": f * np.abs(k.real - kc.real) / np.abs(k),
        "loss": f * np.abs(k.imag - kc.imag) / np.abs(k),
    }


def _loosened(case):
    """``case`` with TIME_TOL_FACTOR × its time tolerance (capped at the allowed 0.1)."""
    tol = min(0.1, TIME_TOL_FACTOR * case.numerics.time_tolerance(case.pad.kind))
    return apply_settings(case, [f"numerics.time_tol={tol!r}"])


# --------------------------------------------------------------------------- headline values


def headline_values(steady=None, linear=None, creep=None) -> dict[str, float]:
    """The scalar headline numbers of a run, by their result.json keys."""
    out: dict[str, float] = {}
    if steady is not None:
        for key in STEADY_KEYS:
            out[f"steady.{key}"] = float(steady.P.max()) if key == "max_pressure_Pa" else float(
                getattr(steady, _STEADY_ATTR[key]))
    if linear is not None:
        out["linear.stiffness_N_per_m2"] = float(linear.stiffness)
        out["linear.damping_Ns_per_m2"] = float(linear.damping)
    if creep is not None and creep.C.size > 1:
        out["creep.final_compliance_m2_per_N"] = float(creep.C[-1])
    return out


def _mesh_factor(level: int) -> float:
    """Multiplier of |Q − Q_companion| that estimates the run's own error."""
    if level < 0:  # coarser companion: the run's error is |ΔQ| / (ρ − 1)
        rho = REDUCTION ** (-level)
        return SAFETY / (rho - 1.0)
    rho = REDUCTION**level  # finer companion: the run's error is |ΔQ| ρ/(ρ − 1)
    return SAFETY * rho / (rho - 1.0)


# --------------------------------------------------------------------------- the report


@dataclass(frozen=True)
class AccuracyReport:
    """Relative error estimates of a run's headline numbers (``result.json["accuracy"]``).

    Attributes
    ----------
    estimates : dict — key → relative estimate (float, or an array over ω for spectra); the
        keys are the dotted paths of the numbers in result.json and the CSVs
    components : dict — key → {"mesh": …, "time": …, "settle": …, "fit": …}: the parts added
    method : str — one line: how the estimates were made
    mesh : dict — the mesh the run used (kind, cells, vertices, film nodes, smallest cells)
    companion : dict — the companion's mesh and time, or why there is none
    target : float or None — the requested relative accuracy
    met : bool or None — every estimate at or below the target (None without a target)
    levels : tuple of dict — the meshes tried by a run refined to a target, coarsest first
    note : str — a limitation of these estimates ("" when there is none)
    to_impedance : dict — key → array over ω: |part| / |K*(ω)| (floored), which turns a storage or
        loss estimate (relative to the part) into the impedance's relative error, by which
        warnings and targets judge it
    secant : float or None — the run's own settled compliance (h_o(W) − h_o(W + ΔW))/ΔW (m²/N),
        the companion of the next level of a run refined to a target
    headline : tuple of str — the keys a warning and a target apply to: the steady state, K and
        B, the creep's final compliance, the run's fitted elements and the direct K*(ω) (and the
        reported spectra when they are the direct ones); the others (the one-element fit, a
        fitted chain's spectra) are reported only
    remedy : str — what the warning of an estimate above 2 % advises (``--accuracy``, or a finer
        mesh where the run cannot refine itself)
    """

    estimates: dict
    components: dict = field(default_factory=dict)
    method: str = ""
    mesh: dict = field(default_factory=dict)
    companion: dict = field(default_factory=dict)
    target: float | None = None
    met: bool | None = None
    levels: tuple = ()
    note: str = ""
    to_impedance: dict = field(default_factory=dict)
    headline: tuple = ()
    secant: float | None = None
    remedy: str = "run with --accuracy 1% (numerics.accuracy) to refine until they are met (docs/trust.md)"

    def is_headline(self, key: str) -> bool:
        return key in self.headline if self.headline else not key.startswith(("fitted.", "fit_one_element."))

    def held(self, key: str, value=None):
        """``key``'s estimate as warnings and targets judge it: a spectrum's part relative to |K*(ω)|,
        anything else as it is (``value``: one part of it instead of the whole estimate)."""
        value = self.estimates[key] if value is None else value
        factor = self.to_impedance.get(key)
        if factor is None or np.shape(factor) != np.shape(value):
            return value
        return np.asarray(value, dtype=float) * factor

    def worst(self) -> tuple[str | None, float]:
        """(key, estimate) of the largest estimate, scalars and arrays alike (None, 0 if none);
        NaN entries (a fitted spectrum outside the band its creep data support) are not counted."""
        best_key, best = None, 0.0
        for key, value in self.estimates.items():
            v = largest(value)
            if v > best or best_key is None:
                best_key, best = key, v
        return best_key, best

    def of(self, key: str) -> float | None:
        """The scalar estimate of ``key``, or None."""
        value = self.estimates.get(key)
        return None if value is None or np.ndim(value) else float(value)

    def plus_minus(self, key: str, value_text: str) -> str:
        """``"5.812 µm ± 0.4 %"``: the value as given with ``key``'s estimate, if it has one."""
        return plus_minus(value_text, self.of(key))

    def warnings(self, limit: float = WARN_ABOVE) -> tuple[str, ...]:
        """At most two lines: the headline numbers whose numerical error estimate exceeds ``limit``
        (arrays: their largest held entry), and the fitted spectra that depart from the bearing's
        own K*(ω) by more than ``limit``."""
        numerics, departs = [], []
        for key in self.estimates:
            if not self.is_headline(key):
                continue
            parts = self.components.get(key, {})
            fit = largest(parts.get("fit", 0.0))
            rest = [np.asarray(p, dtype=float) for n, p in parts.items() if n != "fit"]
            if rest:
                total = self.held(key, sum(rest))
                v = largest(total)
                if v > limit:
                    where = " (largest over ω, relative to |K*|)" if np.ndim(total) else ""
                    numerics.append(f"{key} {_percent(v)}{where}")
            if fit > limit:
                departs.append(f"{key} by up to {_percent(fit)}")
        out = []
        if numerics:
            out.append(f"numerical error estimates above {_percent(limit)}: {', '.join(numerics)}; {self.remedy}")
        if departs:
            out.append(f"the fitted chain departs from the bearing's own K*(ω) inside the band its creep record "
                       f"supports: {', '.join(departs)}; --method both reports the direct K*(ω) as the headline "
                       f"spectra (docs/trust.md)")
        return tuple(out)

    def with_target(self, target: float | None, levels: tuple = ()) -> "AccuracyReport":
        from dataclasses import replace

        met = None if target is None else bool(self.worst()[1] <= target)
        return replace(self, target=target, met=met, levels=levels or self.levels)

    def to_dict(self) -> dict:
        from porolube.analysis.results import json_ready

        return json_ready({
            "target": self.target,
            "met": self.met,
            "estimates": self.estimates,
            "components": self.components,
            "method": self.method,
            "mesh": self.mesh,
            "companion": self.companion,
            "levels": list(self.levels),
            "headline": list(self.headline),
            "note": self.note,
        })


def largest(value) -> float:
    """The largest finite-or-infinite entry of a scalar or array estimate, NaN ignored (0 if none)."""
    a = np.asarray(value, dtype=float).ravel()
    a = a[~np.isnan(a)]
    return float(a.max()) if a.size else 0.0


def _percent(v: float) -> str:
    if not np.isfinite(v):
        return "unbounded"
    return f"{100 * v:.2g} %" if v < 0.1 else f"{100 * v:.3g} %"


def plus_minus(value_text: str, estimate: float | None) -> str:
    """``"5.812 µm ± 0.4 %"`` (the value as given; nothing added without an estimate)."""
    if estimate is None:
        return value_text
    return f"{value_text} ± {_percent(estimate)}"


def mesh_record(model) -> dict:
    """The mesh a model's bearing uses, for ``accuracy.mesh``."""
    b = model.bearing
    n = model.case.numerics
    out: dict[str, Any] = {"film_nodes": int(b.grid.n_nodes), "nx": int(n.nx), "ny": int(n.ny)}
    pm = getattr(b, "pad_mesh", None) or getattr(getattr(b, "pad", None), "pad_mesh", None)
    if pm is not None:
        dx = np.diff(pm.x_nodes)
        out |= {"kind": "corner" if pm.patch is not None else "walls" if model.kind == "flexible" else "tensor",
                "vertices": int(pm.mesh.nvertices), "elements": int(pm.mesh.nelements),
                "smallest_film_cell_m": float(dx.min()), "largest_film_cell_m": float(dx.max())}
        if pm.patch is not None:
            p = pm.patch
            out["corner_patch"] = {"size_m": p.size, "cells": p.cells, "ring_ratio": p.ring_ratio, "rings": p.rings,
                                   "core_m": p.core}
    else:
        dx = np.diff(b.grid.x)
        out |= {"kind": "film only", "vertices": 0, "smallest_film_cell_m": float(dx.min()),
                "largest_film_cell_m": float(dx.max())}
    return out


# --------------------------------------------------------------------------- estimating


def estimate(result, companion: Companion, creep_companion: Companion | None = None) -> AccuracyReport:
    """Error estimates of ``result`` (a RunResult) from ``companion`` (module docstring).

    Parameters
    ----------
    result : porolube.analysis.results.RunResult — the run, with its model
    companion : Companion — another level of the same case: its steady state, K, B, settled
        compliance and K*(iω) give those quantities' mesh parts
    creep_companion : Companion, optional — a level with the creep test at the run's tolerance
        and at TIME_TOL_FACTOR times it, for the creep curve's errors (default ``companion``)

    Returns
    -------
    AccuracyReport — without a target
    """
    parts: dict[str, dict] = {}
    ours = headline_values(result.steady, result.linear, result.creep)
    secant = _settle_part(result, parts)
    # the mesh part of each steady-type number: the larger of its two-level estimates against every
    # level given (the coarser one alone can sit on a plateau of a pre-asymptotic mesh, the nearer
    # one on another: docs/validation.md, "Error estimates: effectivity")
    levels = [companion]
    if creep_companion is not None and creep_companion is not companion and creep_companion.steady is not None:
        levels.append(creep_companion)
    mesh: dict[str, Any] = {}
    direct = None
    for comp in levels:
        f = _mesh_factor(comp.level)
        theirs = headline_values(comp.steady, comp.linear, comp.creep)
        here = {key: f * relative(value, theirs[key]) for key, value in ours.items() if key in theirs}
        if "steady.max_pressure_Pa" in here and comp.steady is not None:
            # the two levels' pressure curves' peaks, not their nodal maxima (which also move
            # with where the nodes fall); the run's own nodal sampling is a part of its own below
            here["steady.max_pressure_Pa"] = f * relative(peak(result.steady.x, result.steady.P),
                                                          peak(comp.steady.x, comp.steady.P))
        if secant is not None and comp.secant is not None and "creep.final_compliance_m2_per_N" in ours:
            # the settled compliance of both levels: a creep's last sample adds its own time error
            here["creep.final_compliance_m2_per_N"] = f * relative(secant, comp.secant)
        for key, value in here.items():
            mesh[key] = value if key not in mesh else np.maximum(mesh[key], value)
        d = direct_mesh_parts(result, comp.impedance, f)
        if d is not None:
            direct = d if direct is None else {k: np.maximum(direct[k], d[k]) for k in d}
    for key, value in mesh.items():
        parts.setdefault(key, {})["mesh"] = float(value) if np.ndim(value) == 0 else value
    if "steady.max_pressure_Pa" in parts and result.steady is not None:
        nodal = float(result.steady.P.max())
        parts["steady.max_pressure_Pa"]["sampling"] = relative(peak(result.steady.x, result.steady.P), nodal,
                                                               scale=nodal)
    cc = companion if creep_companion is None else creep_companion
    dC_mesh, dC_time = _creep_errors(result, cc, _mesh_factor(cc.level))
    for route in ("fit", "fit_one_element"):
        fit = result.fit if route == "fit" else result.fit_one
        if fit is not None and result.creep is not None and dC_mesh is not None:
            for key, value in fit_parts(fit, result.creep, dC_mesh, dC_time, route).items():
                parts[key] = value
    spectra_parts(result, direct, parts, dC_mesh, dC_time)
    est = _totals(parts)
    to_impedance = _to_impedance(result, est)
    model = result.model
    mesh = mesh_record(model) if model is not None else {}
    comp: dict[str, Any] = {"level": companion.level, "seconds": companion.seconds}
    if companion.case is not None:
        comp |= {"nx": companion.case.numerics.nx, "ny": companion.case.numerics.ny}
    if companion.message:
        comp["message"] = companion.message
    note = ""
    if companion.message:
        note = f"some estimates are missing: {companion.message}"
    rho = REDUCTION ** abs(companion.level)
    method = (f"two-level: the same solves on the mesh family's {'coarser' if companion.level < 0 else 'finer'} "
              f"level (cells {2 ** abs(companion.level):.3g} x {'larger' if companion.level < 0 else 'smaller'}), "
              f"{SAFETY:g} |Q - Q_c| / (rho - 1) with rho = {rho:.3g} (second order); the creep curve's: "
              f"level {cc.level:+g}; creep time steps: the same at "
              f"{TIME_TOL_FACTOR:g} x the time tolerance; fitted parameters: the creep's errors through the "
              f"fit's linearisation")
    if creep_companion is not None and creep_companion is not companion:
        comp["coarse_level"] = creep_companion.level
        comp["coarse_seconds"] = creep_companion.seconds
        if creep_companion.message:
            note = (note + "; " if note else "some estimates are missing: ") + creep_companion.message
    return AccuracyReport(estimates=est, components=parts, method=method, mesh=mesh, companion=comp, note=note,
                          to_impedance=to_impedance, headline=_headline_keys(result, est), secant=secant)


def _headline_keys(result, est: dict) -> tuple[str, ...]:
    """The keys warnings and targets apply to (:attr:`AccuracyReport.headline`)."""
    from porolube.analysis.results import ROUTE_DIRECT

    out = []
    for key in est:
        if key.startswith(("steady.", "linear.", "creep.", "fit.elements", "harmonic.direct.")):
            out.append(key)
        elif key.startswith("spectra.") and result.spectra_route == ROUTE_DIRECT:
            out.append(key)
    return tuple(out)


def _to_impedance(result, est: dict) -> dict:
    """Per spectrum key, |part| / |K*(ω)| (floored): see :attr:`AccuracyReport.to_impedance`."""
    sources = {}
    if result.harmonic is not None:
        sources["harmonic.direct"] = np.asarray(result.harmonic.direct.impedance)
        if result.fit is not None and result.fit.success:
            sources["fitted"] = np.asarray(result.fit.chain.impedance(result.harmonic.direct.omega))
    if result.spectra is not None:
        sources["spectra"] = np.asarray(result.spectra.storage) + 1j * np.asarray(result.spectra.loss)
    out = {}
    for prefix, k in sources.items():
        for part, values in (("storage", k.real), ("loss", k.imag)):
            key = f"{prefix}.{part}_N_per_m2"
            if key in est and np.size(est[key]) == k.size:
                out[key] = part_scale(values, k) / np.abs(k)
    return out


def peak(x: np.ndarray, P: np.ndarray) -> float:
    """The largest value of the curve through nodal values P at nodes x: the vertex of the
    parabola through the largest nodal value and its neighbours (the nodal maximum at an end)."""
    i = int(np.argmax(P))
    if i == 0 or i == P.size - 1:
        return float(P[i])
    xs, ps = x[i - 1:i + 2] - x[i], P[i - 1:i + 2]
    a, b, c = np.polyfit(xs, ps, 2)
    if a >= 0:
        return float(P[i])
    return float(max(P[i], c - b * b / (4.0 * a)))


def _settle_part(result, parts: dict) -> float | None:
    """How far the creep's last compliance is from the settled one, (h_o(W) − h_o(W + ΔW))/ΔW,
    which it returns (m²/N; None without a creep test).  One more steady solve on the run's own
    mesh (its operators cached)."""
    creep, model, steady = result.creep, result.model, result.steady
    if creep is None or model is None or steady is None or creep.C.size < 2:
        return None
    settled = settled_compliance(model, steady, creep.delta_W)
    if settled is None:
        return None
    parts.setdefault("creep.final_compliance_m2_per_N", {})["settle"] = relative(settled, float(creep.C[-1]),
                                                                                  scale=settled)
    return settled


def _on_log_time(t_src: np.ndarray, C_src: np.ndarray, t: np.ndarray) -> np.ndarray:
    """C_src(t) interpolated linearly in ln t (0 before the first positive time)."""
    keep = t_src > 0
    ts, cs = np.log(t_src[keep]), C_src[keep]
    out = np.interp(np.log(np.maximum(t, 1e-300)), ts, cs, left=np.nan, right=cs[-1])
    early = np.isnan(out)
    if np.any(early):  # before the companion's first sample: C grows from 0 like a power of t
        out[early] = cs[0] * (t[early] / np.exp(ts[0]))
    return out


def _creep_errors(result, companion: Companion, factor: float):
    """Signed estimates of the run's creep-curve errors at its own times: (mesh, time) (m²/N)."""
    creep = result.creep
    if creep is None or companion.creep is None:
        return None, None
    t = creep.t
    late = t > 0
    dC_mesh = np.zeros_like(creep.C)
    dC_mesh[late] = factor * (creep.C[late] - _on_log_time(companion.creep.t, companion.creep.C, t[late]))
    dC_time = None
    if companion.creep_loose is not None:
        ratio = TIME_ERROR_RATIO[result.case.pad.kind]
        dC_time = np.zeros_like(creep.C)
        loose = _on_log_time(companion.creep_loose.t, companion.creep_loose.C, t[late])
        tight = _on_log_time(companion.creep.t, companion.creep.C, t[late])
        dC_time[late] = (loose - tight) / (ratio - 1.0)
    return dC_mesh, dC_time


def describe_level(case) -> str:
    n = case.numerics
    return f"{n.nx} x {n.ny}"


def vertices_of(case) -> int:
    """Vertices of a case's pad mesh, without building it (0 for a rigid nonporous pad)."""
    n = case.numerics
    if case.pad.kind == "rigid" and not case.pad.porous:
        return 0
    if case.pad.kind == "flexible" and n.mesh == "corner":
        from porolube.pad.corner_mesh import corner_spec, corner_vertices

        return corner_vertices(corner_spec(case.geometry.length, case.geometry.pad_height, n.nx, n.ny,
                                           wall_cell=n.first_dx, corner_cell=n.corner_cell))
    return (n.nx + 1) * (n.ny + 1)


# --------------------------------------------------------------------------- refinement helpers


def apply_settings(case, settings: list[str]):
    """``case`` with ``--set`` style settings, keeping its name."""
    import warnings

    from porolube.errors import InputWarning
    from porolube.io.case import apply_overrides

    with warnings.catch_warnings():  # the run's own case has warned already
        warnings.simplefilter("ignore", InputWarning)
        return apply_overrides(case, [*settings, f"name={case.name}"])


def _totals(parts: dict) -> dict:
    """Each key's estimate: the sum of its parts (bounds of errors of different origins)."""
    out = {}
    for key, p in parts.items():
        total = sum(np.asarray(v, dtype=float) for v in p.values())
        out[key] = float(total) if np.ndim(total) == 0 else total
    return out


def carry_time(new: AccuracyReport, old: AccuracyReport) -> AccuracyReport:
    """``new`` with the time-step parts of ``old`` where ``new`` has none (the time error hardly
    depends on the mesh, so a run refined to a target measures it once per tolerance)."""
    from dataclasses import replace

    parts = {k: dict(v) for k, v in new.components.items()}
    for key, p in old.components.items():
        if "time" in p and key in parts and "time" not in parts[key]:
            t = p["time"]
            if np.shape(t) == np.shape(next(iter(parts[key].values()))):
                parts[key]["time"] = t
    return replace(new, components=parts, estimates=_totals(parts))
