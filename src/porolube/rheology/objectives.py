"""Fit objectives: what a residual is measured against (docs/theory.md, "Objectives").

Every objective is a weighted least-squares misfit Σ_i r_i², r_i = q_i (C_model(t_i) − C_i),
over the samples with t_i > 0; they differ in the factors q_i:

=============  ===============================  ==========================================
name           q_i                              use
=============  ===============================  ==========================================
``scaled``     √w_i / max C                     the original objective: every decade of
                                                time counts equally (log-time weights w_i),
                                                errors relative to one scale
``relative``   1 / C_i                          (model − data)/data ≈ ln(model/data), a log
                                                misfit: every sample counts once, and every
                                                magnitude of C alike
``sigma``      1 / σ_i                          per-point standard deviations given with the
                                                data (a CSV column)
=============  ===============================  ==========================================

The default (:func:`choose_objective`) is ``sigma`` when σ is given, else
``relative`` when every sample has C > 0, else ``scaled``; the reason is
recorded with the fit.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from porolube.errors import UserInputError
from porolube.rheology.sampling import log_time_weights

#: The relative objective weighs a sample by 1/C: samples below this fraction of max C would
#: swamp the rest (and 1/C can overflow), so they rule it out.
RELATIVE_RANGE = 1e-12

OBJECTIVES = {
    "scaled": "residual relative to max C, log-time weights",
    "relative": "relative residual (model - data)/data, a log misfit, every sample alike",
    "sigma": "residual over the per-point standard deviation sigma",
}


@dataclass(frozen=True)
class Objective:
    """The objective a fit used, and why.

    Attributes
    ----------
    name : str — a key of :data:`OBJECTIVES`
    reason : str — "given", or why the default chose it
    """

    name: str
    reason: str = "given"

    @property
    def description(self) -> str:
        return OBJECTIVES[self.name]

    def to_dict(self) -> dict:
        return {"name": self.name, "description": self.description, "reason": self.reason}


def choose_objective(name: str | None, C: np.ndarray, sigma: np.ndarray | None) -> Objective:
    """Resolve ``name`` (None: the default) against the data it will be used on.

    Parameters
    ----------
    name : str or None — ``"scaled"``, ``"relative"``, ``"sigma"`` or None
    C : ndarray — compliance of the samples fitted (t > 0) (m/N)
    sigma : ndarray or None — their standard deviations (m/N)

    Raises
    ------
    UserInputError — an unknown name, ``relative`` with C ≤ 0 somewhere, ``sigma`` without σ
    """
    if name is None:
        if sigma is not None:
            return Objective("sigma", "default: per-point sigma given")
        if np.all(C > 0) and np.min(C) >= RELATIVE_RANGE * np.max(C):
            return Objective("relative", "default: every sample has C > 0")
        if np.all(C > 0):
            return Objective("scaled", f"default: samples more than {1 / RELATIVE_RANGE:.0e} below max C rule out "
                                       "the relative objective")
        bad = int(np.count_nonzero(C <= 0))
        return Objective("scaled", f"default: {bad} sample(s) with C <= 0 rule out the relative objective")
    if name not in OBJECTIVES:
        raise UserInputError(f"objective must be one of {', '.join(OBJECTIVES)}, got {name!r}")
    if name == "relative" and not np.all(C > 0):
        bad = int(np.count_nonzero(C <= 0))
        raise UserInputError(f"objective 'relative' needs C > 0 at every sample; {bad} sample(s) have C <= 0 "
                             f"(use 'scaled')")
    if name == "relative" and np.min(C) < RELATIVE_RANGE * np.max(C):
        raise UserInputError(f"objective 'relative' needs every C within a factor {1 / RELATIVE_RANGE:.0e} of max C "
                             f"(the smallest is {np.min(C):.3g}, max {np.max(C):.3g}; use 'scaled')")
    if name == "sigma" and sigma is None:
        raise UserInputError("objective 'sigma' needs per-point sigma (a sigma column)")
    return Objective(name)


def residual_factors(objective: Objective, t: np.ndarray, C: np.ndarray, sigma: np.ndarray | None) -> np.ndarray:
    """The factors q_i of r_i = q_i (model − C_i) for samples at ``t`` > 0 (s).

    Returns
    -------
    ndarray — q_i (1/(m/N)), shaped like ``t``.
    """
    if objective.name == "sigma":
        return 1.0 / np.asarray(sigma, dtype=float)
    if objective.name == "relative":
        return 1.0 / C
    return np.sqrt(log_time_weights(t)) / float(np.max(C))
