"""``porolube sweep`` on a real Dask LocalCluster (loopback), checked against single runs (issue 15).

* The smallest sweep file of the issue (9 rigid cases) with 2 workers, and three cases with
  1 worker: each row's h_o, minimum film, K and B equal ``porolube run`` of the same case
  (its result.json) to 1e-9, and storage, loss and damping at each frequency equal the
  direct impedance of the single run's linearised bearing solved at ω = 2πf
  (``harmonic_impedance(system, omega)``), to 1e-9.  Closed form: a rigid film's K*(ω) is
  K + iωB exactly, so storage equals K and damping equals B at every frequency (1e-10), and
  the loss factor grows without a peak.
* A case with no steady state (a coarse flexible pad with k = 1e-13 m², whose film closes
  below 600 N/m) is recorded with its step, reason, diagnostics and load capacity, and the
  other cases of the sweep complete.
* Resuming computes nothing (attempt logs unchanged); a changed sweep file computes only
  its new cases; ``--report`` redraws the figures from the table.
* ``both``: the fitted chain's values at each frequency beside the direct ones.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from porolube.analysis.run import run
from porolube.analysis.sweep import run_sweep
from porolube.cli import main
from porolube.coupled.harmonic import harmonic_impedance
from porolube.io.case import apply_overrides, reference_case
from porolube.io.names import at_frequency
from porolube.io.sweep_file import load_sweep
from porolube.io.sweep_table import read_json_lines, read_table

ROOT = Path(__file__).resolve().parents[2]
SMALLEST = '''base = "rigid_nonporous"            # a reference name or a case-file path
method = "harmonic"
frequencies_hz = [0.5, 1, 2]
[grid]                              # the product of these lists
"pad.permeability" = ["0 m^2", "1e-15 m^2", "1e-14 m^2"]
"operation.load" = ["400 N/m", "600 N/m", "800 N/m"]
'''
ZIPPED = '''base = "rigid_nonporous"
method = "harmonic"
frequencies_hz = [0.5, 1, 2]
[zip]   # the last: a coarse flexible pad with k = 1e-13 m^2, whose film closes below 600 N/m
"pad.kind" = ["rigid", "rigid", "flexible"]
"pad.permeability" = ["0 m^2", "1e-14 m^2", "1e-13 m^2"]
"operation.load" = ["600 N/m", "800 N/m", "600 N/m"]
"numerics.nx" = [80, 80, 20]
"numerics.ny" = [24, 24, 6]
'''
FREQ = (0.5, 1.0, 2.0)
QUANTITIES = ("storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2", "loss_factor")


def _sweep(tmp_path_factory, text: str, workers: int, name: str):
    folder = tmp_path_factory.mktemp(name)
    path = folder / f"{name}.toml"
    path.write_text(text)
    spec = load_sweep(path)
    summary = run_sweep(spec, folder / "out", workers=workers)
    return spec, summary, folder / "out"


@pytest.fixture(scope="module")
def two_workers(tmp_path_factory):
    return _sweep(tmp_path_factory, SMALLEST, 2, "smallest")


@pytest.fixture(scope="module")
def one_worker(tmp_path_factory):
    return _sweep(tmp_path_factory, ZIPPED, 1, "zipped")


def _rows(out: Path) -> list[dict]:
    table = read_table(out)
    return [dict(zip(table, values)) for values in zip(*table.values())]


def _single_run(tmp_path, k: float, w: float) -> dict:
    """``porolube run cases/rigid_nonporous.toml --set ... --method harmonic``: its result.json."""
    out = tmp_path / f"run_{k:g}_{w:g}"
    status = main(["run", str(ROOT / "cases" / "rigid_nonporous.toml"), "--set", f"pad.permeability={k!r}",
                   "--set", f"operation.load={w!r}", "--method", "harmonic", "--no-plots", "--out", str(out)])
    assert status == 0
    return json.loads((out / "result.json").read_text())


def _direct_at(k: float, w: float) -> np.ndarray:
    """K*(2πf) of an in-process run's linearised bearing, by ``harmonic_impedance`` at exactly those ω."""
    case = apply_overrides(reference_case("rigid_nonporous"), [f"pad.permeability={k!r}", f"operation.load={w!r}"])
    result = run(case, "harmonic")
    system = result.model.linearise(result.steady)
    return harmonic_impedance(system, 2 * np.pi * np.array(FREQ)).impedance


