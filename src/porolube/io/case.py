"""Case files: the frozen, validated description of one bearing run.

A case is a TOML file with the sections ``[geometry]``, ``[operation]``,
``[lubricant]``, ``[pad]``, ``[perturbation]``, ``[numerics]`` and
``[output]``.  Quantities are numbers (taken as SI) or strings with units
(``"25 mm"``); they are converted to SI floats once, here, and every other
module reads SI floats from the frozen :class:`Case`.

Every key except ``pad.kind`` and ``pad.permeability`` has a default: the
reference study's value (SPEC §2) for physics, a sensible setting for
numerics.  The pad's kind and permeability are required because together
they name the configuration (SPEC §1); a case that forgot them should not
silently become the rigid, nonporous bearing.

Any mistake raises :class:`porolube.errors.UserInputError` with one line that
names the key, the reason and the allowed range; a raw pydantic
``ValidationError`` never leaves this module.

References
----------
SPEC §1 (configurations), §2 (reference parameters), §3 (geometry), §5 (pad).
"""
from __future__ import annotations

import copy
import difflib
import json
import re
import tomllib
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any, Literal, get_args, get_origin

from pydantic import BaseModel, ConfigDict, Field, StrictBool, StrictInt, StringConstraints, ValidationError
from pydantic import field_validator, model_validator
from pydantic_core import PydanticCustomError

from porolube.errors import UserInputError
from porolube.io.provenance import sha256_bytes
from porolube.io.units import UnitTag, format_quantity, quantity, show_value

__all__ = [
    "Geometry",
    "Operation",
    "Lubricant",
    "PronyTerm",
    "Pad",
    "Perturbation",
    "Numerics",
    "Output",
    "Case",
    "REFERENCE_PRONY",
    "REFERENCE_PERMEABILITIES",
    "REFERENCE_CASES",
    "load_case",
    "parse_case",
    "apply_overrides",
    "case_hash",
    "reference_case",
]

#: Version of the case schema; part of :func:`case_hash`.
SCHEMA_VERSION = 1


class _Section(BaseModel):
    """A frozen case-file section that rejects unknown keys."""

    model_config = ConfigDict(frozen=True, extra="forbid")


# --------------------------------------------------------------------------- physics


class Geometry(_Section):
    """Slider and pad geometry (SPEC §2–§3).

    Attributes
    ----------
    length : float — pad length L (m)
    pad_height : float — pad height H (m)
    inlet_film : float — initial inlet film thickness h_i (m)
    film_ratio : float — initial inlet/outlet film ratio a = h_i/h_o (dimensionless, > 1)
    """

    length: quantity("length", gt=0) = Field(25e-3, description="pad length L")
    pad_height: quantity("length", gt=0) = Field(6.25e-3, description="pad height H")
    inlet_film: quantity("length", gt=0) = Field(40e-6, description="initial inlet film thickness h_i")
    film_ratio: quantity("dimensionless", gt=1) = Field(2.2, description="initial inlet/outlet ratio a = h_i/h_o")

    @model_validator(mode="after")
    def _thin_film(self) -> "Geometry":
        # Reynolds' equation needs h << L; a bare number meant in µm would otherwise pass as metres.
        if not self.inlet_film < 0.1 * self.length:
            raise PydanticCustomError(
                "thin_film",
                "{reason}",
                {"field": "inlet_film", "reason": f"must be < 0.1 × geometry.length = {0.1 * self.length:g} m "
                 f"(thin-film lubrication), got {self.inlet_film:g} m"},
            )
        return self

    @property
    def tilt(self) -> float:
        """Fixed slider tilt m = h_i − h_i/a (m), SPEC §3."""
        return self.inlet_film - self.inlet_film / self.film_ratio

    @property
    def initial_outlet_film(self) -> float:
        """Initial outlet film h_i/a (m), SPEC §3."""
        return self.inlet_film / self.film_ratio


class Operation(_Section):
    """Operating point (SPEC §2).

    Attributes
    ----------
    load : float — load per unit depth W (N/m)
    speed : float — slider velocity U (m/s)
    """

    load: quantity("load_per_depth", gt=0) = Field(600.0, description="load per unit depth W")
    speed: quantity("speed", gt=0) = Field(0.02, description="slider velocity U")


