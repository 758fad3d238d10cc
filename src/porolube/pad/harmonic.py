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
  size n_p × n_top.  The set-up (:mod:`porolube.pad.modal`, shared with the pad's modal
  time steps) is one banded Cholesky of K₀, n_p + n_top blocked solves and a dense
  eigendecomposition of order n_p; :class:`porolube.pad.modal.FilmProjection` projects it
  once on the linearised film's rows.

Otherwise (g_i ≠ k_i) every s takes its own complex sparse LU (``method="direct"``).

References
----------
docs/theory.md, "Pad equations and boundary conditions"; ABAQUS Theory Manual §4.8 (Prony series in the frequency domain); M. A. Biot,
J. Appl. Phys. 12 (1941) 155.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike
from scipy.sparse.linalg import splu

from porolube.errors import ConvergenceError, UserInputError
from porolube.pad.modal import FilmProjection, ModalPieces, modal_interface, same_weights
from porolube.pad.poroviscoelastic import PoroviscoelasticPad


def complex_moduli(material, s: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """(G*(s), K*(s)) of the Prony skeleton (Pa) at complex ``s`` (1/s).

    Parameters
    ----------
    material : porolube.pad.records.PadMaterial — G0, K0 (Pa) and the Prony series
    s : array_like — Laplace variable, Re s ≥ 0 or on the Talbot contour (1/s)

    References
    ----------
    docs/theory.md, "Pad equations and boundary conditions"; module docstring.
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
        self._sel = pad.top_select
        self._load_full = sp.vstack([ops.top_load, sp.csr_matrix((pad.n_p, n_top))]).tocsr()
        # the pad's reduction x_full = T z + D_P P (free DOFs, scaled pressure, film Dirichlet)
        dofs = pad.dof_map
        self._T, self._Tt, self._DP = dofs.T, dofs.Tt, dofs.dirichlet_P
        self._DP_dense = self._DP.toarray()
        self.factorizations = 0
        self.solves = 0
        self._scaled: np.ndarray | None = None
        self._modal: ModalPieces | None = None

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
        m = self.pad.material
        same = same_weights(m)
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
        phi = self.phi(s)
        if method == "scaled":
            if self._scaled is None:
                self._scaled = self._instantaneous()
            disp = self._scaled / phi
            return HarmonicInterface(s=s, displacement=disp, flux=np.zeros_like(disp))
        disp, flux = modal_interface(self._modal_pieces(), s, phi)
        return HarmonicInterface(s=s, displacement=disp, flux=flux)

    def _modal_pieces(self):
        if self._modal is None:
            before = self.pad.counters
            self._modal = self.pad.modal_pieces()  # shared with the pad's time steps
            after = self.pad.counters
            self.factorizations += after.factorizations - before.factorizations
            self.solves += after.solves - before.solves
        return self._modal

    def phi(self, s: ArrayLike) -> complex | np.ndarray:
        """φ(s) = G*(s)/G0 (= K*(s)/K0 when g_i = k_i): a complex for a scalar s, else an array."""
        ratio = complex_moduli(self.pad.material, s)[0] / self.pad.material.shear_modulus
        return complex(ratio) if np.ndim(ratio) == 0 else ratio

    def film_projection(self, R_h: np.ndarray, R_hdot: np.ndarray, R_L: np.ndarray, columns) -> FilmProjection:
        """The modal interface projected on the film's Jacobian rows (:class:`porolube.pad.modal.FilmProjection`).

        Raises UserInputError unless :attr:`method` is "modal".
        """
        if self.method != "modal":
            raise UserInputError(f"harmonic pad: the film projection needs the modal method, not {self.method!r}")
        return FilmProjection(self._modal_pieces(), R_h, R_hdot, R_L, columns)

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

    def coupled_blocks(self, s: complex) -> tuple:
        """The pad's reduced equations and outputs at ``s``, for a monolithic solve with the film.

        Returns (S, L, E, F, F_P), all sparse: S z = L P is the reduced pad system driven by
        the nodal film pressure P (traction and Dirichlet pore pressure), u_y = E z the top
        displacement and flux = F z + F_P P the consistent nodal flux (pad → film positive).
        Nothing is factorised: a big mesh's K*(s) is one sparse solve of these blocks bordered
        by the film's rows (:meth:`porolube.coupled.harmonic.FlexibleLinearSystem.impedance`).
        """
        s = complex(s)
        S = self.system(s).tocsr()
        S_red = (self._Tt @ S @ self._T).tocsc()
        L = (self._Tt @ (self._load_full - S @ self._DP)).tocsc()
        pad, ops = self.pad, self.pad.ops
        n_u, n_top = pad.n_u, pad.n_top
        E = sp.csr_matrix((np.ones(n_top), (np.arange(n_top), ops.top_uy)), shape=(n_top, pad.n_full))
        if self._drained:
            flux = -sp.hstack([s * (self._sel @ ops.coupling), pad.material.mobility * (self._sel @ ops.laplacian)])
        else:
            flux = sp.csr_matrix((n_top, pad.n_full), dtype=complex)
        flux = sp.csr_matrix(flux)
        return S_red, L, (E @ self._T).tocsr(), (flux @ self._T).tocsr(), (flux @ self._DP).tocsr()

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
