"""The study's bookkeeping without running anything: records read back, status, pairing (issue 13).

Synthetic ``result.json`` records stand for case folders: which outcomes are results (a
load capacity below W is one), what the exit status is, how published elements are paired
with ours, and that the published chains are the shipped values.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from porolube.analysis.reproduce import (
    CONFIGURATIONS,
    CaseRecord,
    Study,
    case_quantities,
    published,
    published_chain,
    quantity_differences,
)
from porolube.analysis.runner import CaseOutcome
from porolube.report.reproduce_tables import flexible_rows, nearest_pairs, rigid_rows


def _record(kind="flexible", k=1e-13, status="partial", steady=None, capacity=513.2, failed="steady"):
    record = {"status": status, "configuration": f"{kind}/porous",
              "inputs": {"resolved_case": {"pad": {"kind": kind, "permeability": k}, "operation": {"load": 600.0}}},
              "load_curve": {"capacity_N_per_m": capacity}, "timings": {"total_s": 1.0},
              "provenance": {"date_utc": "2026-12-17T00:00:00+00:00"}}
    if steady is not None:
        record["steady"] = {"h_o_m": steady}
    if failed:
        record["failed_step"] = {"step": failed, "kind": "solver", "message": "…", "diagnostics": {}}
    return record


def _case(name, record):
    return CaseRecord(name, Path(name), record)


def _outcome(name, status="partial", exit_status=3):
    return CaseOutcome(name, name, status, {}, exit_status, 1.0, None, name)


def test_a_load_capacity_below_w_is_a_result_not_a_failure():
    c = _case("flexible_porous_k1e-13", _record())
    assert c.no_steady_state and c.as_expected
    study = Study((c,), True, 0, 1.0, "", (_outcome(c.name),))
    assert study.exit_status == 0


@pytest.mark.parametrize("record, outcome, status", [
    (_record(capacity=None), _outcome("x"), 3),  # no steady state and no capacity: a solver failure
    (_record(capacity=700.0), _outcome("x"), 3),  # the capacity exceeds W, yet no steady state
    (_record(status="partial", steady=6e-6, failed="fit"), _outcome("x", exit_status=1), 1),  # a failed check
    (_record(status="complete", steady=6e-6, failed=None), _outcome("x", "complete", 0), 0),
])
def test_other_failures_set_the_exit_status(record, outcome, status):
    study = Study((_case("x", record),), True, 0, 1.0, "", (outcome,))
    assert study.exit_status == status


def test_a_case_that_raised_is_an_internal_error():
    study = Study((), True, 0, 1.0, "", (CaseOutcome("x", "x", "error", {}, 4, 1.0, "Traceback …", "x"),))
    assert study.exit_status == 4


def test_published_elements_stand_beside_our_nearest_in_log_nu():
    ours = [{"nu_s": 0.14}, {"nu_s": 0.9}, {"nu_s": 24.0}, {"nu_s": 518.0}]
    theirs = [{"nu_s": 8.32e-6}, {"nu_s": 176.93}]
    assert nearest_pairs(ours, theirs) == {0: 0, 3: 1}
    # an element of ours is paired at most once
    assert nearest_pairs([{"nu_s": 1.0}], theirs) == {0: 0}


def test_the_published_chains_are_the_shipped_values():
    data = published()
    assert [r["case"] for r in data["table_2_rigid"]] == [n for n in CONFIGURATIONS if n.startswith("rigid")]
    chain = published_chain("flexible_porous_k1e-15")
    assert [(e.K_f, e.nu, e.alpha) for e in chain] == [(1.86e8, 8.32e-6, 0.5367), (5.19e7, 176.93, 0.6278)]
    assert published_chain("flexible_porous_k1e-16") is None and published_chain("flexible_porous_k1e-13") is None
    # per-depth N/m² and the study's "N/m per unit depth" are the same numbers
    assert published_chain("rigid_nonporous").static_stiffness == 6.64e7


def test_rows_of_a_study_without_a_steady_state():
    c = _case("flexible_porous_k1e-13", _record())
    study = Study((c,), True, 0, 1.0, "", (_outcome(c.name),))
    (row,) = flexible_rows(study)
    assert row["status"] == "no steady state" and row["capacity_N_per_m"] == 513.2 and row["h_o_m"] is None
    assert rigid_rows(study) == []


def test_quantity_differences_are_relative_except_orders_and_counts():
    default = {"h_o": 2.0, "alpha (1 el.)": 0.99, "n_elements (auto)": 4.0, "K_f_1 (auto)": 1.0, "C(1 s)": 4.0}
    quick = {"h_o": 2.2, "alpha (1 el.)": 1.0, "n_elements (auto)": 3.0, "K_f_1 (auto)": 2.0, "C(1 s)": 3.0}
    diff = quantity_differences(quick, default)
    assert diff["h_o"] == pytest.approx(0.1) and diff["C(1 s)"] == pytest.approx(0.25)
    assert diff["alpha (1 el.)"] == pytest.approx(0.01) and diff["n_elements (auto)"] == 1.0
    assert "K_f_1 (auto)" not in diff  # the fits have different element counts: not compared element by element


def test_case_quantities_interpolate_in_log_time_and_frequency():
    t = np.array([0.0, 1e-6, 1e-4, 1e-2, 1.0, 1e2, 1e4])
    w = np.logspace(-4, 6, 11)
    record = _record(status="complete", steady=6e-6, failed=None)
    c = CaseRecord("x", Path("x"), record, {
        "creep": {"time_s": t, "compliance_m2_per_N": np.log10(np.maximum(t, 1e-300)) + 10.0},
        "spectra_direct": {"omega_rad_s": w, "storage_N_per_m2": np.log10(w), "loss_N_per_m2": 2 * np.log10(w)},
    })
    q = case_quantities(c)
    assert q["C(1e-05 s)"] == pytest.approx(5.0) and q["C(100 s)"] == pytest.approx(12.0)
    assert q["K′(0.01 rad/s)"] == pytest.approx(-2.0) and q["K″(10000 rad/s)"] == pytest.approx(8.0)
    assert q["h_o"] == 6e-6 and q["capacity"] == 513.2


def test_the_report_and_summary_of_a_study_without_a_steady_state():
    """The report and the one-screen summary from records alone (no run, no figures): every
    configuration is named with its load capacity where it has no steady state."""
    from porolube.analysis.reproduce_job import summary_lines
    from porolube.io.case import reference_case
    from porolube.report.report import report_html, report_markdown

    cases = []
    for name in ("rigid_nonporous", "flexible_porous_k1e-13"):
        record = _record(kind=name.split("_")[0])
        record["inputs"]["resolved_case"] = reference_case(name).to_dict()
        cases.append(_case(name, record))
    study = Study(tuple(cases), True, 0, 1.0, "", tuple(_outcome(c.name) for c in cases))
    md = report_markdown(study, [])
    assert all(name in md for name in ("rigid_nonporous", "flexible_porous_k1e-13")) and "513.2" in md
    page = report_html(md)
    assert page.lstrip().lower().startswith("<!doctype html") and "http://" not in page  # self-contained
    lines = summary_lines(study, "out")
    assert len([line for line in lines if "load capacity 513.2 N/m < W = 600 N/m" in line]) == 2
    assert lines[-2] == "report: out/report.html (self-contained: open it in a browser) and out/report.md"


def test_every_study_figure_is_drawn_from_records_with_the_published_chains_dashed():
    """The study's figures from records whose case folders hold no tables (no run): each is
    drawn, and the published chains are there, dashed, on labelled axes."""
    from porolube.io.case import reference_case
    from porolube.report.reproduce_figures import FIGURES, build_figure

    cases = []
    for name in ("rigid_nonporous", "flexible_porous_k1e-13"):
        record = _record(kind=name.split("_")[0])
        record["inputs"]["resolved_case"] = reference_case(name).to_dict()
        cases.append(CaseRecord(name, Path("no-such-folder") / name, record))
    study = Study(tuple(cases), True, 0, 1.0, "", tuple(_outcome(c.name) for c in cases))
    dashed = 0
    for stem in FIGURES:
        fig = build_figure(stem, study, "")
        assert fig.axes, stem
        for ax in fig.axes:
            published = [line for line in ax.get_lines() if line.get_linestyle() == "--"]
            assert not published or ax.get_xlabel(), stem
            dashed += len(published)
    assert dashed >= 5  # the rigid pad's published chain in its compliance and spectra, in several figures
