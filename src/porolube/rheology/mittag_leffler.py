"""The Mittag-Leffler function E_{α,β}(z), with fast branches on the negative real axis.

General arguments go to the maintained ``pymittagleffler``, which implements
Garrappa's algorithm (SIAM J. Numer. Anal. 53 (2015) 1350, doi:10.1137/140971191):
an optimal-parameter trapezoidal rule for the inverse Laplace transform of
s^(α−β)/(s^α − z), about 1 µs per point.  Creep fits evaluate E_α(−(t/ν)^α) on
hundreds of times per residual, so real arguments z = −x ≤ 0 (0 < α < 1,
0 < β ≤ 2) are split by y = x^(1/α) = t/ν:

* y ≤ ``SERIES_MAX_Y`` (1.5): the power series Σ (−x)^k / Γ(αk + β).  Its terms
  sum in magnitude to E_α(x) ≲ e^y/α, so at most ~1.3 digits are lost to
  cancellation;
* y ≥ ``ASYMPTOTIC_MIN_Y`` (40, raised for small α where more than
  ``ASYMPTOTIC_MAX_TERMS`` terms would be needed): the asymptotic series
  E_{α,β}(−x) ≈ Σ_{k≥1} (−1)^(k+1) x^(−k) / Γ(β − αk), which has no exponential
  part for 0 < α < 1 on this ray (E_α(−t^α) is completely monotone); truncated
  where its terms fall below 1e-18, its remainder is ≲ e^(−y) (smallest term);
* between, Garrappa's algorithm.

α = β = 1 is exp(z).  On the branches the absolute error is ≲ 3e-15 against
high-precision references (docs/validation.md, "Mittag-Leffler").

:func:`creep_shape` gives the shape G = 1 − E_α(−y^α) of one fractional
Kelvin–Voigt element and, on request, its exact derivatives in ln y and α from
the same series.  Between the branches it uses, for α ≥ ``QUADRATURE_MIN_ALPHA``,
the representation (ρ(u) = sin(απu)/sin(απ(1 − u)), the substitution
ρ = tan-like of the completely monotone spectral form)

    E_α(−y^α) = ∫₀¹ exp(−y ρ(u)^(1/α)) du,

by tanh–sinh rules of 207 (α ≥ 0.35) to 801 (α ≥ 0.1) nodes (absolute error
≤ 3e-16 for y ∈ [1.5, 45], measured against Talbot references); the derivatives
are the same rule applied to the differentiated integrand.  α < 0.1 takes
Garrappa's algorithm and a one-sided difference in α there.

References
----------
docs/theory.md, "Fractional Kelvin–Voigt models"; R. Garrappa, SIAM J. Numer. Anal. 53 (2015) 1350; R. Gorenflo, A. A.
Kilbas, F. Mainardi, S. V. Rogosin, Mittag-Leffler Functions, Related Topics and
Applications (Springer, 2014), §4.7 (asymptotics on the negative axis).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike
from pymittagleffler import mittag_leffler as _garrappa
from scipy.special import gammaln, psi, rgamma

#: The power series is used for y = x^(1/α) up to this value.
SERIES_MAX_Y = 1.5
#: The asymptotic series is used from this y on (or later, see ``ASYMPTOTIC_MAX_TERMS``).
ASYMPTOTIC_MIN_Y = 40.0
#: Most terms the asymptotic series may take; small α then starts it at a larger y.
ASYMPTOTIC_MAX_TERMS = 160
#: Terms below this magnitude end a series (well under the 2.2e-16 of E ~ 1).
_TERM_TOL = 1e-18
_LOG_TERM_TOL = math.log(_TERM_TOL)
_SERIES_MAX_TERMS = 400
#: Step of the one-sided difference in α between the branches (E_α is good to ~3e-15).
ALPHA_STEP = 1e-7
#: Between the branches, orders from this one on use the tanh–sinh rule.
QUADRATURE_MIN_ALPHA = 0.1
#: (smallest α, step h, half-width K) of the rules: the integrand's step at R ≈ 1/y
#: steepens as α falls, so small α take finer rules (each ≤ 3e-16 absolute, measured).
_TS_RULES = ((0.35, 0.035, 103), (0.25, 0.025, 144), (0.2, 0.0175, 206), (0.15, 0.0125, 288), (0.1, 0.009, 400))
#: Above this α the rule's ∂G/∂α loses accuracy (7e-10 at 1 − 1e-5): a difference of G is used.
QUADRATURE_MAX_ALPHA_DERIVATIVE = 1.0 - 1e-5


@lru_cache(maxsize=None)
def _tanh_sinh(step: float, half: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Nodes u, 1 − u (computed apart, no cancellation) and weights of the tanh–sinh rule on (0, 1)."""
    k = np.arange(-half, half + 1) * step
    s = 0.5 * np.pi * np.sinh(k)
    u, v = 1.0 / (1.0 + np.exp(-2.0 * s)), 1.0 / (1.0 + np.exp(2.0 * s))
    w = step * 0.25 * np.pi * np.cosh(k) / np.cosh(s) ** 2
    return u, v, w


