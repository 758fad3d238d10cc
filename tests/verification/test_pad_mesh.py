"""Graded pad meshes: sizes, grading and boundary tags (porolube.pad.mesh)."""
import numpy as np
import pytest

from porolube.pad.mesh import geometric_spacing, graded_nodes, pad_mesh


def test_geometric_spacing_fills_length_with_requested_first_cell():
    sizes = geometric_spacing(1.0, 20, 1e-3)
    assert sizes.sum() == pytest.approx(1.0, rel=1e-12)
    assert sizes[0] == pytest.approx(1e-3, rel=1e-12)
    ratios = sizes[1:] / sizes[:-1]
    assert np.allclose(ratios, ratios[0], rtol=1e-10) and ratios[0] > 1


def test_geometric_spacing_uniform_when_first_cell_large():
    assert np.allclose(geometric_spacing(2.0, 4, 1.0), 0.5)


@pytest.mark.parametrize("ends", ["both", "start", "stop", "none"])
def test_graded_nodes_are_increasing_and_span_interval(ends):
    x = graded_nodes(0.0, 0.025, 31, 1e-5, ends)
    assert x[0] == 0.0 and x[-1] == 0.025 and x.size == 32
    assert np.all(np.diff(x) > 0)


def test_graded_nodes_both_ends_refined_symmetrically():
    x = graded_nodes(0.0, 1.0, 40, 1e-3, "both")
    dx = np.diff(x)
    assert dx[0] == pytest.approx(1e-3, rel=1e-9) and dx[-1] == pytest.approx(1e-3, rel=1e-9)
    assert np.allclose(dx, dx[::-1], rtol=1e-9)


def test_pad_mesh_boundaries_and_surface_refinement():
    pm = pad_mesh(0.025, 0.00625, 16, 8, first_dx=1e-4, first_dy=5e-5)
    m = pm.mesh
    assert m.p.shape[1] == 17 * 9 and m.t.shape[1] == 16 * 8
    top = m.facets[:, m.boundaries["top"]]
    assert np.allclose(m.p[1, top], 0.0)
    assert m.boundaries["top"].size == 16 and m.boundaries["left"].size == 8
    assert np.diff(pm.y_nodes)[-1] == pytest.approx(5e-5, rel=1e-9)  # finest at y = 0
    assert pm.y_nodes[0] == -0.00625


@pytest.mark.parametrize("first_dx", [5e-6, 1e-6, 3e-7])
def test_top_operators_on_micrometre_wall_cells(first_dx):
    """The surface operators assemble on µm wall cells at both walls (each half of the
    surface is mapped with its own wall at x = 0), and are exact: the nodal lengths sum to
    L, and a uniform pressure's consistent load has resultant −L on u_y, none on u_x, and
    its centre at L/2."""
    from porolube.pad.poroviscoelastic import assemble_operators

    L = 25e-3
    mesh = pad_mesh(L, 6.25e-3, 40, 6, first_dx=first_dx, first_dy=1e-4)
    ops = assemble_operators(mesh)
    assert ops.nodal_length.sum() == pytest.approx(L, rel=1e-13)
    assert ops.nodal_length[0] == pytest.approx(0.5 * mesh.x_nodes[1], rel=1e-12)
    assert ops.nodal_length[-1] == pytest.approx(0.5 * (L - mesh.x_nodes[-2]), rel=1e-12)
    uniform = ops.top_load @ np.ones(ops.top_vertices.size)
    b = ops.basis_u
    x = b.doflocs[0]
    ux, y_dofs = ([np.concatenate([b.nodal_dofs[c], b.facet_dofs[c], b.interior_dofs[c]]) for c in (0, 1)])
    assert uniform[y_dofs].sum() == pytest.approx(-L, rel=1e-13)
    assert np.max(np.abs(uniform[ux])) < 1e-15 * L
    assert (x[y_dofs] @ uniform[y_dofs]) == pytest.approx(-0.5 * L * L, rel=1e-12)
