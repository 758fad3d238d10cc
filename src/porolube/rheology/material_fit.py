"""Fits of spring-pot families and chains to what instruments measure, one data set or several.

:func:`fit_material` takes one or more :class:`Dataset` records (an
:class:`~porolube.rheology.observations.Observation` with a weight) and fits one model
to all of them at once:

* residuals r = √w · q (prediction − data) over every fitted value, with q = 1/|data|
  (relative: a log misfit, G′ and G″ alike) when every value is positive and within 1e12
  of the largest, else 1/max |data| (scaled; a load history's response always);
* each candidate (:mod:`porolube.rheology.candidates`) is searched from deterministic
  starts with SciPy's trust-region least squares: a short scout from every start, then
  the best two continue to convergence (tolerance 1e-10); a robust ``loss`` (SciPy's
  names) is used from there on, its ``f_scale`` by default 1.4826 × the median |r| of the
  best scout;
* the covariance s² (JᵀJ)⁻¹ over the parameters not at a bound gives standard errors and
  correlations (in x: ln of positive parameters, so a relative error; reported in the
  parameter's unit);
* ``model="auto"`` chooses by BIC = m ln(S/m) + k ln m: among the candidates not rejected
  (a standard error larger than its value, or JᵀJ singular), the fewest parameters within
  ``delta_bic`` (10) of the lowest BIC, then the lowest BIC (docs/theory.md, "Choosing the
  model").

A fit succeeds when it converged, its RMS residual (relative to the data) is at most
:data:`~porolube.rheology.fitting.RMS_LIMIT` and, with the linear loss, no isolated
outlier pulls it.  Residuals above ``RMS_TOLERANCE`` that are not white are reported
(a richer model may do better), not failed.

References
----------
docs/theory.md, "Models beyond the chains"; docs/fitting.md.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np
from scipy.optimize import least_squares
from scipy.special import expit

from porolube.errors import UserInputError
from porolube.rheology.candidates import Scales, Spec, all_specs, check_names, kind_unit, spec_named, starts
from porolube.rheology.fitting import DELTA_BIC, LOSSES, RMS_LIMIT, RMS_TOLERANCE
from porolube.rheology.material_result import CandidateFit, Dataset, FitParameter, MaterialFit, finite as _finite
from porolube.rheology.observations import Observation
from porolube.rheology.outliers import Outlier, find_outliers
from porolube.rheology.selection import is_white

#: Starts per candidate: this many plus one per two varied parameters.
BASE_STARTS = 3
#: Steps of a scout and of a finish, times the varied parameters + 1 (SciPy counts the
#: residual evaluations outside its finite-difference Jacobians).
SCOUT_NFEV, FINISH_NFEV = 4, 30
SCOUT_TOL, FINISH_TOL = 1e-5, 1e-9
#: Scouts run on at most this many values of each data set (log-spaced in t or ω), the
#: finishes on at most ``FINISH_POINTS``; the model chosen is polished on every value.
SCOUT_POINTS = 48
FINISH_POINTS = 150
#: The finish is run from the best scouts (two, or one when they agree).
FINISHES = 2

ProgressCallback = Callable[[int, int, str], None]


# --------------------------------------------------------------------------- the objective
def scales_of(datasets: list[Dataset]) -> Scales:
    """The data's modulus and time scales (stiffness unit, s) for bounds and starts."""
    moduli, lo, hi = [], [], []
    for d in datasets:
        obs = d.observation
        y = np.abs(obs.y[obs.fitted])
        y = y[y > 0]
        if obs.kind == "oscillation":
            w = obs.x
            moduli.append(np.median(y))
            lo.append(1.0 / np.max(w))
            hi.append(1.0 / np.min(w))
            continue
        t = obs.x[obs.x > 0]
        lo.append(float(np.min(t)))
        hi.append(float(np.max(t)))
        if obs.kind == "creep":
            moduli.append(1.0 / np.median(y))
        elif obs.kind == "relaxation":
            moduli.append(np.median(y))
        else:  # a history: |response| / |input|
            u = np.max(np.abs(obs.input))
            ratio = np.max(y) / u
            moduli.append(ratio if obs.control == "strain" else 1.0 / ratio)
    M = float(np.exp(np.mean(np.log(moduli))))
    tau_lo, tau_hi = float(min(lo)), float(max(hi))
    if not tau_hi > tau_lo:
        tau_lo, tau_hi = tau_lo / 10, tau_hi * 10
    return Scales(M, tau_lo, tau_hi)


