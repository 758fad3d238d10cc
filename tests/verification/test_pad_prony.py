"""Prony-series kernels of the pad skeleton (docs/theory.md, "Pad equations and boundary conditions"; docs/validation.md, "Pad")."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from porolube.errors import UserInputError
from porolube.pad.prony import (
    PronySeries,
    algorithmic_fraction,
    creep_compliance_fraction,
    instantaneous_moduli,
    update_coefficients,
)

REF = PronySeries(g=(0.152, 0.135, 0.310, 0.217), k=(0.152, 0.135, 0.310, 0.217), tau=(7.682, 0.238, 2.229, 5.617))


def test_reference_moduli():
    """docs/theory.md, "Reference parameters": G0, K0 from E0 = 15 MPa, ν0 = 0.3; long-time fraction 0.186, E∞ = 2.79 MPa."""
    G0, K0 = instantaneous_moduli(15e6, 0.3)
    assert G0 == pytest.approx(15e6 / 2.6, rel=1e-15)
    assert K0 == pytest.approx(15e6 / 1.2, rel=1e-15)
    assert REF.g_inf == pytest.approx(0.186, abs=1e-15)
    assert REF.shear_fraction(1e6) == pytest.approx(0.186, abs=1e-15)
    G_inf, K_inf = 0.186 * G0, 0.186 * K0
    assert 9 * K_inf * G_inf / (3 * K_inf + G_inf) == pytest.approx(2.79e6, rel=1e-12)


def test_recursion_second_order_for_smooth_strain():
    """h(t) = ∫ e^(−(t−s)/τ) ε̇ ds for ε = sin 3t: the exact-exponential recursion (linear
    strain per step) converges at order 2 (slope 2 ± 0.1) against adaptive quadrature."""
    tau, t_end = 0.4, 2.0
    exact = quad(lambda s: np.exp(-(t_end - s) / tau) * 3 * np.cos(3 * s), 0, t_end, epsabs=1e-14, limit=200)[0]
    errs = []
    ns = np.array([20, 40, 80, 160])
    for n in ns:
        dt = t_end / n
        a, b = update_coefficients([tau], dt)
        h, eps_old = 0.0, 0.0
        for i in range(1, n + 1):
            eps = np.sin(3 * i * dt)
            h = a[0] * h + b[0] * (eps - eps_old)
            eps_old = eps
        errs.append(abs(h - exact))
    slope = np.polyfit(np.log(1.0 / ns), np.log(errs), 1)[0]
    assert abs(slope - 2.0) < 0.1
    assert errs[-1] < 1e-4


def test_recursion_exact_for_piecewise_linear_strain():
    """Exact (to round-off) when the strain really is linear in each step, whatever dt/τ."""
    tau = 0.3
    times = np.array([0.0, 0.01, 0.5, 0.52, 3.0])
    strain = np.array([0.0, 1.0, 1.5, -0.2, 0.7])
    h = 0.0
    for n in range(1, times.size):
        a, b = update_coefficients([tau], times[n] - times[n - 1])
        h = a[0] * h + b[0] * (strain[n] - strain[n - 1])
    exact = sum(
        (strain[n] - strain[n - 1]) / (times[n] - times[n - 1])
        * tau * (np.exp(-(times[-1] - times[n]) / tau) - np.exp(-(times[-1] - times[n - 1]) / tau))
        for n in range(1, times.size)
    )
    assert h == pytest.approx(exact, rel=1e-13)


def test_update_limits():
    a, b = update_coefficients([1.0, 2.0], 0.0)
    assert np.all(a == 1.0) and np.all(b == 1.0)
    a, b = update_coefficients([1.0], 1e-12)
    assert b[0] == pytest.approx(1 - 0.5e-12, rel=1e-15)  # no cancellation for dt ≪ τ
    assert algorithmic_fraction(REF.g, REF.tau, 0.0) == 1.0
    assert algorithmic_fraction(REF.g, REF.tau, 1e9) == pytest.approx(0.186, abs=1e-8)


def test_creep_compliance_single_term_closed_form():
    """Standard linear solid: M0 J(t) = 1/w∞ − (1/w∞ − 1) e^(−t w∞/τ)."""
    w, tau = 0.6, 2.0
    t = np.linspace(0, 30, 31)
    expected = 1 / (1 - w) - (1 / (1 - w) - 1) * np.exp(-t * (1 - w) / tau)
    assert np.allclose(creep_compliance_fraction([w], [tau], t), expected, rtol=1e-13, atol=0)


def test_creep_compliance_is_inverse_of_relaxation():
    """Feeding the strain history ε(t) = J(t) (four-term reference series) through the Prony
    stress recursion returns a unit stress step, σ(t) = 1 within 1e-5 for 0 < t ≤ 60 s."""
    w, tau = np.asarray(REF.g), np.asarray(REF.tau)
    t = np.concatenate([[0.0], np.logspace(-4, np.log10(60.0), 3000)])
    J = creep_compliance_fraction(w, tau, t)
    assert J[0] == pytest.approx(1.0, abs=1e-13)
    assert creep_compliance_fraction(w, tau, 1e5) == pytest.approx(1 / REF.g_inf, rel=1e-12)
    h = np.full(w.size, J[0])  # the jump at t = 0+ enters every hereditary integral whole
    worst = abs((1 - w.sum()) * J[0] + w @ h - 1.0)
    for n in range(1, t.size):
        a, b = update_coefficients(tau, t[n] - t[n - 1])
        h = a * h + b * (J[n] - J[n - 1])
        worst = max(worst, abs((1 - w.sum()) * J[n] + w @ h - 1.0))
    assert worst < 1e-5  # measured 2.8e-6: the O(dt²) error of the linear-in-step recursion


def test_complex_modulus():
    """G*(ω)/G0: g∞ at ω → 0, 1 at ω → ∞; one term has loss g/2 at ωτ = 1."""
    assert REF.complex_shear_fraction(1e-9).real == pytest.approx(0.186, abs=1e-8)
    assert REF.complex_bulk_fraction(1e9).real == pytest.approx(1.0, abs=1e-8)
    one = PronySeries(g=(0.4,), k=(0.1,), tau=(2.0,))
    z = one.complex_shear_fraction(0.5)
    assert z.real == pytest.approx(0.6 + 0.2, abs=1e-15) and z.imag == pytest.approx(0.2, abs=1e-15)
    assert one.complex_bulk_fraction(0.5).imag == pytest.approx(0.05, abs=1e-15)


@pytest.mark.parametrize("kwargs", [
    dict(g=(0.6, 0.5), k=(0.1, 0.1), tau=(1.0, 2.0)),
    dict(g=(0.1,), k=(0.1,), tau=(-1.0,)),
    dict(g=(0.1,), k=(0.1, 0.2), tau=(1.0,)),
])
def test_bad_series_rejected(kwargs):
    with pytest.raises(UserInputError):
        PronySeries(**kwargs)


def test_material_from_case_record():
    """The case file's Pad record (docs/theory.md, "Reference parameters" defaults) gives the reference pad material."""
    from porolube.io.case import Pad
    from porolube.pad.records import PadMaterial

    mat = PadMaterial.from_case(Pad(kind="flexible", permeability=1e-14), viscosity=0.1)
    assert mat == PadMaterial.reference(permeability=1e-14)
    assert mat.shear_modulus * mat.prony.g_inf == pytest.approx(0.186 * 15e6 / 2.6, rel=1e-12)
    assert mat.mobility == pytest.approx(1e-13, rel=1e-15)
