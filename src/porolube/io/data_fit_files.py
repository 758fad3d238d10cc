"""The files of a material fit (``porolube fit`` on relaxation, oscillation, history or joint data).

==========================  ====================================================
file                        content
==========================  ====================================================
``fit.json``                the fit record (:meth:`DataFitResult.to_dict`), provenance
``fit_curve.csv``           the data's own columns and a ``model_`` column beside each
                            fitted one (``fit_curve_2.csv``, … for the further files
                            of a joint fit)
``spectra.csv``             ω, storage, loss, damping and loss factor of the model
``fit_<kind>.png``/``.pdf`` each data set with the model (G′ and G″ on log axes for an
                            oscillation) and the relative residuals
``spectra.png``/``.pdf``    storage and loss, damping of the model
==========================  ====================================================

Every CSV has its header on line 1; column names come from :mod:`porolube.io.names`.
Nothing here touches the file system.
"""
from __future__ import annotations

import json

import numpy as np

from porolube.io.names import columns
from porolube.io.provenance import provenance
from porolube.io.rheo_data import VISCOSITY_OF

__all__ = ["data_fit_files", "data_fit_provenance", "curve_name"]


def data_fit_provenance(result) -> dict:
    """Provenance of a material fit: package, revision, date, and each input's hash and source."""
    first = result.data[0]
    prov = provenance(input_hash=first.source_sha256, input_kind=f"{first.kind} data", input_file=first.source)
    if len(result.data) > 1:
        prov["inputs"] = [{"source": d.source, "sha256": d.source_sha256, "kind": d.kind} for d in result.data]
    return prov


def _table(table: dict[str, np.ndarray]) -> bytes:
    header = ",".join(columns(*table))
    rows = np.column_stack([np.asarray(v, dtype=float) for v in table.values()])
    fmt = ",".join(["%.10e"] * rows.shape[1])
    return (header + "\n" + "\n".join(map(fmt.__mod__, map(tuple, rows.tolist()))) + "\n").encode("utf-8")


def curve_name(i: int) -> str:
    """``fit_curve.csv`` for the first data set, ``fit_curve_<i+1>.csv`` for the others."""
    return "fit_curve.csv" if i == 0 else f"fit_curve_{i + 1}.csv"


def data_fit_files(result, plots: bool = True) -> dict[str, bytes]:
    """File name → content of every file of a material fit (module docstring); ``fit.json`` last."""
    files: dict[str, bytes] = {}
    for i in range(len(result.data)):
        files[curve_name(i)] = _table(result.curve(i))
    u, v, t = result.unit, VISCOSITY_OF[result.unit], result.table
    files["spectra.csv"] = _table({"omega_rad_s": t.omega, f"storage_{u}": t.storage, f"loss_{u}": t.loss,
                                   f"damping_{v}": t.damping, "loss_factor": t.loss_tangent})
    prov = data_fit_provenance(result)
    if plots:
        from porolube.report.figures import figure_files
        from porolube.report.material_plots import material_figures

        files |= figure_files(material_figures(result), prov)
    record = result.to_dict()
    record["files"] = [curve_name(i) for i in range(len(result.data))]
    record["provenance"] = prov
    files["fit.json"] = (json.dumps(record, indent=2, allow_nan=False) + "\n").encode("utf-8")
    return files
