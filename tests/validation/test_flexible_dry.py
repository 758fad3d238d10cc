"""The dry, compressible pad's creep overshoots (issue 5, "Configurations").

Source: the project's own independent calculation, restated in the issue: the slider
sinks, then rises back.  A chain of fractional Kelvin–Voigt elements with positive
stiffnesses has a monotone C(t), so it cannot represent that; the fit must say so with
its residual instead of forcing a curve through the data.
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.coupled.flexible import flexible_bearing
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.coupled.flexible_creep import flexible_creep
from porolube.pad.poroviscoelastic import PadMaterial
from porolube.rheology.fitting import fit_chain

L, H, TILT, MU, U, W = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02, 600.0


@pytest.fixture(scope="module")
def dry_creep():
    b = flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U,
                         material=PadMaterial.reference(0.0, saturated=False), nx=16, ny=5)
    steady = solve_flexible_steady(b, W)
    return flexible_creep(b, steady, 0.02 * W, time_tol=1e-3)


def test_dry_pad_overshoots(dry_creep):
    c = dry_creep
    assert c.success, c.message
    i_max = int(np.argmax(c.D))
    # the slider sinks to a maximum displacement at t ~ 1e-2 s, then rises back by more than half
    assert 1e-4 < c.t[i_max] < 1.0, c.t[i_max]
    assert c.D[-1] < 0.6 * c.D[i_max], (c.D[-1], c.D[i_max])
    # the mass and load balances still hold at every step
    # to solver tolerance: 1e-6 of the inlet flow, or the Newton tolerance of the steps so
    # short (Δt ≪ 1e-7 s, after a rejection) that round-off in the squeeze term floors it
    bound = np.maximum(1e-6, c.mass_tolerance)
    assert np.all(np.abs(c.mass_imbalance) <= bound), np.max(np.abs(c.mass_imbalance) / bound)
    assert np.max(np.abs(c.mass_imbalance[np.diff(c.t) >= 1e-7])) < 1e-6
    assert np.max(np.abs(c.load_imbalance)) < 1e-12


def test_a_chain_cannot_represent_the_overshoot_and_says_so(dry_creep):
    c = dry_creep
    fit = fit_chain(c.t, c.C, "auto")
    assert not fit.success
    assert fit.rms_residual > 0.02, fit.rms_residual  # well above the data's accuracy
    assert fit.message
