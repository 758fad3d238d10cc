"""Figures of a material fit (relaxation, oscillation, histories, joint fits): data, model, residuals.

Each ``plot_*`` takes a :class:`porolube.analysis.fit_data.DataFitResult`, a data-set index
where it draws one, and an optional matplotlib ``ax``, and returns the axes;
:func:`material_figures` assembles the figures ``porolube fit`` writes, pyplot-free (no
backend is chosen here).  Oscillations show G′ and G″ on log axes with the model; time
data show the data on log–log axes; a history shows its input and its response.  Axis
labels come from :mod:`porolube.io.names`.
"""
from __future__ import annotations

import numpy as np

from porolube.io.names import label

#: At most this many data points are drawn per curve (evenly spread in log x); the fit uses all.
MAX_DRAWN = 600


def _axes(ax):
    if ax is not None:
        return ax
    from matplotlib.figure import Figure

    return Figure(figsize=(6.5, 4.5), layout="constrained").subplots()


def _drawn(x: np.ndarray) -> np.ndarray:
    order = np.argsort(x, kind="stable")
    if x.size <= MAX_DRAWN:
        return order
    return order[np.unique(np.linspace(0, x.size - 1, MAX_DRAWN).astype(int))]


def _model_label(result) -> str:
    return f"model: {result.fit.spec.label}"


def _title(result, i: int, what: str) -> str:
    d = result.data[i]
    failed = "" if result.success else " (fit failed its checks)"
    return f"{what}{failed}: relative RMS {100 * result.fit.relative_rms[i]:.3g} %" + (
        f" ({d.source.rsplit('/', 1)[-1]})" if len(result.data) > 1 and d.source else "")


def plot_oscillation(result, i: int = 0, ax=None):
    """G′ and G″ of data set ``i`` against ω on log–log axes, with the model."""
    ax = _axes(ax)
    d = result.data[i]
    storage, loss = (c for c in d.columns if c.startswith(("storage_", "loss_")))
    j = _drawn(d.x)
    ax.loglog(d.x[j], d.values[storage][j], "o", ms=3.5, mfc="none", color="C0", label=label(storage))
    ax.loglog(d.x[j], d.values[loss][j], "s", ms=3.5, mfc="none", color="C3", label=label(loss))
    w = np.logspace(np.log10(np.min(d.x)), np.log10(np.max(d.x)), 300)
    g = result.fit.model.impedance(w)
    ax.loglog(w, g.real, color="C0", label=f"{_model_label(result)}, G′")
    ax.loglog(w, g.imag, color="C3", label=f"{_model_label(result)}, G″")
    ax.set_xlabel(label("omega_rad_s"))
    ax.set_ylabel(label(storage).replace("storage K′", "storage G′, loss G″"))
    ax.legend(loc="best", fontsize="small")
    ax.set_title(_title(result, i, "oscillation"), fontsize="medium")
    return ax


def plot_time_data(result, i: int = 0, ax=None):
    """Relaxation or creep data set ``i`` against time, log–log, with the model at the data's times."""
    ax = _axes(ax)
    d, pred = result.data[i], result.fit.predictions[i]
    (column, y), = d.values.items()
    keep = np.flatnonzero((d.x > 0) & (y > 0))
    j = keep[_drawn(d.x[keep])]
    ax.loglog(d.x[j], y[j], "o", ms=3, mfc="none", color="C0", label="data")
    order = keep[np.argsort(d.x[keep], kind="stable")]
    ax.loglog(d.x[order], np.where(pred[order] > 0, pred[order], np.nan), color="C3", label=_model_label(result))
    if d.ramp_s:
        ax.axvline(d.ramp_s, color="0.6", lw=0.8, ls=":", label=f"end of the {d.ramp_s:g} s ramp")
    ax.set_xlabel(label("time_s"))
    ax.set_ylabel(label(column))
    ax.legend(loc="best", fontsize="small")
    ax.set_title(_title(result, i, "stress relaxation" if d.kind == "relaxation" else "creep"), fontsize="medium")
    return ax


