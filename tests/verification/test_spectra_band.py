"""The spectra's band, ``numerics.frequency_min`` / ``numerics.frequency_max`` (Hz, ω = 2πf).

* unset, the grid is today's (1e-4 … 1e6 rad/s, 201 points) and the case's dict and hash carry
  no such keys; set, 20 points a decade over [2π f_min, 2π f_max];
* a rigid porous run with a band writes spectra_direct.csv on that grid, its storage K and
  damping B of the linear coefficients (1e-9), and the fitted spectra on the same grid;
* a band that is empty or inverted, a frequency written in rad/s, 0 Hz: one line naming the
  key, exit 2, through the installed command.
"""
from __future__ import annotations

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from porolube.io.case import apply_overrides, case_hash, reference_case
from porolube.rheology.spectrum import default_omega

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = Path(sys.executable).with_name("porolube")


def test_unset_band_is_the_default_grid_and_leaves_the_hash():
    case = reference_case("rigid_porous_k1e-14")
    assert np.array_equal(case.numerics.omega_grid(), default_omega())
    assert "frequency_min" not in case.to_dict()["numerics"] and "frequency_max" not in case.to_dict()["numerics"]
    banded = apply_overrides(case, ["numerics.frequency_max=160 Hz"])
    assert case_hash(banded) != case_hash(case)


def test_a_band_is_twenty_points_a_decade_in_omega():
    case = apply_overrides(reference_case("rigid_porous_k1e-14"),
                           ["numerics.frequency_min=0.01 Hz", "numerics.frequency_max=100 Hz"])
    w = case.numerics.omega_grid()
    assert w[0] == pytest.approx(2 * math.pi * 0.01, rel=1e-12) and w[-1] == pytest.approx(2 * math.pi * 100, rel=1e-12)
    assert len(w) == 81 and np.allclose(np.diff(np.log10(w)), 0.05)


def _table(path: Path) -> dict[str, np.ndarray]:
    rows = list(csv.reader(path.read_text(encoding="utf-8").splitlines()))
    data = np.array(rows[1:], dtype=float)
    return {name: data[:, i] for i, name in enumerate(rows[0])}


def test_a_rigid_run_writes_its_spectra_on_the_band(tmp_path):
    out = tmp_path / "band"
    done = subprocess.run([str(SCRIPT), "run", str(ROOT / "cases" / "rigid_porous_k1e-14.toml"), "--method", "both",
                           "--no-plots", "--set", "numerics.frequency_min=1e-3 Hz", "--set",
                           "numerics.frequency_max=10 Hz", "--out", str(out)], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    result = json.loads((out / "result.json").read_text(encoding="utf-8"))
    direct = _table(out / "spectra_direct.csv")
    w = direct["omega_rad_s"]
    assert w[0] == pytest.approx(2 * math.pi * 1e-3, rel=1e-9) and w[-1] == pytest.approx(2 * math.pi * 10, rel=1e-9)
    K, B = result["linear"]["stiffness_N_per_m2"], result["linear"]["damping_Ns_per_m2"]
    assert np.allclose(direct["storage_N_per_m2"], K, rtol=1e-9)
    assert np.allclose(direct["damping_Ns_per_m2"], B, rtol=1e-9)
    fitted = _table(out / "spectra_fitted_vs_direct.csv")
    assert np.allclose(fitted["omega_rad_s"], w, rtol=1e-9)


@pytest.mark.parametrize("settings, key", [
    (["numerics.frequency_min=10 Hz", "numerics.frequency_max=1 Hz"], "numerics.frequency_max"),
    (["numerics.frequency_min=1e6 Hz"], "numerics.frequency_min"),
    (["numerics.frequency_max=3 rad/s"], "numerics.frequency_max"),
    (["numerics.frequency_max=0 Hz"], "numerics.frequency_max"),
])
def test_a_bad_band_is_one_line_and_exit_2(tmp_path, settings, key):
    args = [str(SCRIPT), "run", str(ROOT / "cases" / "rigid_nonporous.toml"), "--out", str(tmp_path / "x")]
    for s in settings:
        args += ["--set", s]
    done = subprocess.run(args, capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and key in lines[0] and "Traceback" not in done.stderr
    assert not (tmp_path / "x").exists()
