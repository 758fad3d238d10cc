"""Plots of a finite-width pad: the film pressure over the pad's face, and the mid-width section against the plane pad.

Each function takes result records and a matplotlib ``ax``; :func:`width_figure` puts the
two side by side.  A half model's map is mirrored about the mid-width line, so the whole
face is shown.

References
----------
docs/finite-width.md.
"""
from __future__ import annotations

import numpy as np


def _face(steady):
    """(x, z, P) at every DOF of the film mesh, a half model mirrored to the whole width (m, m, Pa)."""
    fm = steady.mesh
    x, z, P = fm.dof_x, fm.dof_z, steady.P_dofs
    if fm.half:
        x, z, P = np.concatenate([x, x]), np.concatenate([z, fm.width - z]), np.concatenate([P, P])
    return x, z, P


def face_table(steady) -> dict:
    """``film_map.csv``'s columns: x, z, h and P at every film node of the whole face, sorted by (z, x)."""
    x, z, P = _face(steady)
    keep = np.unique(np.round(np.column_stack([z, x]) / steady.mesh.length, 12), axis=0, return_index=True)[1]
    order = keep[np.lexsort((x[keep], z[keep]))]
    h = steady.h_o + (steady.h[0] - steady.h_o) * (1.0 - x[order] / steady.mesh.length)
    return {"x_m": x[order], "z_m": z[order], "h_m": h, "P_Pa": P[order]}


def plot_pressure_map(steady, ax):
    """Filled contours of the film pressure P(x, z) (kPa) over the pad's face (mm), its maximum marked."""
    from matplotlib.ticker import MaxNLocator

    x, z, P = _face(steady)
    p_kpa = P * 1e-3
    levels = MaxNLocator(nbins=20, steps=[1, 2, 2.5, 5, 10]).tick_values(min(0.0, p_kpa.min()), p_kpa.max())
    cs = ax.tricontourf(x * 1e3, z * 1e3, p_kpa, levels=levels, cmap="viridis")
    ax.figure.colorbar(cs, ax=ax, label="film pressure P (kPa)", ticks=MaxNLocator(nbins=6, steps=[1, 2, 2.5, 5, 10]))
    ax.plot(steady.max_pressure_x * 1e3, steady.max_pressure_z * 1e3, "+", color="w", ms=9)
    ax.axhline(0.5 * steady.width * 1e3, color="w", lw=0.6, ls=":")
    ax.set_xlabel("x (mm), sliding direction")
    ax.set_ylabel("z (mm), across the width")
    ax.set_aspect("equal")
    return ax


def plot_mid_section(steady, plane, ax):
    """P(x) along the mid-width line beside the plane pad's P(x) at the same mean load W/B (kPa against mm)."""
    ax.plot(steady.x * 1e3, steady.P * 1e-3, color="C0", label=f"finite pad, W = {steady.load:.4g} N, B = {steady.width * 1e3:.4g} mm: "
            f"mid-width (h_o = {steady.h_o * 1e6:.3f} µm)")
    if plane is not None:
        ax.plot(plane.x * 1e3, plane.P * 1e-3, color="C1", ls="--",
                label=f"plane pad, W/B = {plane.load:.4g} N/m (h_o = {plane.h_o * 1e6:.3f} µm)")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("film pressure P (kPa)")
    top = max(float(steady.P.max()), float(plane.P.max()) if plane is not None else 0.0) * 1e-3
    ax.set_ylim(top=1.3 * top)  # room for the legend above the curves
    ax.legend(loc="upper left", fontsize="small")
    return ax


def width_figure(steady, plane, fig):
    """The pressure map and the mid-width section side by side, on ``fig``."""
    a, b = fig.subplots(1, 2, width_ratios=[1.2, 1.0])
    plot_pressure_map(steady, a)
    plot_mid_section(steady, plane, b)
    return fig
