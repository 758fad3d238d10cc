"""Plots of pad fields: contour maps and the deformed mesh (matplotlib, imported lazily).

Each function takes a :class:`porolube.pad.fields.PadFields`, an optional ``ax`` and
returns the axes; nothing here computes physics, and no backend is chosen here.  A
field that spans decades (the Darcy flux, which is concentrated at the drained corners)
is drawn on a log colour scale; colour-bar ticks fall on round values; every map says
which time it shows.
"""
from __future__ import annotations

import numpy as np

_COMPONENTS = {
    "u_x": ("displacement", 0, "u_x (µm)", 1e6),
    "u_y": ("displacement", 1, "u_y (µm)", 1e6),
    "pore_pressure": ("pore_pressure", None, "pore pressure p (kPa)", 1e-3),
    "sigma_xx": ("effective_stress", 0, "σ'_xx (kPa)", 1e-3),
    "sigma_yy": ("effective_stress", 1, "σ'_yy (kPa)", 1e-3),
    "sigma_xy": ("effective_stress", 3, "σ'_xy (kPa)", 1e-3),
    "w_x": ("darcy_flux", 0, "w_x (m/s)", 1.0),
    "w_y": ("darcy_flux", 1, "w_y (m/s)", 1.0),
    "w_magnitude": ("darcy_flux", "magnitude", "|w| Darcy flux (m/s)", 1.0),
}
#: components drawn on a log colour scale by default (they span decades)
LOG_FIELDS = ("w_magnitude",)


def _axes(ax):
    if ax is None:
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
    if col == "magnitude":
        return np.hypot(data[:, 0], data[:, 1]), label, scale
    return (data if col is None else data[:, col]), label, scale


def plot_pad_field(fields, name: str = "pore_pressure", ax=None, levels: int = 20, colorbar: bool = True,
                   log: bool | None = None, when: str | None = None):
    """Filled contours of one field component over the pad (x, y in mm).

    Parameters
    ----------
    fields : PadFields
    name : str — one of u_x, u_y, pore_pressure, sigma_xx, sigma_yy, sigma_xy, w_x, w_y, w_magnitude
    ax : matplotlib Axes, optional
    levels : int — number of contour levels (linear scale)
    colorbar : bool
    log : bool, optional — log colour scale; default for the fields in :data:`LOG_FIELDS`
    when : str, optional — which time the map shows, for its title (default from ``fields.t``)

    Returns
    -------
    matplotlib Axes
    """
    import matplotlib.tri as mtri
    from matplotlib.colors import LogNorm
    from matplotlib.ticker import LogLocator, MaxNLocator

    ax = _axes(ax)
    values, label, scale = field_values(fields, name)
    tri = mtri.Triangulation(fields.points[:, 0] * 1e3, fields.points[:, 1] * 1e3, _triangles(fields.cells))
    shown = values * scale
    log = name in LOG_FIELDS if log is None else log
    positive = shown[shown > 0]
    if log and positive.size:
        hi = float(positive.max())
        lo = max(float(positive.min()), hi * 1e-6)  # six decades below the largest value
        edges = 10.0 ** np.arange(np.floor(np.log10(lo)), np.ceil(np.log10(hi)) + 0.25, 0.25)
        cs = ax.tricontourf(tri, np.clip(shown, edges[0], edges[-1]), levels=edges, norm=LogNorm(edges[0], edges[-1]),
                            cmap="viridis")
        ticks = LogLocator(base=10.0)
    else:
        if np.ptp(shown) == 0:
            shown = shown + np.linspace(0, 1e-12, shown.size)  # contourf needs a range
        bounds = MaxNLocator(nbins=levels, steps=[1, 2, 2.5, 5, 10]).tick_values(shown.min(), shown.max())
        cs = ax.tricontourf(tri, shown, levels=bounds, cmap="viridis")
        ticks = MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10])
    if colorbar:
        ax.figure.colorbar(cs, ax=ax, label=label, ticks=ticks)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_aspect("equal")
    ax.set_title(f"{label}, {when or _when(fields.t)}", fontsize="medium")
    return ax


def _when(t: float) -> str:
    """"steady state" for the relaxed state (t = ∞), else "t = … s after the load step"."""
    return "steady state" if not np.isfinite(t) else f"t = {t:.3g} s after the load step"


def plot_deformed_mesh(fields, scale: float | None = None, ax=None, show_undeformed: bool = True,
                       when: str | None = None):
    """The mesh displaced by ``scale`` × u (x, y in mm); ``scale`` defaults to 10 % of H per max |u|;
    ``when`` says which time it shows (default from ``fields.t``).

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
    ax.set_title(f"deformed mesh, displacement × {scale:.3g}, {when or _when(fields.t)}", fontsize="medium")
    return ax


def pad_fields_figure(fields, fig=None, title: str | None = None, when: str | None = None):
    """Deformed mesh, pore pressure and Darcy-flux magnitude (log scale) in one figure.

    Parameters
    ----------
    fields : PadFields
    fig : matplotlib Figure, optional — drawn on (a new pyplot-free Figure by default)
    title : str, optional — a suptitle (e.g. the case and what differs from the reference)
    when : str, optional — which time the fields are at, for every panel's title

    Returns
    -------
    Figure
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 8.5), layout="constrained") if fig is None else fig
    axes = fig.subplots(3, 1)
    plot_deformed_mesh(fields, ax=axes[0], when=when)
    if fields.pore_pressure is not None:
        plot_pad_field(fields, "pore_pressure", ax=axes[1], when=when)
    else:
        axes[1].set_axis_off()
        axes[1].text(0.5, 0.5, "no pore fluid (dry pad)", ha="center", transform=axes[1].transAxes)
    if np.max(np.abs(fields.darcy_flux)) > 0:
        plot_pad_field(fields, "w_magnitude", ax=axes[2], when=when)
    else:
        axes[2].set_axis_off()
        axes[2].text(0.5, 0.5, "no Darcy flow (k = 0)", ha="center", transform=axes[2].transAxes)
    if title:
        from porolube.report.titles import suptitle

        suptitle(fig, title, fontsize="medium")
    return fig