class _Objective:
    """r(x) of one candidate over all data sets, with held values."""

    def __init__(self, spec: Spec, datasets: list[Dataset], x_held: np.ndarray, varied: np.ndarray):
        self.spec, self.datasets, self.x_held, self.varied = spec, datasets, x_held, varied
        self.factors = [np.sqrt(d.weight) * d.factors for d in datasets]
        self.nfev = 0

    def full(self, xv: np.ndarray) -> np.ndarray:
        x = self.x_held.copy()
        x[self.varied] = xv
        return x

    def model(self, xv: np.ndarray):
        return self.spec.build(self.spec.to_values(self.full(xv)))

    def __call__(self, xv: np.ndarray) -> np.ndarray:
        self.nfev += 1
        model = self.model(xv)
        parts = []
        for d, q in zip(self.datasets, self.factors):
            obs = d.observation
            with np.errstate(all="ignore"):
                pred = obs.predict(model)[obs.fitted]
            parts.append(q * (pred - obs.y[obs.fitted]))
        r = np.concatenate(parts)
        if not np.all(np.isfinite(r)):
            # no sentinel steers the optimiser: this local solve ends, the other starts go on
            raise FloatingPointError(f"model {self.spec.label} overflows at these parameters")
        return r


    @property
    def analytic(self) -> bool:
        """Derivatives from the model's ``response_s``: exact for oscillations, through the
        Talbot rule for the time views (every kind, families and chains)."""
        return True

    def _derivative_names(self) -> list[str | None]:
        """The parameter each derivative of ``frequency_response`` belongs to (None: a fixed order)."""
        if self.spec.is_chain:
            names = [f"{k}_{i}" for i in range(1, self.spec.elements + 1) for k in ("K", "nu", "alpha")]
            return names + [p for p in ("C0", "eta") if p in self.spec.parameters]
        from porolube.rheology.springpots import FAMILIES

        return [name for pair in FAMILIES[self.spec.name].springpot_parameters() for name in pair]

    def jac(self, xv: np.ndarray) -> np.ndarray:
        """∂r/∂x over the varied parameters, exact for oscillations (``frequency_response`` of
        :class:`~porolube.rheology.springpots.Network` and :class:`~porolube.rheology.models.Chain`)."""
        values = self.spec.to_values(self.full(xv))
        if self.spec.is_chain:  # the chain's elements in the spec's numbering (not sorted by ν)
            from porolube.rheology.models import Chain, FractionalKelvinVoigt

            model = Chain([FractionalKelvinVoigt(values[f"K_{i}"], values[f"nu_{i}"], values[f"alpha_{i}"])
                           for i in range(1, self.spec.elements + 1)], C0=values.get("C0", 0.0),
                          eta=values.get("eta", math.inf))
        else:
            model = self.spec.build(values)
        names = [p for p, v in zip(self.spec.parameters, self.varied) if v]
        column = {p: j for j, p in enumerate(names)}
        owners = self._derivative_names()
        blocks = []
        for d, q in zip(self.datasets, self.factors):
            obs = d.observation
            with np.errstate(all="ignore"):
                derivs = obs.jacobian_columns(model)
            J = np.zeros((obs.y.size, len(names)), dtype=float)
            for name, deriv in zip(owners, derivs):
                if name is not None and name in column:
                    # x is ln p for a positive p (the derivatives are in ln p), p itself for an order
                    J[:, column[name]] += deriv
            blocks.append(q[:, None] * J[obs.fitted])
        return np.vstack(blocks)


