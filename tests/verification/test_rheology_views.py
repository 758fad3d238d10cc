"""Every view of a spring-pot network or chain against closed forms and independent calculations.

* classical limits in closed form: spring-pot, Maxwell, Kelvin–Voigt, standard linear solid,
  and the fractional Kelvin–Voigt solid against the package's own element (Mittag-Leffler);
* every family: the Mittag-Leffler closed forms against the Talbot inverse of G*(s) (and of
  their integrals), and against a direct numerical Laplace transform of G(t) and J(t) —
  ∫ e^(−st) G(t) dt = G*(s)/s, ∫ e^(−st) J(t) dt = 1/(s G*(s)) — by quadrature;
* the interconversion identity ∫₀ᵗ G(t − u) J(u) du = t;
* the chain's J(t) terms against Chain.compliance, its G(t) against the standard linear solid;
* Jacobians (exact or through the Talbot rule) against central differences, every kind;
* Boltzmann superposition of a ramp and hold against the ramp's closed form, both routes.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate
from scipy.special import gamma

from porolube.errors import UserInputError
from porolube.rheology.candidates import CHAIN_FORMS, chain_spec, family_spec
from porolube.rheology.material_fit import Dataset, _Objective
from porolube.rheology.models import Chain, FractionalKelvinVoigt
from porolube.rheology.observations import Observation
from porolube.rheology.springpots import FAMILIES, Network, Springpot, build
from porolube.rheology.views import invert

T = np.logspace(-3, 3, 37)


def values_for(spec) -> dict:
    """Parameter values every family and chain accepts (orders apart, moduli of several sizes)."""
    out = {}
    for i, (p, kind) in enumerate(zip(spec.parameters, spec.kinds)):
        out[p] = {"order": 0.55 + 0.1 * (i % 3), "modulus": 1e3 * (1 + i), "viscosity": 2e3 * (1 + i),
                  "quasi": 1.5e3 * (1 + i), "time": 0.3 * 10 ** (i % 3), "compliance": 1e-4}[kind]
    for name, value in (("alpha_1", 0.7), ("alpha_2", 0.9)):
        if name in out:
            out[name] = value
    return out


def family(name: str) -> Network:
    return family_spec(name).build(values_for(family_spec(name)))


# --------------------------------------------------------------------------- classical limits
def test_springpot_maxwell_kelvin_voigt_and_sls_closed_forms():
    c, a = 2.5e3, 0.4
    sp = build("springpot", {"V": c, "alpha": a})
    np.testing.assert_allclose(sp.relaxation(T), c * T**-a / gamma(1 - a), rtol=1e-13)
    np.testing.assert_allclose(sp.creep(T), T**a / (c * gamma(1 + a)), rtol=1e-13)
    G, eta = 3e3, 6e3
    mx = build("maxwell", {"G": G, "eta": eta})
    np.testing.assert_allclose(mx.relaxation(T), G * np.exp(-T * G / eta), rtol=1e-12, atol=1e-300)
    np.testing.assert_allclose(mx.creep(T), 1 / G + T / eta, rtol=1e-13)
    kv = build("kelvin_voigt", {"G": G, "eta": eta})
    np.testing.assert_allclose(kv.creep(T), -np.expm1(-T * G / eta) / G, rtol=1e-12)
    np.testing.assert_allclose(kv.relaxation(T), G, rtol=1e-13)  # the dashpot is an impulse at t = 0
    Ge = 1e3
    sls = build("standard_linear_solid", {"G_e": Ge, "G": G, "eta": eta})
    tau_c = eta * (Ge + G) / (Ge * G)
    np.testing.assert_allclose(sls.relaxation(T), Ge + G * np.exp(-T * G / eta), rtol=1e-12)
    np.testing.assert_allclose(sls.creep(T), 1 / Ge - (1 / Ge - 1 / (Ge + G)) * np.exp(-T / tau_c), rtol=1e-12)
    assert sls.static_stiffness == Ge and mx.static_stiffness == 0.0 and mx.has_flow


def test_fractional_kelvin_voigt_solid_is_the_package_element():
    G, V, a = 2e3, 5e2, 0.6
    net = build("fractional_kelvin_voigt_solid", {"G": G, "V": V, "alpha": a})
    element = FractionalKelvinVoigt(G, (V / G) ** (1 / a), a)
    np.testing.assert_allclose(net.creep(T), element.compliance(T), rtol=1e-12)
    w = np.logspace(-3, 3, 25)
    np.testing.assert_allclose(net.impedance(w), element.impedance(w), rtol=1e-13)


@pytest.mark.parametrize("name", list(FAMILIES))
def test_frequency_response_is_the_modulus_on_the_imaginary_axis(name):
    m = family(name)
    w = np.logspace(-4, 4, 41)
    np.testing.assert_allclose(m.impedance(w), m.modulus_s(1j * w), rtol=1e-13)
    np.testing.assert_allclose(m.s_compliance(1j * w), 1 / m.modulus_s(1j * w), rtol=1e-13)


# --------------------------------------------------------------------------- closed forms and Talbot
@pytest.mark.parametrize("name", list(FAMILIES))
def test_closed_forms_agree_with_the_talbot_inverse(name):
    m = family(name)
    for k in (0, 1, 2):
        talbot_G = invert(lambda s: m.modulus_s(s) / s ** (1 + k), T)
        talbot_J = invert(lambda s: 1 / (s ** (1 + k) * m.modulus_s(s)), T)
        for view, talbot, exact in ((m.relaxation_integral, talbot_G, m.exact_relaxation),
                                    (m.creep_integral, talbot_J, m.exact_creep)):
            got = view(T, k)
            # the Talbot rule's error: measured at most 3.3e-9 of the function's largest value here
            np.testing.assert_allclose(got, talbot, rtol=3e-9, atol=1e-9 * np.max(np.abs(talbot)))
    assert m.exact_relaxation  # every family's G(t) is a sum of Mittag-Leffler terms
    if name in ("standard_linear_solid", "fractional_maxwell", "fractional_kelvin_voigt", "fractional_zener_solid",
                "fractional_zener_liquid_dashpot"):
        assert m.exact_creep
    if name in ("fractional_zener_liquid", "fractional_zener_spring"):
        assert not m.exact_creep  # three different orders in 1/(s G*): the Talbot rule


def _laplace(f, s: float) -> float:
    """∫₀^∞ e^(−st) f(t) dt by quadrature in u = ln t (f of at most power-law growth)."""
    def g(u):
        return math.exp(u - s * math.exp(u)) * float(f(np.array([math.exp(u)]))[0])

    # from t = e^-80: a spring-pot's t^(-a) near 0 leaves e^(-80(1-a)) out
    pieces = ((-80.0, -10.0), (-10.0, 0.0), (0.0, math.log(80.0 / s)))
    return sum(integrate.quad(g, a, b, limit=200, epsabs=0, epsrel=1e-11)[0] for a, b in pieces)


@pytest.mark.parametrize("name", ["springpot", "standard_linear_solid", "fractional_maxwell_gel",
                                  "fractional_maxwell", "fractional_kelvin_voigt", "fractional_zener_solid",
                                  "fractional_zener_liquid", "fractional_zener"])
def test_views_have_the_laplace_transforms_of_the_modulus(name):
    """An independent check of the time views (closed or Talbot): their transforms by quadrature."""
    m = family(name)
    for s in (0.3, 3.0):
        G_star = float(m.modulus_s(np.array([s + 0j]))[0].real)
        assert _laplace(m.relaxation, s) == pytest.approx(G_star / s, rel=1e-7)
        assert _laplace(m.creep, s) == pytest.approx(1.0 / (s * G_star), rel=1e-7)


@pytest.mark.parametrize("name", ["standard_linear_solid", "fractional_zener_solid", "fractional_maxwell_gel"])
def test_interconversion_identity(name):
    """∫₀ᵗ G(t − u) J(u) du = t (s² G̃ J̃ = 1), by quadrature, at three times."""
    m = family(name)
    for t in (0.05, 1.0, 20.0):
        value, _ = integrate.quad(lambda u: float(m.relaxation(np.array([t - u]))[0] * m.creep(np.array([u]))[0]),
                                  0.0, t, limit=400, epsrel=1e-11, points=[t * 1e-6, t * (1 - 1e-6)])
        assert value == pytest.approx(t, rel=1e-7)


def test_a_chain_has_the_same_views():
    chain = Chain([FractionalKelvinVoigt(2e5, 1e-2, 0.7), FractionalKelvinVoigt(1e5, 30.0, 0.9)], C0=1e-6, eta=1e8)
    np.testing.assert_allclose(chain.creep(T), chain.compliance(T), rtol=2e-14)
    np.testing.assert_allclose(chain.creep_integral(T, 1), invert(lambda s: 1 / (s * s * chain.modulus_s(s)), T),
                               rtol=1e-9)
    # one classical element and a series spring: the standard linear solid in its Kelvin form
    K, tau, C0 = 2e3, 0.5, 1e-3
    sls = Chain([FractionalKelvinVoigt(K, tau, 1.0)], C0=C0)
    G0, Ginf = 1 / C0, 1 / (C0 + 1 / K)
    tau_r = tau * K * C0 / (1 + K * C0)  # η/(E₁ + E₂) with E₁ = 1/C₀, E₂ = K, η = Kτ
    np.testing.assert_allclose(sls.relaxation(T), Ginf + (G0 - Ginf) * np.exp(-T / tau_r), rtol=1e-9)


def test_a_springpot_refuses_bad_values():
    with pytest.raises(UserInputError):
        Springpot(-1.0, 0.5)
    with pytest.raises(UserInputError):
        Springpot(1.0, 1.5)
    with pytest.raises(UserInputError):
        build("fractional_maxwell", {"V": 1.0, "alpha": 0.5})
    with pytest.raises(UserInputError):
        build("burgers", {})


# --------------------------------------------------------------------------- Jacobians
def _central(f, x):
    cols = []
    for j in range(x.size):
        h = 1e-6 * max(1.0, abs(x[j]))
        a, b = x.copy(), x.copy()
        a[j] += h
        b[j] -= h
        cols.append((f(a) - f(b)) / (2 * h))
    return np.column_stack(cols)


SPECS = [family_spec(n) for n in FAMILIES] + [chain_spec(f, n) for n in (1, 2) for f in CHAIN_FORMS]


@pytest.mark.parametrize("spec", SPECS, ids=[s.label for s in SPECS])
def test_jacobians_agree_with_central_differences(spec):
    vals = values_for(spec)
    m, x = spec.build(vals), spec.to_x(vals)
    # to 10 s: the Talbot rule's absolute error (~1e-9 of the scale) is no relative error there,
    # whereas a Maxwell relaxation at t = 25 tau has fallen to 1e-11 of its scale
    t = np.logspace(-2, 1, 30)
    tt = np.linspace(0, 20, 120)
    tn = np.concatenate([[0], np.logspace(-2, np.log10(20), 300)])
    observations = (Observation("relaxation", t, m.relaxation(t) * 1.1), Observation("creep", t, m.creep(t) * 1.1),
                    Observation("creep", t, m.creep(t) * 1.1, ramp_s=0.5), Observation("oscillation", t, np.ones(60)),
                    Observation("history", tt, np.ones(tt.size), control="strain",
                                input=np.minimum(tt / 0.5, 1) * 0.01),
                    Observation("history", tn, np.ones(tn.size), control="stress",
                                input=np.minimum(tn / 0.5, 1) * 10 + 1))
    for obs in observations:
        f = _Objective(spec, [Dataset(obs)], x, np.ones(x.size, bool))
        J, Jn = f.jac(x), _central(f, x)
        assert np.max(np.abs(J - Jn)) <= 2e-6 * np.max(np.abs(J)), obs.kind


# --------------------------------------------------------------------------- Boltzmann superposition
@pytest.mark.parametrize("route", ["uniform", "interpolated"])
def test_a_ramp_and_hold_history_is_the_ramp_closed_form(route):
    """Strain (and stress) ramped to a hold over 0.5 s: the history's response equals
    ε₀ (G⁽⁻¹⁾(t) − G⁽⁻¹⁾(t − 0.5))/0.5 (and its creep analogue); measured 4e-16 (exact
    route) and 1.2e-5 (lags interpolated in ln τ, 40 per decade: the hold's response is a
    difference of two integrals 40 times larger)."""
    m = build("fractional_zener_solid", {"G_e": 1e3, "G": 2e3, "V": 5e2, "alpha": 0.5})
    if route == "uniform":
        t = np.linspace(0.0, 20.0, 201)  # 0.5 s is a sample
        tol = 1e-12
    else:
        t = np.unique(np.concatenate([[0.0, 0.5], np.logspace(-3, np.log10(20.0), 500)]))
        tol = 3e-5
    ramp = np.minimum(t / 0.5, 1.0)
    for control, scale, kind in (("strain", 0.01, "relaxation"), ("stress", 10.0, "creep")):
        history = Observation("history", t, np.zeros(t.size), control=control, input=scale * ramp).predict(m)
        closed = scale * Observation(kind, t, np.zeros(t.size), ramp_s=0.5).predict(m)
        k = t > 0
        np.testing.assert_allclose(history[k], closed[k], rtol=tol)
