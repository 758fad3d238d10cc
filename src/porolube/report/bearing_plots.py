"""Plots of bearing results: film pressure and thickness profiles, pore pressure.

Plotting is separate from computing: each function takes a result record and an
optional matplotlib ``ax`` and returns the axes; matplotlib is imported only
when a plot is drawn (Agg backend).  :func:`profiles_figure` builds the
two-panel figure ``porolube run`` writes.  The compliance, storage/loss and
damping plots are those of :mod:`porolube.report.rheology_plots`.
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


def plot_pressure(steady, ax=None):
    """Film pressure P(x) of a steady state (kPa against mm)."""
    ax = _axes(ax)
    ax.plot(steady.x * 1e3, steady.P * 1e-3, color="C0")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("film pressure P (kPa)")
    ax.set_title(f"W = {steady.load:.4g} N/m, load centre {steady.load_centre * 1e3:.3f} mm")
    return ax


def plot_film(steady, ax=None):
    """Film thickness h(x) of a steady state (µm against mm)."""
    ax = _axes(ax)
    ax.plot(steady.x * 1e3, steady.h * 1e6, color="C1")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("film thickness h (µm)")
    ax.set_ylim(bottom=0.0)
    ax.set_title(f"h_o = {steady.h_o * 1e6:.4f} µm")
    return ax


def plot_pore_pressure(steady, pad_mesh, ax=None):
    """Filled contours of the pad's pore pressure p(x, y) (kPa), on the pad mesh."""
    ax = _axes(ax)
    xy = pad_mesh.mesh.p
    levels = np.linspace(min(0.0, steady.pore_pressure.min()), steady.pore_pressure.max(), 21) * 1e-3
    cs = ax.tricontourf(xy[0] * 1e3, xy[1] * 1e3, steady.pore_pressure * 1e-3, levels=levels, cmap="viridis")
    ax.figure.colorbar(cs, ax=ax, label="pore pressure p (kPa)")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_aspect("equal")
    return ax


def _figure(ncols: int):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(1, ncols, figsize=(5.5 * ncols, 4), constrained_layout=True)


def profiles_figure(steady):
    """Pressure and film-thickness profiles side by side; returns the figure."""
    fig, (a, b) = _figure(2)
    plot_pressure(steady, a)
    plot_film(steady, b)
    return fig
