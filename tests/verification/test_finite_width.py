"""The finite-width rigid slider (2-D Reynolds, Q2 elements) against independent calculations.

* the sine series across the width (porolube.film.width_series: finite differences per
  term, no shared code) at B/L = 0.5, 1, 2, 4: h_o, K and B within 0.5 % (measured: ~1e-5);
* the squeeze damping of a linear wedge in closed form, B = 2LW/(mU), for any width
  (the squeeze and the wedge sources are both uniform, so their pressures are proportional);
* the half model with its symmetry edge equals the whole-width model;
* the mass balance: inflow = outflow + side flow;
* as B/L grows, the per-width load and the mid-width pressure tend to the plane slider's.
"""
import numpy as np
import pytest

from porolube.coupled.rigid_width import finite_rigid_bearing, solve_width_steady, width_linear
from porolube.film.closed_form import fixed_tilt_slider, wedge_pressure
from porolube.film.width_series import series_slider

L, MU, U, W_PER_WIDTH = 25e-3, 0.1, 0.02, 600.0
TILT = 40e-6 * (1.0 - 1.0 / 2.2)


def _solve(width, nx=20, nz=10, half=True, load=None):
    b = finite_rigid_bearing(length=L, width=width, tilt=TILT, viscosity=MU, speed=U, nx=nx, nz=nz, half=half)
    s = solve_width_steady(b, W_PER_WIDTH * width if load is None else load)
    return b, s, width_linear(b, s)


@pytest.mark.parametrize("aspect", [0.5, 1.0, 2.0, 4.0])
def test_finite_slider_matches_the_sine_series(aspect):
    width = aspect * L
    _, s, lin = _solve(width)
    ref = series_slider(W_PER_WIDTH * width, TILT, L, width, MU, U)
    assert abs(s.h_o / ref.h_o - 1) < 5e-3
    assert abs(lin.stiffness / ref.stiffness - 1) < 5e-3
    assert abs(lin.damping / ref.damping - 1) < 5e-3
    # measured on this 20 × 10 half mesh: within 3e-5 of the series for every aspect
    assert abs(s.h_o / ref.h_o - 1) < 1e-4 and abs(lin.stiffness / ref.stiffness - 1) < 1e-4


def test_the_issue_table_of_outlet_films():
    # the rigid nonporous reference slider at 600 N per metre of width (docs/finite-width.md)
    for width, h_um in ((0.1, 16.82), (0.05, 15.22), (0.025, 11.97), (0.0125, 7.57)):
        _, s, _ = _solve(width)
        assert s.h_o * 1e6 == pytest.approx(h_um, abs=0.006)


def test_squeeze_damping_of_a_linear_wedge_is_2LW_over_mU():
    for width in (0.0125, 0.05):
        _, s, lin = _solve(width)
        assert lin.damping == pytest.approx(2 * L * s.load / (TILT * U), rel=1e-9)


def test_half_model_equals_the_whole_width_model():
    _, half, lin_half = _solve(0.025, nx=16, nz=8, half=True)
    _, full, lin_full = _solve(0.025, nx=16, nz=16, half=False)
    assert half.h_o == pytest.approx(full.h_o, rel=1e-6)
    assert lin_half.stiffness == pytest.approx(lin_full.stiffness, rel=1e-6)
    assert lin_half.damping == pytest.approx(lin_full.damping, rel=1e-9)
    assert half.side_flow == pytest.approx(full.side_flow, rel=1e-4)
    assert half.max_pressure == pytest.approx(full.max_pressure, rel=1e-4)


def test_mass_balance_and_where_the_peak_sits():
    _, s, _ = _solve(0.025)
    assert s.inlet_flow > s.outlet_flow > 0 and s.side_flow > 0
    assert s.inlet_flow - s.outlet_flow - s.side_flow == pytest.approx(0.0, abs=1e-9 * s.inlet_flow)
    assert s.max_pressure_z == pytest.approx(0.0125, rel=1e-9)  # the mid-width line
    assert 0.6 * L < s.max_pressure_x < 0.95 * L
    assert s.min_film == s.h_o


