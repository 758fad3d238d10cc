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

import numpy as np
import scipy.sparse as sp
from skfem import BilinearForm, LinearForm

from porolube.errors import UserInputError
from porolube.film.reynolds2d import FilmForms, FilmMesh2D, film_kernels

__all__ = ["film_forms_nodal", "thickness_jacobian"]


def _coefficients(w, mu: float, phi: float):
    h = np.asarray(w["h"])
    if np.any(h <= 0):
        raise UserInputError(f"film thickness must stay positive, min h = {np.min(h):.3e} m")
    return film_kernels(h, mu, phi)


def film_forms_nodal(fm: FilmMesh2D, h_dofs: np.ndarray, viscosity: float, speed: float,
                     slip_length: float) -> FilmForms:
    """The film's forms (full DOF set) for the Q2 film thickness with nodal values ``h_dofs`` (m).

    ``dA`` and ``db`` are the derivatives in a uniform shift of h (∂/∂h_o).
    """
    mu, phi, U = viscosity, slip_length, speed

    @BilinearForm
    def stiffness(u, v, w):
        return _coefficients(w, mu, phi)[0] * (u.grad[0] * v.grad[0] + u.grad[1] * v.grad[1])

    @BilinearForm
    def stiffness_dh(u, v, w):
        return _coefficients(w, mu, phi)[1] * (u.grad[0] * v.grad[0] + u.grad[1] * v.grad[1])

    @LinearForm
    def couette(v, w):
        return U * _coefficients(w, mu, phi)[2] * v.grad[0]

    @LinearForm
    def couette_dh(v, w):
        return U * _coefficients(w, mu, phi)[3] * v.grad[0]

    @LinearForm
    def unit(v, w):
        return v

    b = fm.basis
    h = b.interpolate(np.asarray(h_dofs, dtype=float))
    return FilmForms(A=stiffness.assemble(b, h=h).tocsr(), b=couette.assemble(b, h=h),
                     dA=stiffness_dh.assemble(b, h=h).tocsr(), db=couette_dh.assemble(b, h=h), mass=unit.assemble(b))


def thickness_jacobian(fm: FilmMesh2D, h_dofs: np.ndarray, P_dofs: np.ndarray, viscosity: float, speed: float,
                       slip_length: float) -> sp.csr_matrix:
    """D with D_ik = ∂R_i/∂h_k (m²/(Pa·s) per Pa of P: m/s per m), full DOF set (rows: tests)."""
    mu, phi, U = viscosity, slip_length, speed

    @BilinearForm
    def jac(u, v, w):
        _, dc3, _, dc2 = _coefficients(w, mu, phi)
        gp = w["P"].grad
        return (dc3 * (gp[0] * v.grad[0] + gp[1] * v.grad[1]) - U * dc2 * v.grad[0]) * u

    b = fm.basis
    return jac.assemble(b, h=b.interpolate(np.asarray(h_dofs, dtype=float)),
                        P=b.interpolate(np.asarray(P_dofs, dtype=float))).tocsr()
