"""The relaxed, steady flexible pad of finite width in 3-D, condensed onto the film (docs/finite-width.md).

The 3-D form of the plane pad's steady state (docs/theory.md, "Steady state", "Pad equations
and boundary conditions"): small strain, the skeleton fully relaxed (the Prony series' long-time
moduli G∞ = g∞ G0, K∞ = k∞ K0), the pore flow steady.  In the box x ∈ [0, L], y ∈ [−H, 0],
z ∈ [0, B] (or the half [0, B/2]) with total stress σ = σ′ − p I:

* porous pad (k > 0), drained: ∇·w = 0 gives Laplace's equation for the pore pressure p, with
  p = P on the film face, p = 0 on the four side faces, no flux through the base
  (:mod:`porolube.pad.darcy3d`); then ∇·σ = 0 with σ′ = 2G∞ dev ε + K∞ tr ε I, i.e.
  ∫ σ′(u):ε(v) − ∫ p ∇·v = −∫_top P v_y ds;
* nonporous pad (k = 0): undrained and incompressible, ∇·u = 0 with p its multiplier and the
  shear relaxed to G∞ (the bulk terms idle): the Taylor–Hood pair Hex2 displacement / Hex1
  pressure, the 3-D form of the plane pad's Q2/Q1 pair.

The displacement is zero on the base and on the four side faces (glued); a half model's
mid-width plane carries u_z = 0 and no flux.  The displacement is triquadratic (Hex2) on the
tensor mesh extruded from the film's Q2 mesh, so the top face's u_y DOFs sit at the film's DOFs;
a porous pad's pore pressure is the Hex2 field of :mod:`porolube.pad.darcy3d` (known once P is:
the drained steady flow does not depend on u), so it takes the film's pressure exactly.

Condensation: one sparse factorisation of the pad's matrix and one solve per film DOF's unit
pressure give the compliance C (m/Pa), u_y(film free DOFs) = C P.  u_y vanishes on the film's
ambient edges, which lie on glued faces.

References
----------
docs/theory.md, "Pad equations and boundary conditions", "Steady state"; docs/finite-width.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from skfem import Basis, BilinearForm, ElementHex1, ElementHex2, FacetBasis, MeshHex, asm

from porolube.errors import UserInputError
from porolube.pad.darcy3d import DarcyPad3D, darcy_pad_3d, depth_nodes
from porolube.pad.linalg import solve_columns, symmetric_superlu

__all__ = ["ElasticPad3D", "elastic_pad_3d", "elasticity_matrices", "divergence_matrix", "pad_box_mesh", "surface_graded_depths",
           "fixed_displacement_dofs"]


@BilinearForm
def _top_load_form(p, v, _):
    return -p * v


def _gradients(basis: Basis) -> tuple[np.ndarray, np.ndarray]:
    """(∇φ_i at the quadrature points, (n_local, 3, n_elements, n_points); the weights dx)."""
    grads = np.array([basis.basis[i][0].grad for i in range(basis.Nbfun)])
    return grads, basis.dx


def elasticity_matrices(basis: Basis) -> tuple[sp.csr_matrix, sp.csr_matrix]:
    """The deviatoric and volumetric matrices of a vector field on the scalar ``basis`` (unit moduli).

    Deviatoric: ∫ 2 [ε(u):ε(v) − ⅓ ∇·u ∇·v]; volumetric: ∫ ∇·u ∇·v.  Vector DOF 3 i + c is
    component c at scalar DOF i.  With T_ab = ∫ ∂_a φ_i ∂_b φ_j the block (test c, trial d) is
    δ_cd Σ_a T_aa + T_dc − ⅔ T_cd (deviatoric) and T_cd (volumetric), assembled from the
    element tensors in one vectorised pass.
    """
    g, dx = _gradients(basis)
    n_l = basis.Nbfun
    ge = np.transpose(g, (2, 1, 0, 3))  # (e, a, i, q)
    T = np.empty((dx.shape[0], n_l, n_l, 3, 3))
    for a in range(3):
        weighted = ge[:, a] * dx[:, None, :]
        for b in range(3):
            T[..., a, b] = weighted @ np.swapaxes(ge[:, b], 1, 2)
    lap = np.einsum("eijaa->eij", T)
    eye = np.eye(3)
    dev = (eye[None, None, None] * lap[..., None, None] + np.swapaxes(T, 3, 4)
           - (2.0 / 3.0) * T)  # [e, i, j, c, d]
    vol = T
    dofs = basis.element_dofs  # (n_l, n_e)
    rows = (3 * dofs.T[:, :, None, None, None] + np.arange(3)[None, None, None, :, None])
    cols = (3 * dofs.T[:, None, :, None, None] + np.arange(3)[None, None, None, None, :])
    rows = np.broadcast_to(rows, (dofs.shape[1], n_l, n_l, 3, 3)).ravel()
    cols = np.broadcast_to(cols, (dofs.shape[1], n_l, n_l, 3, 3)).ravel()
    n = 3 * basis.N
    return (sp.coo_matrix((dev.ravel(), (rows, cols)), shape=(n, n)).tocsr(),
            sp.coo_matrix((vol.ravel(), (rows, cols)), shape=(n, n)).tocsr())


def divergence_matrix(basis: Basis, basis_q: Basis) -> sp.csr_matrix:
    """∫ q_i ∇·u (rows: the scalar ``basis_q`` on the same quadrature; columns: vector DOFs 3 j + d)."""
    g, dx = _gradients(basis)
    q = np.array([np.asarray(basis_q.basis[i][0]) for i in range(basis_q.Nbfun)])
    qe = np.transpose(q, (1, 0, 2)) * dx[:, None, :]  # (e, i, q)
    ge = np.transpose(g, (2, 1, 3, 0))  # (e, d, q, j)
    Q = np.stack([qe @ ge[:, d] for d in range(3)], axis=-1)
    dq, du = basis_q.element_dofs, basis.element_dofs
    ne = du.shape[1]
    rows = np.broadcast_to(dq.T[:, :, None, None], (ne, dq.shape[0], du.shape[0], 3)).ravel()
    cols = np.broadcast_to(3 * du.T[:, None, :, None] + np.arange(3), (ne, dq.shape[0], du.shape[0], 3)).ravel()
    return sp.coo_matrix((Q.ravel(), (rows, cols)), shape=(basis_q.N, 3 * basis.N)).tocsr()


def pad_box_mesh(film_mesh, height: float, ny: int, y_nodes: np.ndarray | None = None) -> MeshHex:
    """The pad's hex mesh: the film's grid in x and z extruded through the depth (``y_nodes``, default
    :func:`porolube.pad.darcy3d.depth_nodes`, graded toward the top)."""
    xs, zs = np.unique(film_mesh.mesh.p[0]), np.unique(film_mesh.mesh.p[1])
    return MeshHex.init_tensor(xs, depth_nodes(ny, height) if y_nodes is None else np.asarray(y_nodes, float), zs)


def surface_graded_depths(ny: int, height: float, first: float) -> np.ndarray:
    """``ny + 1`` depths from −H to 0 (m), geometric from a cell ``first`` (m) at the surface y = 0
    (the cosine map of :func:`depth_nodes` where that is finer)."""
    cosine = depth_nodes(ny, height)
    if first >= cosine[-1] - cosine[-2]:
        return cosine
    lo, hi = 1.0 + 1e-12, 100.0
    for _ in range(200):  # first (r^ny − 1)/(r − 1) = H: the growth ratio r by bisection
        r = 0.5 * (lo + hi)
        lo, hi = (r, hi) if first * (r**ny - 1.0) / (r - 1.0) < height else (lo, r)
    edges = np.concatenate([[0.0], np.cumsum(first * r ** np.arange(ny))])
    return np.sort(-height * edges / edges[-1])


def fixed_displacement_dofs(basis: Basis, length: float, width: float, height: float, half: bool) -> np.ndarray:
    """Vector DOFs (3 i + c on the scalar ``basis``) held at zero: every component on the base and the four
    side faces (glued), and u_z on a half model's mid-width plane z = B/2 (symmetry)."""
    px, py, pz = basis.doflocs
    tol = 1e-9 * length
    glued = (px < tol) | (px > length - tol) | (pz < tol) | (py < -height + 1e-9 * height)
    if not half:
        glued |= pz > width - tol
    fixed = [3 * np.flatnonzero(glued) + c for c in range(3)]
    if half:
        fixed.append(3 * np.flatnonzero(~glued & (pz > 0.5 * width - tol)) + 2)
    return np.unique(np.concatenate(fixed))


