"""Poles and zeros of a sampled impedance, by AAA rational approximation (docs/theory.md, "Poles, modes and stability").

The bearing's modes under load control are the poles of its compliance
sC(s) = 1/K*(s) (the zeros of K*); the impedance's own poles are its modes at fixed
slider height.  Both must lie in the open left half plane for decaying motion.
:func:`rational_poles` fits an AAA rational approximant to sC(iω) sampled over the
band and returns its poles and zeros, ordered by real part (nearest the imaginary
axis first).

Fractional chains.  On the principal Riemann sheet of s^α (cut on the negative real
axis) 1 + (sν)^α = 0 has no root when α < 1 (it needs |arg s| = π/α > π), so a
fractional element has no pole there; its decay is algebraic, from the branch point
at s = 0.  An AAA approximant represents the cut by poles strung along the negative
real axis, down to about the lowest sampled ω: for such a chain the "nearest pole"
it reports is a property of the band, not a mode.  For Re s ≥ 0 every term
1/(K_n(1 + (sν_n)^α_n)) has a positive real part (|arg (sν)^α| ≤ απ/2 < π/2), so
Re sC(s) > 0 there: a fitted chain can have neither poles nor zeros in the closed
right half plane, and K'(ω) = Re K* > 0 for every ω.

References
----------
Y. Nakatsukasa, O. Sète, L. N. Trefethen, "The AAA algorithm for rational
approximation", SIAM J. Sci. Comput. 40 (2018) A1494; docs/theory.md, "Fractional Kelvin–Voigt models".
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from porolube.errors import UserInputError

#: SciPy's Froissart-doublet test: a pole whose residue, over its distance to the nearest
#: sample, is below this times the geometric mean of |f| is spurious (SciPy's default)
CLEANUP_TOL = 1e-13
#: :func:`aaa` runs SciPy's clean-up wherever the same test with this looser tolerance flags
#: a pole, so it never skips a clean-up that SciPy's own test would do
CLEANUP_GATE = 100.0


def aaa(z: np.ndarray, f: np.ndarray, *, rtol: float, max_terms: int):
    """SciPy's AAA approximant of f(z) with its Froissart-doublet clean-up, run only where needed.

    The result is SciPy's ``AAA(z, f, rtol=…, max_terms=…)`` with the default clean-up.  That
    clean-up takes its threshold from ``scipy.stats.gmean``, whose first use imports
    scipy.stats: 0.6 s of a harmonic run that otherwise never needs it.  So the approximant is
    built without the clean-up, the same test is applied first with a :data:`CLEANUP_GATE`
    times looser tolerance (the geometric mean taken by numpy), and SciPy's clean-up runs,
    unchanged, only where that flags a pole.  Where it flags none, SciPy's would have found
    none either and changed nothing.
    """
    from scipy.interpolate import AAA

    a = AAA(z, f, rtol=rtol, max_terms=max_terms, clean_up=False)
    poles = np.asarray(a.poles())
    if poles.size:
        with np.errstate(divide="ignore", invalid="ignore"):
            scale = np.exp(np.mean(np.log(np.abs(f))))
            distance = np.min(np.abs(np.subtract.outer(poles, z)), axis=1)
            flagged = np.abs(np.asarray(a.residues())) / distance < CLEANUP_GATE * CLEANUP_TOL * scale
        if not np.isfinite(scale) or np.any(flagged):
            a.clean_up(CLEANUP_TOL)
    return a


@dataclass(frozen=True, eq=False)
class PoleReport:
    """Rational-approximant singularities of an impedance sampled on s = iω.

    Attributes
    ----------
    modes : ndarray — poles of sC(s) = 1/K*(s), i.e. zeros of K*, sorted by real part,
        largest first (1/s)
    impedance_poles : ndarray — poles of K*(s) (zeros of sC), same order (1/s)
    approximation_error : float — max |r(iω) − sC(iω)| / max |sC| over the samples
    degree : int — the AAA approximant's type (m − 1, m − 1)
    unconfirmed_modes : ndarray — poles of the full-sample approximant that the two
        half-sample approximants do not reproduce: not determined by the samples (1/s)
    unconfirmed_impedance_poles : ndarray — likewise for the zeros (1/s)
    """

    modes: np.ndarray
    impedance_poles: np.ndarray
    approximation_error: float
    degree: int
    unconfirmed_modes: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))
    unconfirmed_impedance_poles: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=complex))

    @property
    def nearest_mode(self) -> complex | None:
        """The mode nearest the imaginary axis (largest real part), or None (1/s)."""
        return complex(self.modes[0]) if self.modes.size else None

    @property
    def nearest_impedance_pole(self) -> complex | None:
        """The impedance pole nearest the imaginary axis, or None (1/s)."""
        return complex(self.impedance_poles[0]) if self.impedance_poles.size else None

    @property
    def unstable(self) -> np.ndarray:
        """Modes and impedance poles with a non-negative real part (flagged)."""
        both = np.concatenate([self.modes, self.impedance_poles])
        return both[both.real >= 0.0]

    def to_dict(self) -> dict:
        def c(z):
            return None if z is None else [z.real, z.imag]

        return {
            "nearest_mode_per_s": c(self.nearest_mode),
            "nearest_impedance_pole_per_s": c(self.nearest_impedance_pole),
            "n_modes": int(self.modes.size),
            "n_impedance_poles": int(self.impedance_poles.size),
            "non_negative_real_part": [[z.real, z.imag] for z in self.unstable],
            "n_unconfirmed_modes": int(self.unconfirmed_modes.size),
            "n_unconfirmed_impedance_poles": int(self.unconfirmed_impedance_poles.size),
            "unconfirmed_non_negative_real_part": [
                [z.real, z.imag] for z in np.concatenate([self.unconfirmed_modes, self.unconfirmed_impedance_poles])
                if z.real >= 0.0
            ],
            "aaa_degree": self.degree,
            "aaa_relative_error": self.approximation_error,
        }


def rational_poles(
    omega: ArrayLike, impedance: ArrayLike, *, rtol: float = 1e-11, max_terms: int = 60, confirm_rtol: float = 1e-3
) -> PoleReport:
    """Poles and zeros of an AAA rational approximant of sC(iω) = 1/K*(iω).

    The compliance form is approximated (not K*) because the slow modes, those
    nearest the imaginary axis, dominate it at low ω, where sC is largest.
    Froissart doublets (spurious pole–zero pairs with tiny residues) are removed by
    SciPy's clean-up (:func:`aaa`).  Pole locations of a function with many closely spaced poles
    are ill-determined by samples on the imaginary axis alone, so each singularity is
    *confirmed* only if the approximants of the even- and of the odd-indexed samples
    both reproduce it within ``confirm_rtol`` (relative); the rest are reported apart,
    as unconfirmed.

    Parameters
    ----------
    omega : array_like — sample frequencies (rad/s), > 0
    impedance : array_like — K*(ω) there (N/m²), complex
    rtol : float — AAA relative tolerance
    max_terms : int — at most this many support points
    confirm_rtol : float — relative distance within which the half-sample fits must agree

    Returns
    -------
    PoleReport

    References
    ----------
    Nakatsukasa, Sète, Trefethen (2018); module docstring.
    """
    omega = np.asarray(omega, dtype=float)
    k = np.asarray(impedance, dtype=complex)
    if omega.shape != k.shape or omega.ndim != 1 or omega.size < 4:
        raise UserInputError("poles: omega and impedance must be 1-D, of equal length ≥ 4")
    z = 1j * omega
    f = 1.0 / k
    # scale s to O(1) on a log-centred band; the approximant is invariant otherwise
    scale = float(np.sqrt(omega.min() * omega.max()))
    def fit(sel):
        a = aaa(z[sel] / scale, f[sel], rtol=rtol, max_terms=max_terms)
        return a, np.asarray(a.poles()) * scale, np.asarray(a.roots()) * scale

    r, poles, zeros = fit(slice(None))
    _, poles_even, zeros_even = fit(slice(0, None, 2))
    _, poles_odd, zeros_odd = fit(slice(1, None, 2))
    err = float(np.max(np.abs(r(z / scale) - f)) / np.max(np.abs(f)))

    def split(p, a, b):
        p = p[np.isfinite(p)]

        def near(q, x):
            return q.size > 0 and np.min(np.abs(q - x)) <= confirm_rtol * abs(x)

        ok = np.array([near(a, x) and near(b, x) for x in p], dtype=bool)
        order = np.argsort(-p.real)
        p, ok = p[order], ok[order]
        return p[ok], p[~ok]

    modes, modes_bad = split(poles, poles_even, poles_odd)
    imp, imp_bad = split(zeros, zeros_even, zeros_odd)
    return PoleReport(
        modes=modes,
        impedance_poles=imp,
        approximation_error=err,
        degree=int(len(r.support_points) - 1),
        unconfirmed_modes=modes_bad,
        unconfirmed_impedance_poles=imp_bad,
    )


@dataclass(frozen=True, eq=False)
class ChainSingularities:
    """Singularities of a fractional Kelvin–Voigt chain on the principal sheet of s^α.

    Attributes
    ----------
    modes : ndarray — poles of sC(s) (zeros of K*): s = −1/ν_n of the classical
        (α = 1) elements, largest real part first (1/s)
    impedance_poles : ndarray — zeros of sC(s) (poles of K*) found on the principal
        sheet, |arg s| < π, largest real part first (1/s)
    branch_point : bool — True when some α_n < 1: a branch point at s = 0 (the cut
        along the negative real axis) and algebraic, not exponential, decay
    """

    modes: np.ndarray
    impedance_poles: np.ndarray
    branch_point: bool

    @property
    def unstable(self) -> np.ndarray:
        """Modes and impedance poles with a non-negative real part (1/s)."""
        both = np.concatenate([self.modes, self.impedance_poles])
        return both[both.real >= 0.0]

    def to_dict(self) -> dict:
        def first(a):
            return None if a.size == 0 else [float(a[0].real), float(a[0].imag)]

        return {
            "nearest_mode_per_s": first(self.modes),
            "nearest_impedance_pole_per_s": first(self.impedance_poles),
            "n_modes": int(self.modes.size),
            "n_impedance_poles": int(self.impedance_poles.size),
            "branch_point_at_zero": self.branch_point,
            "non_negative_real_part": [[float(z.real), float(z.imag)] for z in self.unstable],
        }


def chain_singularities(chain, *, starts_per_decade: int = 2, tol: float = 1e-12) -> ChainSingularities:
    """Modes and impedance poles of a fitted chain, on the principal sheet.

    The modes are exact (−1/ν_n of each α_n = 1 element; a fractional element has
    none on the principal sheet).  The zeros of sC(s) = Σ 1/(K_n(1 + (sν_n)^α_n))
    are searched by Newton's method in log s = u + iφ (the principal sheet is the
    strip |φ| < π) from starts on a grid of |s| (``starts_per_decade`` per decade,
    spanning the chain's 1/ν_n by two decades either side) and φ ∈ (π/2, π); roots
    in the upper half plane are kept with their conjugates.  No root can lie in
    Re s ≥ 0 (module docstring), so the search covers π/2 < φ < π only.

    Parameters
    ----------
    chain : porolube.rheology.Chain (or one element)
    starts_per_decade : int — Newton starts per decade of |s|
    tol : float — relative Newton step for convergence

    Returns
    -------
    ChainSingularities

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models"; module docstring.
    """
    elements = tuple(getattr(chain, "elements", (chain,)))
    K = np.array([e.K_f for e in elements])
    nu = np.array([e.nu for e in elements])
    al = np.array([e.alpha for e in elements])
    modes = np.sort(-1.0 / nu[al == 1.0])[::-1].astype(complex)

    def g_and_dg(w):
        """sC and d(sC)/d(log s) at log s = w."""
        x = np.exp(al * (w + np.log(nu)))  # (sν)^α on the principal sheet
        g = np.sum(1.0 / (K * (1.0 + x)))
        dg = np.sum(-al * x / (K * (1.0 + x) ** 2))
        return g, dg

    lo = np.log(1.0 / nu.max()) - 2.0 * np.log(10.0)
    hi = np.log(1.0 / nu.min()) + 2.0 * np.log(10.0)
    radii = np.linspace(lo, hi, max(2, int(np.ceil((hi - lo) / np.log(10.0) * starts_per_decade)) + 1))
    roots: list[complex] = []
    for r in radii:
        for phi in np.linspace(0.52, 0.98, 6) * np.pi:
            w = complex(r, phi)
            for _ in range(60):
                g, dg = g_and_dg(w)
                if dg == 0:
                    break
                step = g / dg
                w -= step
                if not (abs(w.imag) < np.pi + 1.0 and np.isfinite(w)):
                    break
                if abs(step) <= tol * max(1.0, abs(w)):
                    g, _ = g_and_dg(w)
                    # φ = π is the negative real axis: a real root of a classical chain
                    if 0.0 < w.imag <= np.pi * (1.0 + 1e-10) and abs(g) <= 1e-9 * np.sum(1.0 / K):
                        s = np.exp(complex(w.real, min(w.imag, np.pi)))
                        s = complex(s.real, 0.0) if abs(s.imag) <= 1e-10 * abs(s) else s
                        if all(abs(s - q) > 1e-8 * abs(s) for q in roots):
                            roots.append(complex(s))
                    break
    found = np.array(roots + [z.conjugate() for z in roots if z.imag != 0.0], dtype=complex)
    found = found[np.argsort(-found.real, kind="stable")]
    return ChainSingularities(modes=modes, impedance_poles=found, branch_point=bool(np.any(al < 1.0)))
