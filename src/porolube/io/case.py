"""Case files: the frozen, validated description of one bearing run.

A case is a TOML file with the sections ``[geometry]``, ``[operation]``,
``[lubricant]``, ``[pad]``, ``[perturbation]``, ``[numerics]`` and
``[output]``.  Quantities are numbers (taken as SI) or strings with units
(``"25 mm"``); they are converted to SI floats once, here, and every other
module reads SI floats from the frozen :class:`Case`.

Every key except ``pad.kind`` and ``pad.permeability`` has a default: the
reference study's value (docs/theory.md, "Reference parameters") for physics, a sensible setting for
numerics.  The pad's kind and permeability are required because together
they name the configuration (docs/theory.md, "Configurations"); a case that forgot them should not
silently become the rigid, nonporous bearing.

Every numeric key has a range the solvers handle; keys that depend on each other
(the load and the film mesh, the Prony times and the creep's end, ...) are checked
together (:mod:`porolube.io.ranges`).  ``docs/case-files.md`` lists every key, its
unit, default, range and the reason for the range.

Any mistake raises :class:`porolube.errors.UserInputError` with one line that
names the key, the reason and the allowed range; a raw pydantic
``ValidationError`` never leaves this module.  A setting the configuration
ignores (a Young's modulus on a rigid pad, say) is not an error: the reader warns
with one :class:`porolube.errors.InputWarning` per such key.

References
----------
docs/theory.md, "Configurations", "Reference parameters", "Geometry and film thickness", "Pad equations and boundary conditions".
"""
from __future__ import annotations

import json
import math
import re
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, StrictBool, StrictInt, StringConstraints, ValidationError
from pydantic import field_validator, model_validator
from pydantic_core import PydanticCustomError

from porolube.errors import InputWarning, UserInputError
from porolube.io import ranges
from porolube.io.case_errors import one_line, suggest
from porolube.io.case_file import parse_toml, read_capped
from porolube.io.case_width import finite_load, infinite_to_none
from porolube.io.history_case import History, history_inapplicable
from porolube.io.overrides import apply_to_data, depth, override_tag, parse_setting
from porolube.io.provenance import sha256_bytes
from porolube.io.units import printable, quantity, show_value

__all__ = [
    "Geometry",
    "Operation",
    "Lubricant",
    "PronyTerm",
    "Pad",
    "Perturbation",
    "Numerics",
    "Output",
    "History",
    "Case",
    "CaseInputs",
    "REFERENCE_PRONY",
    "REFERENCE_PERMEABILITIES",
    "REFERENCE_CASES",
    "MAX_CASE_BYTES",
    "load_case",
    "load_case_with_inputs",
    "parse_case",
    "apply_overrides",
    "case_hash",
    "reference_case",
]

#: Version of the case schema; part of :func:`case_hash`.
SCHEMA_VERSION = 1

#: Largest case file read (bytes); a case file is a few kilobytes.
MAX_CASE_BYTES = 1 << 20
#: Deepest nesting of tables and arrays in a case (a Prony term's value is at 4).
MAX_CASE_DEPTH = 6
#: Most Prony terms (each adds history variables to every pad integration point).
MAX_PRONY_TERMS = 20


class _Section(BaseModel):
    """A frozen case-file section that rejects unknown keys."""

    model_config = ConfigDict(frozen=True, extra="forbid")


def _range_error(field: str, reason: str) -> PydanticCustomError:
    """A cross-field check's error, naming ``field`` (see :func:`porolube.io.case_errors.one_line`)."""
    return PydanticCustomError("range", "{reason}", {"field": field, "reason": reason})


# --------------------------------------------------------------------------- physics