def _check(alpha: float, beta: float) -> None:
    if not np.isfinite(alpha) or alpha <= 0:
        raise ValueError(f"alpha must be a positive finite number, got {alpha!r}")
    if not np.isfinite(beta):
        raise ValueError(f"beta must be finite, got {beta!r}")


def _garrappa_real(z: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    flat = np.ascontiguousarray(z, dtype=np.complex128).ravel()
    if flat.size == 0:
        return np.zeros(z.shape)
    return np.asarray(_garrappa(flat, float(alpha), float(beta)), dtype=np.complex128).real.reshape(z.shape)


def mittag_leffler(z: ArrayLike, alpha: float, beta: float = 1.0) -> np.ndarray:
    """Two-parameter Mittag-Leffler function E_{α,β}(z) = Σ_k z^k / Γ(αk + β).

    Parameters
    ----------
    z : array_like — real or complex argument (dimensionless)
    alpha : float — order α > 0
    beta : float — second parameter β (default 1)

    Returns
    -------
    ndarray — E_{α,β}(z), the shape of ``z``; real (float64) if ``z`` is real,
    complex otherwise.  Real z ≤ 0 with 0 < α < 1, 0 < β ≤ 2 take the series
    branches of the module docstring; everything else Garrappa's algorithm.

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models"; R. Garrappa, SIAM J. Numer. Anal. 53 (2015) 1350.
    """
    _check(alpha, beta)
    z_arr = np.asarray(z)
    is_real = not np.iscomplexobj(z_arr)
    if z_arr.size == 0:
        return np.zeros(z_arr.shape, dtype=np.float64 if is_real else np.complex128)
    if is_real:
        z_real = np.asarray(z_arr, dtype=float)
        if alpha == 1.0 and beta == 1.0:
            return np.exp(z_real)
        if alpha < 1.0 and 0.0 < beta <= 2.0 and np.all(z_real <= 0):
            return negative_axis(-z_real, alpha, beta)
        return _garrappa_real(z_real, alpha, beta)
    flat = np.ascontiguousarray(z_arr, dtype=np.complex128).ravel()
    values = np.asarray(_garrappa(flat, float(alpha), float(beta)), dtype=np.complex128)
    return values.reshape(z_arr.shape)


# --------------------------------------------------------------------------- branches
def _series_terms(x_max: float, alpha: float, beta: float) -> int:
    """Number of power-series terms k = 0…K−1 after which |x^k/Γ(αk+β)| < 1e-18 for x ≤ x_max."""
    if x_max <= 0:
        return 1
    k = np.arange(_SERIES_MAX_TERMS)
    log_term = k * math.log(x_max) - gammaln(alpha * k + beta)
    past_peak = alpha * k + beta > x_max ** (1.0 / alpha) + 1.0  # the terms fall from here on
    done = np.flatnonzero(past_peak & (log_term < _LOG_TERM_TOL))
    return int(done[0]) + 1 if done.size else _SERIES_MAX_TERMS


def _asymptotic_terms(y_min: float, alpha: float, beta: float) -> int | None:
    """Terms k = 1…K of the asymptotic series that reach 1e-18 for y ≥ y_min, or None.

    Bound: |1/Γ(β − αk)| = |sin π(β − αk)| Γ(1 − β + αk)/π ≤ Γ(1 − β + αk)/π.
    """
    k = np.arange(1, min(ASYMPTOTIC_MAX_TERMS, int(169.0 / alpha)) + 1)
    arg = 1.0 - beta + alpha * k
    with np.errstate(invalid="ignore"):
        log_term = np.where(arg > 0, gammaln(np.maximum(arg, 1e-300)), 0.0) - math.log(math.pi) - alpha * k * math.log(y_min)
    done = np.flatnonzero(log_term < _LOG_TERM_TOL)
    return int(done[0]) + 1 if done.size else None


@lru_cache(maxsize=4096)
def asymptotic_threshold(alpha: float, beta: float = 1.0) -> tuple[float, int]:
    """The y = x^(1/α) from which the asymptotic series is used, and its number of terms.

    ``ASYMPTOTIC_MIN_Y`` unless more than ``ASYMPTOTIC_MAX_TERMS`` terms would be
    needed there (small α); then the threshold doubles until they suffice.
    """
    y = ASYMPTOTIC_MIN_Y
    while True:
        n = _asymptotic_terms(y, alpha, beta)
        if n is not None:
            return y, n
        y *= 2.0


def _powers(x: np.ndarray, first: int, count: int) -> np.ndarray:
    """Rows x^first, x^(first+1), …: shape (count, x.size)."""
    rows = np.empty((count, x.size))
    rows[0] = x**first
    if count > 1:
        rows[1:] = x
        np.cumprod(rows, axis=0, out=rows)
    return rows


def negative_axis(x: ArrayLike, alpha: float, beta: float = 1.0) -> np.ndarray:
    """E_{α,β}(−x) for real x ≥ 0, 0 < α < 1, 0 < β ≤ 2 (branches of the module docstring).

    Parameters
    ----------
    x : array_like — x ≥ 0 (dimensionless)
    alpha : float — 0 < α < 1;  beta : float — 0 < β ≤ 2

    Returns
    -------
    ndarray — E_{α,β}(−x), float64, the shape of ``x``.
    """
    _check(alpha, beta)
    x = np.asarray(x, dtype=float)
    if not (0 < alpha < 1 and 0 < beta <= 2):
        raise ValueError(f"negative_axis needs 0 < alpha < 1 and 0 < beta <= 2, got {alpha!r}, {beta!r}")
    flat = x.ravel()
    out = np.empty_like(flat)
    y = flat ** (1.0 / alpha)
    y_asym, n_asym = asymptotic_threshold(alpha, beta)
    small, large = y <= SERIES_MAX_Y, y >= y_asym
    middle = ~(small | large)
    if np.any(small):
        xs = flat[small]
        n = _series_terms(float(xs.max()), alpha, beta)
        k = np.arange(n)
        out[small] = ((-1.0) ** k * rgamma(alpha * k + beta)) @ _powers(xs, 0, n)
    if np.any(large):
        k = np.arange(1, n_asym + 1)
        out[large] = ((-1.0) ** (k + 1) * rgamma(beta - alpha * k)) @ _powers(1.0 / flat[large], 1, n_asym)
    if np.any(middle):
        out[middle] = _garrappa_real(-flat[middle], alpha, beta)
    return out.reshape(x.shape)


# --------------------------------------------------------------------------- creep shape
def creep_shape(
    y: ArrayLike, alpha: float, derivatives: bool = False, G: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray | None]:
    """Shape G = 1 − E_α(−y^α) of one fractional Kelvin–Voigt element, y = t/ν ≥ 0.

    With ``derivatives``, also ∂G/∂ln y = x E_{α,α}(−x) (x = y^α, exact) and ∂G/∂α
    at fixed y: term by term on the series branches; between them a one-sided
    difference of step ``ALPHA_STEP`` (backward at α = 1), good to ~1e-7 relative.

    Parameters
    ----------
    y : array_like — t/ν ≥ 0 (dimensionless), 1-D
    alpha : float — 0 < α ≤ 1
    derivatives : bool — also return the two derivatives
    G : ndarray, optional — G at (y, α) if already known: saves the middle band's
        Garrappa evaluation when only the derivatives are new

    Returns
    -------
    (G, dG_dlny, dG_dalpha) — float64 arrays shaped like ``y`` (dimensionless); the
    last two ``None`` unless ``derivatives``.

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models"; d/dt E_α(−λt^α) = −λ t^(α−1) E_{α,α}(−λt^α) (I. Podlubny, Fractional
    Differential Equations, 1999, eq. 1.83); docs/theory.md, "Fitting".
    """
    y = np.asarray(y, dtype=float)
    if not (0 < alpha <= 1):
        raise ValueError(f"alpha must lie in (0, 1], got {alpha!r}")
    if alpha == 1.0 and not derivatives:
        return -np.expm1(-y), None, None
    flat = y.ravel()
    if flat.size > 1 and np.any(flat[1:] < flat[:-1]):  # the branches are slices of sorted y
        order = np.argsort(flat, kind="stable")
        out = _shape_sorted(flat[order], float(alpha), derivatives, None if G is None else np.ravel(G)[order])
        back = np.empty_like(order)
        back[order] = np.arange(order.size)
        return tuple(None if a is None else a[back].reshape(y.shape) for a in out)
    out = _shape_sorted(flat, float(alpha), derivatives, None if G is None else np.ravel(G))
    return tuple(None if a is None else a.reshape(y.shape) for a in out)


def _shape_sorted(y: np.ndarray, alpha: float, derivatives: bool, known: np.ndarray | None):
    """:func:`creep_shape` on increasing 1-D ``y``: each branch is one slice."""
    G = np.empty_like(y)
    dlny = np.empty_like(y) if derivatives else None
    dalpha = np.empty_like(y) if derivatives else None
    plan = _shape_plan(_grid_index(alpha))
    # the series and the asymptotic expansion, each summed to the terms its largest
    # (smallest) y needs; long branches in two chunks, so far points take fewer terms
    n_small = int(np.searchsorted(y, SERIES_MAX_Y, side="right"))
    if n_small > _CHUNK_MIN:
        edges, terms = np.searchsorted(y, _SERIES_EDGES, side="right"), plan.series_terms
    else:
        edges, terms = (n_small,), plan.series_terms[-1:]
    lo = 0
    for hi, n in zip(edges, terms):
        if hi > lo:
            out = _series_shape(y[lo:hi], alpha, n, derivatives)
            G[lo:hi] = out[0]
            if derivatives:
                dlny[lo:hi], dalpha[lo:hi] = out[1], out[2]
        lo = max(lo, hi)
    a, b = lo, int(np.searchsorted(y, plan.y_asymptotic, side="left"))
    chunks = plan.asymptotic_chunks if y.size - b > _CHUNK_MIN else ((plan.y_asymptotic, np.inf,
                                                                      plan.asymptotic_chunks[0][2]),)
    for y_lo, y_hi, n in chunks:
        i, j = np.searchsorted(y, (y_lo, y_hi), side="left")
        if j > i:
            out = _asymptotic_shape(y[i:j], alpha, n, derivatives)
            G[i:j] = out[0]
            if derivatives:
                dlny[i:j], dalpha[i:j] = out[1], out[2]
    if b > a and alpha >= QUADRATURE_MIN_ALPHA:
        g, dl, da = _quadrature(y[a:b], alpha, derivatives)
        G[a:b] = g
        if derivatives:
            if alpha > QUADRATURE_MAX_ALPHA_DERIVATIVE:
                # the α-integrand's boundary layer (width 1 − α) is too thin: difference G instead
                h = ALPHA_STEP if alpha + ALPHA_STEP <= 1.0 else -ALPHA_STEP
                da = (_quadrature(y[a:b], alpha + h, False)[0] - g) / h
            dlny[a:b], dalpha[a:b] = dl, da
    elif b > a:
        ym = y[a:b]
        xm = ym**alpha
        G[a:b] = 1.0 - _garrappa_real(-xm, alpha, 1.0) if known is None else known[a:b]
        if derivatives:
            dlny[a:b] = xm * _garrappa_real(-xm, alpha, alpha)
            dalpha[a:b] = _alpha_difference(ym, alpha, G[a:b])
    if alpha == 1.0:  # exact and cheaper: 1 − e^(−y) and y e^(−y); ∂/∂α from the branches
        G, dlny = -np.expm1(-y), y * np.exp(-y)
    return G, dlny, dalpha


#: A branch with more points than this is summed in chunks (fewer terms far from its edge).
_CHUNK_MIN = 300
#: Upper edges in y of the chunks of the power series (the last is SERIES_MAX_Y).
_SERIES_EDGES = (0.05, SERIES_MAX_Y)
#: Edges in y of the chunks of the asymptotic expansion beyond its threshold.
_ASYMPTOTIC_EDGES = (500.0,)
#: Term counts are planned on this grid of α and used for every α at or above a grid
#: point: the terms needed grow as α falls (a term depends on αk only), so this is safe.
_ALPHA_GRID_STEP, _ALPHA_GRID_MIN = 0.01, 0.01


def _grid_index(alpha: float) -> int:
    return max(int(math.floor((alpha - _ALPHA_GRID_MIN) / _ALPHA_GRID_STEP + 1e-9)), 0)


@dataclass(frozen=True)
class _Plan:
    y_asymptotic: float
    series_terms: tuple[int, ...]  # per chunk of _SERIES_EDGES
    asymptotic_chunks: tuple[tuple[float, float, int], ...]  # (y_lo, y_hi, terms)


@lru_cache(maxsize=None)
def _shape_plan(index: int) -> _Plan:
    """Branch threshold and term counts of :func:`creep_shape` for α ≥ grid point ``index``."""
    alpha = _ALPHA_GRID_MIN + index * _ALPHA_GRID_STEP
    series = tuple(max(_series_terms(edge**alpha, alpha, 1.0), 2) for edge in _SERIES_EDGES)
    y_asym, _ = asymptotic_threshold(alpha, 1.0)
    edges = (y_asym,) + tuple(e for e in _ASYMPTOTIC_EDGES if e > y_asym) + (np.inf,)
    chunks = tuple((lo, hi, _asymptotic_terms(lo, alpha, 1.0) or ASYMPTOTIC_MAX_TERMS)
                   for lo, hi in zip(edges[:-1], edges[1:]))
    return _Plan(y_asym, series, chunks)


@lru_cache(maxsize=256)
def _series_rows(alpha: float, n: int) -> np.ndarray:
    """Rows a_k, αk a_k, k a_k, k ψ(αk+1) a_k for k = 1…n−1, E = 1 + Σ a_k x^k."""
    k = np.arange(1, n)
    a = (-1.0) ** k * rgamma(alpha * k + 1.0)
    rows = np.vstack([a, alpha * k * a, k * a, k * psi(alpha * k + 1.0) * a])
    rows.setflags(write=False)
    return rows


def _series_shape(ys: np.ndarray, alpha: float, n: int, derivatives: bool):
    """G and its derivatives from the power series, terms k = 1…n−1."""
    rows = _series_rows(alpha, n)
    V = _powers(ys**alpha, 1, n - 1)
    if not derivatives:
        return -(rows[0] @ V), None, None
    out = rows @ V
    with np.errstate(divide="ignore"):
        lny = np.log(ys)
    # ∂/∂α of −Σ a_k y^(αk): y^(αk) gives k ln y, 1/Γ(αk+1) gives −k ψ(αk+1)
    return -out[0], -out[1], np.where(ys > 0, -lny * out[2], 0.0) + out[3]


@lru_cache(maxsize=256)
def _asymptotic_rows(alpha: float, n: int) -> np.ndarray:
    """Rows b_k, αk b_k, k b_k, ∂b_k/∂α for k = 1…n, E ≈ Σ b_k u^k, u = y^(−α),
    b_k = (−1)^(k+1)/Γ(1 − αk) = (−1)^(k+1) sin(παk) Γ(αk)/π."""
    k = np.arange(1, n + 1)
    sign = (-1.0) ** (k + 1)
    gam = np.exp(gammaln(alpha * k))
    sin, cos = np.sin(np.pi * alpha * k), np.cos(np.pi * alpha * k)
    b = sign * sin * gam / np.pi
    db = sign * k * gam * (cos + sin * psi(alpha * k) / np.pi)
    rows = np.vstack([b, alpha * k * b, k * b, db])
    rows.setflags(write=False)
    return rows


def _asymptotic_shape(yl: np.ndarray, alpha: float, n: int, derivatives: bool):
    """G and its derivatives from the asymptotic expansion, terms k = 1…n."""
    rows = _asymptotic_rows(alpha, n)
    V = _powers(yl ** (-alpha), 1, n)
    if not derivatives:
        return 1.0 - rows[0] @ V, None, None
    out = rows @ V
    return 1.0 - out[0], out[1], np.log(yl) * out[2] - out[3]


#: Nodes where y R(u) > 60 for every y of the middle band add < e^(−60): left out.
_QUADRATURE_EXPONENT_CAP = 60.0


@lru_cache(maxsize=1024)
def _quadrature_rule(alpha: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """R(u) at the kept nodes, and the weights w, w R and w R ∂ln R/∂α."""
    step, half = next((h, k) for lo, h, k in _TS_RULES if alpha >= lo)
    U, V, W = _tanh_sinh(step, half)
    a_pi = alpha * np.pi
    s_u, s_v = np.sin(a_pi * U), np.sin(a_pi * V)
    log_rho = np.log(s_u) - np.log(s_v)
    R = np.exp(log_rho / alpha)
    keep = R * SERIES_MAX_Y <= _QUADRATURE_EXPONENT_CAP
    dlogR = -log_rho / alpha**2 + (np.pi / alpha) * (U * np.cos(a_pi * U) / s_u - V * np.cos(a_pi * V) / s_v)
    R, w, dlogR = R[keep], W[keep], dlogR[keep]
    weights = np.column_stack([w, w * R, w * R * dlogR])
    for arr in (R, weights):
        arr.setflags(write=False)
    return R, weights


def _quadrature(y: np.ndarray, alpha: float, derivatives: bool):
    """G = 1 − ∫₀¹ exp(−y R(u)) du, R = ρ^(1/α), and its derivatives by the tanh–sinh rule.

    ∂G/∂ln y = y ∫ R e^(−yR) du;  ∂G/∂α = y ∫ (∂R/∂α) e^(−yR) du with
    ∂ln R/∂α = −ln ρ/α² + (π/α)(u cot(απu) − (1 − u) cot(απ(1 − u))).
    """
    R, weights = _quadrature_rule(float(alpha))
    # capped: exp of very negative numbers is slow (subnormals) and adds nothing
    F = np.exp(-np.minimum(np.multiply.outer(y, R), _QUADRATURE_EXPONENT_CAP))
    if not derivatives:
        return 1.0 - F @ weights[:, 0], None, None
    out = F @ weights
    return 1.0 - out[:, 0], y * out[:, 1], y * out[:, 2]


def _alpha_difference(y: np.ndarray, alpha: float, G: np.ndarray) -> np.ndarray:
    """One-sided difference of G in α at fixed y (backward where α + h would pass 1)."""
    h = ALPHA_STEP if alpha + ALPHA_STEP <= 1.0 else -ALPHA_STEP
    shifted = alpha + h
    return (1.0 - _garrappa_real(-(y**shifted), shifted, 1.0) - G) / h
