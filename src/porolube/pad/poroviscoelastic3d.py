"""The poroviscoelastic pad of finite width in 3-D, in time and at rest (docs/finite-width.md).

The 3-D form of the plane pad (:mod:`porolube.pad.poroviscoelastic`; docs/theory.md, "Pad
equations and boundary conditions"): small strain, Biot coefficient 1, incompressible fluid and
grains, the Prony skeleton, the Taylor–Hood pair (triquadratic Hex2 displacement, trilinear Hex1
pore pressure), so the undrained early-time and the k = 0 incompressible responses carry no
pressure oscillations.  In the box x ∈ [0, L], y ∈ [−H, 0], z ∈ [0, B] (or the half [0, B/2]):

* the displacement is zero on the base and on the four side faces (glued); a half model's
  mid-width plane carries u_z = 0 (:func:`porolube.pad.elastic3d.fixed_displacement_dofs`);
* a porous pad (k > 0) is drained on its four side faces (p = 0), impermeable at the base and
  on the symmetry plane, and its pore pressure equals the film pressure at the top vertices;
* the film presses on the top face: −∫ P v_y over the face, with P the film's Q2 field.

The film's nodes are the top face's Hex2 DOFs (the film mesh is the pad's top grid), so the pad's
surface u_y is read at every film node; the pore pressure takes the film's values at the vertices
among them (its trace is the film pressure's bilinear interpolant), and the Darcy flux into the
pad is the reaction there, carried back to the film nodes by the transpose of that interpolation
(:attr:`PoroviscoelasticPad3D.top_select`): the film's leakage term and the pad's inflow are one
number, node by node.

Everything else is the plane pad's, unchanged: the operators are assembled once with unit moduli;
steady, instantaneous and step systems are their linear combinations; a drained pad with equal
shear and bulk Prony weights (the study's) steps through its modal reduction, with no sparse
solve per step size (:mod:`porolube.pad.modal`), a k = 0 pad through the scaled instantaneous
response (:class:`porolube.pad.stepping.ScaledCreepStepper`).

References
----------
docs/theory.md, "Pad equations and boundary conditions", "Pad: poroviscoelastic finite elements";
docs/finite-width.md.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import Basis, BilinearForm, ElementHex1, ElementHex2, FacetBasis, asm

from porolube.errors import UserInputError
from porolube.pad.elastic3d import (divergence_matrix, elasticity_matrices, film_dofs, fixed_displacement_dofs,
                                    pad_box_mesh, surface_graded_depths)
from porolube.pad.operators import PadOperators
from porolube.pad.poroviscoelastic import PoroviscoelasticPad
from porolube.pad.records import PadMaterial

__all__ = ["PoroviscoelasticPad3D"]


@BilinearForm
def _laplace(p, q, _):
    return p.grad[0] * q.grad[0] + p.grad[1] * q.grad[1] + p.grad[2] * q.grad[2]


@BilinearForm
def _mass(p, q, _):
    return p * q


@BilinearForm
def _top_load(p, v, _):
    return -p * v


@dataclass(frozen=True)
class VectorDofs:
    """The vector displacement's DOFs, 3 i + c for component c at the scalar Hex2 DOF i: their
    count ``N`` and locations ``doflocs`` (3, N), what the pad's set-up reads of a basis."""

    N: int
    doflocs: np.ndarray


