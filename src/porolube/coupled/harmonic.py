"""Direct frequency-domain impedance of the linearised bearing (docs/theory.md, "Frequency domain").

For a small motion δh_o(t) = Re(δĥ e^{st}) about the steady state, every field
moves as e^{st} and the film's mass balances, linearised with their exact
Jacobian, become one complex linear system per s:

    A(s) δP = −b(s) δh_o,   δW = vᵀ δP,   K*(s) = −δW/δh_o = vᵀ A(s)⁻¹ b(s),

with, for a pad condensed onto the film nodes as δu_y = A_u(s) δP and
δflux = A_f(s) δP (pad → film positive; leakage δL = −δflux),

    A(s) = R_P − (R_h + s R_ḣ) A_u(s) − R_L A_f(s),   b(s) = (R_h + s R_ḣ) 1.

A rigid pad has A_u = 0, and its Darcy flow is instantaneous (A_f = −S, the
Dirichlet-to-Neumann matrix, independent of s), so A(s) = A is real and
K*(s) = K + sB exactly, a Kelvin–Voigt element (docs/theory.md, "Rigid pads: closed forms").  A flexible pad's
A_u(s), A_f(s) come from :class:`porolube.pad.harmonic.FrequencyPad` (complex Prony
moduli, Biot flow with s∇·u), one dense film solve per s.  This module still
solves the complex system at every s, so that the same route serves the flexible
pads, whose A(s) carries the Prony and Biot memory; the identity with
:func:`porolube.coupled.linear.linear_coefficients` is a test of the route.

Stability (docs/theory.md, "Poles, modes and stability").  The bearing's modes under load control are the
zeros of K*(s) (the poles of the compliance sC(s) = 1/K*(s)); the impedance's own
poles are the modes at fixed slider height.  For the rigid pads the modes are the
finite generalised eigenvalues of the bordered pencil
[[A, c + s d], [vᵀ, 0]] (:func:`rigid_modes`).  For any sampled impedance —
direct or fitted — :func:`porolube.rheology.poles.rational_poles` builds an AAA
rational approximant of sC(iω) over the band and returns its poles (modes) and
zeros (poles of K*); what "pole" means for a fractional chain is discussed there.

This module holds the linear algebra only: the analysis that runs it for a case and
compares it with a fitted chain is :mod:`porolube.analysis.harmonic`; its files and
figures are written by :mod:`porolube.io.outputs` and :mod:`porolube.report`.

References
----------
docs/theory.md, "Film: modified Reynolds equation", "Steady state", "Fractional Kelvin–Voigt models" (K* = 1/(sC(s))), "Closed-form checks";
Y. Nakatsukasa, O. Sète, L. N. Trefethen, "The AAA algorithm for rational
approximation", SIAM J. Sci. Comput. 40 (2018) A1494.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike

from porolube.coupled.bearing import bearing_scales
from porolube.coupled.records import SteadyResult
from porolube.coupled.rigid import RigidBearing, rigid_system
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


def check_smooth(bearing, steady) -> None:
    """Refuse to linearise a cavitated Swift–Stieber film: its linearisation is not smooth.

    Raises
    ------
    UserInputError — ``numerics.cavitation = swift_stieber`` with a zone where P ≤ 0

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation" (the Swift–Stieber option).
    """
    if bearing.cavitation == "swift_stieber" and steady.min_pressure <= 0.0:
        raise UserInputError(
            "harmonic: the steady film has a cavitated zone (numerics.cavitation = swift_stieber); "
            "its linearisation is not smooth — use --method creep"
        )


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
    docs/theory.md, "Film: modified Reynolds equation", "Closed-form checks".
    """
    check_smooth(bearing, steady)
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
    docs/theory.md, "Closed-form checks".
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


