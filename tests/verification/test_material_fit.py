"""fit_material on synthetic data made from stated models, with noise: recovery, ramps, joint fits.

* every family from every data kind (relaxation, creep, oscillation, a ramp–hold–release
  strain history), 1 % noise: each parameter within 4 of its standard errors of the truth
  and the relative RMS at the noise (three combinations say nothing about one parameter:
  a parallel dashpot is an impulse in G(t); each is reported at a bound, not as a value);
* a creep test whose stress ramps over 0.5 s: fitted with the ramp, every parameter within
  2 %; treated as an ideal step (all data, or only after the ramp with the time origin at
  its middle), biased by more than 2 % (measured 193 % and 6.6 % in G);
* a joint fit of an oscillation and a creep curve of one material recovers it; a held
  parameter stays held; ``auto`` chooses the model the data were made from.
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.errors import UserInputError
from porolube.rheology.material_fit import Dataset, fit_material
from porolube.rheology.observations import Observation, history_fitted
from porolube.rheology.springpots import build

TRUTH = {
    "springpot": dict(V=1e3, alpha=0.5),
    "maxwell": dict(G=1e3, eta=1e3),
    "kelvin_voigt": dict(G=1e3, eta=1e3),
    "standard_linear_solid": dict(G_e=5e2, G=1e3, eta=1e3),
    "fractional_maxwell_gel": dict(G=1e3, V=1e3, alpha=0.5),
    "fractional_maxwell_liquid": dict(G=1e3, beta=0.3, eta=1e3),
    "fractional_kelvin_voigt_solid": dict(G=1e3, V=1e3, alpha=0.5),
    "fractional_kelvin_voigt_liquid": dict(G=1e3, beta=0.3, eta=1e3),
    "fractional_maxwell": dict(V=1e3, alpha=0.8, G=1e3, beta=0.3),
    "fractional_kelvin_voigt": dict(V=1e3, alpha=0.8, G=1e3, beta=0.2),
    "fractional_zener_solid": dict(G_e=5e2, G=1e3, V=1e3, alpha=0.5),
    "fractional_zener_liquid": dict(G_e=5e2, G=1e3, beta=0.4, eta=1e3),
    "fractional_zener_liquid_dashpot": dict(eta_e=1e2, G=1e3, beta=0.4, eta=1e3),
    "fractional_zener_spring": dict(G_e=5e2, V=1e3, alpha=0.8, G=1e3, beta=0.3),
    "fractional_zener": dict(K=2e2, kappa=0.1, V=1e3, alpha=0.8, G=1e3, beta=0.4),
}
KINDS = ("relaxation", "creep", "oscillation", "history")
#: what a data kind cannot see: a dashpot in parallel is an impulse at t = 0 in G(t)
UNSEEN = {("kelvin_voigt", "relaxation"): "eta", ("fractional_kelvin_voigt_liquid", "relaxation"): "eta",
          ("fractional_zener_liquid_dashpot", "relaxation"): "eta_e"}
#: six parameters from one ramp-hold-release history at 1 % noise: the fit reaches the noise,
#: the parameters are not identified (alpha runs to its bound)
NOT_IDENTIFIED = {("fractional_zener", "history")}
NOISE = 0.01


def synthetic(kind: str, model, rng) -> Observation:
    if kind in ("relaxation", "creep"):
        t = np.logspace(-2, 2, 60)
        y = model.relaxation(t) if kind == "relaxation" else model.creep(t)
        return Observation(kind, t, y * (1 + NOISE * rng.standard_normal(t.size)))
    if kind == "oscillation":
        w = np.logspace(-2, 2, 40)
        g = model.impedance(w)
        y = np.concatenate([g.real, g.imag])
        return Observation(kind, w, y * (1 + NOISE * rng.standard_normal(y.size)))
    t = np.linspace(0, 40, 400)
    strain = np.interp(t, [0, 0.5, 20, 20.5, 40], [0, 0.01, 0.01, 0, 0])
    y = Observation("history", t, np.zeros(t.size), control="strain", input=strain).predict(model)
    y = y + NOISE * np.max(np.abs(y)) * rng.standard_normal(t.size)
    return Observation("history", t, y, control="strain", input=strain, fitted=history_fitted(t, strain))


@pytest.mark.slow
@pytest.mark.parametrize("name", list(TRUTH))
@pytest.mark.parametrize("kind", KINDS)
def test_every_family_is_recovered_from_every_data_kind(name, kind):
    truth = TRUTH[name]
    rng = np.random.default_rng(100 * list(TRUTH).index(name) + KINDS.index(kind))
    fit = fit_material([Dataset(synthetic(kind, build(name, truth), rng))], name)
    assert fit.relative_rms[0] <= 1.3 * NOISE, fit.relative_rms
    if (name, kind) in NOT_IDENTIFIED:
        return
    for p in fit.parameters:
        if UNSEEN.get((name, kind)) == p.name:
            assert p.at_bound is not None and p.stderr is None, p  # said, not given as a value
            continue
        assert p.stderr is not None, p
        assert abs(p.value - truth[p.name]) <= 4 * p.stderr, (p, truth[p.name])


def test_a_ramp_is_recovered_within_2_percent_where_an_ideal_step_is_biased():
    truth = dict(G_e=5e2, G=1e3, V=1e3, alpha=0.5)
    model = build("fractional_zener_solid", truth)
    rng = np.random.default_rng(3)
    t = np.logspace(-2, 2, 120)
    C = Observation("creep", t, np.zeros(t.size), ramp_s=0.5).predict(model) * (1 + 0.005 * rng.standard_normal(t.size))

    def bias(obs):
        fit = fit_material([Dataset(obs)], "fractional_zener_solid")
        return {k: abs(v - truth[k]) / truth[k] for k, v in fit.values.items()}

    with_ramp = bias(Observation("creep", t, C, ramp_s=0.5))
    assert max(with_ramp.values()) <= 0.02, with_ramp  # measured 0.5 % (V)
    step = bias(Observation("creep", t, C))
    assert max(step.values()) > 0.5, step  # measured 193 % in G, α at its bound
    after = t >= 0.5
    shifted = bias(Observation("creep", t[after] - 0.25, C[after]))
    assert max(shifted.values()) > 0.02, shifted  # measured 6.6 % in G


def test_a_joint_fit_of_an_oscillation_and_a_creep_curve():
    truth = dict(G_e=5e2, G=1e3, V=1e3, alpha=0.5)
    model = build("fractional_zener_solid", truth)
    rng = np.random.default_rng(11)
    osc = synthetic("oscillation", model, rng)
    creep = synthetic("creep", model, rng)
    fit = fit_material([Dataset(osc, 1.0, "osc"), Dataset(creep, 2.0, "creep")], "fractional_zener_solid")
    assert fit.success and len(fit.relative_rms) == 2 and max(fit.relative_rms) <= 1.3 * NOISE
    for p in fit.parameters:
        assert abs(p.value - truth[p.name]) <= 4 * p.stderr, p
    # a weight counts: the creep curve alone given weight 1e6 fits it as well as alone
    heavy = fit_material([Dataset(osc, 1e-6), Dataset(creep, 1.0)], "fractional_zener_solid")
    only = fit_material([Dataset(creep)], "fractional_zener_solid")
    assert heavy.relative_rms[1] == pytest.approx(only.relative_rms[0], rel=1e-3)


def test_held_and_bounded_parameters():
    truth = dict(G_e=5e2, G=1e3, V=1e3, alpha=0.5)
    obs = synthetic("oscillation", build("fractional_zener_solid", truth), np.random.default_rng(5))
    fit = fit_material([Dataset(obs)], "fractional_zener_solid", fix={"alpha": 0.5}, bounds={"G_e": (400.0, 450.0)})
    p = {q.name: q for q in fit.parameters}
    assert p["alpha"].value == 0.5 and not p["alpha"].vary and p["alpha"].stderr is None
    assert p["G_e"].value == pytest.approx(450.0, rel=1e-12) and p["G_e"].at_bound == "upper"
    with pytest.raises(UserInputError, match="has no parameter 'kappa'"):
        fit_material([Dataset(obs)], "fractional_zener_solid", fix={"kappa": 0.5})
    with pytest.raises(UserInputError, match="model must be auto"):
        fit_material([Dataset(obs)], "burgers")


@pytest.mark.parametrize("name, kind", [("fractional_zener_solid", "oscillation"), ("fractional_maxwell", "relaxation"),
                                        ("fractional_kelvin_voigt_solid", "creep")])
def test_auto_chooses_the_family_the_data_came_from(name, kind):
    fit = fit_material([Dataset(synthetic(kind, build(name, TRUTH[name]), np.random.default_rng(21)))], "auto")
    assert fit.success and fit.spec.name in (name, "chain+spring" if name == "fractional_zener_solid" else name)
    assert fit.relative_rms[0] <= 1.3 * NOISE


def test_an_outlier_in_an_oscillation_fails_a_least_squares_fit_and_a_robust_loss_takes_it():
    truth = dict(G_e=5e2, G=1e3, V=1e3, alpha=0.5)
    obs = synthetic("oscillation", build("fractional_zener_solid", truth), np.random.default_rng(8))
    y = obs.y.copy()
    y[52] *= 30.0  # G″ at the 13th frequency
    bad = Observation("oscillation", obs.x, y)
    fit = fit_material([Dataset(bad)], "fractional_zener_solid")
    assert not fit.success and "outlier" in fit.message and [o.index for _, o in fit.outliers] == [52]
    robust = fit_material([Dataset(bad)], "fractional_zener_solid", loss="cauchy")
    assert robust.success
    for p in robust.parameters:
        assert abs(p.value - truth[p.name]) / truth[p.name] <= 0.05, p
