"""Figure margins measured from the figure's own labels: a layout without a layout engine.

matplotlib's constrained layout finds the margins by asking every artist for its extent
while the figure is drawn, twice over; for the line plots of a run that was a third of
their rendering as PNG and PDF.  The margins of a grid of line plots follow from a few
strings, though: the tick labels the axes will show, the axis labels, the titles.
:func:`measured_layout` measures those strings with the font matplotlib draws them in
(:data:`matplotlib.textpath.text_to_path`, no renderer) and sets the grid's margins and gaps
once, before the figure is drawn, so that nothing is clipped and no label runs into a
neighbouring plot.  It knows one grid of axes per figure, labelled on the left and at the
bottom (what :meth:`~matplotlib.figure.Figure.subplots` makes); a figure with anything
else (a colour bar, an axes outside the grid, labels on the top or right) is given
matplotlib's constrained layout instead, so the result is never worse than that.
"""
from __future__ import annotations

import numpy as np

#: Room (inches) around each axes' labels and at the figure's edges: constrained layout's
#: default pad (3 points).
PAD_IN = 3.0 / 72.0

#: Line spacing of multi-line text, as matplotlib's ``Text`` default.
LINESPACING = 1.2


def _extent_in(text: str, prop) -> tuple[float, float]:
    """(width, height) of ``text`` (inches) in the font ``prop``; lines stacked as matplotlib does."""
    from matplotlib.textpath import text_to_path

    lines = text.split("\n")
    _, lp_h, lp_d = text_to_path.get_text_width_height_descent("lp", prop, ismath=False)
    width = max(text_to_path.get_text_width_height_descent(line, prop, ismath=False)[0] if line else 0.0
                for line in lines)
    height = lp_h + (len(lines) - 1) * LINESPACING * (lp_h - lp_d)
    return width / 72.0, height / 72.0


def _tick_labels(axis) -> list[tuple[float, str]]:
    """(position, label) of the labelled major and minor ticks inside ``axis``'s view, the
    position as a fraction of the axis (0 at its start, 1 at its end; log axes in log space)."""
    transform = axis.get_transform()
    a, b = transform.transform(sorted(axis.get_view_interval()))
    labels = []
    for locs, formatter in ((axis.get_majorticklocs(), axis.get_major_formatter()),
                            (axis.get_minorticklocs(), axis.get_minor_formatter())):
        where = (transform.transform(np.asarray(locs, dtype=float)) - a) / (b - a)
        inside = (where >= -1e-9) & (where <= 1.0 + 1e-9)  # as matplotlib draws them
        if inside.any():
            texts = formatter.format_ticks(np.asarray(locs, dtype=float)[inside])
            labels += [(float(f), s) for f, s in zip(where[inside], texts) if s]
    return labels


def _tick_band_in(axis, which: str) -> float:
    """Tick length plus the pad between tick and label (inches), from rcParams."""
    import matplotlib as mpl

    return (mpl.rcParams[f"{which}.major.size"] + mpl.rcParams[f"{which}.major.pad"]) / 72.0


def _needs(ax) -> dict:
    """The room (inches) ``ax`` needs outside its frame on each side, for its labels and title.

    The first and last x tick labels may reach past the frame's sides, depending on how wide
    the frame is: ``"x_ends"`` holds their (position along the axis, half width).
    """
    import matplotlib as mpl

    need = {"left": 0.0, "right": 0.0, "bottom": 0.0, "top": 0.0, "x_ends": []}
    xa, ya = ax.xaxis, ax.yaxis
    tick_prop = xa.get_label().get_fontproperties().copy()
    tick_prop.set_size(mpl.rcParams["xtick.labelsize"])
    y_prop = tick_prop.copy()
    y_prop.set_size(mpl.rcParams["ytick.labelsize"])
    label_h = _extent_in("0", tick_prop)[1]
    if ya.get_tick_params().get("labelleft", True):
        widths = [_extent_in(s, y_prop)[0] for _, s in _tick_labels(ya)]
        if widths:
            need["left"] = max(widths) + _tick_band_in(ya, "ytick")
            need["top"] = 0.5 * _extent_in("0", y_prop)[1]  # the top label is centred on the frame
            need["bottom"] = need["top"]
        offset = ya.get_major_formatter().get_offset()
        if offset:
            need["top"] = max(need["top"], _extent_in(offset, y_prop)[1] + PAD_IN)
    if ya.get_label().get_text():
        need["left"] += _extent_in(ya.get_label().get_text(), ya.get_label().get_fontproperties())[1] + \
            ya.labelpad / 72.0
    if xa.get_tick_params().get("labelbottom", True):
        labels = _tick_labels(xa)
        if labels:
            need["bottom"] = max(need["bottom"], label_h + _tick_band_in(xa, "xtick"))
            need["x_ends"] = [(where, 0.5 * _extent_in(text, tick_prop)[0])  # centred on its tick
                              for where, text in (min(labels), max(labels))]
        offset = xa.get_major_formatter().get_offset()
        if offset:
            need["bottom"] += label_h
    if xa.get_label().get_text():
        need["bottom"] += _extent_in(xa.get_label().get_text(), xa.get_label().get_fontproperties())[1] + \
            xa.labelpad / 72.0
    if ax.get_title():
        title_h = _extent_in(ax.get_title(), ax.title.get_fontproperties())[1]
        need["top"] = max(need["top"], title_h + mpl.rcParams["axes.titlepad"] / 72.0)
    return need


