"""Verification of ``porolube.rheology.mittag_leffler`` against independent references.

References (docs/theory.md, "Fractional Kelvin–Voigt models", "Closed-form checks"):

* (a) the power series E_α(z) = Σ z^k/Γ(αk + 1), summed in mpmath at a precision
  chosen to beat its cancellation (derivation in :func:`_series_dps`);
* (b) numerical Laplace inversion (Talbot contour, mpmath) of
  L{E_α(−λ t^α)}(s) = s^(α−1)/(s^α + λ) at t = 1, for large |z| = λ;
* (c) closed forms: E_1(z) = exp(z), E_{1/2}(−x) = exp(x²) erfc(x) = erfcx(x).

The tolerance is 1e-12 relative over α ∈ [0.05, 0.999] and z ∈ [−1e4, 0].  For
0.999 < α < 1 pymittagleffler keeps an *absolute* error of a few 1e-15, but
E_α(−x) is then as small as ≈(1 − α)/x, so the relative error grows like
3e-15/E (up to 3.7e-11 at 1 − α = 1e-5); that is tested as the achieved bound
|err| ≤ 1e-12·|E| + 5e-15 and written down in docs/validation.md.
"""
from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.special import erfcx

from porolube.rheology import mittag_leffler

REL_TOL = 1e-12
ABS_TOL_NEAR_ONE = 5e-15

# Orders scanned: dense over [0.05, 1), with non-round values to avoid special cases.
ALPHAS = [0.05, 0.1, 0.137, 0.2, 0.3, 0.4, 0.5, 0.618, 0.7, 0.8, 0.9, 0.95, 0.99, 0.999]


def _series_dps(x: float, alpha: float) -> int:
    """Decimal digits for the power series of E_α(z) at |z| = x to keep ~30 digits.

    The terms' magnitudes sum to E_α(x) ~ exp(x^(1/α))/α, so summing loses
    log10 E_α(x) ≈ x^(1/α)·log10(e) digits to cancellation; the result itself can
    be as small as E_α(−x) ≥ 1/(1 + Γ(1−α) x) (α < 1; Simon 2014) or exp(−x)
    (α = 1), which costs up to another x^(1/α)·log10(e) digits plus a few.  Thirty
    guard digits cover the remaining log10(1/α) and log10(Γ(1−α)x) terms on the
    range used here (x^(1/α) ≤ 30, 1 − α ≥ 1e-3 or α = 1).
    """
    return 30 + math.ceil(2.0 * x ** (1.0 / alpha) * math.log10(math.e))


def _ml_series(z: complex, alpha: float) -> complex:
    x = abs(complex(z))
    dps = _series_dps(x, alpha)
    with mp.workdps(dps):
        zz = mp.mpmathify(z)
        a = mp.mpf(alpha)
        tol = mp.mpf(10) ** (-dps)
        peak = x ** (1.0 / alpha)  # terms decrease monotonically once αk exceeds this
        total, power, k = mp.mpf(0), mp.mpf(1), 0
        while True:
            term = power * mp.rgamma(a * k + 1)
            total += term
            if abs(term) < tol and a * k > peak + 2:
                return complex(total)
            k += 1
            power *= zz


def _ml_talbot(x: float, alpha: float, dps: int = 40) -> float:
    """E_α(−x) as the inverse Laplace transform of s^(α−1)/(s^α + x) at t = 1."""
    with mp.workdps(dps):
        lam, a = mp.mpf(x), mp.mpf(alpha)
        return float(mp.invertlaplace(lambda s: s ** (a - 1) / (s**a + lam), 1, method="talbot"))


def _ml_integral(x: float, alpha: float, dps: int = 30) -> float:
    """E_α(−x), 0 < α < 1, from its completely-monotone integral representation.

    E_α(−x) = sin(απ)/(απ) ∫₀^∞ exp(−(ux)^(1/α)) / (u² + 2u cos(απ) + 1) du
    (the spectral form of E_α(−t^α) after r = u^(1/α)); a positive integrand,
    so no cancellation.  Used only to check reference (b).
    """
    with mp.workdps(dps):
        xx, a = mp.mpf(x), mp.mpf(alpha)
        c = mp.cos(a * mp.pi)
        f = lambda u: mp.exp(-((u * xx) ** (1 / a))) / (u * u + 2 * u * c + 1)  # noqa: E731
        pts = sorted({mp.mpf(0), 1 / xx, mp.mpf(1), mp.inf})
        return float(mp.sin(a * mp.pi) / (a * mp.pi) * mp.quad(f, pts))


