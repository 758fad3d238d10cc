"""Time discretisation of the pad's steps: the variable-step BDF rules, the Prony update that
matches them, and the projected modal stepper against the direct sparse-LU path.

* StepRule: the rate (x − x̂)/Δ is exact for polynomials of degree ≤ k on any grid, the BDF2
  and BDF3 weights are the textbook ones, and the error factor gives the textbook constants.
* hereditary_weights: the quadratic-strain update against adaptive quadrature, and its
  limit for a strain linear in the step.
* ModalCreepStepper (projected coordinates, no full fields) and the full-field modal step
  against the direct path, orders 1–3, over steps from 1e-7 s to 1e3 s: to 1e-10 or better.
"""
from __future__ import annotations

import dataclasses

import mpmath as mp
import numpy as np
import pytest

from porolube.errors import UserInputError
from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import PadMaterial, PoroviscoelasticPad
from porolube.pad.prony import hereditary_weights, update_coefficients
from porolube.pad.stepping import FieldStepper, ModalCreepStepper, ScaledCreepStepper, StepRule

L, H = 25e-3, 6.25e-3


def test_bdf_rates_are_exact_for_polynomials_of_their_order():
    rng = np.random.default_rng(4)
    for order in (1, 2, 3):
        for _ in range(5):
            steps = rng.uniform(0.2, 3.0, order)       # Δt, Δt_{n−1}, … : arbitrary ratios
            rule = StepRule.bdf(steps[0], tuple(steps[1:]))
            t = -np.concatenate([[0.0], np.cumsum(steps)])   # t_{n+1} = 0, t_n, …
            for degree in range(order + 1):
                c = rng.standard_normal(degree + 1)
                y = np.polyval(c, t)
                exact = np.polyval(np.polyder(c), 0.0) if degree else 0.0
                rate = (y[0] - rule.base(*y[1:])) / rule.flow_dt
                assert rate == pytest.approx(exact, abs=1e-12 * (1 + abs(exact)))
            assert sum(rule.weights) == pytest.approx(1.0, rel=1e-14)


def test_bdf_weights_and_error_constants():
    # BDF2, variable step: Δ = (1 + ω)Δt/(1 + 2ω), c = ((1 + ω)²/(1 + 2ω), −ω²/(1 + 2ω))
    w = 0.3
    r = StepRule.bdf2(0.3, 1.0)
    assert r.flow_dt == pytest.approx((1 + w) * 0.3 / (1 + 2 * w), rel=1e-14)
    assert r.weights == pytest.approx(((1 + w) ** 2 / (1 + 2 * w), -w * w / (1 + 2 * w)), rel=1e-14)
    # constant steps: BDF2 LTE = −(2/9) h³ y‴, BDF3: weights 18/11, −9/11, 2/11, Δ = 6h/11, LTE = −(3/22) h⁴ y⁗
    h = 0.7
    assert StepRule.bdf2(h, h).error_factor() / 6.0 == pytest.approx(-2.0 / 9.0 * h**3, rel=1e-12)
    r3 = StepRule.bdf(h, (h, h))
    assert r3.order == 3 and r3.flow_dt == pytest.approx(6 * h / 11, rel=1e-14)
    assert r3.weights == pytest.approx((18 / 11, -9 / 11, 2 / 11), rel=1e-13)
    assert r3.error_factor() / 24.0 == pytest.approx(-3.0 / 22.0 * h**4, rel=1e-12)
    assert StepRule.euler(h).order == 1 and StepRule.euler(h).flow_dt == h
    with pytest.raises(UserInputError, match="positive"):
        StepRule.euler(0.0)
    with pytest.raises(UserInputError, match="order"):
        StepRule.bdf(1.0, (1.0, 1.0, 1.0))