def _plain_grid(fig):
    """The one GridSpec every axes of ``fig`` sits in, or None if the figure is not such a grid."""
    grids = set()
    for ax in fig.axes:
        spec = ax.get_subplotspec()
        if spec is None or ax.get_aspect() != "auto" or ax.get_legend() is not None and \
                ax.get_legend().get_bbox_to_anchor() is not ax.bbox:
            return None
        xa, ya = ax.xaxis, ax.yaxis
        if xa.get_label_position() != "bottom" or ya.get_label_position() != "left" or \
                xa.get_tick_params().get("labeltop") or ya.get_tick_params().get("labelright"):
            return None
        grids.add(spec.get_gridspec())
    if len(grids) != 1:
        return None
    grid = grids.pop()
    # a grid with margins of its own does not follow the figure's (Figure.subplots_adjust)
    own = (grid.left, grid.right, grid.bottom, grid.top, grid.wspace, grid.hspace)
    return grid if all(v is None for v in own) else None


def _margins(needs, nrows: int, ncols: int, title_in: float, frame_w: float | None) -> tuple[float, ...]:
    """(left, right, bottom, top, column gap, row gap) in inches, from each axes' needs.

    ``frame_w`` is the width of one column's frame (inches), if known: with it, an end x
    tick label reaches past the frame by what it does; without it, by half its width.
    """
    def reach(n, side):
        ends = n["x_ends"]
        if not ends:
            return 0.0
        where, half = ends[0] if side == "left" else ends[1]
        inside = (where if side == "left" else 1.0 - where) * (frame_w or 0.0)
        return max(0.0, half - inside)

    def most(side, where):
        return max((max(n[side], reach(n, side)) if side in ("left", "right") else n[side]
                    for spec, n in needs if where(spec)), default=0.0)

    left = PAD_IN + most("left", lambda s: s.colspan.start == 0)
    right = PAD_IN + most("right", lambda s: s.colspan.stop == ncols)
    bottom = PAD_IN + most("bottom", lambda s: s.rowspan.stop == nrows)
    top = PAD_IN + title_in + most("top", lambda s: s.rowspan.start == 0)
    # one gap for all columns (rows): the widest any boundary needs
    wgap = 2 * PAD_IN + max((most("right", lambda s: s.colspan.stop == j) + most("left", lambda s: s.colspan.start == j)
                             for j in range(1, ncols)), default=0.0)
    hgap = 2 * PAD_IN + max((most("bottom", lambda s: s.rowspan.stop == i) + most("top", lambda s: s.rowspan.start == i)
                             for i in range(1, nrows)), default=0.0)
    return left, right, bottom, top, wgap, hgap


def measured_layout(fig, title=None) -> bool:
    """Set ``fig``'s margins and gaps from its labels (see the module docstring), once.

    Call it when everything is plotted (the labels depend on the axes' limits).

    Parameters
    ----------
    fig : matplotlib Figure — without a layout engine
    title : matplotlib Text, optional — the figure's suptitle, placed at the top

    Returns
    -------
    bool — True if the margins were measured; False if the figure is not one plain grid of
    axes, in which case it was given constrained layout instead
    """
    grid = _plain_grid(fig)
    if grid is None:
        fig.set_layout_engine("constrained")
        return False
    width, height = fig.get_size_inches()
    nrows, ncols = grid.get_geometry()
    title_in = 0.0
    if title is not None and title.get_text():
        title.set_y(1.0 - PAD_IN / height)
        title.set_verticalalignment("top")
        title_in = _extent_in(title.get_text(), title.get_fontproperties())[1] + PAD_IN
    needs = [(ax.get_subplotspec(), _needs(ax)) for ax in fig.axes]
    left, right, bottom, top, wgap, hgap = _margins(needs, nrows, ncols, title_in, None)
    frame_w = (width - left - right - (ncols - 1) * wgap) / ncols
    if frame_w > 0:  # again, knowing how wide the frames are (frames spanning columns: no matter)
        left, right, bottom, top, wgap, hgap = _margins(needs, nrows, ncols, title_in, frame_w)
    frame_w = (width - left - right - (ncols - 1) * wgap) / ncols
    frame_h = (height - top - bottom - (nrows - 1) * hgap) / nrows
    if frame_w <= 0.25 * width / ncols or frame_h <= 0.25 * height / nrows:  # labels too big for the figure
        fig.set_layout_engine("constrained")
        return False
    fig.subplots_adjust(left=left / width, right=1.0 - right / width, bottom=bottom / height,
                        top=1.0 - top / height, wspace=wgap / frame_w, hspace=hgap / frame_h)
    return True


__all__ = ["measured_layout", "PAD_IN"]
