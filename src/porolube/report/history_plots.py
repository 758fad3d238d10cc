"""Figures of a history run: film and load against time, the load–film loop, profile snapshots.

Each function takes a :class:`porolube.analysis.history.HistoryAnalysis` and axes and returns
them (nothing here chooses a backend).  Labels come from :mod:`porolube.io.names`.

References
----------
docs/transient.md.
"""
from __future__ import annotations

import numpy as np

from porolube.io.names import label

__all__ = ["plot_history_series", "plot_load_film_loop", "plot_snapshots"]


def _load_key(analysis) -> str:
    """The load's name: per unit depth (a plane pad), or the pad's total in N (a finite pad)."""
    return "load_N" if getattr(analysis, "finite", False) else "load_N_per_m"


def plot_history_series(analysis, axes):
    """Minimum film and h_o (top), load (and speed, right axis) (bottom) against time."""
    r = analysis.result
    a, b = axes
    a.plot(r.t, r.min_film * 1e6, label="minimum film")
    if not np.allclose(r.h_o, r.min_film):
        a.plot(r.t, r.h_o * 1e6, "--", lw=1, label="outlet film h_o")
    if r.contact_time is not None:
        a.axhline(r.contact_film * 1e6, color="C3", lw=0.8, ls=":", label="contact film")
        a.axvline(r.contact_time, color="C3", lw=0.8, ls=":")
    a.set_ylabel("film (µm)")
    a.legend(fontsize="small")
    b.plot(r.t, r.load, color="C2", label=label(_load_key(analysis)))
    b.set_ylabel(label(_load_key(analysis)))
    b.set_xlabel(label("t_s"))
    if np.ptp(r.speed) > 0:
        c = b.twinx()
        c.plot(r.t, r.speed, color="C1", lw=1)
        c.set_ylabel(label("speed_m_per_s"), color="C1")
    return axes


def plot_load_film_loop(analysis, ax):
    """The load against the minimum film over each cycle (the last one bold)."""
    r, T = analysis.result, analysis.history.period
    n = int(np.ceil(r.t[-1] / T - 1e-9))
    for c in range(n):
        sel = (r.t >= c * T) & (r.t <= (c + 1) * T)
        ax.plot(r.min_film[sel] * 1e6, r.load[sel], lw=2 if c == n - 1 else 0.7,
                alpha=1.0 if c == n - 1 else 0.5, label=f"cycle {c + 1}" if c in (0, n - 1) else None)
    ax.set_xlabel("minimum film (µm)")
    ax.set_ylabel(label(_load_key(analysis)))
    ax.legend(fontsize="small")
    return ax


def plot_snapshots(analysis, axes):
    """Film pressure (top) and surface deflection or film (bottom) at the snapshot times."""
    r = analysis.result
    a, b = axes
    deflects = bool(np.any(r.u_y != 0))
    for i in analysis.snapshots:
        a.plot(r.x[i] * 1e3, r.P[i], label=f"t = {r.t[i]:.4g} s")
        y = -r.u_y[i] * 1e6 if deflects else r.h[i] * 1e6
        b.plot(r.x[i] * 1e3, y)
    a.set_ylabel(label("P_Pa"))
    a.legend(fontsize="small")
    b.set_ylabel("surface deflection −u_y (µm)" if deflects else "film thickness h (µm)")
    b.set_xlabel("position x (mm)" + (", the mid-width section" if getattr(analysis, "finite", False) else ""))
    return axes
