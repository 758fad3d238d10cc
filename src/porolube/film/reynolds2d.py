"""Finite elements for the 2-D modified Reynolds equation over a pad's top face (docs/finite-width.md, docs/theory.md, "Film: modified Reynolds equation").

The film covers 0 ≤ x ≤ L (the sliding direction) and 0 ≤ z ≤ B (across the width).
Its volume flux per unit length is

    q = −(h³Φ/12μ) ∇P + (U hΨ/2) e_x,

with the Beavers–Joseph factors Φ, Ψ of the plane film (:func:`porolube.film.reynolds.slip_factors`),
and its mass balance ∇·q + ∂h/∂t + L = 0, L the flow into the pad per unit area.
Multiplied by a test function v that vanishes on the ambient edges and integrated by
parts:

    ∫ (h³Φ/12μ) ∇P·∇v dA − ∫ (U hΨ/2) ∂v/∂x dA + ∫ (∂h/∂t) v dA + ∫ L v dA = 0.

A symmetry edge (the mid-width line z = B/2 of a half model) carries q·n = 0, the natural
condition of this form; the other edges carry P = 0 (ambient).  The discretisation is
continuous quadratic Lagrange elements (Q2) on a tensor mesh of quadrilaterals graded
toward the edges; h is evaluated at the quadrature points from the slider's geometry, so
the forms are exact functions of h_o.  Every kernel returns matrices and vectors; the
load-controlled solve is :mod:`porolube.coupled.rigid_width`.

References
----------
docs/theory.md, "Film: modified Reynolds equation"; docs/finite-width.md.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import Basis, BilinearForm, ElementQuad2, LinearForm, MeshQuad

from porolube.errors import UserInputError

__all__ = ["FilmMesh2D", "film_mesh_2d", "edge_nodes", "FilmForms", "film_forms", "restrict"]


def edge_nodes(n: int, span: float, ends: str) -> np.ndarray:
    """``n + 1`` node positions on [0, span] (m), clustered toward the end(s) by a cosine map.

    ends : "both" (x: inlet and outlet) or "start" (z of a half model: the side edge at 0,
    the symmetry line at span).
    """
    s = np.linspace(0.0, 1.0, n + 1)
    if ends == "both":
        t = 0.5 * (1.0 - np.cos(np.pi * s))
    elif ends == "start":
        t = 1.0 - np.cos(0.5 * np.pi * s)
    else:  # pragma: no cover - a defect
        raise ValueError(f"ends must be 'both' or 'start', got {ends!r}")
    t[0], t[-1] = 0.0, 1.0
    return span * t


@dataclass(frozen=True, eq=False)
class FilmMesh2D:
    """The film's mesh over the pad face and its Q2 basis.

    Attributes
    ----------
    mesh : skfem.MeshQuad — x along the sliding direction, z (the mesh's second
        coordinate) across the width from a side edge
    basis : skfem.Basis — Q2 on ``mesh``
    length : float — L (m)
    width : float — B (m), the pad's full width
    half : bool — the mesh covers 0 ≤ z ≤ B/2 with a symmetry edge at B/2
    ambient : ndarray — DOFs held at ambient pressure (the edges x = 0, x = L, z = 0 and,
        for a full model, z = B)
    free : ndarray — the other DOFs
    """

    mesh: MeshQuad
    basis: Basis
    length: float
    width: float
    half: bool
    ambient: np.ndarray
    free: np.ndarray

    @property
    def dof_x(self) -> np.ndarray:
        """x of every DOF (m)."""
        return self.basis.doflocs[0]

    @property
    def dof_z(self) -> np.ndarray:
        """z of every DOF, from a side edge (m)."""
        return self.basis.doflocs[1]

    @property
    def symmetry_factor(self) -> float:
        """What a half model's integrals are multiplied by for the whole pad (2, or 1)."""
        return 2.0 if self.half else 1.0


