"""Fractional Kelvin–Voigt elements and series chains (docs/theory.md, "Fractional Kelvin–Voigt models").

One element is a spring K_f in parallel with a spring-pot of order α and time
constant ν.  Its creep compliance and impedance are

    C(t)  = (1/K_f) [1 − E_α(−(t/ν)^α)]
    sC(s) = (1/K_f) / (1 + (ν s)^α)
    K*(ω) = K_f (1 + (iων)^α)

Elements in series add compliances.  A chain may also hold a spring in series
(an instantaneous compliance C₀) and a dashpot in series (flow t/η):

    C(t)  = C₀ + Σ_n C_n(t) + t/η
    sC(s) = C₀ + Σ_n sC_n(s) + 1/(ηs)
    1/K*(ω) = C₀ + Σ_n 1/(K_n (1 + (iων_n)^α_n)) + 1/(iωη)

Each record yields every view of itself, so the time and frequency views cannot
drift apart.  Stiffness units follow the data: N/m for compliance in m/N, N/m²
per unit depth for m²/N (the docstrings say N/m for short).
"""
from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Iterable

import numpy as np
from numpy.typing import ArrayLike

from porolube.errors import UserInputError
from porolube.rheology.mittag_leffler import creep_shape
from porolube.rheology.views import MLTerm, TimeViews


class Views(ABC):
    """Frequency-domain views derived from ``impedance`` (shared by every model)."""

    @abstractmethod
    def impedance(self, omega: ArrayLike) -> np.ndarray:
        """K*(ω), complex, in the model's stiffness unit; each model defines it."""

    def storage(self, omega: ArrayLike) -> np.ndarray:
        """Storage stiffness K'(ω) = Re K*(ω) (N/m); ``omega`` in rad/s."""
        return self.impedance(omega).real

    def loss(self, omega: ArrayLike) -> np.ndarray:
        """Loss stiffness K''(ω) = Im K*(ω) (N/m); ``omega`` in rad/s."""
        return self.impedance(omega).imag

    def damping(self, omega: ArrayLike) -> np.ndarray:
        """Damping B(ω) = K''(ω)/ω (N·s/m); ``omega`` > 0 in rad/s."""
        omega = np.asarray(omega, dtype=float)
        return self.loss(omega) / omega

    def loss_tangent(self, omega: ArrayLike) -> np.ndarray:
        """Loss tangent K''/K' (dimensionless)."""
        k = self.impedance(omega)
        return k.imag / k.real


@dataclass(frozen=True)
class FractionalKelvinVoigt(Views):
    """A fractional Kelvin–Voigt element.

    Attributes
    ----------
    K_f : float — spring stiffness per unit depth (N/m), > 0
    nu : float — time constant ν (s), > 0
    alpha : float — spring-pot order α, 0 < α ≤ 1 (α = 1 is the classical dashpot)

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models".
    """

    K_f: float
    nu: float
    alpha: float = 1.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.K_f) and self.K_f > 0):
            raise UserInputError(f"K_f must be positive and finite, got {self.K_f!r}")
        if not (np.isfinite(self.nu) and self.nu > 0):
            raise UserInputError(f"nu must be positive and finite, got {self.nu!r}")
        if not (0 < self.alpha <= 1):
            raise UserInputError(f"alpha must lie in (0, 1], got {self.alpha!r}")

    @property
    def static_stiffness(self) -> float:
        """K*(0) = K_f (N/m)."""
        return float(self.K_f)

    def compliance(self, t: ArrayLike) -> np.ndarray:
        """Creep compliance C(t) (m/N) at times ``t`` ≥ 0 (s)."""
        t = np.asarray(t, dtype=float)
        if np.any(t < 0):
            raise UserInputError("times must be non-negative")
        # G = 1 − E_α(−(t/ν)^α): the series branch sums it without the cancellation
        # of 1 − E_α at small t (and α = 1 is −expm1)
        G, _, _ = creep_shape(np.ravel(t / self.nu), self.alpha)
        return G.reshape(t.shape) / self.K_f

    def s_compliance(self, s: ArrayLike) -> np.ndarray:
        """s·C(s), the Laplace transform of C(t) times s (m/N), for complex ``s`` (1/s)."""
        s = np.asarray(s, dtype=complex)
        return (1.0 / self.K_f) / (1.0 + (self.nu * s) ** self.alpha)

    def impedance(self, omega: ArrayLike) -> np.ndarray:
        """Mechanical impedance K*(ω) = K_f (1 + (iων)^α) (N/m); ``omega`` in rad/s."""
        omega = np.asarray(omega, dtype=float)
        return self.K_f * (1.0 + (1j * omega * self.nu) ** self.alpha)


