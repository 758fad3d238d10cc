"""Verification of the coupled flexible pad's steady state (docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions", "Steady state").

Checks: the condensed Jacobian against finite differences; the film sees exactly the
pad's own surface displacement and flux; mesh convergence of h_o with a fitted rate; the
E0 → ∞ limit against the rigid pad with the same k; the "film closes" error.
Meshes are coarse but graded at the walls (docs/validation.md, "Flexible pads", has the
full refinement study).
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from porolube.coupled.bearing import Scales
from porolube.coupled.flexible import coupled_system, flexible_bearing, rigid_counterpart
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.coupled.steady import solve_steady
from porolube.errors import NoSteadyStateError
from porolube.pad.poroviscoelastic import PadMaterial

L, H, TILT, MU, U, W = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02, 600.0


def bearing(k=0.0, nx=20, ny=6, youngs=15e6, saturated=True):
    material = dataclasses.replace(PadMaterial.reference(k, saturated=saturated), youngs_modulus=youngs)
    return flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, material=material,
                            nx=nx, ny=ny)


@pytest.mark.parametrize("k", [0.0, 1e-14])
@pytest.mark.parametrize("dt", [None, 1e-3])
def test_condensed_jacobian_matches_finite_differences(k, dt):
    b = bearing(k, nx=10, ny=4)
    op = b.pad.steady_operator() if dt is None else b.pad.interface_operator(b.pad.initial_state(), dt)
    rng = np.random.default_rng(1)
    x = b.grid.x
    P = 3e4 * np.sin(np.pi * x / L)[1:-1] * (1 + 0.1 * rng.standard_normal(x.size - 2))
    h_o = 9e-6
    sc = Scales(W / L, h_o, U * h_o, W)
    h_prev = b.slider_gap(h_o) * 1.01
    s = coupled_system(b, op, P, h_o, W, sc, dt=dt, h_prev=h_prev)
    J_fd = np.zeros_like(s.J)
    for j in range(s.J.shape[1]):
        e = 1e-6
        Pp, hp = P.copy(), h_o
        Pm, hm = P.copy(), h_o
        if j < P.size:
            Pp[j] += e * sc.pressure
            Pm[j] -= e * sc.pressure
        else:
            hp, hm = h_o + e * sc.height, h_o - e * sc.height
        Fp = coupled_system(b, op, Pp, hp, W, sc, dt=dt, h_prev=h_prev).F
        Fm = coupled_system(b, op, Pm, hm, W, sc, dt=dt, h_prev=h_prev).F
        J_fd[:, j] = (Fp - Fm) / (2 * e)
    err = np.max(np.abs(J_fd - s.J)) / np.max(np.abs(s.J))
    assert err < 1e-7, err


@pytest.mark.parametrize("k", [0.0, 1e-15])
def test_film_sees_the_pads_own_surface_response(k):
    b = bearing(k)
    r = solve_flexible_steady(b, W)
    _, surf = b.pad.steady_state(r.P)
    # h = h_s − u_y with the pad's independent steady solve, and the leakage is −flux
    assert np.max(np.abs(r.h - (b.slider_gap(r.h_o) - surf.displacement))) < 1e-12 * r.h_o
    assert np.max(np.abs(r.leak + surf.flux)) <= 1e-10 * max(np.max(np.abs(surf.flux)), 1e-30)
    assert abs(r.load - W) < 1e-9 * W
    # the glued corners: h(L) = h_o, u_y = 0 at both ends
    assert r.u_y[0] == pytest.approx(0.0, abs=1e-15) and r.u_y[-1] == pytest.approx(0.0, abs=1e-15)
    assert r.h[-1] == pytest.approx(r.h_o, rel=1e-12)
    assert r.residual_history[-1] <= 1e-10


@pytest.mark.parametrize("k, min_rate", [(0.0, 1.6), (1e-15, 0.9)])
def test_mesh_convergence_of_h_o(k, min_rate):
    # three graded meshes, each halving every cell; rate from successive differences
    h = [solve_flexible_steady(bearing(k, nx, ny), W).h_o for nx, ny in ((10, 3), (20, 6), (40, 12))]
    d1, d2 = abs(h[1] - h[0]), abs(h[2] - h[1])
    rate = np.log2(d1 / d2)
    assert rate > min_rate, (h, rate)
    assert d2 / h[2] < 0.03


@pytest.mark.parametrize("k", [0.0, 1e-15])
def test_stiff_pad_converges_to_the_rigid_pad(k):
    b_rigid = rigid_counterpart(bearing(k))
    h_rigid = solve_steady(b_rigid, W).h_o
    factors = np.array([1e2, 1e3, 1e4])
    err = np.array([abs(solve_flexible_steady(bearing(k, youngs=15e6 * f), W).h_o - h_rigid) / h_rigid
                    for f in factors])
    slope = np.polyfit(np.log(factors), np.log(err), 1)[0]
    assert slope == pytest.approx(-1.0, abs=0.05), (err, slope)  # the deflection is O(1/E0)
    assert err[-1] < 2e-3


def test_film_closes_is_a_clear_error():
    # a very permeable, soft pad: the leakage and the deflection close the film near 520 N/m
    b = bearing(1e-13)
    with pytest.raises(NoSteadyStateError, match="film closes|capacity") as info:
        solve_flexible_steady(b, W)
    d = info.value.diagnostics
    assert d["last_load_N_per_m"] < W
    assert d["last_min_film_m"] < 1e-7


def test_partitioned_fixed_point_solve_agrees_with_the_condensed_newton():
    # An independent route to the nonporous steady state: the film-only solver on a frozen
    # deflection (secant on h_o for the load), then the pad's own steady solve for the new
    # deflection, under-relaxed until it stops changing.  It uses neither the condensed
    # interface matrix nor the coupled Jacobian.
    from porolube.coupled.steady import solve_prescribed_film

    b = bearing(0.0, youngs=50e6)
    newton = solve_flexible_steady(b, W)

    def film_at(h_o, u):
        return solve_prescribed_film(b.grid, b.film, b.slider_gap(h_o) - u).P

    u = np.zeros(b.grid.n_nodes)
    h_o = newton.h_o * 1.2
    for _ in range(200):
        # secant on h_o so that the film carries W on the frozen deflection u
        h_a, h_b = h_o, h_o * 0.95
        w_a, w_b = (b.grid.volume @ film_at(h, u) - W for h in (h_a, h_b))
        for _ in range(30):
            if abs(w_b) < 1e-10 * W:
                break
            h_a, h_b, w_a = h_b, h_b - w_b * (h_b - h_a) / (w_b - w_a), w_b
            w_b = b.grid.volume @ film_at(h_b, u) - W
        h_o = h_b
        _, surf = b.pad.steady_state(film_at(h_o, u))
        change = np.max(np.abs(surf.displacement - u))
        u = 0.5 * u + 0.5 * surf.displacement
        if change < 1e-12 * h_o:
            break
    assert change < 1e-12 * h_o
    assert h_o == pytest.approx(newton.h_o, rel=1e-9)
