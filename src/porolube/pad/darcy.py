"""Rigid porous pad: steady Darcy flow, condensed to the surface (docs/theory.md, "Pad equations and boundary conditions").

In a rigid matrix the pore pressure solves Laplace's equation

    ∇·((k/μ) ∇p) = 0   in x ∈ [0, L], y ∈ [−H, 0],
    p = P(x) at y = 0,  p = 0 at x = 0 and x = L,  ∂p/∂y = 0 at y = −H.

It is discretised with bilinear (Q1) elements on the shared pad mesh, whose top
vertices are the film's nodes.  With A the Darcy stiffness matrix, the flow into
the pad through the surface near top node j is the *consistent nodal flux* (the
finite-element reaction at that Dirichlet node),

    L_j = (A p)_j = ∫_top (k/μ) ∂p/∂y v_j dx = −∫_top w_y v_j dx,

which is exactly the quantity the film's control volume j loses, so mass is
conserved to solver tolerance.  Because the pad problem is linear, the interior
unknowns are condensed once into the Dirichlet-to-Neumann (Schur complement)
matrix S = A_TT − A_TI A_II⁻¹ A_IT on the top nodes: L = S P.  S is symmetric
positive semi-definite, dense and small (one row per film node).

References
----------
docs/theory.md, "Pad equations and boundary conditions" (rigid porous pad: ∇·w = 0, w = −(k/μ)∇p; boundary conditions Eqs. 20–29).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import Basis, BilinearForm, ElementQuad1
from skfem.helpers import dot, grad

from porolube.errors import UserInputError
from porolube.pad.mesh import PadMesh


@BilinearForm
def _laplace(u, v, _):
    return dot(grad(u), grad(v))


@dataclass(frozen=True, eq=False)
class DarcyPad:
    """A rigid porous pad condensed onto its surface nodes.

    Attributes
    ----------
    pad_mesh : PadMesh — the shared pad mesh
    conductance : float — k/μ (m²/(Pa·s))
    top_nodes : ndarray — mesh vertex indices of the surface y = 0, ordered by x
    wall_nodes : ndarray — vertices on x = 0 or x = L that are not on the surface
    interior_nodes : ndarray — vertices with an unknown pore pressure (bottom included)
    stiffness : sparse — the Darcy matrix A = (k/μ) ∫ ∇φ_i·∇φ_j (m²/(Pa·s))
    dtn : ndarray — S, (N+1)×(N+1), leakage L = S P (m²/(Pa·s))
    """

    pad_mesh: PadMesh
    conductance: float
    top_nodes: np.ndarray
    wall_nodes: np.ndarray
    interior_nodes: np.ndarray
    stiffness: sp.csr_matrix
    dtn: np.ndarray
    _lu: Any
    _a_it: sp.csr_matrix

    def leakage(self, P: np.ndarray) -> np.ndarray:
        """Consistent nodal flow from the film into the pad L = S P (m²/s per node)."""
        return self.dtn @ np.asarray(P, dtype=float)

    def pore_pressure(self, P: np.ndarray) -> np.ndarray:
        """Nodal pore pressure p on the whole mesh for surface pressure P (Pa)."""
        P = np.asarray(P, dtype=float)
        p = np.zeros(self.pad_mesh.mesh.p.shape[1])
        p[self.top_nodes] = P
        p[self.interior_nodes] = -self._lu.solve(self._a_it @ P)
        return p

    def wall_outflow(self, P: np.ndarray) -> float:
        """Flow per unit depth leaving the pad through the side walls x = 0, x = L (m²/s).

        Taken as minus the reactions at the wall vertices below the surface, plus the
        part of the corner reactions not counted as surface leakage by the film; the
        pad balance is Σ_top (Ap)_j + Σ_wall (Ap)_j = 0 exactly (A annihilates constants).
        """
        r = self.stiffness @ self.pore_pressure(P)
        return float(-np.sum(r[self.wall_nodes]) - r[self.top_nodes[0]] - r[self.top_nodes[-1]])


def rigid_porous_pad(pad_mesh: PadMesh, permeability: float, viscosity: float) -> DarcyPad:
    """Assemble the rigid porous pad on ``pad_mesh`` and condense it to the surface.

    Parameters
    ----------
    pad_mesh : PadMesh — from :func:`porolube.pad.mesh.pad_mesh`
    permeability : float — k (m²), > 0
    viscosity : float — pore-fluid viscosity μ (Pa·s), > 0

    Returns
    -------
    DarcyPad

    References
    ----------
    docs/theory.md, "Pad equations and boundary conditions".
    """
    if not (np.isfinite(permeability) and permeability > 0):
        raise UserInputError(f"pad.permeability must be > 0 (m²) for a porous pad, got {permeability!r}")
    mesh = pad_mesh.mesh
    basis = Basis(mesh, ElementQuad1())
    conductance = permeability / viscosity
    A = (conductance * _laplace.assemble(basis)).tocsr()

    xy = mesh.p
    tol_y = 1e-9 * pad_mesh.height
    tol_x = 1e-9 * pad_mesh.length
    on_top = np.abs(xy[1]) < tol_y
    on_wall = (np.abs(xy[0]) < tol_x) | (np.abs(xy[0] - pad_mesh.length) < tol_x)
    top = np.flatnonzero(on_top)
    top = top[np.argsort(xy[0, top])]
    if top.size != pad_mesh.x_nodes.size or not np.allclose(xy[0, top], pad_mesh.x_nodes, rtol=0, atol=tol_x):
        raise UserInputError("the pad mesh's surface vertices do not match its x_nodes")
    walls = np.flatnonzero(on_wall & ~on_top)
    interior = np.flatnonzero(~on_top & ~on_wall)

    a_ii = A[interior][:, interior].tocsc()
    a_it = A[interior][:, top].tocsr()
    a_ti = A[top][:, interior].tocsr()
    a_tt = A[top][:, top].toarray()
    lu = spla.splu(a_ii)
    dtn = a_tt - a_ti @ lu.solve(a_it.toarray())
    # symmetrise: A is symmetric, so S is, up to round-off of the triangular solves
    dtn = 0.5 * (dtn + dtn.T)
    for arr in (top, walls, interior, dtn):
        arr.setflags(write=False)
    return DarcyPad(
        pad_mesh=pad_mesh,
        conductance=conductance,
        top_nodes=top,
        wall_nodes=walls,
        interior_nodes=interior,
        stiffness=A,
        dtn=dtn,
        _lu=lu,
        _a_it=a_it,
    )