class Geometry(_Section):
    """Slider and pad geometry (docs/theory.md, "Reference parameters", "Geometry and film thickness").

    Attributes
    ----------
    length : float — pad length L (m), in [1e-5, 100]
    pad_height : float — pad height H (m), in [1e-4 L, L] (unchecked and unused for a rigid nonporous pad)
    inlet_film : float — initial inlet film thickness h_i (m), in [1e-8, 0.1 L)
    film_ratio : float — initial inlet/outlet film ratio a = h_i/h_o,init of the slider's geometry,
        which fixes its tilt (dimensionless; not the computed outlet film h_o), in (1, 1000],
        with the tilt m = h_i (1 − 1/a) ≥ 1e-6 L
    width : float or None — pad width B (m); None (absent or "inf") for the plane model
    """

    length: quantity("length", ge=1e-5, le=100.0) = Field(
        25e-3, description="pad length L; 10 µm to 100 m (the solver is scale-free; this catches unit slips)")
    pad_height: quantity("length", gt=0) = Field(
        6.25e-3, description="pad height H; 1e-4 L to L (deeper pads need a mesh graded through y)")
    inlet_film: quantity("length", ge=1e-8) = Field(
        40e-6, description="initial inlet film thickness h_i; 10 nm (continuum film) to 0.1 L (thin film)")
    film_ratio: quantity("dimensionless", gt=1, le=1000.0) = Field(
        2.2, description="initial inlet/outlet ratio a = h_i/h_o,init (sets the tilt m = h_i (1 - 1/a) ≥ 1e-6 L; "
                         "not the computed h_o); (1, 1000]")
    width: Annotated[quantity("length", gt=0, optional=True), BeforeValidator(infinite_to_none)] = Field(
        None, description="pad width B across the sliding direction; absent or \"inf\": the plane (infinitely wide) "
                          "model; finite: operation.load is a force (docs/finite-width.md)")

    @model_validator(mode="after")
    def _thin_film(self) -> "Geometry":
        # Reynolds' equation needs h << L; a bare number meant in µm would otherwise pass as metres.
        L = self.length
        if not self.inlet_film < ranges.THIN_FILM * L:
            raise _range_error("inlet_film", f"must be < {ranges.THIN_FILM:g} × geometry.length = "
                                             f"{ranges.THIN_FILM * L:g} m (thin-film lubrication), got "
                                             f"{self.inlet_film:g} m")
        if not self.tilt >= ranges.MIN_TILT_PER_LENGTH * L:
            raise _range_error("film_ratio", f"gives the tilt m = h_i (1 - 1/a) = {self.tilt:.3g} m, below "
                                             f"{ranges.MIN_TILT_PER_LENGTH:g} × geometry.length = "
                                             f"{ranges.MIN_TILT_PER_LENGTH * L:g} m (a parallel film carries no "
                                             f"load), got {self.film_ratio!r}")
        return self

    @property
    def tilt(self) -> float:
        """Fixed slider tilt m = h_i − h_i/a (m), docs/theory.md, "Geometry and film thickness"."""
        return self.inlet_film - self.inlet_film / self.film_ratio

    @property
    def initial_outlet_film(self) -> float:
        """Initial outlet film h_i/a (m), docs/theory.md, "Geometry and film thickness"."""
        return self.inlet_film / self.film_ratio


class Operation(_Section):
    """Operating point (docs/theory.md, "Reference parameters").

    Attributes
    ----------
    load : float — load per unit depth W (N/m), > 0; its range follows from the film
        (see :mod:`porolube.io.ranges`: thin at the lightest load, resolved at the heaviest)
    speed : float — slider velocity U (m/s), in [1e-9, 1000]
    """

    load: quantity("load_per_depth", gt=0) = Field(
        600.0, description="load per unit depth W; the film must stay thin (light) and resolved (heavy)")
    speed: quantity("speed", ge=1e-9, le=1e3) = Field(
        0.02, description="slider velocity U; 1 nm/s to 1 km/s (U enters through the load range)")


class Lubricant(_Section):
    """The lubricant, which also fills the pores (docs/theory.md, "Reference parameters").

    Attributes
    ----------
    viscosity : float — dynamic viscosity μ (Pa·s), in [1e-6, 1e6]
    """

    viscosity: quantity("viscosity", ge=1e-6, le=1e6) = Field(
        0.1, description="dynamic viscosity μ; 1e-6 to 1e6 Pa·s (μ enters through the load range)")


class PronyTerm(_Section):
    """One Prony term in the ABAQUS convention on instantaneous moduli (docs/theory.md, "Pad equations and boundary conditions").

    Attributes
    ----------
    g : float — shear weight g_i (dimensionless, in [0, 1))
    k : float — bulk weight k_i (dimensionless, in [0, 1))
    tau : float — relaxation time τ_i (s), ≥ 1e-12; on a flexible pad its retardation time
        τ_i/(1 − Σw) at most 0.01 × the creep's end (the creep must settle)
    """

    g: quantity("dimensionless", ge=0, lt=1) = Field(description="shear weight g_i")
    k: quantity("dimensionless", ge=0, lt=1) = Field(description="bulk weight k_i")
    tau: quantity("time", ge=1e-12) = Field(
        description="relaxation time τ_i; ≥ 1e-12 s, τ_i/(1 - Σw) ≤ 0.01 × the creep's end (it must settle)")


#: The reference Prony series (docs/theory.md, "Reference parameters"): identical shear and bulk weights.
REFERENCE_PRONY: tuple[PronyTerm, ...] = tuple(
    PronyTerm(g=w, k=w, tau=t) for w, t in ((0.152, 7.682), (0.135, 0.238), (0.310, 2.229), (0.217, 5.617))
)


