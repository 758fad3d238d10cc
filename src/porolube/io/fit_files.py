"""The files of a creep fit, as bytes: what ``porolube fit`` writes into its folder.

==========================  ====================================================
file                        content
==========================  ====================================================
``fit.json``                the fit record (:meth:`CreepFitResult.to_dict`), provenance
``spectra.csv``             ω, K′, K″, B and K″/K′ of the fitted model
``spectra_model_free.csv``  the same from the model-free retardation spectrum
``fit_curve.csv``           ``time_s``, the data column, ``model_<data column>``
``creep_fit.png``/``.pdf``  creep (linear and log–log axes) and residuals
``spectra.png``/``.pdf``    storage and loss, damping
==========================  ====================================================

Every CSV has its header on line 1 (no preamble); provenance lives in fit.json and
in the figures' metadata.  Column names come from :mod:`porolube.io.names` in the
data's units.  Nothing here touches the file system.
"""
from __future__ import annotations

import json

import numpy as np

from porolube.io.names import columns
from porolube.io.provenance import provenance

__all__ = ["fit_output_files", "fit_provenance"]


def fit_provenance(result) -> dict:
    """The provenance record of a fit: package, revision, date and the input's hash and source."""
    d = result.data
    return provenance(input_hash=d.source_sha256, input_kind="creep data", input_file=d.source,
                      compliance_column=d.column, load_step=d.load_step)


def _table(names: list[str], values: list) -> bytes:
    """CSV bytes, header on line 1, 11 significant digits (as ``provenance.csv_text`` writes
    them), each row formatted in one step: a million rows take a second or two."""
    header = ",".join(columns(*names))
    rows = np.column_stack([np.asarray(v, dtype=float) for v in values])
    fmt = ",".join(["%.10e"] * rows.shape[1])
    return (header + "\n" + "\n".join(map(fmt.__mod__, map(tuple, rows.tolist()))) + "\n").encode("utf-8")


def fit_output_files(result, plots: bool = True) -> dict[str, bytes]:
    """File name → content of every file of a fit (see the module docstring).

    Parameters
    ----------
    result : porolube.analysis.fit_creep.CreepFitResult
    plots : bool — also render the figures (PNG and PDF, each drawn once)

    Returns
    -------
    dict — name → bytes; ``fit.json`` last.
    """
    k = result.keys
    prov = fit_provenance(result)
    files: dict[str, bytes] = {}
    for name, table in (("spectra.csv", result.fitted), ("spectra_model_free.csv", result.free)):
        files[name] = _table(["omega_rad_s", k["storage"], k["loss"], k["damping"], "loss_factor"],
                             [table.omega, table.storage, table.loss, table.damping, table.loss_tangent])
    t, C = result.data.time_s, result.data.compliance
    files["fit_curve.csv"] = _table(["time_s", k["data"], k["model"]], [t, C, result.fit.chain.compliance(t)])
    if plots:
        from porolube.report.figures import figure_files
        from porolube.report.fit_plots import fit_figures

        files |= figure_files(fit_figures(result), prov)
    record = result.to_dict()
    record["provenance"] = prov
    files["fit.json"] = (json.dumps(record, indent=2, allow_nan=False) + "\n").encode("utf-8")
    return files
