"""The files of a history run: the series, the profile snapshots and their VTU files.

==========================  =================================================================
file                        what
==========================  =================================================================
``history.csv``             one row per state: t, W, U, h_o, minimum film, peak pressure,
                            friction (and, for porous pads, the leakage and the pore fluid's
                            share of the load), inlet and outlet flow
``history_snapshots.csv``   the film profiles x, P, h, u_y at the snapshot times (the
                            smallest film, the highest pressure, the end)
``history_<i>.vtu``         with ``output.vtu``: each snapshot's film as a strip of cells
                            between the pad surface and the slider, with P and h
==========================  =================================================================

References
----------
docs/transient.md.
"""
from __future__ import annotations

import numpy as np

from porolube.io.names import columns
from porolube.io.provenance import csv_text

__all__ = ["history_files"]


def _table(table: dict) -> bytes:
    return csv_text(columns(*table), [np.asarray(v, dtype=float) for v in table.values()]).encode("utf-8")


def history_files(analysis, prov: dict, vtu: bool = False) -> dict[str, bytes]:
    """name → bytes of a history analysis (module docstring)."""
    r = analysis.result
    files = {"history.csv": _table(analysis.arrays())}
    snaps = [i for i in analysis.snapshots if i < r.t.size]
    rows = {k: [] for k in ("t_s", "x_m", "P_Pa", "h_m", "u_y_m")}
    for i in snaps:
        n = r.x[i].size
        rows["t_s"].append(np.full(n, r.t[i]))
        for key, arr in (("x_m", r.x), ("P_Pa", r.P), ("h_m", r.h), ("u_y_m", r.u_y)):
            rows[key].append(arr[i])
    if snaps:
        files["history_snapshots.csv"] = _table({k: np.concatenate(v) for k, v in rows.items()})
    if vtu:
        from porolube.pad.vtu import vtu_bytes

        for k, i in enumerate(snaps):
            x, h, u = r.x[i], r.h[i], r.u_y[i]
            n = x.size
            points = np.vstack([np.column_stack([x, u]), np.column_stack([x, u + h])])
            cells = np.column_stack([np.arange(n - 1), np.arange(1, n), n + np.arange(1, n), n + np.arange(n - 1)])
            data = {"P_Pa": np.concatenate([r.P[i], r.P[i]]), "h_m": np.concatenate([h, h])}
            files[f"history_{k}.vtu"] = vtu_bytes(points, cells, data, record={**prov, "t_s": float(r.t[i])})
    return files
