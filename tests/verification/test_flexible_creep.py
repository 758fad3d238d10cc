"""Verification of the flexible-pad creep test (docs/theory.md, "Creep test"): balances at every step, time orders.

Every accepted step must conserve the film's mass (inlet = outlet + leakage into the pad
+ change of film volume) and carry W + ΔW, to solver tolerance, for every integrator.  The
compliance starts at zero (no instantaneous displacement through an incompressible film)
and grows.  The stiff-pad limit is checked against the rigid creep solver.  On prescribed
log-time grids the integrators converge at their orders (backward Euler 1, BDF2 2, BDF3 3),
and backward Euler extrapolated to zero step equals BDF3 at fine steps.  Short runs on
coarse graded meshes keep this fast; docs/validation.md has the converged numbers.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from porolube.coupled.creep import creep
from porolube.coupled.flexible import flexible_bearing, rigid_counterpart
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.coupled.flexible_creep import flexible_creep
from porolube.coupled.steady import solve_steady
from porolube.errors import UserInputError
from porolube.pad.poroviscoelastic import PadMaterial

L, H, TILT, MU, U, W = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02, 600.0


def bearing(k=0.0, nx=16, ny=5, youngs=15e6, saturated=True, **kw):
    material = dataclasses.replace(PadMaterial.reference(k, saturated=saturated), youngs_modulus=youngs)
    return flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, material=material,
                            nx=nx, ny=ny, **kw)


@pytest.fixture(scope="module", params=[(0.0, True, "auto"), (1e-15, True, "auto"), (0.0, False, "auto"),
                                        (1e-15, True, "euler"), (1e-15, True, "bdf2")],
                ids=["nonporous", "porous_k1e-15", "dry", "porous_euler", "porous_bdf2"])
def short_creep(request):
    k, saturated, integrator = request.param
    b = bearing(k, saturated=saturated)
    steady = solve_flexible_steady(b, W)
    return b, steady, flexible_creep(b, steady, 0.02 * W, t_end=20.0, time_tol=1e-2, integrator=integrator)


def test_mass_is_conserved_at_every_step(short_creep):
    _, _, c = short_creep
    assert c.steps > 20
    # (inlet − outlet − leakage − d(film volume)/dt)/inlet
    # to solver tolerance: 1e-6 of the inlet flow, or the Newton tolerance of the steps so
    # short (Δt ≪ 1e-7 s, after a rejection) that round-off in the squeeze term floors it
    assert np.all(c.mass_tolerance > 0)  # a bound, whatever the sign of the inlet flow
    bound = np.maximum(1e-6, c.mass_tolerance)
    assert np.all(np.abs(c.mass_imbalance) <= bound), np.max(np.abs(c.mass_imbalance) / bound)
    assert np.max(np.abs(c.mass_imbalance[np.diff(c.t) >= 1e-7])) < 1e-6
    # and the squeeze term is not trivially zero: the film really changes
    assert np.max(np.abs(c.film_volume_rate)) > 1e-4 * abs(c.inlet_flow[0])


def test_load_is_balanced_at_every_step(short_creep):
    _, _, c = short_creep
    assert np.max(np.abs(c.load_imbalance)) < 1e-12


def test_compliance_starts_at_zero_and_grows(short_creep):
    b, steady, c = short_creep
    assert c.C[0] == 0.0
    assert c.h_o[-1] < steady.h_o  # more load, thinner film
    if b.pad.material.saturated:
        # after the first step of 1e-7 s the slider has barely moved (for the porous pad the
        # first step's jump is a wall-mesh artefact that shrinks with the wall cell: see below)
        assert c.D[1] < 5e-3 * c.D[-1]
    # the dry pad's first step takes most of its early, very fast compression: the jump
    # shrinks with the outlet corner cell (docs/validation.md, "Flexible pads")


def test_stiff_pad_creep_approaches_the_rigid_creep():
    # E0 × 1e4: the pad barely deflects, so C(t) must approach the rigid Kelvin–Voigt response
    b = bearing(0.0, youngs=15e6 * 1e4)
    steady = solve_flexible_steady(b, W)
    c = flexible_creep(b, steady, 0.02 * W, time_tol=1e-3, settle_tol=1e-4)
    rb = rigid_counterpart(b)
    rs = solve_steady(rb, W)
    rc = creep(rb, rs, 0.02 * W, time_tol=1e-5)
    assert c.success and rc.success
    assert c.C[-1] == pytest.approx(rc.C[-1], rel=2e-3)
    t_half = np.interp(0.5 * rc.C[-1], rc.C, rc.t)  # ~ τ ln 2
    C_mid = np.interp(np.log(t_half), np.log(c.t[1:]), c.C[1:])
    assert C_mid == pytest.approx(0.5 * rc.C[-1], rel=2e-2)
    # and the fit: one element with the rigid pad's stiffness and time constant
    from porolube.rheology.fitting import fit_chain

    flex, rigid = (fit_chain(t, C, 1).chain.elements[0] for t, C in ((c.t, c.C), (rc.t, rc.C)))
    assert flex.K_f == pytest.approx(rigid.K_f, rel=5e-3)
    assert flex.nu == pytest.approx(rigid.nu, rel=3e-2)
    assert flex.alpha == pytest.approx(rigid.alpha, abs=2e-2)


def test_porous_first_step_jump_shrinks_with_the_wall_cell():
    # The drained walls (p = 0) meet the loaded surface at the corners: a wall cell of size δ
    # drains within the first step, so C(t_1) jumps by O(δ).  The jump is spurious and must
    # vanish linearly as δ → 0, while C at 1 ms converges.
    first = np.array([80e-6, 20e-6, 5e-6])
    jump, later = [], []
    for dx in first:
        material = PadMaterial.reference(1e-15)
        b = flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, material=material,
                             nx=16, ny=5, first_dx=float(dx))
        steady = solve_flexible_steady(b, W)
        c = flexible_creep(b, steady, 0.02 * W, t_end=1e-3, time_tol=1e-2)
        jump.append(c.C[1])
        later.append(c.C[-1])
    slope = np.polyfit(np.log(first), np.log(jump), 1)[0]
    assert slope > 0.8, (jump, slope)
    assert abs(later[2] - later[1]) < 0.5 * abs(later[1] - later[0]), later


def test_integrator_choice_and_errors():
    b = bearing(1e-15, setup_cache=None)  # counts its own set-up
    steady = solve_flexible_steady(b, W)
    c = flexible_creep(b, steady, 0.02 * W, t_end=1e-4, time_tol=1e-2)
    assert c.integrator == "bdf3" and c.to_dict()["integrator"] == "bdf3"  # "auto" on a modal pad
    # the projected modal steps: the set-up's one factorisation and its blocked solves, nothing per step
    assert c.pad_factorizations == 1 and c.pad_solves == b.pad.modal_pieces().solves
    with pytest.raises(UserInputError, match="integrator"):
        flexible_creep(b, steady, 0.02 * W, integrator="rk4")
    with pytest.raises(UserInputError, match="step_sizes"):
        flexible_creep(b, steady, 0.02 * W, step_sizes=[1e-7, -1.0])


def _log_grid(per_decade: int, t_end: float = 1.0, t_first: float = 1e-7) -> np.ndarray:
    """Step sizes of the times t_first · 10^(n/N), n = 0 … (nested when N doubles) (s)."""
    n = int(round(per_decade * np.log10(t_end / t_first)))
    return np.diff(np.concatenate([[0.0], t_first * 10.0 ** (np.arange(n + 1) / per_decade)]))


@pytest.fixture(scope="module")
def prescribed():
    """C(t) of the 16 × 5 porous pad (k = 1e-15) on log-time grids of N steps per decade."""
    b = bearing(1e-15)
    steady = solve_flexible_steady(b, W)
    runs = {}
    for integrator, grids in (("euler", (10, 20, 40, 80, 160)), ("bdf2", (10, 20, 40)), ("bdf3", (10, 20, 40, 160))):
        for n in grids:
            c = flexible_creep(b, steady, 0.02 * W, step_sizes=_log_grid(n), integrator=integrator)
            assert c.success and c.rejected_steps == 0 and c.steps == _log_grid(n).size
            runs[integrator, n] = (c.t[1:], c.C[1:])
    return runs


def _max_rel_error(run, ref, t_min=1e-5):
    (t, C), (tr, Cr) = run, ref
    m = t >= t_min * (1 - 1e-9)
    return float(np.max(np.abs(C[m] / np.interp(np.log(t[m]), np.log(tr), Cr) - 1)))


@pytest.mark.parametrize("integrator, order", [("euler", 1), ("bdf2", 2), ("bdf3", 3)])
def test_observed_order_on_prescribed_steps(prescribed, integrator, order):
    """Doubling the steps per decade divides the worst error of C(t), t ≥ 1e-5 s, against BDF3 at
    160 steps per decade by 2^order (measured slopes 0.95, 0.98; 1.90, 1.95; 2.96, 2.99)."""
    ref = prescribed["bdf3", 160]
    e = np.array([_max_rel_error(prescribed[integrator, n], ref) for n in (10, 20, 40)])
    slopes = np.log2(e[:-1] / e[1:])
    assert np.all(np.abs(slopes - order) < 0.15), (e, slopes)


def test_bdf3_equals_backward_euler_in_the_limit_of_small_steps(prescribed):
    """Backward Euler on 40, 80 and 160 steps per decade, Richardson-extrapolated to zero step
    (its error terms of orders 1 and 2 removed), equals BDF3 at 160 steps per decade to 1e-6
    for t ≥ 1e-5 s (measured 3.3e-7; one extrapolation level 1.5e-5), while backward Euler itself
    is 1.8e-3 away."""
    t40 = prescribed["euler", 40][0]
    on40 = [np.interp(np.log(t40), np.log(prescribed["euler", n][0]), prescribed["euler", n][1]) for n in (40, 80, 160)]
    first = [2 * on40[1] - on40[0], 2 * on40[2] - on40[1]]
    extrapolated = (4 * first[1] - first[0]) / 3
    ref = prescribed["bdf3", 160]
    assert _max_rel_error((t40, extrapolated), ref) < 1e-6
    assert _max_rel_error(prescribed["euler", 160], ref) > 1e-4


def test_an_unreachable_tolerance_ends_the_run_with_a_reason():
    """A tolerance below the round-off of h_o cannot be met: the step would shrink until t + Δt = t.
    The run stops with success False and says why, instead of looping or raising."""
    b = bearing(1e-15, nx=8, ny=3)
    steady = solve_flexible_steady(b, W)
    c = flexible_creep(b, steady, 0.02 * W, time_tol=1e-15, t_end=1.0, integrator="bdf2")
    assert not c.success and "round-off" in c.message, c.message
