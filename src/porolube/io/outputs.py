"""Writing a run's files: ``write_outputs(result, out_dir)``.

:func:`run_files` turns a :class:`porolube.analysis.results.RunResult` into file contents
(name → bytes) and :func:`write_outputs` commits them to an output folder as one set
(:mod:`porolube.io.folder`): the folder then holds this run's files and nothing left over
from an earlier run.  Every CSV has its header on line 1 and takes its columns from
:mod:`porolube.io.names`; provenance lives in ``result.json`` and in the figures' metadata;
``case.toml`` is the resolved case, which ``porolube run case.toml`` runs again.

=============================  ================================================
file                           when
=============================  ================================================
``result.json``                always (``"status"``: complete, partial or failed)
``case.toml``                  always: the resolved case
``profiles.csv``               a steady state: x, h, P
``film_map.csv``               a finite pad: x, z, h, P over the pad's face
``profiles_vs_rigid.csv``      a flexible pad: with u_y and the rigid pad's h, P
``creep.csv``                  a creep test: t, D, C
``creep_balances.csv``         a flexible pad's creep: mass and load balance per step
``spectra.csv``                storage, loss, damping and loss factor (the route in result.json)
``spectra_direct.csv``         the direct K*(ω)
``spectra_fitted_vs_direct``   both routes side by side, and ``fit_error.csv`` per decade
``load_curve.csv``             the load curve h_o(W)
``history*.csv``, ``*.vtu``    a history run: :mod:`porolube.io.history_files`
``*.vtu``                      with ``output.vtu``: pad fields for ParaView
``*.png``, ``*.pdf``           with ``output.plots``: :mod:`porolube.report.figures`
=============================  ================================================

References
----------
docs/errors.md (plain files, one run per folder, inputs recorded); docs/outputs.md (one names table).
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from porolube.io.folder import commit_files
from porolube.io.names import columns
from porolube.io.provenance import csv_text

__all__ = ["run_files", "write_outputs", "table_bytes", "json_bytes"]


def table_bytes(table: dict) -> bytes:
    """CSV bytes of ``{column name: values}``; every name must be in the names table."""
    header = columns(*table)
    return csv_text(header, [np.asarray(v, dtype=float) for v in table.values()]).encode("utf-8")


def json_bytes(record: dict) -> bytes:
    return (json.dumps(record, indent=2, allow_nan=False) + "\n").encode("utf-8")


def _spectra_table(sp, errors: dict | None = None, band=None, per_depth: bool = True) -> dict:
    """A spectra CSV: ω, storage, loss, damping and loss factor; with ``errors`` (part → array
    over ω) each part's relative error estimate beside it, with ``band`` (ω_low, ω_high) whether
    each ω is pinned down by the creep record.  ``per_depth`` False: a finite pad's totals (N/m, N·s/m)."""
    import numpy as np

    from porolube.io.names import error_column

    k, c = ("N_per_m2", "Ns_per_m2") if per_depth else ("N_per_m", "Ns_per_m")
    table = {"omega_rad_s": sp.omega, f"storage_{k}": sp.storage, f"loss_{k}": sp.loss,
             f"damping_{c}": sp.damping, "loss_factor": sp.loss_tangent}
    for part in ("storage", "loss"):
        values = (errors or {}).get(part)
        if values is not None and np.size(values) == np.size(sp.omega):
            table[error_column(f"{part}_{k}")] = np.asarray(values, dtype=float)
    if band is not None:
        w = np.asarray(sp.omega)
        table["supported_by_creep"] = ((w >= band[0]) & (w <= band[1])).astype(int)
    return table


def _errors(result, prefix: str, finite: bool = False) -> dict | None:
    acc = result.accuracy
    if acc is None:
        return None
    unit = "N_per_m" if finite else "N_per_m2"
    return {part: acc.estimates.get(f"{prefix}.{part}_{unit}") for part in ("storage", "loss")}