# --------------------------------------------------------------------------- one candidate
def _bounds(spec: Spec, scales: Scales, bounds: Mapping[str, tuple[float | None, float | None]]):
    """Bounds in x: the spec's defaults with the user's (in the parameters' units) put in."""
    lo, hi = spec.bounds(scales)
    for name, (b_lo, b_hi) in bounds.items():
        i = spec.parameters.index(name)
        kind = spec.kinds[i]
        for end, value in ((0, b_lo), (1, b_hi)):
            if value is None:
                continue
            if kind != "order" and not value > 0:
                raise UserInputError(f"bounds of {name} must be > 0, got {value!r}")
            (lo if end == 0 else hi)[i] = value if kind == "order" else math.log(value)
        if not lo[i] < hi[i]:
            raise UserInputError(f"bounds of {name} are empty: {b_lo!r} ... {b_hi!r}")
    return lo, hi


def _search(spec: Spec, datasets: list[Dataset], scales: Scales, held: Mapping[str, float],
            bounds: Mapping[str, tuple[float | None, float | None]], loss: str, f_scale: float | None,
            polish: bool = False) -> CandidateFit:
    """Search one candidate: scouts on at most ``SCOUT_POINTS`` values, finishes on at most
    ``FINISH_POINTS`` (every value with ``polish``), criteria on every value."""
    check_names(spec, list(held) + list(bounds))
    lo, hi = _bounds(spec, scales, bounds)
    varied = np.array([p not in held for p in spec.parameters])
    x0s = starts(spec, scales, BASE_STARTS + (int(varied.sum()) + 1) // 2, held)
    x_held = x0s[0].copy()
    for name, value in held.items():
        i = spec.parameters.index(name)
        if spec.kinds[i] != "order" and not value > 0:
            raise UserInputError(f"held value of {name} must be > 0, got {value!r}")
        x_held[i] = value if spec.kinds[i] == "order" else math.log(value)
    f = _Objective(spec, datasets, x_held, varied)
    m = sum(d.observation.n for d in datasets)
    vlo, vhi = lo[varied], hi[varied]
    k = int(varied.sum())
    if k == 0:
        r = f(np.zeros(0))
        return CandidateFit(spec, x_held, varied, r, np.zeros((r.size, 0)), np.zeros(0, int), 1, 1, 0, m)
    scouting = _Objective(spec, [_thinned(d) for d in datasets], x_held, varied)
    scouts = []
    for x0 in x0s:
        res = _solve(scouting, np.clip(x0[varied], vlo, vhi), vlo, vhi, SCOUT_TOL, SCOUT_NFEV * (k + 1), "linear", 1.0)
        if res is not None:
            scouts.append(res)
    f.nfev += scouting.nfev
    if not scouts:
        raise UserInputError(f"model {spec.label}: no start gives finite predictions for these data")
    scouts.sort(key=lambda r: r.cost)
    if loss != "linear" and f_scale is None:
        f_scale = max(1.4826 * float(np.median(np.abs(f(scouts[0].x)))), 1e-12)
    finishing = f if polish else _Objective(spec, [_thinned(d, FINISH_POINTS) for d in datasets], x_held, varied)
    finished = []
    for rank, sc in enumerate(scouts[:FINISHES]):
        if rank and np.allclose(sc.x, scouts[0].x, atol=0.02, rtol=0):
            break
        res = _solve(finishing, sc.x, vlo, vhi, FINISH_TOL, FINISH_NFEV * (k + 1), loss, f_scale or 1.0)
        if res is not None:
            finished.append(res)
    if finishing is not f:
        f.nfev += finishing.nfev
    best = min(finished or scouts[:1], key=lambda r: 0.5 * float(r.fun @ r.fun) if loss == "linear" else r.cost)
    out = _assessed(spec, f, best, x0s, varied, vlo, vhi, m, loss, f_scale)
    if finishing is f:  # finished on every value: its residuals say whether they are noise
        out = dataclasses.replace(out, white=bool(is_white(out.residual)))
    return out


def polish(c: CandidateFit, datasets: list[Dataset], scales: Scales, held: Mapping[str, float],
           bounds: Mapping[str, tuple[float | None, float | None]], loss: str, f_scale: float | None) -> CandidateFit:
    """A candidate searched on fewer values, finished again on every value of ``datasets``."""
    lo, hi = _bounds(c.spec, scales, bounds)
    f = _Objective(c.spec, datasets, c.x, c.varied)
    vlo, vhi = lo[c.varied], hi[c.varied]
    k = c.k
    if k == 0:
        return c
    res = _solve(f, np.clip(c.x[c.varied], vlo, vhi), vlo, vhi, FINISH_TOL, FINISH_NFEV * (k + 1), loss,
                 c.f_scale or f_scale or 1.0)
    if res is None:
        return c
    out = _assessed(c.spec, f, res, [None] * c.starts, c.varied, vlo, vhi, c.m, loss, c.f_scale or f_scale)
    return dataclasses.replace(out, nfev=out.nfev + c.nfev, rejected=_rejection(out), white=is_white(out.residual))


def _assessed(spec, f, best, x0s, varied, vlo, vhi, m, loss, f_scale) -> CandidateFit:
    """The candidate at an optimum: residuals and Jacobian on every value, the bounds reached."""
    width = vhi - vlo
    active = np.where(best.x - vlo <= 1e-6 * width, -1, np.where(vhi - best.x <= 1e-6 * width, 1, 0))
    x = f.full(best.x)
    r = f(best.x)
    J = f.jac(best.x)
    order = spec.swap(x)
    if order is not None and np.all(varied) and np.allclose(vlo[order], vlo) and np.allclose(vhi[order], vhi):
        # the same model with its two spring-pots named the other way round
        x, J, active = x[order], J[:, order], active[order]
    return CandidateFit(spec, x, varied, r, np.asarray(J), active, int(best.status), f.nfev, len(x0s), m,
                        None if best.status > 0 else "least squares did not converge within its budget",
                        None if loss == "linear" else f_scale)


def _thinned(d: Dataset, points: int = SCOUT_POINTS) -> Dataset:
    """The data set on at most ``points`` values, nearest to log-spaced abscissae (a history
    keeps its whole input and fits fewer of its responses)."""
    obs = d.observation
    keep = np.flatnonzero(obs.fitted[: obs.x.size] if obs.kind == "oscillation" else obs.fitted)
    if keep.size <= points:
        return d
    order = np.argsort(obs.x[keep], kind="stable")
    keep = keep[order]
    u = np.log(obs.x[keep]) if np.all(obs.x[keep] > 0) else obs.x[keep]
    grid = np.linspace(u[0], u[-1], points) if u[-1] > u[0] else u[:points]
    pick = keep[np.unique(np.clip(np.searchsorted(u, grid), 0, keep.size - 1))]
    if obs.kind == "history":
        fitted = np.zeros(obs.x.size, dtype=bool)
        fitted[pick] = True
        return Dataset(obs.fitting_only(fitted), d.weight, d.label)
    if obs.kind == "oscillation":
        n = obs.x.size
        fitted = np.concatenate([obs.fitted[:n][pick], obs.fitted[n:][pick]])
        return Dataset(Observation("oscillation", obs.x[pick], np.concatenate([obs.y[:n][pick], obs.y[n:][pick]]),
                                   fitted=fitted), d.weight, d.label)
    return Dataset(Observation(obs.kind, obs.x[pick], obs.y[pick], ramp_s=obs.ramp_s, fitted=obs.fitted[pick]),
                   d.weight, d.label)


@dataclass(frozen=True)
class _Solution:
    x: np.ndarray
    fun: np.ndarray
    jac: np.ndarray
    cost: float
    status: int


def _solve(f, x0, lo, hi, tol, max_nfev, loss, f_scale) -> _Solution | None:
    """A local least-squares solve in x within [lo, hi].

    The linear loss runs MINPACK's Levenberg–Marquardt (``method="lm"``, compiled and
    cheap per step) on z with x = lo + (hi − lo)/(1 + e^(−z)): the bounds hold smoothly
    and the problem is unbounded in z.  A robust loss needs SciPy's bounded ``trf`` in x.
    """
    try:
        if loss == "linear":
            width = hi - lo
            p0 = np.clip((x0 - lo) / width, 1e-9, 1 - 1e-9)
            z0 = np.log(p0 / (1 - p0))

            def x_of(z):
                return lo + width * expit(z)

            def fun(z):
                return f(x_of(z))

            def jac(z):
                e = expit(z)
                return f.jac(x_of(z)) * (width * e * (1.0 - e))

            res = least_squares(fun, z0, jac=jac if f.analytic else "2-point", method="lm", x_scale="jac",
                                ftol=tol, xtol=tol, gtol=tol, max_nfev=max_nfev)
            x = x_of(res.x)
            J = f.jac(x) if f.analytic else None
            return _Solution(x, res.fun, J, float(res.cost), int(res.status))
        res = least_squares(f, x0, jac=f.jac if f.analytic else "2-point", bounds=(lo, hi), method="trf",
                            x_scale="jac", ftol=tol, xtol=tol, gtol=tol, max_nfev=max_nfev, loss=loss,
                            f_scale=f_scale)
        return _Solution(res.x, res.fun, np.asarray(res.jac), float(res.cost), int(res.status))
    except (ValueError, UserInputError, FloatingPointError, ZeroDivisionError, OverflowError):
        return None


def _covariance(c: CandidateFit) -> tuple[np.ndarray, np.ndarray, bool]:
    """(cov over the free varied x, free mask, identifiable)."""
    free = c.active == 0
    J = c.jac[:, free]
    kf = int(free.sum())
    if kf == 0:
        return np.zeros((0, 0)), free, True
    norms = np.linalg.norm(J, axis=0)
    if c.m <= kf or np.any(norms == 0) or not np.all(np.isfinite(J)):
        return np.full((kf, kf), np.inf), free, False
    _, s, Vt = np.linalg.svd(np.linalg.qr(J / norms, mode="r"))
    if s[-1] <= s[0] * 1e-12:
        return np.full((kf, kf), np.inf), free, False
    cov = (c.rss / (c.m - kf)) * ((Vt.T / s**2) @ Vt) / np.outer(norms, norms)
    return cov, free, True


def _natural_errors(c: CandidateFit, cov: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Standard errors of the free varied parameters in their units (σ_p = p σ_lnp for positive p)."""
    xv = c.x[c.varied][free]
    kinds = np.array(c.spec.kinds)[c.varied][free]
    sd = np.sqrt(np.diag(cov)) if cov.size else np.zeros(0)
    return np.where(kinds == "order", sd, np.exp(xv) * sd)


def _rejection(c: CandidateFit) -> str | None:
    if c.rejected:
        return c.rejected
    cov, free, ok = _covariance(c)
    if not ok:
        return "Jacobian is singular: parameters not identifiable"
    names = np.array(c.spec.parameters)[c.varied][free]
    values = c.spec.to_values(c.x)
    errors = _natural_errors(c, cov, free)
    for name, err in zip(names, errors):
        if err > abs(values[name]):
            return f"standard error of {name} exceeds its value"
    return None


# --------------------------------------------------------------------------- driver
def fit_material(
    datasets: list[Dataset], model: str = "auto", elements: int | None = None, *,
    fix: Mapping[str, float] | None = None, bounds: Mapping[str, tuple[float | None, float | None]] | None = None,
    loss: str = "linear", f_scale: float | None = None, delta_bic: float = DELTA_BIC,
    stiffness_unit: str = "Pa", progress: ProgressCallback | None = None,
) -> MaterialFit:
    """Fit one model to one or more data sets (module docstring).

    Parameters
    ----------
    datasets : list of Dataset — creep, relaxation, oscillation or history data, with weights
    model : str — ``"auto"``, a family of :data:`porolube.rheology.springpots.FAMILIES`, or a
        chain form (``chain``, ``chain+spring``, …) with ``elements``
    elements : int, optional — chain elements (default 1)
    fix : mapping, optional — held parameters ``{"alpha": 0.5}`` (their units)
    bounds : mapping, optional — ``{"G": (1e3, None)}`` (their units)
    loss : str — ``linear`` or a robust loss (:data:`porolube.rheology.fitting.LOSSES`)
    f_scale : float, optional — the robust loss's residual scale (relative to the data)
    delta_bic : float — the parsimony margin of ``auto``
    stiffness_unit : str — the data's stiffness unit as text (Pa, N/m, N/m²) for units
    progress : callable, optional — ``progress(done, total, label)`` per candidate

    Returns
    -------
    MaterialFit

    Raises
    ------
    UserInputError — no data, an unknown model, loss or parameter, bad bounds or held values
    """
    if not datasets:
        raise UserInputError("give at least one data set to fit")
    if loss not in LOSSES:
        raise UserInputError(f"loss must be one of {', '.join(LOSSES)}, got {loss!r}")
    fix, bounds = dict(fix or {}), dict(bounds or {})
    specs = all_specs() if model == "auto" else [spec_named(model, elements)]
    if model == "auto":  # a held or bounded parameter limits auto to the models that have it
        named = set(fix) | set(bounds)
        specs = [s for s in specs if named <= set(s.parameters)]
        if not specs:
            raise UserInputError(f"no model has every parameter named ({', '.join(sorted(named))})")
    scales = scales_of(datasets)
    outliers = _outliers(datasets)
    specs.sort(key=lambda sp: len([p for p in sp.parameters if p not in fix]))  # stable: simplest first
    fits, white_k, skipped = [], math.inf, 0
    for i, spec in enumerate(specs):
        if progress is not None:
            progress(i, len(specs), spec.label)
        if len(specs) > 1 and len([p for p in spec.parameters if p not in fix]) >= white_k:
            skipped += 1
            continue
        fit = _search(spec, datasets, scales, fix, bounds, loss, f_scale)
        fit = dataclasses.replace(fit, rejected=_rejection(fit))
        if fit.rejected is None and fit.rms <= min((c.rms for c in fits), default=math.inf):
            # the best so far: finished on every value, so that its residuals say whether they are noise
            fit = polish(fit, datasets, scales, fix, bounds, loss, f_scale)
        fits.append(fit)
        if fit.rejected is None and fit.white:
            # its residuals are noise: no model of as many parameters or more can lower BIC by delta_bic
            white_k = min(white_k, fit.k)
    if progress is not None:
        progress(len(specs), len(specs), "done")
    chosen, selection = _choose(fits, delta_bic) if len(specs) > 1 else (fits[0], f"{fits[0].spec.label} given")
    polished = polish(chosen, datasets, scales, fix, bounds, loss, f_scale)
    if polished.rss <= chosen.rss:
        fits = [polished if c is chosen else c for c in fits]
        chosen = polished
    if skipped:
        selection += (f"; not tried: {skipped} with as many parameters as a model whose residuals are white, "
                      "or more")
    return _result(chosen, fits, selection, datasets, loss, chosen.f_scale, outliers, stiffness_unit)


def _outliers(datasets: list[Dataset]) -> tuple[tuple[int, Outlier], ...]:
    """Isolated outliers of each data set (not of histories, whose input may jump)."""
    out = []
    for i, d in enumerate(datasets):
        obs = d.observation
        if obs.kind == "history":
            continue
        if obs.kind == "oscillation":
            n = obs.x.size
            order = np.argsort(obs.x, kind="stable")
            for part in (slice(0, n), slice(n, 2 * n)):
                values = obs.y[part][order]
                out += [(i, Outlier(int(order[o.index]) + part.start, o.x, o.value, o.expected, o.sigmas))
                        for o in find_outliers(obs.x[order], values)]
        else:
            keep = np.flatnonzero(obs.fitted)
            out += [(i, Outlier(int(keep[o.index]), o.x, o.value, o.expected, o.sigmas))
                    for o in find_outliers(obs.x[keep], obs.y[keep])]
    return tuple(out)


def _choose(fits: list[CandidateFit], delta_bic: float) -> tuple[CandidateFit, str]:
    eligible = [c for c in fits if c.rejected is None] or list(fits)
    lowest = min(c.bic for c in eligible)
    near = [c for c in eligible if c.bic <= lowest + delta_bic]
    chosen = min(near, key=lambda c: (c.k, c.bic))
    best = min(eligible, key=lambda c: c.bic)
    why = (f"{chosen.spec.label} by BIC: the fewest parameters (k = {chosen.k}) within {delta_bic:g} of the lowest "
           f"BIC ({best.spec.label}), of {len(fits)} models")
    if not any(c.rejected is None for c in fits):
        why += "; every candidate was rejected, so the lowest BIC of all is shown"
    return chosen, why


def _result(c: CandidateFit, fits, selection, datasets, loss, f_scale, outliers, stiffness) -> MaterialFit:
    spec = c.spec
    values = spec.to_values(c.x)
    model = spec.build(values)
    cov, free, ok = _covariance(c)
    errors = _natural_errors(c, cov, free) if ok else np.full(int(free.sum()), np.nan)
    varied_names = [p for p, v in zip(spec.parameters, c.varied) if v]
    free_names = [p for p, f in zip(varied_names, free) if f]
    err_of = dict(zip(free_names, errors))
    flag_of = {p: {-1: "lower", 1: "upper"}.get(int(a)) for p, a in zip(varied_names, c.active)}
    params = []
    for p, kind, v in zip(spec.parameters, spec.kinds, c.varied):
        order = None
        if kind == "quasi":
            from porolube.rheology.springpots import FAMILIES

            order = FAMILIES[spec.name].order_of(p, values)
        params.append(FitParameter(p, values[p], kind_unit(kind, stiffness, order),
                                   _finite(err_of.get(p)) if v else None, flag_of.get(p) if v else None, bool(v)))
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.sqrt(np.diag(cov)) if cov.size else np.zeros(0)
        corr = cov / np.outer(d, d) if d.size else np.zeros((0, 0))
    predictions, rel = [], []
    for ds in datasets:
        obs = ds.observation
        pred = obs.predict(model)
        predictions.append(pred)
        y, p = obs.y[obs.fitted], pred[obs.fitted]
        rel.append(float(np.sqrt(np.mean(((p - y) / (y if ds.relative else np.max(np.abs(y)))) ** 2))))
    # the objective's RMS without the data sets' weights (relative to the data); with a robust loss
    # each residual counts with its weight ρ′((r/f)²), as the fit counted it
    unweighted = np.concatenate([ds.factors * (pred[ds.observation.fitted] - ds.observation.y[ds.observation.fitted])
                                 for ds, pred in zip(datasets, predictions)])
    if loss != "linear" and f_scale:
        unweighted = unweighted * np.sqrt(LOSSES[loss]((c.residual / f_scale) ** 2))
    rms = float(np.sqrt(np.mean(unweighted**2)))
    warnings = []
    if c.active.size and np.any(c.active != 0):
        warnings.append("at a bound (held for the standard errors): "
                        + ", ".join(p for p, a in zip(varied_names, c.active) if a != 0))
    if not ok:
        warnings.append("Jacobian is singular at the optimum: standard errors are unavailable")
    if c.rejected:
        warnings.append(f"the chosen model was itself rejected: {c.rejected}")
    if rms > RMS_TOLERANCE and not is_white(c.residual):
        warnings.append(f"the residuals are systematic (RMS {rms:.3g}, not white): a richer model may fit better")
    success, message = c.status > 0, "fit converged"
    if not success:
        message = f"least squares did not converge (status {c.status})"
    if rms > RMS_LIMIT:
        success = False
        message = (f"the model does not represent the data: RMS residual {rms:.3g} (relative to the data) exceeds "
                   f"the limit {RMS_LIMIT:g} (docs/fitting.md)")
    if outliers and loss == "linear":
        shown = "; ".join(o.describe("x", "", "value") for _, o in outliers[:3])
        said = (f"{len(outliers)} isolated outlier{'s pull' if len(outliers) > 1 else ' pulls'} the least-squares fit "
                f"({shown}): check the data, drop {'them' if len(outliers) > 1 else 'it'}, or fit with --robust")
        message = f"{message}; {said}" if not success else said
        success = False
    return MaterialFit(bool(success), message, spec, model, tuple(params), corr, tuple(free_names), tuple(datasets),
                       tuple(predictions), rms, tuple(rel), tuple(fits), selection, loss,
                       None if loss == "linear" else f_scale, tuple(outliers),
                       int(sum(f.nfev for f in fits)), int(sum(f.starts for f in fits)), tuple(warnings))