class Pad(_Section):
    """The pad: rigid or flexible, porous (k > 0) or not (docs/theory.md, "Configurations", "Pad equations and boundary conditions").

    Attributes
    ----------
    kind : {"rigid", "flexible"} — whether the pad deforms (required)
    permeability : float — Darcy permeability k (m²): 0 (nonporous) or in [1e-30, 0.01 h_i²] (required)
    saturated : bool — pores full of lubricant (default); ``False`` is the dry,
        compressible viscoelastic pad with no pore pressure (flexible pads only)
    slip_coefficient : float — Beavers–Joseph slip coefficient α_BJ (dimensionless), in [0.01, 10]
    youngs_modulus : float — instantaneous Young's modulus E0 (Pa), in [1e3, 1e12]; on a flexible
        pad the relaxed modulus must also carry the load in small strain
    poisson_ratio : float — instantaneous Poisson's ratio ν0 (dimensionless), in [0, 0.49999]
    prony : tuple of PronyTerm — relaxation series (at most 20 terms, Σg < 1, Σk < 1)
    """

    kind: Literal["rigid", "flexible"] = Field(description="rigid or flexible")
    permeability: quantity("area", ge=0) = Field(
        description="Darcy permeability k; 0 (nonporous) or 1e-30 m^2 to 0.01 h_i^2 (Darcy flow along the pad neglected)")
    saturated: StrictBool = Field(True, description="pores full of lubricant (false = dry pad)")
    slip_coefficient: quantity("dimensionless", ge=0.01, le=10.0) = Field(
        0.1, description="Beavers-Joseph slip coefficient α_BJ; 0.01 to 10 (measured values 0.1 to 4)")
    youngs_modulus: quantity("pressure", ge=1e3, le=1e12) = Field(
        15.0e6, description="instantaneous Young's modulus E0; 1 kPa to 1 TPa, and (W + ΔW)/L ≤ 0.2 E∞")
    poisson_ratio: quantity("dimensionless", ge=0, le=0.49999) = Field(
        0.3, description="instantaneous Poisson's ratio ν0; 0 to 0.49999 (use k = 0 for incompressible)")
    prony: tuple[PronyTerm, ...] = Field(REFERENCE_PRONY, description="Prony series, ABAQUS convention")

    @field_validator("permeability")
    @classmethod
    def _zero_or_measurable(cls, k: float) -> float:
        # below 1e-30 m² the film sees nothing (h_o changes ∝ √k: ~5e-10 relative there); say 0
        if 0.0 < k < 1e-30:
            raise PydanticCustomError("range", "{reason}", {"reason": f"must be 0 or ≥ 1e-30 m^2 (write 0 for an "
                                                                      f"impermeable pad), got {k:g} m^2"})
        return k

    @field_validator("prony", mode="before")
    @classmethod
    def _few_terms(cls, prony: Any) -> Any:
        if isinstance(prony, (list, tuple)) and len(prony) > MAX_PRONY_TERMS:
            raise PydanticCustomError("prony_terms", "{reason}", {
                "reason": f"at most {MAX_PRONY_TERMS} Prony terms, got {len(prony)}"})
        return prony

    @field_validator("prony")
    @classmethod
    def _weights_below_one(cls, prony: tuple[PronyTerm, ...]) -> tuple[PronyTerm, ...]:
        # Σ ≥ 1 would make the long-time modulus zero or negative (docs/theory.md, "Pad equations and boundary conditions").
        for symbol, name, total in (
            ("g", "shear", sum(t.g for t in prony)),
            ("k", "bulk", sum(t.k for t in prony)),
        ):
            if not total < 1.0:
                raise PydanticCustomError(
                    "prony_sum",
                    "{reason}",
                    {"reason": f"{name} weights must sum to < 1 (Σ{symbol} = {total:.6g}); "
                     f"the long-time {name} modulus would not be positive"},
                )
        return prony

    @model_validator(mode="after")
    def _dry_pad_has_no_pore_flow(self) -> "Pad":
        # A dry pad has no pore pressure (docs/theory.md, "Pad equations and boundary conditions"); a permeability would be silently ignored.
        if not self.saturated and self.permeability > 0:
            raise _range_error("permeability", "must be 0 for a dry pad (saturated = false), "
                                               f"got {self.permeability:g} m^2")
        return self

    @property
    def porous(self) -> bool:
        """Whether lubricant crosses the pad surface (k > 0)."""
        return self.permeability > 0

    @property
    def slip_length(self) -> float:
        """Beavers–Joseph slip length φ = √k/α_BJ (m); 0 for a nonporous pad (docs/theory.md, "Film: modified Reynolds equation")."""
        return self.permeability**0.5 / self.slip_coefficient if self.porous else 0.0

    @property
    def shear_modulus(self) -> float:
        """Instantaneous shear modulus G0 = E0/(2(1+ν0)) (Pa), docs/theory.md, "Pad equations and boundary conditions"."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def bulk_modulus(self) -> float:
        """Instantaneous bulk modulus K0 = E0/(3(1−2ν0)) (Pa), docs/theory.md, "Pad equations and boundary conditions"."""
        return self.youngs_modulus / (3.0 * (1.0 - 2.0 * self.poisson_ratio))

    @property
    def relaxed_shear_modulus(self) -> float:
        """Long-time shear modulus G∞ = G0 (1 − Σg) (Pa), docs/theory.md, "Pad equations and boundary conditions"."""
        return self.shear_modulus * (1.0 - sum(t.g for t in self.prony))

    @property
    def relaxed_bulk_modulus(self) -> float:
        """Long-time bulk modulus K∞ = K0 (1 − Σk) (Pa), docs/theory.md, "Pad equations and boundary conditions"."""
        return self.bulk_modulus * (1.0 - sum(t.k for t in self.prony))


class Perturbation(_Section):
    """The creep test's load step (docs/theory.md, "Creep test").

    Attributes
    ----------
    load_fraction : float — ΔW/W (dimensionless), in (0, 0.5] and ≥ 1e5 × numerics.newton_tol
    """

    load_fraction: quantity("dimensionless", gt=0, le=0.5) = Field(
        0.02, description="load step ΔW/W; (0, 0.5] and ≥ 1e5 × newton_tol (the displacement must beat round-off)")


# --------------------------------------------------------------------------- numerics


#: Default relative time-step tolerance per pad kind (see :meth:`Numerics.time_tolerance`).
DEFAULT_TIME_TOL = {"rigid": 1e-4, "flexible": 1e-3}
#: The spectra's band where the case sets none: ω (rad/s) (:meth:`Numerics.omega_grid`).
OMEGA_BAND = (1e-4, 1e6)


class Numerics(_Section):
    """Discretisation and solver settings.

    To add a setting, add one field with a default and a ``description``; the
    TOML writer, the hash and ``--set`` pick it up without further changes.

    Attributes
    ----------
    nx : int — cells along x, in the film and the pad: ≥ 6 (rigid) or ≥ 12 (flexible), ≤ 20 000
    ny : int — cells through the pad: ≥ 1 (rigid) or ≥ 4 (flexible), ≤ 20 000;
        a porous rigid pad has (nx + 1)(ny + 1) ≤ 110 000 and nx ≤ 2000, a flexible pad ≤ 8000
    first_dx : float or None — smallest cell along x, at the side walls (m); uniform if None;
        at most L/nx, at least where the cells would grow by 2.5× (and 1e-8 L); the film mesh
        must also resolve the load (checked when a run starts: :mod:`porolube.coupled.film_check`)
    first_dy : float or None — smallest cell through y, at the surface (m); uniform if None;
        at most H/ny, at least where the cells would grow by 3× (and 1e-8 H)
    t_start : float — first time after the load step (s), in [1e-12, 1e-3 × B/K of the plane slider]
    t_end : float or None — end of the creep test (s), in (t_start, 1e12]; None runs until the
        compliance settles (flexible pads: until 1e6 s)
    time_tol : float or None — relative local error tolerance of adaptive time stepping, in [1e-8, 0.1];
        None takes the configuration's default, :meth:`time_tolerance`
    newton_tol : float — relative tolerance of Newton iterations, in [1e-14, 1e-5 × ΔW/W]
    max_newton : int — Newton iterations allowed per solve, in [10, 1000]
    cavitation : {"none", "swift_stieber"} — film cavitation model (docs/theory.md, "Film: modified Reynolds equation")
    mesh : {"corner", "walls"} — a flexible pad's mesh: graded toward both walls with a
        geometric patch at the outlet corner (the default), or the tensor mesh graded toward
        both walls and the surface (the mesh before the corner patch); a rigid pad ignores it
    corner_cell : float or None — a corner mesh's smallest cell, at the outlet corner (m);
        unset = 1e-7 L · 80/nx (2.5 nm at the reference); in [1e-12 L, first_dx / 10]
    accuracy : float or None — relative accuracy (0.01 = 1 %) in (0, 0.5] that every headline
        number's error estimate must meet: the mesh and time steps are refined until it is
        (docs/trust.md); unset = the estimates are reported for the mesh given
    frequency_min, frequency_max : float or None — the band of the spectra and of K*(ω), as
        frequencies f (Hz, in (0, 1e6]; ω = 2πf); unset = ω from 1e-4 to 1e6 rad/s
        (:meth:`omega_grid`)
    """

    nx: StrictInt = Field(80, ge=1, le=20_000, description="cells along x (film and pad); ≥ 6 rigid, ≥ 12 flexible")
    ny: StrictInt = Field(24, ge=1, le=20_000, description="cells through the pad; ≥ 1 rigid, ≥ 4 flexible")
    first_dx: quantity("length", gt=0, optional=True) = Field(
        None, description="smallest x cell, at the walls; unset = uniform (rigid) or graded (flexible)"
    )
    first_dy: quantity("length", gt=0, optional=True) = Field(
        None, description="smallest y cell, at the surface; unset = uniform (rigid) or H/(6 ny) (flexible)"
    )
    t_start: quantity("time", ge=1e-12) = Field(
        1e-7, description="first time after the load step; 1e-12 s to 1e-3 × the plane slider's B/K"
    )
    t_end: quantity("time", gt=0, le=1e12, optional=True) = Field(
        None, description="end of the creep test; unset = until the compliance settles"
    )
    time_tol: quantity("dimensionless", ge=1e-8, le=0.1, optional=True) = Field(
        None, description="relative local time-step error, 1e-8 to 0.1; unset = 1e-4 (rigid pad) or 1e-3 (flexible pad)"
    )
    newton_tol: quantity("dimensionless", ge=1e-14, lt=1) = Field(
        1e-10, description="relative Newton tolerance; 1e-14 (round-off) to 1e-5 × ΔW/W"
    )
    max_newton: StrictInt = Field(50, ge=10, le=1000, description="Newton iterations per solve, 10 to 1000")
    cavitation: Literal["none", "swift_stieber"] = Field("none", description="cavitation model")
    mesh: Literal["corner", "walls"] = Field(
        "corner", description="flexible pad mesh: walls graded, with a geometric patch at the outlet corner, or the "
                              "tensor mesh graded toward walls and surface")
    corner_cell: quantity("length", gt=0, optional=True) = Field(
        None, description="smallest cell of a corner mesh, at the outlet corner; unset = 1e-7 L · 80/nx")
    accuracy: quantity("dimensionless", gt=0, le=0.5, optional=True) = Field(
        None, description="relative accuracy every headline number's error estimate must meet (0.01 = 1 %); "
                          "unset = estimate only, at the mesh given")
    frequency_min: quantity("frequency", gt=0, le=1e6, optional=True) = Field(
        None, description="lowest frequency of the spectra and K*(ω) (ω = 2πf); unset = ω = 1e-4 rad/s")
    frequency_max: quantity("frequency", gt=0, le=1e6, optional=True) = Field(
        None, description="highest frequency of the spectra and K*(ω) (ω = 2πf); unset = ω = 1e6 rad/s")

    def time_tolerance(self, pad_kind: str) -> float:
        """The time-step tolerance in force: ``time_tol`` if set, else the pad kind's default.

        The defaults are measured (docs/validation.md): 1e-4 puts the rigid creep fit's τ
        within ~0.1 % of the linear τ; 1e-3 costs a flexible pad 0.2–0.4 % in C(1 s) at a
        fraction of the steps.
        """
        if self.time_tol is not None:
            return float(self.time_tol)
        return DEFAULT_TIME_TOL[pad_kind]

    def omega_grid(self) -> np.ndarray:
        """The spectra's angular frequencies ω (rad/s): 20 a decade, log-spaced, over the band
        (``frequency_min`` … ``frequency_max`` as ω = 2πf), 1e-4 … 1e6 rad/s where unset (201 points)."""
        lo = OMEGA_BAND[0] if self.frequency_min is None else 2.0 * math.pi * self.frequency_min
        hi = OMEGA_BAND[1] if self.frequency_max is None else 2.0 * math.pi * self.frequency_max
        return np.logspace(math.log10(lo), math.log10(hi), max(21, int(round(20.0 * math.log10(hi / lo))) + 1))

    @model_validator(mode="after")
    def _times_ordered(self) -> "Numerics":
        if self.t_end is not None and not self.t_end > self.t_start:
            raise _range_error("t_end", f"must be > t_start = {self.t_start:g} s, got {self.t_end:g} s")
        lo = OMEGA_BAND[0] / (2.0 * math.pi) if self.frequency_min is None else self.frequency_min
        hi = OMEGA_BAND[1] / (2.0 * math.pi) if self.frequency_max is None else self.frequency_max
        if not hi > lo:
            key = "frequency_max" if self.frequency_max is not None else "frequency_min"
            raise _range_error(key, f"the band must have frequency_min < frequency_max, got {lo:g} Hz to {hi:g} Hz"
                                    + (" (unset ends: ω = 1e-4 … 1e6 rad/s)" if None in (self.frequency_min,
                                                                                       self.frequency_max) else ""))
        return self


def _plain_path(text: str) -> str:
    if not text.isprintable():
        raise PydanticCustomError("path", "{reason}", {"reason": f"a folder name cannot hold a line break or "
                                                                 f"control character, got {show_value(text)}"})
    return text


class Output(_Section):
    """What to write and where.

    Attributes
    ----------
    directory : str — output folder, relative to the working directory (printable, ≤ 1000 characters)
    plots : bool — write figures
    vtu : bool — write VTU field files
    """

    directory: Annotated[str, StringConstraints(min_length=1, max_length=1000)] = Field(
        "porolube-out", description="output folder")
    plots: StrictBool = Field(True, description="write figures")
    vtu: StrictBool = Field(False, description="write VTU field files")

    @field_validator("directory")
    @classmethod
    def _printable(cls, directory: str) -> str:
        # a NUL or a line break in a path would fail far from here, in the file system
        return _plain_path(directory)


# --------------------------------------------------------------------------- the case

_NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$"
_NAME_MAX = 100


class Case(_Section):
    """One bearing run: physics, numerics and output, all in SI.

    Attributes
    ----------
    name : str — identifier, also used in file names (letters, digits, ``_ . + -``)
    geometry, operation, lubricant, pad, perturbation, numerics, output : the sections

    Notes
    -----
    ``pad`` has no default (its ``kind`` and ``permeability`` are required);
    every other section defaults to the reference study (docs/theory.md, "Reference parameters").
    """

    name: Annotated[str, StringConstraints(pattern=_NAME_PATTERN, max_length=_NAME_MAX)] = Field(
        "case", description="case name"
    )
    geometry: Geometry = Geometry()
    operation: Operation = Operation()
    lubricant: Lubricant = Lubricant()
    pad: Pad
    perturbation: Perturbation = Perturbation()
    numerics: Numerics = Numerics()
    output: Output = Output()
    history: History = History()

    @model_validator(mode="before")
    @classmethod
    def _finite_load(cls, data: Any) -> Any:
        return finite_load(data)  # a finite pad's load is a force (N)

    @model_validator(mode="after")
    def _within_solver_ranges(self) -> "Case":
        # keys that depend on each other: mesh and pad kind, load and film mesh, times and relaxation
        problem = ranges.first_problem(self)
        if problem is not None:
            raise _range_error(problem.key, problem.reason)
        h = self.history
        if h.kind == "sine":
            mean = self.operation.load if h.mean_load is None else h.mean_load
            if not mean > 0:
                raise _range_error("history.mean_load", f"must be > 0 N/m (the steady state it starts from), got {mean:g}")
            if h.amplitude > mean:
                raise _range_error("history.amplitude", f"must be ≤ the mean load {mean:g} N/m (the load would turn "
                                                        f"negative), got {h.amplitude:g} N/m")
        if h.kind == "start_stop" and h.load is not None and not h.load > 0:
            raise _range_error("history.load", f"must be > 0 N/m for kind = \"start_stop\", got {h.load:g} N/m")
        return self

    @property
    def load_step(self) -> float:
        """Creep-test load step ΔW = (ΔW/W) W (N/m), docs/theory.md, "Creep test"."""
        return self.perturbation.load_fraction * self.operation.load

    @property
    def configuration(self) -> str:
        """The configuration's name (docs/theory.md, "Configurations"), e.g. ``"flexible/porous"`` (``"flexible/dry"`` if unsaturated)."""
        if self.pad.kind == "flexible" and not self.pad.saturated:
            return "flexible/dry"
        return f"{self.pad.kind}/{'porous' if self.pad.porous else 'nonporous'}"

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able nested dict of SI values (``None`` for unset options); no ``history``
        section when it is ``kind = "none"`` (so such a case hashes as before the section existed)."""
        data = self.model_dump(mode="json")
        if self.history.kind == "none":
            data.pop("history")
        if self.geometry.width is None:  # a plane case hashes as before the key existed
            data["geometry"].pop("width")
        for key in ("frequency_min", "frequency_max"):  # unset: the case hashes as before the keys existed
            if data["numerics"][key] is None:
                data["numerics"].pop(key)
        return data

    def to_toml_text(self) -> str:
        """The case as a TOML file, SI with units written explicitly; reads back to an equal case."""
        from porolube.io.case_toml import toml_text

        return toml_text(self)


# --------------------------------------------------------------------------- reading


@dataclass(frozen=True)
class CaseInputs:
    """What a case was made from, as given (for result.json).

    Attributes
    ----------
    source : str — the case file's path as given, or ``"<dict>"``
    source_sha256 : str or None — SHA-256 of the file's bytes (None for a mapping)
    overrides : tuple of str — the ``--set`` settings, as given, in order
    overrides_tag : str or None — the six hex digits appended to the name (None without overrides,
        or when a setting gave ``name``)
    warnings : tuple of str — the :class:`~porolube.errors.InputWarning` messages issued
    """

    source: str
    source_sha256: str | None
    overrides: tuple[str, ...]
    overrides_tag: str | None
    warnings: tuple[str, ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dict (lists for the tuples)."""
        return {"source": self.source, "source_sha256": self.source_sha256, "overrides": list(self.overrides),
                "overrides_tag": self.overrides_tag, "warnings": list(self.warnings)}


