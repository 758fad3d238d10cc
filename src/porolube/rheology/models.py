"""Fractional Kelvin–Voigt elements and series chains (SPEC §8).

One element is a spring K_f in parallel with a spring-pot of order α and time
constant ν.  Its creep compliance and impedance are

    C(t)  = (1/K_f) [1 − E_α(−(t/ν)^α)]
    sC(s) = (1/K_f) / (1 + (ν s)^α)
    K*(ω) = K_f (1 + (iων)^α)

Elements in series add compliances.  Each record yields every view of itself,
so the time and frequency views cannot drift apart.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np
from numpy.typing import ArrayLike

from porolube.errors import UserInputError
from porolube.rheology.mittag_leffler import mittag_leffler


class _Views:
    """Frequency-domain views derived from ``impedance`` (shared by every model)."""

    def impedance(self, omega: ArrayLike) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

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
class FractionalKelvinVoigt(_Views):
    """A fractional Kelvin–Voigt element.

    Attributes
    ----------
    K_f : float — spring stiffness per unit depth (N/m), > 0
    nu : float — time constant ν (s), > 0
    alpha : float — spring-pot order α, 0 < α ≤ 1 (α = 1 is the classical dashpot)

    References
    ----------
    SPEC §8.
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
        x = (t / self.nu) ** self.alpha
        if self.alpha == 1.0:
            # exact and cheaper: 1 − e^(−x)
            return -np.expm1(-x) / self.K_f
        # 1 − E_α(−x) cancels for small x (relative error eps/x); the identity
        # E_α(z) = 1 + z E_{α,α+1}(z) gives it without cancellation there.
        small = x < 1.0
        one_minus_e = np.empty_like(x)
        one_minus_e[small] = x[small] * mittag_leffler(-x[small], self.alpha, 1.0 + self.alpha)
        one_minus_e[~small] = 1.0 - mittag_leffler(-x[~small], self.alpha)
        return one_minus_e / self.K_f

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
class Chain(_Views):
    """Fractional Kelvin–Voigt elements in series (compliances add).

    Attributes
    ----------
    elements : tuple of FractionalKelvinVoigt

    References
    ----------
    SPEC §8.
    """

    elements: tuple[FractionalKelvinVoigt, ...]

    def __init__(self, elements: Iterable[FractionalKelvinVoigt]):
        elements = tuple(elements)
        if not elements:
            raise UserInputError("a chain needs at least one element")
        object.__setattr__(self, "elements", elements)

    def __len__(self) -> int:
        return len(self.elements)

    def __iter__(self):
        return iter(self.elements)

    def sorted(self) -> "Chain":
        """The same chain with its elements ordered by time constant ν."""
        return Chain(sorted(self.elements, key=lambda e: e.nu))

    @property
    def static_stiffness(self) -> float:
        """K*(0) = 1 / Σ 1/K_n (N/m), the series stiffness."""
        return 1.0 / sum(1.0 / e.K_f for e in self.elements)

    def compliance(self, t: ArrayLike) -> np.ndarray:
        """Creep compliance C(t) = Σ C_n(t) (m/N) at times ``t`` (s)."""
        return sum(e.compliance(t) for e in self.elements)

    def s_compliance(self, s: ArrayLike) -> np.ndarray:
        """s·C(s) = Σ s·C_n(s) (m/N)."""
        return sum(e.s_compliance(s) for e in self.elements)

    def impedance(self, omega: ArrayLike) -> np.ndarray:
        """K*(ω) with 1/K* = Σ 1/(K_n (1 + (iων_n)^α_n)) (N/m)."""
        return 1.0 / sum(1.0 / e.impedance(omega) for e in self.elements)
