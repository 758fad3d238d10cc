"""Verification of the creep-model fitter (porolube.rheology.fitting and its modules).

Synthetic creep curves from stated models, ~300 log-spaced samples from 1e-7 s to
the time where C(t) is within 0.1 % of its final value (with flow: a stated end),
with seeded multiplicative Gaussian noise of 0.5 % (C_i = C(t_i)(1 + 0.005 ε_i)).
Tolerances (issue 2): K within 3 %, ν within 10 %, α within 0.02, and ``auto``
picks the true N.  Where a closely spaced pair (10×) is not identifiable at this
noise (the Fisher bound exceeds the tolerance), the tests check instead that the fit
is the global optimum, that its standard errors are honest, and that the tolerance
is met once the noise is low enough: see docs/validation.md, "Rheology: fitting".
The choice of model form over many noise draws is in ``test_fitting_selection.py``.
"""
from __future__ import annotations

import json

import numpy as np
import pytest
from scipy.optimize import differential_evolution, least_squares

from porolube.errors import UserInputError
from porolube.rheology import fitting as fm
from porolube.rheology.mittag_leffler import mittag_leffler
from porolube.rheology.models import Chain, FractionalKelvinVoigt as FKV
from porolube.rheology.objectives import Objective, choose_objective, residual_factors
from porolube.rheology.problem import Form, Theta
from porolube.rheology.sampling import thin
from porolube.rheology.search import build_problem, polish

K_REL, NU_REL, ALPHA_ABS = 0.03, 0.10, 0.02
NOISE, SEED, SAMPLES = 0.005, 1, 300


def settle_time(chain: Chain, fraction: float = 1e-3) -> float:
    """The time (s) after which C(t) is within ``fraction`` of C(∞) (bisection in log t)."""
    c_inf = 1.0 / chain.static_stiffness
    lo, hi = -7.0, 20.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if chain.compliance(np.array([10.0**mid]))[0] >= (1 - fraction) * c_inf:
            hi = mid
        else:
            lo = mid
    return 10.0**hi


def synthetic(chain: Chain, noise: float = NOISE, seed: int = SEED, n: int = SAMPLES, t_end: float | None = None):
    t = np.logspace(-7, np.log10(t_end or settle_time(chain)), n)
    rng = np.random.default_rng(seed)
    return t, chain.compliance(t) * (1.0 + noise * rng.standard_normal(n))


def assert_recovers(fit, truth: Chain, k_rel=K_REL, nu_rel=NU_REL, alpha_abs=ALPHA_ABS, term_rel=0.03):
    assert fit.success, fit.message
    assert fit.n_elements == len(truth), fit.report()
    for got, want in zip(fit.chain, truth.sorted()):
        assert got.K_f == pytest.approx(want.K_f, rel=k_rel)
        assert got.nu == pytest.approx(want.nu, rel=nu_rel)
        assert abs(got.alpha - want.alpha) <= alpha_abs
    assert fit.chain.C0 == pytest.approx(truth.C0, rel=term_rel, abs=1e-3 / truth.sorted().elements[0].K_f)
    assert fit.chain.has_flow == truth.has_flow
    if truth.has_flow:
        assert fit.chain.eta == pytest.approx(truth.eta, rel=term_rel)


def problem_for(fit, truth: Chain, form: Form = Form()):
    """The fit's problem (same data, objective, default bounds) with N and form of the truth."""
    t, C = fit.time_s, fit.compliance
    positive = t > 0
    return build_problem(fm.Parameters(), len(truth), form, t[positive], C[positive], fit.residual_factors[positive])[0]


def truth_started_cost(fit, truth: Chain, form: Form = Form()) -> float:
    """Cost of the same problem polished from the true parameters (an independent start
    for scipy's least_squares): the global optimum is at or below it."""
    problem = problem_for(fit, truth, form)
    theta = Theta(np.array([[e.K_f, e.nu, e.alpha] for e in truth.sorted()]), truth.C0, truth.fluidity)
    return polish(problem, theta)[0].cost


ALPHAS = [0.5, 0.75, 1.0]