def load_case(path: str | Path, overrides: Sequence[str] = ()) -> Case:
    """Read a TOML case file.

    Parameters
    ----------
    path : str or Path — the case file (a regular file of at most :data:`MAX_CASE_BYTES`)
    overrides : sequence of str — ``KEY=VALUE`` settings applied on top (see :func:`apply_overrides`);
        unless one sets ``name``, the case name gets ``+set.<tag>`` appended

    Returns
    -------
    Case

    Raises
    ------
    UserInputError
        Missing, oversized or unreadable file, TOML syntax error (with its line), or an invalid case.

    Warns
    -----
    InputWarning
        One per setting the configuration ignores (see :func:`porolube.io.ranges.inapplicable_settings`).
    """
    return load_case_with_inputs(path, overrides)[0]


def load_case_with_inputs(path: str | Path, overrides: Sequence[str] = ()) -> tuple[Case, CaseInputs]:
    """:func:`load_case`, and a record of what the case was made from (file hash, overrides as given).

    Returns
    -------
    (Case, CaseInputs)
    """
    path = Path(path)
    shown = printable(str(path), 200)
    raw = read_capped(path, MAX_CASE_BYTES)
    data = parse_toml(raw, shown)
    if "name" not in data:
        data["name"] = re.sub(r"[^A-Za-z0-9_.+-]", "_", path.stem).lstrip("_.+-")[:_NAME_MAX] or "case"
    case, inputs = _parse(data, overrides, shown)
    inputs = CaseInputs(str(path), sha256_bytes(raw), inputs.overrides, inputs.overrides_tag, inputs.warnings)
    _warn(inputs.warnings)
    return case, inputs


