"""The corner-refined pad mesh (porolube.pad.corner_mesh; docs/theory.md, "Corner-refined pad mesh").

* the mesh is conforming (every facet with one cell lies on a named boundary), its cells
  are counter-clockwise and fill [0, L] × [−H, 0] exactly, its top vertices are the film
  nodes computed without the mesh, and its vertex count is the closed form;
* the graded outer nodes (density_nodes) have the requested end cells, and doubling n
  halves every cell;
* the corner patch's rings fit S/core exactly, its cells are nearly square, and doubling
  the cell counts halves them;
* the Q2/Q1 pad on it passes the uniaxial-strain patch test to round-off and converges at
  the optimal rates for a smooth manufactured solution (H1 slope 2).
"""
from __future__ import annotations

import numpy as np
import pytest
from skfem import Functional, LinearForm, asm, condense, solve

from porolube.pad.corner_mesh import corner_mesh, corner_spec, corner_top_nodes, density_nodes
from porolube.pad.poroviscoelastic import PadBoundaryConditions, PadMaterial, PoroviscoelasticPad, assemble_operators

L, H = 25e-3, 6.25e-3


def _areas(mesh):
    x, y = mesh.p[0, mesh.t], mesh.p[1, mesh.t]
    return 0.5 * sum(x[k] * y[(k + 1) % 4] - x[(k + 1) % 4] * y[k] for k in range(4))


@pytest.mark.parametrize("nx, ny", [(20, 6), (40, 12), (80, 24), (113, 34)])
def test_corner_mesh_is_conforming_and_fills_the_pad(nx, ny):
    spec = corner_spec(L, H, nx, ny)
    pm = corner_mesh(spec)
    m = pm.mesh
    area = _areas(m)
    assert np.all(area > 0)
    assert area.sum() == pytest.approx(L * H, rel=1e-13)
    # no hanging node: the facets with one cell are exactly the named boundaries' facets
    named = np.unique(np.concatenate(list(m.boundaries.values())))
    assert np.array_equal(np.sort(m.boundary_facets()), named)
    assert np.array_equal(pm.x_nodes, corner_top_nodes(spec))
    assert pm.x_nodes[0] == 0.0 and pm.x_nodes[-1] == L and np.all(np.diff(pm.x_nodes) > 0)
    from porolube.analysis.accuracy import vertices_of
    from porolube.io.case import reference_case, apply_overrides

    case = apply_overrides(reference_case("flexible_porous_k1e-15"), [f"numerics.nx={nx}", f"numerics.ny={ny}"])
    assert vertices_of(case) == m.nvertices


def test_corner_patch_geometry_and_family():
    base = corner_spec(L, H, 80, 24).patch()
    assert base.cells == 2 and base.size == pytest.approx(2 * 1e-4 * L)
    assert base.core * base.ring_ratio**base.rings == pytest.approx(base.size, rel=1e-12)
    assert 1.3 < base.ring_ratio <= 1.5
    fine = corner_spec(L, H, 160, 48).patch()
    assert fine.cells == 4 and fine.size == pytest.approx(base.size)  # the same patch, cells halved
    assert fine.ring_ratio == pytest.approx(np.sqrt(base.ring_ratio), rel=0.05)
    # film cells along the top fall geometrically into the corner, down to the core
    x = corner_top_nodes(corner_spec(L, H, 80, 24))
    d = np.diff(x)
    assert d[-1] < 5e-9 and d.max() <= 3 * L / (80 - 2) * (1 + 1e-12)  # the cap of the outer mesh


def test_corner_patch_cells_are_nearly_square():
    pm = corner_mesh(corner_spec(L, H, 80, 24))
    m = pm.mesh
    centre = m.p[:, m.t].mean(axis=1)
    near = (L - centre[0] < pm.patch.size) & (-centre[1] < pm.patch.size)
    edges = np.stack([np.hypot(*(m.p[:, m.t[(k + 1) % 4]] - m.p[:, m.t[k]])) for k in range(4)])
    aspect = edges.max(axis=0) / edges.min(axis=0)
    assert near.sum() > 30 and aspect[near].max() < 3.5


