"""Direct frequency-domain impedance of the linearised bearing (issue 6).

For a small motion δh_o(t) = Re(δĥ e^{st}) about the steady state, every field
moves as e^{st} and the film's mass balances, linearised with their exact
Jacobian, become one complex linear system per s:

    A(s) δP = −b(s) δh_o,   δW = vᵀ δP,   K*(s) = −δW/δh_o = vᵀ A(s)⁻¹ b(s),

with, for a pad condensed onto the film nodes as δu_y = A_u(s) δP and
δflux = A_f(s) δP (pad → film positive; leakage δL = −δflux),

    A(s) = R_P − (R_h + s R_ḣ) A_u(s) − R_L A_f(s),   b(s) = (R_h + s R_ḣ) 1.

A rigid pad has A_u = 0, and its Darcy flow is instantaneous (A_f = −S, the
Dirichlet-to-Neumann matrix, independent of s), so A(s) = A is real and
K*(s) = K + sB exactly, the Kelvin–Voigt element of SPEC §10.  A flexible pad's
A_u(s), A_f(s) come from :class:`porolube.pad.harmonic.FrequencyPad` (complex Prony
moduli, Biot flow with s∇·u), one dense film solve per s.  This module still
solves the complex system at every s, so that the same route serves the flexible
pads, whose A(s) carries the Prony and Biot memory; the identity with
:func:`porolube.coupled.linear.linear_coefficients` is a test of the route.

Stability (SPEC §9, issue 6 §3).  The bearing's modes under load control are the
zeros of K*(s) (the poles of the compliance sC(s) = 1/K*(s)); the impedance's own
poles are the modes at fixed slider height.  For the rigid pads the modes are the
finite generalised eigenvalues of the bordered pencil
[[A, c + s d], [vᵀ, 0]] (:func:`rigid_modes`).  For any sampled impedance —
direct or fitted — :func:`porolube.rheology.poles.rational_poles` builds an AAA
rational approximant of sC(iω) over the band and returns its poles (modes) and
zeros (poles of K*); what "pole" means for a fractional chain is discussed there.

:func:`run_harmonic` and :func:`write_harmonic_outputs` are the ``porolube run
--method harmonic|both`` pipeline; :func:`plot_harmonic_comparison` draws the
fitted and direct spectra (matplotlib imported lazily).

References
----------
SPEC §4 (film), §6 (steady state), §8 (K* = 1/(sC(s))), §10 (rigid checks);
Y. Nakatsukasa, O. Sète, L. N. Trefethen, "The AAA algorithm for rational
approximation", SIAM J. Sci. Comput. 40 (2018) A1494.
"""
from __future__ import annotations

import functools

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike

from porolube.coupled.rigid import RigidBearing, rigid_system
from porolube.coupled.steady import SteadyResult, bearing_scales
from porolube.errors import ConvergenceError, UserInputError
from porolube.rheology.laplace import DEFAULT_NODES, talbot_rule
from porolube.rheology.spectrum import Spectra, default_omega, spectra

# ----------------------------------------------------------------------------- linearised rigid bearing