def parse_case(data: Mapping[str, Any], overrides: Sequence[str] = (), source: str = "<dict>") -> Case:
    """Validate a case given as nested mappings (a parsed TOML document).

    Parameters
    ----------
    data : mapping — sections as nested mappings; quantities as numbers (SI) or unit strings
    overrides : sequence of str — ``KEY=VALUE`` settings applied first (the name then gets
        ``+set.<tag>`` unless one of them sets ``name``)
    source : str — where ``data`` came from, prefixed to error messages

    Returns
    -------
    Case

    Raises
    ------
    UserInputError
        One line naming the first offending key.

    Warns
    -----
    InputWarning
        One per setting the configuration ignores.
    """
    case, inputs = _parse(data, overrides, source)
    _warn(inputs.warnings)
    return case


def _warn(messages: Sequence[str]) -> None:
    for message in messages:
        warnings.warn(InputWarning(message), stacklevel=3)


def _parse(data: Mapping[str, Any], overrides: Sequence[str] | str, source: str) -> tuple[Case, CaseInputs]:
    """Validate; return the case and its inputs record (warnings not yet issued)."""
    prefix = "" if source == "<dict>" else f"{printable(source, 200)}: "
    if not isinstance(data, Mapping):
        raise UserInputError(f"{prefix}a case must be a table of sections, got {show_value(data)}")
    try:
        depth(data, MAX_CASE_DEPTH)
    except UserInputError as exc:
        raise UserInputError(f"{prefix}{exc}") from None
    overrides = _as_override_list(overrides)
    tag = None
    set_keys = []
    if overrides:
        set_keys = [parse_setting(o)[1] for o in overrides]
        data = apply_to_data(data, overrides)
        if ["name"] not in set_keys and isinstance(data.get("name", "case"), str):
            tag = override_tag(overrides)
            data["name"] = f"{data.get('name', 'case')[: _NAME_MAX - 11]}+set.{tag}"
    try:
        case = Case.model_validate(data)
    except ValidationError as exc:
        raise UserInputError(prefix + one_line(Case, exc, set_keys)) from None
    messages = []
    for key, why in ranges.inapplicable_settings(case) + history_inapplicable(case.history):
        given = any(list(path[: len(key.split("."))]) == key.split(".") for path in set_keys)
        messages.append(f"{prefix}{key}: does not apply ({why}); it is ignored{' (from --set)' if given else ''}")
    return case, CaseInputs(source, None, tuple(overrides), tag, tuple(messages))


