"""Figures of a fitted creep curve (``porolube fit``): creep, residuals, storage and loss, damping.

Each ``plot_*`` function takes a :class:`porolube.analysis.fit_creep.CreepFitResult`
and an optional matplotlib ``ax`` and returns the axes; :func:`fit_figures`
assembles the figures ``porolube fit`` writes, as pyplot-free
:class:`matplotlib.figure.Figure` objects (no backend is chosen here).  Axis labels
come from :mod:`porolube.io.names` in the data's units; the frequency plots shade
the frequencies outside the band 1/t_max … 1/t_min, where the data say nothing
directly.
"""
from __future__ import annotations

import numpy as np

from porolube.io.names import label

FIGURE_NAMES = ("creep_fit", "spectra")
#: At most this many data points are drawn (evenly spread in log time); the fit uses all.
MAX_DRAWN = 600


def _axes(ax):
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=(6.5, 4.5), layout="constrained").subplots()


def _plain_log_labels(ax, axes: str = "x") -> None:
    """Decade labels as plain text ("10⁻³", :mod:`porolube.report.ticks`), minor ticks unlabelled:
    mathtext labels cost more to draw than the data."""
    from matplotlib.ticker import NullFormatter

    from porolube.report.ticks import UnicodeLogFormatter

    for axis in ((ax.xaxis,) if axes == "x" else (ax.yaxis,) if axes == "y" else (ax.xaxis, ax.yaxis)):
        axis.set_major_formatter(UnicodeLogFormatter(axis.get_transform().base))
        axis.set_minor_formatter(NullFormatter())


def _model_label(result) -> str:
    fit = result.fit
    return f"{fit.form}, {fit.n_elements} element{'s' if fit.n_elements > 1 else ''}"


def _drawn(t: np.ndarray) -> np.ndarray:
    """Indices of at most ``MAX_DRAWN`` samples, the nearest to log-spaced times."""
    if t.size <= MAX_DRAWN:
        return np.arange(t.size)
    grid = np.logspace(np.log10(t[0]), np.log10(t[-1]), MAX_DRAWN)
    return np.unique(np.clip(np.searchsorted(t, grid), 0, t.size - 1))


def _data_label(n_drawn: int, n: int) -> str:
    return "data" if n_drawn == n else f"data ({n_drawn} of {n} drawn)"


def _samples(result):
    t, C = result.data.time_s, result.data.compliance
    keep = t > 0
    return t[keep], C[keep]


def _dense_times(t: np.ndarray) -> np.ndarray:
    return np.logspace(np.log10(t[0]), np.log10(t[-1]), 400)


def plot_creep(result, ax=None):
    """Data and model compliance against log time (linear compliance axis)."""
    ax = _axes(ax)
    t, C = _samples(result)
    i = _drawn(t)
    ax.semilogx(t[i], C[i], "o", ms=2.5, mfc="none", color="C0", label=_data_label(i.size, t.size), rasterized=True)
    tt = _dense_times(t)
    ax.semilogx(tt, result.fit.chain.compliance(tt), color="C3", label=_model_label(result))
    ax.set_xlabel(label("time_s"))
    ax.set_ylabel(label(result.keys["data"]))
    ax.legend(loc="upper left", fontsize="small")
    ax.set_title("creep compliance" + ("" if result.success else " (fit failed its checks)"))
    _plain_log_labels(ax, "x")
    return ax


#: The model-free spectrum is drawn where it differs from the fitted model by more than this
#: (relative): elsewhere its dashed line would lie under the solid one, unseen but in the legend.
SHOWN_DIFFERENCE = 0.02


