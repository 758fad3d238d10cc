"""Verification of the finite-volume Reynolds film (docs/theory.md, "Film: modified Reynolds equation", "Closed-form checks").

* the closed forms of the plane inclined slider against independent quadrature;
* the exact Jacobian against central finite differences;
* the rigid/nonporous bearing against the closed forms: h_o, K, B, τ within 0.1 %
  at the default mesh, second-order convergence (log–log slope) on uniform and
  graded grids, nodal pressures exact when the flux is constant;
* Swift–Stieber complementarity against an independent free-boundary solution.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from porolube.coupled.linear import linear_coefficients
from porolube.coupled.rigid import rigid_bearing, rigid_system
from porolube.coupled.steady import solve_prescribed_film, solve_steady
from porolube.film.closed_form import (
    fixed_tilt_slider,
    wedge_load,
    wedge_pressure,
    wedge_squeeze_damping,
    wedge_stiffness,
)
from porolube.film.reynolds import (
    FilmProperties,
    film_grid,
    film_jacobian,
    film_residual,
    sub_ambient,
)
from porolube.pad.mesh import graded_nodes

L, H, MU, U, W = 25e-3, 6.25e-3, 0.1, 0.02, 600.0
TILT = 40e-6 - 40e-6 / 2.2
DEFAULT_NX = 80  # porolube.io.case.Numerics().nx


def _bearing(nx, **kw):
    return rigid_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, nx=nx, ny=1, **kw)


def _slope(sizes, errors):
    return float(np.polyfit(np.log(sizes), np.log(np.abs(errors)), 1)[0])


REF = fixed_tilt_slider(W, TILT, L, MU, U)


# --------------------------------------------------------------------------- closed forms


def test_closed_form_load_matches_quadrature_of_the_pressure():
    h_o = 18e-6
    w_quad = quad(lambda x: wedge_pressure(x, h_o, TILT, L, MU, U), 0, L, epsabs=0, epsrel=1e-13)[0]
    assert wedge_load(h_o, TILT, L, MU, U) == pytest.approx(w_quad, rel=1e-11)


def test_closed_form_pressure_solves_reynolds():
    # q = −(h³/12μ) P′ + U h/2 must be the same constant everywhere: q = U h_i h_o/(h_i + h_o)
    h_o, x = 18e-6, np.linspace(0.1 * L, 0.9 * L, 9)
    dx = 1e-7 * L
    dP = (wedge_pressure(x + dx, h_o, TILT, L, MU, U) - wedge_pressure(x - dx, h_o, TILT, L, MU, U)) / (2 * dx)
    h = h_o + TILT * (1 - x / L)
    q = -(h**3) / (12 * MU) * dP + U * h / 2
    h_i = h_o + TILT
    np.testing.assert_allclose(q, U * h_i * h_o / (h_i + h_o), rtol=1e-7)


def test_closed_form_stiffness_is_minus_dW_dh():
    h_o, d = 18e-6, 1e-5 * 18e-6
    fd = -(wedge_load(h_o + d, TILT, L, MU, U) - wedge_load(h_o - d, TILT, L, MU, U)) / (2 * d)
    assert wedge_stiffness(h_o, TILT, L, MU, U) == pytest.approx(fd, rel=1e-8)


def test_closed_form_squeeze_damping_against_quadrature_and_identity():
    h_o = 18e-6
    h = lambda x: h_o + TILT * (1 - x / L)
    J = [quad(lambda x, n=n: x**n / h(x) ** 3, 0, L, epsabs=0, epsrel=1e-13)[0] for n in range(3)]
    b_quad = 12 * MU * (J[2] - J[1] ** 2 / J[0])
    b = wedge_squeeze_damping(h_o, TILT, L, MU)
    assert b == pytest.approx(b_quad, rel=1e-9)
    # a squeeze ḣ_o is sliding at U' = −2Lḣ_o/m for a linear wedge: B = 2LW/(mU)
    assert b == pytest.approx(2 * L * wedge_load(h_o, TILT, L, MU, U) / (TILT * U), rel=1e-12)


# --------------------------------------------------------------------------- Jacobian


def _fd_check(fun, x0, jac, rel_step=1e-6, rtol=1e-6, abs_step=None):
    x0 = np.asarray(x0, dtype=float)
    cols = []
    for j in range(x0.size):
        e = np.zeros_like(x0)
        step = abs_step if abs_step is not None else rel_step * max(abs(x0[j]), 1e-30)
        e[j] = step
        cols.append((fun(x0 + e) - fun(x0 - e)) / (2 * step))
    fd = np.column_stack(cols)
    jac = np.asarray(jac.toarray() if hasattr(jac, "toarray") else jac).reshape(fd.shape)
    scale = np.max(np.abs(fd))
    assert np.max(np.abs(jac - fd)) <= rtol * scale, np.max(np.abs(jac - fd)) / scale


def test_film_jacobian_matches_finite_differences_on_a_graded_porous_film():
    rng = np.random.default_rng(3)
    x = graded_nodes(0.0, L, 12, 2e-4, "both")
    grid = film_grid(x)
    film = FilmProperties(viscosity=MU, speed=U, slip_length=3e-6)
    h = 20e-6 + 15e-6 * (1 - x / L) + 2e-6 * rng.standard_normal(x.size)
    P = np.concatenate([[0.0], 3e4 * rng.random(x.size - 2), [0.0]])
    hdot = 1e-6 * rng.standard_normal(x.size)
    leak = 1e-9 * rng.standard_normal(x.size)
    jac = film_jacobian(P, h, grid, film)

    def with_P(Pi):
        return film_residual(np.concatenate([[0], Pi, [0]]), h, hdot, leak, grid, film)

    _fd_check(with_P, P[1:-1], jac.dP)
    _fd_check(lambda hh: film_residual(P, hh, hdot, leak, grid, film), h, jac.dh)
    _fd_check(lambda hd: film_residual(P, h, hd, leak, grid, film), hdot, jac.dhdot)
    _fd_check(lambda lk: film_residual(P, h, hdot, lk, grid, film), leak, jac.dleak)
    # chain rule to h_o and to the pad surface displacement u_y (h = h_s − u_y)
    _fd_check(lambda ho: film_residual(P, h + ho[0], hdot, leak, grid, film), [0.0], jac.dh_o()[:, None],
              abs_step=1e-11)
    _fd_check(lambda u: film_residual(P, h - u, hdot, leak, grid, film), np.zeros(x.size), jac.du_y(),
              abs_step=1e-11)


@pytest.mark.parametrize("cavitation", ["none", "swift_stieber"])
def test_rigid_system_jacobian_with_porous_pad_matches_finite_differences(cavitation):
    bearing = rigid_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U, nx=10, ny=4,
                            permeability=1e-13, cavitation=cavitation)
    rng = np.random.default_rng(7)
    P = 3e4 * rng.random(9) - 5e3  # some negative nodes exercise both complementarity branches
    h_o, hdot = 15e-6, 2e-7
    kw = dict(pressure_scale=W / L, flux_scale=U * h_o)
    s = rigid_system(bearing, P, h_o, hdot, **kw)
    _fd_check(lambda p: rigid_system(bearing, p, h_o, hdot, **kw).R, P, s.dR_dP)
    _fd_check(lambda v: rigid_system(bearing, P, v[0], hdot, **kw).R, [h_o], s.dR_dh_o[:, None])
    _fd_check(lambda v: rigid_system(bearing, P, h_o, v[0], **kw).R, [hdot], s.dR_dhdot_o[:, None])


# --------------------------------------------------------------------------- rigid/nonporous vs closed form


def test_nonporous_steady_state_within_0p1_percent_at_default_mesh():
    b = _bearing(DEFAULT_NX)
    s = solve_steady(b, W)
    lin = linear_coefficients(b, s)
    assert s.success and s.residual_history[-1] <= 1e-11
    assert s.load == pytest.approx(W, rel=1e-12)
    for value, ref in (
        (s.h_o, REF.h_o),
        (lin.stiffness, REF.stiffness),
        (lin.damping, REF.damping),
        (lin.tau, REF.tau),
        (s.friction, REF.friction),
        (s.inlet_flow, REF.flow),
        (s.outlet_flow, REF.flow),
        (s.load_centre, REF.load_centre),
    ):
        assert value == pytest.approx(ref, rel=1e-3)
    assert s.leakage == 0.0
    assert s.min_pressure == 0.0 and s.subambient_length == 0.0


def test_nodal_pressures_are_exact_for_a_constant_flux():
    # exact-integral face coefficients: at the discrete h_o the nodal P equals the closed form
    # (up to the Gauss quadrature of 1/h³ in each cell), even on a strongly graded grid
    x = graded_nodes(0.0, L, 30, 1e-5, "both")
    grid = film_grid(x)
    film = FilmProperties(viscosity=MU, speed=U)
    h = 18e-6 + TILT * (1 - x / L)
    P = solve_prescribed_film(grid, film, h).P
    exact = wedge_pressure(x, 18e-6, TILT, L, MU, U)
    assert np.max(np.abs(P - exact)) <= 1e-9 * exact.max()


@pytest.mark.parametrize("graded", [False, True], ids=["uniform", "graded"])
def test_nonporous_second_order_convergence(graded):
    sizes, errors = [], {"h_o": [], "K": [], "B": []}
    for nx in (20, 40, 80, 160):
        b = _bearing(nx, first_dx=(0.2 * L / nx) if graded else None)
        s = solve_steady(b, W)
        lin = linear_coefficients(b, s)
        sizes.append(np.max(b.grid.dx))
        errors["h_o"].append(s.h_o / REF.h_o - 1)
        errors["K"].append(lin.stiffness / REF.stiffness - 1)
        errors["B"].append(lin.damping / REF.damping - 1)
    for key, errs in errors.items():
        if graded:
            # first_dx ∝ 1/nx is not a self-similar family (the growth ratio tends to 1 as nx
            # grows), so the pairwise slopes fall toward 2 from above: 2.19, 2.09, 2.04 for h_o
            assert _slope(sizes[-2:], errs[-2:]) == pytest.approx(2.0, abs=0.1), key
            assert min(_slope(sizes[i : i + 2], errs[i : i + 2]) for i in range(3)) > 1.9, key
        else:
            assert _slope(sizes, errs) == pytest.approx(2.0, abs=0.02), key


# --------------------------------------------------------------------------- Swift–Stieber


def _free_boundary_reference(h):
    """Reynolds (Swift–Stieber) solution for U > 0: P = 6μU ∫₀ˣ (h − h_c)/h³, P(x_c) = P′(x_c) = 0."""
    def excess(xc):
        hc = h(xc)
        return quad(lambda x: (h(x) - hc) / h(x) ** 3, 0, xc, epsabs=1e-3, epsrel=1e-12, limit=200)[0]

    xc = brentq(excess, 0.51 * L, 0.99 * L, xtol=1e-14)
    hc = h(xc)
    p = lambda x: 6 * MU * U * quad(lambda s: (h(s) - hc) / h(s) ** 3, 0, x, epsabs=1e-3, epsrel=1e-12, limit=200)[0]
    xs = np.linspace(0, xc, 401)
    return xc, max(p(v) for v in xs)


def test_swift_stieber_matches_free_boundary_solution():
    h = lambda x: 20e-6 * (1 + 0.5 * np.cos(2 * np.pi * x / L))
    xc_ref, pmax_ref = _free_boundary_reference(h)
    film = FilmProperties(viscosity=MU, speed=U)
    errs, sizes = [], []
    for nx in (50, 100, 200, 400):
        grid = film_grid(np.linspace(0, L, nx + 1))
        r = solve_prescribed_film(grid, film, h(grid.x), cavitation="swift_stieber")
        assert r.P.min() >= -1e-9 * r.P.max()
        # the first node past the pressure peak where P vanishes marks the cavitation front
        peak = np.argmax(r.P)
        xc = grid.x[peak + np.argmax(r.P[peak:] <= 1e-9 * r.P.max())]
        assert abs(xc - xc_ref) <= 1.01 * L / nx
        errs.append(r.P.max() / pmax_ref - 1)
        sizes.append(L / nx)
    assert abs(errs[-1]) < 2e-3
    assert _slope(sizes, errs) > 0.9  # at least first order (the free boundary)
    # without cavitation the same film has a sub-ambient zone, and it is reported
    grid = film_grid(np.linspace(0, L, 201))
    full = solve_prescribed_film(grid, film, h(grid.x))
    sub = sub_ambient(full.P, grid.x)
    assert sub.min_pressure < -0.5 * full.P.max()
    assert sub.length == pytest.approx(0.5 * L, rel=1e-3)  # antisymmetric: P < 0 on (L/2, L)


def test_swift_stieber_is_inactive_for_the_converging_wedge():
    s0 = solve_steady(_bearing(40), W)
    s1 = solve_steady(_bearing(40, cavitation="swift_stieber"), W)
    assert s1.h_o == pytest.approx(s0.h_o, rel=1e-10)
    assert s1.min_pressure == 0.0