def test_wide_pad_tends_to_the_plane_slider():
    plane = fixed_tilt_slider(W_PER_WIDTH, TILT, L, MU, U)
    errors = []
    for aspect in (4.0, 8.0, 16.0):
        width = aspect * L
        _, s, lin = _solve(width, nx=20, nz=16)
        errors.append(s.h_o / plane.h_o - 1)
        # at the plane h_o the mid-width pressure approaches the plane one
        b = finite_rigid_bearing(length=L, width=width, tilt=TILT, viscosity=MU, speed=U, nx=20, nz=16)
        from porolube.coupled.rigid_width import film_pressure, _mid_section

        state = film_pressure(b, plane.h_o)
        x, p = _mid_section(b.mesh, b.full_pressure(state.P))
        gap = np.max(np.abs(p - wedge_pressure(x, plane.h_o, TILT, L, MU, U))) / plane.load * L
        assert gap < 2.0 / aspect
    errors = np.abs(errors)
    assert errors[0] > errors[1] > errors[2]
    # the side-leakage deficit falls as L/B (the edge zone is O(L) wide): each doubling halves it
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.15)
    assert errors[1] / errors[2] == pytest.approx(2.0, rel=0.1)


def test_swift_stieber_on_a_converging_wedge_changes_nothing_and_clips_a_diverging_one():
    from porolube.coupled.rigid_width import film_pressure

    kw = dict(length=L, width=0.025, tilt=TILT, viscosity=MU, speed=U, nx=12, nz=6)
    plain = finite_rigid_bearing(**kw)
    clipped = finite_rigid_bearing(**kw, cavitation="swift_stieber")
    s0, s1 = solve_width_steady(plain, 15.0), solve_width_steady(clipped, 15.0)
    assert s1.h_o == pytest.approx(s0.h_o, rel=1e-10)
    lin0, lin1 = width_linear(plain, s0), width_linear(clipped, s1)
    assert lin1.stiffness == pytest.approx(lin0.stiffness, rel=1e-8)
    assert lin1.damping == pytest.approx(lin0.damping, rel=1e-8)
    # sliding the other way the film diverges: without cavitation the pressure is all sub-ambient,
    # with Swift–Stieber it is clipped to ambient (P ≥ 0 and P·R = 0 at every free node)
    reverse = finite_rigid_bearing(**{**kw, "speed": -U}, cavitation="swift_stieber")
    state = film_pressure(reverse, s0.h_o)
    assert state.P.min() >= -1e-9 * s0.max_pressure and state.load < 1e-9 * 15.0
    sub = film_pressure(finite_rigid_bearing(**{**kw, "speed": -U}), s0.h_o)
    assert sub.load == pytest.approx(-15.0, rel=1e-10)


# --------------------------------------------------------------------------- a rigid porous pad of finite width


def test_3d_darcy_pad_against_its_closed_form_mode():
    # P = sin(πx/L) sin(πz/B) on the top face, drained sides, impermeable bottom: the pore
    # pressure is P cosh(κ(y + H))/cosh(κH), κ = π√(1/L² + 1/B²), so the leakage into the
    # pad is (k/μ) κ tanh(κH) ∫∫ P dA = (k/μ) κ tanh(κH) 4LB/π²
    from porolube.film.reynolds2d import film_mesh_2d
    from porolube.pad.darcy3d import darcy_pad_3d

    B, H, k = 0.025, 6.25e-3, 1e-14
    fm = film_mesh_2d(L, B, 12, 6)
    pad = darcy_pad_3d(fm, H, k, MU, ny=4)
    x, z = fm.dof_x[fm.free], fm.dof_z[fm.free]
    leak = 2.0 * np.sum(pad.dtn @ (np.sin(np.pi * x / L) * np.sin(np.pi * z / B)))
    kappa = np.pi * np.hypot(1 / L, 1 / B)
    assert leak == pytest.approx(k / MU * kappa * np.tanh(kappa * H) * 4 * L * B / np.pi**2, rel=1e-4)  # 1.7e-5
    assert np.allclose(pad.dtn, pad.dtn.T) and np.linalg.eigvalsh(pad.dtn).min() > 0


