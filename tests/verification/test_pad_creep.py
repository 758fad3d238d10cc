"""Viscoelastic pad in time: creep and relaxation closed forms, the initial history of a
state held forever, and the affine interface operator (docs/theory.md, "Pad equations and boundary conditions", "Creep test", "Closed-form checks";
docs/validation.md, "Pad")."""
from __future__ import annotations

import numpy as np
import pytest

from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import (
    PadBoundaryConditions,
    PadMaterial,
    PoroviscoelasticPad,
    geometric_steps,
)
from porolube.pad.prony import PronySeries, creep_compliance_fraction

H_COL, P0 = 1e-2, 1e4
CONFINED = PadBoundaryConditions(left="roller", right="roller", bottom="roller")
# distinct shear and bulk weights, so the confined modulus M(t) = K(t) + 4G(t)/3 mixes them
MIXED = PadMaterial(15e6, 0.3, prony=PronySeries(g=(0.5, 0.2), k=(0.1, 0.3), tau=(0.3, 3.0)), saturated=False)


def _confined_modulus_weights(mat):
    G0, K0 = mat.shear_modulus, mat.bulk_modulus
    M0 = K0 + 4 * G0 / 3
    return (K0 * np.array(mat.prony.k) + 4 / 3 * G0 * np.array(mat.prony.g)) / M0, M0


@pytest.fixture(scope="module")
def column():
    return PoroviscoelasticPad(pad_mesh(1e-3, H_COL, 1, 4), MIXED, CONFINED)


def _confined_creep_error(pad, per_block, order=1):
    w, M0 = _confined_modulus_weights(MIXED)
    load = np.full(pad.n_top, P0)
    state, jump = pad.instantaneous_jump(pad.initial_state(), load)
    res = pad.run(state, geometric_steps(1e-3, 60.0, per_block), load, order=order)
    J = creep_compliance_fraction(w, MIXED.prony.tau, res.times)
    strain = res.displacement.mean(axis=1) / (-P0 * H_COL / M0)
    return np.max(np.abs(strain - J) / J), jump, M0, res


def test_confined_creep_closed_form(column):
    """Step load on a confined dry Prony column: top settlement = P0 H J_M(t), J_M the
    closed-form creep compliance of M(t), within 0.5 % (measured 9e-5) up to 60 s."""
    err, jump, M0, res = _confined_creep_error(column, per_block=10)
    assert np.mean(jump.displacement) == pytest.approx(-P0 * H_COL / M0, rel=1e-12)  # instantaneous M0
    assert err < 5e-3
    assert err < 2e-4
    assert res.solves == res.n_steps


def test_confined_creep_second_order_in_time(column):
    """Linear strain per step → error O(dt²): slope 2 ± 0.25 when every step halves."""
    coarse = _confined_creep_error(column, per_block=10)[0]
    fine = _confined_creep_error(column, per_block=20)[0]
    assert 1.75 < np.log2(coarse / fine) < 2.25


@pytest.mark.parametrize("order, expected", [(1, 2), (2, 2), (3, 3)])
def test_confined_creep_order_of_the_prony_update(column, order, expected):
    """The dry column has no flow, so only the Prony update orders the error: the strain linear
    in each step is second order (BDF orders 1 and 2 keep it), the quadratic through the
    previous step (order 3) third order.  Measured slopes 1.91, 1.97 and 2.94, 2.99."""
    e = [_confined_creep_error(column, per_block, order=order)[0] for per_block in (10, 20, 40)]
    slopes = np.log2(np.array(e[:-1]) / np.array(e[1:]))
    assert np.all(np.abs(slopes - expected) < 0.25), (e, slopes)