@dataclass(frozen=True, eq=False)
class RigidLinearSystem:
    """The film's linearised mass balances about a steady state of a rigid-pad bearing.

    A δP + (c + s d) δh_o = 0 and δW = vᵀ δP, for a motion ∝ e^{st}.

    Attributes
    ----------
    A : sparse or ndarray (n, n) — ∂R/∂P, film plus the Darcy pad's Dirichlet-to-Neumann
        matrix (m²/(s·Pa))
    c : ndarray (n,) — ∂R/∂h_o (m/s)
    d : ndarray (n,) — ∂R/∂ḣ_o (m)
    v : ndarray (n,) — load weights ∂W/∂P_i = |V_i| (m)
    """

    A: sp.csr_matrix | np.ndarray
    c: np.ndarray
    d: np.ndarray
    v: np.ndarray

    def impedance(self, s: ArrayLike) -> np.ndarray:
        """K*(s) = vᵀA⁻¹(c + s d) (N/m²) for complex ``s`` (1/s), any shape.

        One complex solve per s of the film system.  A rigid pad's A does not depend
        on s, so its complex LU factors are computed once and shared by every s
        (a flexible pad's A(s) needs one factorisation per s).
        """
        s_arr = np.asarray(s, dtype=complex)
        flat = s_arr.ravel()
        rhs = self.c[:, None] + flat[None, :] * self.d[:, None]
        if sp.issparse(self.A):
            x = spla.splu(sp.csc_matrix(self.A, dtype=complex)).solve(rhs)
        else:
            x = la.lu_solve(la.lu_factor(np.asarray(self.A, dtype=complex), check_finite=False), rhs,
                            check_finite=False)
        return (self.v @ x).reshape(s_arr.shape)

    def coefficients(self) -> tuple[float, float]:
        """(K, B): vᵀA⁻¹c (N/m²) and vᵀA⁻¹d (N·s/m²), two real solves."""
        rhs = np.column_stack([self.c, self.d])
        if sp.issparse(self.A):
            sol = spla.splu(sp.csc_matrix(self.A)).solve(rhs)
        else:
            sol = la.lu_solve(la.lu_factor(self.A, check_finite=False), rhs, check_finite=False)
        k, b = self.v @ sol
        return float(k), float(b)


def linearise_rigid(bearing: RigidBearing, steady: SteadyResult) -> RigidLinearSystem:
    """The linearised film system of a rigid-pad bearing about ``steady``.

    Parameters
    ----------
    bearing : RigidBearing
    steady : SteadyResult — from :func:`porolube.coupled.steady.solve_steady`

    Returns
    -------
    RigidLinearSystem

    Raises
    ------
    UserInputError — a Swift–Stieber bearing with a cavitated zone (its linearisation
        is not smooth; use the creep test)

    References
    ----------
    SPEC §4, §10.
    """
    if bearing.cavitation == "swift_stieber" and steady.min_pressure <= 0.0:
        raise UserInputError(
            "harmonic: the steady film has a cavitated zone (numerics.cavitation = swift_stieber); "
            "its linearisation is not smooth — use --method creep"
        )
    scales = bearing_scales(bearing, steady.load, steady.h_o)
    s = rigid_system(
        bearing, steady.P[1:-1], steady.h_o, 0.0, pressure_scale=scales.pressure, flux_scale=scales.flux
    )
    return RigidLinearSystem(A=s.dR_dP, c=np.asarray(s.dR_dh_o), d=np.asarray(s.dR_dhdot_o), v=s.load_weights)


def rigid_modes(system: RigidLinearSystem) -> np.ndarray:
    """Finite generalised eigenvalues of the load-controlled pencil (1/s).

    det([[A, c], [vᵀ, 0]] + s [[0, d], [0, 0]]) = 0: the free motions at constant
    load (δW = 0).  The pencil's s-part has rank one, so there is one finite mode,
    s = −K/B, and the rest are infinite (the film pressure is algebraic).

    References
    ----------
    SPEC §10.
    """
    A = system.A.toarray() if sp.issparse(system.A) else np.asarray(system.A)
    n = A.shape[0]
    M0 = np.block([[A, system.c[:, None]], [system.v[None, :], np.zeros((1, 1))]])
    M1 = np.zeros_like(M0)
    M1[:n, n] = system.d
    # M0 x = s (−M1) x
    w = la.eigvals(M0, -M1, check_finite=False)
    return np.sort_complex(w[np.isfinite(w)])


# ----------------------------------------------------------------------------- linearised flexible bearing