# --------------------------------------------------------------------------- kernels
def test_log_time_weights_are_the_log_cells():
    t = np.logspace(-7, 3, 41)
    assert np.allclose(fm.log_time_weights(t), 1.0, rtol=1e-12)
    # t = 0 gets no weight; linear spacing: w_i ∝ cell of ln t, sum = number of t > 0
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    w = fm.log_time_weights(t)
    u = np.log(t[1:])
    cells = np.array([u[1] - u[0], (u[2] - u[0]) / 2, (u[3] - u[1]) / 2, u[3] - u[2]])
    assert w[0] == 0.0
    assert np.allclose(w[1:], cells * 4 / cells.sum(), rtol=1e-14)


@pytest.mark.parametrize("alpha", [0.3, 0.5, 0.8, 1.0])
def test_shape_derivatives_match_independent_differences(alpha):
    t = np.logspace(-6, 4, 200)
    nu = 0.02
    G = fm.element_shape(t, nu, alpha)
    d_nu, d_alpha = fm.element_shape_derivatives(t, nu, alpha, G)
    # ∂G/∂ln ν by a central difference in ln ν (step 1e-5): O(1e-10) truncation
    h = 1e-5
    fd_nu = (fm.element_shape(t, nu * np.exp(h), alpha) - fm.element_shape(t, nu * np.exp(-h), alpha)) / (2 * h)
    assert np.max(np.abs(d_nu - fd_nu)) <= 1e-8 * np.max(np.abs(fd_nu))
    # ∂G/∂α by a central difference on E_α directly (step 1e-4), below α = 1 if needed
    a, ha = (alpha, 1e-4) if alpha < 1 else (1.0 - 1e-4, 1e-4)

    def shape(b):
        return 1.0 - mittag_leffler(-((t / nu) ** b), b)

    if alpha < 1:
        fd_alpha = (shape(a + ha) - shape(a - ha)) / (2 * ha)
    else:
        fd_alpha = (shape(1.0) - shape(1.0 - 2 * ha)) / (2 * ha)
    tol = 1e-5 if alpha < 1 else 2e-4  # the α = 1 reference is itself a centred difference at 1 − 1e-4
    assert np.max(np.abs(d_alpha - fd_alpha)) <= tol * np.max(np.abs(fd_alpha))


def test_full_jacobian_matches_central_differences():
    """∂r/∂x of the full parametrisation (ln K, ln ν, α, C₀/s, φ t_max/s) for a model with
    both series terms, against central differences of step 1e-6 (measured ≤ 3e-8)."""
    truth = Chain([FKV(2e5, 1e-4, 0.6), FKV(1e5, 2.0, 0.9)], C0=2e-6, eta=5e6)
    t = np.logspace(-6, 3, 120)
    C = truth.compliance(t)
    problem = build_problem(fm.Parameters(), 2, Form(True, True), t, C, 1.0 / C)[0]
    x0 = problem.to_x(Theta(np.array([[1.5e5, 2e-4, 0.55], [1.2e5, 1.0, 0.8]]), 1e-6, 1e-7))
    J = problem.jacobian(problem.to_theta(x0))
    fd = np.empty_like(J)
    for j in range(x0.size):
        h = 1e-6 * max(1.0, abs(x0[j]))
        xp, xm = x0.copy(), x0.copy()
        xp[j] += h
        xm[j] -= h
        fd[:, j] = (problem.residual(problem.to_theta(xp)) - problem.residual(problem.to_theta(xm))) / (2 * h)
    assert np.max(np.abs(J - fd)) <= 1e-6 * np.max(np.abs(fd))


def test_cole_cole_variance_inverts_to_alpha_for_a_dense_spectrum():
    # a dense, exact spectrum of one fractional element recovers (K, ν, α) through the seed formula
    from porolube.rheology.spectrum import RetardationSpectrum

    alpha, nu, K = 0.6, 0.3, 2e5
    u = np.linspace(-40, 40, 801)
    L = np.sin(alpha * np.pi) / (2 * np.pi) / (np.cosh(alpha * u) + np.cos(alpha * np.pi))
    spectrum = RetardationSpectrum(tau=nu * np.exp(u), J=L * (u[1] - u[0]) / K)
    (K_s, nu_s, alpha_s), = fm.spectrum_seeds(spectrum, 1)
    assert K_s == pytest.approx(K, rel=1e-3)
    assert nu_s == pytest.approx(nu, rel=1e-3)
    assert alpha_s == pytest.approx(alpha, abs=2e-3)


