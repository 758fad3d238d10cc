"""Summary figures of a sweep, drawn from its table alone (so ``--report`` redraws them).

The layout follows the design (``sweep.json``): the axes of more than one value decide it.

==================  ===================================================================
axes that vary      figures
==================  ===================================================================
one                 line plots against its (first) key: ``sweep_steady`` (h_o, minimum
                    film, K, B, capacity, loss-factor peak) and ``sweep_spectra`` (storage,
                    loss, damping, loss factor; one line per frequency)
two                 heat maps over the two keys: ``sweep_steady``, and one
                    ``sweep_at_<f>Hz`` per frequency (storage, loss, damping, loss factor);
                    samples or zipped keys that are not a grid become scatter maps
more                ``sweep_steady`` and ``sweep_at_<f>Hz`` as scatter plots of each
                    quantity against each key
==================  ===================================================================

A case that is not complete leaves its cell empty and is marked ×.  Each function takes
the table (column → list) and the design record and returns pyplot-free
:class:`matplotlib.figure.Figure` objects; nothing here picks a backend.

References
----------
README, "Design sweeps" (summary figures chosen by the number of swept keys).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from porolube.io.names import at_frequency, label, name

__all__ = ["sweep_figures", "plot_line", "plot_map", "axis_coordinates", "KeyAxis", "STEADY", "AT_FREQUENCY"]

#: Scalar quantities shown in ``sweep_steady`` (those with at least one value).
STEADY = ("h_o_m", "min_film_m", "stiffness_N_per_m2", "damping_Ns_per_m2", "capacity_N_per_m",
          "peak_loss_factor", "peak_loss_factor_frequency_hz")
#: Quantities shown at each frequency.
AT_FREQUENCY = ("storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2", "loss_factor")
#: Cells of a heat map that get their value written in.
ANNOTATE_CELLS = 36


def _figure(figsize):
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout="constrained")


def _floats(values: Sequence) -> np.ndarray:
    return np.array([np.nan if v is None else float(v) for v in values], dtype=float)


def _numeric(values: Sequence) -> bool:
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values if v is not None)


def axis_coordinates(values: Sequence, scale: str = "list") -> tuple[np.ndarray, str, list]:
    """Where the values of a swept key go on an axis.

    Parameters
    ----------
    values : sequence — the key's column
    scale : str — the sweep file's "linear", "log" or "list"

    Returns
    -------
    (coordinates, kind, levels) — kind "log" (a log range, or positive values equally
    spaced in log), "linear" (a linear range, or values equally spaced) or "category"
    (words, or listed numbers spaced neither way, such as 0, 1e-15, 1e-14: coordinates
    index ``levels``, the distinct values in order)
    """
    levels = list(dict.fromkeys(values))
    if not _numeric(values):
        return np.array([levels.index(v) for v in values], dtype=float), "category", levels
    x = _floats(values)
    ordered = sorted(v for v in levels if v is not None)
    v = np.asarray(ordered, dtype=float)
    if scale == "log" or (np.all(v > 0) and (v.size < 3 and v.size and v[-1] >= 100 * v[0]
                                              or v.size >= 3 and _even(np.log(v)))):
        return x, "log", ordered
    if scale == "linear" or v.size < 3 or _even(v):
        return x, "linear", ordered
    return np.array([ordered.index(a) if a is not None else np.nan for a in values], dtype=float), "category", ordered


def _even(v: np.ndarray) -> bool:
    """Values equally spaced (to 1 %)."""
    d = np.diff(v)
    return bool(d.size and np.all(d > 0) and d.max() - d.min() <= 0.01 * d.max())


def _setup_axis(ax, which: str, kind: str, levels: list, column: str) -> None:
    """Scale, ticks and label of a swept key's axis; listed values with a unit are written in
    engineering form on their ticks (30 MPa), and the label is then the key alone."""
    from porolube.report.style import quantity_text

    setter = ax.set_xscale if which == "x" else ax.set_yscale
    ticks = ax.set_xticks if which == "x" else ax.set_yticks
    n = name(column)
    units_on_ticks = kind == "category" and bool(n.unit) and all(isinstance(v, (int, float)) for v in levels)
    (ax.set_xlabel if which == "x" else ax.set_ylabel)(n.text if units_on_ticks else label(column), fontsize="small")
    if kind == "log":
        setter("log")
    elif kind == "category":
        step = max(1, math.ceil(len(levels) / 8))
        idx = list(range(0, len(levels), step))
        shown = [quantity_text(levels[i], n.unit) if units_on_ticks else _short(levels[i]) for i in idx]
        ticks(idx, shown, fontsize="small")


def _short(v) -> str:
    return f"{v:.3g}" if isinstance(v, float) else str(v)


def _complete(table: dict) -> np.ndarray:
    return np.array([s == "complete" for s in table["status"]])


def plot_line(ax, x: np.ndarray, kind: str, levels: list, xcol: str, series: dict, ok: np.ndarray,
              ylabel: str | None = None):
    """Lines of ``series`` (legend text → values) against one swept key; cases not complete marked ×.

    Returns
    -------
    the Axes
    """
    order = np.argsort(x, kind="stable")
    for text, y in series.items():
        y = np.where(ok, y, np.nan)
        ax.plot(x[order], y[order], "o-", ms=3, label=text)
    bad = ~ok
    if np.any(bad):
        ax.plot(x[bad], np.zeros(bad.sum()), "x", color="C3", ms=7, clip_on=False,
                transform=ax.get_xaxis_transform(), label="not complete")
    _setup_axis(ax, "x", kind, levels, xcol)
    values = np.concatenate([np.asarray(v, dtype=float)[ok] for v in series.values()]) if series else np.array([])
    values = values[np.isfinite(values)]
    if values.size and np.all(values > 0) and values.max() > 20 * values.min():
        ax.set_yscale("log")
    if ylabel:
        ax.set_ylabel(ylabel, fontsize="small")
    if len(series) > 1 or np.any(bad):
        ax.legend(fontsize="x-small")
    return ax


def _edges(levels: list, kind: str) -> np.ndarray:
    if kind == "category" or len(levels) == 1:
        return np.arange(len(levels) + 1) - 0.5
    v = np.asarray(levels, dtype=float)
    t = np.log10(v) if kind == "log" else v
    mid = 0.5 * (t[1:] + t[:-1])
    e = np.concatenate([[t[0] - (mid[0] - t[0])], mid, [t[-1] + (t[-1] - mid[-1])]])
    return 10.0**e if kind == "log" else e


@dataclass(frozen=True)
class KeyAxis:
    """One swept key on a figure axis (see :func:`axis_coordinates`).

    Attributes
    ----------
    column : str — its table column
    values : list — the column's values
    coords : ndarray — where each value is drawn
    kind : {"log", "linear", "category"}
    levels : list — the distinct values, in axis order
    """

    column: str
    values: list
    coords: np.ndarray
    kind: str
    levels: list

    @classmethod
    def of(cls, table: dict, column: str, scale: str = "list") -> "KeyAxis":
        coords, kind, levels = axis_coordinates(table[column], scale)
        return cls(column, list(table[column]), coords, kind, levels)

    def centres(self) -> np.ndarray:
        return np.arange(len(self.levels), dtype=float) if self.kind == "category" else np.asarray(self.levels, float)


def plot_map(ax, xa: KeyAxis, ya: KeyAxis, z: np.ndarray, ok: np.ndarray, zcol: str, grid: bool = True):
    """A heat map over a full grid of two keys, or a scatter map, of ``z``; cases not complete marked ×.

    Parameters
    ----------
    ax : Axes
    xa, ya : KeyAxis — the two keys
    z : ndarray — the quantity, one value per table row
    ok : ndarray of bool — rows whose case is complete
    zcol : str — the quantity's column (its label comes from :mod:`porolube.io.names`)
    grid : bool — the rows are the full product of ``xa.levels`` and ``ya.levels``

    Returns
    -------
    the Axes
    """
    from matplotlib.colors import LogNorm, Normalize

    z = np.where(ok, z, np.nan)
    finite = z[np.isfinite(z)]
    if finite.size and np.all(finite > 0) and finite.max() > 10 * finite.min():
        norm = LogNorm(finite.min(), finite.max())
    else:
        norm = Normalize(finite.min(), finite.max()) if finite.size else Normalize(0, 1)
    ax.set_facecolor("0.88")
    if grid:
        Z = np.full((len(ya.levels), len(xa.levels)), np.nan)
        for a, b, v in zip(xa.values, ya.values, z):
            Z[_index(b, ya.levels), _index(a, xa.levels)] = v
        mesh = ax.pcolormesh(_edges(xa.levels, xa.kind), _edges(ya.levels, ya.kind), np.ma.masked_invalid(Z),
                             norm=norm, cmap="viridis", shading="flat")
        if Z.size <= ANNOTATE_CELLS:
            xc, yc = xa.centres(), ya.centres()
            for iy, ix in zip(*np.nonzero(np.isfinite(Z))):
                dark = norm(Z[iy, ix]) < 0.6  # viridis is dark below about 0.6
                ax.text(xc[ix], yc[iy], f"{Z[iy, ix]:.3g}", ha="center", va="center", fontsize="x-small",
                        color="w" if dark else "k")
    else:
        mesh = ax.scatter(xa.coords, ya.coords, c=z, norm=norm, cmap="viridis", s=30, edgecolors="k",
                          linewidths=0.3)
    bad = ~ok
    if np.any(bad):
        ax.plot(xa.coords[bad], ya.coords[bad], "x", color="C3", ms=7)
    _setup_axis(ax, "x", xa.kind, xa.levels, xa.column)
    _setup_axis(ax, "y", ya.kind, ya.levels, ya.column)
    if finite.size:
        ax.figure.colorbar(mesh, ax=ax, shrink=0.9).set_label(_wrap(label(zcol)), fontsize="x-small")
    else:
        ax.set_title("no case complete", fontsize="small")
    return ax


def _index(v, levels: list) -> int:
    for i, lv in enumerate(levels):
        if lv == v:
            return i
    raise KeyError(v)  # pragma: no cover - a table inconsistent with itself


def _wrap(text: str, width: int = 34) -> str:
    words, lines, line = text.split(), [], ""
    for w in words:
        if line and len(line) + len(w) + 1 > width:
            lines.append(line)
            line = w
        else:
            line = f"{line} {w}".strip()
    return "\n".join(lines + [line])


def _present(table: dict, columns: Sequence[str]) -> list[str]:
    return [c for c in columns if c in table and any(v is not None for v in table[c])]


#: Panels in a row and each panel's size (in): two a row, so a figure fits a page's text width.
PANELS_A_ROW = 2
PANEL_IN = (3.45, 2.9)


def _caption(table: dict, design: dict) -> str:
    """The second title line: which sweep, how many cases, and how many did not complete."""
    n = len(table["status"])
    bad = sum(1 for s in table["status"] if s != "complete")
    head = f"{design.get('name', '') or 'sweep'}: {n} cases of {design.get('base', '')} ({design.get('method', '')})"
    return head + (f", {bad} not complete (×)" if bad else "")


def _title(stem: str, keys: list[str]) -> str:
    """The figure's title: what it shows, over which keys."""
    over = " and ".join(keys)
    if stem == "sweep_steady":
        return f"Steady state and linear coefficients over {over}"
    if stem == "sweep_spectra":
        return f"Storage, loss, damping and loss factor against {over}"
    f = stem.removeprefix("sweep_at_").removesuffix("Hz")
    return f"Storage, loss, damping and loss factor at {f} Hz over {over}"


