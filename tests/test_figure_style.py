"""Paper-ready figures (porolube.report.style): no banner or parameter dump in a title by
default, values in engineering form, sweep maps laid out for a page, legends of what is
visible, the quick-run statement once in the report; ``screen`` puts the titles back.

Drawn from synthetic records and tables (no run), so it is fast.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from porolube.analysis.reproduce import CaseRecord, Study
from porolube.analysis.runner import CaseOutcome
from porolube.io.case import reference_case
from porolube.report.style import STYLES, check_style, engineering, visible_legend


@pytest.mark.parametrize("value, unit, text", [
    (3e7, "Pa", "30 MPa"), (1.5e7, "Pa", "15 MPa"), (18.2712e-6, "m", "18.3 µm"), (600.0, "N/m", "600 N/m"),
    (0.05, "Pa*s", "50 mPa·s"), (999.7, "Pa", "1 kPa"), (2.5e-9, "m", "2.5 nm"), (1e-15, "m^2", "1e-15 m²"),
    (6.5591e7, "N/m^2", "65.6 MN/m²"), (0.02, "", "0.02"), (123456.0, "", "1.23e5"), (0.0, "s", "0 s"),
])
def test_engineering_form(value, unit, text):
    assert engineering(value, unit) == text


def test_style_names():
    assert STYLES == ("paper", "screen") and check_style(None) == "paper"
    with pytest.raises(ValueError, match="style must be one of paper, screen"):
        check_style("print")


def _study(quick: bool) -> Study:
    cases = []
    for name in ("rigid_nonporous", "flexible_porous_k1e-13"):
        record = {"status": "partial", "configuration": name.replace("_porous_k1e-13", "/porous").replace("_", "/"),
                  "inputs": {"resolved_case": reference_case(name).to_dict()},
                  "load_curve": {"capacity_N_per_m": 513.2}, "timings": {"total_s": 1.0},
                  "provenance": {"date_utc": "2026-12-17T00:00:00+00:00"},
                  "failed_step": {"step": "steady", "kind": "solver", "message": "…", "diagnostics": {}}}
        cases.append(CaseRecord(name, Path("no-such-folder") / name, record))
    outcomes = tuple(CaseOutcome(c.name, c.name, "partial", {}, 3, 1.0, None, c.name) for c in cases)
    return Study(tuple(cases), quick, 0, 1.0, "", outcomes)


def test_study_figures_carry_no_banner_in_the_paper_style():
    from porolube.report.reproduce_figures import FIGURES, build_figure

    study, note = _study(quick=True), "Quick run: 40 × 12 cells; differs by at most 1 %"
    for stem in FIGURES:
        paper = build_figure(stem, study, note)
        assert paper.get_suptitle() == "", stem
        assert note in paper.get_label(), stem  # the files' metadata take the label
        corner = [t.get_text() for t in paper.texts]
        assert "quick settings: see the report" in corner and not any("Quick run" in t for t in corner), stem
        screen = build_figure(stem, study, note, style="screen")
        assert "Quick run: 40 × 12 cells" in " ".join(screen.get_suptitle().split()), stem
    assert build_figure(FIGURES[0], _study(quick=False), "").texts == []


def test_the_report_says_quick_once_and_keeps_its_asterisks():
    from porolube.report.report import quick_note, quick_bounds, report_html, report_markdown
    from porolube.report.reproduce_figures import FIGURES

    md = report_markdown(_study(quick=True), list(FIGURES))
    note = quick_note(quick_bounds())
    assert md.count(note) == 1 and md.count("> **Quick run: ") == 1
    captions = [line for line in md.splitlines() if line.startswith("**Figure ")]
    assert len(captions) == len(FIGURES) and not any("Quick run" in c for c in captions)
    assert "(#parameters)" in md and "## Parameters" in md
    page = report_html(md)
    body = page.split("<body>")[1]
    assert "K*(ω)" in body and "<em>(ω)" not in body and "<em>(" not in body


def _sweep(n_keys: int = 2):
    levels = {"pad.permeability": [0.0, 1e-15, 1e-14], "operation.load": [400.0, 600.0, 800.0]}
    keys = list(levels)[:n_keys]
    grid = np.array(np.meshgrid(*[levels[k] for k in keys], indexing="ij")).reshape(n_keys, -1)
    n = grid.shape[1]
    rng = np.random.default_rng(1)
    table = {"status": ["complete"] * n, "pad.permeability_m2": list(grid[0]),
             **({"operation.load_N_per_m": list(grid[1])} if n_keys > 1 else {})}
    for q in ("h_o_m", "min_film_m", "stiffness_N_per_m2", "damping_Ns_per_m2"):
        table[q] = list(rng.uniform(1, 2, n))
    for q in ("storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2", "loss_factor"):
        table[f"{q}_at_1Hz"] = list(rng.uniform(1, 2, n))
    columns = {"pad.permeability": "pad.permeability_m2", "operation.load": "operation.load_N_per_m"}
    design = {"name": "sweep", "base": "rigid_nonporous", "method": "harmonic", "frequencies_hz": [1.0],
              "axes": [{"kind": "grid", "keys": [k], "size": 3, "scales": ["list"]} for k in keys],
              "keys": [{"key": k, "column": columns[k], "unit": ""} for k in keys]}
    return table, design


@pytest.mark.parametrize("n_keys", [1, 2])
def test_sweep_figures_fit_a_page_with_a_real_title(n_keys):
    from porolube.report.sweep_plots import sweep_figures

    figs = sweep_figures(*_sweep(n_keys))
    assert figs
    for stem, fig in figs.items():
        width, _ = fig.get_size_inches()
        columns = {round(ax.get_position().x0, 3) for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"}
        assert width <= 7.8 and len(columns) <= 2, (stem, width, columns)
        title = " ".join(fig.get_suptitle().split())
        assert "sweep sweep" not in title and "over pad.permeability" in title or "against pad.permeability" in title
        assert "sweep: 9 cases" in title or "sweep: 3 cases" in title, title


def test_a_legend_lists_only_the_curves_drawn():
    from matplotlib.figure import Figure

    ax = Figure().subplots()
    ax.plot([1, 2], [1, 2], label="shown")
    ax.plot([1, 2], [np.nan, np.nan], label="_hidden")
    hidden = ax.plot([1, 2], [2, 3], label="switched off")[0]
    hidden.set_visible(False)
    legend = visible_legend(ax)
    assert [t.get_text() for t in legend.get_texts()] == ["shown"]
