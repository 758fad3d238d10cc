"""Time views of a linear viscoelastic model from its complex modulus: G(t), J(t) and their integrals.

A model is known by its complex modulus G*(s) for complex s (the Laplace variable;
G*(iω) is what an oscillation measures).  Its relaxation modulus and creep compliance are

    G(t) = L⁻¹[G*(s)/s],    J(t) = L⁻¹[1/(s G*(s))],

and the k-fold time integrals that ramps and load histories need (Boltzmann superposition)

    G⁽⁻ᵏ⁾(t) = L⁻¹[G*(s)/s^(1+k)],    J⁽⁻ᵏ⁾(t) = L⁻¹[1/(s^(1+k) G*(s))].

Where a closed form exists the model gives it as Mittag-Leffler terms

    A t^(c−1) E_{β,c}(−λ t^β)     (λ = 0: A t^(c−1)/Γ(c), a power law),

whose Laplace transform is A s^(β−c)/(s^β + λ) and whose k-fold integral is the same term
with c + k, so every view is exact.  Otherwise the inverse transform is numerical: the
fixed Talbot rule of :mod:`porolube.rheology.laplace` (24 nodes; measured within 3.3e-9
of the function's largest value over 1e-3 … 1e3 s, every family and integral).  docs/theory.md ("Models beyond the chains") and
tests/verification/test_rheology_views.py check each route against the other and against
the interconversion identity ∫₀ᵗ G(t − u) J(u) du = t.

References
----------
F. Mainardi, Fractional Calculus and Waves in Linear Viscoelasticity (Imperial College
Press, 2010), ch. 2–3; R. Gorenflo, A. A. Kilbas, F. Mainardi, S. V. Rogosin,
Mittag-Leffler Functions (Springer, 2014), eq. (4.10.1) (the Laplace pair).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import rgamma

from porolube.errors import UserInputError
from porolube.rheology.laplace import talbot_rule
from porolube.rheology.mittag_leffler import mittag_leffler

#: Nodes of the Talbot rule where no closed form exists.
TALBOT_NODES = 24
#: A Mittag-Leffler order below this is left to the numerical route (E_{β,c} with β → 0
#: is slow and ill-conditioned; the transform itself is harmless there).
MIN_ML_ORDER = 0.02


@dataclass(frozen=True)
class MLTerm:
    """One term A t^(c−1) E_{β,c}(−λ t^β) of a closed-form time view.

    Attributes
    ----------
    A : float — amplitude (the view's unit times s^(1−c))
    lam : float — λ ≥ 0 (s^−β); 0 makes the term the power law A t^(c−1)/Γ(c)
    beta : float — the Mittag-Leffler order β, 0 < β ≤ 1
    c : float — the second parameter, ≥ 0 (0 with λ = 0 is a term that vanishes for t > 0)
    """

    A: float
    lam: float
    beta: float
    c: float

    def integrated(self, k: int) -> "MLTerm":
        """The k-fold integral from 0: c → c + k."""
        return MLTerm(self.A, self.lam, self.beta, self.c + k)

    def __call__(self, t: np.ndarray) -> np.ndarray:
        t = np.asarray(t, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            power = np.where(t > 0, t ** (self.c - 1.0), 0.0 if self.c > 1 else (np.inf if self.c < 1 else 1.0))
        if self.lam == 0.0:
            return self.A * power * float(rgamma(self.c))
        if self.beta == 1.0 and self.c == 1.0:
            return self.A * np.exp(-self.lam * t)
        x = self.lam * np.where(t > 0, t, 0.0) ** self.beta
        return self.A * power * mittag_leffler(-x, self.beta, self.c)


def evaluate_terms(terms: tuple[MLTerm, ...], t: np.ndarray, k: int = 0) -> np.ndarray:
    """Σ of the terms' k-fold integrals at ``t`` (s)."""
    t = np.asarray(t, dtype=float)
    out = np.zeros(t.shape)
    for term in terms:
        out = out + (term.integrated(k) if k else term)(t)
    return out


def _times(t: ArrayLike) -> np.ndarray:
    t = np.asarray(t, dtype=float)
    if not np.all(np.isfinite(t)) or np.any(t < 0):
        raise UserInputError("times must be finite and >= 0 (s)")
    return t


@lru_cache(maxsize=64)
def _rule(key: bytes, n_nodes: int):
    return talbot_rule(np.frombuffer(key, dtype=float), n_nodes)


def invert(transform, t: np.ndarray, n_nodes: int = TALBOT_NODES) -> np.ndarray:
    """f(t) = L⁻¹[F](t) at times ``t`` > 0 by the fixed Talbot rule; f(0) is not defined here (0).

    The rule's nodes are kept for the last 64 sets of times (a fit asks for the same ones)."""
    t = np.asarray(t, dtype=float)
    out = np.zeros(t.shape)
    positive = t > 0
    if np.any(positive):
        rule = _rule(np.ascontiguousarray(t[positive]).tobytes(), int(n_nodes))
        out[positive] = rule.apply(np.asarray(transform(rule.s), dtype=complex))
    return out


class TimeViews:
    """Relaxation, creep and their integrals from ``modulus_s`` (and closed forms where given).

    A subclass defines ``modulus_s(s)``, the complex modulus G*(s) in the model's stiffness
    unit, and may define ``relaxation_terms()`` / ``creep_terms()`` returning a tuple of
    :class:`MLTerm` (or None where there is no closed form).
    """

    def modulus_s(self, s: np.ndarray) -> np.ndarray:  # pragma: no cover - defined by each model
        raise NotImplementedError

    def relaxation_terms(self) -> tuple[MLTerm, ...] | None:
        return None

    def creep_terms(self) -> tuple[MLTerm, ...] | None:
        return None

    @property
    def exact_relaxation(self) -> bool:
        """Whether G(t) is a closed form (else the Talbot rule)."""
        return self.relaxation_terms() is not None

    @property
    def exact_creep(self) -> bool:
        """Whether J(t) is a closed form (else the Talbot rule)."""
        return self.creep_terms() is not None

    def relaxation_integral(self, t: ArrayLike, k: int = 1) -> np.ndarray:
        """G⁽⁻ᵏ⁾(t), the k-fold integral of G from 0 (stiffness unit × s^k); k = 0 is G(t)."""
        t = _times(t)
        terms = self.relaxation_terms()
        if terms is not None:
            return evaluate_terms(terms, t, k)
        return invert(lambda s: self.modulus_s(s) / s ** (1 + k), t)

    def creep_integral(self, t: ArrayLike, k: int = 1) -> np.ndarray:
        """J⁽⁻ᵏ⁾(t), the k-fold integral of J from 0 (compliance unit × s^k); k = 0 is J(t)."""
        t = _times(t)
        terms = self.creep_terms()
        if terms is not None:
            return evaluate_terms(terms, t, k)
        return invert(lambda s: 1.0 / (s ** (1 + k) * self.modulus_s(s)), t)

    def relaxation(self, t: ArrayLike) -> np.ndarray:
        """Relaxation modulus G(t) (stiffness unit) at times ``t`` > 0 (s)."""
        return self.relaxation_integral(t, 0)

    def creep(self, t: ArrayLike) -> np.ndarray:
        """Creep compliance J(t) (1/stiffness unit) at times ``t`` ≥ 0 (s)."""
        return self.creep_integral(t, 0)