def _check_row_against_single_run(row: dict, tmp_path) -> None:
    k, w = row["pad.permeability_m2"], row["operation.load_N_per_m"]
    single = _single_run(tmp_path, k, w)
    assert single["status"] == "complete"
    for column, value in (("h_o_m", single["steady"]["h_o_m"]), ("min_film_m", single["steady"]["min_film_m"]),
                          ("stiffness_N_per_m2", single["harmonic"]["static_stiffness_N_per_m2"]),
                          ("damping_Ns_per_m2", single["harmonic"]["damping_Ns_per_m2"])):
        assert row[column] == pytest.approx(value, rel=1e-9, abs=0), column
    direct = _direct_at(k, w)
    for f, z in zip(FREQ, direct):
        assert row[at_frequency("storage_N_per_m2", f)] == pytest.approx(z.real, rel=1e-9, abs=0)
        assert row[at_frequency("loss_N_per_m2", f)] == pytest.approx(z.imag, rel=1e-9, abs=0)
        assert row[at_frequency("damping_Ns_per_m2", f)] == pytest.approx(z.imag / (2 * np.pi * f), rel=1e-9, abs=0)
        assert row[at_frequency("loss_factor", f)] == pytest.approx(z.imag / z.real, rel=1e-9, abs=0)


def test_two_workers_table_complete_and_closed_form(two_workers):
    spec, summary, out = two_workers
    assert (summary.n_cases, summary.computed, summary.complete, summary.exit_status) == (9, 9, 9, 0)
    rows = _rows(out)
    assert [r["case_index"] for r in rows] == list(range(9))
    assert [r["case_hash"] for r in rows] == [p.key for p in spec.points]
    assert all(r["status"] == "complete" and r["spectra_route"] == "direct impedance" for r in rows)
    for r in rows:  # rigid film: K*(ω) = K + iωB, so K′ = K and B(ω) = B at every frequency
        for f in FREQ:
            assert r[at_frequency("storage_N_per_m2", f)] == pytest.approx(r["stiffness_N_per_m2"], rel=1e-10)
            assert r[at_frequency("damping_Ns_per_m2", f)] == pytest.approx(r["damping_Ns_per_m2"], rel=1e-10)
            assert r[at_frequency("loss_factor", f)] == pytest.approx(2 * np.pi * f * r["damping_Ns_per_m2"]
                                                                      / r["stiffness_N_per_m2"], rel=1e-10)
        assert r["peak_loss_factor"] is None and r["peak_loss_factor_frequency_hz"] is None  # K″/K′ ∝ ω
        assert r["capacity_N_per_m"] is None  # no load curve asked for
    # more load, thinner film; more permeability, thinner film (docs/theory.md, "Findings of the reference study")
    h = np.array([r["h_o_m"] for r in rows]).reshape(3, 3)
    assert np.all(np.diff(h, axis=1) < 0) and np.all(np.diff(h, axis=0) < 0)
    # the CSV holds the same numbers (header on line 1, repr digits) and the design is recorded
    lines = (out / "sweep.csv").read_text().splitlines()
    header = lines[0].split(",")
    assert header == list(read_table(out))
    first = dict(zip(header, lines[1].split(",")))
    assert float(first["h_o_m"]) == rows[0]["h_o_m"] and first["status"] == "complete"
    design = json.loads((out / "sweep.json").read_text())
    assert design["shape"] == [3, 3] and design["frequencies_hz"] == list(FREQ)
    assert {p.name for p in (out / "figures").glob("*.png")} == {
        "sweep_steady.png", "sweep_at_0.5Hz.png", "sweep_at_1Hz.png", "sweep_at_2Hz.png"}
    for p in spec.points:  # each case's own folder: the normal run files and its row
        folder = out / "cases" / p.key[:16]
        assert {"result.json", "case.toml", "profiles.csv", "spectra_direct.csv", "sweep_row.json"} <= {
            f.name for f in folder.iterdir()}


@pytest.mark.parametrize("index", [1, 3, 8])
def test_two_worker_rows_equal_single_runs(two_workers, index, tmp_path):
    _check_row_against_single_run(_rows(two_workers[2])[index], tmp_path)


def test_one_worker_rows_equal_single_runs_and_two_worker_rows(one_worker, two_workers, tmp_path):
    spec, summary, out = one_worker
    rows = _rows(out)
    _check_row_against_single_run(rows[0], tmp_path)
    _check_row_against_single_run(rows[1], tmp_path)
    # the same cases in the two sweeps have the same hash and the same numbers
    by_hash = {r["case_hash"]: r for r in _rows(two_workers[2])}
    for r in rows[:2]:
        other = by_hash[r["case_hash"]]
        for column, value in r.items():
            if isinstance(value, float) and column != "wall_time_s":
                assert value == pytest.approx(other[column], rel=1e-9, abs=0), column


