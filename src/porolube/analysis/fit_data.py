"""``fit_data(files)``: one material model fitted to creep, relaxation, oscillation or history data.

The successor of :func:`porolube.analysis.fit_creep.fit_creep` for what instruments
measure, with no files written:

1. each :class:`~porolube.io.rheo_data.MeasuredData` becomes an observation (a ramp and a
   load history through Boltzmann superposition) with its weight;
2. one model is fitted to all of them (:func:`porolube.rheology.material_fit.fit_material`):
   the families and chains by BIC with ``model="auto"``, or the one named;
3. the fitted model's storage, loss, damping and loss factor are tabulated over the data's
   frequencies and two decades beyond (1e-4 … 1e6 rad/s at least).

:class:`DataFitResult` holds it all; ``to_dict()`` is the content of ``fit.json`` (without
provenance, which the writer adds), keyed in the data's units (io/names.py).

References
----------
docs/fitting.md (a section per data kind); docs/theory.md, "Models beyond the chains".
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from porolube.errors import UserInputError
from porolube.io.rheo_data import UNIT_TEXT, MeasuredData
from porolube.rheology.material_fit import Dataset, MaterialFit, fit_material
from porolube.rheology.observations import Observation, history_fitted
from porolube.rheology.spectrum import Spectra, spectra

__all__ = ["fit_data", "DataFitResult", "observation_of"]

def observation_of(d: MeasuredData) -> Observation:
    """The observation a fit compares with ``d``."""
    if d.kind == "oscillation":
        storage, loss = (c for c in d.columns if c.startswith(("storage_", "loss_")))
        return Observation("oscillation", d.x, np.concatenate([d.values[storage], d.values[loss]]))
    if d.kind == "history":
        (response, y), = d.values.items()
        return Observation("history", d.x, y, control=d.control, input=d.input, fitted=history_fitted(d.x, d.input))
    (column, y), = d.values.items()
    return Observation(d.kind, d.x, y, ramp_s=d.ramp_s)


def frequency_grid(data: list[MeasuredData], per_decade: int = 20) -> np.ndarray:
    """ω (rad/s) over 1e-4 … 1e6 and two decades beyond the data's band, log-spaced."""
    lows, highs = [], []
    for d in data:
        x = d.x[d.x > 0]
        if d.kind == "oscillation":
            lows.append(np.min(x))
            highs.append(np.max(x))
        else:
            lows.append(1.0 / np.max(x))
            highs.append(1.0 / np.min(x))
    lo = min(-4.0, np.floor(np.log10(min(lows))) - 2)
    hi = max(6.0, np.ceil(np.log10(max(highs))) + 2)
    return np.logspace(lo, hi, int(round((hi - lo) * per_decade)) + 1)


