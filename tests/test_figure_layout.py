"""The figures of ``porolube run`` are laid out without a layout engine, and read as before.

The line plots get margins measured from their own labels (report/layout.py) instead of
matplotlib's constrained layout, and log axes are labelled "10⁻³" in plain text
(report/ticks.py) instead of mathtext: both for speed (issue 14).  Checked here, on every
figure kind a run draws (rigid and flexible pads, creep, harmonic and load-curve analyses):
nothing reaches past the figure's edges, no axes' labels run into another axes', the
margins agree with constrained layout's, and no tick label is mathtext.
"""
from __future__ import annotations

import itertools
from pathlib import Path

import numpy as np
import pytest

from porolube import load_case, run
from porolube.report.figures import run_figures
from porolube.report.layout import measured_layout
from porolube.report.ticks import plain_label, superscript

CASES = Path(__file__).resolve().parents[1] / "cases"
COARSE_RIGID = ["numerics.nx=16", "numerics.ny=4", "numerics.time_tol=1e-3"]
COARSE_FLEXIBLE = ["numerics.nx=12", "numerics.ny=4", "numerics.time_tol=1e-2"]
RUNS = {
    "rigid, creep and harmonic": ("rigid_porous_k1e-14.toml", COARSE_RIGID, ("creep", "harmonic")),
    # a nonporous pad is not meshed through its depth: no numerics.ny (it would warn)
    "rigid nonporous, load curve": ("rigid_nonporous.toml", ["numerics.nx=16", "numerics.time_tol=1e-3"],
                                    ("load_curve",)),
    "rigid, k = 1e-16, a heavier load": ("rigid_porous_k1e-16.toml", COARSE_RIGID + ["operation.load=2000"], ("creep",)),
    "flexible, creep": ("flexible_porous_k1e-15.toml", COARSE_FLEXIBLE, ("creep",)),
}


def _drawn(figs):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    out = {}
    for stem, fig in figs.items():
        canvas = FigureCanvasAgg(fig)  # a canvas of its own: no pyplot, no backend switched
        canvas.draw()
        out[stem] = (fig, canvas.get_renderer())
    return out


@pytest.fixture(scope="module", params=list(RUNS))
def drawn(request):
    name, settings, analyses = RUNS[request.param]
    figs = run_figures(run(load_case(CASES / name, settings), analyses))
    return request.param, _drawn(figs)


def test_every_figure_kind_is_covered():
    kinds = set()
    for name, settings, analyses in RUNS.values():
        kinds |= set(run_figures(run(load_case(CASES / name, settings), analyses)))
    assert {"profiles", "pore_pressure", "creep_fit", "storage_loss", "damping", "spectra_direct",
            "harmonic_comparison", "load_curve", "film_vs_rigid", "pad_fields"} <= kinds, kinds


def test_nothing_reaches_past_the_figure(drawn):
    run_name, figs = drawn
    for stem, (fig, renderer) in figs.items():
        box = fig.get_tightbbox(renderer)  # inches: every visible artist, the suptitle included
        w, h = fig.get_size_inches()
        tol = 0.01
        assert box.x0 >= -tol and box.y0 >= -tol and box.x1 <= w + tol and box.y1 <= h + tol, (run_name, stem, box)


def test_no_axes_labels_run_into_another_axes(drawn):
    run_name, figs = drawn
    for stem, (fig, renderer) in figs.items():
        boxes = [ax.get_tightbbox(renderer) for ax in fig.axes if ax.get_visible() and ax.axison]
        for a, b in itertools.combinations(boxes, 2):
            overlap_w = min(a.x1, b.x1) - max(a.x0, b.x0)
            overlap_h = min(a.y1, b.y1) - max(a.y0, b.y0)
            assert overlap_w <= 1.0 or overlap_h <= 1.0, (run_name, stem, a, b)  # pixels


def test_line_plots_need_no_layout_engine_and_no_mathtext(drawn):
    run_name, figs = drawn
    for stem, (fig, _) in figs.items():
        if stem not in ("pore_pressure", "pad_fields"):  # equal-aspect maps with colour bars
            assert fig.get_layout_engine() is None, (run_name, stem)
        for ax in fig.axes:
            for axis in (ax.xaxis, ax.yaxis):
                texts = [t.get_text() for t in axis.get_ticklabels(which="both")]
                assert not any("$" in t for t in texts), (run_name, stem, texts)


def test_margins_agree_with_constrained_layout():
    """The measured margins are those matplotlib's constrained layout finds, to 0.2 inch
    (constrained layout is drawn on a second set of the same figures; it may give each gap
    between columns its own width, where the measured grid has one)."""
    name, settings, analyses = RUNS["rigid, creep and harmonic"]
    result = run(load_case(CASES / name, settings), analyses)
    measured = _drawn(run_figures(result))
    figs = run_figures(result)
    for fig in figs.values():
        fig.set_layout_engine("constrained")
    solved = _drawn(figs)
    for stem, (fig, _) in measured.items():
        if fig.get_layout_engine() is not None:
            continue
        w, h = fig.get_size_inches()
        for mine, theirs in zip(fig.axes, solved[stem][0].axes):
            a, b = mine.get_position().get_points(), theirs.get_position().get_points()
            assert np.allclose(a * [w, h], b * [w, h], atol=0.2), (stem, a * [w, h], b * [w, h])


def test_a_figure_that_is_not_a_plain_grid_gets_constrained_layout():
    from matplotlib.figure import Figure

    fig = Figure(figsize=(5, 3))
    ax = fig.subplots()
    cs = ax.contourf(np.arange(4.0)[None, :] * np.ones((3, 1)))
    fig.colorbar(cs, ax=ax)
    assert not measured_layout(fig)
    assert fig.get_layout_engine() is not None


def test_log_labels_in_plain_text():
    assert superscript("-12") == "⁻¹²"
    assert plain_label(r"$\mathdefault{10^{-3}}$") == "10⁻³"
    assert plain_label(r"$\mathdefault{10^{14}}$") == "10¹⁴"
    assert plain_label(r"$\mathdefault{6.88\times10^{7}}$") == "6.88×10⁷"
    assert plain_label(r"$\mathdefault{1}$") == "1"
    assert plain_label(r"$\mathdefault{-1}$") == "−1"
    assert plain_label("") == ""


def test_a_figure_with_plain_log_labels_pickles():
    """The formatter class is made on first use; pickle still finds it by its module's name."""
    import pickle

    name, settings, analyses = RUNS["rigid, creep and harmonic"]
    fig = run_figures(run(load_case(CASES / name, settings), ("creep",)), ["storage_loss"])["storage_loss"]
    again = pickle.loads(pickle.dumps(fig))
    assert again.axes[0].yaxis.get_major_formatter()(1e-3) == "10⁻³"
