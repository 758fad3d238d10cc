"""Verification of the flexible-pad creep test (SPEC §7): balances at every step.

Every accepted step must conserve the film's mass (inlet = outlet + leakage into the pad
+ change of film volume) and carry W + ΔW, to solver tolerance.  The compliance starts at
zero (no instantaneous displacement through an incompressible film) and grows.  The
stiff-pad limit is checked against the rigid creep solver.  Short runs on coarse graded
meshes keep this fast; docs/validation.md has the converged numbers.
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
from porolube.pad.poroviscoelastic import PadMaterial

L, H, TILT, MU, U, W = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02, 600.0


def bearing(k=0.0, nx=16, ny=5, youngs=15e6, saturated=True):
    material = dataclasses.replace(PadMaterial.reference(k, saturated=saturated), youngs_modulus=youngs)
    return flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, material=material,
                            nx=nx, ny=ny)


@pytest.fixture(scope="module", params=[(0.0, True), (1e-15, True), (0.0, False)],
                ids=["nonporous", "porous_k1e-15", "dry"])
def short_creep(request):
    k, saturated = request.param
    b = bearing(k, saturated=saturated)
    steady = solve_flexible_steady(b, W)
    return b, steady, flexible_creep(b, steady, 0.02 * W, t_end=20.0, time_tol=1e-2)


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