@pytest.mark.parametrize("tau", [1e-4, 0.3, 1.0, 1.2, 40.0, 1e5])
def test_quadratic_prony_update_against_quadrature(tau):
    """H_{n+1} = a H_n + b₊ ε_{n+1} + b₀ ε_n + b₋ ε_{n−1} is ∫ e^(−(t−s)/τ) ε̇ ds for the quadratic
    through the three strains (30-digit quadrature; to 1e-13), and the linear update without a
    previous step."""
    dt, dtp = 1.0, 0.45
    t1, t0, tm = 0.0, -dt, -dt - dtp
    a, bp, b0, bm = hereditary_weights([tau], dt, dtp)
    assert a[0] == pytest.approx(np.exp(-dt / tau), rel=1e-15)
    for k, got in enumerate((bm[0], b0[0], bp[0])):
        e = np.zeros(3)
        e[k] = 1.0            # unit strain at t_{n−1}, t_n, t_{n+1} in turn
        d1, dp = (e[2] - e[1]) / dt, (e[1] - e[0]) / dtp
        d2 = (d1 - dp) / (t1 - tm)
        mp.mp.dps = 30
        ref = float(mp.quad(lambda x: mp.exp(-(t1 - x) / tau) * (d1 + (2 * x - t0 - t1) * d2),
                            [t0, max(t0, t1 - 40 * tau), t1]))
        assert got == pytest.approx(ref, rel=1e-13, abs=1e-16)
    a1, b = update_coefficients([tau], dt)
    linear = hereditary_weights([tau], dt)
    for got, want in zip(linear, (a1, b, -b, np.zeros(1))):
        assert np.array_equal(got, want)


@pytest.fixture(scope="module")
def mesh():
    return pad_mesh(L, H, 16, 5, first_dx=0.3e-3, first_dy=0.3e-3)


def _pressure(x):
    return 4.0e5 * (x / L) * (1.0 - x / L) * (1.0 + 0.3 * np.sin(7.0 * x / L))


@pytest.mark.parametrize("order", [1, 2, 3])
def test_projected_modal_steps_equal_direct_steps(mesh, order):
    """Steps doubling from 1e-7 s to 50 s (a rejected-step-like shrink by 5 included; the creep
    caps the ratio at 2, within BDF3's zero stability) with the pressure changing each step:
    the projected stepper's interface matrix, offset and surface displacement agree with the
    direct sparse-LU path of the same rule to ≤ 1e-10.  The flux is a difference B(u − û)/Δ
    of nearly equal fields in both paths, so it is compared on the scale Σ|c_j| |B u|/Δ of what cancels."""
    mat = PadMaterial.reference(1e-15)
    modal = PoroviscoelasticPad(mesh, mat, step_method="modal", setup_cache=None)  # counts its own set-up
    direct = PoroviscoelasticPad(mesh, mat, operators=modal.ops, step_method="direct")
    P = _pressure(modal.x_top)
    held, _ = direct.steady_state(0.97 * P)
    projected, fields = ModalCreepStepper(modal, held), FieldStepper(direct, held)
    n = modal.n_top
    doubling = 1e-7 * 2.0 ** np.arange(30)
    dts = np.concatenate([doubling[:12], [0.2 * doubling[11]], doubling[12:]])
    for k, dt in enumerate(dts):
        Pk = P * (1.0 + 0.01 * k) + 2e3 * np.sin(k * modal.x_top / L)
        (om, rm), (od, rd) = projected.prepare(dt, order), fields.prepare(dt, order)
        assert rm == rd and rm.order == min(order, k + 1)
        cancels = rm.weight_sum_abs * np.max(np.abs((direct.ops.coupling @ fields.state.u)[direct.ops.top_vertices])) / rm.flow_dt
        for rows, scale in ((slice(0, n), 0.0), (slice(n, 2 * n), cancels)):
            assert np.max(np.abs(om.matrix[rows] - od.matrix[rows])) <= 1e-10 * np.max(np.abs(od.matrix[rows]))
            assert np.max(np.abs(om.offset[rows] - od.offset[rows])) <= 1e-10 * max(np.max(np.abs(od.offset[rows])), scale)
        sm, sd = projected.accept(Pk), fields.accept(Pk)
        assert np.max(np.abs(sm.displacement - sd.displacement)) <= 1e-10 * np.max(np.abs(sd.displacement))
        assert np.max(np.abs(sm.flux - sd.flux)) <= 1e-10 * cancels
        # the step is the affine map it announced
        assert np.max(np.abs(om.displacement(Pk) - sm.displacement)) <= 1e-12 * np.max(np.abs(sm.displacement))
        assert sm.t == sd.t == projected.t
    assert modal.counters.factorizations == 1   # the modal set-up only; no solve per step