def test_objectives_and_their_default():
    t = np.logspace(-3, 2, 20)
    C = 1e-8 * (1 + t)
    sigma = np.full(20, 1e-10)
    assert choose_objective(None, C, sigma).name == "sigma"
    assert choose_objective(None, C, None).name == "relative"
    C_neg = C.copy()
    C_neg[0] = -1e-12
    chosen = choose_objective(None, C_neg, None)
    assert chosen.name == "scaled" and "1 sample(s) with C <= 0" in chosen.reason
    np.testing.assert_allclose(residual_factors(Objective("relative"), t, C, None), 1 / C, rtol=1e-15)
    np.testing.assert_allclose(residual_factors(Objective("scaled"), t, C, None),
                               np.sqrt(fm.log_time_weights(t)) / C.max(), rtol=1e-15)
    np.testing.assert_allclose(residual_factors(Objective("sigma"), t, C, sigma), 1e10, rtol=1e-15)
    for name, data, s, words in [("relative", C_neg, None, "needs C > 0"), ("sigma", C, None, "needs per-point"),
                                 ("log", C, None, "objective must be one of")]:
        with pytest.raises(UserInputError, match=words):
            choose_objective(name, data, s)


def test_thinning_keeps_the_weighted_problem():
    """Merging samples into log-time cells keeps Σ q², Σ q² C and Σ q² ln t per cell."""
    rng = np.random.default_rng(3)
    t = np.sort(rng.uniform(1e-3, 1e3, 5000))
    C = 1e-8 * np.log1p(t) * (1 + 0.01 * rng.standard_normal(t.size))
    q = 1.0 / C
    cells = thin(t, C, q, 200)
    assert cells.thinned and cells.t.size <= 200 and cells.counts.sum() == 5000
    assert np.sum(cells.q**2) == pytest.approx(np.sum(q**2), rel=1e-12)
    assert np.sum(cells.q**2 * cells.C) == pytest.approx(np.sum(q**2 * C), rel=1e-12)
    assert np.all(np.diff(cells.t) > 0)
    short = thin(t[:100], C[:100], q[:100], 200)
    assert not short.thinned and np.array_equal(short.t, t[:100])


# --------------------------------------------------------------------------- recovery: chains
@pytest.mark.parametrize("alpha", ALPHAS)
def test_one_element_recovered_and_auto_picks_one(alpha):
    truth = Chain([FKV(1e5, 0.1, alpha)])
    fit = fm.fit_chain(*synthetic(truth), "auto")
    assert_recovers(fit, truth)


@pytest.mark.parametrize("alpha", ALPHAS)
def test_two_elements_1e7_apart_recovered_and_auto_picks_two(alpha):
    truth = Chain([FKV(2e5, 1e-5, alpha), FKV(1e5, 100.0, alpha)])
    fit = fm.fit_chain(*synthetic(truth), "auto")
    assert_recovers(fit, truth)
    assert fit.criteria[0].bic - fit.criteria[1].bic > 100  # one element is nowhere near


def test_two_elements_1e7_apart_with_different_alphas():
    truth = Chain([FKV(1e5, 1e-4, 1.0), FKV(3e5, 1e3, 0.5)])
    assert_recovers(fm.fit_chain(*synthetic(truth), "auto"), truth)


def test_two_elements_10x_apart_alpha_1_recovered():
    truth = Chain([FKV(2e5, 0.1, 1.0), FKV(1e5, 1.0, 1.0)])
    assert_recovers(fm.fit_chain(*synthetic(truth), "auto"), truth)


@pytest.mark.parametrize("alpha, low_noise", [(0.75, 5e-4), (0.5, 1e-4)])
def test_two_elements_10x_apart_fractional(alpha, low_noise):
    """At 0.5 % noise a fractional pair 10× apart is not identifiable to 3 % in K
    (Fisher bound σ_K1 ≈ 9 % at α = 0.75, 44 % at α = 0.5).  The fitter still finds
    the global optimum, picks N = 2 and reports honest standard errors; at lower
    noise it meets the tolerances."""
    truth = Chain([FKV(2e5, 0.1, alpha), FKV(1e5, 1.0, alpha)])
    fit = fm.fit_chain(*synthetic(truth), "auto")
    assert fit.success and fit.n_elements == 2
    assert fit.criteria[1].rss / 2 <= truth_started_cost(fit, truth) * (1 + 1e-6)
    rel_K1 = fit.params["K_1"].stderr / fit.params["K_1"].value
    assert rel_K1 > K_REL  # the fit says plainly that K_1 is poorly determined
    for got, want, (sk, sn, sa) in zip(fit.chain, truth, _element_stderr(fit)):
        assert abs(got.K_f - want.K_f) <= 3 * sk
        assert abs(got.nu - want.nu) <= 3 * sn
        assert abs(got.alpha - want.alpha) <= 3 * sa
    assert_recovers(fm.fit_chain(*synthetic(truth, noise=low_noise), "auto"), truth)