def _porous(k, width=0.025, nx=8, nz=4, half=True, ny=3):
    b = finite_rigid_bearing(length=L, width=width, tilt=TILT, viscosity=MU, speed=U, nx=nx, nz=nz, half=half,
                             permeability=k, pad_height=6.25e-3, ny=ny)
    s = solve_width_steady(b, W_PER_WIDTH * width)
    return b, s, width_linear(b, s)


def test_porous_finite_pad_conserves_mass_through_the_film_and_the_pad():
    b, s, lin = _porous(1e-14)
    assert s.leakage > 0 and s.side_flow > 0
    assert s.inlet_flow - s.outlet_flow - s.side_flow - s.leakage == pytest.approx(0.0, abs=1e-10 * s.inlet_flow)
    # what enters the pad through the film leaves through its drained side faces
    pad = b.pad
    p = pad.pore_pressure(s.P_dofs[b.mesh.free])
    drained = np.setdiff1d(np.arange(pad.basis.N), np.concatenate([pad.top, pad.free]))
    assert -2.0 * np.sum((pad.stiffness @ p)[drained]) == pytest.approx(s.leakage, rel=1e-8)
    # the pad lets lubricant escape: a thinner film than the impermeable pad's
    _, s0, _ = _solve(0.025, nx=8, nz=4)
    assert s.h_o < s0.h_o


def test_porous_half_model_equals_the_whole_width_model_and_tends_to_the_impermeable_pad():
    _, half, lin_half = _porous(1e-14, nx=6, nz=3)
    _, full, lin_full = _porous(1e-14, nx=6, nz=6, half=False)
    assert half.h_o == pytest.approx(full.h_o, rel=1e-6)
    assert half.leakage == pytest.approx(full.leakage, rel=1e-4)
    assert lin_half.stiffness == pytest.approx(lin_full.stiffness, rel=1e-6)
    assert lin_half.damping == pytest.approx(lin_full.damping, rel=1e-6)
    _, tight, lin_tight = _porous(1e-26, nx=6, nz=3)  # slip φ = √k/α = 1e-12 m
    _, s0, lin0 = _solve(0.025, nx=6, nz=3)
    assert tight.h_o == pytest.approx(s0.h_o, rel=1e-6) and lin_tight.stiffness == pytest.approx(lin0.stiffness, rel=1e-5)


def test_the_error_estimates_of_a_finite_run_bound_the_true_error():
    # the accuracy block of a finite run: two levels, fourth order for h_o and K; against the
    # sine series the estimate is 1.1-1.2 times the true error at B/L = 0.5, 1, 4 (effectivity)
    from pathlib import Path

    import porolube
    from porolube.io.case import load_case

    square = Path(__file__).resolve().parents[2] / "examples" / "finite_width" / "square_pad.toml"
    for width in (0.0125, 0.1):
        r = porolube.run(load_case(square, [f"geometry.width={width}", f"operation.load={600 * width}"]))
        ref = series_slider(600 * width, TILT, L, width, MU, U)
        for key, ours, theirs in (("steady.h_o_m", r.steady.h_o, ref.h_o),
                                  ("linear.stiffness_N_per_m", r.linear.stiffness, ref.stiffness)):
            true = abs(ours / theirs - 1)
            assert true <= r.accuracy.estimates[key] <= 3 * true, key
        assert set(r.accuracy.estimates) >= {"steady.max_pressure_Pa", "steady.side_flow_m3_per_s",
                                             "linear.damping_Ns_per_m"}
        assert not r.warnings
