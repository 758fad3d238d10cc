"""Least-squares fits of creep models to a sampled creep compliance (docs/theory.md, "Fractional Kelvin–Voigt models").

A model is a chain of N fractional Kelvin–Voigt elements, optionally with a
spring (instantaneous compliance C₀) and a dashpot (flow t/η) in series:

    C(t) = C₀ + Σ_n (1/K_n) [1 − E_αn(−(t/ν_n)^αn)] + t/η.

:func:`fit_model` fits K_n (N/m), ν_n (s), α_n, C₀ (m/N) and η (N·s/m):
bounded parameters, any of them fixable (lmfit-style :class:`Parameter`
records); a global search seeded from the model-free retardation spectrum; a
choice of objective (:mod:`porolube.rheology.objectives`); with ``model="auto"``
and ``elements="auto"`` the model chosen by BIC over N = 1…4 and the four forms
(:mod:`porolube.rheology.selection`).  :func:`fit_chain` is the chain-only fit
the bearing runs use (objective ``scaled``).  Stiffness units follow the data
(N/m for m/N; the docstrings say N/m).  docs/theory.md ("Fitting") states the
objective, weighting, search, selection rule and standard errors.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Callable, Mapping

import numpy as np
from numpy.typing import ArrayLike

from porolube.errors import UserInputError
from porolube.rheology.fit_units import UNKNOWN_UNITS, COMPLIANCE_UNITS, FitUnits, fit_units  # noqa: F401
from porolube.rheology.mittag_leffler import creep_shape
from porolube.rheology.models import Chain
from porolube.rheology.monotone import Monotonicity, monotonicity
from porolube.rheology.objectives import Objective, choose_objective, residual_factors
from porolube.rheology.outliers import find_outliers
from porolube.rheology.parameters import Parameter, Parameters, chain_params, correlation_lines, model_params  # noqa: F401
from porolube.rheology.problem import FORM_NAMES, FORMS, Form
from porolube.rheology.sampling import log_time_weights, thin  # noqa: F401 (log_time_weights: public here too)
from porolube.rheology.search import build_problem, distinct, search, spectrum_seeds, spectrum_starts, split_seed  # noqa: F401
from porolube.rheology.selection import Candidate, choose, is_white, run_candidates
from porolube.rheology.spectrum import retardation_spectrum

#: Largest N tried by ``elements="auto"``.
MAX_ELEMENTS = 4
#: The objective of :func:`fit_chain` (a bearing run's fits) unless told otherwise, and why.
BEARING_OBJECTIVE = "scaled"
BEARING_OBJECTIVE_REASON = (
    "fit_chain's default, the bearing runs' objective: a simulated creep curve has no measurement noise to "
    "weigh and its fits are pinned to this one; fit_model and porolube fit default to relative over every model "
    "form and may choose another model (porolube fit creep.csv --objective scaled --model chain repeats this fit)")
#: A model with more parameters must lower BIC by more than this to be chosen (parsimony rule).
DELTA_BIC = 10.0
#: A fit whose RMS residual (the objective's unit) exceeds this, whose residuals are not
#: white, and which is more than ``MODEL_FREE_FACTOR`` times worse than the model-free
#: spectrum (the best any sum of creep lines does), does not represent the data.
RMS_TOLERANCE = 0.02
MODEL_FREE_FACTOR = 1.5
#: A fit whose RMS residual exceeds this (relative to the data: the relative or scaled
#: objective's RMS; for ``sigma``, the unweighted relative RMS) never represents the data,
#: whatever its residuals look like: noise of that size is not a curve to fit.
RMS_LIMIT = 0.10
#: The magnitudes fitted (the same limits as the CSV readers, porolube.io.creep_csv): the
#: largest |C| within ``VALUE_RANGE`` of its unit, positive times within ``TIME_RANGE`` s
#: spanning at most ``MAX_TIME_DECADES``.
VALUE_RANGE = (1e-60, 1e60)
TIME_RANGE = (1e-60, 1e60)
MAX_TIME_DECADES = 40.0
#: Robust losses, as SciPy's ``least_squares`` names them: ρ(z) of z = (r/f)², and the weight
#: ρ′(z) iteratively reweighted least squares gives each residual.
LOSSES = {
    "linear": lambda z: np.ones_like(z),
    "soft_l1": lambda z: 1.0 / np.sqrt(1.0 + z),
    "huber": lambda z: np.where(z <= 1.0, 1.0, 1.0 / np.sqrt(np.maximum(z, 1.0))),
    "cauchy": lambda z: 1.0 / (1.0 + z),
    "arctan": lambda z: 1.0 / (1.0 + z * z),
}
#: Reweighting rounds of a robust fit (it stops earlier once no weight moves by 1e-3).
ROBUST_ROUNDS = 4
#: Longer curves are searched on this many log-time cells; criteria and the final
#: polish use every sample, up to ``MAX_FIT_SAMPLES`` (then that many cells).
MAX_SEARCH_SAMPLES = 300
MAX_FIT_SAMPLES = 5000
#: The model names ``fit_model`` takes.
MODELS = ("auto",) + FORM_NAMES

ProgressCallback = Callable[[int, int, str], None]


def element_shape(t: np.ndarray, nu: float, alpha: float) -> np.ndarray:
    """Shape G = K·C_n = 1 − E_α(−(t/ν)^α) of one element (-); ``t``, ``nu`` in s."""
    return creep_shape(np.asarray(t, dtype=float) / nu, alpha)[0]


def element_shape_derivatives(t: np.ndarray, nu: float, alpha: float, G: np.ndarray | None = None,
                              **_) -> tuple[np.ndarray, np.ndarray]:
    """∂G/∂ln ν = −x E_{α,α}(−x) (x = (t/ν)^α, exact) and ∂G/∂α of one element's shape.

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models"; :func:`porolube.rheology.mittag_leffler.creep_shape`.
    """
    _, dlny, dalpha = creep_shape(np.asarray(t, dtype=float) / nu, alpha, derivatives=True, G=G)
    return -dlny, dalpha


# --------------------------------------------------------------------------- records
def _finite(x) -> float | None:
    return float(x) if x is not None and np.isfinite(x) else None


@dataclass(frozen=True)
class Criterion:
    """Information criteria of one candidate model on all m samples.

    Attributes
    ----------
    form : str — ``chain``, ``chain+spring``, ``chain+dashpot`` or ``chain+spring+dashpot``
    n_elements : int
    n_params : int — varied parameters k
    rss : float — Σ r_i² of the objective's residuals (-)
    aic, aicc, bic : float — m ln(rss/m) + 2k;  AIC + 2k(k+1)/(m−k−1);  m ln(rss/m) + k ln m
    rms_residual : float — √(rss/m), the objective's unit (-)
    chain : Chain — the candidate's model, elements sorted by ν
    rejected : str or None — why this candidate is never chosen
    nfev : int — residual evaluations spent on it
    notes : tuple of str — elements outside the data and what they stand for
    """

    form: str
    n_elements: int
    n_params: int
    rss: float
    aic: float
    aicc: float
    bic: float
    rms_residual: float
    chain: Chain
    rejected: str | None
    nfev: int
    notes: tuple[str, ...] = ()

    @staticmethod
    def of(c: Candidate) -> "Criterion":
        return Criterion(c.form.name, c.n, c.k, c.rss, c.aic, c.aicc, c.bic, c.rms, c.chain, c.rejected,
                         c.local.nfev, c.notes)

    def to_dict(self) -> dict:
        keys = ("rss", "aic", "aicc", "bic", "rms_residual")
        return {"form": self.form, "n_elements": self.n_elements, "n_params": self.n_params,
                **{k: _finite(getattr(self, k)) for k in keys}, "rejected": self.rejected, "notes": list(self.notes)}




def _frozen(values) -> np.ndarray:
    arr = np.array(values, dtype=float, copy=True)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class ModelFit:
    """The result of :func:`fit_model` / :func:`fit_chain`; ``print(fit)`` shows its report.

    Attributes
    ----------
    success : bool — converged, represents the data, and the data are monotone
    message : str — one line saying so, or why not
    chain : Chain — the fitted model (elements sorted by ν, C₀, η)
    form : str — the model's form
    params : Parameters — fitted values, bounds, ``vary``, ``stderr``, ``at_bound``
    correlation : ndarray — correlation matrix (-) of the free parameters, in the
        order of ``correlation_names``
    correlation_names : tuple of str
    time_s, compliance : ndarray — the data (s, m/N)
    residual_factors : ndarray — q_i of r_i = q_i (model − C_i); 0 at t = 0
    residuals : ndarray — C − C_model at the samples (m/N)
    rms_residual : float — √(Σ r_i²/m), the objective's unit (-)
    criteria : tuple of Criterion — one per candidate tried
    selection : str — how the model was chosen
    objective : Objective — the objective used, and why
    monotone : Monotonicity — the data's largest fall, against their noise
    nfev, starts : int — residual evaluations and local searches over all candidates
    rms_model_free : float — RMS residual of the model-free spectrum with the same series
        terms (the objective's unit): the floor any sum of creep lines reaches
    warnings, notes : tuple of str
    outliers : tuple of Outlier — isolated outliers of the data (:mod:`porolube.rheology.outliers`)
    loss : str — ``linear`` or a robust loss (:data:`LOSSES`)
    f_scale : float or None — the loss's residual scale (the objective's unit); None if linear
    robust_weights : ndarray or None — the final weights ρ′ of the samples with t > 0
    units : FitUnits or None — the data's units, as the fit was told them (None: not
        given; the report then writes the stiffness's unit as 1/[C], that of 1/C)
    """

    success: bool
    message: str
    chain: Chain
    form: str
    params: Parameters
    correlation: np.ndarray
    correlation_names: tuple[str, ...]
    time_s: np.ndarray
    compliance: np.ndarray
    residual_factors: np.ndarray
    residuals: np.ndarray
    rms_residual: float
    criteria: tuple[Criterion, ...]
    selection: str
    objective: Objective
    monotone: Monotonicity
    nfev: int
    starts: int
    rms_model_free: float = float("nan")
    warnings: tuple[str, ...] = ()
    notes: tuple[str, ...] = field(default_factory=tuple)
    outliers: tuple = ()
    loss: str = "linear"
    f_scale: float | None = None
    robust_weights: np.ndarray | None = None
    units: FitUnits | None = None

    @property
    def n_elements(self) -> int:
        return len(self.chain)

    @property
    def model(self) -> Chain:
        """The fitted model (the same record as ``chain``)."""
        return self.chain

    @property
    def compliance_m_per_N(self) -> np.ndarray:
        """The data's compliance (kept under its earlier name)."""
        return self.compliance

    @property
    def stderr(self) -> dict[str, float | None]:
        """Standard errors by parameter name (the parameter's unit; ``None`` if held or at a bound)."""
        return {p.name: p.stderr for p in self.params}

    @property
    def at_bound(self) -> dict[str, str]:
        """Parameters that ended on a bound: name → ``"lower"`` or ``"upper"``."""
        return {p.name: p.at_bound for p in self.params if p.at_bound}

    @property
    def relative_rms(self) -> float:
        """Unweighted RMS of (model − data)/data over the samples with C > 0 (-)."""
        keep = (self.time_s > 0) & (self.compliance > 0)
        return float(np.sqrt(np.mean((self.residuals[keep] / self.compliance[keep]) ** 2)))

    @property
    def rms_fraction_of_max(self) -> float:
        """Unweighted RMS of (model − data)/max C over the samples with t > 0 (-)."""
        keep = self.time_s > 0
        return float(np.sqrt(np.mean(self.residuals[keep] ** 2)) / np.max(self.compliance))

    def to_dict(self, units: FitUnits | None = None) -> dict:
        """A JSON-ready record; elements sorted by ν, ``None`` for unavailable errors.

        Keys carry the units' suffixes: ``units``, else the data's (:attr:`units`), else those
        of data in m/N (``K_f_N_per_m``).
        """
        units = units or self.units or FitUnits()
        s, c, v = units.stiffness, units.compliance, units.viscosity
        rows: dict[int, dict[str, Parameter]] = {}
        for p in self.params:
            if p.element:
                rows.setdefault(p.element, {})[p.kind] = p
        elements = []
        for r in sorted(rows.values(), key=lambda r: r["nu"].value):
            elements.append({
                f"K_f_{s}": r["K"].value, "nu_s": r["nu"].value, "alpha": r["alpha"].value,
                f"K_f_stderr_{s}": _finite(r["K"].stderr), "nu_stderr_s": _finite(r["nu"].stderr),
                "alpha_stderr": _finite(r["alpha"].stderr),
                "at_bound": [f"{k}: {r[k].at_bound}" for k in r if r[k].at_bound],
                "fixed": [k for k in r if not r[k].vary],
            })
        terms = {}
        if "C0" in self.params:
            p = self.params["C0"]
            terms.update({f"C0_{c}": p.value, f"C0_stderr_{c}": _finite(p.stderr), "C0_at_bound": p.at_bound,
                          "C0_fixed": not p.vary})
        if "eta" in self.params:
            p = self.params["eta"]
            terms.update({f"eta_{v}": _finite(p.value), f"eta_stderr_{v}": _finite(p.stderr), "eta_at_bound": p.at_bound,
                          "eta_fixed": not p.vary})
        record = {
            "success": bool(self.success), "message": self.message, "form": self.form,
            "n_elements": self.n_elements, "elements": elements, "terms": terms,
            "objective": self.objective.to_dict(),
            "rms_residual": float(self.rms_residual), "rms_model_free": _finite(self.rms_model_free),
            "relative_rms": _finite(self.relative_rms),
            "rms_fraction_of_max": float(self.rms_fraction_of_max),
            "correlations": {"names": list(self.correlation_names),
                             "matrix": [[_finite(x) for x in row] for row in np.asarray(self.correlation)]},
            "criteria": [dict(k.to_dict(), chosen=(k.form == self.form and k.n_elements == self.n_elements))
                         for k in self.criteria],
            "selection": self.selection, "monotone": self.monotone.to_dict(),
            "nfev": int(self.nfev), "starts": int(self.starts), "n_samples": int(self.time_s.size),
            "warnings": list(self.warnings), "notes": list(self.notes),
            "loss": {"name": self.loss, "f_scale": _finite(self.f_scale)},
            "outliers": [self._outlier_record(o) for o in self.outliers],
        }
        if not self.chain.has_flow:  # K*(0) is zero with flow: no static stiffness to report
            record[f"static_stiffness_{s}"] = float(self.chain.static_stiffness)
        return record

    def _outlier_record(self, o) -> dict:
        weight = None if self.robust_weights is None else float(self.robust_weights[o.index])
        return {"time_s": o.x, "value": o.value, "expected": o.expected, "sigmas": _finite(o.sigmas),
                "down_weighted": bool(weight is not None and weight < 0.5), "weight": weight}

    def report(self, min_correlation: float = 0.1, units: FitUnits | None = None) -> str:
        """An lmfit-style text report; correlations below ``min_correlation`` are left out;
        ``units`` those of the data (default :attr:`units`; N/m for compliance in m/N), and
        where neither is known the units are written as those of 1/C, C and s/C."""
        units = units or self.units
        unit_text = units.text() if units is not None else UNKNOWN_UNITS
        lines = [
            "[[Fit of a creep model]]",
            f"    success          = {self.success}",
            "    data unit        = " + (f"C in {unit_text['C0']}, so K in {unit_text['K']}" if units is not None else
                                         "not given: K in 1/[C], the inverse of C's unit (units=\"m/N\", \"m2/N\" "
                                         "or \"1/Pa\" names it)"),
            f"    message          = {self.message}",
            f"    model            = {self.form}, {self.n_elements} element{'s' if self.n_elements > 1 else ''}",
            f"    selection        = {self.selection}",
            f"    objective        = {self.objective.name}: {self.objective.description} ({self.objective.reason})"
            + ("" if self.loss == "linear" else f"; robust loss {self.loss}, f_scale {self.f_scale:.3g}"),
            f"    data points      = {int(np.count_nonzero(self.time_s > 0))} with t > 0",
            f"    function evals   = {self.nfev}  (starts = {self.starts})",
            f"    rms residual     = {self.rms_residual:.4g} (objective; the model-free spectrum "
            f"{self.rms_model_free:.4g}), relative {100 * self.relative_rms:.3g} %, "
            f"{100 * self.rms_fraction_of_max:.3g} % of max C",
        ]
        if self.chain.has_flow:
            lines.append("    static stiffness = none (the model flows)")
        else:
            lines.append(f"    static stiffness = {self.chain.static_stiffness:.6g} {unit_text['K']}")
        lines += ["[[Criteria]]", "    form                  N  k        rss          AIC          BIC  note"]
        for c in self.criteria:
            chosen = c.form == self.form and c.n_elements == self.n_elements
            note = "chosen" if chosen else (c.rejected or "")
            lines.append(f"    {c.form:<21s} {c.n_elements}  {c.n_params:<2d} {c.rss:11.4e} {c.aic:12.2f} {c.bic:12.2f}  {note}")
        lines.append("[[Variables]]")
        for p in self.params:
            unit = unit_text[p.kind]
            value = "inf" if p.value is None or not np.isfinite(p.value) else f"{p.value:12.6g}"
            head = f"    {p.name + ':':<10s} {value:>12s} {unit:<5s}"
            bounds = f"  [{_show(p.min)}, {_show(p.max)}]"
            if not p.vary:
                lines.append(f"{head}  (fixed)")
            elif p.at_bound:
                lines.append(f"{head}  at {p.at_bound} bound (held for the errors){bounds}")
            elif _finite(p.stderr) is None:
                lines.append(f"{head}  +/- (unavailable){bounds}")
            else:
                lines.append(f"{head}  +/- {p.stderr:.3g} ({100 * p.stderr / abs(p.value):.3g} %){bounds}")
        lines.extend(correlation_lines(self.correlation_names, self.correlation, min_correlation))
        if self.outliers:
            lines.append("[[Outliers]] (isolated samples far from what their neighbours give)")
            for o in self.outliers:
                record = self._outlier_record(o)
                how = (f"down-weighted by the {self.loss} loss (weight {record['weight']:.2g})"
                       if record["down_weighted"] else "not down-weighted")
                lines.append(f"    {o.describe(unit=unit_text['C0'])}, {o.sigmas:.3g} sigma: {how}")
        if self.notes:
            lines.append("[[Notes]]")
            lines.extend(f"    {n}" for n in self.notes)
        if self.warnings:
            lines.append("[[Warnings]]")
            lines.extend(f"    {w}" for w in self.warnings)
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.report()


