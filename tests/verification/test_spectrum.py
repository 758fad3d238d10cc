"""Verification of the model-free retardation spectrum and the frequency tables (docs/theory.md, "Fractional Kelvin–Voigt models").

The synthetic creep compliance comes from a known chain like the flexible/porous
fits of docs/theory.md, "Findings of the reference study": a classical element with ν = 10 µs and a fractional one
(α = 0.7) with ν = 30 s, sampled at t = 0 and 201 log-spaced times over
1e-7 … 1e3 s.  The data constrain K*(ω) over 1/t_max ≲ ω ≲ 1/t_min, i.e.
1e-3 … 1e7 rad/s.  The tolerances below are about 4× the measured errors (in
comments); docs/validation.md lists them.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from porolube.errors import UserInputError
from porolube.rheology import (
    Chain,
    FractionalKelvinVoigt,
    KelvinVoigt,
    RetardationSpectrum,
    Spectra,
    default_omega,
    model_free_impedance,
    retardation_spectrum,
    spectra,
)
from porolube.rheology.spectrum import default_tau

CHAIN = Chain([FractionalKelvinVoigt(2e7, 1e-5, 1.0), FractionalKelvinVoigt(5e6, 30.0, 0.7)])
T = np.concatenate([[0.0], np.logspace(-7, 3, 201)])
C = CHAIN.compliance(T)
OMEGA_DATA = np.logspace(-3, 7, 101)  # 1/t_max … 1/t_min
OMEGA_INNER = np.logspace(-2, 6, 81)  # a decade inside each end


def _impedance_errors(spectrum, omega):
    """|ΔK*|/|K*|, and the storage and loss errors relative to |K*| (not to K' or K'',
    which pass near zero relative to |K*| where the other part dominates)."""
    ref = CHAIN.impedance(omega)
    got = spectrum.impedance(omega)
    mag = np.abs(ref)
    return (np.abs(got - ref) / mag, np.abs(got.real - ref.real) / mag, np.abs(got.imag - ref.imag) / mag)


# ------------------------------------------------------------------ closed forms


def test_single_time_is_kelvin_voigt():
    K, tau = 3e6, 0.02
    sp = RetardationSpectrum(tau=[tau], J=[1.0 / K])
    kv = KelvinVoigt(K, tau)
    t = np.logspace(-5, 1, 25)
    omega = np.logspace(-2, 5, 29)
    s = np.array([0.3, 40.0, 5.0 + 7.0j])
    np.testing.assert_allclose(sp.compliance(t), kv.compliance(t), rtol=1e-15)
    np.testing.assert_allclose(sp.s_compliance(s), kv.s_compliance(s), rtol=1e-15)
    for view in ("impedance", "storage", "loss", "damping", "loss_tangent"):
        np.testing.assert_allclose(getattr(sp, view)(omega), getattr(kv, view)(omega), rtol=1e-14)
    assert sp.static_stiffness == pytest.approx(K, rel=1e-15)


def test_series_sum_and_correspondence():
    sp = RetardationSpectrum(tau=[1e-4, 1e-1, 10.0], J=[1e-7, 3e-7, 2e-7])
    t = np.array([0.0, 1e-4, 0.1, 10.0, 1e4])
    expected = sum(J * -np.expm1(-t / tau) for tau, J in zip(sp.tau, sp.J))
    np.testing.assert_allclose(sp.compliance(t), expected, rtol=1e-15)
    omega = np.logspace(-3, 6, 37)
    np.testing.assert_allclose(sp.impedance(omega), 1.0 / sp.s_compliance(1j * omega), rtol=0)
    assert sp.static_stiffness == pytest.approx(1.0 / 6e-7, rel=1e-15)
    assert sp.compliance(np.array([1e6]))[0] == pytest.approx(6e-7, rel=1e-15)
    assert np.all(sp.storage(omega) > 0) and np.all(sp.loss(omega) > 0)


def test_default_tau_grid():
    tau = default_tau(T, per_decade=8)
    assert tau.size == 12 * 8 + 1
    assert tau[0] == pytest.approx(1e-8, rel=1e-14) and tau[-1] == pytest.approx(1e4, rel=1e-14)
    np.testing.assert_allclose(np.diff(np.log10(tau)), 1 / 8, rtol=1e-12)


# ------------------------------------------------------------- synthetic chain


def test_reproduces_known_chain():
    sp = retardation_spectrum(T, C)
    # C(t): measured 4.1e-15 of C_max, 1.6e-12 pointwise relative
    assert np.max(np.abs(sp.compliance(T) - C)) / C.max() <= 1e-12
    assert np.max(np.abs(sp.compliance(T[1:]) / C[1:] - 1)) <= 1e-10
    assert sp.residual_norm <= 1e-12 * np.linalg.norm(C)
    # K*(ω) over the data range, relative to |K*|: measured 2.4e-5 (K*), 2.3e-5 (K'), 5.3e-6 (K'')
    e_k, e_re, e_im = _impedance_errors(sp, OMEGA_DATA)
    assert e_k.max() <= 1e-4 and e_re.max() <= 1e-4 and e_im.max() <= 1e-4
    # a decade inside each end: measured 1.8e-8
    assert _impedance_errors(sp, OMEGA_INNER)[0].max() <= 1e-7
    # the data stop before the α = 0.7 element settles: C(1e3 s) = 0.975 C(∞).  The slow
    # τ_j (up to 1e4 s) extrapolate to Σ J = 0.9957 C(∞), so K*(0) is 4.3e-3 high: the
    # static stiffness is not what these data constrain.
    assert sp.long_time_compliance >= C[-1]
    assert abs(sp.static_stiffness / CHAIN.static_stiffness - 1) <= 1e-2


def test_weighted_fit_of_known_chain():
    """Weights 1/C (each decade of time counts alike): measured 8.0e-13 in C, 5.0e-5 and 1.8e-8 in K*."""
    w = np.ones_like(T)
    w[1:] = 1.0 / C[1:]
    sp = retardation_spectrum(T, C, weights=w)
    assert np.max(np.abs(sp.compliance(T[1:]) / C[1:] - 1)) <= 1e-10
    assert _impedance_errors(sp, OMEGA_DATA)[0].max() <= 2e-4
    assert _impedance_errors(sp, OMEGA_INNER)[0].max() <= 1e-7


def test_noisy_known_chain():
    """1e-4 relative Gaussian noise (seed 0): NNLS amplifies it ~3× inside, ~25× at the ends."""
    rng = np.random.default_rng(0)
    noisy = C * (1.0 + 1e-4 * rng.standard_normal(C.shape))
    sp = retardation_spectrum(T, noisy)
    # the fit is at the noise level: measured rms relative residual 5.7e-5
    rel = sp.compliance(T[1:]) / C[1:] - 1
    assert np.sqrt(np.mean(rel**2)) <= 2e-4
    assert _impedance_errors(sp, OMEGA_DATA)[0].max() <= 1e-2  # measured 2.6e-3
    assert _impedance_errors(sp, OMEGA_INNER)[0].max() <= 2e-3  # measured 3.0e-4


def test_model_free_impedance_is_the_spectrum_view():
    np.testing.assert_array_equal(
        model_free_impedance(T, C, OMEGA_DATA, per_decade=6),
        retardation_spectrum(T, C, per_decade=6).impedance(OMEGA_DATA),
    )


# ----------------------------------------------------------------- semantics


def test_deterministic():
    a, b = retardation_spectrum(T, C), retardation_spectrum(T, C)
    np.testing.assert_array_equal(a.J, b.J)
    np.testing.assert_array_equal(a.tau, b.tau)


def test_zero_weight_rows_are_ignored():
    corrupted = C.copy()
    bad = slice(50, 60)
    corrupted[bad] *= 3.0
    w = np.ones_like(T)
    w[bad] = 0.0
    masked = retardation_spectrum(T, corrupted, weights=w, tau=default_tau(T))
    keep = np.ones(T.size, bool)
    keep[bad] = False
    subset = retardation_spectrum(T[keep], C[keep], tau=default_tau(T))
    np.testing.assert_allclose(masked.compliance(T), subset.compliance(T), rtol=1e-9, atol=0)
    np.testing.assert_allclose(masked.impedance(OMEGA_DATA), subset.impedance(OMEGA_DATA), rtol=1e-6)


def test_uniform_weight_scales_only_the_residual():
    rng = np.random.default_rng(1)
    noisy = C * (1.0 + 1e-3 * rng.standard_normal(C.shape))
    plain = retardation_spectrum(T, noisy)
    scaled = retardation_spectrum(T, noisy, weights=np.full_like(T, 7.0))
    np.testing.assert_allclose(scaled.compliance(T), plain.compliance(T), rtol=1e-9)
    assert scaled.residual_norm == pytest.approx(7.0 * plain.residual_norm, rel=1e-9)


def test_records_are_frozen():
    sp = retardation_spectrum(T, C)
    with pytest.raises(dataclasses.FrozenInstanceError):
        sp.J = np.zeros(3)
    with pytest.raises(ValueError):
        sp.J[0] = 1.0  # read-only array
    tab = spectra(sp)
    with pytest.raises(ValueError):
        tab.storage[0] = 1.0


@pytest.mark.parametrize(
    "call",
    [
        lambda: retardation_spectrum(T, C[:-1]),
        lambda: retardation_spectrum(-T, C),
        lambda: retardation_spectrum(T, np.where(T > 1, np.nan, C)),
        lambda: retardation_spectrum(T, np.zeros_like(C)),
        lambda: retardation_spectrum(T, C, weights=-np.ones_like(T)),
        lambda: retardation_spectrum(T, C, per_decade=0),
        lambda: retardation_spectrum(T, C, tau=[1.0, -2.0]),
        lambda: retardation_spectrum(np.zeros(3), np.zeros(3)),
        lambda: RetardationSpectrum(tau=[1.0, 2.0], J=[1e-7, -1e-9]),
        lambda: RetardationSpectrum(tau=[1.0], J=[0.0]),
        lambda: spectra(CHAIN, omega=[0.0, 1.0]),
        lambda: spectra(CHAIN, omega=np.ones((2, 2))),
    ],
)
def test_bad_input_raises_user_input_error(call):
    with pytest.raises(UserInputError):
        call()


# -------------------------------------------------------------------- spectra


def test_default_omega():
    omega = default_omega()
    assert omega.size == 201 and omega[0] == pytest.approx(1e-4) and omega[-1] == pytest.approx(1e6)
    np.testing.assert_allclose(np.diff(np.log10(omega)), 0.05, rtol=1e-12)


@pytest.mark.parametrize("model", [CHAIN, CHAIN.elements[1], RetardationSpectrum(tau=[1e-3, 1.0], J=[1e-7, 2e-7])])
def test_spectra_tabulates_every_view(model):
    tab = spectra(model)
    assert isinstance(tab, Spectra)
    np.testing.assert_array_equal(tab.omega, default_omega())
    np.testing.assert_array_equal(tab.storage, model.storage(tab.omega))
    np.testing.assert_array_equal(tab.loss, model.loss(tab.omega))
    np.testing.assert_allclose(tab.damping, model.damping(tab.omega), rtol=1e-15)
    np.testing.assert_allclose(tab.loss_tangent, model.loss_tangent(tab.omega), rtol=1e-15)
    # K'' = ω B and tan δ = K''/K' tie the columns together
    np.testing.assert_allclose(tab.loss, tab.omega * tab.damping, rtol=1e-15)
    np.testing.assert_allclose(tab.loss_tangent * tab.storage, tab.loss, rtol=1e-15)


# ------------------------------------------- instantaneous compliance, flow, thinning (issues 10, 11)
def test_spectrum_views_with_spring_and_flow():
    """J₀ and φ = 1/η enter every view as the model's series terms do."""
    sp = RetardationSpectrum(tau=[1e-3, 1.0], J=[1e-7, 2e-7], J0=5e-8, fluidity=1e-9)
    t = np.array([0.0, 1e-3, 1.0, 1e3])
    expected = 5e-8 + 1e-7 * -np.expm1(-t / 1e-3) + 2e-7 * -np.expm1(-t) + 1e-9 * t
    np.testing.assert_allclose(sp.compliance(t), expected, rtol=1e-15)
    model = Chain([KelvinVoigt(1e7, 1e-3), KelvinVoigt(5e6, 1.0)], C0=5e-8, eta=1e9)
    omega = np.logspace(-4, 6, 41)
    np.testing.assert_allclose(sp.impedance(omega), model.impedance(omega), rtol=1e-13)
    assert sp.static_stiffness == 0.0 and sp.long_time_compliance == np.inf


