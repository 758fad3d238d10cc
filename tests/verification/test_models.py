"""Verification of the fractional Kelvin–Voigt element and chain (docs/theory.md, "Fractional Kelvin–Voigt models", "Closed-form checks").

* closed forms: α = 1 gives (1 − e^(−t/τ))/K, α = 1/2 gives (1 − erfcx(√(t/ν)))/K;
* the Laplace pair: a quadrature of ∫₀^∞ C(t) e^(−st) dt (log-transformed time)
  times s equals ``s_compliance(s)``, for real and complex s;
* the correspondence principle: ``impedance(ω)`` = 1/``s_compliance(iω)``;
* K* limits: ω → 0 gives the static series stiffness with the O(ω^α_min)
  approach; K', K'' grow without bound as ω^α_min; K' > 0, K'' > 0.
"""
from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import erfcx

from porolube.errors import UserInputError
from porolube.rheology import Chain, FractionalKelvinVoigt, KelvinVoigt, mittag_leffler

T = np.concatenate([[0.0], np.logspace(-8, 4, 121)])

CHAIN = Chain(
    [
        FractionalKelvinVoigt(2e7, 1e-3, 1.0),
        FractionalKelvinVoigt(5e6, 3.0, 0.7),
        FractionalKelvinVoigt(1e7, 0.05, 0.5),
    ]
)
MODELS = {
    "alpha=1": FractionalKelvinVoigt(2e7, 1e-3, 1.0),
    "alpha=0.7": FractionalKelvinVoigt(5e6, 3.0, 0.7),
    "alpha=0.5": FractionalKelvinVoigt(1e7, 0.05, 0.5),
    "chain(1,0.7,0.5)": CHAIN,
}
LAPLACE_TOL = 1e-10  # measured ≤ 1.4e-13 (α = 0.7 at |s| = 1e3)


def _elements(model):
    return model.elements if isinstance(model, Chain) else (model,)


# ---------------------------------------------------------------- closed forms


def test_alpha_one_is_classical_kelvin_voigt():
    K, tau = 3.2e6, 0.25
    model = KelvinVoigt(K, tau)
    exact = -np.expm1(-T / tau) / K
    np.testing.assert_allclose(model.compliance(T), exact, rtol=1e-15, atol=0)
    # the α = 1 shortcut agrees with the general Mittag-Leffler path
    via_ml = (1.0 - mittag_leffler(-T / tau, 1.0)) / K
    np.testing.assert_allclose(model.compliance(T), via_ml, rtol=0, atol=1e-15 / K)
    assert model.static_stiffness == K
    omega = np.logspace(-3, 5, 33)
    np.testing.assert_allclose(model.storage(omega), K, rtol=1e-15)
    np.testing.assert_allclose(model.damping(omega), K * tau, rtol=1e-14)  # the dashpot B
    np.testing.assert_allclose(model.loss_tangent(omega), omega * tau, rtol=1e-14)


def test_alpha_half_is_erfcx():
    """C = (1 − exp(y²) erfc(y))/K, y = √(t/ν); relative 1e-12 down to t/ν = 2.5e-8.

    The closed form itself cancels at small y, so the reference is evaluated in
    mpmath at 30 digits; scipy's erfcx is the check where nothing cancels.
    """
    K, nu = 7.5e6, 0.4
    model = FractionalKelvinVoigt(K, nu, 0.5)
    got = model.compliance(T)
    with mp.workdps(30):
        exact = np.array([float((1 - mp.exp(y * y) * mp.erfc(y)) / K) for y in map(mp.sqrt, T / nu)])
    np.testing.assert_allclose(got, exact, rtol=1e-12, atol=0)
    settled = T / nu >= 1.0
    np.testing.assert_allclose(got[settled], (1.0 - erfcx(np.sqrt(T[settled] / nu))) / K, rtol=1e-14)


@pytest.mark.parametrize("alpha", [0.05, 0.3, 0.7, 0.9, 0.999])
def test_small_time_relative_accuracy(alpha):
    """C(t) keeps 1e-12 relative accuracy as t → 0 (no 1 − E_α cancellation).

    Reference: (1/K) Σ_{k≥1} (−1)^(k+1) x^k / Γ(αk + 1), x = (t/ν)^α, in mpmath.
    """
    K, nu = 2e6, 1.0
    x = np.logspace(-12, 0.5, 26)
    t = nu * x ** (1.0 / alpha)
    keep = t > 0  # α = 0.05 sends the smallest x below the double range of t
    with mp.workdps(40):
        a = mp.mpf(alpha)
        exact = np.array(
            [float(-mp.nsum(lambda k: (-mp.mpf(xi)) ** k * mp.rgamma(a * k + 1), [1, mp.inf]) / K) for xi in x[keep]]
        )
    got = FractionalKelvinVoigt(K, nu, alpha).compliance(t[keep])
    # x is recomputed from t in double, so allow its rounding: dC/C ≈ dx/x ≲ 4 eps
    assert np.max(np.abs(got / exact - 1)) <= 1e-12