@pytest.mark.parametrize("first_a, first_b", [(1e-6, 1e-8), (None, 1e-6), (1e-5, None)])
def test_density_nodes_end_cells_and_halving(first_a, first_b):
    x = density_nodes(1.0, 40, first_a, first_b)
    d = np.diff(x)
    assert x[0] == 0.0 and x[-1] == 1.0 and np.all(d > 0)
    if first_a is not None:
        assert first_a <= d[0] < 2.0 * first_a
    if first_b is not None:
        assert first_b <= d[-1] < 2.0 * first_b
    assert d.max() <= 3.0 / 40 * (1 + 1e-12)
    x2 = density_nodes(1.0, 80, None if first_a is None else first_a / 2, None if first_b is None else first_b / 2)
    # every other node of the doubled mesh is a node of the first: the family is nested
    local = np.minimum(np.r_[d[0], d], np.r_[d, d[-1]])
    assert np.max(np.abs(x2[::2] - x) / local) < 1e-9


CONFINED = PadBoundaryConditions(left="roller", right="roller", bottom="roller",
                                 left_drained=False, right_drained=False, top_pore_pressure="zero")


def test_patch_uniaxial_strain_on_the_corner_mesh():
    """Uniform top load on a confined block: u_y = −P0 (y + H)/M exactly, also inside the patch."""
    pm = corner_mesh(corner_spec(2.0, 1.0, 16, 8, wall_cell=0.02, corner_cell=1e-6))
    mat = PadMaterial(1e6, 0.3, saturated=False)
    pad = PoroviscoelasticPad(pm, mat, CONFINED, setup_cache=None)
    P0 = 1e4
    state, _ = pad.steady_state(np.full(pad.n_top, P0))
    M = mat.bulk_modulus + 4.0 * mat.shear_modulus / 3.0
    y = pad.ops.basis_u.doflocs[1]
    exact = -P0 / M * (y + 1.0)
    assert np.max(np.abs(state.u[1::2] - exact[1::2])) < 1e-10 * P0 / M
    assert np.max(np.abs(state.u[0::2])) < 1e-10 * P0 / M


def _h1_error(nx, ny):
    """Compressible elasticity, u = (s, s), s = sin πx sin π(y+1), on a corner mesh of [0, 1]²."""
    pm = corner_mesh(corner_spec(1.0, 1.0, nx, ny, wall_cell=0.4 / nx, corner_cell=1e-3 / nx))
    ops = assemble_operators(pm)
    G, K, pi = 1.0, 2.0, np.pi

    @LinearForm
    def body(v, w):
        x, y = w.x[0], w.x[1] + 1.0
        s = np.sin(pi * x) * np.sin(pi * y)
        sxy = pi**2 * np.cos(pi * x) * np.cos(pi * y)
        lam = K - 2.0 * G / 3.0
        # −div σ for u = (s, s): σ = 2G ε + λ (∇·u) I
        fx = -(2 * G * (-pi**2 * s) + G * (-pi**2 * s + sxy) + lam * (-pi**2 * s + sxy))
        fy = -(2 * G * (-pi**2 * s) + G * (-pi**2 * s + sxy) + lam * (-pi**2 * s + sxy))
        return fx * v[0] + fy * v[1]

    A = G * ops.deviatoric + K * ops.volumetric
    u = solve(*condense(A, asm(body, ops.basis_u), D=ops.basis_u.get_dofs()))
    uh = ops.basis_u.interpolate(u)

    @Functional
    def h1(w):
        x, y = w.x[0], w.x[1] + 1.0
        dsx = pi * np.cos(pi * x) * np.sin(pi * y)
        dsy = pi * np.sin(pi * x) * np.cos(pi * y)
        g = w["uh"].grad
        return (g[0, 0] - dsx) ** 2 + (g[0, 1] - dsy) ** 2 + (g[1, 0] - dsx) ** 2 + (g[1, 1] - dsy) ** 2

    return np.sqrt(h1.assemble(ops.basis_u, uh=uh))


def test_q2_converges_at_second_order_on_corner_meshes():
    ns = np.array([12, 24, 48])
    errs = np.array([_h1_error(n, n) for n in ns])
    slope = np.polyfit(np.log(1.0 / ns), np.log(errs), 1)[0]
    assert abs(slope - 2.0) < 0.2, (slope, errs)
