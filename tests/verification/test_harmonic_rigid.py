"""Verification of the direct impedance K*(ω) of rigid-pad bearings (issue 6).

* the complex per-ω solve equals K + iωB from the two real solves of
  :func:`linear_coefficients`, relative 1e-10, for all five rigid cases;
* rigid/nonporous against the plane inclined slider's closed forms: the errors of
  K' and B = K''/ω fall as O(Δx²) (log–log slope of error vs Δx in [1.8, 2.2] for
  nx = 40 … 320) and are below 0.1 % at the default nx = 80;
* the load-controlled pencil's only finite mode is −K/B (relative 1e-10), and the
  AAA poles of sC(iω) find it too (relative 1e-8);
* the inverted compliance L⁻¹[1/(sK*(s))] (Talbot, N = 24) agrees with the
  time-stepped creep at every sampled t > 1e-6 s within 1 % at ΔW/W = 2e-4 (the
  linear regime); at larger steps the departure grows ∝ ΔW (the secant stiffness
  of the nonlinear film), measured in docs/validation.md.
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.coupled.creep import creep
from porolube.coupled.harmonic import (
    harmonic_impedance,
    inverted_compliance,
    linearise_rigid,

    rigid_modes,
)
from porolube.coupled.linear import linear_coefficients
from porolube.coupled.rigid import rigid_bearing
from porolube.coupled.rigid import rigid_bearing_from_case
from porolube.coupled.steady import solve_steady
from porolube.errors import UserInputError
from porolube.film.closed_form import fixed_tilt_slider
from porolube.io.case import reference_case
from porolube.rheology.poles import rational_poles

RIGID_CASES = ["rigid_nonporous"] + [f"rigid_porous_k1e-{n}" for n in (16, 15, 14, 13)]
SMALL = 2e-4  # ΔW/W of the linear-regime creep comparison
CREEP_TOL = 1e-2  # issue 6: 1 % at every sampled time after 1e-6 s


@pytest.fixture(scope="module")
def states():
    out = {}
    for name in RIGID_CASES:
        case = reference_case(name)
        bearing = rigid_bearing_from_case(case)
        steady = solve_steady(bearing, case.operation.load)
        out[name] = (case, bearing, steady, linearise_rigid(bearing, steady))
    return out


@pytest.mark.parametrize("name", RIGID_CASES)
def test_complex_solve_is_kelvin_voigt(states, name):
    case, bearing, steady, system = states[name]
    lin = linear_coefficients(bearing, steady)
    result = harmonic_impedance(system)
    ref = lin.stiffness + 1j * result.omega * lin.damping
    assert np.max(np.abs(result.impedance / ref - 1.0)) <= 1e-10
    assert result.storage_positive and result.solves == result.omega.size
    assert result.spectra().damping == pytest.approx(np.full(result.omega.size, lin.damping), rel=1e-10)


def _wedge_errors(nx: int) -> tuple[float, float]:
    case = reference_case("rigid_nonporous")
    g, lub, op = case.geometry, case.lubricant, case.operation
    bearing = rigid_bearing(length=g.length, pad_height=g.pad_height, tilt=g.tilt,
                            viscosity=lub.viscosity, speed=op.speed, nx=nx)
    steady = solve_steady(bearing, op.load)
    omega = np.array([1e-2, 1.0, 1e2])
    k = harmonic_impedance(linearise_rigid(bearing, steady), omega).impedance
    ref = fixed_tilt_slider(op.load, g.tilt, g.length, lub.viscosity, op.speed)
    err_k = np.max(np.abs(k.real / ref.stiffness - 1.0))
    err_b = np.max(np.abs(k.imag / omega / ref.damping - 1.0))
    return float(err_k), float(err_b)


def test_rigid_nonporous_converges_to_the_wedge_closed_form():
    nx = np.array([40, 80, 160, 320])
    errs = np.array([_wedge_errors(int(n)) for n in nx])
    for col in range(2):
        slope = np.polyfit(np.log(1.0 / nx), np.log(errs[:, col]), 1)[0]
        assert 1.8 <= slope <= 2.2, (col, slope, errs[:, col])
    assert np.all(errs[1] <= 1e-3)  # nx = 80, the default mesh


@pytest.mark.parametrize("name", RIGID_CASES)
def test_modes(states, name):
    case, bearing, steady, system = states[name]
    k, b = system.coefficients()
    modes = rigid_modes(system)
    assert modes.size == 1
    assert modes[0].real == pytest.approx(-k / b, rel=1e-10) and abs(modes[0].imag) <= 1e-10 * k / b
    report = rational_poles(*_omega_k(system))
    assert report.nearest_mode.real == pytest.approx(-k / b, rel=1e-8)
    assert abs(report.nearest_mode.imag) <= 1e-8 * k / b
    assert report.unstable.size == 0 and report.approximation_error <= 1e-10


def _omega_k(system):
    r = harmonic_impedance(system)
    return r.omega, r.impedance


@pytest.mark.parametrize("name", RIGID_CASES)
def test_inverted_compliance_matches_creep(states, name):
    case, bearing, steady, system = states[name]
    n = case.numerics
    response = creep(bearing, steady, SMALL * case.operation.load, t_start=n.t_start,
                     time_tol=n.time_tolerance("rigid"), newton_tol=n.newton_tol)
    late = response.t > 1e-6
    C = inverted_compliance(system.impedance, response.t[late])
    err = np.max(np.abs(response.C[late] / C - 1.0))
    assert err <= CREEP_TOL
    assert err <= 1e-3  # measured ≤ 6.4e-4 for the five cases


def test_departure_at_larger_steps_is_nonlinearity(states):
    """The creep/inversion gap grows ∝ ΔW: the film's nonlinearity, not an error."""
    case, bearing, steady, system = states["rigid_nonporous"]
    n = case.numerics
    gaps = []
    for fraction in (2e-3, 2e-2):
        r = creep(bearing, steady, fraction * case.operation.load, t_start=n.t_start,
                  time_tol=n.time_tolerance("rigid"), newton_tol=n.newton_tol)
        C = inverted_compliance(system.impedance, r.t[-1:])
        gaps.append(abs(r.C[-1] / C[0] - 1.0))
    assert 8.0 <= gaps[1] / gaps[0] <= 12.0, gaps


def test_bad_frequencies_are_user_errors(states):
    system = states["rigid_nonporous"][3]
    for bad in ([0.0, 1.0], [-1.0], [], [[1.0, 2.0]]):
        with pytest.raises(UserInputError):
            harmonic_impedance(system, np.array(bad))
