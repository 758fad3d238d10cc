"""Reproducing inputs of the fitting defects found by the bad-input probe, each through the
installed ``porolube`` script (a subprocess): the exit status, the one-line message, and
what is written.

* a fit that does not represent the data must fail its check (exit 1, files written,
  ``success: false``): one glitch at the end or in the middle of the bundled example, a
  last value of 0, the curve replaced by uniform noise; an isolated outlier is named by
  its time and value; ``--robust`` (or ``--loss``) down-weights it and recovers the
  stiffness of the clean curve;
* data scaled by 1e±290, times spanning 1e-300 … 1e300 s or 600 decades, ``--load-step
  1e-300``: exit 2 naming the column or option (never an internal error);
* CR-only line endings are read; a file with a compliance and a ``displacement_m``
  column that disagree is refused.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

SCRIPT = Path(sys.executable).with_name("porolube")
#: the bundled example's static stiffness without a glitch (tests/regression/fit_cli.json)
CLEAN_STIFFNESS_N_PER_M = 14288066.933442831


def porolube(*args: str, timeout: float = 180.0) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(SCRIPT), *args], capture_output=True, text=True, timeout=timeout, env=dict(os.environ))
    assert "Traceback" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr
    return proc


def example():
    from porolube.rheology.examples import example_creep

    d = example_creep()
    return np.array(d.time_s), np.array(d.compliance)


def write(path: Path, header: str, columns, newline: str = "\n") -> Path:
    rows = [",".join(repr(float(v)) for v in row) for row in zip(*columns)]
    path.write_bytes((newline.join([header, *rows]) + newline).encode())
    return path


def one_line_error(proc) -> str:
    err = proc.stderr.strip()
    assert proc.returncode == 2 and err.startswith("error: ") and "\n" not in err, (proc.returncode, err)
    return err


# --------------------------------------------------------------------------- D1: wrong answers as success
GLITCHES = {"last 1e-10": (-1, 1e-10), "middle 1e-10": (150, 1e-10), "last 0": (-1, 0.0)}


@pytest.mark.parametrize("name", [pytest.param(n, marks=() if n == "last 1e-10" else pytest.mark.slow)
                                  for n in GLITCHES])
def test_a_glitch_fails_the_check_and_is_named(tmp_path, name):
    index, value = GLITCHES[name]
    t, C = example()
    C[index] = value
    path = write(tmp_path / "glitch.csv", "time_s,compliance_m_per_N", (t, C))
    proc = porolube("fit", str(path), "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 1 and record["success"] is False, proc.stdout[-2000:]
    assert (tmp_path / "o" / "fit_curve.csv").exists() and (tmp_path / "o" / "spectra.csv").exists()
    assert "outlier" in proc.stderr and f"t = {t[index]:.4g} s" in proc.stderr, proc.stderr
    outliers = record["outliers"]
    assert [o["time_s"] for o in outliers] == [t[index]] and outliers[0]["value"] == value


def test_uniform_noise_fails_the_check(tmp_path):
    t, _ = example()
    C = np.random.default_rng(3).uniform(0.0, 1e-7, t.size)
    path = write(tmp_path / "noise.csv", "time_s,compliance_m_per_N", (t, C))
    proc = porolube("fit", str(path), "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 1 and record["success"] is False
    assert "does not represent the data" in record["message"]


@pytest.mark.parametrize("option", [("--robust",), pytest.param(("--loss", "arctan"), marks=pytest.mark.slow)])
def test_robust_loss_down_weights_the_outlier(tmp_path, option):
    t, C = example()
    C[-1] = 1e-10
    path = write(tmp_path / "glitch.csv", "time_s,compliance_m_per_N", (t, C))
    proc = porolube("fit", str(path), *option, "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 0 and record["success"], proc.stdout[-3000:] + proc.stderr
    # the glitch cost 197x in static stiffness; down-weighted, it is within 1 % of the clean fit's
    assert record["static_stiffness_N_per_m"] == pytest.approx(CLEAN_STIFFNESS_N_PER_M, rel=0.01)
    assert record["loss"]["name"] == option[-1].lstrip("-").replace("robust", "cauchy")
    assert [o["time_s"] for o in record["outliers"]] == [t[-1]] and record["outliers"][0]["down_weighted"]


def test_clean_example_has_no_outliers(tmp_path):
    proc = porolube("fit", "--example", "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 0 and record["outliers"] == [] and record["loss"]["name"] == "linear"


# --------------------------------------------------------------------------- D4: extreme scales
EXTREME = {
    "compliance x 1e290": (lambda t, C: (t, C * 1e290), "compliance_m_per_N"),
    "compliance x 1e-290": (lambda t, C: (t, C * 1e-290), "compliance_m_per_N"),
    "times 1e-300 ... 1e300": (lambda t, C: (np.logspace(-300, 300, t.size), C), "time_s"),
    "times over 600 decades": (lambda t, C: (np.logspace(-299, 305, t.size), C), "time_s"),
    "times x 1e290": (lambda t, C: (t * 1e290, C), "time_s"),
    "times x 1e-290": (lambda t, C: (t * 1e-290, C), "time_s"),
}


@pytest.mark.parametrize("name", list(EXTREME))
def test_extreme_scales_exit_2_naming_the_column(tmp_path, name):
    change, column = EXTREME[name]
    t, C = change(*example())
    path = write(tmp_path / "x.csv", "time_s,compliance_m_per_N", (t, C))
    err = one_line_error(porolube("fit", str(path), "--no-plots", "--out", str(tmp_path / "o")))
    assert column in err and "line" in err, err
    assert not (tmp_path / "o").exists()


def test_a_tiny_load_step_exits_2_naming_the_option(tmp_path):
    t, C = example()
    path = write(tmp_path / "d.csv", "time_s,displacement_m", (t, C))
    err = one_line_error(porolube("fit", str(path), "--load-step", "1e-300", "--no-plots", "--out", str(tmp_path / "o")))
    assert "--load-step" in err


@pytest.mark.slow
def test_moderate_scales_are_fitted_like_the_example(tmp_path):
    """1e±40 on compliance and 1e±20 on time (inside the limits): the same fit, rescaled."""
    t, C = example()
    for ct, cc, tag in ((1.0, 1e40, "big"), (1e-20, 1e-40, "small")):
        path = write(tmp_path / f"{tag}.csv", "time_s,compliance_m_per_N", (t * ct, C * cc))
        proc = porolube("fit", str(path), "--model", "chain", "--no-plots", "--out", str(tmp_path / tag))
        record = json.loads((tmp_path / tag / "fit.json").read_text())
        assert proc.returncode == 0 and record["n_elements"] == 2, proc.stderr
        assert record["static_stiffness_N_per_m"] == pytest.approx(CLEAN_STIFFNESS_N_PER_M / cc, rel=1e-3)


# --------------------------------------------------------------------------- D8, D11: file format
def test_cr_only_line_endings_are_read(tmp_path):
    t, C = example()
    path = write(tmp_path / "cr.csv", "time_s,compliance_m_per_N", (t, C), newline="\r")
    proc = porolube("fit", str(path), "--model", "chain", "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 0 and record["data"]["n_rows"] == t.size
    assert record["static_stiffness_N_per_m"] == pytest.approx(CLEAN_STIFFNESS_N_PER_M, rel=1e-4)


def test_compliance_and_displacement_that_disagree_are_refused(tmp_path):
    t, C = example()
    D = C * 12.0
    D[40] *= 1.5
    path = write(tmp_path / "both.csv", "time_s,compliance_m_per_N,displacement_m", (t, C, D))
    err = one_line_error(porolube("fit", str(path), "--no-plots", "--out", str(tmp_path / "o")))
    assert "compliance_m_per_N" in err and "displacement_m" in err and "line 42" in err
    # with --load-step, the two columns say two things: refused too
    err = one_line_error(porolube("fit", str(path), "--load-step", "12 N", "--no-plots", "--out", str(tmp_path / "o")))
    assert "compliance_m_per_N" in err and "displacement_m" in err


def test_compliance_and_a_consistent_displacement_are_fitted_and_said(tmp_path):
    """porolube run's own creep.csv holds both (D = C ΔW): fitted from the compliance, ΔW stated."""
    t, C = example()
    path = write(tmp_path / "creep.csv", "time_s,displacement_m,compliance_m2_per_N", (t, 12.0 * C, C))
    proc = porolube("fit", str(path), "--model", "chain", "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 0 and record["data"]["column"] == "compliance_m2_per_N"
    assert record["data"]["load_step_N_per_m"] == pytest.approx(12.0, rel=1e-9)
    assert "displacement_m" in proc.stdout


@pytest.mark.slow
def test_a_loss_that_only_bounds_influence_fails_honestly_on_a_high_leverage_glitch(tmp_path):
    """soft_l1 bounds a residual's pull in r, not its leverage: with the relative objective a low glitch
    has a 700x Jacobian row, so the fit is still pulled; the check says so (exit 1), it is never success."""
    t, C = example()
    C[-1] = 1e-10
    path = write(tmp_path / "glitch.csv", "time_s,compliance_m_per_N", (t, C))
    proc = porolube("fit", str(path), "--loss", "soft_l1", "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 1 and record["success"] is False and "exceeds the limit" in record["message"]