def test_nnls_recovers_the_spring_and_the_flow():
    """Data from a spring + two lines on the grid + a dashpot: the NNLS with both terms
    returns J₀ and φ (measured 1e-13 relative; tolerance 1e-9) and the lines."""
    tau = default_tau(T)
    model = Chain([KelvinVoigt(1.0 / 3e-7, tau[40]), KelvinVoigt(1.0 / 1e-7, tau[70])], C0=2e-7, eta=1e11)
    t = T[1:]
    sp = retardation_spectrum(t, model.compliance(t), tau=tau, instantaneous=True, flow=True)
    assert sp.J0 == pytest.approx(2e-7, rel=1e-9) and sp.fluidity == pytest.approx(1e-11, rel=1e-9)
    np.testing.assert_allclose(sp.J[[40, 70]], [3e-7, 1e-7], rtol=1e-9)
    assert np.sum(np.delete(sp.J, [40, 70])) <= 1e-11 * 4e-7  # measured 1.5e-12: lines below the data trade with J₀
    # without the terms they are not invented
    plain = retardation_spectrum(t, CHAIN.compliance(t), instantaneous=True, flow=True)
    assert plain.J0 <= 1e-3 * C.max() and plain.fluidity * t[-1] <= 1e-3 * C.max()


def test_long_curves_are_thinned_to_log_time_cells():
    """1e5 samples: merged into 1000 log-time cells (the record says so), quickly, and
    K* within the data band agrees with the fit of every sample (measured 3e-4)."""
    import time

    t = np.logspace(-7, 3, 100_000)
    c = CHAIN.compliance(t)
    start = time.perf_counter()
    sp = retardation_spectrum(t, c)
    elapsed = time.perf_counter() - start
    assert (sp.n_samples, sp.n_cells) == (100_000, 1000)
    assert elapsed < 20.0  # seconds on the shared 2-core machine; the fit of all samples takes minutes
    full = retardation_spectrum(t[::100], c[::100])
    err = np.abs(sp.impedance(OMEGA_INNER) / full.impedance(OMEGA_INNER) - 1)
    assert np.max(err) < 1e-2
