"""``fit_creep(data)``: the pipeline behind ``porolube fit``, with no files.

A creep curve (:class:`porolube.io.creep_csv.CreepData`) goes through

1. the time window, if any;
2. the fit (:func:`porolube.rheology.fitting.fit_model`): the model form and N
   chosen by BIC unless given, the objective chosen for the data unless given;
3. the model-free retardation spectrum with the same weights and the same series
   terms as the chosen model (thinned to log-time cells for long curves);
4. the spectra tables of both over a frequency grid that covers the standard
   1e-4 … 1e6 rad/s and two decades beyond the data band 1/t_max … 1/t_min.

The result, :class:`CreepFitResult`, holds all of it; ``to_dict()`` is the content
of ``fit.json`` (without provenance, which the writer adds), keyed in the data's
units (:func:`porolube.io.names.fit_keys`).

References
----------
docs/theory.md, "Fractional Kelvin–Voigt models"; docs/fitting.md; docs/theory.md, "Fitting".
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from porolube.errors import UserInputError
from porolube.io.creep_csv import CreepData
from porolube.io.names import fit_keys
from porolube.rheology.fitting import MAX_ELEMENTS, FitUnits, ModelFit, fit_model
from porolube.rheology.spectrum import RetardationSpectrum, Spectra, retardation_spectrum, spectra

__all__ = ["fit_creep", "CreepFitResult", "spectra_grid"]


def spectra_grid(t_min: float, t_max: float, per_decade: int = 20) -> np.ndarray:
    """Angular frequencies (rad/s) over 1e-4 … 1e6 and 0.01/t_max … 100/t_min, log-spaced."""
    lo = min(-4.0, np.floor(np.log10(0.01 / t_max)))
    hi = max(6.0, np.ceil(np.log10(100.0 / t_min)))
    return np.logspace(lo, hi, int(round((hi - lo) * per_decade)) + 1)


@dataclass(frozen=True, eq=False)
class CreepFitResult:
    """A fitted creep curve and everything derived from it.

    Attributes
    ----------
    data : CreepData — the samples fitted (after the time window)
    n_rows : int — samples in the data before the window
    time_window_s : tuple or None — (t0, t1) (s) as given
    fit : ModelFit — the fit, its criteria and checks
    model_free : RetardationSpectrum — the NNLS spectrum (with the model's series terms)
    omega : ndarray — angular frequencies of the tables (rad/s)
    fitted, free : Spectra — K′, K″, B, K″/K′ of the fit and of the model-free spectrum
    band_rad_s : tuple — (1/t_max, 1/t_min), where the data constrain K* directly
    """

    data: CreepData
    n_rows: int
    time_window_s: tuple[float | None, float | None] | None
    fit: ModelFit
    model_free: RetardationSpectrum
    omega: np.ndarray
    fitted: Spectra
    free: Spectra
    band_rad_s: tuple[float, float]

    @property
    def success(self) -> bool:
        return self.fit.success

    @property
    def units(self) -> FitUnits:
        """Suffixes and labels of the data's units."""
        k = self.keys
        return FitUnits(k["stiffness_suffix"], k["compliance_suffix"], k["viscosity_suffix"])

    @property
    def keys(self) -> dict[str, str]:
        """Unit-suffixed names for this data's compliance column (io/names.py)."""
        return fit_keys(self.data.column)

    @property
    def compare_band_rad_s(self) -> tuple[float, float]:
        """The band a decade inside each end of ``band_rad_s`` (all of it if under three decades):
        at its very ends the model-free spectrum is as loosely held as any model."""
        lo, hi = self.band_rad_s
        return (10 * lo, hi / 10) if hi / lo > 1e3 else (lo, hi)

    def in_band(self) -> np.ndarray:
        lo, hi = self.compare_band_rad_s
        return (self.omega >= lo) & (self.omega <= hi)

    def model_free_differences(self) -> dict[str, float]:
        """Largest relative differences of the model-free spectrum from the fit in ``compare_band_rad_s``."""
        band = self.in_band()
        if not np.any(band):
            return {"storage": float("nan"), "loss": float("nan")}
        return {"storage": float(np.max(np.abs(self.free.storage / self.fitted.storage - 1)[band])),
                "loss": float(np.max(np.abs(self.free.loss / self.fitted.loss - 1)[band]))}

    @property
    def run_note(self) -> str | None:
        """For a bearing's own creep curve (per unit depth, as ``porolube run`` writes it): which
        objective and models the run fitted it with, and why this fit may choose otherwise."""
        if self.data.column != "compliance_m2_per_N":
            return None
        same = self.fit.objective.name == "scaled" and self.fit.form == "chain"
        return ("a bearing's creep curve (per unit depth): porolube run fits it with the scaled objective and "
                "chains alone (fit_chain, the runs' pinned fits); "
                + ("this fit did the same" if same else
                   f"this fit used the {self.fit.objective.name} objective and every model form, so it may choose "
                   "another model (--objective scaled --model chain repeats the run's fit; docs/fitting.md)"))

    def to_dict(self) -> dict:
        """The content of ``fit.json`` (provenance is added by the writer)."""
        k = self.keys
        record = self.fit.to_dict(self.units)
        if self.run_note:
            record["notes"] = [*record.get("notes", []), self.run_note]
        t = self.data.time_s[self.data.time_s > 0]
        record["data"] = {
            "column": self.data.column, "source": self.data.source, "n_rows": int(self.n_rows),
            "n_fitted": int(t.size), "time_window_s": None if self.time_window_s is None else list(self.time_window_s),
            "t_min_s": float(t[0]), "t_max_s": float(t[-1]), "sigma_column": self.data.sigma_column,
            ("load_step_N_per_m" if self.data.column == "compliance_m2_per_N" else "load_step_N"): self.data.load_step,
        }
        diff = self.model_free_differences()
        mf = self.model_free
        record["model_free"] = {
            "n_tau": len(mf), "n_active": mf.n_active, "n_samples": mf.n_samples, "n_cells": mf.n_cells,
            "thinned": mf.n_cells < mf.n_samples, f"J0_{k['compliance_suffix']}": mf.J0,
            f"eta_{k['viscosity_suffix']}": (1.0 / mf.fluidity) if mf.fluidity > 0 else None,
            "omega_band_rad_s": list(self.band_rad_s), "omega_compared_rad_s": list(self.compare_band_rad_s),
            "storage_max_rel_diff_in_band": _finite(diff["storage"]), "loss_max_rel_diff_in_band": _finite(diff["loss"]),
        }
        return record

    def report(self) -> str:
        """The fit's report and a line on the model-free spectrum."""
        mf, diff = self.model_free, self.model_free_differences()
        lo, hi = self.compare_band_rad_s
        thinned = (f", fitted to {mf.n_cells} log-time cells of the {mf.n_samples} samples"
                   if mf.n_cells < mf.n_samples else "")
        window = "" if self.time_window_s is None else (
            f"time window {self.time_window_s[0]}:{self.time_window_s[1]} s: {len(self.data)} of {self.n_rows} rows\n")
        if self.data.displacement_column is not None:
            window = (f"data: {self.data.displacement_column} is {self.data.column} times one load step "
                      f"{self.data.load_step:.6g} throughout; fitted from {self.data.column}\n") + window
        if self.run_note:
            window += f"note: {self.run_note}\n"
        return (window + self.fit.report(units=self.units) + "\n"
                f"model-free spectrum ({mf.n_active} of {len(mf)} retardation times{thinned}): over "
                f"{lo:.3g}-{hi:.3g} rad/s (a decade inside the data band) it differs from the fit by at most {100 * diff['storage']:.3g} % in "
                f"storage, {100 * diff['loss']:.3g} % in loss")


def _finite(x: float) -> float | None:
    return float(x) if np.isfinite(x) else None


def fit_creep(
    data: CreepData, *, model: str = "auto", elements: int | str = "auto", objective: str | None = None,
    fix: Mapping[str, float] | None = None, bounds: Mapping[str, tuple[float | None, float | None]] | None = None,
    max_elements: int = MAX_ELEMENTS, time_window: tuple[float | None, float | None] | None = None,
    sigma: np.ndarray | None = None, progress: Callable[[int, int, str], None] | None = None,
    loss: str = "linear", f_scale: float | None = None,
) -> CreepFitResult:
    """Fit a creep model to a creep curve and tabulate its spectra; no files.

    Parameters
    ----------
    data : CreepData — the curve (s; the compliance in its column's unit)
    model : str — ``auto``, ``chain``, ``chain+spring``, ``chain+dashpot`` or ``chain+spring+dashpot``
    elements : int or ``"auto"`` — number of elements, or 1…``max_elements`` by BIC
    objective : str, optional — ``scaled``, ``relative`` or ``sigma`` (default: chosen for the data)
    fix : mapping, optional — held parameters, ``{"alpha_1": 1.0, "C0": 1e-9, ...}``
    bounds : mapping, optional — ``{"nu_1": (1e-3, 1.0), ...}`` (the parameter's unit)
    max_elements : int — largest N for ``elements="auto"``
    time_window : (t0, t1), optional — keep t0 ≤ t ≤ t1 (s); ``None`` for an open end
    sigma : ndarray, optional — per-sample standard deviations (default: ``data.sigma``)
    progress : callable, optional — ``progress(done, total, label)``
    loss : str — ``linear``, or a robust loss (``soft_l1``, ``huber``, ``cauchy``, ``arctan``)
    f_scale : float, optional — the robust loss's residual scale (the objective's unit)

    Returns
    -------
    CreepFitResult — ``success`` False (with the reason) when the fit fails a check.

    Raises
    ------
    UserInputError — a bad window, model, objective, parameter or bound
    """
    n_rows = len(data)
    if sigma is not None:
        data = CreepData(data.time_s, data.compliance, data.column, data.source_sha256, data.source, data.load_step,
                         sigma, data.sigma_column or "sigma", data.displacement_column)
    if time_window is not None:
        t0, t1 = time_window
        if t0 is not None and t1 is not None and not t0 < t1:
            raise UserInputError(f"time window: T0 must be below T1, got {t0!r}:{t1!r}")
        data = data.window(t0, t1)
        left = int(np.count_nonzero(data.time_s > 0))
        if left < 10:
            raise UserInputError(f"time window {t0}:{t1} s leaves {left} samples with t > 0; at least 10 are needed")
    fit = fit_model(data.time_s, data.compliance, model, elements, objective=objective, sigma=data.sigma, fix=fix,
                    bounds=bounds, max_elements=max_elements, progress=progress, loss=loss, f_scale=f_scale,
                    units=data.column)
    positive = data.time_s > 0
    t, C = data.time_s[positive], data.compliance[positive]
    q = fit.residual_factors[positive]
    free = retardation_spectrum(t, C, weights=q * float(np.max(C)), instantaneous=fit.chain.has_spring or "C0" in fit.params,
                                flow="eta" in fit.params)
    omega = spectra_grid(float(t[0]), float(t[-1]))
    return CreepFitResult(data, n_rows, time_window, fit, free, omega, spectra(fit.chain, omega), spectra(free, omega),
                          (1.0 / float(t[-1]), 1.0 / float(t[0])))