def KelvinVoigt(stiffness: float, tau: float) -> FractionalKelvinVoigt:
    """The classical Kelvin–Voigt element: spring ``stiffness`` (N/m), time ``tau`` = B/K (s)."""
    return FractionalKelvinVoigt(K_f=stiffness, nu=tau, alpha=1.0)


@dataclass(frozen=True)
class Chain(Views, TimeViews):
    """Fractional Kelvin–Voigt elements in series, optionally with a series spring and dashpot.

    Attributes
    ----------
    elements : tuple of FractionalKelvinVoigt
    C0 : float — instantaneous compliance of a spring in series (m/N), ≥ 0; 0: none
    eta : float — viscosity of a dashpot in series (N·s/m), > 0; ``inf``: no flow

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models", "Spring and dashpot in series".
    """

    elements: tuple[FractionalKelvinVoigt, ...]
    C0: float = 0.0
    eta: float = math.inf

    def __init__(self, elements: Iterable[FractionalKelvinVoigt], C0: float = 0.0, eta: float = math.inf):
        elements = tuple(elements)
        if not elements:
            raise UserInputError("a chain needs at least one element")
        C0, eta = float(C0), float(eta)
        if not (math.isfinite(C0) and C0 >= 0):
            raise UserInputError(f"C0 must be non-negative and finite, got {C0!r}")
        if not (eta > 0 and not math.isnan(eta)):
            raise UserInputError(f"eta must be positive (inf for no flow), got {eta!r}")
        object.__setattr__(self, "elements", elements)
        object.__setattr__(self, "C0", C0)
        object.__setattr__(self, "eta", eta)

    def __len__(self) -> int:
        return len(self.elements)

    def __iter__(self):
        return iter(self.elements)

    @property
    def has_spring(self) -> bool:
        """A series spring (C₀ > 0)."""
        return self.C0 > 0

    @property
    def has_flow(self) -> bool:
        """A series dashpot (η finite): C(t) grows without bound."""
        return math.isfinite(self.eta)

    @property
    def fluidity(self) -> float:
        """1/η (m/(N·s)); 0 without flow."""
        return 1.0 / self.eta

    def sorted(self) -> "Chain":
        """The same chain with its elements ordered by time constant ν."""
        return Chain(sorted(self.elements, key=lambda e: e.nu), self.C0, self.eta)

    @property
    def static_stiffness(self) -> float:
        """K*(0) = 1 / (C₀ + Σ 1/K_n) (N/m), the series stiffness; 0 with flow."""
        if self.has_flow:
            return 0.0
        return 1.0 / (self.C0 + sum(1.0 / e.K_f for e in self.elements))

    def compliance(self, t: ArrayLike) -> np.ndarray:
        """Creep compliance C(t) = C₀ + Σ C_n(t) + t/η (m/N) at times ``t`` (s).

        C₀ acts from t = 0⁺: a sample at t = 0 gets C₀ (the load is on).
        """
        t = np.asarray(t, dtype=float)
        return self.C0 + sum(e.compliance(t) for e in self.elements) + t / self.eta

    def s_compliance(self, s: ArrayLike) -> np.ndarray:
        """s·C(s) = C₀ + Σ s·C_n(s) + 1/(ηs) (m/N)."""
        s = np.asarray(s, dtype=complex)
        total = self.C0 + sum(e.s_compliance(s) for e in self.elements)
        return total + 1.0 / (self.eta * s) if self.has_flow else total

    def impedance(self, omega: ArrayLike) -> np.ndarray:
        """K*(ω) with 1/K* = C₀ + Σ 1/(K_n (1 + (iων_n)^α_n)) + 1/(iωη) (N/m)."""
        omega = np.asarray(omega, dtype=float)
        return 1.0 / self.s_compliance(1j * omega)

    def frequency_response(self, omega: ArrayLike, derivatives: bool = False):
        """K*(iω) and, with ``derivatives``, its derivatives in (ln K_n, ln ν_n, α_n) of every
        element, then ln C₀ and ln η (where the chain has them).  With Z = 1/K* =
        C₀ + Σ z_n + 1/(iωη), z_n = 1/(K_n(1 + u_n)), u_n = (iων_n)^α_n: ∂K*/∂p = −K*² ∂Z/∂p,
        ∂z/∂ln K = −z, ∂z/∂ln ν = −z α u/(1 + u), ∂z/∂α = −z u (ln ων + iπ/2)/(1 + u).

        Returns
        -------
        (K*, [∂K*/∂p, …]) — the list empty without ``derivatives``.
        """
        omega = np.asarray(omega, dtype=float)
        with np.errstate(divide="ignore"):
            return self.response_s(np.log(omega) + 0.5j * math.pi, derivatives, log_given=True)

    def response_s(self, s: ArrayLike, derivatives: bool = False, log_given: bool = False):
        """K*(s) at complex ``s`` (1/s) and, with ``derivatives``, its derivatives as in
        :meth:`frequency_response` (ln(iω) replaced by ln s); ``log_given``: ``s`` holds ln s."""
        log_s = np.asarray(s, dtype=complex) if log_given else np.log(np.asarray(s, dtype=complex))
        Z = np.full(log_s.shape, self.C0, dtype=complex)
        dZ = []
        for e in self.elements:
            log_iwnu = log_s + math.log(e.nu)
            u = np.exp(e.alpha * log_iwnu)
            z = 1.0 / (e.K_f * (1.0 + u))
            Z = Z + z
            if derivatives:
                share = u / (1.0 + u)
                dZ += [-z, -z * e.alpha * share, -z * share * log_iwnu]
        if self.C0 > 0 and derivatives:
            dZ.append(np.full(log_s.shape, self.C0, dtype=complex))
        if self.has_flow:
            flow = 1.0 / (np.exp(log_s) * self.eta)
            Z = Z + flow
            if derivatives:
                dZ.append(-flow)
        K = 1.0 / Z
        return K, [-K * K * d for d in dZ]

    # the time views of porolube.rheology.views: J(t) and its integrals in closed form
    # (1 − E_α(−(t/ν)^α) = (t/ν)^α E_{α,1+α}(−(t/ν)^α), no cancellation), G(t) by the Talbot rule
    def modulus_s(self, s: ArrayLike) -> np.ndarray:
        """K*(s) = 1/(s C(s)) (N/m) at complex ``s`` (1/s)."""
        return 1.0 / self.s_compliance(s)

    def creep_terms(self) -> tuple[MLTerm, ...]:
        terms = [MLTerm(self.C0, 0.0, 1.0, 1.0)] if self.C0 > 0 else []
        for e in self.elements:
            lam = e.nu ** (-e.alpha)
            terms.append(MLTerm(lam / e.K_f, lam, e.alpha, 1.0 + e.alpha))
        if self.has_flow:
            terms.append(MLTerm(1.0 / self.eta, 0.0, 1.0, 2.0))
        return tuple(terms)