def _rel_err(got: np.ndarray, ref: np.ndarray) -> np.ndarray:
    return np.abs(got / ref - 1.0)


@pytest.mark.parametrize("alpha", ALPHAS + [1.0])
def test_power_series_small_argument(alpha):
    """(a) 0 ≤ x ≤ 30^α (so x^(1/α) ≤ 30) against the high-precision series."""
    x = np.concatenate([[0.0, 1e-300, 1e-12], np.logspace(-6, math.log10(30.0**alpha), 14)])
    ref = np.array([_ml_series(-xi, alpha).real for xi in x])
    err = _rel_err(mittag_leffler(-x, alpha), ref)
    assert err.max() <= REL_TOL, (alpha, err.max(), x[np.argmax(err)])


@pytest.mark.parametrize("alpha", ALPHAS)
def test_talbot_large_argument(alpha):
    """(b) 1 ≤ x ≤ 1e4 against Talbot inversion at 40 digits."""
    x = np.logspace(0, 4, 17)
    ref = np.array([_ml_talbot(xi, alpha) for xi in x])
    err = _rel_err(mittag_leffler(-x, alpha), ref)
    assert err.max() <= REL_TOL, (alpha, err.max(), x[np.argmax(err)])


@pytest.mark.parametrize("alpha", [0.05, 0.5, 0.999])
def test_talbot_reference_is_sound(alpha):
    """Reference (b) agrees with the independent integral representation to 1e-15."""
    for x in (1.0, 37.0, 1e4):
        assert abs(_ml_talbot(x, alpha) / _ml_integral(x, alpha) - 1) <= 1e-15


def test_series_precision_suffices():
    """Reference (a) does not change when 20 more digits are carried."""
    for alpha, x in ((0.05, 30.0**0.05), (0.5, 30.0**0.5), (1.0, 30.0)):
        dps = _series_dps(x, alpha)
        base = _ml_series(-x, alpha)
        with mp.workdps(dps + 20):
            a = mp.mpf(alpha)
            k_max = int(2 * (x ** (1 / alpha) + dps * 3) / alpha) + 50
            extra = complex(mp.fsum((-mp.mpf(x)) ** k * mp.rgamma(a * k + 1) for k in range(k_max)))
        assert abs(base / extra - 1) <= 1e-25


@pytest.mark.parametrize("alpha", [0.9995, 0.9999, 0.99999])
def test_near_one_absolute_bound(alpha):
    """0.999 < α < 1: achieved bound |err| ≤ 1e-12|E| + 5e-15 (relative error alone is not met)."""
    x = np.logspace(-6, 4, 21)
    ref = np.array([_ml_talbot(xi, alpha) for xi in x])
    got = mittag_leffler(-x, alpha)
    assert np.all(np.abs(got - ref) <= REL_TOL * np.abs(ref) + ABS_TOL_NEAR_ONE)


def test_alpha_one_is_exp():
    """(c) E_1(−x) = exp(−x) over x ∈ [0, 700] (exp underflows beyond ~745)."""
    x = np.concatenate([[0.0], np.logspace(-6, math.log10(700.0), 200)])
    err = _rel_err(mittag_leffler(-x, 1.0), np.exp(-x))
    assert err.max() <= REL_TOL
    # past underflow the value is a (sub)normal ≈ 0, never a NaN or a negative number
    far = mittag_leffler(-np.array([800.0, 5e3, 1e4]), 1.0)
    assert np.all(np.isfinite(far)) and np.all(np.abs(far) <= 1e-300)