class Lubricant(_Section):
    """The lubricant, which also fills the pores (SPEC §2).

    Attributes
    ----------
    viscosity : float — dynamic viscosity μ (Pa·s)
    """

    viscosity: quantity("viscosity", gt=0) = Field(0.1, description="dynamic viscosity μ")


class PronyTerm(_Section):
    """One Prony term in the ABAQUS convention on instantaneous moduli (SPEC §5).

    Attributes
    ----------
    g : float — shear weight g_i (dimensionless, in [0, 1))
    k : float — bulk weight k_i (dimensionless, in [0, 1))
    tau : float — relaxation time τ_i (s, > 0)
    """

    g: quantity("dimensionless", ge=0, lt=1) = Field(description="shear weight g_i")
    k: quantity("dimensionless", ge=0, lt=1) = Field(description="bulk weight k_i")
    tau: quantity("time", gt=0) = Field(description="relaxation time τ_i")


#: The reference Prony series (SPEC §2): identical shear and bulk weights.
REFERENCE_PRONY: tuple[PronyTerm, ...] = tuple(
    PronyTerm(g=w, k=w, tau=t) for w, t in ((0.152, 7.682), (0.135, 0.238), (0.310, 2.229), (0.217, 5.617))
)


class Pad(_Section):
    """The pad: rigid or flexible, porous (k > 0) or not (SPEC §1, §5).

    Attributes
    ----------
    kind : {"rigid", "flexible"} — whether the pad deforms (required)
    permeability : float — Darcy permeability k (m², ≥ 0; 0 = nonporous) (required)
    saturated : bool — pores full of lubricant (default); ``False`` is the dry,
        compressible viscoelastic pad with no pore pressure (flexible pads only)
    slip_coefficient : float — Beavers–Joseph slip coefficient α_BJ (dimensionless, > 0)
    youngs_modulus : float — instantaneous Young's modulus E0 (Pa)
    poisson_ratio : float — instantaneous Poisson's ratio ν0 (dimensionless, in [0, 0.5))
    prony : tuple of PronyTerm — relaxation series (Σg < 1, Σk < 1)
    """

    kind: Literal["rigid", "flexible"] = Field(description="rigid or flexible")
    permeability: quantity("area", ge=0) = Field(description="Darcy permeability k (0 = nonporous)")
    saturated: StrictBool = Field(True, description="pores full of lubricant (false = dry pad)")
    slip_coefficient: quantity("dimensionless", gt=0) = Field(0.1, description="Beavers-Joseph slip coefficient α_BJ")
    youngs_modulus: quantity("pressure", gt=0) = Field(15.0e6, description="instantaneous Young's modulus E0")
    poisson_ratio: quantity("dimensionless", ge=0, lt=0.5) = Field(0.3, description="instantaneous Poisson's ratio ν0")
    prony: tuple[PronyTerm, ...] = Field(REFERENCE_PRONY, description="Prony series, ABAQUS convention")

    @field_validator("prony")
    @classmethod
    def _weights_below_one(cls, prony: tuple[PronyTerm, ...]) -> tuple[PronyTerm, ...]:
        # Σ ≥ 1 would make the long-time modulus zero or negative (SPEC §5).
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
        # A dry pad has no pore pressure (SPEC §5); a permeability would be silently ignored.
        if not self.saturated and self.permeability > 0:
            raise PydanticCustomError(
                "dry_pad",
                "{reason}",
                {"field": "permeability", "reason": "must be 0 for a dry pad (saturated = false), "
                 f"got {self.permeability:g} m^2"},
            )
        return self

    @property
    def porous(self) -> bool:
        """Whether lubricant crosses the pad surface (k > 0)."""
        return self.permeability > 0

    @property
    def slip_length(self) -> float:
        """Beavers–Joseph slip length φ = √k/α_BJ (m); 0 for a nonporous pad (SPEC §4)."""
        return self.permeability**0.5 / self.slip_coefficient if self.porous else 0.0

    @property
    def shear_modulus(self) -> float:
        """Instantaneous shear modulus G0 = E0/(2(1+ν0)) (Pa), SPEC §5."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))

    @property
    def bulk_modulus(self) -> float:
        """Instantaneous bulk modulus K0 = E0/(3(1−2ν0)) (Pa), SPEC §5."""
        return self.youngs_modulus / (3.0 * (1.0 - 2.0 * self.poisson_ratio))

    @property
    def relaxed_shear_modulus(self) -> float:
        """Long-time shear modulus G∞ = G0 (1 − Σg) (Pa), SPEC §5."""
        return self.shear_modulus * (1.0 - sum(t.g for t in self.prony))

    @property
    def relaxed_bulk_modulus(self) -> float:
        """Long-time bulk modulus K∞ = K0 (1 − Σk) (Pa), SPEC §5."""
        return self.bulk_modulus * (1.0 - sum(t.k for t in self.prony))


class Perturbation(_Section):
    """The creep test's load step (SPEC §7).

    Attributes
    ----------
    load_fraction : float — ΔW/W (dimensionless, in (0, 0.5])
    """

    load_fraction: quantity("dimensionless", gt=0, le=0.5) = Field(0.02, description="load step ΔW/W")


# --------------------------------------------------------------------------- numerics


#: Default relative time-step tolerance per pad kind (see :meth:`Numerics.time_tolerance`).
DEFAULT_TIME_TOL = {"rigid": 1e-4, "flexible": 1e-3}


class Numerics(_Section):
    """Discretisation and solver settings.

    To add a setting, add one field with a default and a ``description``; the
    TOML writer, the hash and ``--set`` pick it up without further changes.

    Attributes
    ----------
    nx : int — cells along x, in the film and the pad
    ny : int — cells through the pad
    first_dx : float or None — smallest cell along x, at the side walls (m); uniform if None
    first_dy : float or None — smallest cell through y, at the surface (m); uniform if None
    t_start : float — first time after the load step (s)
    t_end : float or None — end of the creep test (s); None runs until the compliance settles
    time_tol : float or None — relative local error tolerance of adaptive time stepping;
        None takes the configuration's default, :meth:`time_tolerance`
    newton_tol : float — relative tolerance of Newton iterations
    max_newton : int — Newton iterations allowed per solve
    cavitation : {"none", "swift_stieber"} — film cavitation model (SPEC §4)
    """

    nx: StrictInt = Field(80, ge=2, description="cells along x (film and pad)")
    ny: StrictInt = Field(24, ge=1, description="cells through the pad")
    first_dx: quantity("length", gt=0, optional=True) = Field(
        None, description="smallest x cell, at the walls; unset = uniform"
    )
    first_dy: quantity("length", gt=0, optional=True) = Field(
        None, description="smallest y cell, at the surface; unset = uniform"
    )
    t_start: quantity("time", gt=0) = Field(1e-7, description="first time after the load step")
    t_end: quantity("time", gt=0, optional=True) = Field(
        None, description="end of the creep test; unset = until the compliance settles"
    )
    time_tol: quantity("dimensionless", gt=0, lt=1, optional=True) = Field(
        None, description="relative local time-step error; unset = 1e-4 (rigid pad) or 1e-3 (flexible pad)"
    )
    newton_tol: quantity("dimensionless", gt=0, lt=1) = Field(1e-10, description="relative Newton tolerance")
    max_newton: StrictInt = Field(50, ge=1, description="Newton iterations per solve")
    cavitation: Literal["none", "swift_stieber"] = Field("none", description="cavitation model")

    def time_tolerance(self, pad_kind: str) -> float:
        """The time-step tolerance in force: ``time_tol`` if set, else the pad kind's default.

        The defaults are measured (docs/validation.md): 1e-4 puts the rigid creep fit's τ
        within ~0.1 % of the linear τ; 1e-3 costs a flexible pad 0.2–0.4 % in C(1 s) at a
        fraction of the steps.
        """
        if self.time_tol is not None:
            return float(self.time_tol)
        return DEFAULT_TIME_TOL[pad_kind]

    @model_validator(mode="after")
    def _times_ordered(self) -> "Numerics":
        if self.t_end is not None and not self.t_end > self.t_start:
            raise PydanticCustomError(
                "time_order",
                "{reason}",
                {"field": "t_end", "reason": f"must be > t_start = {self.t_start:g} s, got {self.t_end:g} s"},
            )
        return self


class Output(_Section):
    """What to write and where.

    Attributes
    ----------
    directory : str — output folder, relative to the working directory
    plots : bool — write figures
    vtu : bool — write VTU field files
    """

    directory: Annotated[str, StringConstraints(min_length=1)] = Field("porolube-out", description="output folder")
    plots: StrictBool = Field(True, description="write figures")
    vtu: StrictBool = Field(False, description="write VTU field files")


# --------------------------------------------------------------------------- the case

_NAME_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$"


class Case(_Section):
    """One bearing run: physics, numerics and output, all in SI.

    Attributes
    ----------
    name : str — identifier, also used in file names (letters, digits, ``_ . + -``)
    geometry, operation, lubricant, pad, perturbation, numerics, output : the sections

    Notes
    -----
    ``pad`` has no default (its ``kind`` and ``permeability`` are required);
    every other section defaults to the reference study (SPEC §2).
    """

    name: Annotated[str, StringConstraints(pattern=_NAME_PATTERN, max_length=100)] = Field(
        "case", description="case name"
    )
    geometry: Geometry = Geometry()
    operation: Operation = Operation()
    lubricant: Lubricant = Lubricant()
    pad: Pad
    perturbation: Perturbation = Perturbation()
    numerics: Numerics = Numerics()
    output: Output = Output()

    @model_validator(mode="after")
    def _grading_makes_sense(self) -> "Case":
        # pad_mesh silently falls back to uniform cells when the first cell is too big.
        for key, first, span, n in (
            ("first_dx", self.numerics.first_dx, self.geometry.length, self.numerics.nx),
            ("first_dy", self.numerics.first_dy, self.geometry.pad_height, self.numerics.ny),
        ):
            if first is not None and not first <= span / n:
                raise PydanticCustomError(
                    "grading",
                    "{reason}",
                    {"field": f"numerics.{key}",
                     "reason": f"must be ≤ the uniform cell size {span / n:g} m, got {first:g} m"},
                )
        return self

    @property
    def load_step(self) -> float:
        """Creep-test load step ΔW = (ΔW/W) W (N/m), SPEC §7."""
        return self.perturbation.load_fraction * self.operation.load

    @property
    def configuration(self) -> str:
        """The SPEC §1 configuration name, e.g. ``"flexible/porous"`` (``"flexible/dry"`` if unsaturated)."""
        if self.pad.kind == "flexible" and not self.pad.saturated:
            return "flexible/dry"
        return f"{self.pad.kind}/{'porous' if self.pad.porous else 'nonporous'}"

    def to_dict(self) -> dict[str, Any]:
        """Plain JSON-able nested dict of SI values (``None`` for unset options)."""
        return self.model_dump(mode="json")

    def to_toml_text(self) -> str:
        """The case as a TOML file, SI with units written explicitly; reads back to an equal case."""
        return _toml_text(self)


# --------------------------------------------------------------------------- reading


def load_case(path: str | Path, overrides: Sequence[str] = ()) -> Case:
    """Read a TOML case file.

    Parameters
    ----------
    path : str or Path — the case file
    overrides : sequence of str — ``KEY=VALUE`` settings applied on top (see :func:`apply_overrides`)

    Returns
    -------
    Case

    Raises
    ------
    UserInputError
        Missing or unreadable file, TOML syntax error (with its line), or an invalid case.
    """
    path = Path(path)
    if not path.exists():
        raise UserInputError(f"case file not found: {path}")
    if path.is_dir():
        raise UserInputError(f"case file is a directory: {path}")
    try:
        with path.open("rb") as fh:
            data = tomllib.load(fh)
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"{path}: TOML syntax error: {exc}") from None
    except UnicodeDecodeError:
        raise UserInputError(f"{path}: not UTF-8 text") from None
    except OSError as exc:
        raise UserInputError(f"{path}: cannot read: {exc.strerror or exc}") from None
    if "name" not in data:
        data["name"] = re.sub(r"[^A-Za-z0-9_.+-]", "_", path.stem).lstrip("_.+-") or "case"
    return parse_case(data, overrides, source=str(path))


def parse_case(data: Mapping[str, Any], overrides: Sequence[str] = (), source: str = "<dict>") -> Case:
    """Validate a case given as nested mappings (a parsed TOML document).

    Parameters
    ----------
    data : mapping — sections as nested mappings; quantities as numbers (SI) or unit strings
    overrides : sequence of str — ``KEY=VALUE`` settings applied first
    source : str — where ``data`` came from, prefixed to error messages

    Returns
    -------
    Case

    Raises
    ------
    UserInputError
        One line naming the first offending key.
    """
    prefix = "" if source == "<dict>" else f"{source}: "
    if not isinstance(data, Mapping):
        raise UserInputError(f"{prefix}a case must be a table of sections, got {show_value(data)}")
    overrides = _as_override_list(overrides)
    if overrides:
        data = apply_overrides(data, overrides)
    try:
        return Case.model_validate(data)
    except ValidationError as exc:
        set_keys = [_split_key(o.partition("=")[0].strip()) for o in overrides]
        raise UserInputError(prefix + _one_line(exc, set_keys)) from None


def _as_override_list(overrides: Sequence[str] | str) -> list[str]:
    # A lone string would otherwise be iterated character by character.
    return [overrides] if isinstance(overrides, str) else list(overrides)


# --------------------------------------------------------------------------- overrides

_KEY_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)$")


def _split_key(key: str) -> list[str | int]:
    """``"pad.prony[1].tau"`` or ``"pad.prony.1.tau"`` → ``["pad", "prony", 1, "tau"]``."""
    parts: list[str | int] = []
    for part in key.split("."):
        if part.isdigit():
            parts.append(int(part))
            continue
        match = _KEY_PART.match(part)
        if not match:
            raise UserInputError(
                f"--set {key}: bad key {part!r} (write KEY=VALUE with a dotted key, e.g. pad.permeability=...)"
            )
        parts.append(match.group(1))
        parts.extend(int(i) for i in re.findall(r"\[(\d+)\]", match.group(2)))
    return parts


def _parse_value(raw: str) -> Any:
    """A TOML value (``700``, ``true``, ``"1e-14 m^2"``, ``[...]``) or, failing that, the bare string."""
    try:
        return tomllib.loads(f"value = {raw}")["value"]
    except tomllib.TOMLDecodeError:
        return raw


def apply_overrides(case_or_data: Case | Mapping[str, Any], overrides: Sequence[str]) -> Any:
    """Apply ``--set KEY=VALUE`` settings.

    ``KEY`` is dotted (``pad.permeability``; a Prony term by index,
    ``pad.prony[1].tau`` or ``pad.prony.1.tau``).  ``VALUE`` is a TOML value
    (``700``, ``true``, ``"1e-14 m^2"``, ``[{g = 0.2, k = 0.2, tau = "1 s"}]``) or
    a bare string (``swift_stieber``, ``1e-14 m^2``).

    Parameters
    ----------
    case_or_data : Case or mapping — what to modify (not changed in place)
    overrides : sequence of str — the settings, applied in order

    Returns
    -------
    Case if given a Case (validated again), else a new nested dict.

    Raises
    ------
    UserInputError
        A malformed setting, or (for a Case) an invalid result.
    """
    overrides = _as_override_list(overrides)
    if isinstance(case_or_data, Case):
        return parse_case(case_or_data.to_dict(), overrides)
    data = copy.deepcopy(dict(case_or_data))
    for setting in overrides:
        key, eq, raw = setting.partition("=")
        key, raw = key.strip(), raw.strip()
        if not eq or not key or not raw:
            raise UserInputError(f'--set {setting!r}: expected KEY=VALUE, e.g. pad.permeability="1e-14 m^2"')
        path = _split_key(key)
        if not isinstance(path[0], str):
            raise UserInputError(f"--set {key}: a key starts with a section name")
        node: Any = data
        for depth, part in enumerate(path[:-1]):
            here = _dotted(path[: depth + 1])
            child = node[part] if _has(node, part) else None
            if child is None:
                if isinstance(part, int) or isinstance(path[depth + 1], int):
                    raise UserInputError(f"--set {key}: {here} has no item {path[depth + 1]}")
                child = {}
            elif isinstance(child, tuple):
                child = list(child)
            elif isinstance(child, Mapping):
                child = dict(child)
            if isinstance(path[depth + 1], int):
                if not isinstance(child, list):
                    raise UserInputError(f"--set {key}: {here} is not an array")
                if path[depth + 1] >= len(child):
                    raise UserInputError(f"--set {key}: {here} has {len(child)} items (indices 0 to {len(child) - 1})")
            elif not isinstance(child, dict):
                raise UserInputError(f"--set {key}: {here} is not a table")
            node[part] = child
            node = child
        node[path[-1]] = _parse_value(raw)
    return data


def _has(node: Any, part: str | int) -> bool:
    if isinstance(part, int):
        return isinstance(node, list) and part < len(node)
    return isinstance(node, dict) and part in node


def _dotted(loc: Sequence[str | int]) -> str:
    """``("pad", "prony", 2, "tau")`` → ``"pad.prony[2].tau"``."""
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


# --------------------------------------------------------------------------- error messages


def _submodel(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if get_origin(annotation) is tuple:
        args = [a for a in get_args(annotation) if a is not Ellipsis]
        if args and isinstance(args[0], type) and issubclass(args[0], BaseModel):
            return args[0]
    return None


def _model_at(loc: Sequence[str | int]) -> type[BaseModel] | None:
    """The section model a location inside a case refers to (None if it is not one)."""
    model: type[BaseModel] | None = Case
    for part in loc:
        if isinstance(part, int):
            continue
        if model is None or part not in model.model_fields:
            return None
        model = _submodel(model.model_fields[part].annotation)
    return model


def _suggest(word: str, choices: Sequence[str]) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def _describe(error: Mapping[str, Any]) -> str:
    """The reason of one pydantic error, in words, with the allowed values."""
    kind, loc, value, ctx = error["type"], tuple(error["loc"]), error.get("input"), error.get("ctx") or {}
    if kind == "extra_forbidden":
        parent = _model_at(loc[:-1])
        valid = list(parent.model_fields) if parent else []
        if len(loc) == 1:
            return f"unknown section (valid: {', '.join(valid)}){_suggest(str(loc[-1]), valid)}"
        return f"unknown key (valid: {', '.join(valid)}){_suggest(str(loc[-1]), valid)}"
    if kind == "missing":
        model = _model_at(loc)
        if model is not None:
            required = [n for n, f in model.model_fields.items() if f.is_required()]
            return f"required section missing (it must set {', '.join(required)})"
        return "required key missing"
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return f"expected a table, got {show_value(value)}"
    if kind == "literal_error":
        return f"expected one of {ctx.get('expected')}, got {show_value(value)}{_suggest(str(value), _literals(loc))}"
    if kind.startswith("int_"):
        return f"expected an integer, got {show_value(value)}"
    if kind.startswith("bool_"):
        return f"expected true or false, got {show_value(value)}"
    if kind.startswith("string_type"):
        return f"expected a string, got {show_value(value)}"
    if kind == "string_pattern_mismatch":
        return f"expected letters, digits and _ . + - (starting with a letter or digit), got {show_value(value)}"
    if kind in ("tuple_type", "list_type"):
        return f"expected an array, got {show_value(value)}"
    bounds = {"greater_than": ">", "greater_than_equal": "≥", "less_than": "<", "less_than_equal": "≤"}
    if kind in bounds:
        bound = next(iter(ctx.values()))
        return f"must be {bounds[kind]} {bound}, got {show_value(value)}"
    return str(error["msg"])


def _literals(loc: Sequence[str | int]) -> list[str]:
    parent = _model_at(loc[:-1])
    if parent is None or loc[-1] not in parent.model_fields:
        return []
    return [str(a) for a in get_args(parent.model_fields[loc[-1]].annotation)]


def _one_line(exc: ValidationError, set_keys: Sequence[Sequence[str | int]] = ()) -> str:
    """One line for a ValidationError: ``key: reason (allowed range)``, first error only."""
    errors = exc.errors(include_url=False)
    # An unknown key is usually a misspelt known one, which then also shows up as missing.
    first = min(errors, key=lambda e: e["type"] != "extra_forbidden")
    loc = tuple(first["loc"])
    field = (first.get("ctx") or {}).get("field")
    if field:  # a cross-field check, raised on the section but about one key
        loc += tuple(_split_key(field))
    key = _dotted(loc) if loc else "case"
    line = f"{key}: {_describe(first)}"
    if any(list(loc[: len(k)]) == list(k) or list(k[: len(loc)]) == list(loc) for k in set_keys if loc):
        line += " (from --set)"
    if len(errors) > 1:
        line += f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})"
    return line


# --------------------------------------------------------------------------- writing and hashing


def _toml_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    return json.dumps(value, ensure_ascii=False)


def _toml_value(model: BaseModel, field: str) -> str:
    """One scalar field as TOML; a quantity as a string with its SI unit."""
    value = getattr(model, field)
    tag = next((m for m in type(model).model_fields[field].metadata if isinstance(m, UnitTag)), None)
    return _toml_scalar(format_quantity(value, tag.dimension) if tag is not None else value)


def _inline_table(model: BaseModel) -> str:
    return "{ " + ", ".join(f"{f} = {_toml_value(model, f)}" for f in type(model).model_fields) + " }"


def _toml_text(case: Case) -> str:
    lines = [
        f"# porolube case {case.name!r}: SI values with units written out.",
        "# Quantities may also be written in other units, e.g. \"25 mm\", \"40 um\", \"15 MPa\".",
        f"name = {_toml_scalar(case.name)}",
    ]
    for section in Case.model_fields:
        if section == "name":
            continue
        model = getattr(case, section)
        lines += ["", f"[{section}]"]
        for field, info in type(model).model_fields.items():
            value = getattr(model, field)
            note = f"  # {info.description}" if info.description else ""
            if value is None:  # TOML has no null: an unset option is left out
                lines.append(f"# {field} not set ({info.description})")
            elif isinstance(value, tuple) and value:
                lines += [f"{field} = [{note}", *(f"  {_inline_table(item)}," for item in value), "]"]
            elif isinstance(value, tuple):
                lines.append(f"{field} = []{note}")
            else:
                lines.append(f"{field} = {_toml_value(model, field)}{note}")
    return "\n".join(lines) + "\n"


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

#: Permeabilities of the reference study (m²), SPEC §2.
REFERENCE_PERMEABILITIES: tuple[float, ...] = (1e-16, 1e-15, 1e-14, 1e-13)

#: Names accepted by :func:`reference_case`.
REFERENCE_CASES: tuple[str, ...] = ("rigid_nonporous", "rigid_porous", "flexible_nonporous", "flexible_porous")


def reference_case(name: str, permeability: float | str | None = None) -> Case:
    """A reference-study case (SPEC §2) with every default.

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
            f"or <kind>_porous_k<k>){_suggest(name, REFERENCE_CASES)}"
        )
    kind, porosity = name.split("_")
    if porosity == "nonporous":
        if permeability not in (None, 0, 0.0):
            raise UserInputError(f"reference case {name!r} is nonporous; permeability must be 0 or omitted")
        return parse_case({"name": name, "pad": {"kind": kind, "permeability": 0.0}})
    try:
        k = float(permeability) if permeability is not None else REFERENCE_PERMEABILITIES[0]
    except ValueError:
        k = parse_case({"pad": {"kind": kind, "permeability": permeability}}).pad.permeability
    if not k > 0:
        raise UserInputError(f"permeability: a porous reference case needs k > 0 m^2, got {permeability!r}")
    return parse_case({"name": f"{name}_k{k:g}", "pad": {"kind": kind, "permeability": k}})
