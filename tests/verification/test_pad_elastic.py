"""Pad finite elements, elastic and incompressible limits (docs/theory.md, "Pad equations and boundary conditions"; docs/validation.md, "Pad").

* patch tests on a strongly graded mesh (uniaxial strain; hydrostatic pore pressure),
* convergence rates of the Q2 displacement (compressible, manufactured solution),
* the Taylor–Hood Q2/Q1 pair on an incompressible manufactured solution,
* the k = 0 solution has ∇·u = 0 (against Q1) to solver precision,
* the dry pad converges to the k = 0 mixed solution as ν → 0.5.
"""
from __future__ import annotations

import numpy as np
import pytest
from skfem import Functional, LinearForm, asm, condense, solve

from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import (
    PadBoundaryConditions,
    PadMaterial,
    PoroviscoelasticPad,
    assemble_operators,
)

E, NU = 1.0e6, 0.3
P0 = 1.0e4
CONFINED = PadBoundaryConditions(left="roller", right="roller", bottom="roller",
                                 left_drained=False, right_drained=False, top_pore_pressure="zero")


def _slope(h, err):
    return np.polyfit(np.log(h), np.log(err), 1)[0]


@pytest.fixture(scope="module")
def graded():
    return pad_mesh(2.0, 1.0, 7, 5, first_dx=0.05, first_dy=0.02)


@pytest.mark.parametrize("material", [
    PadMaterial(E, NU, saturated=False),
    PadMaterial(E, NU, permeability=1e-12, viscosity=1.0),
])
def test_patch_uniaxial_strain(graded, material):
    """Uniform top load on a confined block: u_y = −P0 (y + H)/M exactly, M = K + 4G/3."""
    pad = PoroviscoelasticPad(graded, material, CONFINED)
    state, _ = pad.steady_state(np.full(pad.n_top, P0))
    G, K = material.shear_modulus, material.bulk_modulus
    M = K + 4.0 * G / 3.0
    y = pad.ops.basis_u.doflocs[1]
    exact = -P0 / M * (y + graded.height)
    assert np.max(np.abs(state.u[1::2] - exact[1::2])) < 1e-11 * P0 / M
    assert np.max(np.abs(state.u[0::2])) < 1e-11 * P0 / M
    if material.saturated:
        assert np.max(np.abs(state.p)) < 1e-9 * P0  # drained: p = 0 from the top
    else:
        assert np.max(np.abs(state.p - K * P0 / M)) < 1e-11 * P0  # solid pressure −tr σ'/3 = −K ε_yy


def test_patch_hydrostatic(graded):
    """Film pressure P0 on a pad sealed at the walls: p = P0 everywhere, u = 0, no flux."""
    mat = PadMaterial(E, NU, permeability=1e-12, viscosity=1.0)
    pad = PoroviscoelasticPad(graded, mat, PadBoundaryConditions(left_drained=False, right_drained=False))
    state, resp = pad.steady_state(np.full(pad.n_top, P0))
    assert np.max(np.abs(state.p - P0)) < 1e-11 * P0
    assert np.max(np.abs(state.u)) < 1e-14
    assert np.max(np.abs(resp.flux)) < 1e-20


def test_patch_incompressible_confined(graded):
    """k = 0, confined: the mixture cannot move, so u = 0 and p = P0 (a pure pressure state)."""
    pad = PoroviscoelasticPad(graded, PadMaterial(E, NU), CONFINED)
    state, _ = pad.steady_state(np.full(pad.n_top, P0))
    assert np.max(np.abs(state.u)) < 1e-14
    assert np.max(np.abs(state.p - P0)) < 1e-11 * P0


