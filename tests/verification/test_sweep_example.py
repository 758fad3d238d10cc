"""The gait-damping design example (examples/gait_damping, docs/design-example.md), run and pinned.

* Its sweep file is the documented 10 × 10 harmonic map of k × E0 on the 20 × 6 pad mesh.
* :func:`choose_design` keeps only complete cases with the film above the limit and the
  loss-factor peak in the band, and takes the most damping at 1 Hz (hand-made rows).
* The example runs end to end on a 2 × 2 map (the corners of the documented map, no mesh
  check, no full run) and picks the one feasible corner.  Its numbers are pinned to the
  documented map's corner rows (docs/design-example.md): a same-code guard, relative 1e-6
  (the map was computed on Dask workers with one BLAS thread, the test in one process).
"""
from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from porolube.io.sweep_file import load_sweep

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "gait_damping"

#: The documented map's corner (k = 1e-13 m², E0 = 200 MPa), 20 × 6 (docs/design-example.md).
CORNER = {"pad.permeability_m2": 1e-13, "pad.youngs_modulus_Pa": 2e8, "min_film_m": 1.1840046959116253e-05,
          "peak_loss_factor": 5.652167379980228, "peak_loss_factor_frequency_hz": 1.3663947157401208,
          "damping_Ns_per_m2_at_1Hz": 67318923.71156764, "loss_factor_at_1Hz": 5.402283356364119}


def _design_module():
    spec = importlib.util.spec_from_file_location("gait_design", EXAMPLE / "design.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_example_sweep_file_is_the_documented_map():
    spec = load_sweep(EXAMPLE / "gait_damping.toml")
    assert spec.shape == (10, 10) and spec.method == "harmonic" and spec.frequencies_hz == (0.5, 1.0, 2.0)
    cases = [p.case for p in spec.points]
    assert {(c.pad.kind, c.numerics.nx, c.numerics.ny) for c in cases} == {("flexible", 20, 6)}
    k = sorted({p.values["pad.permeability"] for p in spec.points})
    e = sorted({p.values["pad.youngs_modulus"] for p in spec.points})
    assert k[0] == 1e-16 and k[3] == 1e-15 and k[6] == 1e-14 and k[-1] == 1e-13
    assert e[0] == 2e6 and e[-1] == 2e8 and e[5] == pytest.approx(2e6 * 100 ** (5 / 9), rel=1e-11)


def _row(**kw):
    row = {"status": "complete", "min_film_m": 2e-5, "peak_loss_factor_frequency_hz": 1.0,
           "peak_loss_factor": 2.0, "damping_Ns_per_m2_at_1Hz": 1e7}
    return row | kw


def test_choose_design_rules():
    choose = _design_module().choose_design
    rows = [_row(name="thin", min_film_m=9e-6, damping_Ns_per_m2_at_1Hz=9e7),
            _row(name="high", peak_loss_factor_frequency_hz=2.1, damping_Ns_per_m2_at_1Hz=8e7),
            _row(name="no peak", peak_loss_factor_frequency_hz=None, damping_Ns_per_m2_at_1Hz=7e7),
            _row(name="failed", status="failed", damping_Ns_per_m2_at_1Hz=6e7),
            _row(name="best", peak_loss_factor_frequency_hz=0.5, damping_Ns_per_m2_at_1Hz=5e7),
            _row(name="other", damping_Ns_per_m2_at_1Hz=4e7)]
    best, feasible = choose(rows, (0.5, 2.0), 1e-5)
    assert best["name"] == "best" and [r["name"] for r in feasible] == ["best", "other"]
    assert choose(rows[:4], (0.5, 2.0), 1e-5) == (None, [])


@pytest.mark.slow
def test_example_end_to_end_on_the_map_corners(tmp_path):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), *filter(None, [env.get("PYTHONPATH")])])
    done = subprocess.run([sys.executable, str(EXAMPLE / "design.py"), "--out", str(tmp_path / "g"), "--points", "2",
                           "--no-check", "--workers", "0"], capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stdout + done.stderr
    record = json.loads((tmp_path / "g" / "design.json").read_text())
    assert (record["map_cases"], record["map_complete"], record["feasible_cases"]) == (4, 3, 1)
    design = record["design"]
    for key, value in CORNER.items():
        assert design[key] == pytest.approx(value, rel=1e-6), key
    assert (tmp_path / "g" / "figures" / "design_map.png").is_file()
    assert "Design: k = 1e-13 m², E0 = 200 MPa" in (tmp_path / "g" / "design.md").read_text()
