"""Plots of pad fields: contour maps and the deformed mesh (matplotlib, imported lazily).

Each function takes a :class:`porolube.pad.fields.PadFields`, an optional ``ax`` and
returns the axes; nothing here computes physics.
"""
from __future__ import annotations

import numpy as np

_COMPONENTS = {
    "u_x": ("displacement", 0, "u_x (µm)", 1e6),
    "u_y": ("displacement", 1, "u_y (µm)", 1e6),
    "pore_pressure": ("pore_pressure", None, "p (kPa)", 1e-3),
    "sigma_xx": ("effective_stress", 0, "σ'_xx (kPa)", 1e-3),
    "sigma_yy": ("effective_stress", 1, "σ'_yy (kPa)", 1e-3),
    "sigma_xy": ("effective_stress", 3, "σ'_xy (kPa)", 1e-3),
    "w_x": ("darcy_flux", 0, "w_x (m/s)", 1.0),
    "w_y": ("darcy_flux", 1, "w_y (m/s)", 1.0),
}


def _axes(ax):
    if ax is None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(7, 2.6))
    return ax


def _triangles(cells: np.ndarray) -> np.ndarray:
    return np.vstack([cells[:, [0, 1, 2]], cells[:, [0, 2, 3]]])


def field_values(fields, name: str) -> tuple[np.ndarray, str, float]:
    """(vertex values in SI, colour-bar label, display scale) of a named field component."""
    if name not in _COMPONENTS:
        raise ValueError(f"field must be one of {sorted(_COMPONENTS)}, got {name!r}")
    attr, col, label, scale = _COMPONENTS[name]
    data = getattr(fields, attr)
    if data is None:
        raise ValueError(f"this pad has no {attr} (dry pad)")
    return (data if col is None else data[:, col]), label, scale


def plot_pad_field(fields, name: str = "pore_pressure", ax=None, levels: int = 20, colorbar: bool = True):
    """Filled contours of one field component over the pad (x, y in mm).

    Parameters
    ----------
    fields : PadFields
    name : str — one of u_x, u_y, pore_pressure, sigma_xx, sigma_yy, sigma_xy, w_x, w_y
    ax : matplotlib Axes, optional
    levels : int — number of contour levels

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.tri as mtri

    ax = _axes(ax)
    values, label, scale = field_values(fields, name)
    tri = mtri.Triangulation(fields.points[:, 0] * 1e3, fields.points[:, 1] * 1e3, _triangles(fields.cells))
    shown = values * scale
    if np.ptp(shown) == 0:
        shown = shown + np.linspace(0, 1e-12, shown.size)  # contourf needs a range
    cs = ax.tricontourf(tri, shown, levels=levels, cmap="viridis")
    if colorbar:
        ax.figure.colorbar(cs, ax=ax, label=label)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_aspect("equal")
    ax.set_title(f"{label} at t = {fields.t:.3g} s")
    return ax


def plot_deformed_mesh(fields, scale: float | None = None, ax=None, show_undeformed: bool = True):
    """The mesh displaced by ``scale`` × u (x, y in mm); ``scale`` defaults to 10 % of H per max |u|.

    Returns
    -------
    matplotlib Axes
    """
    from matplotlib.collections import PolyCollection

    ax = _axes(ax)
    pts = fields.points
    umax = float(np.max(np.abs(fields.displacement)))
    height = float(np.ptp(pts[:, 1]))
    if scale is None:
        scale = 0.1 * height / umax if umax > 0 else 1.0
    moved = pts + scale * fields.displacement
    if show_undeformed:
        ax.add_collection(PolyCollection(pts[fields.cells] * 1e3, facecolors="none", edgecolors="0.8", linewidths=0.4))
    ax.add_collection(PolyCollection(moved[fields.cells] * 1e3, facecolors="none", edgecolors="C0", linewidths=0.6))
    ax.autoscale_view()
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"deformed mesh, displacement × {scale:.3g}, t = {fields.t:.3g} s")
    return ax