@dataclass(frozen=True, eq=False)
class FlexibleLinearSystem:
    """The film's linearised mass balances about a flexible-pad steady state, pad in the s-domain.

    A(s) = R_P − (R_h + s R_ḣ) A_u(s) − R_L A_f(s) and b(s) = (R_h + s R_ḣ) 1 (module
    docstring), with A_u, A_f the pad's interface matrices restricted to the interior
    film nodes (the end nodes carry P = 0).

    Attributes
    ----------
    R_P : ndarray (n, n) — ∂R/∂P at the interior nodes (m²/(s·Pa))
    R_h : ndarray (n, N+1) — ∂R/∂h at every node (m/s)
    R_hdot : ndarray (n, N+1) — ∂R/∂ḣ (m)
    R_L : ndarray (n, N+1) — ∂R/∂L, leakage into the pad (dimensionless)
    v : ndarray (n,) — load weights |V_i| (m)
    pad : porolube.pad.harmonic.FrequencyPad
    """

    R_P: np.ndarray
    R_h: np.ndarray
    R_hdot: np.ndarray
    R_L: np.ndarray
    v: np.ndarray
    pad: object

    def impedance(self, s: ArrayLike) -> np.ndarray:
        """K*(s) = vᵀA(s)⁻¹b(s) (N/m²) for complex ``s`` (1/s), any shape: one dense film solve
        per s, after the pad's interface at that s (the modal pad: all s in batched products;
        otherwise one pad LU per s)."""
        s_arr = np.asarray(s, dtype=complex)
        flat = s_arr.ravel()
        ones = np.ones(self.R_h.shape[1])
        b0, b1 = self.R_h @ ones, self.R_hdot @ ones  # b(s) = b0 + s b1
        projection = self._projection
        if projection is not None:  # the modal pad, projected on the film rows once
            if np.any(flat == 0):
                raise UserInputError("harmonic pad: s must be non-zero (s = 0 is the steady state)")
            # every s at once: the modal products run batched (FilmProjection.couplings), and
            # the film systems are solved as one stack
            A = self.R_P[None] - projection.couplings(flat, self.pad.phi(flat))
            x = np.linalg.solve(A, (b0[None] + flat[:, None] * b1[None])[..., None])[..., 0]
            return (x @ self.v).reshape(s_arr.shape)
        out = np.empty(flat.shape, dtype=complex)
        for j, sj in enumerate(flat):
            iface = self.pad.interface(sj)
            Rh = self.R_h + sj * self.R_hdot
            A = self.R_P - Rh @ iface.displacement[:, 1:-1] - self.R_L @ iface.flux[:, 1:-1]
            out[j] = self.v @ la.lu_solve(la.lu_factor(A, check_finite=False), b0 + sj * b1, check_finite=False)
        return out.reshape(s_arr.shape)

    @functools.cached_property
    def _projection(self):
        """The pad's modal interface projected on R_h, R_ḣ, R_L (built once), or None."""
        if getattr(self.pad, "method", None) != "modal":
            return None
        return self.pad.film_projection(self.R_h, self.R_hdot, self.R_L, slice(1, -1))


def linearise_flexible(bearing, steady) -> FlexibleLinearSystem:
    """The linearised system of a flexible-pad bearing about its steady state.

    Parameters
    ----------
    bearing : porolube.coupled.flexible.FlexibleBearing
    steady : porolube.coupled.flexible.FlexibleSteadyResult

    Raises
    ------
    UserInputError — a cavitated Swift–Stieber film

    References
    ----------
    SPEC §3–§6; module docstring.
    """
    from porolube.film.reynolds import film_jacobian
    from porolube.pad.harmonic import FrequencyPad

    if bearing.cavitation == "swift_stieber" and steady.min_pressure <= 0.0:
        raise UserInputError(
            "harmonic: the steady film has a cavitated zone (numerics.cavitation = swift_stieber); "
            "its linearisation is not smooth — use --method creep"
        )
    jac = film_jacobian(steady.P, steady.h, bearing.grid, bearing.film)
    return FlexibleLinearSystem(
        R_P=jac.dP.toarray(), R_h=jac.dh.toarray(), R_hdot=jac.dhdot.toarray(), R_L=jac.dleak.toarray(),
        v=bearing.grid.volume[1:-1].copy(), pad=FrequencyPad(bearing.pad),
    )


# ----------------------------------------------------------------------------- results