def _as_override_list(overrides: Sequence[str] | str) -> list[str]:
    # A lone string would otherwise be iterated character by character.
    return [overrides] if isinstance(overrides, str) else list(overrides)


def apply_overrides(case_or_data: Case | Mapping[str, Any], overrides: Sequence[str]) -> Any:
    """Apply ``--set KEY=VALUE`` settings.

    ``KEY`` is dotted (``pad.permeability``; a Prony term by index,
    ``pad.prony[1].tau`` or ``pad.prony.1.tau``).  ``VALUE`` is a TOML value
    (``700``, ``true``, ``"1e-14 m^2"``, ``[{g = 0.2, k = 0.2, tau = "1 s"}]``) or
    a bare string without ``=`` (``swift_stieber``, ``1e-14 m^2``); see
    :mod:`porolube.io.overrides`.

    Parameters
    ----------
    case_or_data : Case or mapping — what to modify (not changed in place)
    overrides : sequence of str — the settings, applied in order

    Returns
    -------
    Case if given a Case (validated again; named ``<name>+set.<tag>`` unless a setting
    gives ``name``), else a new nested dict.

    Raises
    ------
    UserInputError
        A malformed setting, or (for a Case) an invalid result.
    """
    overrides = _as_override_list(overrides)
    if isinstance(case_or_data, Case):
        return parse_case(case_or_data.to_dict(), overrides)
    return apply_to_data(case_or_data, overrides)


