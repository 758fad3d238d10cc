"""Least-squares fits of fractional Kelvin–Voigt chains to creep compliance (SPEC §8).

A chain of N elements in series has the creep compliance

    C(t) = Σ_n (1/K_n) [1 − E_αn(−(t/ν_n)^αn)].

:func:`fit_chain` fits K_n (N/m), ν_n (s) and α_n to sampled C(t): bounded
parameters, any of them fixable (lmfit-style :class:`Parameter` records); a
deterministic initialisation from the model-free retardation spectrum and a
small deterministic multi-start; with ``n="auto"``, N chosen by BIC with a
parsimony rule.  docs/theory.md ("Fitting") states the objective, weighting,
initialisation, selection rule and standard errors.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np
from numpy.typing import ArrayLike
from scipy.optimize import least_squares

from porolube.errors import UserInputError
from porolube.rheology.mittag_leffler import mittag_leffler
from porolube.rheology.models import Chain, FractionalKelvinVoigt
from porolube.rheology.parameters import KINDS as _KINDS, UNITS as _UNITS, Parameter, Parameters, _parse_name, chain_params  # noqa: F401 (chain_params: public here too)
from porolube.rheology.spectrum import RetardationSpectrum, retardation_spectrum

#: Largest N tried by ``n="auto"``.
MAX_ELEMENTS = 4
#: A larger N must lower BIC by more than this to be chosen (parsimony rule).
DELTA_BIC = 10.0
#: An added element with less than this share of the long-time compliance is degenerate.
MIN_COMPLIANCE_SHARE = 0.01
#: A fit whose weighted RMS residual exceeds this fraction of max C does not represent the data.
RMS_TOLERANCE = 0.02
#: Default lower bound of α (α → 0 is a spring-pot that never creeps).
ALPHA_MIN = 0.1
_ALPHA_STEP = 1e-7  # one-sided difference for ∂G/∂α; E_α is accurate to ~1e-15
# multi-start budgets (residual evaluations): a short loose search per start, a
# second one for the best if unfinished, then a tight polish of the chosen N
_SCOUT_TOL, _SCOUT_NFEV = 1e-6, (12, 40)
_POLISH_TOL, _POLISH_NFEV = 1e-9, 300
_NOT_CONVERGED = "least squares did not converge within its budget"

ProgressCallback = Callable[[int, int, str], None]


# --------------------------------------------------------------------------- kernels
def log_time_weights(t: ArrayLike) -> np.ndarray:
    """Weights w_i (-) ∝ the cell of ln t each sample at ``t`` (s, increasing) represents.

    A sample owns the log-time cell between the midpoints to its neighbours; an
    end sample a cell as wide as its one gap, so log-spaced samples get equal
    weights.  t = 0 gets 0.  Σ w_i = the number of samples with t > 0.

    References
    ----------
    docs/theory.md, "Fitting: objective and weighting".
    """
    t = np.asarray(t, dtype=float)
    w = np.zeros_like(t)
    positive = t > 0
    u = np.log(t[positive])
    if u.size < 2:
        w[positive] = 1.0
        return w
    gaps = np.diff(u)
    cell = np.concatenate([[gaps[0]], 0.5 * (gaps[:-1] + gaps[1:]), [gaps[-1]]])
    w[positive] = cell * (u.size / cell.sum())
    return w


def element_shape(t: np.ndarray, nu: float, alpha: float) -> np.ndarray:
    """Shape G = K·C_n = 1 − E_α(−(t/ν)^α) of one element (-); ``t``, ``nu`` in s."""
    return FractionalKelvinVoigt(1.0, nu, alpha).compliance(t)


def element_shape_derivatives(
    t: np.ndarray, nu: float, alpha: float, G: np.ndarray, *, alpha_max: float = 1.0, d_alpha: bool = True
) -> tuple[np.ndarray, np.ndarray | None]:
    """∂G/∂ln ν and ∂G/∂α of one element's shape G = 1 − E_α(−x), x = (t/ν)^α.

    ∂G/∂ln ν = −x E_{α,α}(−x) exactly, since G depends on t/ν only and
    dG/d ln t = x E_{α,α}(−x).  ∂G/∂α is a one-sided difference of step 1e-7
    (backward where α + 1e-7 would pass ``alpha_max``), good to ~1e-7 relative.

    Parameters
    ----------
    t : ndarray — times (s), ≥ 0;  nu : float — time constant ν (s);  alpha : float — 0 < α ≤ 1
    G : ndarray — :func:`element_shape` at (t, ν, α)
    alpha_max : float — the largest α the difference may step to;  d_alpha : bool — compute ∂G/∂α

    Returns
    -------
    (dG_dlnnu, dG_dalpha) — dimensionless, shaped like ``t``; the second ``None`` unless ``d_alpha``.

    References
    ----------
    SPEC §8; d/dt E_α(−λt^α) = −λ t^(α−1) E_{α,α}(−λt^α) (I. Podlubny,
    Fractional Differential Equations, 1999, eq. 1.83).
    """
    x = (t / nu) ** alpha
    dG_dlnnu = -x * (np.exp(-x) if alpha == 1.0 else mittag_leffler(-x, alpha, alpha))
    if not d_alpha:
        return dG_dlnnu, None
    h = _ALPHA_STEP if alpha + _ALPHA_STEP <= alpha_max else -_ALPHA_STEP
    return dG_dlnnu, (element_shape(t, nu, alpha + h) - G) / h


# --------------------------------------------------------------------------- records
def _finite(x) -> float | None:
    return float(x) if x is not None and np.isfinite(x) else None


@dataclass(frozen=True)
class Criterion:
    """Information criteria of the best fit found with ``n_elements`` elements.

    Attributes
    ----------
    n_elements : int
    n_params : int — number of varied parameters k
    rss : float — Σ w_i r_i² of the relative residuals r_i = (C_model − C_i)/max C (-)
    aic, aicc, bic : float — m ln(rss/m) + 2k;  AIC + 2k(k+1)/(m−k−1);  m ln(rss/m) + k ln m
    rms_residual : float — √(rss/m), a fraction of max C (-)
    chain : Chain — the fitted chain, sorted by ν
    rejected : str or None — why this N is degenerate and never chosen
    nfev : int — residual evaluations spent on this N
    """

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

    def to_dict(self) -> dict:
        keys = ("rss", "aic", "aicc", "bic", "rms_residual")
        return {"n_elements": self.n_elements, "n_params": self.n_params,
                **{k: _finite(getattr(self, k)) for k in keys}, "rejected": self.rejected}


def _frozen(values) -> np.ndarray:
    arr = np.array(values, dtype=float, copy=True)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class ChainFit:
    """The result of :func:`fit_chain`; ``print(fit)`` shows its report.

    Attributes
    ----------
    success : bool — converged, and the chain represents the data
    message : str — one line saying so, or why not
    chain : Chain — fitted elements, sorted by ν
    params : Parameters — fitted values, bounds, ``vary`` and ``stderr``
    correlation : ndarray — correlation matrix (-) of the varied parameters, in
        the order of ``correlation_names``
    correlation_names : tuple of str
    time_s, compliance_m_per_N : ndarray — the data (s, m/N)
    weights : ndarray — log-time weights w_i (-)
    residuals : ndarray — C − C_model at the samples (m/N)
    rms_residual : float — weighted RMS of (C − C_model)/max C (-)
    criteria : tuple of Criterion — one per N tried
    selection : str — how N was chosen
    nfev, starts : int — residual evaluations and local searches over all N
    warnings : tuple of str
    """

    success: bool
    message: str
    chain: Chain
    params: Parameters
    correlation: np.ndarray
    correlation_names: tuple[str, ...]
    time_s: np.ndarray
    compliance_m_per_N: np.ndarray
    weights: np.ndarray
    residuals: np.ndarray
    rms_residual: float
    criteria: tuple[Criterion, ...]
    selection: str
    nfev: int
    starts: int
    warnings: tuple[str, ...] = ()

    @property
    def n_elements(self) -> int:
        return len(self.chain)

    @property
    def stderr(self) -> dict[str, float | None]:
        """Standard errors by parameter name (the parameter's unit; ``None`` if held)."""
        return {p.name: p.stderr for p in self.params}

    def to_dict(self) -> dict:
        """A JSON-ready record; elements sorted by ν, ``None`` for unavailable errors."""
        rows: dict[int, dict[str, Parameter]] = {}
        for p in self.params:
            rows.setdefault(p.element, {})[p.kind] = p
        elements = [
            {
                "K_f_N_per_m": r["K"].value, "nu_s": r["nu"].value, "alpha": r["alpha"].value,
                "K_f_stderr_N_per_m": _finite(r["K"].stderr), "nu_stderr_s": _finite(r["nu"].stderr),
                "alpha_stderr": _finite(r["alpha"].stderr),
            }
            for r in sorted(rows.values(), key=lambda r: r["nu"].value)
        ]
        return {
            "success": bool(self.success), "message": self.message, "n_elements": self.n_elements,
            "elements": elements, "static_stiffness_N_per_m": float(self.chain.static_stiffness),
            "rms_residual": float(self.rms_residual), "criteria": [c.to_dict() for c in self.criteria],
            "selection": self.selection, "nfev": int(self.nfev), "starts": int(self.starts),
            "n_samples": int(self.time_s.size), "warnings": list(self.warnings),
        }

    def report(self, min_correlation: float = 0.1) -> str:
        """An lmfit-style text report; correlations below ``min_correlation`` are left out."""
        lines = [
            "[[Fit of a fractional Kelvin-Voigt chain]]",
            f"    success          = {self.success}",
            f"    message          = {self.message}",
            f"    elements         = {self.n_elements}  ({self.selection})",
            f"    data points      = {self.time_s.size}  (log-time weights, residuals relative to max C)",
            f"    function evals   = {self.nfev}  (starts = {self.starts})",
            f"    rms residual     = {100 * self.rms_residual:.3g} % of max C",
            f"    static stiffness = {self.chain.static_stiffness:.6g} N/m",
            "[[Criteria]]",
            "    N  k        rss          AIC         AICc          BIC  note",
        ]
        for c in self.criteria:
            note = "chosen" if c.n_elements == self.n_elements else (c.rejected or "")
            lines.append(f"    {c.n_elements}  {c.n_params:<2d} {c.rss:11.4e} {c.aic:12.2f} "
                         f"{c.aicc:12.2f} {c.bic:12.2f}  {note}")
        lines.append("[[Variables]]")
        for p in self.params:
            head = f"    {p.name + ':':<10s} {p.value:12.6g} {_UNITS[p.kind]:<3s}"
            if not p.vary:
                lines.append(f"{head}  (fixed)")
            elif _finite(p.stderr) is None:
                lines.append(f"{head}  +/- (unavailable)  [{p.min:.3g}, {p.max:.3g}]")
            else:
                lines.append(f"{head}  +/- {p.stderr:.3g} ({100 * p.stderr / abs(p.value):.2f} %)"
                             f"  [{p.min:.3g}, {p.max:.3g}]")
        names, pairs = self.correlation_names, []
        for a in range(len(names)):
            for b in range(a + 1, len(names)):
                r = self.correlation[a, b]
                if np.isfinite(r) and abs(r) >= min_correlation:
                    pairs.append((abs(r), f"    C({names[a]}, {names[b]}) = {r:+.4f}"))
        if pairs:
            lines.append(f"[[Correlations]] (unreported correlations are < {min_correlation:.3f})")
            lines.extend(text for _, text in sorted(pairs, reverse=True))
        if self.warnings:
            lines.append("[[Warnings]]")
            lines.extend(f"    {w}" for w in self.warnings)
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.report()


# --------------------------------------------------------------------------- the problem
@dataclass(frozen=True, eq=False)
class _Problem:
    """Data, weights and resolved bounds for one N.  Arrays of shape (n, 3) hold
    (K, ν, α) per element; the optimiser's x holds the varied ones as (ln K, ln ν, α)."""

    t: np.ndarray  # sample times > 0 (s)
    C: np.ndarray  # compliance (m/N)
    sqrt_w: np.ndarray
    scale: float  # max C (m/N)
    n: int
    lower: np.ndarray
    upper: np.ndarray
    fixed: np.ndarray  # held values, NaN where varied
    vary: np.ndarray  # bool

    @staticmethod
    def _logs(a: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore"):
            return np.column_stack([np.log(a[:, 0]), np.log(a[:, 1]), a[:, 2]])

    def to_x(self, theta: np.ndarray) -> np.ndarray:
        return self._logs(theta)[self.vary]

    def to_theta(self, x: np.ndarray) -> np.ndarray:
        z = np.zeros(self.vary.shape)
        z[self.vary] = x
        theta = np.column_stack([np.exp(z[:, 0]), np.exp(z[:, 1]), z[:, 2]])
        return np.where(self.vary, theta, self.fixed)

    def x_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self._logs(self.lower)[self.vary], self._logs(self.upper)[self.vary]

    def shapes(self, theta: np.ndarray) -> list[np.ndarray]:
        return [element_shape(self.t, nu, alpha) for _, nu, alpha in theta]

    def residual(self, theta: np.ndarray, G: list[np.ndarray]) -> np.ndarray:
        """r = √w (C_model − C)/max C (-)."""
        model = sum(g / K for g, K in zip(G, theta[:, 0]))
        return self.sqrt_w * (model - self.C) / self.scale

    def jacobian(self, theta: np.ndarray, G: list[np.ndarray]) -> np.ndarray:
        """∂r/∂x, x = (ln K, ln ν, α) of the varied parameters."""
        cols = []
        for i, ((K, nu, alpha), g) in enumerate(zip(theta, G)):
            g_nu = g_alpha = None
            if self.vary[i, 1] or self.vary[i, 2]:
                g_nu, g_alpha = element_shape_derivatives(
                    self.t, nu, alpha, g, alpha_max=self.upper[i, 2], d_alpha=bool(self.vary[i, 2])
                )
            # ∂C/∂ln K = −G/K, ∂C/∂ln ν = (∂G/∂ln ν)/K, ∂C/∂α = (∂G/∂α)/K
            cols += [c / K for c, v in zip((-g, g_nu, g_alpha), self.vary[i]) if v]
        if not cols:
            return np.zeros((self.t.size, 0))
        return (self.sqrt_w / self.scale)[:, None] * np.column_stack(cols)


class _Cached:
    """least_squares asks for J(x) right after f(x) at the same x: reuse the shapes."""

    def __init__(self, problem: _Problem):
        self.problem, self._x, self._G, self.nfev = problem, None, None, 0

    def _shapes(self, x):
        if self._x is None or not np.array_equal(x, self._x):
            self._G, self._x = self.problem.shapes(self.problem.to_theta(x)), np.array(x, copy=True)
        return self._G

    def fun(self, x):
        self.nfev += 1
        return self.problem.residual(self.problem.to_theta(x), self._shapes(x))

    def jac(self, x):
        return self.problem.jacobian(self.problem.to_theta(x), self._shapes(x))


def _resolve(params: Parameters, n: int, t_pos: np.ndarray, scale: float) -> tuple[np.ndarray, ...]:
    """Bounds, held values, vary flags and given start values, shape (n, 3) each."""
    lower = np.tile([0.01 / scale, t_pos[0] / 100.0, ALPHA_MIN], (n, 1))
    upper = np.tile([1e6 / scale, t_pos[-1] * 100.0, 1.0], (n, 1))
    fixed, given = np.full((n, 3), np.nan), np.full((n, 3), np.nan)
    vary = np.ones((n, 3), dtype=bool)
    for p in params:
        kind, i = _parse_name(p.name)
        if i > n:
            raise UserInputError(f"parameter {p.name} names element {i} but the chain has {n}")
        i, j = i - 1, _KINDS.index(kind)
        lo = lower[i, j] if p.min is None else float(p.min)
        hi = upper[i, j] if p.max is None else float(p.max)
        if not (0 < lo < hi <= 1 if kind == "alpha" else 0 <= lo < hi):
            allowed = "0 < min < max <= 1" if kind == "alpha" else "0 <= min < max"
            raise UserInputError(f"bounds of {p.name} must satisfy {allowed}, got min={lo!r}, max={hi!r}")
        lower[i, j], upper[i, j] = lo, hi
        if p.value is None:
            if not p.vary:
                raise UserInputError(f"fixed parameter {p.name} needs a value")
            continue
        v = float(p.value)
        if not (np.isfinite(v) and (0 < v <= 1 if kind == "alpha" else v > 0)) or (p.vary and not lo <= v <= hi):
            allowed = "(0, 1]" if kind == "alpha" else "(0, inf)"
            raise UserInputError(f"value of {p.name} must lie in {allowed} and within its bounds, got {v!r}")
        given[i, j] = v
        if not p.vary:
            vary[i, j], fixed[i, j] = False, v
    return lower, upper, fixed, vary, given


# --------------------------------------------------------------------------- initialisation
def _least_variance(u: np.ndarray, m: np.ndarray, n: int) -> list[np.ndarray]:
    """Split sorted points u with masses m into n contiguous groups of least total
    mass-weighted variance (exact dynamic programme, O(n P²))."""
    P = u.size
    cm, cu, cu2 = (np.concatenate([[0.0], np.cumsum(a)]) for a in (m, m * u, m * u * u))
    best = np.full((n + 1, P + 1), np.inf)
    cut = np.zeros((n + 1, P + 1), dtype=int)
    best[0, 0] = 0.0
    for g in range(1, n + 1):
        for b in range(g, P + 1):
            a = np.arange(g - 1, b)  # group g holds points a … b−1
            mass = cm[b] - cm[a]
            with np.errstate(invalid="ignore", divide="ignore"):
                spread = np.where(mass > 0, (cu2[b] - cu2[a]) - (cu[b] - cu[a]) ** 2 / mass, 0.0)
            c = best[g - 1, a] + spread
            cut[g, b] = a[np.argmin(c)]
            best[g, b] = c.min()
    groups, b = [], P
    for g in range(n, 0, -1):
        groups.append(np.arange(cut[g, b], b))
        b = cut[g, b]
    return groups[::-1]


def _equal_mass(u: np.ndarray, m: np.ndarray, n: int) -> list[np.ndarray]:
    """Split sorted points u with masses m into n contiguous groups of about equal mass."""
    label = np.minimum(((np.cumsum(m) - 0.5 * m) / m.sum() * n).astype(int), n - 1)
    return [np.flatnonzero(label == g) for g in range(n) if np.any(label == g)]


def spectrum_seeds(spectrum: RetardationSpectrum, n: int, method: str = "variance") -> np.ndarray:
    """Deterministic (K, ν, α) seeds of an n-element chain from a retardation spectrum.

    The compliance of the spectrum's lines is grouped into n contiguous clusters
    along ln τ, of least within-cluster variance (``"variance"``) or of equal
    compliance (``"mass"``).  A cluster of compliance J gives K = 1/J,
    ν = exp(mean ln τ) and α from the spread of ln τ, inverting
    var(ln τ) = π²(1/α² − 1)/3, the variance of the Cole–Cole retardation
    spectrum of one fractional element (clipped to 0.3 ≤ α ≤ 1).  If the
    spectrum has fewer lines than n, the heaviest cluster is split.

    Parameters
    ----------
    spectrum : RetardationSpectrum — τ_j (s), J_j (m/N)
    n : int — number of elements
    method : ``"variance"`` or ``"mass"``

    Returns
    -------
    ndarray — shape (n, 3): K (N/m), ν (s), α; sorted by ν.

    References
    ----------
    K. S. Cole and R. H. Cole, J. Chem. Phys. 9 (1941) 341; docs/theory.md, "Fitting".
    """
    active = spectrum.J > 0
    u, m = np.log(spectrum.tau[active]), spectrum.J[active]
    split = _least_variance if method == "variance" else _equal_mass
    clusters = []
    for g in split(u, m, min(n, u.size)):
        mass = m[g].sum()
        mean = (m[g] * u[g]).sum() / mass
        clusters.append((mass, mean, (m[g] * (u[g] - mean) ** 2).sum() / mass))
    while len(clusters) < n:
        k = int(np.argmax([c[0] for c in clusters]))
        mass, mean, var = clusters.pop(k)
        clusters[k:k] = [(mass / 2, mean - 1.15, var), (mass / 2, mean + 1.15, var)]  # ν ÷× √10
    seeds = np.array([(1 / mass, np.exp(mean), 1 / np.sqrt(1 + 3 * var / np.pi**2)) for mass, mean, var in clusters])
    seeds[:, 2] = np.clip(seeds[:, 2], 0.3, 1.0)
    return seeds[np.argsort(seeds[:, 1])]


def _starts(spectrum: RetardationSpectrum, n: int, given: np.ndarray) -> list[np.ndarray]:
    """Multi-start set of an n-element fit: both clusterings with α from the
    spread and, for n ≤ 2, the variance clustering with α = 1 and with α = 0.6;
    given start values replace the seeds; near-duplicates (5 % in K and ν, 0.01
    in α) are dropped.  (Larger n also start from the split (n−1)-element fit.)"""
    variance, mass = spectrum_seeds(spectrum, n, "variance"), spectrum_seeds(spectrum, n, "mass")
    candidates = [variance, mass]
    for alpha in (1.0, 0.6) if n <= 2 else ():
        candidates.append(np.column_stack([variance[:, :2], np.full(n, alpha)]))
    kept: list[np.ndarray] = []
    for s in (np.where(np.isfinite(given), given, c) for c in candidates):
        if not any(np.all(np.abs(np.log(s[:, :2] / k[:, :2])) < 0.05) and np.all(np.abs(s[:, 2] - k[:, 2]) < 0.01)
                   for k in kept):
            kept.append(s)
    return kept


def _split_start(previous: np.ndarray, given: np.ndarray) -> np.ndarray:
    """An (n+1)-element start from the n-element fit: its most compliant element
    splits in two, ν ÷× 3, each with half its compliance."""
    i = int(np.argmin(previous[:, 0]))
    K, nu, alpha = previous[i]
    rows = np.vstack([np.delete(previous, i, axis=0), [2 * K, nu / 3, alpha], [2 * K, 3 * nu, alpha]])
    return np.where(np.isfinite(given), given, rows[np.argsort(rows[:, 1])])


# --------------------------------------------------------------------------- one N
@dataclass(frozen=True, eq=False)
class _LocalFit:
    theta: np.ndarray  # (n, 3): K (N/m), ν (s), α
    cost: float  # ½ Σ r²
    J: np.ndarray  # ∂r/∂x at theta
    status: int  # least_squares status; 0 = budget spent
    nfev: int
    starts: int


def _least_squares(problem: _Problem, x0: np.ndarray, tol: float, max_nfev: int):
    cached = _Cached(problem)
    if x0.size == 0:
        return x0, 0.5 * float(np.sum(cached.fun(x0) ** 2)), 1, 1
    res = least_squares(cached.fun, x0, jac=cached.jac, bounds=problem.x_bounds(), method="trf",
                        x_scale="jac", ftol=tol, xtol=tol, gtol=tol, max_nfev=max_nfev)
    return res.x, float(res.cost), int(res.status), cached.nfev


def _local_fit(problem: _Problem, x, cost, status, nfev, starts) -> _LocalFit:
    theta = problem.to_theta(x)
    return _LocalFit(theta, cost, problem.jacobian(theta, problem.shapes(theta)), status, nfev, starts)


def _search(problem: _Problem, starts: list[np.ndarray], tick: Callable[[], None]) -> _LocalFit:
    """A raced multi-start: a short loose search from every start, and a longer
    one from the best if it has not converged."""
    lo, hi = problem.x_bounds()
    runs, nfev = [], 0
    for theta0 in starts:
        x0 = np.clip(problem.to_x(np.where(problem.vary, theta0, problem.fixed)), lo, hi)
        x, cost, status, used = _least_squares(problem, x0, _SCOUT_TOL, _SCOUT_NFEV[0])
        runs.append((cost, x, status))
        nfev += used
        tick()
    cost, x, status = min(runs, key=lambda r: r[0])
    if status == 0:
        x, cost, status, used = _least_squares(problem, x, _SCOUT_TOL, _SCOUT_NFEV[1])
        nfev += used
    return _local_fit(problem, x, cost, status, nfev, len(starts))


def _polish(problem: _Problem, found: _LocalFit) -> _LocalFit:
    x, cost, status, used = _least_squares(problem, problem.to_x(found.theta), _POLISH_TOL, _POLISH_NFEV)
    return _local_fit(problem, x, cost, status, found.nfev + used, found.starts)


def _covariance(problem: _Problem, fit: _LocalFit, m: int) -> np.ndarray:
    """s²(JᵀJ)⁻¹ of the varied parameters in natural units, s² = 2·cost/(m − k);
    all ``inf`` when JᵀJ is singular."""
    k = fit.J.shape[1]
    if k == 0:
        return np.zeros((0, 0))
    # ∂r/∂K = (∂r/∂ln K)/K and ∂r/∂ν = (∂r/∂ln ν)/ν
    J = fit.J / np.column_stack([fit.theta[:, 0], fit.theta[:, 1], np.ones(problem.n)])[problem.vary]
    norms = np.linalg.norm(J, axis=0)
    if m <= k or np.any(norms == 0):
        return np.full((k, k), np.inf)
    # scale the columns first: K ~ 1e7 N/m and α ~ 1 are many decades apart
    _, s, Vt = np.linalg.svd(J / norms, full_matrices=False)
    if s[-1] <= s[0] * 1e-12:
        return np.full((k, k), np.inf)
    return (2.0 * fit.cost / (m - k)) * ((Vt.T / s**2) @ Vt) / np.outer(norms, norms)


def _degenerate(theta: np.ndarray, sigma: np.ndarray, vary: np.ndarray, t_pos: np.ndarray) -> str | None:
    """Why a fit with an added element has one the data do not support, or ``None``."""
    share = (1.0 / theta[:, 0]) / np.sum(1.0 / theta[:, 0])
    for i, nu in enumerate(theta[:, 1]):
        if not t_pos[0] <= nu <= t_pos[-1]:
            return f"element with nu = {nu:.3g} s lies outside the data ({t_pos[0]:.3g} to {t_pos[-1]:.3g} s)"
        if share[i] < MIN_COMPLIANCE_SHARE:
            return f"element with nu = {nu:.3g} s carries only {100 * share[i]:.2g} % of the compliance"
    rel = np.where(vary, sigma / np.abs(theta), 0.0)
    if not np.all(np.isfinite(rel)):
        return "Jacobian is singular: parameters not identifiable"
    i, j = np.unravel_index(np.argmax(rel), rel.shape)
    if rel[i, j] > 1.0:
        return f"standard error of {_KINDS[j]} of the element with nu = {theta[i, 1]:.3g} s exceeds its value"
    return None


def _assess(problem: _Problem, fit: _LocalFit, m: int, added: bool) -> tuple[np.ndarray, np.ndarray, Criterion]:
    """Covariance, standard errors (n, 3) and criteria of one N; ``added``: test degeneracy."""
    cov = _covariance(problem, fit, m)
    sigma = np.zeros((problem.n, 3))
    sigma[problem.vary] = np.sqrt(np.diag(cov))
    k = int(problem.vary.sum())
    rss = max(2.0 * fit.cost, np.finfo(float).tiny)
    aic = m * np.log(rss / m) + 2 * k
    aicc = aic + (2 * k * (k + 1) / (m - k - 1) if m - k - 1 > 0 else np.inf)
    bic = m * np.log(rss / m) + k * np.log(m)
    rejected = _degenerate(fit.theta, sigma, problem.vary, problem.t) if added else None
    if rejected is None and fit.status <= 0:
        rejected = _NOT_CONVERGED
    chain = Chain(FractionalKelvinVoigt(*row) for row in fit.theta).sorted()
    return cov, sigma, Criterion(problem.n, k, rss, aic, aicc, bic, float(np.sqrt(rss / m)), chain, rejected, fit.nfev)


def _monotone_drop(C: np.ndarray, scale: float) -> tuple[float, int]:
    """Largest fall of the 5-point running median below its running maximum (a
    fraction of max C), and where; the median keeps noise from counting."""
    pad = np.concatenate([[C[0], C[0]], C, [C[-1], C[-1]]])
    med = np.median(np.lib.stride_tricks.sliding_window_view(pad, 5), axis=1)
    fall = np.maximum.accumulate(med) - med
    i = int(np.argmax(fall))
    return float(fall[i] / scale), i


# --------------------------------------------------------------------------- driver
def _check_data(t: ArrayLike, C: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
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
    return t, C


def _element_counts(n, params: Parameters, max_elements: int) -> list[int]:
    if isinstance(max_elements, bool) or int(max_elements) != max_elements or not 1 <= max_elements <= 8:
        raise UserInputError(f"max_elements must be an integer in 1..8, got {max_elements!r}")
    if isinstance(n, str) and n == "auto":
        if params.n_elements > max_elements:
            raise UserInputError(f"parameters name element {params.n_elements} > max_elements = {max_elements}")
        # naming element k says the chain has at least k elements
        return list(range(max(1, params.n_elements), int(max_elements) + 1))
    if isinstance(n, (int, np.integer)) and not isinstance(n, bool) and n >= 1:
        return [int(n)]
    raise UserInputError(f"n must be 'auto' or an integer >= 1, got {n!r}")


def fit_chain(t: ArrayLike, C: ArrayLike, n: int | str = "auto", *, params: Parameters | None = None,
              fix: Mapping[str, float] | None = None, max_elements: int = MAX_ELEMENTS,
              delta_bic: float = DELTA_BIC, rms_tolerance: float = RMS_TOLERANCE,
              progress: ProgressCallback | None = None) -> ChainFit:
    """Fit a fractional Kelvin–Voigt chain to a sampled creep compliance.

    Parameters
    ----------
    t : array_like — strictly increasing sample times (s), ≥ 0
    C : array_like — creep compliance C(t) (m/N); noise may make early samples negative
    n : int or ``"auto"`` — number of elements, or choose 1…``max_elements`` by BIC
    params : Parameters, optional — start values, bounds and ``vary`` flags (see
        :func:`chain_params`); parameters not named take the defaults
    fix : mapping, optional — shorthand to hold parameters, e.g. ``{"alpha_1": 1.0}``
    max_elements : int — largest N tried by ``"auto"``
    delta_bic : float — a larger N must lower BIC by more than this to be chosen
    rms_tolerance : float — largest weighted RMS residual (fraction of max C) of a
        fit that represents the data
    progress : callable, optional — ``progress(done, total, label)`` after each start

    Returns
    -------
    ChainFit — ``success`` False, with the reason in ``message``, when the
    optimiser did not converge or the chain cannot represent the data.

    Raises
    ------
    UserInputError — bad data, parameter names, bounds or values

    References
    ----------
    SPEC §8; docs/theory.md, "Fitting".
    """
    t, C = _check_data(t, C)
    params = params if params is not None else Parameters()
    for name, value in (fix or {}).items():
        params = params.set(name, value=float(value), vary=False)
    counts = _element_counts(n, params, max_elements)

    weights = log_time_weights(t)
    positive = t > 0
    t_pos, scale, m = t[positive], float(np.max(C)), int(np.count_nonzero(positive))
    spectrum = retardation_spectrum(t, C, weights=np.sqrt(weights))
    plans, total = {}, 0
    for k in counts:
        lower, upper, fixed, vary, given = _resolve(params, k, t_pos, scale)
        problem = _Problem(t_pos, C[positive], np.sqrt(weights[positive]), scale, k, lower, upper, fixed, vary)
        plans[k] = (problem, _starts(spectrum, k, given), given)
        total += len(plans[k][1]) + (k > counts[0])
    counter = iter(range(1, total + 1))

    def tick(label: str) -> Callable[[], None]:
        return lambda: progress(next(counter), total, label) if progress is not None else None

    # The N not chosen keep the criteria of the multi-start search, unpolished: BIC
    # needs the cost to ~1e-3 only, and degenerate fits crawl along flat valleys.
    found: dict[int, tuple[_LocalFit, Criterion]] = {}
    best_bic, stopped, previous = np.inf, None, None
    for k in counts:
        problem, starts, given = plans[k]
        if previous is not None:
            starts = [_split_start(previous, given), *starts]
        local = _search(problem, starts, tick(f"N = {k}"))
        crit = _assess(problem, local, m, added=k > counts[0])[2]
        if local.status == 0 and crit.rejected == _NOT_CONVERGED:
            local = _polish(problem, local)  # a slow but sound valley: follow it to the end
            crit = _assess(problem, local, m, added=k > counts[0])[2]
        found[k], previous = (local, crit), local.theta
        if k > counts[0] and (crit.rejected is not None or crit.bic >= best_bic - delta_bic):
            # a larger N would need a bigger drop still, from elements the data do not support
            stopped = k
            break
        best_bic = min(best_bic, crit.bic)

    eligible = [c for _, c in found.values() if c.rejected is None] or [found[counts[0]][1]]
    lowest = min(c.bic for c in eligible)
    chosen = min(c.n_elements for c in eligible if c.bic <= lowest + delta_bic)
    if isinstance(n, str):
        selection = (f"N = {chosen} by BIC: the smallest N within {delta_bic:g} of the lowest BIC of the "
                     f"non-degenerate fits; tried N = {', '.join(map(str, sorted(found)))}"
                     + (f", stopped at N = {stopped}" if stopped is not None and stopped < counts[-1] else ""))
    else:
        selection = f"N = {chosen} given"
    problem = plans[chosen][0]
    local = _polish(problem, found[chosen][0])
    cov, sigma, crit = _assess(problem, local, m, added=False)
    found[chosen] = (local, crit)
    if progress is not None:
        progress(total, total, "done")
    return _result(t, C, weights, problem, local, cov, sigma, crit, found, selection, rms_tolerance)


def _result(t, C, weights, problem, local, cov, sigma, crit, found, selection, rms_tolerance) -> ChainFit:
    """Assemble the :class:`ChainFit`: names, standard errors, correlations, checks."""
    n, theta, warnings = problem.n, local.theta, []
    order = np.argsort(theta[:, 1], kind="stable")
    # When every element has the same specification the numbering carries no
    # information: number in order of ν.  Otherwise keep the given numbering.
    same_spec = np.allclose(problem.lower, problem.lower[0]) and np.allclose(problem.upper, problem.upper[0])
    if np.all(problem.vary) and same_spec:
        perm = (3 * order[:, None] + np.arange(3)).ravel()
        theta, sigma, cov = theta[order], sigma[order], cov[np.ix_(perm, perm)]
    elif np.any(order != np.arange(n)):
        warnings.append("elements changed order in nu during the fit; parameter names keep the given numbering")
    records = [
        Parameter(f"{kind}_{i + 1}", float(theta[i, j]), float(problem.lower[i, j]), float(problem.upper[i, j]),
                  bool(problem.vary[i, j]), float(sigma[i, j]) if problem.vary[i, j] else None)
        for i in range(n) for j, kind in enumerate(_KINDS)
    ]
    with np.errstate(invalid="ignore", divide="ignore"):
        d = np.sqrt(np.diag(cov))
        corr = cov / np.outer(d, d)
    if not np.all(np.isfinite(d)):
        warnings.append("Jacobian is singular at the optimum: standard errors are unavailable")

    t_pos, rms = problem.t, crit.rms_residual
    if np.any(t == 0) and np.max(C[t == 0]) > 1e-3 * problem.scale:
        warnings.append(f"C(0) = {np.max(C[t == 0]):.3g} m/N is not zero: a chain has no instantaneous compliance")
    success, message = local.status > 0, "fit converged"
    if not success:
        message = f"least squares did not converge in {_POLISH_NFEV} evaluations (status {local.status})"
    if rms > rms_tolerance:
        success = False
        message = (f"the chain does not represent the data: weighted RMS residual {100 * rms:.2g} % of max C "
                   f"exceeds {100 * rms_tolerance:.2g} %")
    drop, at = _monotone_drop(problem.C, problem.scale)
    if drop > max(0.01, 3.0 * rms):
        success = False
        message = (f"data are not monotone (C falls {100 * drop:.2g} % of max C below its earlier maximum, at "
                   f"t = {t_pos[at]:.3g} s) but a Kelvin-Voigt chain only rises: weighted RMS residual "
                   f"{100 * rms:.2g} % of max C")
        warnings.append(message)
    if n == 1 and not t_pos[0] <= local.theta[0, 1] <= t_pos[-1]:
        warnings.append(f"nu = {local.theta[0, 1]:.3g} s lies outside the data: has C(t) settled?")
    return ChainFit(
        bool(success), message, crit.chain, Parameters(tuple(records)), _frozen(corr),
        tuple(p.name for p in records if p.vary), _frozen(t), _frozen(C), _frozen(weights),
        _frozen(C - crit.chain.compliance(t)), float(rms), tuple(found[k][1] for k in sorted(found)), selection,
        nfev=int(sum(f.nfev for f, _ in found.values())), starts=int(sum(f.starts for f, _ in found.values())),
        warnings=tuple(warnings),
    )
