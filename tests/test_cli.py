"""The installed ``porolube`` script, as a new user meets it (issue 10).

Every test runs the console script in a subprocess, never ``main()``: a fresh install may
bring newer dependencies (typer ≥ 0.29 vendors click and installs none), and only the real
script shows what a user sees.  Every usage error is one line and exit status 2; no output
ever holds a traceback; the documented exit status of each outcome is checked.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"
SCRIPT = Path(sys.executable).with_name("porolube")
FAST = ["--set", "output.plots=false"]


def porolube(*args, cwd=None, timeout=300, env=None) -> subprocess.CompletedProcess:
    """Run the installed script; the outputs are checked for tracebacks here, once for all."""
    done = subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=timeout,
                          cwd=cwd, env={**os.environ, **(env or {})})
    assert "Traceback" not in done.stdout + done.stderr, done.stdout + done.stderr
    return done


def test_the_script_is_installed():
    assert SCRIPT.exists(), f"no console script at {SCRIPT}"


def test_no_arguments_shows_the_help():
    done = porolube()
    assert done.returncode == 2 and "Usage:" in done.stdout + done.stderr


def test_version():
    done = porolube("--version")
    assert done.returncode == 0 and done.stdout.startswith("porolube ")


@pytest.mark.parametrize("args, words", [
    (["run"], "Missing argument"),
    (["run", CASES / "rigid_nonporous.toml", "--bogus"], "No such option"),
    (["frobnicate"], "No such command"),
    (["run", CASES / "rigid_nonporous.toml", "--method", "fourier"], "--method must be one of"),
    (["run", "no-such-case.toml"], "case file not found"),
    (["run", CASES / "rigid_nonporous.toml", "--set", "geometry.lenght=3"], "did you mean"),
    (["run", CASES / "rigid_nonporous.toml", "--set", "pad.kind=soft"], "pad.kind"),
    (["fit", "--elements", "7", "--example"], "--elements"),
    (["fit", "--elements", "²", "--example"], "--elements"),
    (["fit", "--elements", "٣", "--example"], "--elements"),
    (["fit"], "give a DATA.csv"),
])
def test_usage_errors_are_one_line_and_exit_2(args, words, tmp_path):
    done = porolube(*args, cwd=tmp_path)
    assert done.returncode == 2, (done.returncode, done.stdout, done.stderr)
    lines = [ln for ln in done.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and words in lines[0], done.stderr


@pytest.mark.parametrize("make, words", [
    (lambda p: (p / "a-file").write_text("x") and p / "a-file", "is a file"),
    (lambda p: (p / "f").write_text("x") and p / "f" / "sub", "lies under the file"),
    (lambda p: p / ("x" * 300), "too long"),
])
def test_a_bad_output_folder_is_refused_before_any_computing(make, words, tmp_path):
    out = make(tmp_path)
    done = porolube("run", CASES / "rigid_nonporous.toml", "--out", out, cwd=tmp_path, timeout=60)
    assert done.returncode == 2 and words in done.stderr, done.stderr
    assert "h_o" not in done.stdout  # nothing was computed


@pytest.mark.skipif(os.geteuid() == 0, reason="root can write anywhere")
def test_an_unwritable_output_folder_is_refused(tmp_path):
    locked = tmp_path / "locked"
    locked.mkdir(mode=0o500)
    done = porolube("run", CASES / "rigid_nonporous.toml", "--out", locked / "out", cwd=tmp_path)
    assert done.returncode == 2 and "not writable" in done.stderr


def test_a_complete_run_exits_0_and_records_its_inputs(tmp_path):
    out = tmp_path / "out"
    done = porolube("run", CASES / "rigid_porous_k1e-14.toml", "--out", out, "--set", "operation.load=700 N/m",
                    *FAST, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    record = json.loads((out / "result.json").read_text())
    assert record["status"] == "complete"
    assert record["inputs"]["overrides"] == ["operation.load=700 N/m", "output.plots=false"]
    assert record["case"].startswith("rigid_porous_k1e-14+set.")  # the name shows it was overridden
    assert len(record["inputs"]["source_sha256"]) == 64
    assert record["inputs"]["resolved_case"]["operation"]["load"] == 700.0
    # the resolved case runs again, unchanged, to the same numbers
    again = tmp_path / "again"
    done = porolube("run", out / "case.toml", "--out", again, "--method", "harmonic", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    h_o = json.loads((again / "result.json").read_text())["steady"]["h_o_m"]
    assert h_o == pytest.approx(record["steady"]["h_o_m"], rel=1e-12)


def test_a_load_above_the_rigid_capacity_names_the_capacity(tmp_path):
    """As the flexible path does: "exceeds the bearing's load capacity", not 50 residuals."""
    done = porolube("run", CASES / "rigid_porous_k1e-13.toml", "--out", tmp_path / "o", "--set",
                    "operation.load=2000", *FAST, cwd=tmp_path)
    assert done.returncode == 3, done.stderr
    assert "load capacity" in done.stderr and len(done.stderr.splitlines()) < 15
    record = json.loads((tmp_path / "o" / "result.json").read_text())
    assert record["status"] == "failed" and record["failed_step"]["step"] == "steady"
    assert 600 < record["failed_step"]["diagnostics"]["capacity_N_per_m"] < 2000


def test_the_dry_pad_keeps_its_creep_and_reports_direct_spectra(tmp_path):
    """Its creep overshoots, so no chain fits (exit 1, the fit's check), but the steady state, the
    creep curve and the balances are kept, and the spectra come from the direct impedance."""
    out = tmp_path / "dry"
    done = porolube("run", CASES / "flexible_nonporous.toml", "--out", out, "--set", "pad.saturated=false",
                    "--set", "numerics.nx=12", "--set", "numerics.ny=4", *FAST, cwd=tmp_path)
    assert done.returncode == 1, done.stderr
    assert "check failed: fit" in done.stderr
    record = json.loads((out / "result.json").read_text())
    assert record["status"] == "partial" and record["failed_step"]["kind"] == "check"
    assert record["spectra_route"] == "direct impedance"
    for name in ("profiles.csv", "creep.csv", "creep_balances.csv", "spectra.csv", "spectra_direct.csv"):
        assert (out / name).stat().st_size > 100, name
    assert record["creep"]["steps"] > 10 and record["steady"]["h_o_m"] > 0


def test_run_and_fit_have_their_own_default_folders(tmp_path):
    done = porolube("fit", "--example", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "porolube-fit-out" / "fit.json").exists()
    assert not (tmp_path / "porolube-out").exists()


def test_a_rerun_into_the_same_folder_leaves_no_stale_file(tmp_path):
    """A flexible run's extra files do not survive a rigid run into the same folder; the
    user's own files do."""
    out = tmp_path / "o"
    out.mkdir()
    (out / "my-notes.txt").write_text("mine")
    # a folder porolube did not make takes --force (its files are named in a warning and left alone)
    assert porolube("run", CASES / "flexible_porous_k1e-15.toml", "--out", out, "--set", "numerics.nx=12",
                    "--set", "numerics.ny=4", "--method", "harmonic", *FAST, "--force", cwd=tmp_path).returncode == 0
    assert (out / "profiles_vs_rigid.csv").exists()
    assert porolube("run", CASES / "rigid_nonporous.toml", "--out", out, "--method", "harmonic", *FAST,
                    cwd=tmp_path).returncode == 0
    names = {p.name for p in out.iterdir()}
    assert "profiles_vs_rigid.csv" not in names and "my-notes.txt" in names
    manifest = json.loads((out / ".porolube-manifest.json").read_text())
    assert set(manifest["files"]) == names - {"my-notes.txt", ".porolube-manifest.json"}


def test_outputs_follow_the_umask(tmp_path):
    out = tmp_path / "o"
    done = subprocess.run(["sh", "-c", f"umask 022 && exec {SCRIPT} run {CASES / 'rigid_nonporous.toml'} "
                                       f"--out {out} --method harmonic --set output.plots=false"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert all((p.stat().st_mode & 0o777) == 0o644 for p in out.iterdir() if p.is_file())


def test_csv_outputs_open_with_default_tools(tmp_path):
    import numpy as np

    out = tmp_path / "o"
    assert porolube("run", CASES / "rigid_porous_k1e-14.toml", "--out", out, *FAST, cwd=tmp_path).returncode == 0
    for path in out.glob("*.csv"):
        table = np.genfromtxt(path, delimiter=",", names=True)
        assert table.size > 0 and all(n for n in table.dtype.names), path.name


def test_fit_reads_the_creep_csv_that_run_writes(tmp_path):
    out = tmp_path / "o"
    assert porolube("run", CASES / "rigid_nonporous.toml", "--out", out, *FAST, cwd=tmp_path).returncode == 0
    done = porolube("fit", out / "creep.csv", "--out", tmp_path / "f", "--no-plots", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    fit = json.loads((tmp_path / "f" / "fit.json").read_text())
    run_fit = json.loads((out / "result.json").read_text())["fit"]
    assert fit["n_elements"] == run_fit["n_elements"] == 1
    # the same keys for the same quantity: per-depth compliance, so K_f in N/m² in both
    assert "K_f_N_per_m2" in fit["elements"][0] and "K_f_N_per_m2" in run_fit["elements"][0]