def _where_it_differs(free: np.ndarray, model: np.ndarray) -> np.ndarray:
    """``free`` where it is positive and more than :data:`SHOWN_DIFFERENCE` from ``model``; NaN elsewhere."""
    free, model = np.asarray(free, dtype=float), np.asarray(model, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        apart = np.abs(free / model - 1) > SHOWN_DIFFERENCE
    return np.where((free > 0) & apart, free, np.nan)


def _dashed(ax, x, y, label: str, **kw) -> None:
    """A dashed model-free curve, in the legend only if any of it is drawn."""
    shown = bool(np.any(np.isfinite(y)))
    ax.loglog(x, y, "--", label=label if shown else "_hidden", **kw)


def plot_creep_loglog(result, ax=None):
    """Data, model and model-free spectrum on log–log axes (early times and flow show here)."""
    ax = _axes(ax)
    t, C = _samples(result)
    i = _drawn(t)
    i = i[C[i] > 0]
    ax.loglog(t[i], C[i], "o", ms=2.5, mfc="none", color="C0", label=_data_label(i.size, t.size), rasterized=True)
    tt = _dense_times(t)
    ax.loglog(tt, result.fit.chain.compliance(tt), color="C3", label=_model_label(result))
    model = result.fit.chain.compliance(tt)
    _dashed(ax, tt, _where_it_differs(result.model_free.compliance(tt), model), "model-free spectrum "
            f"(where > {100 * SHOWN_DIFFERENCE:g} % apart)", color="0.4", lw=1)
    ax.set_xlabel(label("time_s"))
    ax.set_ylabel(label(result.keys["data"]))
    ax.legend(loc="upper left", fontsize="small")
    _plain_log_labels(ax, "both")
    return ax


def plot_residuals(result, ax=None):
    """Residuals in the objective's terms: relative (%), % of max C, or in units of σ."""
    ax = _axes(ax)
    fit = result.fit
    t = fit.time_s
    keep = t > 0
    r = fit.residuals[keep]
    name = fit.objective.name
    if name == "relative":
        values, ylabel = 100 * r / fit.compliance[keep], "residual (data − model)/data (%)"
    elif name == "sigma":
        values, ylabel = r / result.data.sigma[keep], "residual (data − model)/σ"
    else:
        values, ylabel = 100 * r / np.max(fit.compliance), "residual (% of max C)"
    i = _drawn(t[keep])
    ax.semilogx(t[keep][i], values[i], ".", ms=3, color="C0", rasterized=True)
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_xlabel(label("time_s"))
    ax.set_ylabel(ylabel)
    # the numbers in a corner of the axes, not as a title
    ax.text(0.995, 0.97, f"{name} objective: RMS residual {fit.rms_residual:.3g}; relative RMS "
            f"{100 * fit.relative_rms:.3g} %", transform=ax.transAxes, ha="right", va="top", fontsize="small",
            color="0.3")
    _plain_log_labels(ax, "x")
    return ax


def _shade(ax, result) -> None:
    lo, hi = ax.get_xlim()
    band_lo, band_hi = result.band_rad_s
    ax.axvspan(lo, band_lo, color="0.92", zorder=0)
    ax.axvspan(band_hi, hi, color="0.92", zorder=0)
    ax.set_xlim(lo, hi)


def plot_storage_loss(result, ax=None):
    """Storage K′ and loss K″ against ω, log–log; the model-free spectrum dashed."""
    ax = _axes(ax)
    w, f, m = result.omega, result.fitted, result.free
    k = result.keys
    ax.loglog(w, f.storage, color="C0", label=f"storage K′, {_model_label(result)}")
    ax.loglog(w, f.loss, color="C3", label=f"loss K″, {_model_label(result)}")
    apart = f"(where > {100 * SHOWN_DIFFERENCE:g} % apart)"
    _dashed(ax, w, _where_it_differs(m.storage, f.storage), f"storage K′, model-free {apart}", color="C0", alpha=0.7)
    _dashed(ax, w, _where_it_differs(m.loss, f.loss), f"loss K″, model-free {apart}", color="C3", alpha=0.7)
    _shade(ax, result)
    ax.set_xlabel(label("omega_rad_s"))
    ax.set_ylabel(label(k["storage"]).replace("storage K′", "stiffness"))
    ax.legend(loc="best", fontsize="small")
    _plain_log_labels(ax, "both")
    return ax


def plot_damping(result, ax=None):
    """Damping B = K″/ω against ω, log–log; the model-free spectrum dashed."""
    ax = _axes(ax)
    w = result.omega
    ax.loglog(w, result.fitted.damping, color="C2", label=_model_label(result))
    _dashed(ax, w, _where_it_differs(result.free.damping, result.fitted.damping),
            f"model-free (where > {100 * SHOWN_DIFFERENCE:g} % apart)", color="C2", alpha=0.7)
    _shade(ax, result)
    ax.set_xlabel(label("omega_rad_s"))
    ax.set_ylabel(label(result.keys["damping"]))
    ax.legend(loc="upper right", fontsize="small")
    _plain_log_labels(ax, "both")
    return ax


def fit_figures(result) -> dict:
    """The figures of a fit by file stem (``FIGURE_NAMES``), pyplot-free: ``creep_fit``
    (creep against log time, on log–log axes, and the residuals) and ``spectra``
    (storage and loss, damping).  Two figures of several panels: each costs one render
    per format."""
    from matplotlib.figure import Figure

    # fixed margins: a constrained layout measures every tick label first, which costs
    # more than the drawing
    creep = Figure(figsize=(11, 7.5))
    grid = creep.add_gridspec(2, 2, height_ratios=[3, 1.3], left=0.08, right=0.98, bottom=0.08, top=0.95,
                              wspace=0.22, hspace=0.3)
    linear = creep.add_subplot(grid[0, 0])
    plot_creep(result, linear)
    plot_creep_loglog(result, creep.add_subplot(grid[0, 1]))
    plot_residuals(result, creep.add_subplot(grid[1, :]))
    spectra = Figure(figsize=(11, 4.5))
    spectra.subplots_adjust(left=0.08, right=0.98, bottom=0.12, top=0.95, wspace=0.25)
    a, b = spectra.subplots(1, 2)
    plot_storage_loss(result, a)
    plot_damping(result, b)
    return {"creep_fit": creep, "spectra": spectra}
