"""Structured, graded pad meshes shared by every pad model.

The pad occupies x ∈ [0, L], y ∈ [−H, 0] (docs/theory.md, "Geometry and film thickness").  Cells are graded
geometrically toward the loaded surface y = 0 and toward the glued, drained
side walls x = 0 and x = L, where the film is thinnest and the pore pressure
has boundary layers.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from skfem import MeshQuad


def geometric_spacing(length: float, n: int, first: float) -> np.ndarray:
    """Cell sizes growing geometrically from ``first`` so that ``n`` cells fill ``length``.

    Parameters
    ----------
    length : float — total length (m)
    n : int — number of cells (≥ 1)
    first : float — size of the first cell (m); if ``first ≥ length/n`` the cells are uniform.

    Returns
    -------
    ndarray — the ``n`` cell sizes (m), smallest first.
    """
    if n < 1:
        raise ValueError("n must be at least 1")
    if first <= 0:
        raise ValueError("first cell size must be positive")
    if first * n >= length or n == 1:
        return np.full(n, length / n)

    def excess(r: float) -> float:
        return first * (r**n - 1.0) / (r - 1.0) - length

    # the last cell first·r^(n−1) cannot exceed the length, which brackets r without overflow
    upper = (length / first) ** (1.0 / (n - 1)) * (1.0 + 1e-12)
    ratio = brentq(excess, 1.0 + 1e-12, upper, xtol=1e-14)
    return first * ratio ** np.arange(n)


def graded_nodes(start: float, stop: float, n: int, first: float, ends: str = "both") -> np.ndarray:
    """Node coordinates on [start, stop] with ``n`` cells refined toward the given end(s).

    Parameters
    ----------
    start, stop : float — interval ends (m)
    n : int — number of cells
    first : float — size of the smallest cell (m)
    ends : {"both", "start", "stop", "none"} — where to refine

    Returns
    -------
    ndarray — ``n + 1`` increasing coordinates (m).
    """
    length = stop - start
    if ends == "none":
        return np.linspace(start, stop, n + 1)
    if ends == "both":
        n_left = n // 2
        n_right = n - n_left
        left = geometric_spacing(length / 2.0, n_left, first) if n_left else np.array([])
        right = geometric_spacing(length / 2.0, n_right, first)[::-1]
        sizes = np.concatenate([left, right])
    elif ends == "start":
        sizes = geometric_spacing(length, n, first)
    elif ends == "stop":
        sizes = geometric_spacing(length, n, first)[::-1]
    else:
        raise ValueError(f"ends must be 'both', 'start', 'stop' or 'none', not {ends!r}")
    nodes = start + np.concatenate([[0.0], np.cumsum(sizes)])
    nodes[-1] = stop
    return nodes


@dataclass(frozen=True)
class PadMesh:
    """A quadrilateral pad mesh: tensor-product, or tensor-product with a corner patch.

    Attributes
    ----------
    mesh : skfem.MeshQuad — with boundaries ``top`` (y = 0), ``bottom`` (y = −H),
        ``left`` (x = 0) and ``right`` (x = L)
    x_nodes : ndarray — vertex x-coordinates along the pad (m), increasing
    y_nodes : ndarray — vertex y-coordinates through the pad (m), from −H to 0
    length : float — pad length L (m)
    height : float — pad height H (m)
    patch : CornerPatch or None — the refined square at the outlet corner of a corner mesh
        (:mod:`porolube.pad.corner_mesh`); None for a tensor-product mesh, whose ``x_nodes``
        and ``y_nodes`` then span it
    """

    mesh: MeshQuad
    x_nodes: np.ndarray
    y_nodes: np.ndarray
    length: float
    height: float
    patch: object = None

    @property
    def n_cells_x(self) -> int:
        return self.x_nodes.size - 1

    @property
    def n_cells_y(self) -> int:
        return self.y_nodes.size - 1


def pad_mesh(
    length: float,
    height: float,
    nx: int,
    ny: int,
    *,
    first_dx: float | None = None,
    first_dy: float | None = None,
    x_ends: str = "both",
) -> PadMesh:
    """Build a pad mesh graded toward the surface and the side walls.

    Parameters
    ----------
    length : float — pad length L (m)
    height : float — pad height H (m)
    nx, ny : int — cells along x and through y
    first_dx : float, optional — smallest cell along x, at the walls (m); uniform if None
    first_dy : float, optional — smallest cell through y, at the surface (m); uniform if None
    x_ends : str — where to refine along x (see :func:`graded_nodes`)

    Returns
    -------
    PadMesh
    """
    if length <= 0 or height <= 0:
        raise ValueError("pad length and height must be positive")
    x = graded_nodes(0.0, length, nx, first_dx, x_ends) if first_dx else np.linspace(0.0, length, nx + 1)
    # refined toward y = 0 (the 'stop' end of [−H, 0])
    y = graded_nodes(-height, 0.0, ny, first_dy, "stop") if first_dy else np.linspace(-height, 0.0, ny + 1)
    tol_x = 1e-9 * length
    tol_y = 1e-9 * height
    mesh = MeshQuad.init_tensor(x, y).with_boundaries(
        {
            "top": lambda p: np.abs(p[1]) < tol_y,
            "bottom": lambda p: np.abs(p[1] + height) < tol_y,
            "left": lambda p: np.abs(p[0]) < tol_x,
            "right": lambda p: np.abs(p[0] - length) < tol_x,
        }
    )
    return PadMesh(mesh=mesh, x_nodes=x, y_nodes=y, length=float(length), height=float(height))
