"""Verification of the rigid porous pad and its coupling to the film (docs/theory.md, "Film: modified Reynolds equation", "Pad equations and boundary conditions", "Steady state").

* Darcy pad: a manufactured separable solution of Laplace's equation with the
  pad's boundary conditions; consistent nodal leakage converging at second order;
* conservation: pad inflow = wall outflow exactly; film inlet = outlet + leakage
  to solver tolerance;
* k → 0 recovers the impermeable bearing, with h_o − h_o(0) ∝ √k (the slip length);
* mesh convergence of h_o in x and in y (second order; the full study is in
  docs/validation.md, made by ``benchmarks/bench_rigid.py --mesh-study``).
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.coupled.rigid import rigid_bearing
from porolube.coupled.steady import solve_steady
from porolube.pad.darcy import rigid_porous_pad
from porolube.pad.mesh import pad_mesh

L, H, MU, U, W = 25e-3, 6.25e-3, 0.1, 0.02, 600.0
TILT = 40e-6 - 40e-6 / 2.2
K = 1e-14


def _slope(sizes, errors):
    return float(np.polyfit(np.log(sizes), np.log(np.abs(errors)), 1)[0])


def _bearing(k, nx=40, ny=12, **kw):
    return rigid_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U,
                         permeability=k, nx=nx, ny=ny, **kw)


# --------------------------------------------------------------------------- Darcy pad


def _manufactured(x, y):
    """p = sin(πx/L) cosh(π(y+H)/L)/cosh(πH/L): Laplace, p = 0 at x = 0, L, ∂p/∂y = 0 at y = −H."""
    return np.sin(np.pi * x / L) * np.cosh(np.pi * (y + H) / L) / np.cosh(np.pi * H / L)


def test_darcy_pad_manufactured_solution_and_leakage_converge_at_second_order():
    cond = K / MU
    sizes, field_err, leak_err, total_err = [], [], [], []
    # exact leakage density (k/μ) ∂p/∂y at y = 0 and its total over the pad's surface
    density = lambda x: cond * np.pi / L * np.tanh(np.pi * H / L) * np.sin(np.pi * x / L)
    for n in (8, 16, 32, 64):
        mesh = pad_mesh(L, H, n, n // 4 + 1, first_dx=0.5 * L / n, first_dy=0.5 * H / (n // 4 + 1))
        pad = rigid_porous_pad(mesh, K, MU)
        x = mesh.x_nodes
        P = np.sin(np.pi * x / L)
        p = pad.pore_pressure(P)
        field_err.append(np.max(np.abs(p - _manufactured(*mesh.mesh.p))))
        leak = pad.leakage(P)
        vol = np.zeros_like(x)
        vol[:-1] += 0.5 * np.diff(x)
        vol[1:] += 0.5 * np.diff(x)
        leak_err.append(np.max(np.abs(leak[1:-1] / vol[1:-1] - density(x[1:-1]))) / density(L / 2))
        # the film's control volumes 1 … N−1 cover [x_½, L − x_½]
        a = 0.5 * x[1]
        total_err.append(np.sum(leak[1:-1]) / (2 * cond * np.tanh(np.pi * H / L) * np.cos(np.pi * a / L)) - 1)
        sizes.append(np.max(np.diff(x)))
    # measured (n = 8 … 64): field 8.9e-3 → 1.6e-4, nodal leakage 4.2e-2 → 6.1e-4,
    # total leakage 2.5e-3 → 1.3e-4 (pairwise slopes 0.95, 1.57, 1.79: pre-asymptotic)
    assert field_err[-1] < 2e-4
    assert leak_err[-1] < 1e-3
    assert abs(total_err[-1]) < 2e-4
    for errs in (field_err, leak_err):
        assert _slope(sizes, errs) == pytest.approx(2.0, abs=0.15)
    assert _slope(sizes[-2:], total_err[-2:]) > 1.7


def test_darcy_pad_conserves_mass_exactly():
    mesh = pad_mesh(L, H, 20, 7, first_dx=2e-4, first_dy=1e-4)
    pad = rigid_porous_pad(mesh, K, MU)
    P = 4e4 * np.sin(np.pi * mesh.x_nodes / L) ** 3 * (1 + mesh.x_nodes / L)
    inflow = float(np.sum(pad.leakage(P)[1:-1]))
    assert inflow > 0
    assert pad.wall_outflow(P) == pytest.approx(inflow, rel=1e-12)
    # S is symmetric positive semi-definite (A is) and annihilates nothing but the corner modes
    assert np.max(np.abs(pad.dtn - pad.dtn.T)) <= 1e-14 * np.max(np.abs(pad.dtn))
    assert np.min(np.linalg.eigvalsh(pad.dtn[1:-1, 1:-1])) > 0


# --------------------------------------------------------------------------- coupled steady state


@pytest.mark.parametrize("k", [1e-16, 1e-15, 1e-14, 1e-13])
def test_porous_steady_state_flows_balance_to_solver_tolerance(k):
    b = _bearing(k)
    s = solve_steady(b, W)
    assert s.success and s.load == pytest.approx(W, rel=1e-12)
    assert s.leakage > 0
    # Σ_i R_i = q_out − q_in + leakage, so the imbalance is bounded by the residual
    imbalance = s.inlet_flow - s.outlet_flow - s.leakage
    assert abs(imbalance) <= 1e-12 * s.inlet_flow
    assert b.pad.wall_outflow(s.P) == pytest.approx(s.leakage, rel=1e-10)


def test_zero_permeability_limit_recovers_the_impermeable_bearing_as_sqrt_k():
    h0 = solve_steady(_bearing(0.0), W).h_o
    ks = np.array([1e-22, 1e-21, 1e-20, 1e-19])
    diffs = np.array([solve_steady(_bearing(k), W).h_o - h0 for k in ks])
    assert np.all(diffs < 0)  # slip and leakage both thin the film
    assert abs(diffs[0]) / h0 < 1e-5
    # leading order: Φ ≈ 1 + 3φ/h and Ψ ≈ 1 + φ/h with φ = √k/α_BJ; leakage is O(k)
    assert _slope(ks, diffs) == pytest.approx(0.5, abs=0.01)


def test_porous_mesh_convergence_in_x_and_y():
    k = 1e-13  # the most permeable case: the largest pad effect
    x_h = [solve_steady(_bearing(k, nx=nx, ny=12), W).h_o for nx in (20, 40, 80)]
    y_h = [solve_steady(_bearing(k, nx=40, ny=ny), W).h_o for ny in (3, 6, 12)]
    for h in (x_h, y_h):
        d1, d2 = h[1] - h[0], h[2] - h[1]
        assert np.log2(d1 / d2) == pytest.approx(2.0, abs=0.15)
    # the default mesh (nx = 80, ny = 24) is within 0.1 % of the finest mesh studied
    h_default = solve_steady(_bearing(k, nx=80, ny=24), W).h_o
    h_fine_ref = 1.2536849215823403e-05  # nx = 640, ny = 160 (docs/validation.md)
    assert h_default == pytest.approx(h_fine_ref, rel=1e-3)