def _grid(fig, n: int):
    """``n`` panels, :data:`PANELS_A_ROW` a row; the unused ones hidden."""
    rows = math.ceil(n / PANELS_A_ROW)
    axs = np.atleast_1d(fig.subplots(rows, min(PANELS_A_ROW, n), squeeze=False)).ravel()
    for ax in axs[n:]:
        ax.set_visible(False)
    return axs


def _size(n: int, extra: float = 0.0) -> tuple[float, float]:
    return (PANEL_IN[0] * min(PANELS_A_ROW, n) + extra, PANEL_IN[1] * math.ceil(n / PANELS_A_ROW) + 0.6)


def sweep_figures(table: dict, design: dict) -> dict:
    """The summary figures of a sweep by file stem (see the module docstring).

    Parameters
    ----------
    table : dict — column → list, as :func:`porolube.io.sweep_table.read_table` gives it
    design : dict — the ``sweep.json`` record (keys, axes, frequencies)

    Returns
    -------
    dict — stem → matplotlib Figure
    """
    keys = design["keys"]
    scale = {}
    for axis in design["axes"]:
        for k, s in zip(axis["keys"], axis["scales"]):
            scale[k] = s
    varying = [a for a in design["axes"] if a["size"] > 1]
    ok = _complete(table)
    freqs = list(design.get("frequencies_hz", []))
    steady = _present(table, STEADY)
    figs: dict = {}
    caption = _caption(table, design)
    swept = [k for a in varying for k in a["keys"]]
    if not varying or (len(varying) == 1 and (len(swept) == 1 or varying[0]["kind"] == "zip")):
        first = (varying[0] if varying else design["axes"][0])["keys"][0]
        col = next(k["column"] for k in keys if k["key"] == first)
        x, kind, levels = axis_coordinates(table[col], scale.get(first, "list"))
        shown = [first]
        if steady:
            fig = _figure(_size(len(steady)))
            for ax, q in zip(_grid(fig, len(steady)), steady):
                plot_line(ax, x, kind, levels, col, {name(q).text: _floats(table[q])}, ok, _wrap(label(q)))
            figs["sweep_steady"] = fig
        if freqs:
            fig = _figure(_size(len(AT_FREQUENCY)))
            for ax, q in zip(_grid(fig, len(AT_FREQUENCY)), AT_FREQUENCY):
                series = {f"{f:g} Hz": _floats(table[at_frequency(q, f)]) for f in freqs}
                plot_line(ax, x, kind, levels, col, series, ok, _wrap(label(q)))
            figs["sweep_spectra"] = fig
    elif len(swept) == 2:
        xk, yk = swept
        grid = len(varying) == 2  # the product of two axes: a full grid
        xc = next(k["column"] for k in keys if k["key"] == xk)
        yc = next(k["column"] for k in keys if k["key"] == yk)
        X, Y = KeyAxis.of(table, xc, scale.get(xk, "list")), KeyAxis.of(table, yc, scale.get(yk, "list"))
        shown = [xk, yk]
        panels = [("sweep_steady", steady)] + [(f"sweep_at_{_ftext(f)}Hz", [at_frequency(q, f) for q in AT_FREQUENCY])
                                               for f in freqs]
        for stem, quantities in panels:
            if not quantities:
                continue
            fig = _figure(_size(len(quantities), extra=0.4))  # the colour bars
            for ax, q in zip(_grid(fig, len(quantities)), quantities):
                plot_map(ax, X, Y, _floats(table[q]), ok, q, grid=grid)
            figs[stem] = fig
    else:
        columns = [(k["key"], k["column"]) for k in keys]
        shown = [k for k, _ in columns]
        panels = [("sweep_steady", steady)] + [(f"sweep_at_{_ftext(f)}Hz", [at_frequency(q, f) for q in AT_FREQUENCY])
                                               for f in freqs]
        for stem, quantities in panels:
            if not quantities:
                continue
            fig = _figure((3.6 * len(columns), 2.9 * len(quantities)))
            axs = np.array(fig.subplots(len(quantities), len(columns), squeeze=False))
            for i, q in enumerate(quantities):
                for j, (k, c) in enumerate(columns):
                    x, kind, levels = axis_coordinates(table[c], scale.get(k, "list"))
                    plot_line(axs[i, j], x, kind, levels, c, {}, ok)
                    axs[i, j].plot(x[ok], _floats(table[q])[ok], "o", ms=3)
                    if j == 0:
                        axs[i, j].set_ylabel(_wrap(label(q), 28), fontsize="x-small")
            figs[stem] = fig
    from porolube.report.titles import suptitle

    for stem, fig in figs.items():
        text = f"{_title(stem, shown)}\n{caption}"
        suptitle(fig, text, fontsize="small")
        fig.set_label(" ".join(text.split()))
    return figs


def _ftext(f: float) -> str:
    from porolube.io.names import frequency_text

    return frequency_text(f)
