"""The finite flexible pad (docs/finite-width.md, "Flexible pads"; docs/validation.md, "Finite-width flexible pad").

* the 3-D elasticity operator with a given pore pressure (the drained steady pad's equations)
  against a manufactured solution: the L2 error of u falls as h³ (Hex2);
* the half model (a symmetry plane) equals the whole width;
* a very stiff pad (E0 × 1e4) gives the rigid finite pad's h_o, K and B to 0.5 %;
* the condensed pad is the pad: h = h_o + m(1 − x/L) − u_y with u_y from the pad's own
  displacement field, zero at the glued edges; the load balance holds.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse.linalg as spla
from skfem import Basis, ElementHex2, LinearForm, MeshHex

from porolube.coupled.flexible_width import (finite_flexible_bearing, flexible_width_linear, rigid_counterpart,
                                             solve_flexible_width_steady)
from porolube.coupled.rigid_width import solve_width_steady, width_linear
from porolube.film.reynolds2d import film_forms, restrict
from porolube.pad.elastic3d import divergence_matrix, elasticity_matrices
from porolube.pad.records import PadMaterial

L, H, MU, U = 0.025, 6.25e-3, 0.1, 0.02
TILT = 40e-6 * (1 - 1 / 2.2)


def bearing(k=1e-15, width=0.025, half=True, nx=8, nz=4, ny=2, stiffening=1.0):
    material = PadMaterial.reference(k)  # relaxed moduli G∞ = 0.186 × 15 MPa/2.6, K∞ = 0.186 × 15 MPa/1.2
    material = replace(material, youngs_modulus=stiffening * material.youngs_modulus)
    return finite_flexible_bearing(length=L, width=width, tilt=TILT, speed=U, material=material,
                                   pad_height=H, nx=nx, nz=nz, ny=ny, half=half)


# --------------------------------------------------------------------------- manufactured solution

A_VEC = np.array([1.0, -0.7, 0.4])  # u = a sin(πx) sin(πy) sin(πz) on the unit cube


def _exact(x):
    s = np.sin(np.pi * x)
    return A_VEC[:, None, None] * (s[0] * s[1] * s[2])[None]


def _body_force(x, G, lam):
    """f = −∇·σ(u) + ∇p for σ = 2G ε + λ tr ε I, u above and p = cos(πx) sin(πz) y."""
    s, c = np.sin(np.pi * x), np.cos(np.pi * x)
    S = s[0] * s[1] * s[2]
    f = []
    for i in range(3):
        grad_div = -np.pi**2 * A_VEC[i] * S
        for j in range(3):
            if j != i:
                m = 3 - i - j
                grad_div = grad_div + np.pi**2 * A_VEC[j] * c[i] * c[j] * s[m]
        f.append(3 * np.pi**2 * G * A_VEC[i] * S - (G + lam) * grad_div)
    X, Y, Z = x
    grad_p = (-np.pi * np.sin(np.pi * X) * np.sin(np.pi * Z) * Y, np.cos(np.pi * X) * np.sin(np.pi * Z),
              np.pi * np.cos(np.pi * X) * np.cos(np.pi * Z) * Y)
    return [f[i] + grad_p[i] for i in range(3)]


def _mms_error(n: int, G=1.0, K=2.5) -> float:
    lam = K - 2 * G / 3
    grid = np.linspace(0, 1, n + 1)
    basis = Basis(MeshHex.init_tensor(grid, grid, grid), ElementHex2())
    dev, vol = elasticity_matrices(basis)
    A = (G * dev + K * vol).tocsr()
    px, py, pz = basis.doflocs
    p = np.cos(np.pi * px) * np.sin(np.pi * pz) * py  # the pore pressure, given (Hex2 interpolant)
    rhs = divergence_matrix(basis, basis).T @ p  # + ∫ p ∇·v
    for c in range(3):
        @LinearForm
        def load(v, w, c=c):
            return _body_force(w.x, G, lam)[c] * v
        rhs[c::3] += load.assemble(basis)
    wall = (px < 1e-12) | (px > 1 - 1e-12) | (py < 1e-12) | (py > 1 - 1e-12) | (pz < 1e-12) | (pz > 1 - 1e-12)
    fixed = np.concatenate([3 * np.flatnonzero(wall) + c for c in range(3)])
    free = np.setdiff1d(np.arange(3 * basis.N), fixed)
    u = np.zeros(3 * basis.N)
    u[free] = spla.spsolve(A[free][:, free].tocsc(), rhs[free])
    x = np.asarray(basis.global_coordinates())
    exact = _exact(x)
    err2 = sum(((np.asarray(basis.interpolate(u[c::3])) - exact[c]) ** 2 * basis.dx).sum() for c in range(3))
    norm2 = sum((exact[c] ** 2 * basis.dx).sum() for c in range(3))
    return float(np.sqrt(err2 / norm2))


def test_elasticity_with_pore_pressure_converges_at_third_order():
    errors = [_mms_error(n) for n in (2, 4, 8)]
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert orders[-1] == pytest.approx(3.0, abs=0.25), (errors, orders)
    assert errors[-1] < 2e-3


# --------------------------------------------------------------------------- the coupled pad


@pytest.mark.parametrize("k", [0.0, 1e-15])
def test_half_model_equals_the_whole_width(k):
    half, full = bearing(k, half=True, nz=3), bearing(k, half=False, nz=6)
    rh, rf = (solve_flexible_width_steady(b, 15.0) for b in (half, full))
    lh, lf = flexible_width_linear(half, rh), flexible_width_linear(full, rf)
    assert rh.h_o == pytest.approx(rf.h_o, rel=1e-7)
    assert lh.stiffness == pytest.approx(lf.stiffness, rel=1e-6)
    assert lh.damping == pytest.approx(lf.damping, rel=1e-6)
    assert rh.max_deflection == pytest.approx(rf.max_deflection, rel=1e-6)
    assert rh.leakage == pytest.approx(rf.leakage, rel=1e-6, abs=1e-30)


@pytest.mark.parametrize("k", [0.0, 1e-15])
def test_a_very_stiff_pad_is_the_rigid_finite_pad(k):
    stiff = bearing(k, stiffening=1e4)
    r = solve_flexible_width_steady(stiff, 15.0)
    lin = flexible_width_linear(stiff, r)
    rigid = rigid_counterpart(stiff)
    rr = solve_width_steady(rigid, 15.0)
    lr = width_linear(rigid, rr)
    assert r.h_o == pytest.approx(rr.h_o, rel=5e-3)
    assert lin.stiffness == pytest.approx(lr.stiffness, rel=5e-3)
    # B is the film's on the pad held still (no pad response, the leakage frozen too): the rigid
    # pad's film alone; for k = 0 that is the rigid pad's B itself
    f = rigid.film
    forms = restrict(film_forms(rigid.mesh, rigid.gap(rr.h_o), f.viscosity, f.speed, f.slip_length), rigid.mesh.free)
    b_film = 2.0 * forms.mass @ spla.spsolve(forms.A.tocsc(), forms.mass)
    assert lin.damping == pytest.approx(b_film, rel=5e-3)
    if k == 0:
        assert lin.damping == pytest.approx(lr.damping, rel=5e-3)
    # and the deflection is O(1/E0): small against h_o
    assert r.max_deflection < 0.01 * r.h_o


@pytest.mark.parametrize("k", [0.0, 1e-15])
def test_the_film_sees_the_pads_own_displacement(k):
    b = bearing(k)
    r = solve_flexible_width_steady(b, 15.0)
    P = r.P_dofs[b.mesh.free]
    u = b.pad.displacement(P)  # the pad's whole displacement field
    u_top = np.zeros(b.mesh.basis.N)
    u_top[b.mesh.free] = u[b.pad.ops.top_uy]
    x = b.mesh.dof_x
    assert np.max(np.abs(r.h_dofs - (r.h_o + TILT * (1 - x / L) - u_top))) < 1e-12 * r.h_o
    # glued edges: no displacement on the film's ambient edges; h = h_o along the outlet
    assert np.all(r.u_y_dofs[b.mesh.ambient] == 0.0)
    assert np.allclose(r.h_dofs[x > L * (1 - 1e-9)], r.h_o, rtol=1e-12)
    assert r.load == pytest.approx(15.0, rel=1e-9)
    assert r.max_deflection > r.h_o  # a soft pad: the deflection is not small
    # mass balance of the film: in = out + sides + leakage
    assert r.inlet_flow == pytest.approx(r.outlet_flow + r.side_flow + r.leakage, rel=1e-8)


@pytest.mark.slow
def test_mesh_convergence_of_h_o_on_the_default_mesh():
    # the reference porous pad as a 25 mm square pad at 15 N: the estimate's companion, the default
    # mesh, the default with 1.5× the cells through the depth (docs/validation.md, "Finite-width flexible pad")
    h = {}
    for cells in ((6, 4, 2), (12, 8, 4), (12, 8, 6)):
        b = bearing(1e-15, nx=cells[0], nz=cells[1], ny=cells[2])
        h[cells] = solve_flexible_width_steady(b, 15.0).h_o
    default = h[(12, 8, 4)]
    assert default == pytest.approx(3.117e-6, rel=1e-3)  # the documented value
    step = abs(default - h[(6, 4, 2)]) / default
    assert step < 0.08  # halving every cell moves h_o by 6 %
    deeper = abs(default - h[(12, 8, 6)]) / default
    assert deeper < 0.01  # the depth resolution: 0.5 %
    assert 1.25 * step / 3.0 > deeper  # the order-2 estimate bounds what a finer depth changes