class PoroviscoelasticPad3D(PoroviscoelasticPad):
    """The 3-D pad under a finite film (module docstring).

    Parameters
    ----------
    film_mesh : porolube.film.reynolds2d.FilmMesh2D — its grid in x and z is extruded through the depth
    height : float — H (m)
    material : PadMaterial — saturated (a dry finite pad is not available)
    ny : int — Hex2 cells through the depth
    first_dy : float, optional — the cell at the surface (m), geometric below it
        (:func:`porolube.pad.elastic3d.surface_graded_depths`); default a cosine map
    step_method : as :class:`PoroviscoelasticPad`

    The film's free DOFs are the pad's film nodes, in the film's order: ``n_top`` of them.
    """

    def __init__(self, film_mesh, height: float, material: PadMaterial, *, ny: int = 4,
                 first_dy: float | None = None, step_method: str = "auto", pressure: str = "auto"):
        if not material.saturated:
            raise UserInputError("pad.saturated: a finite flexible pad is a saturated pad in this version")
        if ny < 1:
            raise UserInputError(f"the pad needs at least one cell through its depth, got {ny}")
        self.film_mesh, self.height, self.cells_y = film_mesh, float(height), int(ny)
        if pressure not in ("auto", "hex1", "hex2"):
            raise ValueError(f"pressure must be 'auto', 'hex1' or 'hex2', got {pressure!r}")
        if pressure == "auto":
            pressure = "hex2" if material.mobility > 0 else "hex1"
        self.pressure_element = pressure
        ys = None if first_dy is None else surface_graded_depths(ny, height, first_dy)
        mesh = pad_box_mesh(film_mesh, height, ny, ys)
        basis = Basis(mesh, ElementHex2())
        basis_p = basis.with_element(ElementHex1()) if pressure == "hex1" else basis
        film = film_dofs(basis, film_mesh, height)
        self.scalar_basis, self.film_nodes = basis, film
        n_u, n_f = 3 * basis.N, film.size
        facets = mesh.facets_satisfying(lambda x: np.abs(x[1]) < 1e-9 * height)
        fb = FacetBasis(mesh, ElementHex2(), facets=facets)
        face = asm(_top_load, fb).tocsc()[:, film].tocoo()
        top_load = sp.csr_matrix((face.data, (3 * face.row + 1, face.col)), shape=(n_u, n_f))
        # the vertices among the film nodes: the pore pressure's Dirichlet DOFs (Hex1 DOF = vertex)
        if pressure == "hex1":
            vertex_of = {int(d): v for v, d in enumerate(basis.nodal_dofs[0])}
            cols = np.array([j for j, d in enumerate(film) if int(d) in vertex_of], dtype=int)
            verts = np.array([vertex_of[int(film[j])] for j in cols], dtype=int)
            self._vertex_cols, self._vertex_dofs = cols, basis_p.nodal_dofs[0][verts]
        else:
            self._vertex_cols, self._vertex_dofs = np.arange(film.size), film
        dev, vol = elasticity_matrices(basis)
        nodal = np.asarray(-(top_load.sum(axis=0))).ravel()
        ops = PadOperators(
            basis_u=VectorDofs(n_u, np.repeat(basis.doflocs, 3, axis=1)), basis_p=basis_p, deviatoric=dev,
            volumetric=vol, coupling=divergence_matrix(basis, basis_p), laplacian=asm(_laplace, basis_p).tocsr(),
            mass=asm(_mass, basis_p).tocsr(), top_load=top_load, top_vertices=self._vertex_dofs,
            top_uy=3 * film + 1, nodal_length=nodal)
        self._dtn: np.ndarray | None = None
        super().__init__(None, material, operators=ops, step_method=step_method, setup_cache=None)

    def _build_dof_map(self) -> None:
        fm, H = self.film_mesh, self.height
        fixed = [fixed_displacement_dofs(self.scalar_basis, fm.length, fm.width, H, fm.half)]
        self._p_film = np.zeros(0, dtype=int)
        self._p_film_cols = np.zeros(0, dtype=int)
        if self._drained:
            px, _, pz = self.ops.basis_p.doflocs
            tol = 1e-9 * fm.length
            wall = (px < tol) | (px > fm.length - tol) | (pz < tol)
            if not fm.half:
                wall |= pz > fm.width - tol
            self._p_film, self._p_film_cols = self._vertex_dofs, self._vertex_cols
            fixed.append(self.n_u + np.union1d(np.flatnonzero(wall), self._p_film))
        self._plate = False
        mesh = self.scalar_basis.mesh
        modelled = fm.width * (0.5 if fm.half else 1.0)
        self._reduce(np.concatenate(fixed), (fm.length * modelled * H / mesh.nelements) ** (1.0 / 3.0))

    @property
    def top_select(self) -> sp.csr_matrix:
        """(n_top, n_p): a pressure-space vector's rows at the film's vertex nodes, zero at the others
        (the transpose of the pore pressure's interpolation of the film pressure)."""
        if self._top_select is None:
            self._top_select = sp.csr_matrix(
                (np.ones(self._vertex_cols.size), (self._vertex_cols, self._vertex_dofs)), shape=(self.n_top, self.n_p))
        return self._top_select

    @property
    def x_top(self) -> np.ndarray:
        """The film nodes' x (m)."""
        fm = self.film_mesh
        return fm.dof_x[fm.free]

    def displacement_field(self, u: np.ndarray) -> np.ndarray:
        """The displacement (3, n) at the scalar Hex2 DOFs (m) of a full u-vector."""
        return np.asarray(u).reshape(-1, 3).T

    # ------------------------------------------------------------------ the relaxed, steady pad
    def _steady_matrix(self) -> np.ndarray:
        return self.steady_operator().matrix

    @property
    def compliance(self) -> np.ndarray:
        """C (m/Pa): the relaxed, steady u_y at the film nodes per unit film pressure there."""
        return self._steady_matrix()[: self.n_top]

    @property
    def dtn(self) -> np.ndarray | None:
        """The steady leakage operator S on the film nodes (m³/(Pa·s)), L = S P, the flow into the pad
        (symmetric); None for a nonporous pad."""
        if not self.drained:
            return None
        if self._dtn is None:
            self._dtn = -self._steady_matrix()[self.n_top:]
        return self._dtn

    def displacement(self, P_top: np.ndarray) -> np.ndarray:
        """Every displacement DOF (m) of the relaxed, steady pad under film pressures ``P_top`` (Pa)."""
        return self.steady_state(P_top)[0].u