@dataclass(frozen=True, eq=False)
class DataFitResult:
    """A fitted material and everything derived from it.

    Attributes
    ----------
    data : tuple of MeasuredData — the files fitted
    weights : tuple of float
    fit : MaterialFit
    omega : ndarray — frequencies of the table (rad/s)
    table : Spectra — storage, loss, damping, loss factor of the fitted model (stiffness unit)
    unit : str — the stiffness unit suffix (Pa, N_per_m, N_per_m2)
    """

    data: tuple[MeasuredData, ...]
    weights: tuple[float, ...]
    fit: MaterialFit
    omega: np.ndarray
    table: Spectra
    unit: str

    @property
    def success(self) -> bool:
        return self.fit.success

    @property
    def unit_text(self) -> str:
        return UNIT_TEXT[self.unit]

    def curve(self, i: int) -> dict[str, np.ndarray]:
        """The data set ``i``'s own columns and a ``model_`` column beside each fitted one."""
        d, pred = self.data[i], self.fit.predictions[i]
        out: dict[str, np.ndarray] = {d.x_column: d.x}
        if d.frequency_hz:
            out[d.columns[1]] = d.x / (2 * np.pi)
        if d.kind == "oscillation":
            storage, loss = (c for c in d.columns if c.startswith(("storage_", "loss_")))
            n = d.x.size
            out |= {storage: d.values[storage], loss: d.values[loss], f"model_{storage}": pred[:n],
                    f"model_{loss}": pred[n:]}
        elif d.kind == "history":
            (response, y), = d.values.items()
            given = "stress_Pa" if d.control == "stress" else "strain"
            out |= {given: d.input, response: y, f"model_{response}": pred}
            out = {k: out[k] for k in ("time_s", "stress_Pa", "strain", f"model_{response}")}
        else:
            (column, y), = d.values.items()
            out |= {column: y, f"model_{column}": pred}
        return out

    def to_dict(self) -> dict:
        """The content of ``fit.json`` (provenance is added by the writer)."""
        record = self.fit.to_dict()
        static = record.pop("static_stiffness")
        if static is not None and static > 0:
            record[f"static_stiffness_{self.unit}"] = static
        record["stiffness_unit"] = self.unit_text
        record["data"] = [{
            "kind": d.kind, "source": d.source, "n_rows": d.n, "columns": list(d.columns), "weight": w,
            "ramp_s": d.ramp_s, "control": d.control, "relative_rms": float(r), "notes": list(d.notes),
        } for d, w, r in zip(self.data, self.weights, self.fit.relative_rms)]
        return record

    def report(self) -> str:
        lines = [self.fit.report(stiffness=self.unit_text)]
        for d in self.data:
            for note in d.notes:
                lines.append(f"{d.source or 'data'}: {note}")
        return "\n".join(lines)


def check_joint(data: list[MeasuredData], weights: list[float] | None) -> tuple[list[float], str]:
    """(the weights, the one stiffness unit) of files fitted together, or the refusal."""
    if not data:
        raise UserInputError("give at least one data file to fit")
    weights = [1.0] * len(data) if weights is None else [float(w) for w in weights]
    if len(weights) != len(data):
        raise UserInputError(f"--weight: {len(weights)} weight(s) for {len(data)} file(s); give one per file")
    units = {d.unit for d in data}
    if len(units) > 1:
        listed = "; ".join(f"{d.source or 'data'}: {UNIT_TEXT[d.unit]}" for d in data)
        raise UserInputError(f"a joint fit needs one stiffness unit, the files have {len(units)} ({listed})")
    return weights, units.pop()


def fit_data(
    data: list[MeasuredData], weights: list[float] | None = None, *, model: str = "auto", elements: int | None = None,
    fix: Mapping[str, float] | None = None, bounds: Mapping[str, tuple[float | None, float | None]] | None = None,
    loss: str = "linear", f_scale: float | None = None, progress: Callable[[int, int, str], None] | None = None,
) -> DataFitResult:
    """Fit one material model to one or more data files; no files written.

    Parameters
    ----------
    data : list of MeasuredData — creep, relaxation, oscillation or history files, one unit
    weights : list of float, optional — a weight per file (default 1 each)
    model : str — ``auto`` (every family and chain, by BIC), a family or a chain form
    elements : int, optional — a chain's elements
    fix, bounds : mappings, optional — held parameters and bounds (their units)
    loss, f_scale : the least-squares loss (``linear`` or a robust one) and its scale
    progress : callable, optional — ``progress(done, total, label)``

    Raises
    ------
    UserInputError — files in different units, a bad weight, model, loss or parameter
    """
    weights, unit = check_joint(data, weights)
    datasets = [Dataset(observation_of(d), w, d.source) for d, w in zip(data, weights)]
    fit = fit_material(datasets, model, elements, fix=fix, bounds=bounds, loss=loss, f_scale=f_scale,
                       stiffness_unit=UNIT_TEXT[unit], progress=progress)
    omega = frequency_grid(list(data))
    return DataFitResult(tuple(data), tuple(weights), fit, omega, spectra(fit.model, omega), unit)
