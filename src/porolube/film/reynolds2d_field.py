"""The 2-D film over a deforming pad: the forms of :mod:`porolube.film.reynolds2d` for a film thickness that is a Q2 field (docs/finite-width.md).

Over a flexible pad the film thickness h(x, z) = h_o + m(1 − x/L) − u_y(x, z) is the Q2 field of
its nodal values h_k (the slider's part is linear in x, so Q2 holds it exactly; u_y is the pad's
Q2 trace).  The film's residual at the free DOFs,

    R_i = ∫ c₃(h) ∇P·∇φ_i dA − ∫ U c₂(h) ∂φ_i/∂x dA,

has the exact derivative in the nodal thicknesses

    ∂R_i/∂h_k = ∫ c₃′(h) φ_k ∇P·∇φ_i dA − ∫ U c₂′(h) φ_k ∂φ_i/∂x dA,

and ∂R/∂h_o = Σ_k ∂R/∂h_k (Q2 reproduces a constant shift).  The squeeze term per unit ∂h/∂t
and the load weights are ∫ φ_i dA, as on a rigid pad.

References
----------
docs/theory.md, "Film: modified Reynolds equation"; docs/finite-width.md.
"""
from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from porolube.errors import UserInputError
from porolube.film.reynolds2d import FilmForms, FilmMesh2D, film_kernels

__all__ = ["film_forms_nodal", "thickness_jacobian", "film_mass"]


@dataclass(frozen=True, eq=False)
class _ElementTensors:
    """A film mesh's Q2 basis at its quadrature points, for assembling the forms by array products."""

    phi: np.ndarray      # φ_i (n_local, n_elements, n_points)
    grad: np.ndarray     # ∇φ_i (n_local, 2, n_elements, n_points)
    gg: np.ndarray       # ∇φ_i·∇φ_j (n_elements, n_local, n_local, n_points)
    dx: np.ndarray       # quadrature weights (n_elements, n_points)
    dofs: np.ndarray     # element DOFs (n_local, n_elements)
    rows: np.ndarray     # COO rows (tests) and columns (trials) of the element matrices
    cols: np.ndarray
    n: int

    def at_points(self, nodal: np.ndarray) -> np.ndarray:
        """A Q2 field from its nodal values, at the quadrature points (n_elements, n_points)."""
        return np.einsum("ie,ieq->eq", np.asarray(nodal, dtype=float)[self.dofs], self.phi)

    def matrix(self, local: np.ndarray) -> sp.csr_matrix:
        return sp.coo_matrix((local.ravel(), (self.rows, self.cols)), shape=(self.n, self.n)).tocsr()

    def vector(self, local: np.ndarray) -> np.ndarray:
        out = np.zeros(self.n)
        np.add.at(out, self.dofs, local)
        return out


_TENSORS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()


def _tensors(fm: FilmMesh2D) -> _ElementTensors:
    """The mesh's element tensors, computed once per mesh (they do not depend on h or P)."""
    t = _TENSORS.get(fm)
    if t is None:
        b = fm.basis
        phi = np.array([np.asarray(b.basis[i][0]) for i in range(b.Nbfun)])
        grad = np.array([np.asarray(b.basis[i][0].grad) for i in range(b.Nbfun)])
        dofs = np.asarray(b.element_dofs)
        n_l, ne = dofs.shape
        t = _ElementTensors(phi=phi, grad=grad, gg=np.einsum("iaeq,jaeq->eijq", grad, grad), dx=np.asarray(b.dx),
                            dofs=dofs, rows=np.broadcast_to(dofs.T[:, :, None], (ne, n_l, n_l)).ravel(),
                            cols=np.broadcast_to(dofs.T[:, None, :], (ne, n_l, n_l)).ravel(), n=int(b.N))
        _TENSORS[fm] = t
    return t


def _kernels_at(t: _ElementTensors, h_dofs: np.ndarray, mu: float, phi: float):
    h = t.at_points(h_dofs)
    if np.any(h <= 0):
        raise UserInputError(f"film thickness must stay positive, min h = {np.min(h):.3e} m")
    return film_kernels(h, mu, phi)


def film_forms_nodal(fm: FilmMesh2D, h_dofs: np.ndarray, viscosity: float, speed: float,
                     slip_length: float) -> FilmForms:
    """The film's forms (full DOF set) for the Q2 film thickness with nodal values ``h_dofs`` (m).

    ``dA`` and ``db`` are the derivatives in a uniform shift of h (∂/∂h_o).  Assembled by array
    products over the mesh's element tensors at the basis's own quadrature points (the same sums as
    scikit-fem's form assembly, equal to it to round-off: 2e-16 measured), the film kernels
    evaluated once per call.
    """
    t = _tensors(fm)
    c3, dc3, c2, dc2 = _kernels_at(t, h_dofs, viscosity, slip_length)
    gx = t.grad[:, 0]
    return FilmForms(A=t.matrix(np.einsum("eijq,eq->eij", t.gg, c3 * t.dx)),
                     b=t.vector(np.einsum("ieq,eq->ie", gx, speed * c2 * t.dx)),
                     dA=t.matrix(np.einsum("eijq,eq->eij", t.gg, dc3 * t.dx)),
                     db=t.vector(np.einsum("ieq,eq->ie", gx, speed * dc2 * t.dx)),
                     mass=t.vector(np.einsum("ieq,eq->ie", t.phi, t.dx)))


def film_mass(fm: FilmMesh2D) -> sp.csr_matrix:
    """The film's consistent Q2 mass matrix ∫ φ_i φ_j dA (m², every DOF): the squeeze term per unit
    nodal ∂h/∂t over a deforming pad."""
    t = _tensors(fm)
    return t.matrix(np.einsum("ieq,jeq,eq->eij", t.phi, t.phi, t.dx))


def thickness_jacobian(fm: FilmMesh2D, h_dofs: np.ndarray, P_dofs: np.ndarray, viscosity: float, speed: float,
                       slip_length: float) -> sp.csr_matrix:
    """D with D_ik = ∂R_i/∂h_k (m²/(Pa·s) per Pa of P: m/s per m), full DOF set (rows: tests)."""
    t = _tensors(fm)
    _, dc3, _, dc2 = _kernels_at(t, h_dofs, viscosity, slip_length)
    gp = np.einsum("ie,iaeq->aeq", np.asarray(P_dofs, dtype=float)[t.dofs], t.grad)
    test = dc3[None] * (gp[0][None] * t.grad[:, 0] + gp[1][None] * t.grad[:, 1]) - speed * dc2[None] * t.grad[:, 0]
    return t.matrix(np.einsum("ieq,keq,eq->eik", test, t.phi, t.dx))
