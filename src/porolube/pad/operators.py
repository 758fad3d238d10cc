"""Finite-element operators of the pad, assembled once per mesh (docs/theory.md, "Pad equations and boundary conditions").

The four stiffness-like operators of the Q2/Q1 Taylor–Hood pad (deviatoric, volumetric,
divergence coupling, Darcy Laplacian), the Q1 mass matrix and the surface load, all with
unit material coefficients, so that any material, step size or frequency is a linear
combination of them (docs/theory.md, "Pad: poroviscoelastic finite elements").

References
----------
docs/theory.md, "Pad equations and boundary conditions", "Pad: poroviscoelastic finite elements".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import Basis, BilinearForm, ElementQuad1, ElementQuad2, ElementVector, FacetBasis, LinearForm, asm
from skfem.helpers import ddot, div, dot, grad, sym_grad

from porolube.pad.mesh import PadMesh

__all__ = ["PadOperators", "assemble_operators"]


@dataclass(frozen=True)
class PadOperators:
    """Matrices assembled once per mesh (unit material coefficients).

    Attributes
    ----------
    basis_u, basis_p : skfem Basis — Q2 vector displacement, Q1 pressure (shared quadrature)
    deviatoric : csr_matrix — ∫ 2 [ε(u):ε(v) − ⅓ ∇·u ∇·v]  (m⁰ per unit modulus)
    volumetric : csr_matrix — ∫ ∇·u ∇·v
    coupling : csr_matrix — B = ∫ q ∇·u, shape (n_p, n_u) (m)
    laplacian : csr_matrix — ∫ ∇p·∇q (unit mobility)
    mass : csr_matrix — ∫ p q, the Q1 mass matrix (m²)
    top_load : csr_matrix — (n_u, n_top): load vector per unit nodal pressure, −∫ ψ_j v_y ds (m)
    top_vertices : ndarray — top vertex indices sorted by x (= their Q1 DOFs)
    top_uy : ndarray — u_y DOFs at the top vertices
    nodal_length : ndarray — ∫ ψ_j ds, each top node's share of the surface (m)
    """

    basis_u: Basis
    basis_p: Basis
    deviatoric: sp.csr_matrix
    volumetric: sp.csr_matrix
    coupling: sp.csr_matrix
    laplacian: sp.csr_matrix
    mass: sp.csr_matrix
    top_load: sp.csr_matrix
    top_vertices: np.ndarray
    top_uy: np.ndarray
    nodal_length: np.ndarray


@BilinearForm
def _deviatoric_form(u, v, w):
    # plane strain: ε_zz = 0, so the 3-D deviator gives ε:ε − (tr ε)²/3
    return 2.0 * (ddot(sym_grad(u), sym_grad(v)) - div(u) * div(v) / 3.0)


@BilinearForm
def _volumetric_form(u, v, w):
    return div(u) * div(v)


@BilinearForm
def _coupling_form(u, q, w):
    return q * div(u)


@BilinearForm
def _laplace_form(p, q, w):
    return dot(grad(p), grad(q))


@BilinearForm
def _mass_form(p, q, w):
    return p * q


@LinearForm
def _unit_form(q, w):
    return q


@BilinearForm
def _top_load_form(p, v, w):
    return -p * v[1]


def assemble_operators(pad_mesh: PadMesh, intorder: int = 4) -> PadOperators:
    """Assemble the mesh's operators once (scikit-fem; no hand-written element loops).

    Parameters
    ----------
    pad_mesh : PadMesh — the pad mesh (boundaries top, bottom, left, right)
    intorder : int — Gauss order (4 is exact for Q2 × Q2 on affine cells)

    Returns
    -------
    PadOperators
    """
    mesh = pad_mesh.mesh
    basis_u = Basis(mesh, ElementVector(ElementQuad2()), intorder=intorder)
    basis_p = basis_u.with_element(ElementQuad1())
    top_facets = mesh.boundaries["top"]
    top_vertices = np.unique(mesh.facets[:, top_facets])
    top_vertices = top_vertices[np.argsort(mesh.p[0, top_vertices])]
    if not np.allclose(mesh.p[0, top_vertices], pad_mesh.x_nodes, rtol=0, atol=1e-12 * pad_mesh.length):
        raise ValueError("top vertices do not match PadMesh.x_nodes")
    # The facet quadrature points are mapped back to reference coordinates by a Newton
    # iteration with an absolute tolerance (1e-12); its round-off grows with |x|, so µm
    # cells at x = L fail where the same cells at x = 0 do not.  Each half of the surface
    # is therefore assembled on a copy of the mesh translated to put its wall at x = 0
    # (the forms do not depend on x, so the operators are the same).
    mid = 0.5 * pad_mesh.length
    x_facet = mesh.p[0, mesh.facets[:, top_facets]].mean(axis=0)
    load, nodal = None, None
    for facets, shift in ((top_facets[x_facet < mid], 0.0), (top_facets[x_facet >= mid], -pad_mesh.length)):
        fb_u = FacetBasis(mesh.translated((shift, 0.0)) if shift else mesh, ElementVector(ElementQuad2()),
                          facets=facets, intorder=intorder)
        fb_p = fb_u.with_element(ElementQuad1())
        part, length = asm(_top_load_form, fb_p, fb_u), asm(_unit_form, fb_p)
        load = part if load is None else load + part
        nodal = length if nodal is None else nodal + length
    load = load.tocsc()[:, top_vertices].tocsr()
    nodal_length = nodal[top_vertices]
    return PadOperators(
        basis_u=basis_u,
        basis_p=basis_p,
        deviatoric=asm(_deviatoric_form, basis_u).tocsr(),
        volumetric=asm(_volumetric_form, basis_u).tocsr(),
        coupling=asm(_coupling_form, basis_u, basis_p).tocsr(),
        laplacian=asm(_laplace_form, basis_p).tocsr(),
        mass=asm(_mass_form, basis_p).tocsr(),
        top_load=load,
        top_vertices=top_vertices,
        top_uy=basis_u.nodal_dofs[1, top_vertices].copy(),
        nodal_length=nodal_length,
    )
