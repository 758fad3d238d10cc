"""The records of a material fit: one candidate's optimum, the fitted parameters, the result.

:class:`MaterialFit` is what :func:`porolube.rheology.material_fit.fit_material` returns;
``print(fit)`` shows its lmfit-style report, ``to_dict()`` its JSON record.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from porolube.errors import UserInputError
from porolube.rheology.candidates import Spec
from porolube.rheology.objectives import RELATIVE_RANGE
from porolube.rheology.observations import Observation
from porolube.rheology.outliers import Outlier
from porolube.rheology.parameters import correlation_lines

#: Relative residuals below this RMS are round-off (data written to 11 digits): the floor of S.
RMS_FLOOR = 1e-9


def finite(x) -> float | None:
    """``float(x)`` if finite, else None (JSON has no inf or NaN)."""
    return float(x) if x is not None and np.isfinite(x) else None


@dataclass(frozen=True, eq=False)
class Dataset:
    """One data set of a fit.

    Attributes
    ----------
    observation : Observation — what was measured and how a model predicts it
    weight : float — its weight w in the joint objective (> 0)
    label : str — a name for reports (the file)
    """

    observation: Observation
    weight: float = 1.0
    label: str = ""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.weight) and self.weight > 0):
            raise UserInputError(f"a data set's weight must be positive and finite, got {self.weight!r}")

    @property
    def factors(self) -> np.ndarray:
        """q of each fitted value: 1/|y| (relative) or 1/max |y| (scaled)."""
        y = self.observation.y[self.observation.fitted]
        if self.relative:
            return 1.0 / np.abs(y)
        return np.full(y.shape, 1.0 / float(np.max(np.abs(y))))

    @property
    def relative(self) -> bool:
        obs = self.observation
        y = obs.y[obs.fitted]
        return obs.kind != "history" and bool(np.all(y > 0) and np.min(y) >= RELATIVE_RANGE * np.max(y))


@dataclass(frozen=True)
class FitParameter:
    """One fitted parameter.

    Attributes
    ----------
    name : str; value : float (its unit); unit : str
    stderr : float or None — standard error (unit of value); None if held, at a bound, or not identifiable
    at_bound : str or None — ``"lower"`` or ``"upper"``
    vary : bool — False when held (``fix``)
    """

    name: str
    value: float
    unit: str
    stderr: float | None = None
    at_bound: str | None = None
    vary: bool = True

    def to_dict(self) -> dict:
        return {"name": self.name, "value": self.value, "unit": self.unit, "stderr": self.stderr,
                "at_bound": self.at_bound, "fixed": not self.vary}


@dataclass(frozen=True, eq=False)
class CandidateFit:
    """One searched candidate: its optimum and criteria."""

    spec: Spec
    x: np.ndarray  # full x (held values in place)
    varied: np.ndarray  # which x vary
    residual: np.ndarray
    jac: np.ndarray  # ∂r/∂x over the varied
    active: np.ndarray  # −1/0/1 per varied
    status: int
    nfev: int
    starts: int
    m: int
    rejected: str | None = None
    f_scale: float | None = None
    white: bool = False  # its residuals look like noise (porolube.rheology.selection.is_white)

    @property
    def k(self) -> int:
        return int(self.varied.sum())

    @property
    def rss(self) -> float:
        """Σ r², floored at m·RMS_FLOOR²: below that the residuals are the data's round-off, and
        criteria comparing two exact fits would compare their round-off."""
        return max(float(self.residual @ self.residual), self.m * RMS_FLOOR**2)

    @property
    def rms(self) -> float:
        return float(np.sqrt(self.rss / self.m))

    @property
    def bic(self) -> float:
        return self.m * math.log(self.rss / self.m) + self.k * math.log(self.m)

    @property
    def aic(self) -> float:
        return self.m * math.log(self.rss / self.m) + 2 * self.k

    def to_dict(self, chosen: bool) -> dict:
        return {"model": self.spec.name, "n_elements": self.spec.elements, "n_params": self.k, "rss": self.rss,
                "aic": self.aic, "bic": self.bic, "rms_residual": self.rms, "rejected": self.rejected,
                "chosen": chosen}


@dataclass(frozen=True, eq=False)
class MaterialFit:
    """The result of :func:`fit_material`; ``print(fit)`` shows its report.

    Attributes
    ----------
    success : bool; message : str
    spec : Spec — the model chosen; model : Network or Chain — the fitted record
    parameters : tuple of FitParameter
    correlation : ndarray; correlation_names : tuple of str — over the free parameters
    datasets : tuple of Dataset
    predictions : tuple of ndarray — the model's values per data set (every entry of y)
    rms_residual : float — √(Σr²/m) of the objective (relative to the data)
    relative_rms : tuple of float — per data set, √mean((model − data)/data)² over the
        values fitted (over max |data| where the objective is scaled)
    criteria : tuple of CandidateFit; selection : str
    loss : str; f_scale : float or None
    outliers : tuple of (data-set index, Outlier)
    nfev, starts : int; warnings : tuple of str
    """

    success: bool
    message: str
    spec: Spec
    model: object
    parameters: tuple[FitParameter, ...]
    correlation: np.ndarray
    correlation_names: tuple[str, ...]
    datasets: tuple[Dataset, ...]
    predictions: tuple[np.ndarray, ...]
    rms_residual: float
    relative_rms: tuple[float, ...]
    criteria: tuple[CandidateFit, ...]
    selection: str
    loss: str = "linear"
    f_scale: float | None = None
    outliers: tuple[tuple[int, Outlier], ...] = ()
    nfev: int = 0
    starts: int = 0
    warnings: tuple[str, ...] = field(default_factory=tuple)

    @property
    def values(self) -> dict[str, float]:
        return {p.name: p.value for p in self.parameters}

    def to_dict(self) -> dict:
        """A JSON-ready record (the model, parameters with units, criteria, checks)."""
        return {
            "success": bool(self.success), "message": self.message, "model": self.spec.name,
            "title": self.spec.title, "n_elements": self.spec.elements,
            "parameters": [p.to_dict() for p in self.parameters],
            "correlations": {"names": list(self.correlation_names),
                             "matrix": [[finite(v) for v in row] for row in np.asarray(self.correlation)]},
            "rms_residual": float(self.rms_residual),
            "relative_rms": [float(r) for r in self.relative_rms],
            "criteria": [c.to_dict(c.spec.label == self.spec.label) for c in self.criteria],
            "selection": self.selection, "loss": {"name": self.loss, "f_scale": finite(self.f_scale)},
            "outliers": [{"dataset": i, "x": o.x, "value": o.value, "expected": o.expected, "sigmas": finite(o.sigmas)}
                         for i, o in self.outliers],
            "nfev": int(self.nfev), "starts": int(self.starts), "warnings": list(self.warnings),
            "static_stiffness": finite(getattr(self.model, "static_stiffness", float("nan"))),
        }

    def report(self, stiffness: str = "Pa", min_correlation: float = 0.1) -> str:
        """An lmfit-style text report."""
        n_values = sum(d.observation.n for d in self.datasets)
        lines = [
            "[[Fit of a material model]]",
            f"    success          = {self.success}",
            f"    message          = {self.message}",
            f"    model            = {self.spec.label}: {self.spec.title}",
            f"    selection        = {self.selection}",
            "    data             = " + "; ".join(
                f"{d.label or 'data'} ({d.observation.kind}, {d.observation.n} values"
                f"{'' if d.weight == 1 else f', weight {d.weight:g}'})" for d in self.datasets),
            f"    values fitted    = {n_values}; function evals = {self.nfev} (starts = {self.starts})",
            f"    rms residual     = {self.rms_residual:.4g} ("
            + ("relative to the data" if all(d.relative for d in self.datasets) else
               "relative to each value, or to the largest |value| where values change sign (a history)")
            + "); per data set "
            + ", ".join(f"{100 * r:.3g} %" for r in self.relative_rms)
            + ("" if self.loss == "linear" else f"; robust loss {self.loss}, f_scale {self.f_scale:.3g}"),
        ]
        static = getattr(self.model, "static_stiffness", None)
        if static is not None:
            lines.append(f"    static stiffness = {static:.6g} {stiffness}" if static > 0 else
                         "    static stiffness = none (the model flows)")
        lines += ["[[Criteria]]", "    model                               k          rss          BIC  note"]
        for c in self.criteria:
            note = "chosen" if c.spec.label == self.spec.label else (c.rejected or "")
            lines.append(f"    {c.spec.label:<35s} {c.k:<2d} {c.rss:12.4e} {c.bic:12.2f}  {note}")
        lines.append("[[Variables]]")
        for p in self.parameters:
            head = f"    {p.name + ':':<10s} {p.value:14.6g} {p.unit:<12s}"
            if not p.vary:
                lines.append(f"{head} (fixed)")
            elif p.at_bound:
                lines.append(f"{head} at {p.at_bound} bound (held for the errors)")
            elif p.stderr is None:
                lines.append(f"{head} +/- (unavailable)")
            else:
                lines.append(f"{head} +/- {p.stderr:.3g} ({100 * p.stderr / abs(p.value):.3g} %)")
        lines.extend(correlation_lines(self.correlation_names, self.correlation, min_correlation))
        if self.outliers:
            lines.append("[[Outliers]] (isolated values far from what their neighbours give)")
            for i, o in self.outliers:
                x_name, x_unit = ("ω", "rad/s") if self.datasets[i].observation.kind == "oscillation" else ("t", "s")
                lines.append(f"    {self.datasets[i].label or 'data'}: {o.describe(x_name, x_unit, 'value')}")
        if self.warnings:
            lines.append("[[Warnings]]")
            lines.extend(f"    {w}" for w in self.warnings)
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.report()