def test_alpha_continuity_at_one():
    """α → 1: the Mittag-Leffler path joins the exponential shortcut smoothly."""
    K, nu = 1e7, 1.0
    c1 = FractionalKelvinVoigt(K, nu, 1.0).compliance(T)
    c_near = FractionalKelvinVoigt(K, nu, 1.0 - 1e-9).compliance(T)
    # |∂C/∂α| ≤ C∞·max|ln(t/ν)| e^(−t/ν)·(t/ν) ≲ 3/K over this range
    assert np.max(np.abs(c_near - c1)) * K <= 3e-9


def test_chain_adds_compliances():
    total = sum(e.compliance(T) for e in CHAIN.elements)
    np.testing.assert_array_equal(CHAIN.compliance(T), total)
    assert CHAIN.static_stiffness == pytest.approx(1.0 / (1 / 2e7 + 1 / 5e6 + 1 / 1e7), rel=1e-15)
    np.testing.assert_allclose(CHAIN.compliance(np.array([1e12])), 1 / CHAIN.static_stiffness, rtol=1e-4)


# ------------------------------------------------------------- Laplace pair


def _laplace_numeric(model, s: complex) -> complex:
    """∫₀^∞ C(t) e^(−st) dt by adaptive quadrature in u = ln t, split at the time scales."""
    nus = [e.nu for e in _elements(model)]
    t_lo = 1e-14 * min(1.0 / abs(s), min(nus))  # neglected part ~ (1e-14)^(1+α) relative
    t_hi = 80.0 / s.real  # e^(−80) ≈ 2e-35
    inner = sorted({1.0 / abs(s), *[n for n in nus if t_lo < n < t_hi]})
    edges = np.log([t_lo, *inner, t_hi])

    def integrand(u: float) -> complex:
        t = np.exp(u)
        return complex(model.compliance(t)) * t * np.exp(-s * t)

    # an absolute floor far below |C̄(s)| ~ C(∞)/|s| keeps near-empty segments from
    # chasing a relative tolerance on nothing
    floor = 1e-14 / (model.static_stiffness * abs(s))
    total = 0j
    for a, b in zip(edges[:-1], edges[1:]):
        total += quad(integrand, a, b, epsabs=floor, epsrel=1e-12, limit=200, complex_func=True)[0]
    return total


S_VALUES = [1e-2, 1.0, 30.0, 1e3, 2.0 * np.exp(0.25j * np.pi), 50.0 * np.exp(-1j * np.pi / 3),
            1e3 * np.exp(0.4j * np.pi)]


@pytest.mark.parametrize("name", list(MODELS))
def test_laplace_pair(name):
    model = MODELS[name]
    errs = [abs(s * _laplace_numeric(model, complex(s)) / model.s_compliance(s) - 1) for s in S_VALUES]
    assert max(errs) <= LAPLACE_TOL, errs


@pytest.mark.parametrize("name", list(MODELS))
def test_correspondence_principle(name):
    model = MODELS[name]
    omega = np.logspace(-6, 8, 57)
    k = model.impedance(omega)
    np.testing.assert_allclose(k, 1.0 / model.s_compliance(1j * omega), rtol=1e-14)
    np.testing.assert_allclose(model.storage(omega), k.real, rtol=0)
    np.testing.assert_allclose(model.loss(omega), k.imag, rtol=0)
    np.testing.assert_allclose(model.damping(omega), k.imag / omega, rtol=1e-15)
    np.testing.assert_allclose(model.loss_tangent(omega), k.imag / k.real, rtol=1e-15)


def test_single_element_impedance_closed_form():
    K, nu, a = 4e6, 0.2, 0.63
    omega = np.logspace(-4, 6, 41)
    x = (omega * nu) ** a
    model = FractionalKelvinVoigt(K, nu, a)
    np.testing.assert_allclose(model.storage(omega), K * (1 + x * np.cos(a * np.pi / 2)), rtol=1e-14)
    np.testing.assert_allclose(model.loss(omega), K * x * np.sin(a * np.pi / 2), rtol=1e-14)