def _errors_compressible(n, mixed):
    """Q2 elasticity with u = (S, S), S = sin πx sin πy, u = 0 on ∂Ω of the unit square.

    ``mixed``: the dry pad's Herrmann form [G D_dev, −Bᵀ; −B, −M/K]; else pure displacement.
    """
    mesh = pad_mesh(1.0, 1.0, n, n)
    ops = assemble_operators(mesh)
    G = E / (2 * (1 + NU))
    K = E / (3 * (1 - 2 * NU))
    lam = K - 2 * G / 3
    pi = np.pi

    def exact(x, y):
        s = np.sin(pi * x) * np.sin(pi * (y + 1.0))
        return np.array([s, s])

    @LinearForm
    def body(v, w):
        x, y = w.x[0], w.x[1] + 1.0
        ss = np.sin(pi * x) * np.sin(pi * y)
        cc = np.cos(pi * x) * np.cos(pi * y)
        f = 2 * pi**2 * G * ss - (G + lam) * pi**2 * (cc - ss)  # −GΔu − (G+λ)∇∇·u, both components
        return f * (v[0] + v[1])

    b = asm(body, ops.basis_u)
    if mixed:
        import scipy.sparse as sp

        A = sp.bmat([[G * ops.deviatoric, -ops.coupling.T], [-ops.coupling, -ops.mass / K]], format="csr")
        b = np.concatenate([b, np.zeros(ops.basis_p.N)])
    else:
        A = G * ops.deviatoric + K * ops.volumetric
    u = solve(*condense(A, b, D=ops.basis_u.get_dofs()))[: ops.basis_u.N]
    uh = ops.basis_u.interpolate(u)

    @Functional
    def l2(w):
        e = w["uh"] - exact(w.x[0], w.x[1])
        return e[0] ** 2 + e[1] ** 2

    @Functional
    def h1(w):
        x, y = w.x[0], w.x[1] + 1.0
        dsx = pi * np.cos(pi * x) * np.sin(pi * y)
        dsy = pi * np.sin(pi * x) * np.cos(pi * y)
        g = w["uh"].grad
        return (g[0, 0] - dsx) ** 2 + (g[0, 1] - dsy) ** 2 + (g[1, 0] - dsx) ** 2 + (g[1, 1] - dsy) ** 2

    return np.sqrt(l2.assemble(ops.basis_u, uh=uh)), np.sqrt(h1.assemble(ops.basis_u, uh=uh))


@pytest.mark.parametrize("mixed", [False, True])
def test_q2_convergence_rates(mixed):
    """Q2: L2 error O(h³), H1 error O(h²) (log–log slope within 0.1 of theory), ν = 0.3."""
    ns = np.array([8, 16, 32])
    errs = np.array([_errors_compressible(n, mixed) for n in ns])
    h = 1.0 / ns
    assert abs(_slope(h, errs[:, 0]) - 3.0) < 0.1
    assert abs(_slope(h, errs[:, 1]) - 2.0) < 0.1
    assert errs[-1, 0] < 6e-6 and errs[-1, 1] < 1.5e-3


def _errors_incompressible(n):
    """Taylor–Hood Stokes-type problem: u = curl(sin²πx sin²πy), p = G cos πx cos πy."""
    mesh = pad_mesh(1.0, 1.0, n, n)
    ops = assemble_operators(mesh)
    G = 1.0
    pi = np.pi

    def u_exact(x, y):
        return np.array([pi * np.sin(pi * x) ** 2 * np.sin(2 * pi * y),
                         -pi * np.sin(2 * pi * x) * np.sin(pi * y) ** 2])

    def p_exact(x, y):
        return G * np.cos(pi * x) * np.cos(pi * y)

    @LinearForm
    def body(v, w):
        x, y = w.x[0], w.x[1] + 1.0
        fx = -G * 2 * pi**3 * np.sin(2 * pi * y) * (2 * np.cos(2 * pi * x) - 1) - G * pi * np.sin(pi * x) * np.cos(pi * y)
        fy = G * 2 * pi**3 * np.sin(2 * pi * x) * (2 * np.cos(2 * pi * y) - 1) - G * pi * np.cos(pi * x) * np.sin(pi * y)
        return fx * v[0] + fy * v[1]

    import scipy.sparse as sp

    S = sp.bmat([[G * ops.deviatoric, -ops.coupling.T], [-ops.coupling, None]], format="csr")
    nu = ops.basis_u.N
    rhs = np.concatenate([asm(body, ops.basis_u), np.zeros(ops.basis_p.N)])
    # u = 0 on ∂Ω; pin the pressure at one vertex to its exact value (all-Dirichlet Stokes)
    pin = nu + int(np.argmin(np.hypot(*(ops.basis_p.doflocs - np.array([[0.0], [-1.0]])))))
    x = np.zeros(S.shape[0])
    x[pin] = p_exact(0.0, 0.0)
    D = np.concatenate([ops.basis_u.get_dofs(), [pin]])
    x = solve(*condense(S, rhs, x=x, D=D))
    u, p = x[:nu], x[nu:]
    uh, ph = ops.basis_u.interpolate(u), ops.basis_p.interpolate(p)

    @Functional
    def h1(w):
        x, y = w.x[0], w.x[1] + 1.0
        g = w["uh"].grad
        # exact gradients of u_x = π sin²πx sin2πy, u_y = −π sin2πx sin²πy
        dxx = pi**2 * np.sin(2 * pi * x) * np.sin(2 * pi * y)
        dxy = 2 * pi**2 * np.sin(pi * x) ** 2 * np.cos(2 * pi * y)
        dyx = -2 * pi**2 * np.cos(2 * pi * x) * np.sin(pi * y) ** 2
        dyy = -pi**2 * np.sin(2 * pi * x) * np.sin(2 * pi * y)
        return (g[0, 0] - dxx) ** 2 + (g[0, 1] - dxy) ** 2 + (g[1, 0] - dyx) ** 2 + (g[1, 1] - dyy) ** 2

    @Functional
    def pl2(w):
        return (w["ph"] - p_exact(w.x[0], w.x[1] + 1.0)) ** 2

    div_residual = np.max(np.abs(ops.coupling @ u))
    return np.sqrt(h1.assemble(ops.basis_u, uh=uh)), np.sqrt(pl2.assemble(ops.basis_u, ph=ph)), div_residual


