"""The finite pad's 3-D building blocks: its box mesh, its elasticity and divergence matrices, its glued DOFs (docs/finite-width.md).

The pad of finite width (:mod:`porolube.pad.poroviscoelastic3d`) lives in the box x ∈ [0, L],
y ∈ [−H, 0], z ∈ [0, B] (or the half [0, B/2]), on the tensor mesh extruded from the film's Q2
mesh through the depth (graded toward the surface), so the top face's Hex2 DOFs sit at the film's
DOFs.  The displacement is triquadratic (Hex2), vector DOF 3 i + c being component c at the
scalar DOF i; it is zero on the base and on the four side faces (glued), and a half model's
mid-width plane carries u_z = 0.  The matrices here carry unit moduli and are assembled in one
vectorised pass over the element tensors.

References
----------
docs/theory.md, "Pad equations and boundary conditions"; docs/finite-width.md.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from skfem import Basis, MeshHex

from porolube.pad.darcy3d import depth_nodes

__all__ = ["elasticity_matrices", "divergence_matrix", "pad_box_mesh", "surface_graded_depths",
           "fixed_displacement_dofs", "film_dofs"]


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


def film_dofs(basis: Basis, film_mesh, height: float) -> np.ndarray:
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