#: Pads with more vertices take the monolithic sparse route for K*(s) instead of the dense
#: modal basis, whose set-up grows as the cube of the vertex count and whose memory as its
#: square (≈ 3 GB at 10 000): below it the modal route is the faster for a spectrum of 201
#: frequencies (at 4 165 vertices 20 s against 2–3 s per frequency; docs/performance.md).
SPARSE_ABOVE_VERTICES = 10_000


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
    #: the interface's columns that the film's unknowns are (the interior film nodes of a plane pad;
    #: every column of a finite pad's, whose interface is on the film's free DOFs alone)
    columns: object = field(default_factory=lambda: slice(1, -1))
    #: b(s) = b0 + s b1 where the film's ambient nodes move with δh_o but carry no pad columns
    #: (a finite pad); None: the row sums of R_h and R_ḣ
    b: tuple | None = None

    def impedance(self, s: ArrayLike) -> np.ndarray:
        """K*(s) = vᵀA(s)⁻¹b(s) (N/m²) for complex ``s`` (1/s), any shape: one dense film solve
        per s, after the pad's interface at that s (the modal pad: all s in batched products;
        otherwise one pad LU per s)."""
        s_arr = np.asarray(s, dtype=complex)
        flat = s_arr.ravel()
        ones = np.ones(self.R_h.shape[1])
        b0, b1 = (self.R_h @ ones, self.R_hdot @ ones) if self.b is None else self.b  # b(s) = b0 + s b1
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
        if self.sparse:
            for j, sj in enumerate(flat):
                out[j] = self._impedance_sparse(complex(sj), b0, b1)
            return out.reshape(s_arr.shape)
        for j, sj in enumerate(flat):
            iface = self.pad.interface(sj)
            Rh = self.R_h + sj * self.R_hdot
            A = self.R_P - Rh @ iface.displacement[:, self.columns] - self.R_L @ iface.flux[:, self.columns]
            out[j] = self.v @ la.lu_solve(la.lu_factor(A, check_finite=False), b0 + sj * b1, check_finite=False)
        return out.reshape(s_arr.shape)

    @property
    def sparse(self) -> bool:
        """K*(s) by one monolithic sparse solve per s (film rows bordering the reduced pad), for
        pads whose dense modal basis would cost more than that: more than
        :data:`SPARSE_ABOVE_VERTICES` vertices and not a "scaled" pad."""
        pad = getattr(self.pad, "pad", None)
        if pad is None or getattr(self.pad, "method", None) == "scaled" or getattr(pad, "pad_mesh", None) is None:
            return False
        return pad.pad_mesh.mesh.nvertices > SPARSE_ABOVE_VERTICES

    def _impedance_sparse(self, s: complex, b0: np.ndarray, b1: np.ndarray) -> complex:
        """K*(s) = −vᵀδP for δh_o = 1 from [[S, −L], [−(R_h + sR_ḣ)E − R_L F, R_P − R_L F_P]] [z; δP] = [0; −b]
        (interior film nodes; the end nodes carry P = 0)."""
        import scipy.sparse as sp
        from scipy.sparse.linalg import splu

        S, L, E, F, FP = self.pad.coupled_blocks(s)
        inner = slice(1, self.R_h.shape[1] - 1)
        Rh = sp.csr_matrix(self.R_h + s * self.R_hdot)
        RL = sp.csr_matrix(self.R_L)
        lower_left = -(Rh @ E) - (RL @ F)
        lower_right = sp.csr_matrix(self.R_P) - (RL @ FP)[:, inner]
        A = sp.bmat([[S, -L[:, inner]], [lower_left, lower_right]], format="csr")
        rhs = np.concatenate([np.zeros(S.shape[0], dtype=complex), -(b0 + s * b1)])
        # the film's rows are ~1e-20 of the pad's: equilibrate rows, then columns, or the LU's
        # pivoting loses up to half the digits (measured 6e-3 at 1e-3 rad/s without it)
        row = 1.0 / np.maximum(abs(A).max(axis=1).toarray().ravel(), np.finfo(float).tiny)
        A = sp.diags(row) @ A
        col = 1.0 / np.maximum(abs(A).max(axis=0).toarray().ravel(), np.finfo(float).tiny)
        A = (A @ sp.diags(col)).tocsc()
        try:
            x = col * splu(A).solve(row * rhs)
        except RuntimeError as exc:
            raise ConvergenceError(f"harmonic: singular coupled system at s = {s}",
                                   diagnostics={"s_real": s.real, "s_imag": s.imag, "superlu": str(exc)}) from exc
        return complex(-(self.v @ x[S.shape[0]:]))

    @functools.cached_property
    def _projection(self):
        """The pad's modal interface projected on R_h, R_ḣ, R_L (built once), or None."""
        if getattr(self.pad, "method", None) != "modal" or self.sparse:
            return None
        return self.pad.film_projection(self.R_h, self.R_hdot, self.R_L, self.columns)


def linearise_flexible(bearing, steady) -> FlexibleLinearSystem:
    """The linearised system of a flexible-pad bearing about its steady state.

    Parameters
    ----------
    bearing : porolube.coupled.flexible.FlexibleBearing
    steady : porolube.coupled.flexible_steady.FlexibleSteadyResult

    Raises
    ------
    UserInputError — a cavitated Swift–Stieber film

    References
    ----------
    docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions", "Steady state"; module docstring.
    """
    from porolube.film.reynolds import film_jacobian
    from porolube.pad.harmonic import FrequencyPad

    check_smooth(bearing, steady)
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
        """K'(ω) > 0 at every sampled ω."""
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
            "min_storage_N_per_m2": float(self.storage.min()),
            "static_storage_N_per_m2": float(self.storage[np.argmin(self.omega)]),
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
    docs/theory.md, "Fractional Kelvin–Voigt models"; module docstring.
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
    docs/theory.md, "Fractional Kelvin–Voigt models"; :mod:`porolube.rheology.laplace`.
    """
    rule = talbot_rule(t, n_nodes)
    k = np.asarray(impedance_s(rule.s), dtype=complex)
    return rule.apply(1.0 / (rule.s * k))
