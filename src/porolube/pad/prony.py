"""Prony series of the pad skeleton (docs/theory.md, "Pad equations and boundary conditions"), in the ABAQUS convention.

The shear and bulk relaxation moduli are normalised on their instantaneous values,

    G(t) = G0 [1 − Σ g_i (1 − e^(−t/τ_i))],   K(t) = K0 [1 − Σ k_i (1 − e^(−t/τ_i))],

so the long-time fractions are g∞ = 1 − Σ g_i and k∞ = 1 − Σ k_i.  This module holds
the series record, its time and frequency views, the closed-form creep compliance of a
Prony modulus (used by the verification tests) and the coefficients of the recursive,
exact-exponential update of the hereditary integrals (derived in docs/theory.md,
"Pad: poroviscoelastic finite elements").
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from porolube.errors import UserInputError


@dataclass(frozen=True)
class PronySeries:
    """Normalised Prony series on shear and bulk moduli sharing relaxation times.

    Attributes
    ----------
    g : tuple of float — shear weights g_i (dimensionless), each in [0, 1)
    k : tuple of float — bulk weights k_i (dimensionless), each in [0, 1)
    tau : tuple of float — relaxation times τ_i (s), each > 0

    References
    ----------
    docs/theory.md, "Pad equations and boundary conditions" (ABAQUS Prony convention on instantaneous moduli).
    """

    g: tuple[float, ...] = ()
    k: tuple[float, ...] = ()
    tau: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        g, k, tau = (tuple(float(v) for v in seq) for seq in (self.g, self.k, self.tau))
        object.__setattr__(self, "g", g)
        object.__setattr__(self, "k", k)
        object.__setattr__(self, "tau", tau)
        if not (len(g) == len(k) == len(tau)):
            raise UserInputError(
                f"prony: g, k and tau must have equal lengths, got {len(g)}, {len(k)}, {len(tau)}"
            )
        if any(not np.isfinite(t) or t <= 0 for t in tau):
            raise UserInputError("prony: every tau must be positive and finite (s)")
        for name, w in (("g", g), ("k", k)):
            if any(not np.isfinite(x) or x < 0 for x in w):
                raise UserInputError(f"prony: every {name}_i must be finite and >= 0")
            if sum(w) >= 1.0:
                raise UserInputError(f"prony: sum of {name}_i must be < 1, got {sum(w):.6g}")

    @classmethod
    def from_terms(cls, terms) -> "PronySeries":
        """Build from records with attributes ``g``, ``k`` and ``tau`` (e.g. case-file PronyTerm)."""
        terms = tuple(terms)
        return cls(
            g=tuple(t.g for t in terms), k=tuple(t.k for t in terms), tau=tuple(t.tau for t in terms)
        )

    @property
    def n_terms(self) -> int:
        return len(self.tau)

    @property
    def g_inf(self) -> float:
        """Long-time shear fraction g∞ = 1 − Σ g_i."""
        return 1.0 - float(sum(self.g))

    @property
    def k_inf(self) -> float:
        """Long-time bulk fraction k∞ = 1 − Σ k_i."""
        return 1.0 - float(sum(self.k))

    def shear_fraction(self, t: ArrayLike) -> np.ndarray:
        """G(t)/G0 (dimensionless) at times ``t`` (s), t ≥ 0."""
        return _relaxation(np.asarray(self.g), np.asarray(self.tau), t)

    def bulk_fraction(self, t: ArrayLike) -> np.ndarray:
        """K(t)/K0 (dimensionless) at times ``t`` (s), t ≥ 0."""
        return _relaxation(np.asarray(self.k), np.asarray(self.tau), t)

    def complex_shear_fraction(self, omega: ArrayLike) -> np.ndarray:
        """G*(ω)/G0 = g∞ + Σ g_i iωτ_i/(1 + iωτ_i); ``omega`` in rad/s."""
        return _complex(np.asarray(self.g), np.asarray(self.tau), omega)

    def complex_bulk_fraction(self, omega: ArrayLike) -> np.ndarray:
        """K*(ω)/K0 = k∞ + Σ k_i iωτ_i/(1 + iωτ_i); ``omega`` in rad/s."""
        return _complex(np.asarray(self.k), np.asarray(self.tau), omega)


def _relaxation(w: np.ndarray, tau: np.ndarray, t: ArrayLike) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    out = np.full(t.shape, 1.0 - w.sum())
    for wi, ti in zip(w, tau):
        out = out + wi * np.exp(-t / ti)
    return out


def _complex(w: np.ndarray, tau: np.ndarray, omega: ArrayLike) -> np.ndarray:
    omega = np.asarray(omega, dtype=float)
    out = np.full(omega.shape, 1.0 - w.sum(), dtype=complex)
    for wi, ti in zip(w, tau):
        iwt = 1j * omega * ti
        out = out + wi * iwt / (1.0 + iwt)
    return out


def instantaneous_moduli(youngs_modulus: float, poisson_ratio: float) -> tuple[float, float]:
    """G0 = E0/(2(1+ν0)) and K0 = E0/(3(1−2ν0)).

    Parameters
    ----------
    youngs_modulus : float — instantaneous Young's modulus E0 (Pa), > 0
    poisson_ratio : float — instantaneous Poisson's ratio ν0, in (−1, 0.5)

    Returns
    -------
    (G0, K0) : tuple of float — shear and bulk moduli (Pa)

    References
    ----------
    docs/theory.md, "Pad equations and boundary conditions".
    """
    if not (np.isfinite(youngs_modulus) and youngs_modulus > 0):
        raise UserInputError(f"pad.youngs_modulus must be positive (Pa), got {youngs_modulus!r}")
    if not (-1.0 < poisson_ratio < 0.5):
        raise UserInputError(f"pad.poisson_ratio must lie in (-1, 0.5), got {poisson_ratio!r}")
    return youngs_modulus / (2.0 * (1.0 + poisson_ratio)), youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio))


def update_coefficients(tau: ArrayLike, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients of the exact exponential update of each hereditary integral.

    For h_i(t) = ∫ e^(−(t−s)/τ_i) ε̇(s) ds with ε linear on [t_n, t_n + dt],

        h_i(t_n + dt) = a_i h_i(t_n) + b_i (ε_(n+1) − ε_n),
        a_i = e^(−dt/τ_i),   b_i = (τ_i/dt)(1 − e^(−dt/τ_i)).

    Parameters
    ----------
    tau : array_like — relaxation times τ_i (s)
    dt : float — time step (s), ≥ 0 (dt = 0 gives a = b = 1, the instantaneous limit)

    Returns
    -------
    (a, b) : tuple of ndarray — decay factors and strain-increment weights (dimensionless)

    References
    ----------
    docs/theory.md, "Pad: poroviscoelastic finite elements" (Prony recursion).
    """
    tau = np.asarray(tau, dtype=float)
    if dt < 0 or not np.isfinite(dt):
        raise ValueError(f"time step must be finite and >= 0, got {dt!r}")
    x = dt / tau
    a = np.exp(-x)
    # −expm1(−x)/x keeps full precision for dt ≪ τ, where 1 − e^(−x) cancels
    b = np.where(x > 0, -np.expm1(-x) / np.where(x > 0, x, 1.0), 1.0)
    return a, b