def _film_dofs(basis: Basis, film_mesh, height: float) -> np.ndarray:
    """The scalar Hex2 DOFs at the film's free DOFs (on y = 0), in the film's order."""
    px, py, pz = basis.doflocs
    L = film_mesh.length
    top = np.flatnonzero(np.abs(py) < 1e-9 * height)
    index = {(round(px[i] / L, 9), round(pz[i] / L, 9)): i for i in top}
    try:
        return np.array([index[(round(x / L, 9), round(z / L, 9))]
                         for x, z in zip(film_mesh.dof_x[film_mesh.free], film_mesh.dof_z[film_mesh.free])])
    except KeyError:  # pragma: no cover - a defect: the meshes share their grid
        raise RuntimeError("the pad's top DOFs do not match the film's") from None


@dataclass(frozen=True, eq=False)
class ElasticPad3D:
    """The relaxed, steady 3-D flexible pad condensed onto the film's free DOFs.

    Attributes
    ----------
    basis : skfem.Basis — scalar Hex2 on the pad's box (x, y, z); displacement DOF 3 i + c is
        component c at its DOF i
    compliance : ndarray — C (m/Pa): u_y at the film's free DOFs per unit film pressure there
    darcy : DarcyPad3D or None — a porous pad's steady Darcy flow (its ``dtn`` is the leakage
        operator L = S P, m³/(Pa·s)); None for k = 0
    top_uy : ndarray — the u_y DOFs under the film's free DOFs, in the film's order
    shear, bulk : float — G∞ and K∞ (Pa); bulk 0 for the incompressible k = 0 pad
    cells_y : int — Hex2 cells through the depth
    columns : ndarray — the full displacement per unit film pressure, (n_u, n_film_free) (m/Pa)
    """

    basis: Basis
    compliance: np.ndarray
    darcy: DarcyPad3D | None
    top_uy: np.ndarray
    shear: float
    bulk: float
    cells_y: int
    columns: np.ndarray = field(repr=False)

    @property
    def dtn(self) -> np.ndarray | None:
        """The leakage operator S on the film's free DOFs (m³/(Pa·s)), None for a nonporous pad."""
        return None if self.darcy is None else self.darcy.dtn

    def displacement(self, P_free: np.ndarray) -> np.ndarray:
        """Every displacement DOF (m) for film pressures ``P_free`` (Pa) on the film's free DOFs."""
        return self.columns @ np.asarray(P_free, dtype=float)


