"""Histories of a finite flexible pad (docs/finite-width.md, "Histories").

* a step history is the creep test: the load stepped at t = 0 and held gives the creep test's h_o(t)
  (two drivers, the same step physics: the history's error control against the creep's);
* a small sine (1 % of W) at 1 Hz: the last cycle's first harmonic of h_o is the linear prediction
  −ΔW/K*(iω) of the direct impedance at the mean load (time steps against the frequency domain);
* the case: a finite pad's history loads are forces (N); a load per unit depth there, or a table
  history, is refused naming the key.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import porolube
from porolube.errors import UserInputError

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "cases" / "flexible_porous_k1e-15.toml"
FINITE = ["geometry.width=25mm", "operation.load=15 N", "numerics.nx=40", "numerics.ny=12"]  # 8 x 4 x 3 cells


def _case(*settings):
    return porolube.load_case(CASE, FINITE + list(settings))


def test_a_step_history_is_the_creep_test():
    case = _case("history.kind=step", "history.load=15.3 N", "history.duration=3e3 s", "history.time_tol=1e-3",
                 "numerics.time_tol=1e-3")
    r = porolube.run(case)
    assert r.status == "complete", r.failures
    h = r.history
    assert h.finite and h.result.status == "complete"
    creep = r.model.creep(r.steady)
    assert creep.success
    t = np.logspace(-4, 3, 15)
    d_hist = np.interp(t, h.result.t, h.result.h_o) - h.result.h_o[0]
    d_creep = np.interp(t, creep.t, creep.h_o) - creep.h_o[0]
    assert h.result.h_o[0] == pytest.approx(r.steady.h_o, rel=1e-12)
    # measured 2.8e-9 of the largest displacement: the two drivers take the same steps here
    assert np.max(np.abs(d_hist - d_creep)) < 1e-6 * np.max(np.abs(d_creep))
    assert np.allclose(h.result.load[1:], 15.3, rtol=0, atol=1e-12)
    d = r.to_dict()["history"]
    assert d["parameters"]["load_N"] == 15.3 and "load_N_per_m" not in d["parameters"]
    cols = h.arrays()
    assert {"load_N", "friction_N", "leakage_m3_per_s", "inlet_flow_m3_per_s"} <= set(cols)
    assert np.all(cols["friction_N"] > 0)
    assert np.all(cols["inlet_flow_m3_per_s"] > 0) and np.all(cols["outlet_flow_m3_per_s"] > 0)
    # the heavier load squeezes the film out: more leaves than enters while h_o falls
    assert cols["outlet_flow_m3_per_s"][1] > cols["inlet_flow_m3_per_s"][1]


@pytest.mark.slow
def test_a_small_sine_follows_the_direct_impedance():
    case = _case("history.kind=sine", "history.amplitude=0.15 N", "history.frequency=1 Hz", "history.cycles=4",
                 "history.steps_per_cycle=32", "history.time_tol=1e-3")
    r = porolube.run(case)
    assert r.status == "complete", r.failures
    hm = r.history.harmonics
    assert "impedance_storage_N_per_m" in r.to_dict()["history"]["harmonics"]
    # measured 0.12 % (amplitude ratio 1.0001, phase −1.2e-3 rad), the whole response 0.09 % from linear
    assert hm["first_harmonic_error"] < 0.01 and hm["linear_distance"] < 0.01


@pytest.mark.parametrize("settings, key", [
    (("history.kind=step", "history.load=600 N/m"), "history.load"),
    (("history.kind=sine", "history.amplitude=10 N/m", "history.frequency=1 Hz"), "history.amplitude"),
    (("history.kind=table", "history.file=x.csv"), "history.kind"),
])
def test_a_finite_pads_history_loads_are_forces(settings, key):
    with pytest.raises(UserInputError) as err:
        _case(*settings)
    assert key in str(err.value) and "\n" not in str(err.value)
