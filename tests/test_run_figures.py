"""The single-run figures of ``porolube run`` (report/figures.py): ready for a paper.

Each names its case and what differs from the reference (in engineering form; in the files'
metadata, and above the axes in the screen style); axes carry the per-unit-depth units
of the names table; a fitted spectrum is shaded outside the band its creep data constrain;
the Darcy flux is on a log colour scale; colour-bar ticks fall on round values; a pad-field
figure says which time it shows; ``--method harmonic`` draws its spectra.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from matplotlib.colors import LogNorm

from porolube import load_case, run
from porolube.io.names import label
from porolube.report.figures import case_caption, run_figures

CASES = Path(__file__).resolve().parents[1] / "cases"
COARSE_RIGID = ["numerics.nx=16", "numerics.ny=4", "numerics.time_tol=1e-3"]
COARSE_FLEXIBLE = ["numerics.nx=12", "numerics.ny=4", "numerics.time_tol=1e-2"]


@pytest.fixture(scope="module")
def rigid_both():
    case = load_case(CASES / "rigid_porous_k1e-14.toml", COARSE_RIGID + ["operation.load=700"])
    result = run(case, ("creep", "harmonic"))
    return result, run_figures(result)


@pytest.fixture(scope="module")
def flexible():
    case = load_case(CASES / "flexible_porous_k1e-15.toml", COARSE_FLEXIBLE)
    result = run(case, ("creep",))
    return result, run_figures(result)


def _is_round(step: float) -> bool:
    mantissa = step / 10.0 ** math.floor(math.log10(step))
    return any(math.isclose(mantissa, m, rel_tol=1e-9) for m in (1, 2, 2.5, 5, 10))


def test_every_figure_names_its_case_and_what_differs(rigid_both):
    """The paper style (the default) draws no title: the caption is the figure's label, which
    the files' metadata take; the screen style puts it above the axes.  Values in engineering form."""
    result, figs = rigid_both
    caption = case_caption(result.case)
    assert "operation.load = 700 N/m" in caption
    for stem, fig in figs.items():
        assert fig.get_label() == caption, stem
        if stem != "pad_fields":
            assert fig.get_suptitle() == "", stem
    for stem, fig in run_figures(result, ["creep_fit", "storage_loss"], style="screen").items():
        assert " ".join(caption.split()) in " ".join(fig.get_suptitle().split()), stem  # wrapped to the width


def test_captions_write_values_in_engineering_form():
    case = load_case(CASES / "flexible_porous_k1e-15.toml",
                     ["pad.youngs_modulus=3e7", "lubricant.viscosity=0.05", "geometry.inlet_film=5e-5"])
    caption = case_caption(case)
    assert "pad.youngs_modulus = 30 MPa" in caption and "lubricant.viscosity = 50 mPa·s" in caption
    assert "geometry.inlet_film = 50 µm" in caption and "e+07" not in caption


def test_axes_carry_units_per_unit_depth(rigid_both):
    _, figs = rigid_both
    assert figs["creep_fit"].axes[0].get_ylabel() == label("compliance_m2_per_N")
    assert "N/m², per unit depth" in figs["storage_loss"].axes[0].get_ylabel()
    assert figs["damping"].axes[0].get_ylabel() == label("damping_Ns_per_m2")
    labels = [t.get_text() for t in figs["storage_loss"].axes[0].get_legend().get_texts()]
    assert all("''" not in t and "'" not in t for t in labels), labels


def _shaded_spans(ax) -> list[tuple[float, float]]:
    spans = []
    for patch in ax.patches:
        if hasattr(patch, "get_width"):  # axvspan gives a Rectangle (matplotlib >= 3.9) ...
            x0 = float(patch.get_x())
            spans.append((x0, x0 + float(patch.get_width())))
        else:  # ... or a Polygon
            xy = np.asarray(patch.get_xy())
            spans.append((float(xy[:, 0].min()), float(xy[:, 0].max())))
    return spans


def test_fitted_spectra_are_shaded_outside_the_band_the_creep_constrains(rigid_both):
    result, figs = rigid_both
    t_end = float(result.creep.t[-1])
    for stem in ("storage_loss", "damping", "harmonic_comparison"):
        for ax in figs[stem].axes[: (3 if stem == "harmonic_comparison" else 1)]:
            assert any(math.isclose(hi, 1.0 / t_end, rel_tol=1e-9) for _, hi in _shaded_spans(ax)), stem


def test_harmonic_only_draws_its_spectra():
    case = load_case(CASES / "rigid_porous_k1e-14.toml", COARSE_RIGID)
    figs = run_figures(run(case, ("harmonic",)))
    assert "spectra_direct" in figs and "storage_loss" not in figs
    ax = figs["spectra_direct"].axes[0]
    assert len(ax.get_lines()) == 2 and ax.get_xscale() == "log" and ax.get_yscale() == "log"


def test_pore_pressure_colour_bar_ticks_are_round(rigid_both):
    _, figs = rigid_both
    fig = figs["pore_pressure"]
    bar = fig.axes[-1]
    ticks = [t for t in bar.get_yticks() if bar.get_ylim()[0] <= t <= bar.get_ylim()[1]]
    steps = np.diff(ticks)
    assert len(ticks) >= 3 and np.allclose(steps, steps[0]) and _is_round(steps[0]), ticks


def test_pad_fields_say_which_time_and_put_the_flux_on_a_log_scale(flexible):
    result, figs = flexible
    fig = figs["pad_fields"]
    assert "t = 0, before the load step" in " ".join(fig.get_suptitle().split())
    maps = [ax for ax in fig.axes if ax.get_title()]
    assert len(maps) == 3 and all("t = 0" in ax.get_title() for ax in maps)
    flux = next(ax for ax in maps if "Darcy flux" in ax.get_title())
    assert isinstance(flux.collections[0].norm, LogNorm)
    pressure = next(ax for ax in maps if "pore pressure" in ax.get_title())
    levels = np.asarray(pressure.collections[0].levels) if hasattr(pressure.collections[0], "levels") else None
    if levels is not None:
        assert _is_round(float(np.diff(levels)[0]))


def test_a_long_caption_is_wrapped_inside_the_figure():
    """A suptitle longer than the figure is wide is broken into lines that fit (issue 13: the
    quick run's note lost both its ends in the study's figures)."""
    from matplotlib.figure import Figure

    from porolube.report.titles import suptitle

    fig = Figure(figsize=(6.0, 3.0), layout="constrained")
    fig.subplots()
    text = "quick run: 40 × 12 cells, time tolerance 10× the default; " * 6
    suptitle(fig, text, fontsize="small")
    assert len(fig.get_suptitle().splitlines()) > 1
    assert " ".join(fig.get_suptitle().split()) == " ".join(text.split())
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)  # a canvas of its own: no pyplot, no backend switched
    canvas.draw()
    box = fig._suptitle.get_window_extent(canvas.get_renderer())
    assert box.x0 >= 0 and box.x1 <= fig.bbox.width, (box, fig.bbox.width)
