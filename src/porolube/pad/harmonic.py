"""The poroviscoelastic pad in the frequency (Laplace) domain, condensed on its top nodes.

For fields ∝ e^{st} the Prony skeleton has the complex moduli (ABAQUS convention on the
instantaneous moduli)

    G*(s) = G0 [1 − Σ g_i + Σ g_i sτ_i/(1 + sτ_i)],   K*(s) likewise with k_i,

so s = iω gives the storage and loss moduli, s → 0 the relaxed (G∞, K∞) and s → ∞ the
instantaneous (G0, K0) ones.  The Biot mass balance ∂(∇·u)/∂t + ∇·w = 0 becomes
s ∇·u − (k/μ) ∇²p = 0.  On the pre-assembled operators of
:class:`porolube.pad.poroviscoelastic.PadOperators` (deviatoric D, volumetric V,
coupling B, Laplacian Λ) the pad's system is, divided through by s in its second row
so that it stays symmetric,

    saturated, k > 0:  [[G* D + K* V, −Bᵀ], [−B, −(k/μ)/s Λ]]
    saturated, k = 0:  [[G* D,        −Bᵀ], [−B, 0]]            (∇·u = 0, only shear acts)
    dry:               [[G* D,        −Bᵀ], [−B, −M/K*]]         (Herrmann form, p̂ = −tr σ′/3)

with the same boundary conditions, Dirichlet film pressure on the top and unknown
scaling as the time-domain pad (its DOF map is reused).  One complex sparse LU per s
and one solve per top node give the interface matrices

    δu_y = A_u(s) δP,   δflux = A_f(s) δP,   flux = −[s B u + (k/μ) Λ p]_top

(pad → film positive, the time-domain pad's consistent nodal flux with Δu/Δt → s u).

Fast exact paths.  When the shear and bulk Prony fractions are equal (g_i = k_i, as
in the reference study) write φ(s) = G*/G0 = K*/K0:

* k = 0 (only shear acts) or a dry pad: the correspondence principle with one modulus,
  A_u(s) = A_u(∞)/φ(s) — one factorisation in all;
* saturated, k > 0: with w = φ z_u the reduced system becomes
  (M + β Λ_n) z_p = r(P) with β = φ(s)/s, M = Cᵀ K₀⁻¹ C (the pressure Schur complement of
  the instantaneous skeleton) and Λ_n the mobility-weighted Laplacian.  One generalised
  symmetric eigendecomposition M V = Λ_n V Θ (Vᵀ Λ_n V = I) diagonalises it, so that
  (M + βΛ_n)⁻¹ = V (Θ + β)⁻¹ Vᵀ and every further s costs a few dense products of
  size n_p × n_top.  The set-up is one sparse LU of K₀, n_p + n_top solves and a dense
  eigendecomposition of order n_p.

Otherwise (g_i ≠ k_i) every s takes its own complex sparse LU (``method="direct"``).

References
----------
SPEC §5; ABAQUS Theory Manual §4.8 (Prony series in the frequency domain); M. A. Biot,
J. Appl. Phys. 12 (1941) 155.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike
from scipy.sparse.linalg import splu

from porolube.errors import ConvergenceError, UserInputError
from porolube.pad.poroviscoelastic import SOLVE_BLOCK, PoroviscoelasticPad, solve_columns


def complex_moduli(material, s: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """(G*(s), K*(s)) of the Prony skeleton (Pa) at complex ``s`` (1/s).

    Parameters
    ----------
    material : porolube.pad.records.PadMaterial — G0, K0 (Pa) and the Prony series
    s : array_like — Laplace variable, Re s ≥ 0 or on the Talbot contour (1/s)

    References
    ----------
    SPEC §5; module docstring.
    """
    s = np.asarray(s, dtype=complex)
    pr = material.prony
    tau = np.asarray(pr.tau, dtype=float)
    g, k = np.asarray(pr.g, dtype=float), np.asarray(pr.k, dtype=float)
    st = s[..., None] * tau
    frac = st / (1.0 + st)
    shear = material.shear_modulus * (1.0 - g.sum() + frac @ g)
    bulk = material.bulk_modulus * (1.0 - k.sum() + frac @ k)
    return shear, bulk


@dataclass(frozen=True, eq=False)
class HarmonicInterface:
    """The pad's surface response at one s, per unit nodal film pressure.

    Attributes
    ----------
    s : complex — Laplace variable (1/s)
    displacement : ndarray (n_top, n_top) — ∂u_y/∂P at the film nodes (m/Pa), complex
    flux : ndarray (n_top, n_top) — ∂flux/∂P, pad → film positive (m²/(s·Pa)), complex
    """

    s: complex
    displacement: np.ndarray
    flux: np.ndarray


class FrequencyPad:
    """Frequency-domain companion of a :class:`PoroviscoelasticPad` (same mesh, material, BCs).

    Parameters
    ----------
    pad : PoroviscoelasticPad — supplies the operators and the DOF map

    Notes
    -----
    Counts its complex LU factorisations and solves (``factorizations``, ``solves``).
    """

    def __init__(self, pad: PoroviscoelasticPad):
        if pad.bcs.top == "rigid_plate":
            raise UserInputError("harmonic pad: the 'rigid_plate' top boundary is not supported")
        self.pad = pad
        ops = pad.ops
        self._drained = pad.drained
        n_top = pad.n_top
        self._sel = sp.csr_matrix((np.ones(n_top), (np.arange(n_top), ops.top_vertices)), shape=(n_top, pad.n_p))
        self._load_full = sp.vstack([ops.top_load, sp.csr_matrix((pad.n_p, n_top))]).tocsr()
        # the pad's reduction x_full = T z + D_P P (free DOFs, scaled pressure, film Dirichlet)
        self._T, self._Tt, self._DP = pad._T, pad._Tt, pad._dirichlet_P
        self._DP_dense = self._DP.toarray()
        self.factorizations = 0
        self.solves = 0
        self._scaled: np.ndarray | None = None
        self._modal: _Modal | None = None

    def system(self, s: complex) -> sp.csr_matrix:
        """The full (unreduced) complex pad matrix at ``s`` (module docstring)."""
        m, ops = self.pad.material, self.pad.ops
        shear, bulk = complex_moduli(m, s)
        shear, bulk = complex(shear), complex(bulk)
        B = ops.coupling
        if not m.saturated:
            return sp.bmat([[shear * ops.deviatoric, -B.T], [-B, -ops.mass / bulk]], format="csr")
        if m.incompressible:
            empty = sp.csr_matrix((self.pad.n_p, self.pad.n_p))
            return sp.bmat([[shear * ops.deviatoric, -B.T], [-B, empty]], format="csr")
        K = shear * ops.deviatoric + bulk * ops.volumetric
        return sp.bmat([[K, -B.T], [-B, -(m.mobility / s) * ops.laplacian]], format="csr")

    @property
    def method(self) -> str:
        """"scaled", "modal" or "direct" (module docstring)."""
        pr = self.pad.material.prony
        same = np.array_equal(np.asarray(pr.g), np.asarray(pr.k))
        m = self.pad.material
        if m.incompressible or (not m.saturated and same):
            return "scaled"
        if self._drained and same:
            return "modal"
        return "direct"

    def interface(self, s: complex) -> HarmonicInterface:
        """A_u(s), A_f(s) by the fastest exact path (:attr:`method`)."""
        s = complex(s)
        if s == 0:
            raise UserInputError("harmonic pad: s must be non-zero (s = 0 is the steady state)")
        method = self.method
        if method == "direct":
            return self.interface_direct(s)
        phi = complex(complex_moduli(self.pad.material, s)[0]) / self.pad.material.shear_modulus
        if method == "scaled":
            if self._scaled is None:
                self._scaled = self._instantaneous()
            disp = self._scaled / phi
            return HarmonicInterface(s=s, displacement=disp, flux=np.zeros_like(disp))
        if self._modal is None:
            self._modal = _modal_setup(self)
        return _modal_interface(self._modal, s, phi)

    def _instantaneous(self) -> np.ndarray:
        """A_u at φ = 1 (G0, K0), the instantaneous interface, one real LU."""
        m, ops = self.pad.material, self.pad.ops
        B = ops.coupling
        if m.saturated:
            S = sp.bmat([[m.shear_modulus * ops.deviatoric, -B.T],
                         [-B, sp.csr_matrix((self.pad.n_p, self.pad.n_p))]], format="csr")
        else:
            S = sp.bmat([[m.shear_modulus * ops.deviatoric, -B.T], [-B, -ops.mass / m.bulk_modulus]], format="csr")
        S_red = (self._Tt @ S @ self._T).tocsc()
        lu = splu(S_red)
        self.factorizations += 1
        rhs = (self._Tt @ (self._load_full - S @ self._DP)).toarray()
        X = self._T @ lu.solve(rhs) + self._DP_dense
        self.solves += rhs.shape[1]
        return np.asarray(X[: self.pad.n_u][self.pad.ops.top_uy])

    def interface_direct(self, s: complex) -> HarmonicInterface:
        """A_u(s), A_f(s) (module docstring): one complex LU and n_top solves.

        Raises
        ------
        UserInputError — s = 0 (use the steady operator of the time-domain pad)
        ConvergenceError — a singular pad matrix
        """
        s = complex(s)
        if s == 0:
            raise UserInputError("harmonic pad: s must be non-zero (s = 0 is the steady state)")
        S = self.system(s)
        S_red = (self._Tt @ S @ self._T).tocsc()
        try:
            lu = splu(S_red)
        except RuntimeError as exc:
            raise ConvergenceError(f"harmonic pad: singular pad matrix at s = {s}",
                                   diagnostics={"s_real": s.real, "s_imag": s.imag, "superlu": str(exc)}) from exc
        self.factorizations += 1
        rhs = (self._Tt @ (self._load_full - S @ self._DP)).toarray()
        X = self._T @ lu.solve(rhs) + self._DP_dense
        self.solves += rhs.shape[1]
        pad, ops = self.pad, self.pad.ops
        Xu, Xp = X[: pad.n_u], X[pad.n_u:]
        disp = Xu[ops.top_uy]
        if self._drained:
            flux = -(s * (self._sel @ (ops.coupling @ Xu)) + pad.material.mobility * (self._sel @ (ops.laplacian @ Xp)))
        else:
            flux = np.zeros_like(disp)
        return HarmonicInterface(s=s, displacement=np.asarray(disp), flux=np.asarray(flux))


@dataclass(frozen=True, eq=False)
class _Modal:
    """Precomputed pieces of the modal path (module docstring); all dense."""

    theta: np.ndarray       # eigenvalues of M V = Λ_n V Θ (n_pf,)
    r0: np.ndarray          # Vᵀ Cᵀ K₀⁻¹ F (n_pf, n_top): the s-free part of the pressure load
    r1: np.ndarray          # Vᵀ G (n_pf, n_top): the film-Dirichlet part, times β
    disp0: np.ndarray       # E K₀⁻¹ F (n_top, n_top)
    disp1: np.ndarray       # E K₀⁻¹ C V (n_top, n_pf)
    div0: np.ndarray        # S_B K₀⁻¹ F (n_top, n_top): top rows of B u per unit w
    div1: np.ndarray        # S_B K₀⁻¹ C V (n_top, n_pf)
    lap0: np.ndarray        # k/μ · top rows of Λ on the film Dirichlet values (n_top, n_top)
    lap1: np.ndarray        # k/μ · top rows of Λ T_p V (n_top, n_pf)

    @property
    def stack(self) -> np.ndarray:
        """[disp1; div1; lap1] (3 n_top, n_pf), built once."""
        cached = self.__dict__.get("_stack")
        if cached is None:
            cached = np.ascontiguousarray(np.vstack([self.disp1, self.div1, self.lap1]))
            self.__dict__["_stack"] = cached
        return cached


def _banded_lower(A: sp.spmatrix) -> np.ndarray:
    """The lower band of a symmetric sparse matrix in LAPACK's lower band storage."""
    A = sp.coo_matrix(A)
    low = A.row >= A.col
    r, c, v = A.row[low], A.col[low], A.data[low]
    ab = np.zeros((int((r - c).max()) + 1, A.shape[0]))
    ab[r - c, c] = v
    return ab