def hereditary_weights(tau: ArrayLike, dt: float, dt_prev: float | None = None
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Weights of the hereditary update H_(n+1) = a H_n + b₊ ε_(n+1) + b₀ ε_n + b₋ ε_(n−1).

    Without ``dt_prev`` the strain is linear in the step (:func:`update_coefficients`:
    b₊ = b, b₀ = −b, b₋ = 0), which is exact for such strains and second order for smooth
    ones.  With ``dt_prev`` it is the quadratic through ε_(n−1), ε_n, ε_(n+1), third order:
    ε̇ = D₁ + (2s − t_n − t_(n+1)) D₂ on the step, with D₂ the second divided difference, and

        ∫ e^(−(t_(n+1)−s)/τ) (2s − t_n − t_(n+1)) ds = c Δt²,
        c = [x(1 + e^(−x)) − 2(1 − e^(−x))]/x² = Σ_(m≥3) (−1)^m (2 − m) x^(m−2)/m!,  x = Δt/τ,

    so b₊ = b + κ, b₀ = −b − κ(1 + r), b₋ = κ r with κ = c Δt/(Δt + Δt_prev), r = Δt/Δt_prev.

    Parameters
    ----------
    tau : array_like — relaxation times τ_i (s)
    dt : float — the step Δt (s), > 0
    dt_prev : float, optional — the step before it (s), > 0

    Returns
    -------
    (a, b₊, b₀, b₋) : tuple of ndarray, one entry per term (dimensionless)

    References
    ----------
    docs/theory.md, "Pad: poroviscoelastic finite elements" (Prony recursion) and "Creep
    step" (orders).
    """
    a, b = update_coefficients(tau, dt)
    if dt_prev is None:
        return a, b, -b, np.zeros_like(b)
    if not (np.isfinite(dt_prev) and dt_prev > 0 and dt > 0):
        raise ValueError(f"time steps must be finite and > 0, got {dt!r}, {dt_prev!r}")
    x = dt / np.asarray(tau, dtype=float)
    # the closed form cancels for small x: the series to x^18 is exact to round-off below 1
    m = np.arange(3, 21)
    series = np.sum(((-1.0) ** m * (2.0 - m) / np.array([math.factorial(int(k)) for k in m]))[None, :]
                    * np.minimum(x, 1.0)[:, None] ** (m - 2)[None, :], axis=1)
    big = np.maximum(x, 1.0)
    closed = (big * (1.0 + np.exp(-big)) + 2.0 * np.expm1(-big)) / big**2
    c = np.where(x < 1.0, series, closed)
    kappa = c * dt / (dt + dt_prev)
    r = dt / dt_prev
    return a, b + kappa, -b - kappa * (1.0 + r), kappa * r


def algorithmic_fraction(weights: ArrayLike, tau: ArrayLike, dt: float) -> float:
    """Step tangent modulus over the instantaneous one: w∞ + Σ w_i b_i(dt).

    It falls from 1 (dt → 0, instantaneous) to w∞ (dt → ∞, relaxed).
    """
    weights = np.asarray(weights, dtype=float)
    _, b = update_coefficients(tau, dt)
    return float(1.0 - weights.sum() + (weights * b).sum())


def creep_compliance_fraction(weights: ArrayLike, tau: ArrayLike, t: ArrayLike) -> np.ndarray:
    """Closed-form creep compliance of a Prony modulus, times its instantaneous value.

    For M(t) = M0 [w∞ + Σ w_i e^(−t/τ_i)] the creep compliance J(t) (strain per unit
    stress step) satisfies s M̂(s) s Ĵ(s) = 1.  s M̂(s)/M0 = w∞ + Σ w_i s/(s + 1/τ_i)
    vanishes at the negative retardation rates s = −1/λ_j, which interlace the poles
    −1/τ_i; partial fractions give

        M0 J(t) = 1/w∞ + Σ_j e^(−r_j t) / (−r_j f'(−r_j)),   f(s) = s M̂(s)/M0,

    with r_j = 1/λ_j the roots found here by bracketing (each residue is negative).  M0 J(0) = 1 (instantaneous), M0 J(∞) = 1/w∞.

    Parameters
    ----------
    weights : array_like — Prony weights w_i (dimensionless), Σ w_i < 1
    tau : array_like — relaxation times τ_i (s)
    t : array_like — times (s), ≥ 0

    Returns
    -------
    ndarray — M0 J(t) (dimensionless)

    References
    ----------
    docs/theory.md, "Closed-form checks" (confined-compression creep of a Prony solid); W. Flügge, Viscoelasticity (1975), ch. 3.
    """
    from scipy.optimize import brentq

    w = np.asarray(weights, dtype=float)
    tau = np.asarray(tau, dtype=float)
    t = np.asarray(t, dtype=float)
    keep = w > 0
    w, tau = w[keep], tau[keep]
    w_inf = 1.0 - w.sum()
    if w.size == 0:
        return np.ones_like(t)
    rates = np.sort(1.0 / tau)

    def f(s: float) -> float:
        return w_inf + float(np.sum(w * s / (s + 1.0 / tau)))

    def df(s: float) -> float:
        return float(np.sum(w * (1.0 / tau) / (s + 1.0 / tau) ** 2))

    # f(−r) has one root in each gap between poles, plus one between 0 and the slowest pole
    roots = []
    edges = np.concatenate([[0.0], rates])
    for lo, hi in zip(edges[:-1], edges[1:]):
        if hi - lo <= 0:
            continue
        eps = 1e-14 * hi
        roots.append(brentq(lambda r: f(-r), lo + eps, hi - eps, xtol=1e-300, rtol=1e-15, maxiter=500))
    roots = np.asarray(roots)
    # sĴ(s) = 1/(s M̂(s)/M0)/M0; Ĵ(s) = 1/(s f(s)); residue at s = −r: 1/(−r f'(−r))
    out = np.full(t.shape, 1.0 / w_inf)
    for r in roots:
        residue = 1.0 / (-r * df(-r))
        out = out + residue * np.exp(-r * t)
    return out
