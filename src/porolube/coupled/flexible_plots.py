"""Plots of flexible-pad results: film profiles against the rigid pad, pad fields, load curve.

Plotting is separate from computing: each function takes result records and an optional
matplotlib ``ax`` and returns the axes; matplotlib is imported only when a plot is drawn
(Agg backend).
"""
from __future__ import annotations

import numpy as np


def _axes(ax):
    if ax is not None:
        return ax
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(figsize=(6, 4))[1]


def plot_film_against_rigid(steady, rigid, ax=None):
    """Film thickness h(x) of the flexible pad and of the rigid pad with the same k (µm against mm)."""
    ax = _axes(ax)
    ax.plot(steady.x * 1e3, steady.h * 1e6, color="C1", label=f"flexible, h_o = {steady.h_o * 1e6:.3f} µm")
    ax.plot(rigid.x * 1e3, rigid.h * 1e6, color="0.4", ls="--", label=f"rigid, h_o = {rigid.h_o * 1e6:.3f} µm")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("film thickness h (µm)")
    ax.set_ylim(bottom=0.0)
    ax.legend(fontsize=8)
    return ax


def plot_pressure_against_rigid(steady, rigid, ax=None):
    """Film pressure P(x) of the flexible and the rigid pad (kPa against mm); sub-ambient zones shaded."""
    ax = _axes(ax)
    ax.plot(steady.x * 1e3, steady.P * 1e-3, color="C0", label="flexible")
    ax.plot(rigid.x * 1e3, rigid.P * 1e-3, color="0.4", ls="--", label="rigid")
    ax.axhline(0.0, color="0.6", lw=0.8)
    if steady.min_pressure < 0:
        ax.fill_between(steady.x * 1e3, np.minimum(steady.P, 0) * 1e-3, 0.0, color="C3", alpha=0.3,
                        label=f"sub-ambient, min {steady.min_pressure * 1e-3:.3g} kPa")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("film pressure P (kPa)")
    ax.legend(fontsize=8)
    return ax


def plot_deformed_mesh(fields, scale: float | None = None, ax=None):
    """The pad mesh displaced by ``scale`` × u (mm); by default u is magnified to 5 % of H."""
    ax = _axes(ax)
    pts, u = fields.points, fields.displacement
    height = float(np.ptp(pts[:, 1]))
    umax = float(np.max(np.abs(u))) or 1.0
    scale = 0.05 * height / umax if scale is None else scale
    xy = pts + scale * u
    from matplotlib.collections import PolyCollection

    polys = xy[fields.cells] * 1e3
    ax.add_collection(PolyCollection(polys, facecolor="none", edgecolor="0.3", lw=0.3))
    ax.autoscale_view()
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"deformed pad (displacement × {scale:.3g})", fontsize=9)
    return ax


def plot_pad_scalar(fields, values, label: str, ax=None):
    """Filled contours of a vertex field on the pad (``values`` already in display units)."""
    ax = _axes(ax)
    pts = fields.points * 1e3
    lo, hi = float(np.min(values)), float(np.max(values))
    levels = np.linspace(lo, hi if hi > lo else lo + 1.0, 21)
    cs = ax.tricontourf(pts[:, 0], pts[:, 1], values, levels=levels, cmap="viridis")
    ax.figure.colorbar(cs, ax=ax, label=label)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return ax


def pad_fields_figure(fields):
    """Deformed mesh, pore pressure and Darcy-flux magnitude in one figure; returns it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(3, 1, figsize=(8, 8), constrained_layout=True)
    plot_deformed_mesh(fields, ax=axes[0])
    if fields.pore_pressure is not None:
        plot_pad_scalar(fields, fields.pore_pressure * 1e-3, "pore pressure p (kPa)", ax=axes[1])
    else:
        axes[1].set_axis_off()
        axes[1].text(0.5, 0.5, "no pore fluid (dry pad)", ha="center", transform=axes[1].transAxes)
    flux = np.hypot(fields.darcy_flux[:, 0], fields.darcy_flux[:, 1])
    if np.max(flux) > 0:
        plot_pad_scalar(fields, flux * 1e9, "|w| Darcy flux (nm/s)", ax=axes[2])
    else:
        axes[2].set_axis_off()
        axes[2].text(0.5, 0.5, "no Darcy flow (k = 0)", ha="center", transform=axes[2].transAxes)
    return fig


def plot_load_curve(curve, ax=None):
    """h_o(W) of a :class:`porolube.coupled.flexible.LoadCurve`, with its capacity marked."""
    ax = _axes(ax)
    ax.plot(curve.load, curve.h_o * 1e6, color="C0", marker=".", ms=3)
    if curve.capacity is not None:
        ax.axvline(curve.capacity, color="C3", ls="--", lw=0.8, label=f"capacity {curve.capacity:.4g} N/m")
        ax.legend(fontsize=8)
    ax.set_xlabel("load W (N/m)")
    ax.set_ylabel("outlet film h_o (µm)")
    ax.set_yscale("log")
    return ax