def _band_solve(cb: np.ndarray, B: np.ndarray) -> np.ndarray:
    """L⁻¹ B for the banded lower Cholesky factor ``cb`` (LAPACK dtbtrs)."""
    from scipy.linalg.lapack import dtbtrs

    x, info = dtbtrs(cb, np.asfortranarray(B, dtype=float), uplo="L")
    if info != 0:
        raise ConvergenceError("harmonic pad: singular banded Cholesky factor of the pressure Laplacian",
                               diagnostics={"dtbtrs_info": int(info)})
    return x


def _modal_setup(fp: FrequencyPad) -> _Modal:
    """The modal pieces, touching only what the interface needs.

    * K₀⁻¹ C is never stored: it is solved :data:`SOLVE_BLOCK` columns at a time and
      only Cᵀ K₀⁻¹ C (= M) and its top-node rows (E K₀⁻¹ C, S_B K₀⁻¹ C) are kept;
    * the pencil (M, Λ_n) is reduced to standard form with the banded Cholesky factor
      Λ_n = L Lᵀ (Λ_n is a Q1 Laplacian, bandwidth ~ n_y) and the eigenvectors of
      L⁻¹ M L⁻ᵀ = W Θ Wᵀ are never mapped back (V = L⁻ᵀ W): every product with V is
      taken as a band solve on the n_top-column side.
    """
    import scipy.linalg as la

    pad, ops, m = fp.pad, fp.pad.ops, fp.pad.material
    T = fp._T.tocsc()
    n_u = pad.n_u
    is_u = np.asarray((T[:n_u] != 0).sum(axis=0)).ravel() > 0
    Tu, Tp = T[:n_u][:, is_u], T[n_u:][:, ~is_u]
    DPp = fp._DP[n_u:]
    K0 = m.shear_modulus * ops.deviatoric + m.bulk_modulus * ops.volumetric
    Kr = (Tu.T @ K0 @ Tu).tocsc()
    C = (Tu.T @ (-ops.coupling.T) @ Tp).tocsc()          # Ctr
    F = (Tu.T @ (ops.top_load + ops.coupling.T @ DPp)).toarray()
    Ln = (m.mobility * (Tp.T @ ops.laplacian @ Tp)).tocsr()  # −Lr, SPD
    G = (m.mobility * (Tp.T @ ops.laplacian @ DPp)).toarray()  # Gr = −T_pᵀ(−mob Λ) D_P
    top_u = (sp.csr_matrix((np.ones(pad.n_top), (np.arange(pad.n_top), ops.top_uy)), shape=(pad.n_top, n_u))
             @ Tu).tocsr()
    SB = (fp._sel @ ops.coupling @ Tu).tocsr()
    SL = fp._sel @ ops.laplacian
    # K₀ is symmetric positive definite: a symmetric ordering halves the fill
    lu = splu(Kr, permc_spec="MMD_AT_PLUS_A", options=dict(SymmetricMode=True))
    fp.factorizations += 1
    KF = solve_columns(lu, F)
    n_pf = C.shape[1]
    M = np.empty((n_pf, n_pf))
    EKC = np.empty((pad.n_top, n_pf))
    SKC = np.empty((pad.n_top, n_pf))
    for j in range(0, n_pf, SOLVE_BLOCK):
        cols = slice(j, j + SOLVE_BLOCK)
        X = lu.solve(np.asfortranarray(C[:, cols].toarray()))
        M[:, cols] = C.T @ X
        EKC[:, cols] = top_u @ X
        SKC[:, cols] = SB @ X
    fp.solves += F.shape[1] + n_pf
    cb = la.cholesky_banded(_banded_lower(Ln), lower=True, check_finite=False)
    A = _band_solve(cb, _band_solve(cb, M).T)
    A = 0.5 * (A + A.T)
    theta, W = la.eigh(A, driver="evd", check_finite=False)

    def right(X: np.ndarray) -> np.ndarray:
        """X V = (L⁻¹ Xᵀ)ᵀ W for a few-row X."""
        return np.ascontiguousarray((W.T @ _band_solve(cb, np.asarray(X).T)).T)

    return _Modal(
        theta=theta,
        r0=W.T @ _band_solve(cb, C.T @ KF), r1=W.T @ _band_solve(cb, G),
        disp0=np.asarray(top_u @ KF), disp1=right(EKC),
        div0=np.asarray(SB @ KF), div1=right(SKC),
        lap0=m.mobility * np.asarray((SL @ DPp).toarray()),
        lap1=right(m.mobility * np.asarray((SL @ Tp).toarray())),
    )


def _modal_interface(md: _Modal, s: complex, phi: complex) -> HarmonicInterface:
    """Interface at s from the modal pieces.

    In eigen-coordinates y = Vᵀ Λ_n z_p: (M + βΛ_n) z_p = Cᵀ K₀⁻¹ F P − β G P gives
    y = (Θ + β)⁻¹ (r0 − β r1) P; then w = K₀⁻¹(F P − C z_p), z_u = w/φ.
    """
    beta = phi / s
    y = (md.r0 - beta * md.r1) / (md.theta + beta)[:, None]
    n = y.shape[1]
    # one real product of the stacked output rows with [Re y, Im y] (half the work of complex)
    out = md.stack @ np.hstack([y.real, y.imag])
    prod = out[:, :n] + 1j * out[:, n:]
    n_top = md.disp0.shape[0]
    disp = (md.disp0 - prod[:n_top]) / phi
    div_u = (md.div0 - prod[n_top:2 * n_top]) / phi
    flux = -(s * div_u + md.lap0 + prod[2 * n_top:])
    return HarmonicInterface(s=s, displacement=disp, flux=flux)