def test_confined_relaxation_closed_form(column):
    """Relaxation: the traction history P0 M(t)/M0 (the closed-form relaxation modulus) holds
    the strain at its instantaneous value P0/M0 — exact to round-off, since the strain is
    then constant and the recursion is exact for strains linear in each step."""
    G0, K0 = MIXED.shear_modulus, MIXED.bulk_modulus
    M0 = K0 + 4 * G0 / 3

    def load(t):
        frac = (K0 * MIXED.prony.bulk_fraction(t) + 4 / 3 * G0 * MIXED.prony.shear_fraction(t)) / M0
        return np.full(column.n_top, P0 * frac)

    state, _ = column.instantaneous_jump(column.initial_state(), load(0.0))
    res = column.run(state, geometric_steps(1e-3, 60.0, 5), load)
    strain = res.displacement / (-P0 * H_COL / M0)
    assert np.max(np.abs(strain - 1.0)) < 1e-10
    assert load(res.times[-1])[0] / P0 == pytest.approx(0.3 * 0.33 + 0.5 * 0.67, rel=0.2)  # sanity: relaxed


def _parabolic(x, L, W=600.0):
    return 1.5 * W / L * 4.0 * x * (L - x) / L


@pytest.fixture(scope="module")
def ref_mesh():
    return pad_mesh(25e-3, 6.25e-3, 12, 5, first_dx=0.6e-3, first_dy=0.5e-3)


@pytest.mark.parametrize("material", [
    PadMaterial.reference(permeability=0.0),            # k = 0: only the shear terms act
    PadMaterial.reference(saturated=False),             # dry: g_i = k_i, both scale alike
])
def test_pad_creep_correspondence(ref_mesh, material):
    """Reference pad (docs/theory.md, "Reference parameters"), parabolic load, from rest: with a single relaxation function
    (k = 0: G(t) only; dry with g_i = k_i: G and K alike) the correspondence principle gives
    u(t) = u(0+) · J(t)·G0 exactly; the FE surface deflection matches within 0.5 %."""
    pad = PoroviscoelasticPad(ref_mesh, material)
    load = _parabolic(ref_mesh.x_nodes, ref_mesh.length)
    state, jump = pad.instantaneous_jump(pad.initial_state(), load)
    res = pad.run(state, geometric_steps(1e-3, 50.0, 10), load)
    J = creep_compliance_fraction(material.prony.g, material.prony.tau, res.times)
    expected = J[:, None] * jump.displacement[None, :]
    err = np.max(np.abs(res.displacement - expected)) / np.max(np.abs(expected))
    assert err < 5e-3
    # relaxed limit: the steady (long-time) solution is u(0+)/g∞
    steady = pad.steady_state(load)[1].displacement
    assert np.max(np.abs(steady - jump.displacement / material.prony.g_inf)) < 1e-10 * np.max(np.abs(steady))


def test_creep_from_state_held_forever(ref_mesh):
    """From the steady state under P1 (history consistent with P1 held forever), a step to
    P2 = 1.02 P1: the first response is the instantaneous one, then
    u(t) = u∞(P1) + u0(P2 − P1) J(t) G0 (dry reference pad, g_i = k_i), within 0.5 %."""
    pad = PoroviscoelasticPad(ref_mesh, PadMaterial.reference(saturated=False))
    P1 = _parabolic(ref_mesh.x_nodes, ref_mesh.length)
    P2 = 1.02 * P1
    held, resp1 = pad.steady_state(P1)
    assert np.all(held.history == 0.0)
    inst = pad.instantaneous_operator()
    du0 = inst.displacement(P2 - P1)
    # a very short first step from the held state is the instantaneous response
    tiny, r_tiny = pad.step(held, 1e-9, P2)
    assert np.max(np.abs(r_tiny.displacement - resp1.displacement - du0)) < 1e-6 * np.max(np.abs(du0))
    state, jump = pad.instantaneous_jump(held, P2)
    # the slowest retardation time is ≈ 40 s (longer than every τ_i): run to 1000 s
    res = pad.run(state, geometric_steps(1e-3, 1000.0, 10), P2)
    J = creep_compliance_fraction(pad.material.prony.g, pad.material.prony.tau, res.times)
    expected = resp1.displacement[None, :] + J[:, None] * du0[None, :]
    err = np.max(np.abs(res.displacement - expected)) / np.max(np.abs(du0))
    assert err < 5e-3
    # and it ends at the steady state under P2
    final = pad.steady_state(P2)[1].displacement
    assert np.max(np.abs(res.displacement[-1] - final)) < 1e-6 * np.max(np.abs(final))