def _element_stderr(fit):
    d = fit.to_dict()["elements"]
    return [(e["K_f_stderr_N_per_m"], e["nu_stderr_s"], e["alpha_stderr"]) for e in d]


# --------------------------------------------------------------------------- recovery: series terms
FORM_TRUTHS = {
    "chain+spring": Chain([FKV(2e5, 1e-4, 0.7), FKV(1e5, 10.0, 0.9)], C0=2e-6),
    "chain+dashpot": Chain([FKV(2e5, 1e-4, 0.7), FKV(1e5, 10.0, 0.9)], eta=1e8),
    "chain+spring+dashpot": Chain([FKV(2e5, 1e-4, 0.7), FKV(1e5, 10.0, 0.9)], C0=2e-6, eta=1e8),
}


@pytest.mark.parametrize("form", list(FORM_TRUTHS))
def test_spring_and_dashpot_recovered_by_auto(form):
    """An elastic jump and flow: auto (relative objective) picks the form and N and recovers
    every term; the global optimum is reached (cost ≤ the truth-started polish)."""
    truth = FORM_TRUTHS[form]
    t, C = synthetic(truth, t_end=1e4)
    fit = fm.fit_model(t, C)
    assert fit.form == form, fit.report()
    assert fit.objective.name == "relative"
    assert_recovers(fit, truth)
    chosen = [c for c in fit.criteria if c.form == form and c.n_elements == 2][0]
    assert chosen.rss / 2 <= truth_started_cost(fit, truth, Form.parse(form)) * (1 + 1e-6)
    record = json.loads(json.dumps(fit.to_dict(), allow_nan=False))
    if truth.has_flow:
        assert "static_stiffness_N_per_m" not in record and record["terms"]["eta_Ns_per_m"] > 0
        assert record["terms"]["eta_stderr_Ns_per_m"] > 0
    else:
        assert record["static_stiffness_N_per_m"] == pytest.approx(1 / (2e-6 + 1 / 2e5 + 1 / 1e5), rel=0.02)
    if truth.has_spring:
        assert record["terms"]["C0_m_per_N"] == pytest.approx(2e-6, rel=0.03)


# --------------------------------------------------------------------------- global search
def test_global_search_reaches_the_optimum_of_differential_evolution():
    """A hard case: two fractional elements 30× apart with a spring, 1 % noise, searched
    over the whole box by scipy's differential_evolution on the projected problem (the
    linear terms solved at every point).  The fitter's cost is at or below DE's."""
    truth = Chain([FKV(3e5, 0.03, 0.55), FKV(1e5, 1.0, 0.75)], C0=1e-6)
    t = np.logspace(-4, 3, 100)
    rng = np.random.default_rng(11)
    C = truth.compliance(t) * (1 + 0.01 * rng.standard_normal(t.size))
    fit = fm.fit_model(t, C, "chain+spring", 2)
    problem = build_problem(fm.Parameters(), 2, Form(True, False), t, C, 1.0 / C)[0]
    lo, hi = problem.y_bounds()
    de = differential_evolution(lambda y: problem.projection(y).cost, list(zip(lo, hi)), seed=5, tol=1e-8,
                                maxiter=150, popsize=10, polish=False)
    refined = least_squares(lambda y: problem.projection(y).residual, de.x, bounds=(lo, hi), xtol=1e-12, ftol=1e-12)
    assert fit.criteria[0].rss / 2 <= min(de.fun, refined.cost) * (1 + 1e-6)


