"""The pad mesh's default wall and surface cells: what a case gets when it leaves them unset.

Pure arithmetic on plain numbers, so that the case checks (:mod:`porolube.io.ranges`),
the study's quick settings and its report can read the defaults without importing a
solver.  :func:`porolube.coupled.flexible.flexible_bearing` uses them for the mesh it builds.
"""
from __future__ import annotations

__all__ = ["default_first_dx", "default_first_dy"]


def default_first_dx(length: float, nx: int) -> float:
    """Smallest x cell at the walls when the case leaves it unset (m).

    The load is carried by a pressure spike at the glued outlet corner and the pore
    pressure has boundary layers at both drained walls: a porous pad's h_o and its early
    creep depend on the wall cell far more than on nx (docs/validation.md, "Flexible
    pads").  The wall cell is 1e-4 L (80/nx)² (2.5 µm for L = 25 mm at nx = 80), so refining
    nx refines the corners with it, never more than L/(8 nx) and never less than 1e-5 L.
    (An earlier floor of 2e-4 L came from scikit-fem's inverse isoparametric map failing on
    µm facets next to x = L; the top operators are now assembled with that wall at x = 0.)
    """
    return max(1e-5 * length, min(1e-4 * length * (80.0 / nx) ** 2, length / (8.0 * nx)))


def default_first_dy(height: float, ny: int) -> float:
    """Smallest y cell at the surface when the case leaves it unset: H/(6 ny) (m)."""
    return height / (6.0 * ny)