def plot_history(result, i: int = 0, ax=None):
    """A load history: its response and the model's against time, the input on a second axis."""
    ax = _axes(ax)
    d, pred = result.data[i], result.fit.predictions[i]
    (response, y), = d.values.items()
    given = "stress_Pa" if d.control == "stress" else "strain"
    ax.plot(d.x, y, ".", ms=3, color="C0", label=f"{label(response)} (data)", rasterized=True)
    ax.plot(d.x, pred, color="C3", label=_model_label(result))
    ax.set_xlabel(label("time_s"))
    ax.set_ylabel(label(response))
    twin = ax.twinx()
    twin.plot(d.x, d.input, color="0.55", lw=1, label=f"{label(given)} (controlled)")
    twin.set_ylabel(label(given), color="0.4")
    ax.legend(loc="upper left", fontsize="small")
    twin.legend(loc="lower right", fontsize="small")
    ax.set_title(_title(result, i, f"{d.control}-controlled history"), fontsize="medium")
    return ax


def plot_residuals(result, i: int = 0, ax=None):
    """Relative residuals (data − model)/data of data set ``i`` (over max |data| for a history), %."""
    ax = _axes(ax)
    d, pred = result.data[i], result.fit.predictions[i]
    obs = result.fit.datasets[i]
    y = obs.observation.y
    scale = np.abs(y) if obs.relative else np.full(y.shape, np.max(np.abs(y)))
    with np.errstate(divide="ignore", invalid="ignore"):
        r = 100 * (y - pred) / scale
    fitted = obs.observation.fitted
    if d.kind == "oscillation":
        n = d.x.size
        ax.semilogx(d.x[fitted[:n]], r[:n][fitted[:n]], "o", ms=3, mfc="none", color="C0", label="G′")
        ax.semilogx(d.x[fitted[n:]], r[n:][fitted[n:]], "s", ms=3, mfc="none", color="C3", label="G″")
        ax.legend(fontsize="small")
        ax.set_xlabel(label("omega_rad_s"))
    else:
        plot = ax.plot if d.kind == "history" else ax.semilogx
        plot(d.x[fitted], r[fitted], ".", ms=3, color="C0", rasterized=True)
        ax.set_xlabel(label("time_s"))
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set_ylabel("residual (data − model)/" + ("data" if obs.relative else "max |data|") + " (%)")
    return ax


def plot_spectra(result, ax=None):
    """Storage and loss of the fitted model over the frequency table, log–log."""
    ax = _axes(ax)
    t = result.table
    ax.loglog(t.omega, np.where(t.storage > 0, t.storage, np.nan), color="C0", label="storage")
    ax.loglog(t.omega, np.where(t.loss > 0, t.loss, np.nan), color="C3", label="loss")
    ax.set_xlabel(label("omega_rad_s"))
    ax.set_ylabel(label(f"storage_{result.unit}").replace("storage K′", "storage, loss"))
    ax.legend(loc="best", fontsize="small")
    ax.set_title(f"{result.fit.spec.label}: storage and loss", fontsize="medium")
    return ax


def material_figures(result) -> dict:
    """``fit_<kind>`` (``fit_<kind>_<i>`` for the further files of a joint fit): the data with the
    model over its residuals; ``spectra``: storage and loss of the model."""
    from matplotlib.figure import Figure

    figures = {}
    draw = {"oscillation": plot_oscillation, "history": plot_history}
    for i, d in enumerate(result.data):
        fig = Figure(figsize=(8, 7))
        grid = fig.add_gridspec(2, 1, height_ratios=[3, 1.3], left=0.11, right=0.9, bottom=0.08, top=0.95,
                                hspace=0.3)
        draw.get(d.kind, plot_time_data)(result, i, fig.add_subplot(grid[0]))
        plot_residuals(result, i, fig.add_subplot(grid[1]))
        figures[f"fit_{d.kind}" + ("" if i == 0 else f"_{i + 1}")] = fig
    spectra = Figure(figsize=(7, 4.8))
    spectra.subplots_adjust(left=0.12, right=0.97, bottom=0.12, top=0.92)
    plot_spectra(result, spectra.subplots())
    figures["spectra"] = spectra
    return figures