# --------------------------------------------------------------------------- at bound
def test_bounds_are_honoured_and_a_parameter_at_its_bound_is_held_for_the_errors():
    truth = Chain([FKV(1e5, 0.1, 0.7)])
    t, C = synthetic(truth)
    params = fm.chain_params(1).set("alpha_1", min=0.8, max=1.0)
    fit = fm.fit_chain(t, C, 1, params=params)
    p = fit.params["alpha_1"]
    assert p.value == pytest.approx(0.8, abs=1e-6) and (p.min, p.max) == (0.8, 1.0)
    assert p.at_bound == "lower" and p.stderr is None
    assert "alpha_1" not in fit.correlation_names and len(fit.correlation_names) == 2
    assert all(np.isfinite(fit.params[n].stderr) and fit.params[n].stderr < fit.params[n].value
               for n in ("K_1", "nu_1"))
    assert "at lower bound" in fit.report() and "alpha_1" in " ".join(fit.warnings)
    assert fit.to_dict()["elements"][0]["at_bound"] == ["alpha: lower"]


def test_a_dashpot_the_data_do_not_need_ends_at_its_bound_without_absurd_errors():
    """chain+dashpot forced on data with a long plateau (no flow): η goes to its bound
    (∞, no flow), is reported at bound with no standard error, the model has no flow,
    and every other error is finite and small."""
    truth = Chain([FKV(1e5, 0.1, 1.0)])
    t = np.logspace(-4, 3, 200)
    C = truth.compliance(t) * (1 + 0.005 * np.random.default_rng(1).standard_normal(t.size))
    fit = fm.fit_model(t, C, "chain+dashpot", 1)
    eta = fit.params["eta"]
    assert eta.at_bound == "upper" and eta.stderr is None and not fit.chain.has_flow
    for p in fit.params:
        if p.name != "eta":
            assert p.stderr is not None and 0 < p.stderr < 0.1 * abs(p.value), p
    record = json.loads(json.dumps(fit.to_dict(), allow_nan=False))
    assert record["terms"]["eta_Ns_per_m"] is None and record["terms"]["eta_at_bound"] == "upper"
    assert "e+3" not in fit.report().split("[[Variables]]")[1].split("[[")[0].split("+/-")[-1]


def test_fixed_parameter_is_held_and_the_rest_recovered():
    truth = Chain([FKV(2e5, 1e-5, 0.75), FKV(1e5, 100.0, 0.6)])
    t, C = synthetic(truth)
    fit = fm.fit_chain(t, C, 2, fix={"alpha_2": 0.6})
    assert_recovers(fit, truth)
    p = fit.params["alpha_2"]
    assert (p.value, p.vary, p.stderr) == (0.6, False, None)
    assert "alpha_2" not in fit.correlation_names and len(fit.correlation_names) == 5
    # the classical two-term Kelvin–Voigt fit (both α held at 1) of a close pair
    kv = Chain([FKV(2e5, 0.1, 1.0), FKV(1e5, 1.0, 1.0)])
    fit = fm.fit_chain(*synthetic(kv), "auto", fix={"alpha_1": 1.0, "alpha_2": 1.0})
    assert_recovers(fit, kv, k_rel=0.01, nu_rel=0.01)
    assert [c.n_elements for c in fit.criteria][0] == 2  # naming element 2 means N >= 2


# --------------------------------------------------------------------------- statistics
def test_standard_errors_match_monte_carlo_scatter():
    """With homoscedastic noise (σ = 0.5 % of max C, log-spaced samples, so the
    weights are 1) s²(JᵀJ)⁻¹ is the asymptotic covariance: compare its square root
    with the scatter of 40 seeded fits.  The sample sd of 40 draws has a relative
    standard error ≈ 11 %, hence the 0.7–1.4 band."""
    truth = Chain([FKV(1e5, 0.1, 0.7)])
    t = np.logspace(-7, np.log10(settle_time(truth)), SAMPLES)
    C0 = truth.compliance(t)
    estimates, errors = [], []
    for seed in range(40):
        rng = np.random.default_rng(100 + seed)
        fit = fm.fit_chain(t, C0 + 0.005 * C0.max() * rng.standard_normal(t.size), 1)
        estimates.append([p.value for p in fit.params])
        errors.append([p.stderr for p in fit.params])
    ratio = np.std(estimates, axis=0, ddof=1) / np.mean(errors, axis=0)
    assert np.all((0.7 < ratio) & (ratio < 1.4)), ratio
    corr = fit.correlation
    assert np.allclose(corr, corr.T) and np.allclose(np.diag(corr), 1.0)