def film_mesh_2d(length: float, width: float, nx: int, nz: int, *, half: bool = True,
                 x_nodes: np.ndarray | None = None) -> FilmMesh2D:
    """A Q2 film mesh of ``nx`` cells along x and ``nz`` across (the half, or the whole width).

    Parameters
    ----------
    length, width : float — L and B (m)
    nx, nz : int — cells along x and across the modelled width (≥ 2 each)
    half : bool — model 0 ≤ z ≤ B/2 with a zero-flux symmetry edge at B/2 (True), or the whole width
    x_nodes : ndarray, optional — the ``nx + 1`` cell edges along x (m), from 0 to L; default
        :func:`edge_nodes` (a cosine map)
    """
    if nx < 2 or nz < 2:
        raise UserInputError(f"the 2-D film needs at least 2 × 2 cells, got {nx} × {nz}")
    if not (length > 0 and width > 0):
        raise UserInputError("geometry: the length and the width must be positive (m)")
    x = edge_nodes(nx, length, "both") if x_nodes is None else np.asarray(x_nodes, dtype=float)
    z = edge_nodes(nz, 0.5 * width, "start") if half else edge_nodes(nz, width, "both")
    mesh = MeshQuad.init_tensor(x, z)
    basis = Basis(mesh, ElementQuad2(), intorder=6)
    px, pz = basis.doflocs
    tol = 1e-12 * max(length, width)
    on_edge = (px < tol) | (px > length - tol) | (pz < tol)
    if not half:
        on_edge |= pz > width - tol
    ambient = np.flatnonzero(on_edge)
    free = np.flatnonzero(~on_edge)
    return FilmMesh2D(mesh=mesh, basis=basis, length=length, width=width, half=half, ambient=ambient, free=free)


def _kernels(h, mu: float, phi: float):
    """c₃ = h³Φ/12μ, c₂ = hΨ/2 and their h-derivatives (Φ = (h+4φ)/(h+φ), Ψ = (h+2φ)/(h+φ))."""
    c3 = h**3 * (h + 4.0 * phi) / (12.0 * mu * (h + phi))
    dc3 = c3 * (3.0 / h + 1.0 / (h + 4.0 * phi) - 1.0 / (h + phi))
    c2 = 0.5 * h * (h + 2.0 * phi) / (h + phi)
    dc2 = c2 * (1.0 / h + 1.0 / (h + 2.0 * phi) - 1.0 / (h + phi))
    return c3, dc3, c2, dc2


@dataclass(frozen=True, eq=False)
class FilmForms:
    """The assembled film at one slider height (full DOF set; rows are test functions).

    Attributes
    ----------
    A : sparse — ∫ c₃ ∇φ_j·∇φ_i (m³/(Pa·s))
    b : ndarray — ∫ U c₂ ∂φ_i/∂x, the Couette source (m³/s)
    dA : sparse — ∂A/∂h_o (m²/(Pa·s))
    db : ndarray — ∂b/∂h_o (m²/s)
    mass : ndarray — ∫ φ_i (m²): the squeeze term per unit ∂h/∂t, and the load weights
    """

    A: sp.csr_matrix
    b: np.ndarray
    dA: sp.csr_matrix
    db: np.ndarray
    mass: np.ndarray


def film_forms(fm: FilmMesh2D, gap, viscosity: float, speed: float, slip_length: float) -> FilmForms:
    """Assemble the film's forms for the film thickness ``gap(x)`` (m), a callable of x (m) with ∂h/∂h_o = 1.

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation"; the module docstring gives the weak form.
    """
    mu, phi, U = viscosity, slip_length, speed

    def coefficients(w):
        h = gap(w.x[0])
        if np.any(h <= 0):
            raise UserInputError(f"film thickness must stay positive, min h = {np.min(h):.3e} m")
        return _kernels(h, mu, phi)

    @BilinearForm
    def stiffness(u, v, w):
        c3 = coefficients(w)[0]
        return c3 * (u.grad[0] * v.grad[0] + u.grad[1] * v.grad[1])

    @BilinearForm
    def stiffness_dh(u, v, w):
        dc3 = coefficients(w)[1]
        return dc3 * (u.grad[0] * v.grad[0] + u.grad[1] * v.grad[1])

    @LinearForm
    def couette(v, w):
        return U * coefficients(w)[2] * v.grad[0]

    @LinearForm
    def couette_dh(v, w):
        return U * coefficients(w)[3] * v.grad[0]

    @LinearForm
    def unit(v, w):
        return v

    b = fm.basis
    return FilmForms(A=stiffness.assemble(b).tocsr(), b=couette.assemble(b), dA=stiffness_dh.assemble(b).tocsr(),
                     db=couette_dh.assemble(b), mass=unit.assemble(b))


def restrict(forms: FilmForms, free: np.ndarray) -> FilmForms:
    """The forms on the free DOFs only (rows and columns of the pressures that are unknown)."""
    return FilmForms(A=forms.A[free][:, free].tocsr(), b=forms.b[free], dA=forms.dA[free][:, free].tocsr(),
                     db=forms.db[free], mass=forms.mass[free])


#: c₃, c₂ and their h-derivatives at given film thicknesses (public, for the film over a deforming pad).
film_kernels = _kernels
