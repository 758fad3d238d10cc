"""A saturated porous pad whose creep falls after a peak is a result, not an error (issue 10, item 4).

Source: the issue's independent Taylor–Hood calculation (two meshes, backward Euler and
BDF2): at E0 = 15 MPa, k = 1e-16 m², W = 1200 N/m the creep compliance "falls 19.0 % after
a peak near 90 s".  The mechanism, the mesh and time-step study and the tolerances below
are in docs/validation.md, "Non-monotone creep of saturated porous pads"
(``benchmarks/nonmonotone_creep.py``).

On the coarse 20 × 6 mesh used here (the whole run takes 10 s of CPU) the dip is 19.05 %.
time_tol = 1e-2, 1e-3, 1e-4 give 19.04, 19.05, 19.05 % on this mesh, and the finer meshes
19.52 % (40 × 12), 19.34 % (80 × 24) and 19.12 % (160 × 48): all within 0.5 percentage points
of the 20 × 6 value, which is the tolerance asserted.
"""
from __future__ import annotations

import numpy as np
import pytest

import porolube
from porolube.io.case import apply_overrides, reference_case

#: the issue's second operating point on the coarse mesh of this test
OVERRIDES = ['pad.youngs_modulus="15 MPa"', 'operation.load="1200 N/m"', "numerics.nx=20", "numerics.ny=6"]
#: (C_peak − C_min)/C_peak on 20 × 6 at the flexible default time_tol (study: 19.05 %)
DIP_20X6 = 0.1905
#: its tolerance: time_tol 1e-2 … 1e-4 moves it by 0.01 points, meshes up to 160 × 48 by ≤ 0.47
DIP_TOL = 0.005


@pytest.fixture(scope="module")
def result():
    case = apply_overrides(reference_case("flexible_porous_k1e-16"), OVERRIDES)
    return porolube.run(case, ("creep",))


def _peak_and_dip(t, C):
    i = int(np.argmax(C))
    j = i + int(np.argmin(C[i:]))
    return i, j, (C[i] - C[j]) / C[i]


def test_the_run_is_partial_with_the_fit_refused_as_a_check(result):
    assert result.status == "partial"
    assert result.failure.step == "fit" and result.failure.kind == "check"
    assert result.exit_status == 1
    assert result.fit is not None and not result.fit.success
    # a chain of positive stiffnesses only rises: its best fit misses the data by several %
    assert result.fit.rms_residual > 0.02, result.fit.rms_residual
    record = result.to_dict()
    assert record["status"] == "partial"
    assert record["failed_step"]["kind"] == "check" and record["failed_step"]["step"] == "fit"
    assert record["spectra_route"] == "direct impedance"


def test_the_creep_curve_is_kept_with_its_dip(result):
    c = result.creep
    assert c.success and c.settled, c.message
    i, j, dip = _peak_and_dip(c.t, c.C)
    assert dip == pytest.approx(DIP_20X6, abs=DIP_TOL)
    assert 40.0 < c.t[i] < 200.0, c.t[i]  # the issue: a peak near 90 s (81 s on this mesh)
    # it falls to the end (the minimum is the settled value, as in the case)
    assert c.C[-1] == pytest.approx(c.C[j], rel=1e-3)
    # the settled value is the independent steady-state one: two steady solves at W and W + ΔW
    model = result.model
    after = model.steady(result.steady.load + c.delta_W)
    assert c.C[-1] == pytest.approx((result.steady.h_o - after.h_o) / c.delta_W, rel=1e-3)
    # the balances hold through the dip as everywhere else
    assert np.max(np.abs(c.load_imbalance)) < 1e-12


def test_storage_loss_and_damping_come_from_the_direct_impedance(result):
    assert result.spectra_route == "direct impedance"
    sp, direct = result.spectra, result.harmonic.direct
    assert np.array_equal(sp.omega, direct.omega)
    assert np.all(sp.storage > 0), sp.storage.min()
    assert np.all(np.isfinite(sp.loss)) and np.all(np.isfinite(sp.damping))
    assert result.harmonic.stable
    # the linear response, inverted from K*(s), follows the creep through its peak and dip: the
    # 2.2 % left (80 times after 1e-6 s) is the nonlinearity of the 2 % load step
    assert result.harmonic.creep_deviation < 0.03, result.harmonic.creep_deviation


def test_the_impedance_tends_to_the_steady_state_slope(result):
    # K*(iω) → K = −dW/dh_o of the steady state, with an O(ω) error (study: 2.8e-7 at 1e-9 rad/s)
    model, steady = result.model, result.steady
    system = model.linearise(steady)
    K = result.linear.stiffness
    k = system.impedance(1j * np.array([1e-9, 1e-8]))
    assert k[0].real > 0
    assert abs(k[0] / K - 1) < 1e-5
    assert abs(k[1] / K - 1) == pytest.approx(10 * abs(k[0] / K - 1), rel=0.05)  # ∝ ω
    # the slope itself against a central difference of two steady solves
    W, eps = steady.load, 1e-4
    K_fd = -2 * eps * W / (model.steady(W * (1 + eps)).h_o - model.steady(W * (1 - eps)).h_o)
    assert K_fd == pytest.approx(K, rel=1e-6)


def test_negative_low_frequency_damping_is_the_overshoot_of_the_creep(result):
    # K*(iω) = K + iωB_0 + O(ω²) and ∫(C(∞) − C(t)) dt = B_0/K²: a creep that stays above its
    # final value makes B_0 negative, which no positive chain can (every element has K″ > 0)
    # (docs/validation.md: on this mesh the creep's integral is 7.8 % above B_0 at the 2 % step and
    # time_tol 1e-3, 5.3 % at ΔW = 2e-4 W, 1.7 % at ΔW = 2e-4 W and time_tol 1e-4: it converges to B_0)
    c = result.creep
    K = result.linear.stiffness
    k = result.model.linearise(result.steady).impedance(1j * np.array([1e-9]))[0]
    B0 = k.imag / 1e-9
    excess = float(np.trapezoid(c.C[-1] - c.C, c.t))
    assert B0 < 0 and excess < 0
    assert K**2 * excess == pytest.approx(B0, rel=0.1)
    # on the band porolube reports, the loss is negative below a few mrad/s and positive above
    loss, omega = result.spectra.loss, result.spectra.omega
    assert loss[0] < 0 < loss[-1]