# --------------------------------------------------------------------------- writing and hashing


def case_hash(case: Case) -> str:
    """SHA-256 of a canonical JSON of the case's SI values (every field, name included).

    Two cases hash equally exactly when they are equal, however they were written
    (units, key order, comments, defaults spelled out or left implicit).
    """
    canonical = json.dumps(
        {"schema": SCHEMA_VERSION, "case": case.to_dict()},
        sort_keys=True,
        separators=(",", ":"),
        ensure_ascii=True,
        allow_nan=False,
    )
    return sha256_bytes(canonical.encode("ascii"))


# --------------------------------------------------------------------------- reference cases

#: Permeabilities of the reference study (m²), docs/theory.md, "Reference parameters".
REFERENCE_PERMEABILITIES: tuple[float, ...] = (1e-16, 1e-15, 1e-14, 1e-13)

#: A bare number as a reference-case name writes it (ASCII only: float() would read "٣").
_PLAIN_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?", re.ASCII)

#: Names accepted by :func:`reference_case`.
REFERENCE_CASES: tuple[str, ...] = ("rigid_nonporous", "rigid_porous", "flexible_nonporous", "flexible_porous")


def reference_case(name: str, permeability: float | str | None = None) -> Case:
    """A reference-study case (docs/theory.md, "Reference parameters") with every default.

    Parameters
    ----------
    name : str — one of :data:`REFERENCE_CASES`, or ``"<kind>_porous_k<k>"`` such as
        ``"flexible_porous_k1e-14"`` (the shipped case-file names)
    permeability : float or str, optional — k for a porous case (m², or a unit string);
        default 1e-16 m² (articular cartilage)

    Returns
    -------
    Case — named like the shipped file, e.g. ``"rigid_porous_k1e-16"``

    Raises
    ------
    UserInputError
        Unknown name, or a permeability that does not fit the name.
    """
    match = re.fullmatch(r"(rigid|flexible)_porous_k(.+)", name)
    if match:
        if permeability is not None:
            raise UserInputError(f"reference case {name!r} names its permeability; do not pass permeability too")
        name, permeability = f"{match.group(1)}_porous", match.group(2)
    if name not in REFERENCE_CASES:
        raise UserInputError(
            f"unknown reference case {name!r} (valid: {', '.join(REFERENCE_CASES)}, "
            f"or <kind>_porous_k<k>){suggest(name, REFERENCE_CASES)}"
        )
    kind, porosity = name.split("_")
    if porosity == "nonporous":
        if permeability not in (None, 0, 0.0):
            raise UserInputError(f"reference case {name!r} is nonporous; permeability must be 0 or omitted")
        return parse_case({"name": name, "pad": {"kind": kind, "permeability": 0.0}})
    if permeability is None:
        k = REFERENCE_PERMEABILITIES[0]
    elif isinstance(permeability, str) and _PLAIN_NUMBER.fullmatch(permeability.strip()):
        k = float(permeability)
    else:
        k = parse_case({"pad": {"kind": kind, "permeability": permeability}}).pad.permeability
    if not k > 0:
        raise UserInputError(f"permeability: a porous reference case needs k > 0 m^2, got {permeability!r}")
    return parse_case({"name": f"{name}_k{k:g}", "pad": {"kind": kind, "permeability": k}})
