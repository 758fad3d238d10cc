"""``porolube reproduce --quick``: the whole reference study in one command (issue 13).

One quick study is run once, through the installed script (as CI and a user run it), and
checked: both tables hold every configuration with finite values (the flexible k = 1e-13
row says "no steady state" and gives its load capacity); every figure exists as PNG and
PDF and the report links (Markdown) and embeds (HTML) each; the published columns equal
the shipped published.json exactly and the differences are computed from them; and the
numbers equal those of a single ``porolube run`` of the same case file (the case folder's
own case.toml) to 1e-9, at one rigid and one flexible configuration.
"""
from __future__ import annotations

import base64
import csv
import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from porolube.analysis.reproduce import (
    CONFIGURATIONS,
    QUICK,
    published,
    published_entry,
    published_micrometres_in_m,
    stated_bound,
    study_cases,
)
from porolube.report.reproduce_figures import FIGURES

SCRIPT = Path(sys.executable).with_name("porolube")
#: the runner's workers use one BLAS thread each; the single runs compared with them do too
ONE_THREAD = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}
SAME = 1e-9


def _script(*args, timeout=600, env=None):
    done = subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=timeout,
                          env={**os.environ, **(env or {})})
    assert "Traceback" not in done.stdout + done.stderr, done.stdout + done.stderr
    return done


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    t0 = time.perf_counter()
    done = _script("reproduce", "--quick", "--out", out)
    seconds = time.perf_counter() - t0
    return {"out": out, "done": done, "seconds": seconds}


