"""The harmonic analysis of a bearing: direct K*(ω), its poles and modes, and the fit against it.

The linear algebra is :mod:`porolube.coupled.harmonic`; this module runs it for a model's
steady state over a band of ω, finds the poles and modes of the sampled compliance
(AAA, :mod:`porolube.rheology.poles`), and, given the creep test and its fitted chain,
compares the two routes to the bearing's linear response: the fitted chain's K*(ω)
against the direct one decade by decade, and the creep compliance against the inverse
Laplace transform of 1/(s K*(s)).

References
----------
docs/theory.md, "Fractional Kelvin–Voigt models" (K* = 1/(sC(s))), "Frequency domain" (direct impedance); docs/validation.md (errors relative to each
part's own direct value).
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from porolube.coupled.harmonic import HarmonicResult, RigidLinearSystem, harmonic_impedance, inverted_compliance
from porolube.rheology.poles import chain_singularities, rational_poles

#: Only sampled times after this are compared with the inverted compliance (docs/validation.md).
CREEP_CHECK_AFTER_S = 1e-6
#: Flexible pads: at most this many sampled times (evenly by index) are inverted, 12 pad solves each.
CREEP_CHECK_SAMPLES = 80


@dataclass(frozen=True)
class DecadeError:
    """Largest relative errors of a fitted K*(ω) against the direct one within one decade of ω.

    Attributes
    ----------
    omega_low, omega_high : float — the decade [ω_low, ω_high] (rad/s)
    max_relative_error : float — max |K*_fit − K*| / |K*| (dimensionless)
    max_storage_error : float — max |K′_fit − K′| / |K′|: relative to the direct storage itself
    max_loss_error : float — max |K″_fit − K″| / |K″|: relative to the direct loss itself
    """

    omega_low: float
    omega_high: float
    max_relative_error: float
    max_storage_error: float
    max_loss_error: float

    def to_dict(self) -> dict:
        return {
            "omega_low_rad_s": self.omega_low,
            "omega_high_rad_s": self.omega_high,
            "max_relative_error": self.max_relative_error,
            "max_storage_error_rel_to_storage": self.max_storage_error,
            "max_loss_error_rel_to_loss": self.max_loss_error,
        }


def fit_error_table(model, direct: HarmonicResult) -> tuple[DecadeError, ...]:
    """Per-decade largest relative error of a fitted model's K*(ω) against the direct one.

    The complex error is relative to |K*|; the storage and loss errors are each relative to
    their own direct value, so a fitted K′ that is 267 times the direct one where K″
    dominates reads as 266, not as 2.5e-4.

    Parameters
    ----------
    model : any record with ``impedance(omega)`` (a fitted :class:`porolube.rheology.Chain`)
    direct : HarmonicResult

    Returns
    -------
    tuple of DecadeError — one per whole decade spanned by ``direct.omega``

    References
    ----------
    docs/theory.md, "Frequency domain"; docs/validation.md.
    """
    omega = direct.omega
    fit = np.asarray(model.impedance(omega), dtype=complex)
    ref = direct.impedance
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.abs(fit - ref) / np.abs(ref)
        rel_re = np.abs(fit.real - ref.real) / np.abs(ref.real)
        rel_im = np.abs(fit.imag - ref.imag) / np.abs(ref.imag)
    lo = int(np.floor(np.log10(omega.min()) + 1e-9))
    hi = int(np.ceil(np.log10(omega.max()) - 1e-9))
    rows = []
    for k in range(lo, hi):
        a, b = 10.0**k, 10.0 ** (k + 1)
        sel = (omega >= a * (1 - 1e-12)) & (omega <= b * (1 + 1e-12))
        if not np.any(sel):
            continue
        rows.append(DecadeError(a, b, float(rel[sel].max()), float(rel_re[sel].max()), float(rel_im[sel].max())))
    return tuple(rows)


@dataclass(frozen=True, eq=False)
class HarmonicAnalysis:
    """The direct impedance of one bearing and, with a creep test, its comparison with the fit.

    Attributes
    ----------
    system : RigidLinearSystem or FlexibleLinearSystem — linearised about the steady state
    direct : HarmonicResult — K*(ω) (N/m², per unit depth)
    modes : ndarray — load-controlled modes (1/s): rigid pads, the exact pencil mode −K/B;
        flexible pads, the AAA modes of ``direct_poles``
    direct_poles : PoleReport — AAA poles and zeros of the direct sC(iω)
    fit : ChainFit or None — the creep run's automatic fit
    fit_table : tuple of DecadeError — fitted vs direct K* per decade (with a fit)
    fit_poles : ChainSingularities or None — the fitted chain's modes and impedance poles
    creep_deviation : float or None — max |C_creep/C_inverted − 1| over sampled t > 1e-6 s,
        at the case's ΔW (includes the film's nonlinearity at that ΔW)
    creep_samples : int — sampled times in ``creep_deviation``
    delta_W : float or None — the creep test's ΔW (N/m)
    seconds : float — wall-clock time (s)
    """

    system: object = field(repr=False)
    direct: HarmonicResult = field(repr=False)
    modes: np.ndarray = field(repr=False)
    direct_poles: object = field(repr=False)
    fit: object = field(default=None, repr=False)
    fit_table: tuple = ()
    fit_poles: object = field(default=None, repr=False)
    creep_deviation: float | None = None
    creep_samples: int = 0
    delta_W: float | None = None
    seconds: float = 0.0

    def __repr__(self) -> str:
        w = self.direct.omega
        fit = f", fit of {self.fit.n_elements} element(s) compared" if self.fit is not None else ""
        return (f"<HarmonicAnalysis K*(ω) at {w.size} frequencies, {w.min():.3g}–{w.max():.3g} rad/s, "
                f"{'stable' if self.stable else 'NOT stable'}{fit}>")

    @property
    def stable(self) -> bool:
        """Every load-controlled mode decays (Re s < 0)."""
        return bool(np.all(self.modes.real < 0))

    def to_dict(self) -> dict:
        """The ``harmonic`` block of ``result.json`` (SI, unit-suffixed keys)."""
        record = {"direct": self.direct.to_dict()}
        if isinstance(self.system, RigidLinearSystem):
            k, b = self.system.coefficients()
            record |= {"static_stiffness_N_per_m2": k, "damping_Ns_per_m2": b}
        record |= {
            "modes_per_s": [[z.real, z.imag] for z in self.modes],
            "modes_stable": self.stable,
            "direct_poles": self.direct_poles.to_dict(),
            "seconds": self.seconds,
        }
        if self.fit is not None:
            fitted = self.fit.chain.impedance(self.direct.omega)
            record["fit_error_per_decade"] = [r.to_dict() for r in self.fit_table]
            record["fitted_storage_positive"] = bool(np.all(fitted.real > 0))
            record["fitted_poles"] = self.fit_poles.to_dict()
        if self.creep_deviation is not None:
            record["creep_vs_inverted"] = {
                "max_relative_deviation": self.creep_deviation,
                "after_s": CREEP_CHECK_AFTER_S,
                "n_sampled_times": self.creep_samples,
                "delta_W_N_per_m": self.delta_W,
                "note": "includes the film's nonlinearity at this ΔW (linear theory: deviation ∝ ΔW)",
            }
        return record


def harmonic_analysis(model, steady, *, omega: ArrayLike | None = None, creep=None, fit=None) -> HarmonicAnalysis:
    """Direct K*(ω) of a bearing model about ``steady``; with a creep test and fit, the comparison.

    Parameters
    ----------
    model : porolube.coupled.models.BearingModel
    steady : SteadyResult — the model's steady state
    omega : array_like, optional — ω (rad/s); default 1e-4 … 1e6, 201 points
    creep : CreepResult, optional — the creep test (compared with the inverted compliance)
    fit : ChainFit, optional — a successful fit of ``creep`` (compared decade by decade)

    Returns
    -------
    HarmonicAnalysis

    Raises
    ------
    UserInputError — a cavitated Swift–Stieber film
    ConvergenceError — a non-finite K* (singular linearised system)

    References
    ----------
    docs/theory.md, "Frequency domain", "Fractional Kelvin–Voigt models".
    """
    clock = time.perf_counter()
    system = model.linearise(steady)
    direct = harmonic_impedance(system, omega, configuration=model.case.configuration)
    direct_poles = rational_poles(direct.omega, direct.impedance)
    extra: dict = {}
    if creep is not None:
        late = np.flatnonzero(creep.t > CREEP_CHECK_AFTER_S)
        # every sampled time for the rigid pads; at most CREEP_CHECK_SAMPLES for the flexible ones
        if model.kind == "flexible" and late.size > CREEP_CHECK_SAMPLES:
            late = late[np.unique(np.linspace(0, late.size - 1, CREEP_CHECK_SAMPLES).round().astype(int))]
        if late.size:
            inverted = inverted_compliance(system.impedance, creep.t[late])
            extra |= dict(creep_deviation=float(np.max(np.abs(creep.C[late] / inverted - 1.0))),
                          creep_samples=int(late.size), delta_W=float(creep.delta_W))
    if fit is not None:
        extra |= dict(fit=fit, fit_table=fit_error_table(fit.chain, direct), fit_poles=chain_singularities(fit.chain))
    return HarmonicAnalysis(
        system=system, direct=direct, modes=model.modes(system, direct_poles), direct_poles=direct_poles,
        seconds=time.perf_counter() - clock, **extra,
    )