def run_files(result, plots: bool | None = None, vtu: bool | None = None,
              style: str | None = None) -> dict[str, bytes]:
    """The files of a run, name → bytes (see the module docstring).

    Parameters
    ----------
    result : RunResult
    plots, vtu : bool, optional — default: the case's ``output.plots`` and ``output.vtu``
    style : str, optional — the figures' style, ``paper`` (default) or ``screen``
        (:mod:`porolube.report.style`)

    Returns
    -------
    dict — ``result.json`` last
    """
    case = result.case
    plots = case.output.plots if plots is None else plots
    vtu = case.output.vtu if vtu is None else vtu
    record = result.to_dict()
    files: dict[str, bytes] = {"case.toml": case.to_toml_text().encode("utf-8")}
    s = result.steady
    if s is not None:
        files["profiles.csv"] = table_bytes({"x_m": s.x, "h_m": s.h, "P_Pa": s.P})
        if getattr(s, "P_dofs", None) is not None:  # a finite pad: the whole face (docs/finite-width.md)
            from porolube.report.width_plots import face_table

            files["film_map.csv"] = table_bytes(face_table(s))
        rigid = result.companions.get("rigid_pad")
        if rigid is not None:
            files["profiles_vs_rigid.csv"] = table_bytes({
                "x_m": s.x, "h_m": s.h, "P_Pa": s.P, "u_y_m": s.u_y, "h_rigid_m": rigid.h, "P_rigid_Pa": rigid.P})
    c = result.creep
    finite = getattr(result.model, "finite_width", False)
    if c is not None:
        files["creep.csv"] = table_bytes({"time_s": c.t, "displacement_m": c.D,
                                          ("compliance_m_per_N" if finite else "compliance_m2_per_N"): c.C})
        if hasattr(c, "mass_imbalance"):
            files["creep_balances.csv"] = table_bytes({
                "time_s": c.t[1:], "inlet_flow_m2_per_s": c.inlet_flow, "outlet_flow_m2_per_s": c.outlet_flow,
                "leakage_m2_per_s": c.leakage, "film_volume_rate_m2_per_s": c.film_volume_rate,
                "mass_imbalance": c.mass_imbalance, "mass_tolerance": c.mass_tolerance,
                "load_imbalance": c.load_imbalance, "newton_iterations": c.newton_per_step})
    h = result.harmonic
    if result.spectra is not None:
        files["spectra.csv"] = table_bytes(_spectra_table(result.spectra, _errors(result, "spectra", finite),
                                                          result.fitted_spectra_band, per_depth=not finite))
    if h is not None:
        d = h.direct.spectra()
        files["spectra_direct.csv"] = table_bytes(_spectra_table(d, _errors(result, "harmonic.direct", finite),
                                                                 per_depth=not finite))
        if h.fit is not None:
            from porolube.rheology.spectrum import spectra as tabulate

            f = tabulate(h.fit.chain, d.omega)
            k, c = ("N_per_m", "Ns_per_m") if finite else ("N_per_m2", "Ns_per_m2")
            files["spectra_fitted_vs_direct.csv"] = table_bytes({
                "omega_rad_s": d.omega,
                f"fitted_storage_{k}": f.storage, f"direct_storage_{k}": d.storage,
                f"fitted_loss_{k}": f.loss, f"direct_loss_{k}": d.loss,
                f"fitted_damping_{c}": f.damping, f"direct_damping_{c}": d.damping})
            rows = [r.to_dict() for r in h.fit_table]
            files["fit_error.csv"] = table_bytes({k: [r[k] for r in rows] for k in rows[0]} if rows else {})
    lc = result.load_curve
    if lc is not None and lc.load.size:
        files["load_curve.csv"] = table_bytes({"load_N_per_m": lc.load, "h_o_m": lc.h_o, "min_film_m": lc.min_film,
                                               "max_pressure_Pa": lc.max_pressure})
    if getattr(result, "history", None) is not None:
        from porolube.io.history_files import history_files

        files |= history_files(result.history, record["provenance"], vtu=vtu)
    if vtu and s is not None:
        files |= _vtu_files(result, record["provenance"])
    if plots:
        from porolube.report.figures import run_figure_files

        files |= run_figure_files(result, record["provenance"], style=style)  # on two cores where it can
    files["result.json"] = json_bytes(record)
    return files


def _vtu_files(result, prov: dict) -> dict[str, bytes]:
    from porolube.pad.vtu import fields_vtu_bytes, vtu_bytes

    s, bearing = result.steady, result.model.bearing
    if getattr(s, "P_dofs", None) is not None:  # a finite pad: its 3-D pad and its film
        from porolube.io.width_vtu import width_vtu_files

        return width_vtu_files(result, prov)
    if getattr(s, "pad_state", None) is not None:
        from porolube.pad.fields import pad_fields

        return {"pad_steady.vtu": fields_vtu_bytes(pad_fields(bearing.pad, s.pad_state),
                                                   input_hash=prov.get("input_sha256"))}
    if s.pore_pressure is not None:
        mesh = bearing.pad.pad_mesh.mesh
        return {"pore_pressure.vtu": vtu_bytes(mesh.p.T, mesh.t.T, {"pore_pressure": s.pore_pressure},
                                               record=prov)}
    return {}


def write_outputs(result, out_dir: str | Path, plots: bool | None = None, vtu: bool | None = None,
                  style: str | None = None) -> list[Path]:
    """Write a run's files into ``out_dir`` as one set, replacing an earlier run's files there.

    Parameters
    ----------
    result : RunResult — complete, partial or failed (each writes what it has)
    out_dir : path — the output folder (created if needed)
    plots, vtu : bool, optional — default: the case's ``output.plots`` and ``output.vtu``
    style : str, optional — the figures' style: ``paper`` (default) or ``screen``

    Returns
    -------
    list of Path — the files written
    """
    return commit_files(out_dir, run_files(result, plots=plots, vtu=vtu, style=style), kind="run")
