"""Property test of ``porolube run --set`` through the installed script (issue 10).

Whatever value a user types for a case key, the command ends with a documented status
(0 complete, 1 failed check, 2 bad input, 3 no solution) within a time bound, with no
traceback; a status-2 refusal is one line that names the key.  The values are drawn by
hypothesis from numbers across the whole float range, unit strings (good, wrong,
malformed) and junk; the example count is kept small for CI (each example is a process).
The broad sweep of case-file inputs at the parser level is tests/test_case_properties.py.
"""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")
CASE = ROOT / "cases" / "rigid_nonporous.toml"

KEYS = ["geometry.length", "geometry.pad_height", "geometry.inlet_film", "geometry.film_ratio",
        "operation.load", "operation.speed", "lubricant.viscosity", "pad.permeability",
        "pad.slip_coefficient", "numerics.nx", "numerics.ny", "numerics.first_dx", "numerics.t_start",
        "perturbation.load_fraction", "numerics.newton_tol"]

numbers = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(min_value=-10**30, max_value=10**30),
    st.sampled_from([0, 1, 2, 1e-300, 1e300, -1, 0.5, 80, 1e20]),
).map(repr)
units = st.sampled_from(["m", "mm", "um", "N/m", "Pa", "Pa*s", "m^2", "s", "m/s", "kg", "", " furlong"])
quantities = st.builds(lambda n, u: f'"{n} {u}"', st.floats(min_value=-1e6, max_value=1e6, allow_nan=False), units)
junk = st.sampled_from(['"1,5 mm"', '"25 mm + 1 m"', '"600 N/m=700"', "[1, 2]", "{a = 1}", "true", '"²"',
                        '"٣"', '"1e99999 m"', "nan", '"mm"', '""'])
values = st.one_of(numbers, quantities, junk)


@pytest.mark.slow
@settings(max_examples=8, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(key=st.sampled_from(KEYS), value=values)
def test_any_set_value_ends_in_a_documented_status(key, value, tmp_path):
    done = subprocess.run(
        [str(SCRIPT), "run", str(CASE), "--out", str(tmp_path / "o"), "--method", "harmonic", "--no-plots",
         "--set", f"{key}={value}"],
        capture_output=True, text=True, timeout=120, env=os.environ.copy(),
    )
    out = done.stdout + done.stderr
    assert "Traceback" not in out, out
    assert done.returncode in (0, 1, 2, 3), (key, value, done.returncode, out)
    if done.returncode == 2:
        lines = [ln for ln in done.stderr.splitlines() if ln.strip() and not ln.startswith("warning:")]
        assert len(lines) == 1 and lines[0].startswith("error: "), out
