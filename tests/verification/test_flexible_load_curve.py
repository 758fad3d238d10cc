"""Verification of the load-curve continuation (issue 5, ``--load-curve``).

Pseudo-arclength continuation must pass folds in W (a very soft pad's branch turns back
on coarse meshes), every branch point must be a steady state, and the capacity it
reports must separate loads that have a steady state from loads that do not.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from porolube.coupled.continuation import load_curve
from porolube.coupled.flexible import flexible_bearing
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.errors import NoSteadyStateError
from porolube.pad.poroviscoelastic import PadMaterial

L, H, TILT, MU, U = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02


def bearing(k, youngs=15e6, nx=16, ny=5):
    material = dataclasses.replace(PadMaterial.reference(k), youngs_modulus=youngs)
    return flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, material=material,
                            nx=nx, ny=ny)


def test_continuation_passes_folds():
    b = bearing(1e-18, youngs=1e6)
    c = load_curve(b, 1200.0, past_fold_fraction=-1.0, max_points=200)
    assert c.success and c.film_closes, c.message
    dW = np.diff(c.load)
    # the branch turns back in W at least once and rises again afterwards
    first_back = int(np.argmax(dW < 0))
    assert np.any(dW < 0) and np.any(dW[first_back:] > 0)
    # h_o varies continuously along the branch (no jump to another branch)
    assert np.max(np.abs(np.diff(np.log(c.h_o)))) < 1.0


def test_branch_points_are_steady_states():
    b = bearing(1e-15)
    c = load_curve(b, 600.0, stop_at_load=True)
    assert c.reached
    # the load-controlled solver, started from the rigid pad, lands on the same branch
    for i in (len(c.load) // 3, 2 * len(c.load) // 3, len(c.load) - 2):
        r = solve_flexible_steady(b, float(c.load[i]))
        assert r.h_o == pytest.approx(c.h_o[i], rel=1e-7), i
    # the interpolated start at the target is close: Newton needs few iterations from it
    r = solve_flexible_steady(b, 600.0, initial=(c.P_at_load, c.h_o_at_load))
    assert r.iterations <= 6 and r.strategy == "direct"


def test_capacity_separates_feasible_from_infeasible_loads():
    b = bearing(1e-13)
    c = load_curve(b, 600.0, max_load=2000.0)
    assert c.capacity is not None and 400.0 < c.capacity < 600.0, c.message
    r = solve_flexible_steady(b, 0.95 * c.capacity)
    assert r.load == pytest.approx(0.95 * c.capacity, rel=1e-9)
    with pytest.raises(NoSteadyStateError):
        solve_flexible_steady(b, 1.02 * c.capacity)
    # at 95 % of the capacity the film is already much thinner than at half of it
    assert r.h_o < 0.5 * solve_flexible_steady(b, 0.5 * c.capacity).h_o


def test_nonporous_reference_pad_has_no_capacity_below_ten_times_the_load():
    # on 16 x 5 the thin outlet film is under-resolved and a spurious fold appears near
    # 2.8 kN/m; from 40 x 12 on there is none below 6 kN/m (docs/validation.md)
    b = bearing(0.0, nx=40, ny=12)
    c = load_curve(b, 600.0, max_load=6000.0)
    assert c.success and c.capacity is None and c.load[-1] > 6000.0
    assert np.all(np.diff(c.h_o) < 0)  # h_o falls monotonically with W