# --------------------------------------------------------------------------- checks
def test_non_monotone_data_is_refused_not_forced():
    # an overshoot: C rises 20 % above its final value near t = 0.3 s, then returns
    truth = Chain([FKV(1e5, 0.1, 1.0)])
    t, C = synthetic(truth, t_end=30.0)
    C = C * (1 + 0.2 * np.exp(-np.log(t / 0.3) ** 2))
    fit = fm.fit_chain(t, C, "auto")
    assert not fit.success and not fit.monotone.monotone
    assert fit.message.startswith("fit refused") and "not monotone" in fit.message
    assert any("not monotone" in w for w in fit.warnings)
    assert 0.12 < fit.monotone.drop < 0.2 and 1.0 < fit.monotone.time_s < 30.0
    assert fit.monotone.threshold < 0.03  # what 0.5 % noise allows


def test_poor_representation_fails_the_rms_check():
    truth = Chain([FKV(2e5, 1e-5, 0.75), FKV(1e5, 100.0, 0.75)])
    fit = fm.fit_chain(*synthetic(truth), 1)
    assert not fit.success and "does not represent" in fit.message
    assert fit.rms_residual > fm.RMS_TOLERANCE


# --------------------------------------------------------------------------- API
def test_result_record_and_report():
    truth = Chain([FKV(2e5, 1e-5, 0.75), FKV(1e5, 100.0, 0.75)])
    calls = []
    fit = fm.fit_chain(*synthetic(truth), "auto", progress=lambda d, n, label: calls.append((d, n)))
    record = json.loads(json.dumps(fit.to_dict(), allow_nan=False))
    assert record["n_elements"] == 2 and record["form"] == "chain"
    nus = [e["nu_s"] for e in record["elements"]]
    assert nus == sorted(nus)
    assert {"K_f_N_per_m", "nu_s", "alpha", "K_f_stderr_N_per_m", "nu_stderr_s", "alpha_stderr"} <= set(
        record["elements"][0])
    assert [c["n_elements"] for c in record["criteria"]][:2] == [1, 2]
    assert sum(c["chosen"] for c in record["criteria"]) == 1
    assert record["objective"]["name"] == "scaled" and record["correlations"]["names"]
    text = str(fit)
    for part in ("[[Variables]]", "[[Criteria]]", "[[Correlations]]", "K_1:", "alpha_2:", "+/-", "objective"):
        assert part in text
    done = [d for d, _ in calls]
    assert done == sorted(done) and calls[-1][0] == calls[-1][1]
    assert fit.nfev > 0 and fit.residuals.shape == fit.time_s.shape


def test_parameters_are_immutable_and_checked():
    params = fm.chain_params(2, fix={"alpha_1": 1.0})
    changed = params.set("nu_2", min=1.0, max=10.0)
    assert params["nu_2"].min is None and changed["nu_2"].min == 1.0
    assert params["alpha_1"].vary is False and len(params) == 6
    with pytest.raises(AttributeError):
        params.items = ()
    t, C = synthetic(Chain([FKV(1e5, 0.1, 1.0)]))
    for kwargs, words in [
        ({"fix": {"beta_1": 1.0}}, "unknown parameter"),
        ({"fix": {"alpha_1": 1.5}}, "alpha_1"),
        ({"params": fm.chain_params(1).set("alpha_1", min=0.0)}, "bounds of alpha_1"),
        ({"params": fm.chain_params(1).set("nu_1", vary=False)}, "needs a value"),
        ({"fix": {"K_3": 1e5}, "n": 2}, "names element 3"),
        ({"fix": {"C0": 1e-9}}, "needs a model with a series spring"),
        ({"n": 0}, "n must be"),
        ({"n": "two"}, "n must be"),
        ({"fix": {"alpha_٣": 1.0}}, "unknown parameter"),
    ]:
        n = kwargs.pop("n", 1)
        with pytest.raises(UserInputError, match=words):
            fm.fit_chain(t, C, n, **kwargs)
    with pytest.raises(UserInputError, match="strictly increasing"):
        fm.fit_chain(t[::-1], C, 1)
    with pytest.raises(UserInputError, match="at least 10"):
        fm.fit_chain(t[:9], C[:9], 1)
    with pytest.raises(UserInputError, match="model must be one of"):
        fm.fit_model(t, C, "maxwell")
    with pytest.raises(UserInputError, match="bounds of eta"):
        fm.fit_model(t, C, "chain+dashpot", 1, bounds={"eta": (-1.0, 1.0)})