# ------------------------------------------------------------------ K* limits


def _slope(x, y):
    return np.polyfit(np.log(x), np.log(y), 1)[0]


def test_low_frequency_limit_single_element():
    """|K*/K_f − 1| = (ων)^α exactly, so slope α and 1e-6 at small ω."""
    model = FractionalKelvinVoigt(4e6, 0.2, 0.63)
    omega = np.logspace(-14, -11, 7)
    dev = np.abs(model.impedance(omega) / model.static_stiffness - 1)
    np.testing.assert_allclose(dev, (omega * 0.2) ** 0.63, rtol=1e-6)
    assert abs(_slope(omega, dev) - 0.63) <= 1e-6
    assert dev[0] <= 1e-6


def test_low_frequency_limit_chain():
    """K*(ω)/K_s − 1 → K_s Σ (iων_n)^α_n / K_n, led by α_min = 0.5."""
    ks = CHAIN.static_stiffness
    omega = np.logspace(-16, -12, 9)
    dev = CHAIN.impedance(omega) / ks - 1
    first_order = ks * sum((1j * omega * e.nu) ** e.alpha / e.K_f for e in CHAIN.elements)
    # the next term is O(|first order|) ≲ 7e-8 relative; at ω = 1e-16 the deviation itself
    # (7e-10) is resolved only to eps/7e-10 ≈ 3e-7: measured 5.7e-7
    assert np.max(np.abs(dev / first_order - 1)) <= 1e-6
    assert np.abs(dev[-1]) <= 1e-6  # measured 6.9e-8 at ω = 1e-12 rad/s
    # the α = 0.7 term is 19.3 ω^0.2 of the lead (1.2 % at 1e-16 … 7.7 % at 1e-12), which
    # steepens the fitted slope by ≈ 0.2 × 3 %: measured 0.5062
    slope = _slope(omega, np.abs(dev))
    assert abs(slope - 0.5) <= 1e-2, slope


def test_high_frequency_growth_chain():
    """K', K'' grow monotonically without bound, as ω^α_min (α_min = 0.5)."""
    omega = np.logspace(-6, 16, 221)
    kp, kpp = CHAIN.storage(omega), CHAIN.loss(omega)
    assert np.all(np.diff(kp) > 0) and np.all(np.diff(kpp) > 0)
    high = omega >= 1e14
    # corrections fall off as ω^−(0.7−0.5): measured slopes 0.50006 (K'), 0.50003 (K'')
    assert abs(_slope(omega[high], kp[high]) - 0.5) <= 2e-3
    assert abs(_slope(omega[high], kpp[high]) - 0.5) <= 2e-3
    assert kp[-1] > 1e3 * CHAIN.static_stiffness and kpp[-1] > 1e3 * CHAIN.static_stiffness


@pytest.mark.parametrize("alpha", [0.05, 0.3, 0.5, 0.7, 0.95, 1.0])
def test_storage_and_loss_positive(alpha):
    omega = np.logspace(-10, 12, 221)
    for model in (
        FractionalKelvinVoigt(3e6, 0.7, alpha),
        Chain([FractionalKelvinVoigt(3e6, 0.7, alpha), FractionalKelvinVoigt(1e7, 1e-4, 1.0)]),
    ):
        assert np.all(model.storage(omega) > 0) and np.all(model.loss(omega) > 0)


# ------------------------------------------------------------------ input checks


@pytest.mark.parametrize(
    "kwargs", [dict(K_f=0.0, nu=1.0), dict(K_f=1e6, nu=-1.0), dict(K_f=1e6, nu=1.0, alpha=0.0),
               dict(K_f=1e6, nu=1.0, alpha=1.2), dict(K_f=float("nan"), nu=1.0)]
)
def test_rejects_bad_parameters(kwargs):
    with pytest.raises(UserInputError):
        FractionalKelvinVoigt(**kwargs)


def test_rejects_negative_time_and_empty_chain():
    with pytest.raises(UserInputError):
        KelvinVoigt(1e6, 1.0).compliance(np.array([-1.0]))
    with pytest.raises(UserInputError):
        Chain([])


# ------------------------------------------------- series spring C₀ and dashpot η (issue 11)
TERMS = Chain([FractionalKelvinVoigt(5e6, 3.0, 0.7), FractionalKelvinVoigt(1e7, 0.05, 0.5)], C0=4e-8, eta=2e8)