#: The name the bearing runs know the result by.
ChainFit = ModelFit


def _show(x) -> str:
    return "inf" if x is None or not np.isfinite(x) else f"{x:.3g}"


# --------------------------------------------------------------------------- driver
def _check_data(t: ArrayLike, C: ArrayLike, sigma: ArrayLike | None):
    t, C = np.asarray(t, dtype=float), np.asarray(C, dtype=float)
    if t.ndim != 1 or t.shape != C.shape:
        raise UserInputError(f"t and C must be 1-D arrays of equal length, got {t.shape} and {C.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(C))):
        raise UserInputError("t and C must be finite")
    if np.any(t < 0) or np.any(np.diff(t) <= 0):
        raise UserInputError("t must be non-negative and strictly increasing (s)")
    if np.count_nonzero(t > 0) < 10:
        raise UserInputError(f"at least 10 samples with t > 0 are needed, got {np.count_nonzero(t > 0)}")
    if np.max(C) <= 0:
        raise UserInputError("C is zero everywhere: nothing to fit")
    top = float(np.max(np.abs(C)))
    if not VALUE_RANGE[0] <= top <= VALUE_RANGE[1]:
        raise UserInputError(f"C: largest |C| = {top:.3g} is outside the {VALUE_RANGE[0]:g} ... {VALUE_RANGE[1]:g} "
                             "the fitter handles (give the data in another unit)")
    tp = t[t > 0]
    if not (TIME_RANGE[0] <= tp[0] and tp[-1] <= TIME_RANGE[1]) or np.log10(tp[-1] / tp[0]) > MAX_TIME_DECADES:
        raise UserInputError(f"t: positive times {tp[0]:.3g} ... {tp[-1]:.3g} s must lie within {TIME_RANGE[0]:g} ... "
                             f"{TIME_RANGE[1]:g} s and span at most {MAX_TIME_DECADES:g} decades")
    if sigma is not None:
        sigma = np.asarray(sigma, dtype=float)
        if sigma.shape != t.shape or not np.all(np.isfinite(sigma)) or np.any(sigma[t > 0] <= 0):
            raise UserInputError("sigma must be positive and finite at every sample, shaped like t")
    return t, C, sigma


def _forms(model: str, params: Parameters) -> list[Form]:
    if model not in MODELS:
        raise UserInputError(f"model must be one of {', '.join(MODELS)}, got {model!r}")
    if model != "auto":
        return [Form.parse(model)]
    named = params.names_terms
    return [f for f in FORMS if ("C0" not in named or f.spring) and ("eta" not in named or f.dashpot)]


def _element_counts(n, params: Parameters, max_elements: int) -> list[int]:
    if isinstance(max_elements, bool) or not isinstance(max_elements, (int, np.integer)) or not 1 <= max_elements <= 8:
        raise UserInputError(f"max_elements must be an integer in 1..8, got {max_elements!r}")
    if isinstance(n, str) and n == "auto":
        if params.n_elements > max_elements:
            raise UserInputError(f"parameters name element {params.n_elements} > max_elements = {max_elements}")
        # naming element k says the model has at least k elements
        return list(range(max(1, params.n_elements), int(max_elements) + 1))
    if isinstance(n, (int, np.integer)) and not isinstance(n, bool) and n >= 1:
        return [int(n)]
    raise UserInputError(f"n must be 'auto' or an integer >= 1, got {n!r}")


def fit_model(
    t: ArrayLike, C: ArrayLike, model: str = "auto", elements: int | str = "auto", *,
    objective: str | None = None, sigma: ArrayLike | None = None, params: Parameters | None = None,
    fix: Mapping[str, float] | None = None, bounds: Mapping[str, tuple[float | None, float | None]] | None = None,
    max_elements: int = MAX_ELEMENTS, delta_bic: float = DELTA_BIC, rms_tolerance: float = RMS_TOLERANCE,
    progress: ProgressCallback | None = None, loss: str = "linear", f_scale: float | None = None,
    units: str | FitUnits | None = None,
) -> ModelFit:
    """Fit a creep model (a chain, optionally with a series spring and dashpot) to C(t).

    Parameters
    ----------
    t : array_like — strictly increasing sample times (s), ≥ 0; t = 0 samples are not fitted
    C : array_like — creep compliance C(t) (m/N); noise may make early samples negative
    model : str — ``"auto"`` (choose among the four forms) or one of ``chain``,
        ``chain+spring``, ``chain+dashpot``, ``chain+spring+dashpot``
    elements : int or ``"auto"`` — number of elements, or choose 1…``max_elements``
    objective : str, optional — ``"scaled"``, ``"relative"`` or ``"sigma"``; default
        :func:`porolube.rheology.objectives.choose_objective`
    sigma : array_like, optional — per-sample standard deviation of C (m/N)
    params : Parameters, optional — start values, bounds and ``vary`` flags; names not
        given take the defaults
    fix : mapping, optional — held values, e.g. ``{"alpha_1": 1.0, "C0": 1e-9}``
    bounds : mapping, optional — ``name: (min, max)`` in the parameter's unit
    max_elements : int — largest N tried by ``"auto"``
    delta_bic : float — a model with more parameters must lower BIC by more than this
    rms_tolerance : float — largest RMS residual (objective's unit) of a fit that
        represents the data unless its residuals are white
    progress : callable, optional — ``progress(done, total, label)`` per candidate
    loss : str — ``linear`` (least squares), or a robust loss of :data:`LOSSES` (SciPy's
        names): the fit is repeated with weights ρ′((r_i/f)²) until they settle
        (iteratively reweighted least squares), the isolated outliers found in the data
        starting with theirs
    f_scale : float, optional — the loss's residual scale f (the objective's unit);
        default 1.4826 × the median |r_i| of the previous round
    units : str, optional — the unit of ``C``: ``"m/N"``, ``"m2/N"`` or ``"1/Pa"`` (or a creep
        CSV's column name); the report and record name the fitted stiffnesses' unit from it
        (N/m, N/m², Pa).  Not given, the report writes them as 1/[C].

    Returns
    -------
    ModelFit — ``success`` False, with the reason in ``message``, when the optimiser
    did not converge, the model cannot represent the data (RMS residual above
    :data:`RMS_LIMIT`, or above ``rms_tolerance`` with systematic residuals), an
    isolated outlier pulls a least-squares fit, or the data are not monotone (then the
    fit is refused: no creep model can fall).

    Raises
    ------
    UserInputError — bad data, model, objective, parameter names, bounds or values

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models", "Fitting".
    """
    units = fit_units(units)
    t, C, sigma = _check_data(t, C, sigma)
    params = (params if params is not None else Parameters()).fix(fix).bound(bounds)
    forms = _forms(model, params)
    counts = _element_counts(elements, params, max_elements)
    loss, f_scale = _check_loss(loss, f_scale)
    positive = t > 0
    tp, Cp = t[positive], C[positive]
    sp = None if sigma is None else sigma[positive]
    obj = choose_objective(objective, Cp, sp)
    q = residual_factors(obj, tp, Cp, sp)
    outliers = find_outliers(tp, Cp)
    if loss == "linear":
        chosen, candidates, selection, rms_free = _select(tp, Cp, q, params, forms, counts, delta_bic, progress)
        return replace(_result(t, C, positive, q, chosen, candidates, selection, obj, rms_tolerance, rms_free,
                               outliers), units=units)
    # iteratively reweighted least squares: weights ρ′((r/f)²); the outliers found start at 0, since
    # with 1/C in the objective a low glitch also has a large Jacobian row (soft_l1 alone does not tame it)
    rho1 = LOSSES[loss]
    weights = np.ones(tp.size)
    for o in outliers:
        weights[o.index] = 0.0
    for rounds in range(ROBUST_ROUNDS):
        chosen, candidates, selection, rms_free = _select(tp, Cp, q * np.sqrt(weights), params, forms, counts,
                                                          delta_bic, progress)
        r = q * (chosen.chain.compliance(tp) - Cp)
        scale = f_scale if f_scale is not None else max(1.4826 * float(np.median(np.abs(r))), 1e-12)
        new = rho1((r / scale) ** 2)
        if np.max(np.abs(new - weights)) < 1e-3 or rounds == ROBUST_ROUNDS - 1:
            break
        weights = new
    selection += f"; robust loss {loss} (f_scale {scale:.3g}), {rounds + 1} reweighting round(s)"
    return replace(_result(t, C, positive, q * np.sqrt(weights), chosen, candidates, selection, obj, rms_tolerance,
                           rms_free, outliers, loss, scale, weights), units=units)


def _check_loss(loss: str, f_scale: float | None) -> tuple[str, float | None]:
    if loss not in LOSSES:
        raise UserInputError(f"loss must be one of {', '.join(LOSSES)}, got {loss!r}")
    if f_scale is not None and not (np.isfinite(f_scale) and f_scale > 0):
        raise UserInputError(f"f_scale must be positive and finite, got {f_scale!r}")
    return loss, None if f_scale is None else float(f_scale)


def _select(tp: np.ndarray, Cp: np.ndarray, q: np.ndarray, params: Parameters, forms: list[Form], counts: list[int],
            delta_bic: float, progress: ProgressCallback | None) -> tuple[Candidate, list[Candidate], str, float]:
    """Search the candidates on samples (t > 0, C, residual factors q) and choose by BIC:
    the chosen candidate (polished), all candidates, the selection line and the model-free RMS."""
    cells = thin(tp, Cp, q, MAX_SEARCH_SAMPLES)
    ts, Cs, qs = cells.t, cells.C, cells.q
    fit_cells = thin(tp, Cp, q, MAX_FIT_SAMPLES)  # bounded work: 1e6 rows take seconds
    tf, Cf, qf = fit_cells.t, fit_cells.C, fit_cells.q
    spectra = {}

    def spectrum(form: Form):
        if form not in spectra:
            spectra[form] = retardation_spectrum(ts, Cs, weights=qs * float(np.max(Cs)),
                                                 instantaneous=form.spring, flow=form.dashpot)
        return spectra[form]

    def build(form: Form, n: int):
        full, given = build_problem(params, n, form, tf, Cf, qf)
        return full.on(ts, Cs, qs), full, given

    def starts_for(form: Form, n: int, found: dict) -> list[np.ndarray]:
        starts = spectrum_starts(spectrum(form), n)
        prev = found.get((form.name, n - 1))
        if prev is not None:
            starts.insert(0, split_seed(prev.local.theta.elements))
        same = found.get(("chain", n))
        if same is not None and form.name != "chain":
            # the chain of the same N has searched this N's valleys: its optimum and the
            # spectrum's best clustering suffice
            starts = [same.local.theta.elements, *starts[: 2 if prev is not None else 1]]
        given = build_problem(params, n, form, tf, Cf, qf)[1].elements
        return distinct(starts, given)

    total = len(forms) * len(counts) + 1
    done = [0]

    def tick(label: str) -> None:
        done[0] += 1
        if progress is not None:
            progress(done[0], total, label)

    def floor_rms(form: Form) -> float:
        """RMS of the model-free spectrum of ``form`` on the search samples (the objective's unit)."""
        return float(spectrum(form).residual_norm / float(np.max(Cs)) / np.sqrt(ts.size))

    candidates, skipped = run_candidates(forms, counts, build, starts_for, search, delta_bic, tick, polish_all=False,
                                         floor_rms=floor_rms)
    chosen, why = choose(candidates, delta_bic)
    if not chosen.polished:
        from porolube.rheology.selection import candidate

        chosen = candidate(chosen.problem, chosen.local, do_polish=True)
        candidates = [chosen if (c.form == chosen.form and c.n == chosen.n) else c for c in candidates]
    if progress is not None:
        progress(total, total, "done")
    selection = why if (len(forms) > 1 or len(counts) > 1) else f"{chosen.label} given"
    if skipped:
        selection += f"; {skipped}"
    if fit_cells.thinned:
        selection += (f"; searched on {ts.size} and assessed on {tf.size} log-time cells of the {tp.size} samples "
                      "(bounded work)")
    elif cells.thinned:
        selection += f"; searched on {ts.size} log-time cells of the {tp.size} samples, criteria on all samples"
    # the yardstick of "represents the data": the model-free spectrum with the chosen form's
    # series terms, on the samples the criteria use
    free = retardation_spectrum(tf, Cf, weights=qf * float(np.max(Cf)), instantaneous=chosen.form.spring,
                                flow=chosen.form.dashpot)
    rms_free = float(free.residual_norm / float(np.max(Cf)) / np.sqrt(tf.size))
    return chosen, candidates, selection, rms_free




def fit_chain(t: ArrayLike, C: ArrayLike, n: int | str = "auto", *, params: Parameters | None = None,
              fix: Mapping[str, float] | None = None, max_elements: int = MAX_ELEMENTS,
              delta_bic: float = DELTA_BIC, rms_tolerance: float = RMS_TOLERANCE,
              progress: ProgressCallback | None = None, objective: str | None = None,
              units: str | FitUnits | None = None) -> ModelFit:
    """Fit a fractional Kelvin–Voigt chain (no series spring or dashpot) to C(t).

    The fit of a bearing's creep curve, which starts from C(0) = 0 (docs/theory.md, "Creep test"):
    :func:`fit_model` with ``model="chain"``, ``elements=n`` and, by default, the
    ``scaled`` objective (:data:`BEARING_OBJECTIVE`: what ``porolube run`` fits with; the fit
    records why).  :func:`fit_model` and ``porolube fit`` default to ``relative`` and try a
    series spring and dashpot too, so on the same curve they may choose another model
    (docs/fitting.md, "Fitting a run's creep curve").  ``units`` names the data's compliance
    unit (``"m/N"``, ``"m2/N"``, ``"1/Pa"``): without it the report writes the stiffnesses in
    1/[C].  Parameters as for :func:`fit_model`.

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models", "Fitting".
    """
    fit = fit_model(t, C, "chain", n, objective=objective or "scaled", params=params, fix=fix,
                    max_elements=max_elements, delta_bic=delta_bic, rms_tolerance=rms_tolerance, progress=progress,
                    units=units)
    if objective is None:
        fit = replace(fit, objective=replace(fit.objective, reason=BEARING_OBJECTIVE_REASON))
    return fit


def _result(t, C, positive, q, chosen: Candidate, candidates: list[Candidate], selection: str, obj: Objective,
            rms_tolerance: float, rms_free: float, outliers: tuple = (), loss: str = "linear",
            f_scale: float | None = None, weights: np.ndarray | None = None) -> ModelFit:
    """Assemble the :class:`ModelFit`: names, standard errors, correlations, checks."""
    problem, local, ass = chosen.problem, chosen.local, chosen.assessment
    n, theta, warnings = problem.n, local.theta, []
    order = np.argsort(theta.elements[:, 1], kind="stable")
    same_spec = np.allclose(problem.lower, problem.lower[0]) and np.allclose(problem.upper, problem.upper[0])
    renumber = bool(np.all(problem.vary) and same_spec)
    if not renumber and np.any(order != np.arange(n)):
        warnings.append("elements changed order in nu during the fit; parameter names keep the given numbering")
    perm = order if renumber else np.arange(n)
    # per varied parameter: internal name, value, stderr, at-bound flag
    internal = problem.varied_names()
    stderr = dict(zip(internal, ass.stderr))
    flags = dict(zip(internal, chosen.active))
    free_names = [name for name, f in zip(internal, ass.free) if f]
    rename = {f"{k}_{perm[i] + 1}": f"{k}_{i + 1}" for i in range(n) for k in ("K", "nu", "alpha")}
    records = []
    for i in range(n):
        src = perm[i]
        for j, kind in enumerate(("K", "nu", "alpha")):
            name = f"{kind}_{src + 1}"
            varied = bool(problem.vary[src, j])
            flag = {-1: "lower", 1: "upper"}.get(int(flags.get(name, 0))) if varied else None
            err = _finite(stderr.get(name)) if varied and flag is None else None
            records.append(Parameter(f"{kind}_{i + 1}", float(theta.elements[src, j]), float(problem.lower[src, j]),
                                     float(problem.upper[src, j]), varied, err, flag))
    for j, name in enumerate(("C0", "eta")):
        if not (problem.term_vary[j] or (j == 0 and problem.form.spring) or (j == 1 and problem.form.dashpot)):
            continue
        varied = bool(problem.term_vary[j])
        flag = {-1: "lower", 1: "upper"}.get(int(flags.get(name, 0))) if varied else None
        if j == 0:
            value, lo, hi = theta.C0, problem.term_lower[0], problem.term_upper[0]
        else:  # report η = 1/φ; the φ bounds [lo, hi] are η in [1/hi, 1/lo]
            value = 1.0 / theta.phi if theta.phi > 0 else np.inf
            lo = 1.0 / problem.term_upper[1]
            hi = 1.0 / problem.term_lower[1] if problem.term_lower[1] > 0 else np.inf
            flag = {"lower": "upper", "upper": "lower"}.get(flag)
        err = _finite(stderr.get(name)) if varied and flag is None else None
        records.append(Parameter(name, float(value), float(lo), float(hi), varied, err, flag))
    corr_names = tuple(rename.get(nm, nm) for nm in free_names)
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.sqrt(np.diag(ass.cov))
        corr = ass.cov / np.outer(d, d) if d.size else np.zeros((0, 0))
    if d.size and not np.all(np.isfinite(d)):
        warnings.append("Jacobian is singular at the optimum: standard errors are unavailable")
    if chosen.active.size and np.any(chosen.active != 0):
        at = [rename.get(nm, nm) for nm, f in zip(internal, chosen.active) if f != 0]
        warnings.append(f"at a bound (held for the standard errors): {', '.join(at)}")

    chain = theta.chain()
    model_values = chain.compliance(t)
    residuals = C - model_values
    q_all = np.zeros_like(t)
    q_all[positive] = q
    rms = chosen.rms
    mono = monotonicity(t[positive], C[positive])
    if np.any(t == 0) and np.max(C[t == 0]) > 1e-3 * problem.scale and not chain.has_spring:
        warnings.append(f"C(0) = {np.max(C[t == 0]):.3g} m/N is not zero: a model without a series spring "
                        "has no instantaneous compliance")
    success, message = local.status > 0, "fit converged"
    if not success:
        message = f"least squares did not converge (status {local.status})"
    if rms > rms_tolerance and not is_white(problem.residual(theta)) and rms > MODEL_FREE_FACTOR * rms_free:
        success = False
        message = (f"the model does not represent the data: RMS residual {rms:.3g} ({obj.name} objective) exceeds "
                   f"{rms_tolerance:.3g}, the residuals are systematic, and the model-free spectrum reaches "
                   f"{rms_free:.3g}")
    misfit = _misfit(obj, rms, C[positive], residuals[positive])
    if misfit > RMS_LIMIT:
        success = False
        message = (f"the model does not represent the data: RMS residual {misfit:.3g} ({obj.name} objective"
                   f"{'' if obj.name != 'sigma' else ', relative to the data'}) exceeds the limit {RMS_LIMIT:g} "
                   "(docs/fitting.md): the data are not a curve this model follows")
    pulled = [o for o in outliers if weights is None or weights[o.index] >= 0.5]
    if pulled:
        shown = "; ".join(o.describe(unit="") for o in pulled[:3]) + ("; ..." if len(pulled) > 3 else "")
        said = (f"{len(pulled)} isolated outlier{'s pull' if len(pulled) > 1 else ' pulls'} the least-squares fit "
                f"({shown}, {max(o.sigmas for o in pulled):.3g} sigma): check the data, drop "
                f"{'them' if len(pulled) > 1 else 'it'}, or fit with a robust loss (--robust)")
        message = f"{message}; {said}" if not success else said
        success = False
    if not mono.monotone:
        success = False
        message = (f"fit refused: the data are not monotone (C falls {100 * mono.drop:.2g} % of max C below its "
                   f"earlier maximum, at t = {mono.time_s:.3g} s; their noise allows {100 * mono.threshold:.2g} %), "
                   f"but every creep model only rises; RMS residual {rms:.3g}")
        warnings.append(message)
    if chosen.rejected is not None:
        warnings.append(f"the chosen model was itself rejected: {chosen.rejected}")
    return ModelFit(
        success=bool(success), message=message, chain=chain, form=problem.form.name,
        params=Parameters(tuple(records)), correlation=_frozen(corr), correlation_names=corr_names,
        time_s=_frozen(t), compliance=_frozen(C), residual_factors=_frozen(q_all), residuals=_frozen(residuals),
        rms_residual=float(rms), criteria=tuple(Criterion.of(c) for c in candidates), selection=selection,
        objective=obj, monotone=mono, rms_model_free=rms_free, nfev=int(sum(c.local.nfev for c in candidates)),
        starts=int(sum(c.local.starts for c in candidates)), warnings=tuple(warnings), notes=chosen.notes,
        outliers=tuple(outliers), loss=loss, f_scale=f_scale,
        robust_weights=None if weights is None else _frozen(weights),
    )


def _misfit(obj: Objective, rms: float, C: np.ndarray, residuals: np.ndarray) -> float:
    """The RMS residual relative to the data, for :data:`RMS_LIMIT`: the objective's own for
    ``relative`` and ``scaled``; for ``sigma`` (σ units) the relative RMS, or over max C."""
    if obj.name != "sigma":
        return float(rms)
    if np.all(C > 0):
        return float(np.sqrt(np.mean((residuals / C) ** 2)))
    return float(np.sqrt(np.mean(residuals**2)) / np.max(C))
