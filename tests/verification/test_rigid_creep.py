"""Verification of the creep test of rigid pads (docs/theory.md, "Creep test", "Closed-form checks").

A rigid pad has no memory, so for a small load step the creep is exactly
Kelvin–Voigt with K = −dW/dh_o and τ = B/K from the linearisation.  Checked for
the five rigid reference cases (nonporous and k = 1e-16 … 1e-13 m²):

* at a small step (ΔW/W = 2e-4) a one-element fit gives |α − 1| ≤ 0.005 and K, τ
  within 0.5 % of the linear coefficients;
* at the reference step (ΔW/W = 2 %) the fitted K is the *secant* stiffness
  ΔW/(h_o(W) − h_o(W + ΔW)) of two steady solves, and its departure from the
  tangent K shrinks in proportion to ΔW (nonlinearity, not error);
* the time integration converges to the Kelvin–Voigt closed form as time_tol → 0.
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.coupled.creep import bdf2_truncation_error, creep
from porolube.coupled.linear import linear_coefficients
from porolube.coupled.rigid import rigid_bearing_from_case
from porolube.coupled.steady import solve_steady
from porolube.film.closed_form import fixed_tilt_slider
from porolube.io.case import reference_case
from porolube.rheology.fitting import fit_chain

RIGID_CASES = ["rigid_nonporous"] + [f"rigid_porous_k1e-{n}" for n in (16, 15, 14, 13)]
SMALL = 2e-4  # ΔW/W of the linear-regime check


@pytest.fixture(scope="module")
def states():
    """(case, bearing, steady, linear) for every rigid reference case at the default mesh."""
    out = {}
    for name in RIGID_CASES:
        case = reference_case(name)
        bearing = rigid_bearing_from_case(case)
        steady = solve_steady(bearing, case.operation.load)
        out[name] = (case, bearing, steady, linear_coefficients(bearing, steady))
    return out


def _creep(case, bearing, steady, fraction, **kw):
    n = case.numerics
    kw.setdefault("time_tol", n.time_tolerance("rigid"))
    return creep(bearing, steady, fraction * case.operation.load, t_start=n.t_start,
                 newton_tol=n.newton_tol, **kw)


def test_bdf2_error_estimate_is_exact_for_a_cubic():
    # y = t³: y‴ = 6, so LTE = Δt² (Δt + Δt_prev)(1 + ω)/(1 + 2ω) exactly
    t = np.array([0.0, 1.0, 3.0, 3.5])
    dt, dtp = 0.5, 2.0
    w = dt / dtp
    assert bdf2_truncation_error(t, t**3) == pytest.approx(dt**2 * (dt + dtp) * (1 + w) / (1 + 2 * w), rel=1e-12)
    # constant step: the classical BDF2 error constant 2/9 h³ y‴
    t = np.array([0.0, 1.0, 2.0, 3.0])
    assert bdf2_truncation_error(t, t**3 / 6) == pytest.approx(2.0 / 9.0, rel=1e-12)


def test_nonporous_linear_coefficients_match_closed_form(states):
    case, _, steady, lin = states["rigid_nonporous"]
    g = case.geometry
    ref = fixed_tilt_slider(case.operation.load, g.tilt, g.length, case.lubricant.viscosity, case.operation.speed)
    assert steady.h_o == pytest.approx(ref.h_o, rel=1e-3)
    assert lin.stiffness == pytest.approx(ref.stiffness, rel=1e-3)
    assert lin.damping == pytest.approx(ref.damping, rel=1e-3)
    assert lin.tau == pytest.approx(ref.tau, rel=1e-3)


@pytest.mark.parametrize("name", RIGID_CASES)
def test_small_step_creep_fits_kelvin_voigt_of_the_linear_coefficients(states, name):
    case, bearing, steady, lin = states[name]
    res = _creep(case, bearing, steady, SMALL)
    assert res.success and res.settled and res.C[0] == 0.0
    fit = fit_chain(res.t, res.C, 1)
    assert fit.success
    e = fit.chain.elements[0]
    assert abs(e.alpha - 1.0) <= 0.005
    assert e.K_f == pytest.approx(lin.stiffness, rel=5e-3)
    assert e.nu == pytest.approx(lin.tau, rel=5e-3)
    # and pointwise: C(t) is the Kelvin–Voigt compliance of (K, τ) to 1e-3 of C(∞)
    kv = -np.expm1(-res.t / lin.tau) / lin.stiffness
    assert np.max(np.abs(res.C - kv)) <= 1e-3 / lin.stiffness


@pytest.mark.parametrize("name", ["rigid_nonporous", "rigid_porous_k1e-13"])
def test_reference_step_departure_is_nonlinearity_proportional_to_the_step(states, name):
    case, bearing, steady, lin = states[name]
    W = case.operation.load
    departures = []
    for fraction in (0.02, 0.01):
        res = _creep(case, bearing, steady, fraction)
        fit = fit_chain(res.t, res.C, 1)
        K_fit = fit.chain.elements[0].K_f
        # the long-time displacement is the steady-state difference: the secant stiffness
        h_after = solve_steady(bearing, W * (1 + fraction)).h_o
        K_secant = fraction * W / (steady.h_o - h_after)
        assert res.D[-1] == pytest.approx(steady.h_o - h_after, rel=1e-4)
        assert K_fit == pytest.approx(K_secant, rel=1e-3)
        departures.append(K_fit / lin.stiffness - 1.0)
    # measured at 2 %: +1.35 % (nonporous), +0.95 % (k = 1e-13); halves with the step
    assert 0.005 < departures[0] < 0.02
    assert departures[0] / departures[1] == pytest.approx(2.0, rel=0.05)


def test_time_integration_converges_to_kelvin_voigt(states):
    case, bearing, steady, lin = states["rigid_nonporous"]
    errors = []
    for tol in (1e-3, 1e-4, 1e-5):
        res = _creep(case, bearing, steady, SMALL, time_tol=tol)
        kv = -np.expm1(-res.t / lin.tau) / lin.stiffness
        errors.append(np.max(np.abs(res.C - kv)) * lin.stiffness)
    # the floor near 1e-4 is the remaining nonlinearity at ΔW/W = 2e-4
    assert errors[0] > errors[1] > errors[2]
    assert errors[2] < 3e-4