def test_alpha_half_is_erfcx():
    """(c) E_{1/2}(−x) = exp(x²) erfc(x) = erfcx(x) over x ∈ [0, 1e4]."""
    x = np.concatenate([[0.0], np.logspace(-6, 4, 301)])
    err = _rel_err(mittag_leffler(-x, 0.5), erfcx(x))
    assert err.max() <= REL_TOL


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.9, 1.0])
def test_complex_argument(alpha):
    """Complex z off the real axis (|z| ≤ 4, several arguments) against the series."""
    r = np.array([0.1, 0.5, 1.0, 2.0, 4.0])
    theta = np.pi * np.array([0.25, 0.5, 0.75, 0.9, 1.0, -0.6])
    z = (r[:, None] * np.exp(1j * theta[None, :])).ravel()
    ref = np.array([_ml_series(zi, alpha) for zi in z])
    got = mittag_leffler(z, alpha)
    assert got.dtype == np.complex128
    assert np.max(np.abs(got / ref - 1)) <= REL_TOL


def test_dtype_and_shape():
    z = -np.logspace(-3, 3, 12).reshape(3, 4)
    real = mittag_leffler(z, 0.7)
    assert real.dtype == np.float64 and real.shape == (3, 4)
    cplx = mittag_leffler(z.astype(complex), 0.7)
    assert cplx.dtype == np.complex128 and cplx.shape == (3, 4)
    # the real path (series branches here) agrees with the complex one (Garrappa's
    # algorithm throughout) to their common absolute accuracy, and that is exactly real
    np.testing.assert_allclose(cplx.real, real, rtol=0, atol=5e-15)
    assert np.max(np.abs(cplx.imag)) <= 1e-15 * np.max(np.abs(real))
    scalar = mittag_leffler(-1.0, 0.5)
    assert scalar.shape == () and abs(float(scalar) - erfcx(1.0)) <= 1e-15
    assert mittag_leffler(np.array([]), 0.5).shape == (0,)


@pytest.mark.parametrize("bad", [0.0, -0.5, float("nan"), float("inf")])
def test_rejects_bad_alpha(bad):
    with pytest.raises(ValueError, match="alpha"):
        mittag_leffler(-1.0, bad)


# --------------------------------------------------------------------------- fast branches
# (issue 14) Real z ≤ 0 take the power series for y = x^(1/α) ≤ 1.5, the asymptotic
# expansion from y ≈ 40 and Garrappa's algorithm between; the creep shape
# G = 1 − E_α(−y^α) uses a tanh–sinh rule between the branches.  References: the
# mpmath series and Talbot inversion above, and E_{α,β} for β = α and α + 1 (the
# derivative and the small-x forms).
import importlib  # noqa: E402

ml = importlib.import_module("porolube.rheology.mittag_leffler")
BRANCH_ABS = 3e-15  # the bound issue 14 measured for these branches


def _ml_beta(x: float, alpha: float, beta: float) -> float:
    """E_{α,β}(−x) in mpmath: the series for x^(1/α) ≤ 20, Talbot inversion beyond."""
    with mp.workdps(45):
        a, b, xx = mp.mpf(alpha), mp.mpf(beta), mp.mpf(x)
        y = float(xx ** (1 / a))
        if y <= 20:
            dps = 45 + math.ceil(2 * y * math.log10(math.e))
            with mp.workdps(dps):
                return float(mp.nsum(lambda k: (-xx) ** k * mp.rgamma(a * k + b), [0, mp.inf]))
        return float(mp.invertlaplace(lambda s: s ** (a - b) / (s**a + xx), 1, method="talbot"))


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.5, 0.7, 0.9, 0.99])
@pytest.mark.parametrize("beta_kind", ["1", "alpha", "alpha+1"])
def test_negative_axis_branches_against_references(alpha, beta_kind):
    """Either side of both branch boundaries and far out, for β = 1, α, α + 1."""
    beta = {"1": 1.0, "alpha": alpha, "alpha+1": alpha + 1.0}[beta_kind]
    y_asym, _ = ml.asymptotic_threshold(alpha, beta)
    y = np.array([1e-6, 0.3, ml.SERIES_MAX_Y, 1.01 * ml.SERIES_MAX_Y, 10.0, 0.99 * y_asym, y_asym, 3 * y_asym, 1e5])
    x = y**alpha
    ref = np.array([_ml_beta(xi, alpha, beta) for xi in x])
    got = ml.negative_axis(x, alpha, beta)
    assert np.max(np.abs(got - ref)) <= BRANCH_ABS, (np.abs(got - ref), y)