@pytest.mark.parametrize("material, method", [
    (PadMaterial.reference(permeability=1e-14), "direct"),
    (PadMaterial.reference(permeability=1e-14), "modal"),
    (PadMaterial.reference(permeability=0.0), "direct"),
    (PadMaterial.reference(permeability=0.0), "scaled"),
    (PadMaterial.reference(saturated=False), "direct"),
    (PadMaterial.reference(saturated=False), "scaled"),
])
def test_interface_operator_matches_step(ref_mesh, material, method):
    """A·P + b reproduces step(state, dt, P) to round-off; the steady and instantaneous
    operators reproduce steady_state and instantaneous_jump."""
    pad = PoroviscoelasticPad(ref_mesh, material, step_method=method)
    assert pad.step_method == method
    P1 = _parabolic(ref_mesh.x_nodes, ref_mesh.length)
    held, _ = pad.steady_state(P1)
    state, _ = pad.step(held, 0.05, 1.1 * P1)  # a state with non-zero history
    P = 1.05 * P1 + 500.0 * np.sin(np.pi * ref_mesh.x_nodes / ref_mesh.length) ** 2
    op = pad.interface_operator(state, 0.2)
    _, resp = pad.step(state, 0.2, P)
    scale_u = np.max(np.abs(resp.displacement))
    assert np.max(np.abs(op.displacement(P) - resp.displacement)) < 1e-10 * scale_u
    scale_q = max(np.max(np.abs(resp.flux)), 1e-300)
    assert np.max(np.abs(op.flux(P) - resp.flux)) <= 1e-9 * scale_q
    ss = pad.steady_operator()
    _, r_ss = pad.steady_state(P)
    assert np.max(np.abs(ss.displacement(P) - r_ss.displacement)) < 1e-10 * np.max(np.abs(r_ss.displacement))
    assert np.max(np.abs(ss.flux(P) - r_ss.flux)) <= 1e-9 * max(np.max(np.abs(r_ss.flux)), 1e-300)
    inst = pad.instantaneous_operator()
    _, r_j = pad.instantaneous_jump(state, P)
    du = r_j.displacement - state.u[pad.ops.top_uy]
    assert np.max(np.abs(inst.displacement(P - 1.1 * P1) - du)) < 1e-9 * np.max(np.abs(du))
    if method != "direct":
        return  # no factorisation per Δt to cache (test_pad_modal.py)
    # the dense operator is cached per dt: a second call costs one solve, no factorisation
    f0 = pad.counters.factorizations
    pad.interface_operator(state, 0.2)
    assert pad.counters.factorizations == f0
    # forgetting the small steps drops Δt = 0.05 s only; Δt = 0.2 s stays cached
    assert pad.forget(dt_below=0.1) == 1
    pad.step(state, 0.2, P)
    assert pad.counters.factorizations == f0


def test_consistent_flux_conserves_volume(ref_mesh):
    """Sealed walls, k > 0: the summed consistent nodal flux equals minus the rate of change
    of ∫ u_y dx over the surface (incompressible constituents), to round-off."""
    from skfem import ElementQuad2, ElementVector, FacetBasis, Functional

    bcs = PadBoundaryConditions(left_drained=False, right_drained=False)
    pad = PoroviscoelasticPad(ref_mesh, PadMaterial.reference(permeability=1e-13), bcs)
    P = _parabolic(ref_mesh.x_nodes, ref_mesh.length)
    fb = FacetBasis(ref_mesh.mesh, ElementVector(ElementQuad2()), facets="top", intorder=4)
    surface_volume = Functional(lambda w: w["u"][1])

    state = pad.initial_state()
    for dt in (1e-4, 1e-2, 1.0):
        new, resp = pad.step(state, dt, P)
        dV = (surface_volume.assemble(fb, u=fb.interpolate(new.u))
              - surface_volume.assemble(fb, u=fb.interpolate(state.u)))
        assert np.sum(resp.flux) == pytest.approx(-dV / dt, rel=1e-9)
        state = new
    # fluid is pushed out of the pad where it is loaded (flux > 0 into the film), and the
    # steady state has no net flow through a sealed pad
    assert np.sum(resp.flux) > 0
    assert abs(np.sum(pad.steady_state(P)[1].flux)) < 1e-12 * np.max(np.abs(resp.flux))
