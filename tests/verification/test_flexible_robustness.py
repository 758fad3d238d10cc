"""Robustness sweep of the flexible steady solver (issue 5, "Robustness").

A coarse grid over k = 1e-18 … 1e-13 m², W = 100 … 1200 N/m and E0 = 1 … 100 MPa: every
point must either converge (load balance and h > 0 checked) or stop with a
NoSteadyStateError that says why (capacity exceeded, or the film closes).  Where a steady
state is known to exist (E0 ≥ 15 MPa with k ≤ 1e-15, and every light load) it must be
found.  The mesh is coarse (16 × 5, graded), so the capacities here are not converged;
docs/validation.md has them on finer meshes.
"""
from __future__ import annotations

import dataclasses
import itertools

import pytest

from porolube.coupled.flexible import flexible_bearing
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.errors import NoSteadyStateError
from porolube.pad.poroviscoelastic import PadMaterial

L, H, TILT, MU, U = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02
PERMEABILITIES = (1e-18, 1e-15, 1e-13)
LOADS = (100.0, 600.0, 1200.0)
MODULI = (1e6, 15e6, 100e6)


def test_sweep_converges_or_says_why():
    ops = flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U,
                           material=PadMaterial.reference(), nx=16, ny=5).pad.ops
    outcome = {}
    for k, E in itertools.product(PERMEABILITIES, MODULI):
        material = dataclasses.replace(PadMaterial.reference(k), youngs_modulus=E)
        b = flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, material=material,
                             nx=16, ny=5, operators=ops)
        for W in LOADS:
            try:
                r = solve_flexible_steady(b, W)
            except NoSteadyStateError as exc:
                text = str(exc)
                assert "capacity" in text or "film closes" in text, text
                assert exc.diagnostics["last_load_N_per_m"] < W
                outcome[k, E, W] = "none"
                continue
            assert r.load == pytest.approx(W, rel=1e-9)
            assert r.min_film > 0 and r.residual_history[-1] <= 1e-8
            outcome[k, E, W] = "ok"
    for k, E, W in outcome:
        if (E >= 15e6 and k <= 1e-15) or W == 100.0:
            assert outcome[k, E, W] == "ok", (k, E, W)
    # the reference pad with k = 1e-13 cannot carry the reference load: its film closes
    assert outcome[1e-13, 15e6, 600.0] == "none"
    assert sum(v == "ok" for v in outcome.values()) >= 18
