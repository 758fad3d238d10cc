"""VTU output of pad fields for ParaView (meshio), written atomically with provenance.

Point data: ``displacement`` (m, 3 components with z = 0 so ParaView can warp by it),
``pore_pressure`` (Pa; saturated pads), ``effective_stress`` (Pa; xx, yy, zz, xy),
``darcy_flux`` (m/s, 3 components).  The provenance record (package version, git
revision, input hash, date) is embedded as an XML comment after the XML declaration.
"""
from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

from porolube.io.provenance import atomic_write_bytes, provenance
from porolube.pad.fields import PadFields


def _pad3(a: np.ndarray) -> np.ndarray:
    return np.column_stack([a, np.zeros(a.shape[0])])


def vtu_bytes(points: np.ndarray, cells: np.ndarray, point_data: dict, field_data: dict | None = None,
              record: dict | None = None, cell_type: str = "quad") -> bytes:
    """A VTU file of a quadrilateral (or hexahedral) mesh, as bytes, with ``record`` embedded as an XML comment.

    The one VTU writer of the package (pad fields, a rigid pad's pore pressure, a finite pad's
    3-D pad and its film).

    Parameters
    ----------
    points : ndarray — (n_v, 2) vertex coordinates in the plane, or (n_v, 3) (m)
    cells : ndarray — (n_c, 4) quadrilateral vertex indices, or (n_c, 8) hexahedra in VTK's order
    point_data : dict — name → (n_v,) or (n_v, k) array (SI)
    field_data : dict, optional — name → small array
    record : dict, optional — provenance, embedded after the XML declaration
    cell_type : str — "quad" or "hexahedron"
    """
    import meshio

    points = np.asarray(points, dtype=float)
    mesh = meshio.Mesh(points if points.shape[1] == 3 else _pad3(points), [(cell_type, np.asarray(cells))],
                       point_data=point_data, field_data=field_data or {})
    # meshio writes to a named file, so render into a private temporary file first
    fd, tmp = tempfile.mkstemp(suffix=".vtu", prefix=".porolube-vtu-")
    os.close(fd)
    try:
        meshio.write(tmp, mesh, file_format="vtu")
        text = Path(tmp).read_text(encoding="utf-8")
    finally:
        os.unlink(tmp)
    if record is not None:
        comment = json.dumps(record).replace("--", "- -")
        head, sep, body = text.partition("?>")
        text = (f"{head}{sep}\n<!-- porolube provenance: {comment} -->{body}" if sep
                else f"<!-- porolube provenance: {comment} -->\n{text}")
    return text.encode("utf-8")


def fields_vtu_bytes(fields: PadFields, input_hash: str | None = None) -> bytes:
    """The VTU bytes of pad ``fields`` (module docstring), with provenance."""
    point_data = {
        "displacement": _pad3(fields.displacement),
        "effective_stress": fields.effective_stress,
        "darcy_flux": _pad3(fields.darcy_flux),
    }
    if fields.pore_pressure is not None:
        point_data["pore_pressure"] = fields.pore_pressure
    return vtu_bytes(fields.points, fields.cells, point_data, {"time_s": np.array([fields.t])},
                     provenance(input_hash=input_hash, t_s=fields.t))


def write_vtu(path: str | os.PathLike, fields: PadFields, input_hash: str | None = None) -> Path:
    """Write ``fields`` to a VTU file at ``path`` (atomic: temporary file, then rename).

    Parameters
    ----------
    path : path-like — destination, normally ending in ``.vtu``
    fields : PadFields — vertex fields (see :func:`porolube.pad.fields.pad_fields`)
    input_hash : str, optional — SHA-256 of the case that produced them

    Returns
    -------
    Path — the written file
    """
    return atomic_write_bytes(Path(path), fields_vtu_bytes(fields, input_hash))


def read_provenance(path: str | os.PathLike) -> dict:
    """The provenance record embedded by :func:`write_vtu`."""
    text = Path(path).read_text(encoding="utf-8")
    start = text.index("<!-- porolube provenance: ") + len("<!-- porolube provenance: ")
    return json.loads(text[start: text.index(" -->", start)])


def hex_cells(mesh) -> np.ndarray:
    """The (n_c, 8) vertex indices of a scikit-fem hexahedral mesh in VTK's order (scikit-fem's own
    mapping, :mod:`skfem.io.meshio`)."""
    from skfem.io.meshio import to_meshio

    return to_meshio(mesh, encode_cell_data=False).cells_dict["hexahedron"]
