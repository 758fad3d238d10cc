"""`porolube run` on flexible cases: the same outputs and result.json keys as the rigid cases.

Small meshes (12 × 4) keep this fast; it checks the pipeline and its records, with
numbers (load balance, balances per step, h_o below the rigid pad's), not the converged
physics (docs/validation.md, "Flexible pads").
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from porolube import run, write_outputs
from porolube.coupled.flexible import flexible_bearing
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.io.case import load_case
from porolube.pad.poroviscoelastic import PadMaterial

CASES = Path(__file__).resolve().parents[2] / "cases"
COARSE = ["numerics.nx=12", "numerics.ny=4", "output.vtu=true"]


def test_flexible_porous_case_writes_the_rigid_outputs_and_more(tmp_path):
    case = load_case(CASES / "flexible_porous_k1e-15.toml", COARSE)
    result = run(case)
    files = write_outputs(result, tmp_path)
    names = {f.name for f in files}
    for name in ("result.json", "profiles.csv", "creep.csv", "spectra.csv", "profiles.png",
                 "profiles_vs_rigid.csv", "creep_balances.csv", "film_vs_rigid.png", "pad_fields.png",
                 "pad_steady.vtu"):
        assert name in names, name
    record = json.loads((tmp_path / "result.json").read_text())
    assert record["status"] == "complete"
    assert {"steady", "linear", "creep", "fit", "fit_one_element", "timings", "provenance"} <= set(record)
    st = record["steady"]
    assert st["load_N_per_m"] == pytest.approx(600.0, rel=1e-9)
    assert st["h_o_m"] < result.companions["rigid_pad"].h_o  # the soft pad's film is thinner than the rigid pad's
    assert record["creep"]["max_mass_imbalance"] < 1e-5
    assert record["creep"]["max_load_imbalance"] < 1e-12
    assert record["creep"]["settled"]
    lines = [ln for ln in (tmp_path / "creep_balances.csv").read_text().splitlines() if not ln.startswith("#")]
    assert lines[0].startswith("time_s,") and len(lines) - 1 == record["creep"]["steps"]
    mass = np.array([float(ln.split(",")[5]) for ln in lines[1:]])
    assert np.max(np.abs(mass)) == pytest.approx(record["creep"]["max_mass_imbalance"], rel=1e-6)


def test_case_without_a_steady_state_writes_a_failure_record(tmp_path):
    case = load_case(CASES / "flexible_porous_k1e-13.toml", COARSE)
    result = run(case)
    assert result.status == "failed" and result.failure.step == "steady"
    assert "film closes" in result.failure.message
    write_outputs(result, tmp_path)
    record = json.loads((tmp_path / "result.json").read_text())
    assert record["status"] == "failed"
    assert 400.0 < record["failed_step"]["diagnostics"]["capacity_N_per_m"] < 600.0


def test_swift_stieber_matches_the_plain_film_where_the_pressure_stays_positive():
    kw = dict(length=25e-3, pad_height=6.25e-3, tilt=40e-6 - 40e-6 / 2.2, viscosity=0.1, speed=0.02,
              material=PadMaterial.reference(1e-15), nx=16, ny=5)
    plain = solve_flexible_steady(flexible_bearing(**kw), 600.0)
    cavitating = solve_flexible_steady(flexible_bearing(cavitation="swift_stieber", **kw), 600.0)
    assert plain.min_pressure >= 0.0 and plain.subambient_length == 0.0
    assert cavitating.h_o == pytest.approx(plain.h_o, rel=1e-8)