def elastic_pad_3d(film_mesh, height: float, *, shear: float, bulk: float, permeability: float,
                   viscosity: float, ny: int = 4, first_dy: float | None = None) -> ElasticPad3D:
    """Build and condense the steady 3-D pad under a film mesh (:class:`porolube.film.reynolds2d.FilmMesh2D`).

    Parameters
    ----------
    film_mesh : FilmMesh2D — its grid in x and z is extruded through the depth
    height : float — H (m)
    shear, bulk : float — the relaxed moduli G∞, K∞ (Pa); ``bulk`` is ignored for k = 0
    permeability : float — k (m²); 0: the undrained, incompressible pad
    viscosity : float — μ of the pore fluid (Pa·s)
    ny : int — Hex2 cells through the depth
    first_dy : float, optional — the cell at the surface (m), geometric below it
        (:func:`surface_graded_depths`); default the cosine map of :func:`porolube.pad.darcy3d.depth_nodes`
    """
    if not (shear > 0 and np.isfinite(shear)):
        raise UserInputError(f"pad: the relaxed shear modulus must be positive (Pa), got {shear!r}")
    if ny < 1:
        raise UserInputError(f"the pad needs at least one cell through its depth, got {ny}")
    fm = film_mesh
    porous = permeability > 0
    ys = None if first_dy is None else surface_graded_depths(ny, height, first_dy)
    darcy = darcy_pad_3d(fm, height, permeability, viscosity, ny=ny, y_nodes=ys) if porous else None
    mesh = darcy.basis.mesh if porous else pad_box_mesh(fm, height, ny, ys)
    basis = darcy.basis if porous else Basis(mesh, ElementHex2())
    film = _film_dofs(basis, fm, height)
    top_uy = 3 * film + 1
    n_u, n_f = 3 * basis.N, film.size
    # the surface load per unit film pressure: −∫ φ_j v_y ds on y = 0 (rows u_y)
    facets = mesh.facets_satisfying(lambda x: np.abs(x[1]) < 1e-9 * height)
    face = asm(_top_load_form, FacetBasis(mesh, ElementHex2(), facets=facets)).tocsc()[:, film].tocoo()
    load = np.zeros((n_u, n_f))
    np.add.at(load, (3 * face.row + 1, face.col), face.data)
    fixed = fixed_displacement_dofs(basis, fm.length, fm.width, height, fm.half)
    free_u = np.setdiff1d(np.arange(n_u), fixed)
    dev, vol = elasticity_matrices(basis)
    u = np.zeros((n_u, n_f))
    if porous:
        K = (shear * dev + bulk * vol).tocsr()
        # pore pressure per unit film pressure: p = P on the film, the Darcy interior solve below
        p = np.zeros((basis.N, n_f))
        p[darcy.top, np.arange(n_f)] = 1.0
        p[darcy.free] = darcy.interior_solve(-(darcy.stiffness[darcy.free][:, darcy.top]).toarray())
        rhs = load + divergence_matrix(basis, basis).T @ p  # + ∫ p ∇·v
        u[free_u] = solve_columns(symmetric_superlu(sp.csc_matrix(K[free_u][:, free_u])), rhs[free_u])
    else:
        bulk = 0.0
        coupling = divergence_matrix(basis, basis.with_element(ElementHex1()))[:, free_u]
        # the pressure unknowns scaled by G∞/ℓ (ℓ a mean cell size): both blocks of one size
        cell = (fm.length * 0.5 * fm.width * height / mesh.nelements) ** (1.0 / 3.0)
        scale = shear / cell
        A = sp.bmat([[shear * dev[free_u][:, free_u], -scale * coupling.T], [-scale * coupling, None]], format="csc")
        rhs = np.zeros((A.shape[0], n_f))
        rhs[: free_u.size] = load[free_u]
        u[free_u] = solve_columns(symmetric_superlu(A), rhs)[: free_u.size]
    C = u[top_uy]
    return ElasticPad3D(basis=basis, compliance=C, darcy=darcy, top_uy=top_uy, shear=float(shear),
                        bulk=float(bulk), cells_y=ny, columns=u)