def test_taylor_hood_incompressible_manufactured():
    """Q2/Q1: ‖∇(u − u_h)‖ = O(h²) and ‖p − p_h‖ = O(h²); B u_h = 0 to round-off."""
    ns = np.array([8, 16, 32])
    out = np.array([_errors_incompressible(n) for n in ns])
    h = 1.0 / ns
    assert abs(_slope(h, out[:, 0]) - 2.0) < 0.1
    assert abs(_slope(h, out[:, 1]) - 2.0) < 0.1
    assert np.all(out[:, 2] < 1e-13)


def _parabolic(x, L, W=600.0):
    return 1.5 * W / L * 4.0 * x * (L - x) / L


@pytest.fixture(scope="module")
def small_pad_mesh():
    return pad_mesh(25e-3, 6.25e-3, 16, 6, first_dx=0.5e-3, first_dy=0.4e-3)


def test_k0_divergence_free_and_no_flux(small_pad_mesh):
    """k = 0 reference pad under a parabolic load: ∫q ∇·u = 0 for every Q1 q, to solver precision."""
    pad = PoroviscoelasticPad(small_pad_mesh, PadMaterial.reference(permeability=0.0))
    P = _parabolic(small_pad_mesh.x_nodes, small_pad_mesh.length)
    state, resp = pad.steady_state(P)
    scale = np.max(np.abs(resp.displacement)) * small_pad_mesh.length
    assert pad.divergence_residual(state) < 1e-12 * scale
    # the glued, incompressible pad keeps its volume: ∫ u_y dx over the top (Q2 trace) = 0
    from skfem import ElementQuad2, ElementVector, FacetBasis

    fb = FacetBasis(small_pad_mesh.mesh, ElementVector(ElementQuad2()), facets="top", intorder=4)
    volume = Functional(lambda w: w["u"][1]).assemble(fb, u=fb.interpolate(state.u))
    assert abs(volume) < 1e-12 * scale
    assert resp.displacement.min() < -0.1 * np.max(np.abs(resp.displacement))  # pressed down…
    assert resp.displacement.max() > 0.1 * np.max(np.abs(resp.displacement))   # …and bulging up
    assert np.all(resp.flux == 0.0)
    # and a step from the stress-free state keeps ∇·u = 0 too
    new, _ = pad.step(pad.initial_state(), 0.1, P)
    assert pad.divergence_residual(new) < 1e-12 * scale


def test_dry_converges_to_incompressible_as_nu_to_half(small_pad_mesh):
    """Dry pad at fixed G0 with ν → 0.5 approaches the k = 0 mixed solution, gap ∝ (1 − 2ν)."""
    ref = PadMaterial.reference(permeability=0.0)
    G0 = ref.shear_modulus
    P = _parabolic(small_pad_mesh.x_nodes, small_pad_mesh.length)
    k0 = PoroviscoelasticPad(small_pad_mesh, ref)
    u_inc = k0.steady_state(P)[1].displacement
    gaps = []
    nus = np.array([0.499, 0.4999, 0.49999])
    ops = k0.ops
    for nu in nus:
        dry = PadMaterial(2 * G0 * (1 + nu), nu, prony=ref.prony, saturated=False)
        u_dry = PoroviscoelasticPad(small_pad_mesh, dry, operators=ops).steady_state(P)[1].displacement
        gaps.append(np.max(np.abs(u_dry - u_inc)) / np.max(np.abs(u_inc)))
    gaps = np.array(gaps)
    assert abs(_slope(1 - 2 * nus, gaps) - 1.0) < 0.02
    assert gaps[-1] < 1e-3


@pytest.mark.parametrize("kwargs", [
    dict(left="free", right="free", bottom="roller"),   # rigid sliding left free
    dict(left="clamped"),                               # unknown kind
    dict(top_pore_pressure="wet"),
])
def test_bad_boundary_conditions_rejected(kwargs):
    from porolube.errors import UserInputError

    with pytest.raises(UserInputError):
        PadBoundaryConditions(**kwargs)


def test_bad_surface_pressure_rejected(graded):
    from porolube.errors import UserInputError

    pad = PoroviscoelasticPad(graded, PadMaterial(E, NU, saturated=False))
    with pytest.raises(UserInputError):
        pad.steady_state(np.ones(pad.n_top + 1))
    with pytest.raises(UserInputError):
        pad.step(pad.initial_state(), 0.0, np.ones(pad.n_top))
