"""VTU files of a finite pad (docs/finite-width.md, "Running one"): ``pad_steady.vtu`` and ``film.vtu``.

Read back with meshio, as ParaView would: the pad's hexahedra are in VTK's order (positive volume at
every corner), its top face's displacement is the film's surface displacement and its pore pressure the
film pressure at the same vertices, and a run with ``output.vtu`` writes both files.
"""
from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import meshio
import numpy as np
import pytest

from porolube.coupled.models import model_for
from porolube.io.case import load_case
from porolube.io.width_vtu import width_vtu_files

ROOT = Path(__file__).resolve().parents[1]
FINITE = ["geometry.width=25mm", "operation.load=15 N"]
COARSE = ["numerics.nx=40", "numerics.ny=12"]


def _files(tmp_path, case_file, extra=()):
    case = load_case(ROOT / "cases" / case_file, FINITE + list(extra))
    model = model_for(case)
    result = SimpleNamespace(model=model, steady=model.steady())
    out = {}
    for name, data in width_vtu_files(result, {"input_sha256": "test"}).items():
        (tmp_path / name).write_bytes(data)
        out[name] = meshio.read(tmp_path / name)
    return result, out


def _corner_volumes(mesh) -> np.ndarray:
    """det[p1 − p0, p3 − p0, p4 − p0] of every hexahedron (VTK order: positive when the cell is not inverted)."""
    c = mesh.cells_dict["hexahedron"]
    p = mesh.points
    return np.linalg.det(np.stack([p[c[:, 1]] - p[c[:, 0]], p[c[:, 3]] - p[c[:, 0]], p[c[:, 4]] - p[c[:, 0]]], axis=1))


@pytest.mark.parametrize("case_file", ["flexible_porous_k1e-15.toml", "flexible_nonporous.toml"])
def test_a_flexible_pads_vtu_is_its_steady_state(tmp_path, case_file):
    result, files = _files(tmp_path, case_file, COARSE)
    pad, film = files["pad_steady.vtu"], files["film.vtu"]
    assert np.all(_corner_volumes(pad) > 0)
    top = np.flatnonzero(np.abs(pad.points[:, 1]) < 1e-12)
    lookup = {(round(x, 12), round(z, 12)): i for i, (x, _, z) in enumerate(film.points)}
    at = np.array([lookup[(round(pad.points[i, 0], 12), round(pad.points[i, 2], 12))] for i in top])
    u = pad.point_data["displacement"]
    assert np.allclose(u[top, 1], film.point_data["surface_displacement"][at], rtol=0, atol=1e-12 * np.abs(u).max())
    if "nonporous" not in case_file:
        assert np.allclose(pad.point_data["pore_pressure"][top], film.point_data["pressure"][at], rtol=1e-10,
                           atol=1e-9 * film.point_data["pressure"].max())
    # vertex values: the Q2 film's minimum may sit at a mid-side node
    h = film.point_data["film_thickness"]
    assert result.steady.min_film * (1 - 1e-12) <= h.min() < 1.01 * result.steady.min_film


def test_a_rigid_porous_pads_vtu_and_a_run_that_asks_for_it(tmp_path):
    _, files = _files(tmp_path, "rigid_porous_k1e-14.toml")
    assert np.all(_corner_volumes(files["pad_steady.vtu"]) > 0)
    assert "displacement" not in files["pad_steady.vtu"].point_data
    assert np.all(files["film.vtu"].point_data["surface_displacement"] == 0.0)
    import porolube
    from porolube.io.outputs import run_files

    case = load_case(ROOT / "cases" / "rigid_nonporous.toml", FINITE + ["output.vtu=true"])
    names = run_files(porolube.run(case), plots=False)
    assert "film.vtu" in names and "pad_steady.vtu" not in names  # an impermeable rigid pad has no fields
