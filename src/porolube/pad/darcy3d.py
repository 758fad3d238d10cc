"""Rigid porous pad of finite width: steady 3-D Darcy flow, condensed onto the film's nodes (docs/finite-width.md).

In a rigid matrix the pore pressure solves Laplace's equation in the pad's box,

    ∇·((k/μ) ∇p) = 0   in x ∈ [0, L], y ∈ [−H, 0], z ∈ [0, B] (or the half [0, B/2]),
    p = P(x, z) at y = 0 (the film),  p = 0 on the side faces x = 0, x = L, z = 0 (and z = B)
    (drained),  ∂p/∂n = 0 at y = −H (glued, impermeable) and on a half model's symmetry plane.

It is the 3-D form of the plane pad (:mod:`porolube.pad.darcy`): triquadratic (Hex2) elements
on a tensor mesh extruded from the film's Q2 mesh, graded toward the surface, so the top face's
DOFs are the film's.  The flow into the pad near film DOF j is the consistent nodal flux
L_j = (A p)_j, and the interior is condensed once into the Dirichlet-to-Neumann matrix
S = A_TT − A_TI A_II⁻¹ A_IT on the film's free DOFs: L = S P (m³/(Pa·s)).

References
----------
docs/theory.md, "Pad equations and boundary conditions" (the plane rigid porous pad); docs/finite-width.md.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import Basis, BilinearForm, ElementHex2, MeshHex
from skfem.helpers import dot, grad

from porolube.errors import UserInputError

__all__ = ["DarcyPad3D", "darcy_pad_3d", "depth_nodes"]


@BilinearForm
def _laplace(u, v, _):
    return dot(grad(u), grad(v))


def depth_nodes(ny: int, height: float) -> np.ndarray:
    """``ny + 1`` depths from −H to 0 (m), clustered toward the surface y = 0 by a cosine map."""
    s = np.linspace(0.0, 1.0, ny + 1)
    return np.sort(-height * (1.0 - np.cos(0.5 * np.pi * s)))


@dataclass(frozen=True, eq=False)
class DarcyPad3D:
    """A rigid porous pad of finite width condensed onto the film's free DOFs.

    Attributes
    ----------
    basis : skfem.Basis — Hex2 on the pad's box (coordinates x, y, z)
    conductance : float — k/μ (m²/(Pa·s))
    stiffness : sparse — the Darcy matrix A = (k/μ) ∫ ∇φ_i·∇φ_j (m³/(Pa·s))
    top : ndarray — pad DOFs of the film's free DOFs, in the film's order
    dtn : ndarray — S on the film's free DOFs (m³/(Pa·s)), L = S P
    free : ndarray — the pad's DOFs with an unknown pore pressure (neither drained nor on the film)
    interior_solve : callable — the factorised interior block's solve
    cells_y : int — Hex2 cells through the depth
    """

    basis: Basis
    conductance: float
    stiffness: sp.csr_matrix
    top: np.ndarray
    dtn: np.ndarray
    free: np.ndarray
    interior_solve: object
    cells_y: int = 0

    def pore_pressure(self, P_free: np.ndarray) -> np.ndarray:
        """Pore pressure at every pad DOF for film pressures ``P_free`` on the film's free DOFs (Pa)."""
        p = np.zeros(self.basis.N)
        p[self.top] = P_free
        inner = self.free
        p[inner] = self.interior_solve(-(self.stiffness[inner][:, self.top] @ P_free))
        return p


def darcy_pad_3d(film_mesh, height: float, permeability: float, viscosity: float, ny: int = 6,
                 y_nodes: np.ndarray | None = None) -> DarcyPad3D:
    """Build and condense the 3-D Darcy pad under a film mesh (:class:`porolube.film.reynolds2d.FilmMesh2D`).

    Parameters
    ----------
    film_mesh : FilmMesh2D — its tensor grid in x and z is extruded through the depth
    height : float — H (m)
    permeability : float — k (m²), > 0
    viscosity : float — μ (Pa·s)
    ny : int — Hex2 cells through the depth
    y_nodes : ndarray, optional — the ``ny + 1`` cell edges from −H to 0 (m); default :func:`depth_nodes`
    """
    if not permeability > 0:
        raise UserInputError(f"pad.permeability must be > 0 for a porous pad (m²), got {permeability!r}")
    if ny < 1:
        raise UserInputError(f"the pad needs at least one cell through its depth, got {ny}")
    fm = film_mesh
    xs, zs = np.unique(fm.mesh.p[0]), np.unique(fm.mesh.p[1])
    mesh = MeshHex.init_tensor(xs, depth_nodes(ny, height) if y_nodes is None else np.asarray(y_nodes, float), zs)
    basis = Basis(mesh, ElementHex2())
    g = permeability / viscosity
    A = (g * _laplace.assemble(basis)).tocsr()
    px, py, pz = basis.doflocs
    L, tol = fm.length, 1e-9 * fm.length
    drained = (px < tol) | (px > L - tol) | (pz < tol)
    if not fm.half:
        drained |= pz > fm.width - tol
    on_top = np.abs(py) < 1e-9 * height
    # the film's free DOFs, matched to the pad's top DOFs by position
    top_index = {(round(x / L, 9), round(z / L, 9)): i for i, (x, z) in
                 enumerate(zip(px[on_top & ~drained], pz[on_top & ~drained]))}
    top_dofs = np.flatnonzero(on_top & ~drained)
    try:
        top = np.array([top_dofs[top_index[(round(x / L, 9), round(z / L, 9))]]
                        for x, z in zip(fm.dof_x[fm.free], fm.dof_z[fm.free])])
    except KeyError:  # pragma: no cover - a defect: the meshes share their grid
        raise RuntimeError("the pad's top DOFs do not match the film's") from None
    free = np.flatnonzero(~on_top & ~drained)
    lu = spla.splu(sp.csc_matrix(A[free][:, free]))
    A_it = A[free][:, top]
    dtn = A[top][:, top].toarray() - (A[top][:, free] @ lu.solve(A_it.toarray()))
    return DarcyPad3D(basis=basis, conductance=g, stiffness=A, top=top, dtn=0.5 * (dtn + dtn.T), free=free,
                      interior_solve=lu.solve, cells_y=ny)