def _rows(path: Path) -> list[dict]:
    with path.open(encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _num(text: str) -> float | None:
    return None if text == "" else float(text)


def test_it_exits_0_and_prints_a_one_screen_summary(study):
    done = study["done"]
    assert done.returncode == 0, done.stdout + done.stderr
    lines = done.stdout.strip().splitlines()
    assert len(lines) <= 25
    for name in CONFIGURATIONS:
        assert any(line.split()[:1] == [name] for line in lines), name
    assert "report.html" in done.stdout
    # without a terminal the progress is one line per finished case, on stderr
    assert len(re.findall(r"^\[\d+/10\] ", done.stderr, flags=re.M)) == 10


def test_each_case_has_its_folder_with_the_files_of_porolube_run(study):
    for name in CONFIGURATIONS:
        folder = study["out"] / "cases" / name
        record = json.loads((folder / "result.json").read_text())
        assert record["inputs"]["reproduce_mode"] == "quick"
        assert (folder / "case.toml").is_file() and (folder / "load_curve.csv").is_file()
        if record.get("steady") is not None:
            for stem in ("creep", "spectra", "spectra_direct", "spectra_fitted_vs_direct", "fit_error", "profiles"):
                assert (folder / f"{stem}.csv").is_file(), (name, stem)


def test_table_rigid_holds_every_rigid_configuration_with_finite_values(study):
    rows = _rows(study["out"] / "table_rigid.csv")
    assert [r["case"] for r in rows] == [n for n in CONFIGURATIONS if n.startswith("rigid")]
    for r in rows:
        assert r["status"] == "complete" and r["run_mode"] == "quick"
        for key in ("h_o_m", "K_f_N_per_m2", "nu_s", "alpha", "stiffness_N_per_m2", "damping_Ns_per_m2", "tau_s",
                    "published_h_o_m", "h_o_rel_difference", "K_f_rel_difference", "nu_rel_difference",
                    "alpha_difference"):
            assert math.isfinite(float(r[key])), (r["case"], key)


def test_table_flexible_holds_every_flexible_configuration(study):
    rows = _rows(study["out"] / "table_flexible.csv")
    names = [n for n in CONFIGURATIONS if n.startswith("flexible")]
    assert sorted({r["case"] for r in rows}) == sorted(names)
    for r in rows:
        if r["case"] == "flexible_porous_k1e-13":
            assert r["status"] == "no steady state"
            assert 400.0 < float(r["capacity_N_per_m"]) < 600.0
            assert r["h_o_m"] == "" and r["K_f_N_per_m2"] == ""
            continue
        assert r["status"] == "complete"
        for key in ("h_o_m", "K_f_N_per_m2", "nu_s", "alpha", "n_elements", "element"):
            assert math.isfinite(float(r[key])), (r["case"], key)
    for name in names[:-1]:
        models = {r["fit_model"] for r in rows if r["case"] == name}
        assert len(models) == 2, (name, models)  # the automatic fit and the two-element fit
    md = (study["out"] / "table_flexible.md").read_text()
    assert re.search(r"flexible_porous_k1e-13 \| 1e-13 \| \*\*no steady state\*\*: load capacity [\d.]+ N/m", md)


def test_published_columns_equal_published_json_exactly_and_differences_follow(study):
    data = published()
    assert "Smyth" in data["source"] and "041703" in data["source"]
    for r in _rows(study["out"] / "table_rigid.csv"):
        p = published_entry(r["case"])
        assert float(r["published_h_o_m"]) == published_micrometres_in_m(p["h_o_um"]) == float(f"{p['h_o_um']}e-6")
        assert float(r["published_K_f_N_per_m2"]) == p["K_f_N_per_m"]
        assert float(r["published_nu_s"]) == p["nu_s"] and float(r["published_alpha"]) == p["alpha"]
        for ours, theirs, diff in (("h_o_m", "published_h_o_m", "h_o_rel_difference"),
                                   ("K_f_N_per_m2", "published_K_f_N_per_m2", "K_f_rel_difference"),
                                   ("nu_s", "published_nu_s", "nu_rel_difference")):
            assert float(r[diff]) == (float(r[ours]) - float(r[theirs])) / float(r[theirs])
        assert float(r["alpha_difference"]) == float(r["alpha"]) - float(r["published_alpha"])
    seen = 0
    for r in _rows(study["out"] / "table_flexible.csv"):
        p = published_entry(r["case"])
        if r["published_K_f_N_per_m2"] == "":
            continue
        elements = {(e["K_f_N_per_m"], e["nu_s"], e["alpha"]) for e in p["elements"]}
        assert (float(r["published_K_f_N_per_m2"]), float(r["published_nu_s"]), float(r["published_alpha"])) in elements
        assert float(r["K_f_rel_difference"]) == (float(r["K_f_N_per_m2"]) - float(r["published_K_f_N_per_m2"])) \
            / float(r["published_K_f_N_per_m2"])
        assert float(r["alpha_difference"]) == float(r["alpha"]) - float(r["published_alpha"])
        seen += 1
    # every published element of the three printed flexible cases stands beside one of ours, in both fits
    assert seen == 2 * sum(len(row["elements"]) for row in data["table_4_flexible"])
    # the Markdown shows each published number as printed
    md = (study["out"] / "table_rigid.md").read_text()
    for p in data["table_2_rigid"]:
        line = next(line for line in md.splitlines() if line.startswith(f"| {p['case']} |"))
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert float(cells[3]) == p["h_o_um"] and float(cells[6]) == p["K_f_N_per_m"]
        assert float(cells[9]) == p["nu_s"] and float(cells[12]) == p["alpha"]


def test_every_figure_exists_and_the_report_links_and_embeds_it(study):
    out = study["out"]
    md = (out / "report.md").read_text()
    html = (out / "report.html").read_text()
    for stem in FIGURES:
        png, pdf = out / f"{stem}.png", out / f"{stem}.pdf"
        assert png.stat().st_size > 10_000 and pdf.read_bytes().startswith(b"%PDF"), stem
        assert f"]({stem}.png)" in md and f"]({stem}.pdf)" in md, stem
        assert base64.b64encode(png.read_bytes()).decode("ascii") in html, stem
    assert html.count("data:image/png;base64,") == len(FIGURES)
    assert "<table>" in html and "https://" not in html.split("<body>")[0]  # nothing fetched to show it


def test_the_quick_run_says_so_everywhere(study):
    from PIL import Image

    out = study["out"]
    md = (out / "report.md").read_text()
    assert md.splitlines()[2].startswith("> **Quick run: 40 × 12 cells")
    for table in ("table_rigid.md", "table_flexible.md"):
        assert "Quick run: " in (out / table).read_text()
    assert md.count("> **Quick run: ") == 1  # said once, at the top, not in every caption
    for stem in FIGURES:
        assert "Quick run: " in Image.open(out / f"{stem}.png").text["Title"], stem  # and in each figure's metadata
        caption = next(line for line in md.splitlines() if line.startswith(f"**Figure {FIGURES.index(stem) + 1}.**"))
        assert "Quick run: " not in caption, stem
    for section in ("## Parameters", "## Where we differ from the study, and why",
                    "## Evidence of convergence for these settings", "## Quick against default", "## Provenance"):
        assert section in md


def test_the_report_explains_the_known_differences(study):
    md = (study["out"] / "report.md").read_text()
    assert "longer than the closed form itself" in md  # rigid time constants (closed form τ = B/K)
    assert "The fast porous element" in md and "cannot arise" in md
    assert "no steady state at W = 600 N/m" in md
    assert re.search(r"git revision `[0-9a-f]{7,}", md)
    for name in CONFIGURATIONS:
        assert f"| {name} |" in md.split("## Provenance")[1]


def _single_run(case_toml: Path, out: Path) -> dict:
    done = _script("run", case_toml, "--method", "both", "--load-curve", "--no-plots", "--out", out,
                   env=ONE_THREAD)
    assert done.returncode in (0, 3), done.stderr
    return json.loads((out / "result.json").read_text())


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= SAME * max(abs(a), abs(b))


@pytest.mark.parametrize("name", ["rigid_porous_k1e-14", "flexible_nonporous"])
def test_the_numbers_equal_a_single_porolube_run_of_the_same_case(study, name, tmp_path):
    folder = study["out"] / "cases" / name
    single = _single_run(folder / "case.toml", tmp_path / "single")
    mine = json.loads((folder / "result.json").read_text())
    assert single["inputs"]["resolved_case"] == mine["inputs"]["resolved_case"]
    assert _close(single["steady"]["h_o_m"], mine["steady"]["h_o_m"])
    rows = _rows(study["out"] / ("table_rigid.csv" if name.startswith("rigid") else "table_flexible.csv"))
    rows = [r for r in rows if r["case"] == name]
    assert _close(float(rows[0]["h_o_m"]), single["steady"]["h_o_m"])
    if name.startswith("rigid"):
        (e,) = single["fit_one_element"]["elements"]
        r = rows[0]
        for key, value in (("K_f_N_per_m2", e["K_f_N_per_m2"]), ("nu_s", e["nu_s"]), ("alpha", e["alpha"]),
                           ("stiffness_N_per_m2", single["linear"]["stiffness_N_per_m2"]),
                           ("damping_Ns_per_m2", single["linear"]["damping_Ns_per_m2"])):
            assert _close(float(r[key]), value), key
    else:
        auto = [r for r in rows if r["fit_model"].startswith("automatic")]
        assert len(auto) == single["fit"]["n_elements"]
        for r, e in zip(auto, single["fit"]["elements"]):
            assert _close(float(r["K_f_N_per_m2"]), e["K_f_N_per_m2"]) and _close(float(r["nu_s"]), e["nu_s"])
            assert _close(float(r["alpha"]), e["alpha"])
    for stem in ("creep", "spectra_direct", "load_curve"):
        a = np.loadtxt(folder / f"{stem}.csv", delimiter=",", skiprows=1)
        b = np.loadtxt(tmp_path / "single" / f"{stem}.csv", delimiter=",", skiprows=1)
        np.testing.assert_allclose(a, b, rtol=SAME, atol=0, err_msg=stem)


def test_quick_settings_are_coarser_and_recorded():
    rigid, flexible = study_cases(True, ("rigid_porous_k1e-14", "flexible_porous_k1e-15"))
    assert (rigid.numerics.nx, rigid.numerics.ny, rigid.numerics.time_tol) == (40, 12, 1e-3)
    assert rigid.numerics.first_dx is None  # the rigid pads keep their uniform grid
    assert (flexible.numerics.nx, flexible.numerics.time_tol) == (40, 1e-2)
    assert flexible.numerics.first_dx == pytest.approx(2.5e-6, rel=1e-12)
    assert QUICK.overrides(study_cases(False, ("rigid_nonporous",))[0])[-1] == "numerics.time_tol=0.001"


@pytest.mark.parametrize("measured, bound", [(0.0123, 0.013), (0.01, 0.01), (1.0, 1.0), (0.0991, 0.1),
                                             (3.456e-7, 3.5e-7), (0.0, 1e-12)])
def test_stated_bounds_round_up_to_two_significant_figures(measured, bound):
    assert stated_bound(measured) == pytest.approx(bound, rel=1e-12)
    assert stated_bound(measured) >= measured


@pytest.mark.parametrize("args, words", [(["--workers", "-1"], "--workers"), (["--bogus"], "No such option")])
def test_usage_errors_are_one_line(args, words, tmp_path):
    done = _script("reproduce", "--out", tmp_path / "o", *args)
    assert done.returncode == 2 and words in done.stderr and len(done.stderr.strip().splitlines()) == 1


def test_an_output_path_that_is_a_file_is_refused_before_computing(tmp_path):
    target = tmp_path / "file"
    target.write_text("x")
    done = _script("reproduce", "--quick", "--out", target)
    assert done.returncode == 2 and "--out" in done.stderr and "is a file" in done.stderr


def test_demo_runs_the_quick_study_and_says_where_the_report_is(tmp_path, monkeypatch, capsys):
    import porolube.analysis.reproduce_job as job
    from porolube.cli import main

    calls = []
    monkeypatch.setattr(job, "reproduce", lambda out, **kw: calls.append((Path(out), kw)) or 0)
    assert main(["demo", "--out", str(tmp_path / "demo")]) == 0
    (out, kw), = calls
    assert out == tmp_path / "demo" and kw["quick"] is True
    assert f"open {tmp_path / 'demo' / 'report.html'}" in capsys.readouterr().out
