"""Verification of the fixed-Talbot inverse Laplace transform (rheology/laplace.py).

Known pairs, tolerance 1e-8 relative at every t ∈ [1e-7, 1e3] (101 log-spaced
times), at the default N = 24 nodes:

* 1/(s(1 + τs)) ↔ 1 − e^(−t/τ) for τ = 1e-3, 1, 10 s (reference −expm1);
* s^(α−1)/(s^α + 1) ↔ E_α(−t^α): α = 1/2 against erfcx(√t) (closed form),
  α = 0.3, 0.8, 0.95 against pymittagleffler (itself verified to 1e-12);
* a fractional chain's 1/(sK*(s)) ↔ its C(t) (the model record's two views);
* convergence: the error falls geometrically in N at Weideman's rate e^(−1.358 N)
  (fitted slope of ln error vs N within [−1.45, −1.2] for N = 10 … 22).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.special import erfcx

from porolube.errors import UserInputError
from porolube.rheology import Chain, FractionalKelvinVoigt, mittag_leffler
from porolube.rheology.laplace import compliance_from_impedance, invert_laplace, talbot_rule

T = np.logspace(-7, 3, 101)
TOL = 1e-8


def _max_rel(f, ref):
    return float(np.max(np.abs(f / ref - 1.0)))


@pytest.mark.parametrize("tau", [1e-3, 1.0, 10.0])
def test_kelvin_voigt_pair(tau):
    f = invert_laplace(lambda s: 1.0 / (s * (1.0 + tau * s)), T)
    err = _max_rel(f, -np.expm1(-T / tau))
    assert err <= TOL
    assert err <= 1e-11  # measured 2.2e-12 at N = 24


def test_mittag_leffler_half_closed_form():
    f = invert_laplace(lambda s: s**-0.5 / (s**0.5 + 1.0), T)
    assert _max_rel(f, erfcx(np.sqrt(T))) <= TOL


@pytest.mark.parametrize("alpha", [0.3, 0.8, 0.95])
def test_mittag_leffler_pair(alpha):
    f = invert_laplace(lambda s: s ** (alpha - 1.0) / (s**alpha + 1.0), T)
    assert _max_rel(f, mittag_leffler(-(T**alpha), alpha)) <= TOL


def test_chain_compliance_from_impedance():
    chain = Chain([FractionalKelvinVoigt(2e7, 1e-4, 0.9), FractionalKelvinVoigt(5e6, 30.0, 0.6)])
    # K*(s) = 1/(s C(s)) continued off the imaginary axis
    C = compliance_from_impedance(lambda s: 1.0 / chain.s_compliance(s), T)
    assert _max_rel(C, chain.compliance(T)) <= TOL


def test_geometric_convergence_rate():
    tau = 1.0
    ref = -np.expm1(-T / tau)
    n = np.arange(10, 24, 2)
    err = [_max_rel(invert_laplace(lambda s: 1.0 / (s * (1.0 + tau * s)), T, int(k)), ref) for k in n]
    slope = np.polyfit(n, np.log(err), 1)[0]
    assert -1.45 <= slope <= -1.2, slope


def test_rule_shape_and_conjugate_half():
    rule = talbot_rule([1e-3, 1.0], 24)
    assert rule.s.shape == (2, 12) and np.all(rule.s.imag > 0)
    # f ≡ 1 ↔ F = 1/s
    assert np.allclose(rule.apply(1.0 / rule.s), 1.0, rtol=1e-12, atol=0)


@pytest.mark.parametrize("bad", [dict(t=[0.0]), dict(t=[-1.0]), dict(t=[1.0], n_nodes=7), dict(t=[1.0], n_nodes=2)])
def test_bad_input_is_a_user_error(bad):
    with pytest.raises(UserInputError):
        talbot_rule(**bad)
