"""Pad field recovery (effective stress from the hereditary integrals), VTU output and plots."""
from __future__ import annotations

import numpy as np
import pytest

from porolube.pad.fields import pad_fields
from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import (
    PadBoundaryConditions,
    PadMaterial,
    PoroviscoelasticPad,
    geometric_steps,
)
from porolube.pad.prony import PronySeries

P0 = 1.0e4
CONFINED = PadBoundaryConditions(left="roller", right="roller", bottom="roller",
                                 left_drained=False, right_drained=False, top_pore_pressure="zero")
VISCO = PronySeries(g=(0.5, 0.2), k=(0.1, 0.3), tau=(0.3, 3.0))


@pytest.fixture(scope="module")
def block():
    return pad_mesh(2e-3, 1e-3, 4, 3, first_dy=0.2e-3)


def test_confined_creep_stress_stays_in_equilibrium(block):
    """Dry Prony block creeping under P0: σ'_yy = −P0 at every time (1-D equilibrium), while
    σ'_xx relaxes from the instantaneous (K0 − 2G0/3)/M0 ratio; both recovered from the
    hereditary integrals at the vertices."""
    mat = PadMaterial(15e6, 0.3, prony=VISCO, saturated=False)
    pad = PoroviscoelasticPad(block, mat, CONFINED)
    load = np.full(pad.n_top, P0)
    state, _ = pad.instantaneous_jump(pad.initial_state(), load)
    G0, K0 = mat.shear_modulus, mat.bulk_modulus
    f0 = pad_fields(pad, state)
    assert np.max(np.abs(f0.effective_stress[:, 1] + P0)) < 1e-8 * P0
    lateral0 = -P0 * (K0 - 2 * G0 / 3) / (K0 + 4 * G0 / 3)
    assert np.max(np.abs(f0.effective_stress[:, 0] - lateral0)) < 1e-8 * P0
    state = pad.run(state, geometric_steps(1e-3, 10.0, 5), load).final_state
    f1 = pad_fields(pad, state)
    assert np.max(np.abs(f1.effective_stress[:, 1] + P0)) < 1e-8 * P0
    assert np.max(np.abs(f1.effective_stress[:, 3])) < 1e-8 * P0
    assert abs(f1.effective_stress[0, 0] - lateral0) > 0.05 * P0  # the lateral stress has moved


def test_incompressible_fields(block):
    """k = 0 confined: the pore pressure carries the load, σ' = 0, total σ_yy = −P0."""
    pad = PoroviscoelasticPad(block, PadMaterial(15e6, 0.3, prony=VISCO), CONFINED)
    state, _ = pad.steady_state(np.full(pad.n_top, P0))
    f = pad_fields(pad, state)
    assert np.max(np.abs(f.effective_stress)) < 1e-8 * P0
    assert np.max(np.abs(f.total_stress[:, 1] + P0)) < 1e-8 * P0
    assert np.all(f.darcy_flux == 0)


def test_darcy_flux_field():
    """Steady drained flow, p = P0 sin(πx/L) on top, drained walls, sealed base:
    p = P0 sin(πx/L) cosh(π(y+H)/L)/cosh(πH/L).  The L2-projected vertex flux matches
    w = −(k/μ)∇p within 5 % of its maximum (measured 3.5 %, worst on the surface, O(h));
    the consistent nodal surface flux, which the film uses, within 0.5 % (measured 0.25 %)."""
    L, H = 4e-3, 1e-3
    mesh = pad_mesh(L, H, 16, 6)
    mat = PadMaterial(1e6, 0.3, permeability=1e-14, viscosity=0.1)
    pad = PoroviscoelasticPad(mesh, mat)
    state, resp = pad.steady_state(P0 * np.sin(np.pi * mesh.x_nodes / L))
    f = pad_fields(pad, state)
    x, y = f.points[:, 0], f.points[:, 1]
    c = np.pi / L
    wx = -mat.mobility * P0 * c * np.cos(c * x) * np.cosh(c * (y + H)) / np.cosh(c * H)
    wy = -mat.mobility * P0 * c * np.sin(c * x) * np.sinh(c * (y + H)) / np.cosh(c * H)
    scale = np.max(np.abs(wx))
    assert np.max(np.abs(f.darcy_flux[:, 0] - wx)) < 0.01 * scale
    assert np.max(np.abs(f.darcy_flux[:, 1] - wy)) < 0.05 * scale
    # consistent nodal flux ≈ w_y(x_j, 0) × the node's share of the surface (interior nodes)
    wy_top = -mat.mobility * P0 * c * np.sin(c * mesh.x_nodes) * np.tanh(c * H)
    pointwise = resp.flux / pad.ops.nodal_length
    assert np.max(np.abs(pointwise[1:-1] - wy_top[1:-1])) < 0.005 * np.max(np.abs(wy_top))
    # fluid leaves the film into the pad where ∂p/∂y > 0 (docs/theory.md, "Film: modified Reynolds equation"): here everywhere
    assert np.all(resp.flux[1:-1] < 0)


def test_vtu_round_trip(tmp_path, block):
    import meshio

    from porolube.pad.vtu import read_provenance, write_vtu

    mat = PadMaterial(15e6, 0.3, prony=VISCO, permeability=1e-14)
    pad = PoroviscoelasticPad(block, mat)
    x = block.x_nodes
    state, _ = pad.steady_state(P0 * 4 * x * (x[-1] - x) / x[-1] ** 2)
    f = pad_fields(pad, state)
    out = write_vtu(tmp_path / "pad.vtu", f, input_hash="abc123")
    back = meshio.read(out)
    assert back.points.shape == (f.points.shape[0], 3)
    assert np.allclose(back.point_data["displacement"][:, :2], f.displacement, rtol=1e-12, atol=0)
    assert np.allclose(back.point_data["pore_pressure"], f.pore_pressure, rtol=1e-12, atol=0)
    assert np.allclose(back.point_data["effective_stress"], f.effective_stress, rtol=1e-12, atol=0)
    assert back.cells_dict["quad"].shape == f.cells.shape
    prov = read_provenance(out)
    assert prov["input_sha256"] == "abc123" and prov["package"] == "porolube"
    assert [p.name for p in tmp_path.iterdir()] == ["pad.vtu"]  # no temporary left behind


def test_plots_return_axes(block):
    from porolube.report.pad_plots import plot_deformed_mesh, plot_pad_field

    pad = PoroviscoelasticPad(block, PadMaterial(15e6, 0.3, prony=VISCO, permeability=1e-14))
    x = block.x_nodes
    state, _ = pad.steady_state(P0 * 4 * x * (x[-1] - x) / x[-1] ** 2)
    f = pad_fields(pad, state)
    ax = plot_pad_field(f, "pore_pressure")
    assert len(ax.collections) >= 1
    assert ax.get_xlim()[1] == pytest.approx(2.0, rel=1e-9)  # mm
    ax2 = plot_deformed_mesh(f, scale=100.0)
    moved = ax2.collections[-1].get_paths()[0].vertices
    assert moved.shape[1] == 2
    expected = (f.points[f.cells[0]] + 100.0 * f.displacement[f.cells[0]]) * 1e3
    assert np.allclose(moved[:4], expected, rtol=1e-12, atol=1e-12)
    import matplotlib.pyplot as plt

    plt.close("all")