def test_full_field_modal_bdf3_steps_equal_direct_steps(mesh):
    mat = PadMaterial.reference(1e-14)
    modal = PoroviscoelasticPad(mesh, mat, step_method="modal")
    direct = PoroviscoelasticPad(mesh, mat, operators=modal.ops, step_method="direct")
    P = _pressure(modal.x_top)
    s0, _ = direct.steady_state(P)
    dts = 1e-6 * 2.0 ** np.arange(26)
    a = modal.run(s0, dts, 1.02 * P, order=3)
    b = direct.run(s0, dts, 1.02 * P, order=3)
    assert np.max(np.abs(a.displacement - b.displacement)) <= 1e-10 * np.max(np.abs(b.displacement))
    assert np.max(np.abs(a.flux - b.flux)) <= 1e-10 * np.max(np.abs(b.flux))
    # the Prony fields H_i are combinations of displacements (and decay below them): u's scale
    u_scale = np.max(np.abs(b.final_state.u))
    for f, scale in (("u", u_scale), ("p", np.max(np.abs(b.final_state.p))), ("history", u_scale)):
        x, y = getattr(a.final_state, f), getattr(b.final_state, f)
        assert np.max(np.abs(x - y)) <= 1e-10 * scale


def test_projected_steppers_need_their_step_methods(mesh):
    scaled = PoroviscoelasticPad(mesh, PadMaterial.reference(0.0))
    with pytest.raises(UserInputError, match="modal"):
        ModalCreepStepper(scaled, scaled.initial_state())
    unequal = dataclasses.replace(PadMaterial.reference(1e-15),
                                  prony=dataclasses.replace(PadMaterial.reference().prony, k=(0.1, 0.1, 0.1, 0.1)))
    direct = PoroviscoelasticPad(mesh, unequal)
    assert direct.step_method == "direct"
    with pytest.raises(UserInputError, match="scaled"):
        ScaledCreepStepper(direct, direct.initial_state())
    assert isinstance(direct.creep_stepper(direct.initial_state()), FieldStepper)


@pytest.mark.parametrize("material", [PadMaterial.reference(0.0), PadMaterial.reference(saturated=False)],
                         ids=["nonporous", "dry"])
@pytest.mark.parametrize("order", [1, 2, 3])
def test_scaled_steps_in_instantaneous_coordinates_equal_direct_steps(mesh, material, order):
    """k = 0 and the dry pad (g_i = k_i): the creep stepper in the n_top coordinates of the
    instantaneous response equals the direct path's steps of the same rule to ≤ 1e-10 (steps
    growing by 1.5, one shrink by 5; measured ≤ 2.5e-13).  At a sustained ratio of 2 the direct
    path's own incompressibility, carried by the BDF3 recursion B u = B û, drifts by 3e-14 and
    the two differ by 1e-10 there; the projected fields are divergence-free by construction."""
    pad = PoroviscoelasticPad(mesh, material, setup_cache=None)
    direct = PoroviscoelasticPad(mesh, material, operators=pad.ops, step_method="direct")
    P = _pressure(pad.x_top)
    held, _ = direct.steady_state(0.97 * P)
    stepper = pad.creep_stepper(held)
    assert isinstance(stepper, ScaledCreepStepper)
    fields = FieldStepper(direct, held)
    grow = 1e-7 * 1.5 ** np.arange(45)
    dts = np.concatenate([grow[:15], [0.2 * grow[14]], grow[15:]])
    f0 = pad.counters
    n = pad.n_top
    for k, dt in enumerate(dts):
        Pk = P * (1.0 + 0.01 * k) + 2e3 * np.sin(k * pad.x_top / L)
        (oa, ra), (ob, rb) = stepper.prepare(dt, order), fields.prepare(dt, order)
        assert ra == rb
        assert np.max(np.abs(oa.matrix[:n] - ob.matrix[:n])) <= 1e-10 * np.max(np.abs(ob.matrix[:n]))
        assert np.max(np.abs(oa.offset[:n] - ob.offset[:n])) <= 1e-10 * np.max(np.abs(ob.offset[:n]))
        assert np.all(oa.matrix[n:] == 0) and np.all(ob.matrix[n:] == 0)  # no flow
        sa, sb = stepper.accept(Pk), fields.accept(Pk)
        assert np.max(np.abs(sa.displacement - sb.displacement)) <= 1e-10 * np.max(np.abs(sb.displacement))
    assert pad.counters == f0  # no factorisation and no solve per step


def test_scaled_stepper_refuses_a_state_outside_the_span(mesh):
    pad = PoroviscoelasticPad(mesh, PadMaterial.reference(0.0))
    held, _ = pad.steady_state(_pressure(pad.x_top))
    bent = dataclasses.replace(held, u=held.u + 1e-9 * np.sin(np.arange(pad.n_u)))
    with pytest.raises(ValueError, match="span"):
        ScaledCreepStepper(pad, bent)
    assert isinstance(pad.creep_stepper(bent), FieldStepper)  # the creep falls back to the fields
