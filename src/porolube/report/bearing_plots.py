"""Plots of bearing results: film pressure and thickness profiles, pore pressure.

Plotting is separate from computing: each function takes a result record and an
optional matplotlib ``ax`` and returns the axes; matplotlib is imported only when a
plot is drawn, and the library never chooses a backend (without ``ax`` a pyplot
figure is made, which a notebook shows inline).  The figures ``porolube run`` writes
are assembled in :mod:`porolube.report.figures`.  The compliance, storage/loss and
damping plots are those of :mod:`porolube.report.rheology_plots`.
"""
from __future__ import annotations

import numpy as np


def _axes(ax):
    if ax is not None:
        return ax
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
    from matplotlib.ticker import MaxNLocator

    ax = _axes(ax)
    xy = pad_mesh.mesh.p
    p_kpa = steady.pore_pressure * 1e-3
    # contour levels and colour-bar ticks on round values
    levels = MaxNLocator(nbins=20, steps=[1, 2, 2.5, 5, 10]).tick_values(min(0.0, p_kpa.min()), p_kpa.max())
    cs = ax.tricontourf(xy[0] * 1e3, xy[1] * 1e3, p_kpa, levels=levels, cmap="viridis")
    ax.figure.colorbar(cs, ax=ax, label="pore pressure p (kPa)", ticks=MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_aspect("equal")
    return ax


def profiles_figure(steady, fig=None):
    """Pressure and film-thickness profiles side by side, on ``fig`` (a new Figure by default)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(11, 4), layout="constrained") if fig is None else fig
    a, b = fig.subplots(1, 2)
    plot_pressure(steady, a)
    plot_film(steady, b)
    return fig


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


def plot_load_curve(curve, ax=None, label=None):
    """h_o(W) of a :class:`porolube.coupled.records.LoadCurve`, with its capacity marked."""
    ax = _axes(ax)
    line, = ax.plot(curve.load, curve.h_o * 1e6, marker=".", ms=3, label=label)
    if curve.capacity is not None:
        ax.axvline(curve.capacity, color=line.get_color(), ls="--", lw=0.8,
                   label=f"capacity {curve.capacity:.4g} N/m" if label is None else None)
    if label is not None or curve.capacity is not None:
        ax.legend(fontsize=8)
    ax.set_xlabel("load W (N/m, per unit depth)")
    ax.set_ylabel("outlet film h_o (µm)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    return ax
