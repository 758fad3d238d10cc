"""The figures of ``porolube run``: log axes labelled "10⁻³" in plain text (report/ticks.py)
instead of mathtext, for speed (issue 14)."""
from __future__ import annotations

from pathlib import Path

from porolube import load_case, run
from porolube.report.figures import run_figures
from porolube.report.ticks import plain_label, superscript

CASES = Path(__file__).resolve().parents[1] / "cases"
COARSE_RIGID = ["numerics.nx=16", "numerics.ny=4", "numerics.time_tol=1e-3"]


def test_no_tick_label_is_mathtext():
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    figs = run_figures(run(load_case(CASES / "rigid_porous_k1e-14.toml", COARSE_RIGID), ("creep", "harmonic")))
    for stem, fig in figs.items():
        FigureCanvasAgg(fig).draw()
        for ax in fig.axes:
            for axis in (ax.xaxis, ax.yaxis):
                texts = [t.get_text() for t in axis.get_ticklabels(which="both")]
                assert not any("$" in t for t in texts), (stem, texts)


def test_log_labels_in_plain_text():
    assert superscript("-12") == "⁻¹²"
    assert plain_label(r"$\mathdefault{10^{-3}}$") == "10⁻³"
    assert plain_label(r"$\mathdefault{10^{14}}$") == "10¹⁴"
    assert plain_label(r"$\mathdefault{6.88\times10^{7}}$") == "6.88×10⁷"
    assert plain_label(r"$\mathdefault{1}$") == "1"
    assert plain_label(r"$\mathdefault{-1}$") == "−1"
    assert plain_label("") == ""