@dataclass(frozen=True, eq=False)
class HarmonicResult:
    """The direct impedance K*(ω) of a linearised bearing over a frequency band.

    Attributes
    ----------
    success : bool
    message : str
    omega : ndarray — angular frequency ω (rad/s)
    impedance : ndarray — K*(ω) (N/m per m of depth: N/m²), complex
    solves : int — complex linear solves
    configuration : str — e.g. "rigid/porous"
    """

    success: bool
    message: str
    omega: np.ndarray
    impedance: np.ndarray
    solves: int
    configuration: str = ""

    @property
    def storage(self) -> np.ndarray:
        """K'(ω) = Re K* (N/m²)."""
        return self.impedance.real

    @property
    def loss(self) -> np.ndarray:
        """K''(ω) = Im K* (N/m²)."""
        return self.impedance.imag

    def spectra(self) -> Spectra:
        """The tables in the form the fitted models give (:class:`porolube.rheology.Spectra`)."""
        return spectra(_Tabulated(self.omega, self.impedance), self.omega)

    @property
    def storage_positive(self) -> bool:
        """K'(ω) > 0 at every sampled ω (issue 6 §3)."""
        return bool(np.all(self.storage > 0))

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json)."""
        return {
            "success": self.success,
            "message": self.message,
            "n_frequencies": int(self.omega.size),
            "omega_min_rad_s": float(self.omega.min()),
            "omega_max_rad_s": float(self.omega.max()),
            "solves": self.solves,
            "storage_positive": self.storage_positive,
            "min_storage_N_per_m": float(self.storage.min()),
            "static_storage_N_per_m": float(self.storage[np.argmin(self.omega)]),
        }


class _Tabulated:
    """An impedance known at the sampled ω only (so :func:`spectra` can tabulate it)."""

    def __init__(self, omega: np.ndarray, k: np.ndarray):
        self._omega, self._k = omega, k

    def impedance(self, omega: ArrayLike) -> np.ndarray:
        omega = np.asarray(omega, dtype=float)
        if omega.shape != self._omega.shape or not np.array_equal(omega, self._omega):
            raise UserInputError("a tabulated impedance is known at its own frequencies only")
        return self._k


def harmonic_impedance(
    system: RigidLinearSystem, omega: ArrayLike | None = None, configuration: str = ""
) -> HarmonicResult:
    """K*(ω) = −δW/δh_o at s = iω, one complex solve per ω.

    Parameters
    ----------
    system : RigidLinearSystem (or any record with ``impedance(s)``)
    omega : array_like, optional — ω (rad/s), positive; default
        :func:`porolube.rheology.spectrum.default_omega` (1e-4 … 1e6, 201 points)
    configuration : str — label carried into the result

    Returns
    -------
    HarmonicResult

    Raises
    ------
    ConvergenceError — a non-finite K* (a singular linearised system)

    References
    ----------
    SPEC §8; module docstring.
    """
    omega = default_omega() if omega is None else np.asarray(omega, dtype=float)
    if omega.ndim != 1 or omega.size == 0 or not (np.all(np.isfinite(omega)) and np.all(omega > 0)):
        raise UserInputError("harmonic: omega must be a non-empty 1-D array of positive frequencies (rad/s)")
    k = np.asarray(system.impedance(1j * omega), dtype=complex)
    if not np.all(np.isfinite(k)):
        bad = omega[~np.isfinite(k)]
        raise ConvergenceError(
            f"harmonic: K*(ω) is not finite at {bad.size} frequencies (singular linearised system)",
            diagnostics={"omega_rad_s": bad.tolist()},
        )
    for arr in (omega, k):
        arr.setflags(write=False)
    return HarmonicResult(
        success=True,
        message=f"{omega.size} frequencies, one complex solve each",
        omega=omega,
        impedance=k,
        solves=int(omega.size),
        configuration=configuration,
    )


# ----------------------------------------------------------------------------- creep from K*(s)


def inverted_compliance(
    impedance_s: Callable[[np.ndarray], np.ndarray], t: ArrayLike, n_nodes: int = DEFAULT_NODES
) -> np.ndarray:
    """Creep compliance C(t) = L⁻¹[1/(s K*(s))] (m²/N, per unit depth) at times ``t`` (s).

    One evaluation of K*(s) per Talbot node (N/2 per time, the conjugate half is
    implied).  ``t`` must be positive.

    References
    ----------
    SPEC §8; :mod:`porolube.rheology.laplace`.
    """
    rule = talbot_rule(t, n_nodes)
    k = np.asarray(impedance_s(rule.s), dtype=complex)
    return rule.apply(1.0 / (rule.s * k))


# ----------------------------------------------------------------------------- fitted vs direct


@dataclass(frozen=True)
class DecadeError:
    """Maximum relative error |K*_fit − K*_direct| / |K*_direct| within one decade of ω.

    Attributes
    ----------
    omega_low, omega_high : float — the decade [ω_low, ω_high] (rad/s)
    max_relative_error : float — of the complex K* (dimensionless)
    max_storage_error : float — max |K'_fit − K'| / |K*| (dimensionless)
    max_loss_error : float — max |K''_fit − K''| / |K*| (dimensionless)
    """

    omega_low: float
    omega_high: float
    max_relative_error: float
    max_storage_error: float
    max_loss_error: float


def fit_error_table(model, direct: HarmonicResult) -> tuple[DecadeError, ...]:
    """Per-decade maximum relative error of a fitted model's K*(ω) against the direct one.

    Parameters
    ----------
    model : any record with ``impedance(omega)`` (a fitted :class:`porolube.rheology.Chain`)
    direct : HarmonicResult

    Returns
    -------
    tuple of DecadeError — one per whole decade spanned by ``direct.omega``

    References
    ----------
    Issue 6 §2.
    """
    omega = direct.omega
    fit = np.asarray(model.impedance(omega), dtype=complex)
    ref = direct.impedance
    mag = np.abs(ref)
    rel = np.abs(fit - ref) / mag
    rel_re = np.abs(fit.real - ref.real) / mag
    rel_im = np.abs(fit.imag - ref.imag) / mag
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


# ----------------------------------------------------------------------------- the run pipeline

#: Only sampled times after this are compared with the inverted compliance (issue 6).
CREEP_CHECK_AFTER_S = 1e-6
#: Flexible pads: at most this many sampled times (evenly by index) are inverted, 12 pad solves each.
CREEP_CHECK_SAMPLES = 80


@dataclass(frozen=True, eq=False)
class HarmonicRun:
    """The direct impedance of one case, and (``--method both``) its comparison with the fit.

    Attributes
    ----------
    case : porolube.io.case.Case
    bearing : RigidBearing or FlexibleBearing
    steady : SteadyResult or FlexibleSteadyResult — at W
    system : RigidLinearSystem or FlexibleLinearSystem — linearised about ``steady``
    direct : HarmonicResult — K*(ω) over :func:`default_omega`
    modes : ndarray — rigid pads: finite generalised eigenvalues of the load-controlled
        pencil; flexible pads: the AAA modes of ``direct_poles`` (1/s)
    direct_poles : PoleReport — AAA poles and zeros of the direct sC(iω)
    fit : ChainFit or None — the creep run's automatic fit (``both`` only)
    fit_table : tuple of DecadeError — fitted vs direct K* per decade (``both`` only)
    fit_poles : ChainSingularities or None — the fitted chain's modes and impedance poles
        on the principal sheet (exact modes; Newton search for the poles)
    creep_deviation : float or None — max |C_creep/C_inverted − 1| over sampled t > 1e-6 s,
        at the case's ΔW (``both`` only; includes the film's nonlinearity at that ΔW)
    creep_samples : int — how many sampled times entered ``creep_deviation``
    seconds : float — wall-clock time of the harmonic part (s)
    """

    case: object
    bearing: object
    steady: object
    system: object
    direct: HarmonicResult
    modes: np.ndarray
    direct_poles: object
    fit: object = None
    fit_table: tuple = ()
    fit_poles: object = None
    creep_deviation: float | None = None
    creep_samples: int = 0
    seconds: float = 0.0


def run_harmonic(case, rigid_run=None, omega: ArrayLike | None = None) -> HarmonicRun:
    """Direct K*(ω) of a case; with a finished creep run, also the fitted-vs-direct comparison.

    Parameters
    ----------
    case : porolube.io.case.Case — a rigid or flexible pad
    rigid_run : RigidRun or FlexibleRun, optional — reuse its bearing, steady state,
        creep test and fit (``--method both``)
    omega : array_like, optional — ω (rad/s); default 1e-4 … 1e6, 201 points

    Returns
    -------
    HarmonicRun

    Raises
    ------
    UserInputError — a cavitated Swift–Stieber film
    NoSteadyStateError — the steady state did not converge

    References
    ----------
    Issue 6; module docstring.
    """
    import time

    from porolube.coupled.run import build_bearing
    from porolube.coupled.steady import solve_steady
    from porolube.rheology.poles import chain_singularities, rational_poles

    clock = time.perf_counter()
    num = case.numerics
    flexible = case.pad.kind == "flexible"
    if rigid_run is not None:
        bearing, steady = rigid_run.bearing, rigid_run.steady
    elif flexible:
        from porolube.coupled.flexible import solve_flexible_steady
        from porolube.coupled.flexible_run import build_flexible_bearing

        bearing = build_flexible_bearing(case)
        steady = solve_flexible_steady(bearing, case.operation.load, tol=num.newton_tol, max_iter=num.max_newton)
    else:
        bearing = build_bearing(case.geometry, case.lubricant, case.operation, case.pad, num)
        steady = solve_steady(bearing, case.operation.load, tol=num.newton_tol, max_iter=num.max_newton)
    system = linearise_flexible(bearing, steady) if flexible else linearise_rigid(bearing, steady)
    direct = harmonic_impedance(system, omega, configuration=case.configuration)
    direct_poles = rational_poles(direct.omega, direct.impedance)
    extra: dict = {}
    if rigid_run is not None:
        c = rigid_run.creep
        late = np.flatnonzero(c.t > CREEP_CHECK_AFTER_S)
        # every sampled time for the rigid pads; at most CREEP_CHECK_SAMPLES for the flexible ones
        if flexible and late.size > CREEP_CHECK_SAMPLES:
            late = late[np.unique(np.linspace(0, late.size - 1, CREEP_CHECK_SAMPLES).round().astype(int))]
        inverted = inverted_compliance(system.impedance, c.t[late])
        chain = rigid_run.fit.chain
        extra = dict(
            fit=rigid_run.fit,
            fit_table=fit_error_table(chain, direct),
            fit_poles=chain_singularities(chain),
            creep_deviation=float(np.max(np.abs(c.C[late] / inverted - 1.0))),
            creep_samples=int(late.size),
        )
    return HarmonicRun(
        case=case, bearing=bearing, steady=steady, system=system, direct=direct,
        modes=direct_poles.modes if flexible else rigid_modes(system), direct_poles=direct_poles,
        seconds=time.perf_counter() - clock, **extra,
    )


def harmonic_record(run: HarmonicRun) -> dict:
    """The ``harmonic`` block of ``result.json`` (SI, unit-suffixed keys)."""
    record = {"direct": run.direct.to_dict()}
    if isinstance(run.system, RigidLinearSystem):
        k, b = run.system.coefficients()
        record |= {"static_stiffness_N_per_m": k, "damping_Ns_per_m": b}
    record |= {
        "modes_per_s": [[z.real, z.imag] for z in run.modes],
        "modes_stable": bool(np.all(run.modes.real < 0)),
        "direct_poles": run.direct_poles.to_dict(),
        "seconds": run.seconds,
    }
    if run.fit is not None:
        fitted = run.fit.chain.impedance(run.direct.omega)
        record["fit_error_per_decade"] = [
            {"omega_low_rad_s": r.omega_low, "omega_high_rad_s": r.omega_high,
             "max_relative_error": r.max_relative_error, "max_storage_error": r.max_storage_error,
             "max_loss_error": r.max_loss_error}
            for r in run.fit_table
        ]
        record["fitted_storage_positive"] = bool(np.all(fitted.real > 0))
        record["fitted_poles"] = run.fit_poles.to_dict()
        record["creep_vs_inverted"] = {
            "max_relative_deviation": run.creep_deviation,
            "after_s": CREEP_CHECK_AFTER_S,
            "n_sampled_times": run.creep_samples,
            "delta_W_N_per_m": float(run.case.load_step),
            "note": "includes the film's nonlinearity at this ΔW (linear theory: deviation ∝ ΔW)",
        }
    return record


SPECTRA_COLUMNS = ("omega_rad_s", "storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m")


def write_harmonic_outputs(run: HarmonicRun, out_dir, comment: dict, plots: bool = True) -> list:
    """Write the direct spectra, and with a fit the side-by-side spectra, error table and figure.

    Files: ``spectra_direct.csv`` (the columns of ``spectra.csv``); with a fit also
    ``spectra_fitted_vs_direct.csv``, ``fit_error.csv`` and
    ``harmonic_comparison.png``/``.pdf``.  Every file is written atomically with the
    provenance ``comment`` lines.

    Returns
    -------
    list of Path
    """
    from pathlib import Path

    from porolube.io.provenance import atomic_savefig, atomic_write_text, csv_text

    out = Path(out_dir)
    d = run.direct.spectra()
    files = [atomic_write_text(out / "spectra_direct.csv",
                               csv_text(list(SPECTRA_COLUMNS), [d.omega, d.storage, d.loss, d.damping], comment))]
    if run.fit is None:
        return files
    f = spectra(run.fit.chain, d.omega)
    files.append(atomic_write_text(out / "spectra_fitted_vs_direct.csv", csv_text(
        ["omega_rad_s", "fitted_storage_N_per_m", "direct_storage_N_per_m", "fitted_loss_N_per_m",
         "direct_loss_N_per_m", "fitted_damping_Ns_per_m", "direct_damping_Ns_per_m"],
        [d.omega, f.storage, d.storage, f.loss, d.loss, f.damping, d.damping], comment)))
    t = run.fit_table
    files.append(atomic_write_text(out / "fit_error.csv", csv_text(
        ["omega_low_rad_s", "omega_high_rad_s", "max_relative_error", "max_storage_error", "max_loss_error"],
        [[r.omega_low for r in t], [r.omega_high for r in t], [r.max_relative_error for r in t],
         [r.max_storage_error for r in t], [r.max_loss_error for r in t]], comment)))
    if plots:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
        plot_harmonic_comparison(run, axes=axes)
        fig.tight_layout()
        for ext in ("png", "pdf"):
            files.append(atomic_savefig(fig, out / f"harmonic_comparison.{ext}", dpi=150, bbox_inches="tight"))
        plt.close(fig)
    return files


def plot_harmonic_comparison(run: HarmonicRun, axes=None):
    """Storage, loss (log–log) and the per-ω relative error of the fit against the direct K*.

    Parameters
    ----------
    run : HarmonicRun — with a fit
    axes : sequence of three matplotlib Axes, optional

    Returns
    -------
    the three Axes
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    w, k = run.direct.omega, run.direct.impedance
    kf = run.fit.chain.impedance(w) if run.fit is not None else None
    for ax, part, label in ((axes[0], np.real, "storage K′ (N/m²)"), (axes[1], np.imag, "loss K″ (N/m²)")):
        ax.loglog(w, part(k), "k-", lw=2, label="direct")
        if kf is not None:
            ax.loglog(w, part(kf), "C1--", label=f"fit ({run.fit.n_elements} el.)")
        ax.set_xlabel("ω (rad/s)")
        ax.set_ylabel(label)
        ax.legend()
    if kf is not None:
        axes[2].loglog(w, np.abs(kf - k) / np.abs(k), "C3-")
    axes[2].set_xlabel("ω (rad/s)")
    axes[2].set_ylabel("|K*_fit − K*| / |K*|")
    return axes
