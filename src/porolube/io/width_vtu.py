"""VTU files of a finite pad (docs/finite-width.md, "Running one"): the 3-D pad and the film.

``pad_steady.vtu`` — the pad's box (hexahedra, x along the sliding direction, y up, z across; the
modelled half of the width for a symmetric case), with point data ``displacement`` (m, 3
components; a flexible pad's relaxed, steady displacement) and ``pore_pressure`` (Pa; a porous pad,
rigid or flexible: the steady Darcy field; a nonporous flexible pad: the incompressible mixture's
pressure); ``film.vtu`` — the film over the pad's top face (quadrilaterals at y = 0), with
``pressure`` (Pa), ``film_thickness`` (m) and ``surface_displacement`` (m, u_y).  Values are those
at the mesh vertices; ParaView's "Warp By Vector" on ``displacement`` shows the deflected pad.
"""
from __future__ import annotations

import numpy as np

__all__ = ["width_vtu_files"]


def _vertex_values(basis, values: np.ndarray) -> np.ndarray:
    """A nodal field of a scalar basis at its mesh's vertices."""
    return np.asarray(values)[basis.nodal_dofs[0]]


def width_vtu_files(result, record: dict) -> dict[str, bytes]:
    """``pad_steady.vtu`` (where the pad has fields) and ``film.vtu`` of a finite pad's steady state."""
    from porolube.pad.vtu import hex_cells, vtu_bytes

    s, bearing = result.steady, result.model.bearing
    fm = s.mesh
    files = {}
    P_free = s.P_dofs[fm.free]
    pad = getattr(bearing, "pad", None)
    field = {"time_s": np.array([0.0])}
    if pad is not None and hasattr(pad, "scalar_basis"):  # a flexible pad: its relaxed, steady state
        basis = pad.scalar_basis
        state = pad.steady_state(P_free)[0]
        u = state.u.reshape(-1, 3)
        data = {"displacement": u[basis.nodal_dofs[0]]}
        p_basis = pad.ops.basis_p
        data["pore_pressure"] = _vertex_values(p_basis, state.p)
        files["pad_steady.vtu"] = vtu_bytes(basis.mesh.p.T, hex_cells(basis.mesh), data, field, record,
                                            cell_type="hexahedron")
    elif pad is not None:  # a rigid porous pad: its steady Darcy flow
        basis = pad.basis
        data = {"pore_pressure": _vertex_values(basis, pad.pore_pressure(P_free))}
        files["pad_steady.vtu"] = vtu_bytes(basis.mesh.p.T, hex_cells(basis.mesh), data, field, record,
                                            cell_type="hexahedron")
    mesh = fm.mesh
    points = np.column_stack([mesh.p[0], np.zeros(mesh.p.shape[1]), mesh.p[1]])
    h = getattr(s, "h_dofs", None)
    if h is None:  # a rigid pad: the slider's gap
        h = s.h_o + (s.h[0] - s.h_o) * (1.0 - fm.dof_x / fm.length)
    u_y = getattr(s, "u_y_dofs", None)
    film = {"pressure": _vertex_values(fm.basis, s.P_dofs), "film_thickness": _vertex_values(fm.basis, h),
            "surface_displacement": _vertex_values(fm.basis, np.zeros(fm.basis.N) if u_y is None else u_y)}
    files["film.vtu"] = vtu_bytes(points, mesh.t.T, film, field, record)
    return files