def test_series_terms_add_to_the_compliance():
    """C(t) = C₀ + Σ C_n(t) + t/η; C₀ acts from t = 0⁺; K*(0) is 0 with flow."""
    elements = Chain(TERMS.elements)
    np.testing.assert_allclose(TERMS.compliance(T), 4e-8 + elements.compliance(T) + T / 2e8, rtol=1e-15)
    assert TERMS.compliance(np.array([0.0]))[0] == 4e-8
    assert TERMS.has_spring and TERMS.has_flow and TERMS.static_stiffness == 0.0
    spring_only = Chain(TERMS.elements, C0=4e-8)
    assert not spring_only.has_flow and spring_only.fluidity == 0.0
    assert spring_only.static_stiffness == pytest.approx(1 / (4e-8 + 1 / 5e6 + 1 / 1e7), rel=1e-15)
    assert TERMS.sorted().C0 == TERMS.C0 and TERMS.sorted().eta == TERMS.eta


def test_maxwell_limit_closed_form():
    """With a negligible element, spring + dashpot is a Maxwell body:
    K* = iωη/(1 + iωηC₀), K′ = ω²η²C₀/(1 + (ωηC₀)²), K″ = ωη/(1 + (ωηC₀)²)."""
    C0, eta = 2e-8, 5e6
    model = Chain([FractionalKelvinVoigt(1e30, 1.0, 0.6)], C0=C0, eta=eta)
    omega = np.logspace(-6, 8, 43)
    wt = omega * eta * C0
    np.testing.assert_allclose(model.storage(omega), (omega * eta) ** 2 * C0 / (1 + wt**2), rtol=1e-12)
    np.testing.assert_allclose(model.loss(omega), omega * eta / (1 + wt**2), rtol=1e-12)
    np.testing.assert_allclose(model.damping(omega), eta / (1 + wt**2), rtol=1e-12)


def _laplace_numeric_terms(model, s: complex) -> complex:
    """∫₀^∞ C(t) e^(−st) dt for a model with flow (C grows like t): quadrature in ln t."""
    t_lo, t_hi = 1e-14 * min(1.0 / abs(s), min(e.nu for e in model)), 90.0 / s.real
    inner = sorted({1.0 / abs(s), *[e.nu for e in model if t_lo < e.nu < t_hi]})
    edges = np.log([t_lo, *inner, t_hi])
    scale = abs(model.s_compliance(s) / s)

    def integrand(u: float) -> complex:
        t = np.exp(u)
        return complex(model.compliance(t)) * t * np.exp(-s * t)

    return sum(quad(integrand, a, b, epsabs=1e-14 * scale, epsrel=1e-12, limit=200, complex_func=True)[0]
               for a, b in zip(edges[:-1], edges[1:]))


def test_laplace_pair_with_series_terms():
    """s·∫C e^(−st) dt = C₀ + Σ sC_n(s) + 1/(ηs): measured ≤ 1e-12, tolerance 1e-10."""
    errs = [abs(s * _laplace_numeric_terms(TERMS, complex(s)) / TERMS.s_compliance(s) - 1) for s in S_VALUES]
    assert max(errs) <= LAPLACE_TOL, errs


def test_correspondence_and_limits_with_series_terms():
    omega = np.logspace(-8, 10, 73)
    k = TERMS.impedance(omega)
    np.testing.assert_allclose(k, 1.0 / TERMS.s_compliance(1j * omega), rtol=1e-14)
    assert np.all(k.real > 0) and np.all(k.imag > 0)
    # ω → 0: the dashpot leads, K* → iωη (next term iωη·(iωη)(C₀ + Σ 1/K_n))
    low = omega[:4]
    np.testing.assert_allclose(TERMS.impedance(low) / (1j * low * 2e8), 1.0, rtol=5e-5)
    # ω → ∞: the elements' compliances vanish as ω^(−α), K* → 1/C₀
    assert abs(TERMS.impedance(np.array([1e16]))[0] * 4e-8 - 1) <= 1e-3


@pytest.mark.parametrize("kwargs", [dict(C0=-1e-9), dict(C0=float("nan")), dict(eta=0.0), dict(eta=-1.0),
                                    dict(eta=float("nan"))])
def test_rejects_bad_series_terms(kwargs):
    with pytest.raises(UserInputError):
        Chain([FractionalKelvinVoigt(1e6, 1.0)], **kwargs)