def test_failed_case_recorded_and_the_sweep_goes_on(one_worker):
    spec, summary, out = one_worker
    assert (summary.complete, summary.failed, summary.exit_status) == (2, 1, 1)
    bad = _rows(out)[2]
    assert bad["status"] == "failed" and bad["failed_step"] == "steady"
    assert bad["failure_message"].startswith("no steady state") and "the film closes" in bad["failure_message"]
    diagnostics = json.loads(bad["diagnostics"])
    assert diagnostics["film_closes"] is True and 400 < diagnostics["capacity_N_per_m"] < 600
    assert bad["capacity_N_per_m"] == diagnostics["capacity_N_per_m"]  # the load capacity where known
    assert bad["h_o_m"] is None and bad[at_frequency("storage_N_per_m2", 1)] is None
    result = json.loads((out / bad["folder"] / "result.json").read_text())
    assert result["status"] == "failed"  # the case's own folder says so too
    # one key varies (a zip): line plots
    assert {p.name for p in (out / "figures").glob("*.png")} == {"sweep_steady.png", "sweep_spectra.png"}


def _attempts(out: Path) -> dict[str, list[dict]]:
    return {p.stem: read_json_lines(p)[0] for p in (out / "attempts").glob("*.jsonl")}


def test_resume_computes_nothing_and_a_changed_sweep_only_what_is_new(two_workers, tmp_path):
    spec, _, out = two_workers
    before = _attempts(out)
    assert all([a["event"] for a in v] == ["start", "finish"] for v in before.values()) and len(before) == 9
    again = run_sweep(spec, out, workers=2, figures=False)
    assert (again.reused, again.computed, again.complete) == (9, 0, 9)
    assert _attempts(out) == before
    # a changed sweep (one more permeability), in a copy of the folder: only its 3 new cases run
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    changed = tmp_path / "changed.toml"
    changed.write_text(SMALLEST.replace('"1e-14 m^2"]', '"1e-14 m^2", "1e-13 m^2"]'))
    more = run_sweep(load_sweep(changed), copy, workers=0, figures=False)
    assert (more.n_cases, more.reused, more.computed, more.complete) == (12, 9, 3, 12)
    after = _attempts(copy)
    assert {k: v for k, v in after.items() if k in before} == before
    assert len(after) == 12
    assert [r["pad.permeability_m2"] for r in _rows(copy)][::3] == [0.0, 1e-15, 1e-14, 1e-13]


def test_a_committed_case_whose_row_was_lost_is_recovered_not_recomputed(two_workers, tmp_path):
    """Killed after a worker committed a case's folder but before its row was recorded (and before
    the worker logged its finish): the resumed sweep takes the row from the folder."""
    import shutil

    spec, _, out = two_workers
    copy = tmp_path / "copy"
    shutil.copytree(out, copy)
    lost = spec.points[4].key
    records = [line for line in (copy / "records.jsonl").read_text().splitlines() if lost not in line]
    (copy / "records.jsonl").write_text("\n".join(records) + "\n")
    log = copy / "attempts" / f"{lost}.jsonl"
    started = log.read_text().splitlines()[0]
    log.write_text(started + "\n")
    again = run_sweep(spec, copy, workers=0, figures=False)
    assert (again.computed, again.complete) == (0, 9)
    events = read_json_lines(log)[0]
    assert [e["event"] for e in events] == ["start", "finish"] and events[1]["recovered_from_folder"] is True
    assert events[1]["attempt"] == events[0]["attempt"]
    assert _rows(copy)[4]["h_o_m"] == _rows(out)[4]["h_o_m"]


def test_report_redraws_figures_from_the_table(one_worker, capsys):
    _, _, out = one_worker
    before = _attempts(out)
    import shutil

    shutil.rmtree(out / "figures")
    assert main(["sweep", "--report", str(out)]) == 0
    assert "redrew 4 figure files" in capsys.readouterr().out
    assert sorted(p.name for p in (out / "figures").glob("*.pdf")) == ["sweep_spectra.pdf", "sweep_steady.pdf"]
    assert _attempts(out) == before
    assert main(["sweep", "--report", str(out / "cases")]) == 2
    assert capsys.readouterr().err.strip().startswith("error: --report")


