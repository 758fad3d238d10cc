"""``porolube run CASE --method harmonic|both`` (issue 6 §4), checked against closed forms.

* harmonic: ``spectra_direct.csv`` has the columns of ``spectra.csv`` (with the loss factor), and for the
  rigid/porous case its storage is K and its damping B of ``linear_coefficients``
  at every ω (relative 1e-10); result.json's ``harmonic`` block says K' > 0 and gives
  the single mode −K/B (relative 1e-10);
* both: the fitted and direct spectra side by side, a 10-row fit-error table whose
  rows agree with a recomputation from the CSV (1e-9 absolute: it holds 11 digits), the comparison
  figure, and a
  creep-vs-inversion deviation at the case's ΔW = 2 % W that is the film's
  nonlinearity (between 0.5 % and 2 %; measured 0.97 % for k = 1e-14);
* a bad ``--method`` is a one-line user error (exit 2).
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest

from porolube.cli import main
from porolube.coupled.linear import linear_coefficients
from porolube.coupled.rigid import rigid_bearing_from_case
from porolube.coupled.steady import solve_steady
from porolube.io.case import reference_case

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "rigid_porous_k1e-14.toml"
SPECTRA = ["omega_rad_s", "storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2", "loss_factor"]


def _table(path: Path) -> tuple[list[str], np.ndarray]:
    rows = [r for r in csv.reader(path.read_text().splitlines()) if r and not r[0].startswith("#")]
    return rows[0], np.array(rows[1:], dtype=float)


@pytest.fixture(scope="module")
def linear():
    case = reference_case("rigid_porous_k1e-14")
    b = rigid_bearing_from_case(case)
    n = case.numerics  # the run's own Newton tolerance, so both see the same steady state
    return linear_coefficients(b, solve_steady(b, case.operation.load, tol=n.newton_tol, max_iter=n.max_newton))


def test_method_harmonic(tmp_path, linear):
    out = tmp_path / "h"
    assert main(["run", str(CASE), "--out", str(out), "--method", "harmonic"]) == 0
    header, data = _table(out / "spectra_direct.csv")
    # the spectra, then each part's relative error estimate (docs/trust.md)
    assert header == SPECTRA + ["storage_N_per_m2_rel_error", "loss_N_per_m2_rel_error"] and data.shape == (201, 7)
    assert np.all(data[:, 5:] < 1e-3)
    assert np.allclose(data[:, 1], linear.stiffness, rtol=1e-10, atol=0)
    assert np.allclose(data[:, 3], linear.damping, rtol=1e-10, atol=0)
    result = json.loads((out / "result.json").read_text())
    h = result["harmonic"]
    assert result["status"] == "complete" and result["analyses"] == ["harmonic"]
    assert h["direct"]["storage_positive"] is True and h["modes_stable"] is True
    assert h["modes_per_s"][0][0] == pytest.approx(-linear.stiffness / linear.damping, rel=1e-10)
    assert not (out / "creep.csv").exists()


def test_method_both(tmp_path, linear):
    out = tmp_path / "b"
    assert main(["run", str(CASE), "--out", str(out), "--method", "both", "--set", "output.plots=true"]) == 0
    header, side = _table(out / "spectra_fitted_vs_direct.csv")
    assert header[0] == "omega_rad_s" and len(header) == 7
    assert np.allclose(side[:, 2], linear.stiffness, rtol=1e-10, atol=0)
    fit_k = side[:, 1] + 1j * side[:, 3]
    direct_k = side[:, 2] + 1j * side[:, 4]
    rel = np.abs(fit_k - direct_k) / np.abs(direct_k)
    _, table = _table(out / "fit_error.csv")
    assert table.shape == (10, 5)
    for lo, hi, worst, *_ in table:
        sel = (side[:, 0] >= lo * (1 - 1e-12)) & (side[:, 0] <= hi * (1 + 1e-12))
        assert worst == pytest.approx(rel[sel].max(), abs=1e-9)  # the CSV holds 11 digits
    h = json.loads((out / "result.json").read_text())["harmonic"]
    assert 5e-3 <= h["creep_vs_inverted"]["max_relative_deviation"] <= 2e-2
    assert h["creep_vs_inverted"]["delta_W_N_per_m"] == pytest.approx(12.0)
    assert h["fitted_storage_positive"] is True and h["fitted_poles"]["non_negative_real_part"] == []
    for ext in ("png", "pdf"):
        assert (out / f"harmonic_comparison.{ext}").stat().st_size > 1000


def test_bad_method_is_a_user_error(tmp_path, capsys):
    assert main(["run", str(CASE), "--out", str(tmp_path / "x"), "--method", "fourier"]) == 2
    assert "--method must be one of" in capsys.readouterr().err
