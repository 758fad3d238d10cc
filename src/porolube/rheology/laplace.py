"""Numerical inverse Laplace transform on Weideman's fixed Talbot contour.

For f(t) with Laplace transform F(s) analytic outside a cut along the negative
real axis (and with any poles there), the Bromwich integral is deformed onto the
contour

    s(θ) = (N/t) ζ(θ),   ζ(θ) = σ + μ θ cot(αθ) + iνθ,   −π < θ < π,

with σ = −0.6122, μ = 0.5017, α = 0.6407, ν = 0.2645 (Weideman's optimised
parameters), and evaluated by the N-point midpoint rule θ_k = −π + (k + ½)·2π/N:

    f(t) ≈ (1/(i t)) Σ_k e^{N ζ_k} F(s_k) ζ′(θ_k).

The error falls like e^{−1.358 N} for such F; round-off grows like
ε·e^{N(σ + μ/α)} = ε·e^{0.171 N}, so N = 24…32 reaches ~1e-14 relative to the
scale of f.  A real f has F(s̄) = F(s)‾, so only the N/2 nodes in the upper half
plane are evaluated and the sum is twice its real part.

Everything lives in :class:`TalbotRule` (the nodes s_k for every t and their
weights), so an expensive transform (one sparse solve per node) can be evaluated
once on all nodes and reduced with :meth:`TalbotRule.apply`.

Limitations: F must be analytic to the right of the contour, which encloses the
negative real axis only out to |Im s| ≈ νπN/t; complex poles further from the
axis are missed (the rigid and Prony bearings have their modes on or near the
negative real axis; :mod:`porolube.coupled.harmonic` checks this by comparing
two N).

References
----------
J. A. C. Weideman, "Optimizing Talbot's contours for the inversion of the Laplace
transform", SIAM J. Numer. Anal. 44 (2006) 2342; L. N. Trefethen, J. A. C.
Weideman, T. Schmelzer, "Talbot quadratures and rational approximations", BIT 46
(2006) 653.  docs/theory.md, "Fractional Kelvin–Voigt models" (C(t) from sC(s)).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike

from porolube.errors import UserInputError

#: Weideman's fixed-Talbot parameters (σ, μ, α, ν).
TALBOT_SIGMA = -0.6122
TALBOT_MU = 0.5017
TALBOT_ALPHA = 0.6407
TALBOT_NU = 0.2645
#: Default number of nodes on the full contour (even).
DEFAULT_NODES = 24


@dataclass(frozen=True, eq=False)
class TalbotRule:
    """Talbot quadrature nodes and weights for a set of times.

    Attributes
    ----------
    t : ndarray — times, shape (m,) (s), > 0
    s : ndarray — complex nodes in the upper half plane, shape (m, N/2) (1/s)
    weights : ndarray — complex weights, shape (m, N/2) (1/s); f(t_j) = Re Σ_k w_jk F(s_jk)
    n_nodes : int — N, nodes on the full contour
    """

    t: np.ndarray
    s: np.ndarray
    weights: np.ndarray
    n_nodes: int

    def apply(self, values: ArrayLike) -> np.ndarray:
        """f(t) (unit of F times 1/s) from F evaluated at :attr:`s` (same shape)."""
        values = np.asarray(values)
        if values.shape != self.s.shape:
            raise UserInputError(f"F values must have shape {self.s.shape}, got {values.shape}")
        return np.real(np.sum(self.weights * values, axis=-1))


def talbot_rule(t: ArrayLike, n_nodes: int = DEFAULT_NODES) -> TalbotRule:
    """Nodes and weights of the fixed Talbot rule at times ``t``.

    Parameters
    ----------
    t : array_like — positive times (s), 1-D (a scalar is taken as one time)
    n_nodes : int — N, even, ≥ 4

    Returns
    -------
    TalbotRule

    References
    ----------
    Weideman (2006); module docstring.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or not (np.all(np.isfinite(t)) and np.all(t > 0)):
        raise UserInputError("inverse Laplace: times must be positive and finite (s)")
    if int(n_nodes) != n_nodes or n_nodes < 4 or n_nodes % 2:
        raise UserInputError(f"inverse Laplace: n_nodes must be an even integer ≥ 4, got {n_nodes!r}")
    n = int(n_nodes)
    theta = -np.pi + (np.arange(n // 2, n) + 0.5) * (2.0 * np.pi / n)  # θ > 0 half
    a = TALBOT_ALPHA * theta
    cot = np.cos(a) / np.sin(a)
    zeta = TALBOT_SIGMA + TALBOT_MU * theta * cot + 1j * TALBOT_NU * theta
    dzeta = TALBOT_MU * (cot - a / np.sin(a) ** 2) + 1j * TALBOT_NU
    # f ≈ (2/t) Re Σ_{θ>0} e^{Nζ} F(s) ζ′ / i
    w = np.exp(n * zeta) * dzeta / 1j
    s = (n / t)[:, None] * zeta[None, :]
    weights = (2.0 / t)[:, None] * w[None, :]
    for arr in (t, s, weights):
        arr.setflags(write=False)
    return TalbotRule(t=t, s=s, weights=weights, n_nodes=n)


def invert_laplace(F: Callable[[np.ndarray], np.ndarray], t: ArrayLike, n_nodes: int = DEFAULT_NODES) -> np.ndarray:
    """f(t) from its Laplace transform F(s) by the fixed Talbot rule.

    Parameters
    ----------
    F : callable — vectorised F(s) for a complex ndarray ``s`` (1/s), returning the
        same shape; F(s̄) = F(s)‾ (f real)
    t : array_like — positive times (s)
    n_nodes : int — N, even

    Returns
    -------
    ndarray — f(t), shape of ``np.atleast_1d(t)``

    References
    ----------
    Weideman (2006); module docstring.
    """
    rule = talbot_rule(t, n_nodes)
    return rule.apply(np.asarray(F(rule.s), dtype=complex))


def compliance_from_impedance(
    impedance_s: Callable[[np.ndarray], np.ndarray], t: ArrayLike, n_nodes: int = DEFAULT_NODES
) -> np.ndarray:
    """Creep compliance C(t) = L⁻¹[1/(s K*(s))] (m/N) from an impedance K*(s) (N/m).

    Parameters
    ----------
    impedance_s : callable — K*(s) for complex ``s`` (1/s), vectorised
    t : array_like — positive times (s)
    n_nodes : int — N, even

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models" (K* = 1/(sC(s))).
    """
    return invert_laplace(lambda s: 1.0 / (s * np.asarray(impedance_s(s), dtype=complex)), t, n_nodes)