def test_branches_join_the_garrappa_path_continuously():
    """At each boundary the branch agrees with Garrappa's algorithm to its accuracy."""
    for alpha in (0.2, 0.6, 0.95):
        y_asym, _ = ml.asymptotic_threshold(alpha)
        for y in (ml.SERIES_MAX_Y, y_asym):
            x = np.array([y**alpha])
            garrappa = ml._garrappa_real(-x, alpha, 1.0)
            assert abs(ml.negative_axis(x, alpha)[0] - garrappa[0]) <= BRANCH_ABS


def _shape_ref(y: float, alpha: float) -> mp.mpf:
    """G = 1 − E_α(−y^α) at 50 digits (series for y ≤ 20, Talbot beyond)."""
    a, yy = mp.mpf(alpha), mp.mpf(y)
    x = yy**a
    if y <= 20:
        return -mp.nsum(lambda k: (-x) ** k * mp.rgamma(a * k + 1), [1, mp.inf])
    return 1 - mp.invertlaplace(lambda s: s ** (a - 1) / (s**a + x), 1, method="talbot")


@pytest.mark.parametrize("alpha", [0.1, 0.3, 0.75, 0.999, 1.0])
def test_creep_shape_and_its_derivatives(alpha):
    """G, ∂G/∂ln y and ∂G/∂α on every branch (series, tanh–sinh rule, asymptotic).

    References at 40 digits: G directly; ∂G/∂ln y = x E_{α,α}(−x) (x = y^α, an
    independent closed form); ∂G/∂α a central difference of step 1e-15 of the
    reference (backward at α = 1).  Tolerances: 3e-15 absolute for G and ∂G/∂ln y;
    for ∂G/∂α 1e-13 absolute, and 1e-6 relative at α = 1, where the middle band
    takes a one-sided difference of step 1e-7.
    """
    y = np.array([0.02, 0.9, 4.0, 25.0, 1e3])
    G, dlny, dalpha = ml.creep_shape(y, alpha, derivatives=True)
    with mp.workdps(40):
        h = mp.mpf(10) ** -15
        for i, yi in enumerate(y):
            g = _shape_ref(yi, alpha)
            x = float(yi) ** alpha
            gl = x * _ml_beta(x, alpha, alpha) if alpha < 1 else yi * math.exp(-yi)
            if alpha < 1:
                ga = (_shape_ref(yi, mp.mpf(alpha) + h) - _shape_ref(yi, mp.mpf(alpha) - h)) / (2 * h)
            else:
                ga = (g - _shape_ref(yi, 1 - h)) / h
            assert abs(float(g) - G[i]) <= BRANCH_ABS, (yi, float(g), G[i])
            assert abs(gl - dlny[i]) <= BRANCH_ABS, (yi, gl, dlny[i])
            tol = 1e-6 * abs(float(ga)) if alpha == 1.0 else 1e-13
            assert abs(float(ga) - dalpha[i]) <= tol, (yi, float(ga), dalpha[i])
    G_only, none_l, none_a = ml.creep_shape(y, alpha)
    assert none_l is None and none_a is None and np.allclose(G_only, G, rtol=0, atol=BRANCH_ABS)


def test_creep_shape_rule_covers_the_middle_band_for_every_alpha():
    """The tanh–sinh rule (each α band) against Garrappa's algorithm over the middle band."""
    y = np.logspace(np.log10(ml.SERIES_MAX_Y), np.log10(45.0), 40)
    for alpha in (0.1, 0.12, 0.16, 0.21, 0.27, 0.36, 0.5, 0.8, 0.9999):
        G = ml._quadrature(y, alpha, False)[0]
        ref = 1.0 - ml._garrappa_real(-(y**alpha), alpha, 1.0)
        assert np.max(np.abs(G - ref)) <= BRANCH_ABS, alpha