def test_cli_bad_sweep_file_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('base = "rigid_nonporous"\n[grid]\n"pad.permeability" = []\n')
    assert main(["sweep", str(bad), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f'error: {bad}: grid."pad.permeability": empty list (give at least one value)'


@pytest.mark.parametrize("argv, message", [
    (["sweep"], "error: give a SWEEP.toml to run, or --report DIR to redraw a sweep's figures"),
    (["sweep", "x.toml", "--report", "d"], "error: --report DIR redraws an existing sweep's figures; give it alone "
                                          "(no SWEEP.toml, --out, --workers or --scheduler)"),
    (["sweep", "x.toml", "--workers", "-1"], "error: --workers must be 0 (in this process) or a number of workers, "
                                             "got -1"),
    (["sweep", "x.toml", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
     "error: --workers and --scheduler exclude each other (the scheduler's cluster has its workers)"),
    (["sweep", "none.toml"], "error: sweep file not found: none.toml"),
])
def test_cli_usage_errors_one_line(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    assert capsys.readouterr().err.strip() == message


def test_method_both_reports_fitted_beside_direct(tmp_path):
    path = tmp_path / "both.toml"
    path.write_text('base = "rigid_nonporous"\nmethod = "both"\nfrequencies_hz = [1, 100]\n'
                    '[grid]\n"operation.load" = ["600 N/m"]\n')
    summary = run_sweep(load_sweep(path), tmp_path / "out", workers=0, figures=False)
    assert summary.complete == 1
    row = _rows(tmp_path / "out")[0]
    result = run(reference_case("rigid_nonporous"), "both")
    omega = 2 * np.pi * np.array([1.0, 100.0])
    fitted = result.fit.chain.impedance(omega)
    for f, z in zip((1, 100), fitted):
        assert row[at_frequency("fitted_storage_N_per_m2", f)] == pytest.approx(z.real, rel=1e-9)
        assert row[at_frequency("fitted_loss_N_per_m2", f)] == pytest.approx(z.imag, rel=1e-9)
        # the one-element fit against the direct K*: |K*_fit − K*|/|K*| is 9.5e-3 in 1–10 rad/s
        # (the secant stiffness of the 2 % step) and 5.7e-4 in 1e2–1e3 rad/s for this case
        # (docs/validation.md, "Fitted chain vs direct K*(ω)"); at 100 Hz K″ ≫ K′, so the
        # storage alone is not compared there
        fit_k = complex(row[at_frequency("fitted_storage_N_per_m2", f)], row[at_frequency("fitted_loss_N_per_m2", f)])
        direct_k = complex(row[at_frequency("storage_N_per_m2", f)], row[at_frequency("loss_N_per_m2", f)])
        assert abs(fit_k - direct_k) / abs(direct_k) < (1e-2 if f == 1 else 1e-3)
    assert row["stiffness_N_per_m2"] == pytest.approx(result.linear.stiffness, rel=1e-9)
    assert math.isclose(row["h_o_m"], result.steady.h_o, rel_tol=1e-9)


def test_progress_lines_name_each_case_by_its_swept_values(tmp_path):
    """Without a terminal, one line per case: its folder, its swept values as given, status, time."""
    import functools
    import io

    from porolube.analysis.sweep import SweepProgress

    path = tmp_path / "two.toml"
    path.write_text('base = "rigid_nonporous"\nmethod = "harmonic"\nfrequencies_hz = [1]\n'
                    '[grid]\n"operation.load" = ["500 N/m", "700 N/m"]\n"numerics.nx" = [40]\n')
    stream = io.StringIO()
    summary = run_sweep(load_sweep(path), tmp_path / "out", workers=0, figures=False,
                        progress=functools.partial(SweepProgress, stream=stream))
    lines = stream.getvalue().splitlines()
    assert summary.complete == 2 and len(lines) == 2, lines
    for load in ("500 N/m", "700 N/m"):
        line = next(x for x in lines if f"operation.load = {load}" in x)
        assert "(operation.load = " + load + ", numerics.nx = 40) complete in " in line, line
    assert lines[-1].endswith("(finished 2, failed 0, remaining 0)")


def test_the_table_carries_the_error_estimates_of_each_case(tmp_path):
    """h_o, K, B and storage and loss at each frequency come with their ``_rel_error`` columns,
    equal to the single run's estimates (result.json's accuracy, interpolated in log ω)."""
    path = tmp_path / "one.toml"
    path.write_text('base = "rigid_nonporous"\nmethod = "both"\nfrequencies_hz = [1]\n'
                    '[grid]\n"operation.load" = ["600 N/m"]\n')
    assert run_sweep(load_sweep(path), tmp_path / "out", workers=0, figures=False).complete == 1
    row = _rows(tmp_path / "out")[0]
    record = json.loads(next((tmp_path / "out" / "cases").glob("*/result.json")).read_text())
    estimates = record["accuracy"]["estimates"]
    for column, key in (("h_o_m", "steady.h_o_m"), ("stiffness_N_per_m2", "linear.stiffness_N_per_m2"),
                        ("damping_Ns_per_m2", "linear.damping_Ns_per_m2")):
        assert row[column + "_rel_error"] == pytest.approx(estimates[key], rel=1e-12), column
    spectra = np.genfromtxt(next((tmp_path / "out" / "cases").glob("*/spectra.csv")), delimiter=",", names=True)
    for part in ("storage", "loss"):
        expected = np.interp(np.log(2 * np.pi), np.log(spectra["omega_rad_s"]), spectra[f"{part}_N_per_m2_rel_error"])
        assert row[f"{part}_N_per_m2_at_1Hz_rel_error"] == pytest.approx(expected, rel=1e-9), part
