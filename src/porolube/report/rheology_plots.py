"""Plots of chain fits: creep data and fit, residuals, storage and loss, damping.

Plotting is separate from computing: each ``plot_*`` function takes a
:class:`~porolube.rheology.fitting.ChainFit` (and optionally a model-free
retardation spectrum) and an optional matplotlib ``ax``, and returns the axes.
matplotlib is imported only when a plot is drawn; the figures are pyplot-free, so no
backend is chosen here.
:func:`write_fit_figures` writes the figures ``porolube fit`` makes, as PNG and
PDF, atomically.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from porolube.io.provenance import atomic_savefig

FIGURE_NAMES = ("creep_fit", "storage_loss", "damping")


def _figure(figsize):
    """A pyplot-free figure: no backend is chosen here (the library never calls matplotlib.use)."""
    from matplotlib.figure import Figure

    return Figure(figsize=figsize)


def _axes(ax):
    return ax if ax is not None else _figure((6, 4)).subplots()


def _fit_label(fit) -> str:
    return f"fit, {fit.n_elements} element{'s' if fit.n_elements > 1 else ''}"


def _omega(omega):
    from porolube.rheology.spectrum import default_omega

    return default_omega() if omega is None else np.asarray(omega, dtype=float)


def plot_creep_fit(fit, ax=None):
    """Sampled compliance and the fitted chain's C(t) (m/N) against log time (s)."""
    ax = _axes(ax)
    t, C = fit.time_s, fit.compliance_m_per_N
    positive = t > 0
    ax.semilogx(t[positive], C[positive], "o", ms=3, mfc="none", color="C0", label="data")
    tt = np.logspace(np.log10(t[positive][0]), np.log10(t[-1]), 400)
    ax.semilogx(tt, fit.chain.compliance(tt), color="C3", label=_fit_label(fit))
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("compliance C (m/N)")
    ax.legend(loc="upper left")
    ax.set_title("creep compliance" + ("" if fit.success else " (fit failed its checks)"))
    return ax


def plot_residuals(fit, ax=None):
    """Residuals (C − C_model)/max C (%) against log time (s)."""
    ax = _axes(ax)
    t = fit.time_s
    positive = t > 0
    scale = float(np.max(fit.compliance_m_per_N))
    ax.semilogx(t[positive], 100 * fit.residuals[positive] / scale, ".", ms=3, color="C0")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("residual (% of max C)")
    # the number in a corner of the axes, not as a title
    ax.text(0.995, 0.96, f"weighted RMS residual {100 * fit.rms_residual:.3g} % of max C", transform=ax.transAxes,
            ha="right", va="top", fontsize="small", color="0.3")
    return ax


def plot_storage_loss(fit, model_free=None, omega=None, ax=None):
    """Storage K' and loss K'' (N/m) against ω (rad/s), log–log; the model-free
    spectrum (any record with ``impedance``) dashed if given."""
    ax = _axes(ax)
    w = _omega(omega)
    k = fit.chain.impedance(w)
    ax.loglog(w, k.real, color="C0", label=f"storage K', {_fit_label(fit)}")
    ax.loglog(w, k.imag, color="C3", label=f"loss K'', {_fit_label(fit)}")
    if model_free is not None:
        km = model_free.impedance(w)
        ax.loglog(w, km.real, "--", color="C0", alpha=0.7, label="storage K', model-free")
        ax.loglog(w, km.imag, "--", color="C3", alpha=0.7, label="loss K'', model-free")
    _shade_data_band(ax, fit)
    ax.set_xlabel("angular frequency ω (rad/s)")
    ax.set_ylabel("stiffness (N/m)")
    ax.legend(loc="upper left", fontsize="small")
    return ax


def plot_damping(fit, model_free=None, omega=None, ax=None):
    """Damping B = K''/ω (N·s/m) against ω (rad/s), log–log."""
    ax = _axes(ax)
    w = _omega(omega)
    ax.loglog(w, fit.chain.damping(w), color="C2", label=_fit_label(fit))
    if model_free is not None:
        ax.loglog(w, model_free.damping(w), "--", color="C2", alpha=0.7, label="model-free")
    _shade_data_band(ax, fit)
    ax.set_xlabel("angular frequency ω (rad/s)")
    ax.set_ylabel("damping B (N·s/m)")
    ax.legend(loc="upper right", fontsize="small")
    return ax


def _shade_data_band(ax, fit) -> None:
    """Grey outside 1/t_max ≤ ω ≤ 1/t_min, where the data say nothing directly."""
    t = fit.time_s[fit.time_s > 0]
    lo, hi = ax.get_xlim()
    ax.axvspan(lo, 1.0 / t[-1], color="0.92", zorder=0)
    ax.axvspan(1.0 / t[0], hi, color="0.92", zorder=0)
    ax.set_xlim(lo, hi)


def fit_figures(fit, model_free=None, omega=None) -> tuple:
    """The three figures of a fit, in the order of ``FIGURE_NAMES``."""
    creep = _figure((6.5, 6))
    a, b = creep.subplots(2, 1, sharex=True, height_ratios=[3, 1.3])
    plot_creep_fit(fit, a)
    plot_residuals(fit, b)
    a.set_xlabel("")
    creep.tight_layout()
    storage = _figure((6.5, 4.5))
    plot_storage_loss(fit, model_free, omega, storage.subplots())
    storage.tight_layout()
    damping = _figure((6.5, 4.5))
    plot_damping(fit, model_free, omega, damping.subplots())
    damping.tight_layout()
    return creep, storage, damping


def write_fit_figures(fit, out_dir, model_free=None, omega=None) -> list[Path]:
    """Write ``creep_fit``, ``storage_loss`` and ``damping`` as PNG and PDF into ``out_dir``.

    Returns
    -------
    list of Path — the files written
    """
    out = Path(out_dir)
    files = []
    for name, fig in zip(FIGURE_NAMES, fit_figures(fit, model_free, omega)):
        for suffix in ("png", "pdf"):
            files.append(atomic_savefig(fig, out / f"{name}.{suffix}", dpi=150))
    return files
