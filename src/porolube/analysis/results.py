"""The records of a run: what was computed for one case, and what failed.

:class:`RunResult` is what :func:`porolube.run` returns for every kind of bearing and
every analysis: the steady state, the linear coefficients, the creep test with its
fits and spectra, the direct impedance, the load curve, and the companion results a
model owns.  A step that fails is recorded as a :class:`StepFailure` and everything
computed before it is kept: the run's ``status`` is then ``"partial"`` (or
``"failed"`` when not even the steady state exists).  ``to_dict()`` is the content of
``result.json``.

Fit policy (one rule for every bearing): the automatic fit (element count chosen by
BIC) is the run's fit and decides whether the run passes its check; the one-element
fit, the study's model for rigid pads, is reported beside it and never fails the run.
Where no fit represents the creep (a non-monotone response, say), the spectra come
from the direct impedance instead, and ``spectra_route`` says so.

References
----------
docs/theory.md, "Steady state", "Creep test", "Fractional Kelvin–Voigt models"; docs/errors.md (keep what was computed); docs/architecture.md (one set of records).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

#: Version of the result.json layout.
SCHEMA_VERSION = 2

#: The analyses :func:`porolube.run` can do.
ANALYSES = ("creep", "harmonic", "load_curve", "history")

#: ``spectra_route`` values: where the reported storage, loss and damping came from.
ROUTE_FIT = "fitted chain"
ROUTE_DIRECT = "direct impedance"

#: What kind of failure a :class:`StepFailure` is, and the CLI's exit status for it.
FAILURE_KINDS = {"check": 1, "solver": 3, "interrupted": 130}


@dataclass(frozen=True)
class Timings:
    """Wall-clock seconds spent in each part of a run (0 for a part not done)."""

    build: float = 0.0
    steady: float = 0.0
    companions: float = 0.0
    linear: float = 0.0
    creep: float = 0.0
    fit: float = 0.0
    spectra: float = 0.0
    harmonic: float = 0.0
    load_curve: float = 0.0
    accuracy: float = 0.0
    history: float = 0.0

    @property
    def total(self) -> float:
        return float(sum(self.__dict__.values()))

    def to_dict(self) -> dict:
        return {f"{k}_s": v for k, v in self.__dict__.items()} | {"total_s": self.total}


@dataclass(frozen=True)
class StepFailure:
    """A step of a run that did not succeed.

    Attributes
    ----------
    step : str — "steady", "creep", "fit", "harmonic", "load_curve" or "interrupted"
    message : str — one line: what failed and why
    kind : str — "solver" (no solution: exit 3), "check" (computed, but failed its check:
        exit 1) or "interrupted" (SIGINT/SIGTERM: exit 130)
    diagnostics : dict — plain numbers that help diagnose it
    """

    step: str
    message: str
    kind: str = "solver"
    diagnostics: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.kind not in FAILURE_KINDS:  # pragma: no cover - a defect
            raise ValueError(f"StepFailure.kind must be one of {sorted(FAILURE_KINDS)}, got {self.kind!r}")

    @property
    def exit_status(self) -> int:
        return FAILURE_KINDS[self.kind]

    def to_dict(self) -> dict:
        return {"step": self.step, "kind": self.kind, "message": self.message,
                "diagnostics": json_ready(self.diagnostics)}


def negative_spectra_warnings(result) -> list[str]:
    """One line per reported spectrum (direct or fitted) whose storage, loss or damping is
    negative somewhere in the band: the band of ω where it is, and the most negative value."""
    out = []
    pairs = []
    if result.harmonic is not None:
        pairs.append(("direct K*(ω)", result.harmonic.direct.omega, result.harmonic.direct.impedance))
    if result.spectra is not None and result.spectra_route == ROUTE_FIT:
        sp = result.spectra
        pairs.append(("fitted chain", np.asarray(sp.omega), np.asarray(sp.storage) + 1j * np.asarray(sp.loss)))
    for label, omega, k in pairs:
        for part, values in (("storage", k.real), ("loss and damping", k.imag)):
            bad = values < 0
            if np.any(bad):
                w = omega[bad]
                out.append(f"{label}: {part} negative for {bad.sum()} of {omega.size} frequencies, ω = "
                           f"{w.min():.3g} to {w.max():.3g} rad/s (most negative {values.min():.4g} N/m²): the "
                           f"film {'softens' if part == 'storage' else 'feeds energy into'} the slider's motion "
                           f"there (a sliding bearing is not passive); see its error estimate (docs/trust.md)")
    return out


def json_ready(value: Any) -> Any:
    """``value`` with arrays as lists and non-finite floats as None, so JSON can hold it."""
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        v = float(value)
        return v if np.isfinite(v) else None
    if value is None or isinstance(value, str):
        return value
    return str(value)


@dataclass(frozen=True, eq=False)
class RunResult:
    """Everything computed for one case (see the module docstring).

    Attributes
    ----------
    case : porolube.io.case.Case — the resolved case (every key, SI)
    analyses : tuple of str — what was asked for, from :data:`ANALYSES`
    model : BearingModel or None — the model, with its discretised bearing
    steady : SteadyResult or None — at W (None when no steady state exists)
    linear : LinearCoefficients or None — K (N/m²) and B (N·s/m²), per unit depth
    creep : CreepResult or None — after W → W + ΔW
    fit : ChainFit or None — the automatic fit of the creep compliance (the run's fit)
    fit_one : ChainFit or None — one fractional Kelvin–Voigt element
    spectra : Spectra or None — storage, loss and damping from ``spectra_route``
    spectra_route : str or None — "fitted chain" or "direct impedance"
    harmonic : HarmonicAnalysis or None — the direct K*(ω) and its comparison with the fit
    load_curve : LoadCurve or None — h_o(W) up to the load capacity
    history : HistoryAnalysis or None — the case's load and speed history (docs/transient.md)
    companions : dict — results a model owns besides (a flexible pad's "rigid_pad" steady state)
    accuracy : AccuracyReport or None — error estimates of the headline numbers
        (:mod:`porolube.analysis.accuracy`), with the requested accuracy and whether it was met
    failures : tuple of StepFailure — what did not succeed, in order
    timings : Timings
    inputs : dict — how the case was given (case file, overrides as typed), recorded verbatim
    """

    case: Any
    analyses: tuple[str, ...]
    model: Any = field(default=None, repr=False)
    steady: Any = field(default=None, repr=False)
    linear: Any = field(default=None, repr=False)
    creep: Any = field(default=None, repr=False)
    fit: Any = field(default=None, repr=False)
    fit_one: Any = field(default=None, repr=False)
    spectra: Any = field(default=None, repr=False)
    spectra_route: str | None = None
    harmonic: Any = field(default=None, repr=False)
    load_curve: Any = field(default=None, repr=False)
    history: Any = field(default=None, repr=False)
    companions: dict = field(default_factory=dict, repr=False)
    accuracy: Any = field(default=None, repr=False)
    failures: tuple[StepFailure, ...] = ()
    timings: Timings = field(default_factory=Timings, repr=False)
    inputs: dict = field(default_factory=dict, repr=False)

    @property
    def status(self) -> str:
        """"complete", "partial" (something failed after the steady state) or "failed" (no steady state)."""
        if not self.failures:
            return "complete"
        return "partial" if self.steady is not None or self.load_curve is not None else "failed"

    @property
    def success(self) -> bool:
        return not self.failures

    @property
    def failure(self) -> StepFailure | None:
        """The first failure, which decides the exit status."""
        return self.failures[0] if self.failures else None

    @property
    def exit_status(self) -> int:
        """0 when complete, else that of the first failure (1 check, 3 solver, 130 interrupted)."""
        return 0 if not self.failures else self.failures[0].exit_status

    def with_failure(self, step: str, message: str, kind: str = "solver", diagnostics: dict | None = None
                     ) -> "RunResult":
        """This result with one more failure recorded (e.g. writing its figures was interrupted)."""
        from dataclasses import replace

        return replace(self, failures=self.failures + (StepFailure(step, message, kind, dict(diagnostics or {})),))

    @property
    def fitted_spectra_band(self) -> tuple[float, float] | None:
        """(1/t_end, 1/t_start) of the creep record (rad/s) when the reported spectra are the
        fitted chain's: the band those spectra are pinned down in; None otherwise."""
        c = self.creep
        if self.spectra_route != ROUTE_FIT or c is None:
            return None
        t = c.t[c.t > 0]
        return (float(1.0 / t[-1]), float(1.0 / t[0])) if t.size else None

    @property
    def warnings(self) -> tuple[str, ...]:
        """What a user should know that is not a failure: error estimates above 2 %, negative
        storage, loss or damping (one line each)."""
        out: list[str] = []
        if self.accuracy is not None:
            out.extend(self.accuracy.warnings())
        out.extend(negative_spectra_warnings(self))
        return tuple(out)

    def _pm(self, key: str, text: str) -> str:
        return text if self.accuracy is None else self.accuracy.plus_minus(key, text)

    def summary(self, failure: bool = True) -> str:
        """One line: the case, h_o, K and B (with their error estimates), the fit or the direct
        spectra, and (``failure``) what failed."""
        parts = [f"{self.case.name} ({self.case.configuration})"]
        s = self.steady
        if s is not None:
            parts.append(f"h_o = {self._pm('steady.h_o_m', f'{s.h_o * 1e6:.4f} µm')}")
        if self.linear is not None:
            finite = getattr(self.case.geometry, "width", None) is not None  # a finite pad's totals
            k, b, ku, bu = (("stiffness_N_per_m", "damping_Ns_per_m", "N/m", "N·s/m") if finite else
                            ("stiffness_N_per_m2", "damping_Ns_per_m2", "N/m²", "N·s/m²"))
            if finite:
                parts.append(f"W = {s.load:.4g} N on a pad {self.case.geometry.width * 1e3:.4g} mm wide")
            parts.append(f"K = {self._pm(f'linear.{k}', f'{self.linear.stiffness:.4e} {ku}')}, "
                         f"B = {self._pm(f'linear.{b}', f'{self.linear.damping:.4e} {bu}')}")
        if self.fit is not None and self.fit.success:
            parts.append(f"fit: {self.fit.n_elements} element(s) ({self.fit.form}, {self.fit.objective.name} objective)")
        if self.harmonic is not None:
            parts.append(f"direct K*(ω) at {self.harmonic.direct.omega.size} frequencies, "
                         f"{'stable' if self.harmonic.stable else 'NOT stable'}")
        if self.load_curve is not None:
            cap = self.load_curve.capacity
            parts.append("no load capacity found" if cap is None else f"load capacity {cap:.4g} N/m")
        if self.history is not None:
            parts.append(self.history.summary())
        if self.failures:
            parts.append(f"{self.status}: {self.failures[0].step} failed"
                         + (f" ({self.failures[0].message})" if failure else ""))
        return "; ".join(parts)

    def __repr__(self) -> str:
        return f"<RunResult {self.status}: {self.summary()}>"

    def to_dict(self) -> dict:
        """The content of ``result.json``: SI, unit-suffixed keys, per unit bearing depth."""
        from porolube.io.case import case_hash
        from porolube.io.provenance import provenance

        record: dict[str, Any] = {
            "schema_version": SCHEMA_VERSION,
            "status": self.status,
            "case": self.case.name,
            "configuration": self.case.configuration,
            "analyses": list(self.analyses),
        }
        if self.failures:
            record["failed_step"] = self.failures[0].to_dict()
            if len(self.failures) > 1:
                record["later_failures"] = [f.to_dict() for f in self.failures[1:]]
        if self.steady is not None:
            record["steady"] = self.steady.to_dict()
        for key, value in self.companions.items():
            record.setdefault("companions", {})[key] = value.to_dict()
        if self.linear is not None:
            record["linear"] = self.linear.to_dict()
        if self.creep is not None:
            record["creep"] = self.creep.to_dict()
        if self.fit is not None or self.fit_one is not None:
            from porolube.rheology.fitting import FitUnits

            # a plane bearing's compliance is per unit depth (m²/N), so its stiffnesses are N/m² (a
            # finite pad's: m/N and N/m): the keys `porolube fit` writes for this run's creep.csv
            units = (FitUnits("N_per_m", "m_per_N", "Ns_per_m") if getattr(self.model, "finite_width", False)
                     else FitUnits("N_per_m2", "m2_per_N", "Ns_per_m2"))
        if self.fit is not None:
            record["fit"] = self.fit.to_dict(units)
        if self.fit_one is not None:
            record["fit_one_element"] = self.fit_one.to_dict(units)
        if self.spectra_route is not None:
            record["spectra_route"] = self.spectra_route
        if self.harmonic is not None:
            from porolube.io.names import total_keys

            harmonic = self.harmonic.to_dict()
            record["harmonic"] = total_keys(harmonic) if getattr(self.model, "finite_width", False) else harmonic
        if self.load_curve is not None:
            record["load_curve"] = self.load_curve.to_dict()
        if self.history is not None:
            record["history"] = self.history.to_dict()
        if self.accuracy is not None:
            record["accuracy"] = self.accuracy.to_dict()
        record["warnings"] = list(self.warnings)
        record["timings"] = self.timings.to_dict()
        record["inputs"] = {**self.inputs, "resolved_case": self.case.to_dict()}
        record["provenance"] = provenance(input_hash=case_hash(self.case), input_kind="case")
        return json_ready(record)
