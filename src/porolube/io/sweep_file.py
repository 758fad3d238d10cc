"""Sweep files: a base case, the keys to vary, the method and the frequencies to report.

A sweep file is TOML.  The smallest one::

    base = "rigid_nonporous"            # a reference name or a case-file path
    method = "harmonic"
    frequencies_hz = [0.5, 1, 2]
    [grid]                              # the product of these lists
    "pad.permeability" = ["0 m^2", "1e-15 m^2", "1e-14 m^2"]
    "operation.load" = ["400 N/m", "600 N/m", "800 N/m"]

=====================  ====================================================================
key                    meaning
=====================  ====================================================================
``base``               a reference-case name (``"flexible_porous_k1e-15"``) or a case-file
                       path, relative to the sweep file's folder
``method``             ``"harmonic"`` (steady state and the direct K*(ω); the default),
                       ``"creep"``, ``"both"`` or ``"history"`` (the base's ``[history]``,
                       whose keys can be swept: docs/transient.md)
``frequencies_hz``     where to report storage, loss, damping and loss factor (Hz, > 0)
``load_curve``         also trace h_o(W) to the load capacity (default false)
``plots``              write each case's own figures too (default false: the summary
                       figures are always drawn)
``name``               a name for the sweep (default: the file's stem)
``[overrides]``        case keys set on the base for every case (``"numerics.nx" = 20``)
``[grid]``             swept keys; the cases are the product of their values
``[zip]``              swept keys taken together, value by value (equal lengths)
``[sample]``           Latin-hypercube samples: ``n``, ``seed`` and, per key,
                       ``{low, high, scale}``
=====================  ====================================================================

A swept key is any case key (``pad.permeability``, ``pad.prony[2].tau``).  Its values are
a list (each a number in SI or a string with a unit, as in a case file), or a range
``{start, stop, num, scale = "linear" | "log"}``.  Range and sample values are rounded to
12 significant digits, so ``{start = "1e-16 m^2", stop = "1e-13 m^2", num = 4, scale =
"log"}`` gives exactly 1e-15 and 1e-14 and the cases equal (and hash like) cases written
by hand.  The design is the product of the axes: each ``[grid]`` key is one axis, the
``[zip]`` keys together are one, and the ``[sample]`` points are one.

Every case is validated as a case file is (:func:`porolube.io.case.parse_case`); a
mistake raises :class:`porolube.errors.UserInputError` with one line naming the sweep
file, the key and, for a value the case rejects, the value and the case's reason.

References
----------
README, "Design sweeps"; docs/theory.md, "Reference parameters".
"""
from __future__ import annotations

import itertools
import json
import math
import re
import tomllib
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, StrictBool, StringConstraints, ValidationError
from pydantic import field_validator

from porolube.errors import UserInputError
from porolube.io.case import Case, apply_overrides, case_hash, load_case, parse_case, reference_case
from porolube.io.case_errors import submodel
from porolube.io.names import case_key_column
from porolube.io.provenance import sha256_bytes
from porolube.io.units import UnitTag, show_value

__all__ = ["SweepFile", "SweepAxis", "SweepPoint", "SweepSpec", "load_sweep", "parse_sweep", "key_unit",
           "latin_hypercube", "METHODS"]

#: ``method`` → the analyses of :func:`porolube.run`.
METHODS = {"harmonic": ("harmonic",), "creep": ("creep",), "both": ("creep", "harmonic"), "history": ("history",)}
#: Most cases one sweep file may describe (a typo in ``num`` should not queue a million runs).
MAX_CASES = 100_000
#: Range and sample values are rounded to this many significant digits (module docstring).
DIGITS = 12

_KEY_PART = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)((?:\[[0-9]+\])*)$", re.ASCII)


# --------------------------------------------------------------------------- the file as written


class _Strict(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")


class SweepFile(_Strict):
    """A sweep file as written (structure only; :func:`parse_sweep` gives it meaning).

    Attributes
    ----------
    base : str — reference-case name or case-file path
    method : {"harmonic", "creep", "both", "history"}
    frequencies_hz : tuple of float — report frequencies (Hz, > 0, distinct)
    load_curve : bool — trace h_o(W) up to the load capacity as well
    plots : bool — each case's own figures
    name : str or None — the sweep's name
    overrides : dict — case key → value, set on the base for every case
    grid, zip : dict — case key → list of values or a range table
    sample : dict — ``n``, ``seed`` and case key → ``{low, high, scale}``
    """

    base: Annotated[str, StringConstraints(min_length=1)]
    method: Literal["harmonic", "creep", "both", "history"] = "harmonic"
    frequencies_hz: tuple[Any, ...] = ()
    load_curve: StrictBool = False
    plots: StrictBool = False
    name: Annotated[str, StringConstraints(pattern=r"^[A-Za-z0-9][A-Za-z0-9_.+-]*$", max_length=100)] | None = None
    overrides: dict[str, Any] = Field(default_factory=dict)
    grid: dict[str, Any] = Field(default_factory=dict)
    zip: dict[str, Any] = Field(default_factory=dict)
    sample: dict[str, Any] = Field(default_factory=dict)

    @field_validator("frequencies_hz", mode="before")
    @classmethod
    def _frequencies(cls, value: Any) -> Any:
        if not isinstance(value, (list, tuple)):
            raise _custom(f"expected a list of frequencies in Hz, got {show_value(value)}")
        if not value:
            raise _custom("empty list (give at least one frequency in Hz, or leave the key out)")
        seen = set()
        for i, f in enumerate(value):
            if isinstance(f, bool) or not isinstance(f, (int, float)) or not math.isfinite(f) or not f > 0:
                raise _custom(f"item {i}: expected a frequency in Hz (a number > 0), got {show_value(f)}")
            if float(f) in seen:
                raise _custom(f"item {i}: {f:g} Hz is listed twice")
            seen.add(float(f))
        return tuple(float(f) for f in value)


def _custom(reason: str):
    from pydantic_core import PydanticCustomError

    return PydanticCustomError("sweep", "{reason}", {"reason": reason})


def _where(loc: Sequence[Any]) -> str:
    """A location in the sweep file as TOML writes it: ``grid."pad.permeability"``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            text = str(part)
            text = text if re.fullmatch(r"[A-Za-z0-9_-]+", text) else json.dumps(text)
            out += f".{text}" if out else text
    return out or "sweep file"


def _one_line(exc: ValidationError) -> str:
    errors = exc.errors(include_url=False)
    first = min(errors, key=lambda e: e["type"] != "extra_forbidden")
    loc, kind, value = tuple(first["loc"]), first["type"], first.get("input")
    if kind == "extra_forbidden":
        valid = ", ".join(SweepFile.model_fields)
        close = _close(str(loc[-1]), list(SweepFile.model_fields))
        reason = f"unknown key (valid: {valid}){close}"
    elif kind == "missing":
        reason = "required key missing (a reference-case name or a case-file path)"
    elif kind == "literal_error":
        reason = f"expected one of {first['ctx']['expected']}, got {show_value(value)}"
    elif kind.startswith("bool"):
        reason = f"expected true or false, got {show_value(value)}"
    elif kind.startswith("string"):
        reason = (f"expected letters, digits and _ . + - (starting with a letter or digit), got {show_value(value)}"
                  if kind == "string_pattern_mismatch" else f"expected a non-empty string, got {show_value(value)}")
    elif kind in ("dict_type", "model_type"):
        reason = f"expected a table, got {show_value(value)}"
    else:
        reason = str(first.get("ctx", {}).get("reason") or first["msg"])
    # a list item's index is part of the reason already
    loc = tuple(p for p in loc if not isinstance(p, int)) if kind == "sweep" else loc
    return f"{_where(loc)}: {reason}"


def _close(word: str, choices: Sequence[str]) -> str:
    import difflib

    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


# --------------------------------------------------------------------------- case keys


def key_path(key: str) -> list[str | int]:
    """``"pad.prony[2].tau"`` (or ``"pad.prony.2.tau"``) → ``["pad", "prony", 2, "tau"]``.

    Raises
    ------
    ValueError — not a dotted key (the message says why)
    """
    if not isinstance(key, str) or not key or not key.isascii():
        raise ValueError("a case key is dotted ASCII, e.g. pad.permeability or pad.prony[2].tau")
    parts: list[str | int] = []
    for part in key.split("."):
        if part.isdigit():
            parts.append(int(part))
            continue
        match = _KEY_PART.match(part)
        if not match:
            raise ValueError(f"bad key part {part!r} (a case key is dotted, e.g. pad.permeability or pad.prony[2].tau)")
        parts.append(match.group(1))
        parts.extend(int(i) for i in re.findall(r"\[([0-9]+)\]", match.group(2)))
    if not isinstance(parts[0], str):
        raise ValueError("a case key starts with a section name, e.g. pad.permeability")
    return parts


def canonical_key(path: Sequence[str | int]) -> str:
    """``["pad", "prony", 2, "tau"]`` → ``"pad.prony[2].tau"``."""
    out = ""
    for part in path:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else part)
    return out


def key_unit(key: str) -> str:
    """The SI unit of a case key as case files write it (``"m^2"``), or "" (a pure number, a word, a table).

    >>> key_unit("pad.permeability"), key_unit("pad.prony[2].tau"), key_unit("numerics.nx")
    ('m^2', 's', '')
    """
    model: type[BaseModel] | None = Case
    info = None
    for part in key_path(key):
        if isinstance(part, int):
            continue
        if model is None or part not in model.model_fields:
            return ""
        info = model.model_fields[part]
        model = submodel(info.annotation)
    if info is None or model is not None:
        return ""
    tag = next((m for m in info.metadata if isinstance(m, UnitTag)), None)
    return tag.dimension.label if tag is not None else ""


def value_at(data: Mapping[str, Any], key: str) -> Any:
    """The value of a dotted case key in a case's ``to_dict()``."""
    node: Any = data
    for part in key_path(key):
        node = node[part]
    return node


def _toml_literal(value: Any) -> str:
    """A Python value as a TOML value (for ``apply_overrides``' KEY=VALUE)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else ("nan" if math.isnan(value) else
                                                         ("inf" if value > 0 else "-inf"))
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_literal(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{ " + ", ".join(f"{json.dumps(str(k))} = {_toml_literal(v)}" for k, v in value.items()) + " }"
    raise UserInputError(f"cannot use {show_value(value)} as a case value")


def _setting(key: str, value: Any) -> str:
    return f"{key}={_toml_literal(value)}"


# --------------------------------------------------------------------------- the meaning


@dataclass(frozen=True)
class SweepAxis:
    """One axis of the design: one ``[grid]`` key, the ``[zip]`` keys, or the ``[sample]`` points.

    Attributes
    ----------
    kind : {"grid", "zip", "sample"}
    keys : tuple of str — the case keys it sets (canonical dotted form)
    values : tuple of tuple — one row per position on the axis, a value per key (as given,
        or SI numbers for ranges and samples)
    scales : tuple of str — per key, "linear", "log" or "list"
    """

    kind: str
    keys: tuple[str, ...]
    values: tuple[tuple[Any, ...], ...]
    scales: tuple[str, ...]

    @property
    def size(self) -> int:
        return len(self.values)

    def to_dict(self) -> dict:
        return {"kind": self.kind, "keys": list(self.keys), "size": self.size, "scales": list(self.scales)}


@dataclass(frozen=True)
class SweepPoint:
    """One case of the sweep.

    Attributes
    ----------
    index : int — position in the design (C order over the axes, the first axis slowest)
    settings : dict — swept key → the value as given
    values : dict — swept key → the resolved case's value (SI)
    case : Case
    key : str — :func:`porolube.io.case.case_hash` of ``case``
    """

    index: int
    settings: dict
    values: dict
    case: Case = field(repr=False)
    key: str = ""


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: the base case, the axes, every case, the method and frequencies.

    Attributes
    ----------
    name : str
    source : str — the sweep file ("<dict>" for a mapping)
    source_sha256 : str or None
    base : str — as written
    base_case : Case — with the overrides
    overrides : tuple of str — KEY=VALUE settings applied to the base
    method : str
    analyses : tuple of str — for :func:`porolube.run`
    frequencies_hz : tuple of float
    axes : tuple of SweepAxis
    points : tuple of SweepPoint
    plots : bool
    warnings : tuple of str — settings the cases ignore (one line each)
    """

    name: str
    source: str
    source_sha256: str | None
    base: str
    base_case: Case = field(repr=False)
    overrides: tuple[str, ...] = ()
    method: str = "harmonic"
    analyses: tuple[str, ...] = ("harmonic",)
    frequencies_hz: tuple[float, ...] = ()
    axes: tuple[SweepAxis, ...] = ()
    points: tuple[SweepPoint, ...] = field(default=(), repr=False)
    plots: bool = False
    warnings: tuple[str, ...] = ()

    @property
    def keys(self) -> tuple[str, ...]:
        """Every swept key, axis by axis."""
        return tuple(k for a in self.axes for k in a.keys)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.size for a in self.axes)

    def columns(self) -> dict[str, str]:
        """Swept key → its table column (``pad.permeability`` → ``pad.permeability_m2``)."""
        return {k: case_key_column(k, key_unit(k)) for k in self.keys}

    def unique_cases(self) -> dict[str, Case]:
        """Case hash → case, each distinct case once, in design order."""
        out: dict[str, Case] = {}
        for p in self.points:
            out.setdefault(p.key, p.case)
        return out

    def to_dict(self) -> dict:
        """The design as ``sweep.json`` holds it (enough to redraw the figures from the table)."""
        columns = self.columns()
        return {
            "name": self.name,
            "source": self.source,
            "source_sha256": self.source_sha256,
            "base": self.base,
            "base_case": self.base_case.name,
            "overrides": list(self.overrides),
            "method": self.method,
            "analyses": list(self.analyses),
            "frequencies_hz": list(self.frequencies_hz),
            "axes": [a.to_dict() for a in self.axes],
            "keys": [{"key": k, "column": columns[k], "unit": key_unit(k)} for k in self.keys],
            "shape": list(self.shape),
            "n_cases": len(self.points),
            "n_distinct_cases": len(self.unique_cases()),
        }


def load_sweep(path: str | Path) -> SweepSpec:
    """Read and validate a sweep file (see the module docstring).

    Raises
    ------
    UserInputError — one line naming the file and the key
    """
    path = Path(path)
    shown = str(path)
    if not path.exists():
        raise UserInputError(f"sweep file not found: {shown}")
    if not path.is_file():
        raise UserInputError(f"sweep file is not a regular file: {shown}")
    try:
        raw = path.read_bytes()
        data = tomllib.loads(raw.decode("utf-8-sig"))
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"{shown}: TOML syntax error: {exc}") from None
    except UnicodeDecodeError:
        raise UserInputError(f"{shown}: not UTF-8 text") from None
    except OSError as exc:
        raise UserInputError(f"{shown}: cannot read: {exc.strerror or exc}") from None
    return parse_sweep(data, source=shown, base_dir=path.parent, sha256=sha256_bytes(raw),
                       default_name=path.stem)


def parse_sweep(data: Mapping[str, Any], source: str = "<dict>", base_dir: str | Path = ".",
                sha256: str | None = None, default_name: str = "sweep") -> SweepSpec:
    """Validate a parsed sweep file and expand it into its cases.

    Parameters
    ----------
    data : mapping — the parsed TOML
    source : str — where it came from, prefixed to error messages
    base_dir : path — folder a case-file ``base`` is relative to
    sha256 : str, optional — hash of the file's bytes (recorded)
    default_name : str — the sweep's name when the file gives none

    Returns
    -------
    SweepSpec

    Raises
    ------
    UserInputError — one line naming ``source`` and the key
    """
    prefix = f"{source}: "
    if not isinstance(data, Mapping):
        raise UserInputError(f"{prefix}a sweep file is a table of keys, got {show_value(data)}")
    try:
        sf = SweepFile.model_validate(dict(data))
    except ValidationError as exc:
        raise UserInputError(prefix + _one_line(exc)) from None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        base_case, overrides = _base(sf, prefix, Path(base_dir))
        base_data = base_case.to_dict()
        axes = _axes(sf, base_data, prefix)
        if not axes:
            raise UserInputError(f"{prefix}nothing is swept: give [grid], [zip] or [sample] with at least one key")
        swept = [k for a in axes for k in a.keys]
        for key in swept:
            if key in {o.partition("=")[0] for o in overrides}:
                raise UserInputError(f"{prefix}overrides.{json.dumps(key)}: the key is also swept; set it in one place")
        points = _points(axes, base_data, base_case.name, prefix)
    if (sf.method != "creep" or sf.load_curve) and any(p.case.geometry.width is not None for p in points):
        raise UserInputError(f"{prefix}method: a finite pad (geometry.width set) runs the steady state and K, B only "
                             f"(docs/finite-width.md): give method = \"creep\" and no load_curve, got "
                             f"{json.dumps(sf.method)}{' with load_curve' if sf.load_curve else ''}")
    notes = tuple(dict.fromkeys(str(w.message) for w in caught if issubclass(w.category, UserWarning)))
    name = sf.name or re.sub(r"[^A-Za-z0-9_.+-]", "_", default_name).lstrip("_.+-") or "sweep"
    return SweepSpec(name=name, source=source, source_sha256=sha256, base=sf.base, base_case=base_case,
                     overrides=tuple(overrides), method=sf.method, analyses=METHODS[sf.method]
                     + (("load_curve",) if sf.load_curve else ()), frequencies_hz=tuple(sf.frequencies_hz),
                     axes=tuple(axes), points=tuple(points), plots=sf.plots, warnings=notes)


def _flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"pad": {"youngs_modulus": 1}}`` → ``{"pad.youngs_modulus": 1}`` (lists are values)."""
    out: dict[str, Any] = {}
    for k, v in table.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, Mapping):
            out |= _flatten(v, key)
        else:
            out[key] = v
    return out


def _checked_key(key: str, where: str) -> str:
    try:
        return canonical_key(key_path(key))
    except ValueError as exc:
        raise UserInputError(f"{where}: {exc}") from None


def _base(sf: SweepFile, prefix: str, base_dir: Path) -> tuple[Case, list[str]]:
    """The base case with the overrides applied, and the overrides as KEY=VALUE settings."""
    text = sf.base
    if text.endswith(".toml") or "/" in text or "\\" in text:
        path = Path(text) if Path(text).is_absolute() else base_dir / text
        if not path.is_file():
            raise UserInputError(f"{prefix}base: case file not found: {path}")
        base = load_case(path)
    else:
        try:
            base = reference_case(text)
        except UserInputError as exc:
            raise UserInputError(f"{prefix}base: {exc} (or give a case-file path ending in .toml)") from None
    settings = []
    for key, value in _flatten(sf.overrides).items():
        canonical = _checked_key(key, f"overrides.{json.dumps(key)}")
        settings.append(_setting(canonical, value))
    if not settings:
        return base, []
    data = _set(base.to_dict(), settings, f"{prefix}overrides")
    try:
        return parse_case(data), settings
    except UserInputError as exc:
        raise UserInputError(f"{prefix}overrides: the base case rejects them: {exc}") from None


def _set(data: dict, settings: Sequence[str], where: str) -> dict:
    try:
        return apply_overrides(data, list(settings))
    except UserInputError as exc:
        # apply_overrides words it for --set: "--set KEY: reason"; here the key is in ``where``
        message = str(exc).removeprefix("--set ")
        for setting in settings:
            message = message.removeprefix(setting.partition("=")[0] + ": ")
        raise UserInputError(f"{where}: {message}") from None


def _probe(base_data: dict, key: str, value: Any, where: str) -> Any:
    """The resolved value of ``key`` when the base case takes ``value``; the case's reason if it refuses."""
    data = _set(base_data, [_setting(key, value)], where)
    try:
        case = parse_case(data)
    except UserInputError as exc:
        message = str(exc)
        reason = message[len(key) + 2:] if message.startswith(f"{key}: ") else f"the case rejects it: {message}"
        raise UserInputError(f"{where} = {_shown(value)}: {reason}") from None
    return value_at(case.to_dict(), key)


def _shown(value: Any) -> str:
    return _toml_literal(value) if not isinstance(value, Mapping) else "a table"


def _round(values: np.ndarray) -> list[float]:
    return [float(f"{v:.{DIGITS}g}") for v in values]


def _range(spec: Mapping[str, Any], key: str, base_data: dict, where: str, lo: str, hi: str,
           extra: Sequence[str]) -> tuple[Any, Any, str]:
    """Check a range table; returns its two ends (resolved SI values) and its scale."""
    allowed = {lo, hi, "scale", *extra}
    unknown = [k for k in spec if k not in allowed]
    if unknown:
        raise UserInputError(f"{where}.{unknown[0]}: unknown key (valid: {', '.join(sorted(allowed))})"
                             f"{_close(str(unknown[0]), sorted(allowed))}")
    for end in (lo, hi):
        if end not in spec:
            raise UserInputError(f"{where}: a range needs {lo}, {hi}{''.join(', ' + e for e in extra)} "
                                 f"(and optionally scale = \"linear\" or \"log\"); {end} is missing")
    scale = spec.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise UserInputError(f"{where}.scale: expected \"linear\" or \"log\", got {show_value(scale)}")
    a = _probe(base_data, key, spec[lo], f"{where}.{lo}")
    b = _probe(base_data, key, spec[hi], f"{where}.{hi}")
    for end, v in ((lo, a), (hi, b)):
        if isinstance(v, bool) or not isinstance(v, (int, float)):
            raise UserInputError(f"{where}: a range needs a numeric key; {key} takes {show_value(v)}")
    if scale == "log":
        for end, v, given in ((lo, a, spec[lo]), (hi, b, spec[hi])):
            if not v > 0:
                raise UserInputError(f"{where}.{end} = {_shown(given)}: a log range needs both ends > 0 "
                                     f"(it cannot include 0); use scale = \"linear\" or list the values")
    return a, b, scale


def _axis_values(spec: Any, key: str, base_data: dict, where: str) -> tuple[list[Any], str]:
    """The values of one swept key (a list or a range), each checked against the base case."""
    if isinstance(spec, (list, tuple)):
        if not spec:
            raise UserInputError(f"{where}: empty list (give at least one value)")
        if len(spec) > MAX_CASES:
            raise UserInputError(f"{where}: {len(spec)} values, more than {MAX_CASES}")
        for i, v in enumerate(spec):
            _probe(base_data, key, v, f"{where}[{i}]")
        return list(spec), "list"
    if isinstance(spec, Mapping):
        num = spec.get("num")
        if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= MAX_CASES:
            raise UserInputError(f"{where}.num: expected an integer from 1 to {MAX_CASES}, got "
                                 f"{show_value(num) if 'num' in spec else 'nothing'}")
        a, b, scale = _range(spec, key, base_data, where, "start", "stop", ["num"])
        grid = np.geomspace(a, b, num) if scale == "log" else np.linspace(a, b, num)
        if isinstance(a, int) and isinstance(b, int):  # an integer key (numerics.nx)
            ints = [int(round(v)) for v in grid]
            if scale == "log" or any(abs(v - i) > 1e-9 for v, i in zip(grid, ints)):
                raise UserInputError(f"{where}: {key} takes integers; this range gives "
                                     f"{', '.join(f'{v:g}' for v in grid[:4])}... (list the values instead)")
            values: list[Any] = ints
        else:
            values = _round(grid)
        for i, v in enumerate(values):
            _probe(base_data, key, v, f"{where} (value {i}: {v!r})")
        return values, scale
    raise UserInputError(f"{where}: expected a list of values or a range {{start, stop, num, scale}}, "
                         f"got {show_value(spec)}")


def latin_hypercube(n: int, d: int, seed: int) -> np.ndarray:
    """``n`` Latin-hypercube points in [0, 1)^d: in each dimension every stratum [i/n, (i+1)/n) holds one point.

    Each dimension is a random permutation of the strata with a uniform offset inside each,
    from :func:`numpy.random.default_rng` (PCG64) seeded with ``seed``.

    Returns
    -------
    ndarray (n, d)
    """
    rng = np.random.default_rng(seed)
    out = np.empty((n, d))
    for j in range(d):
        out[:, j] = (rng.permutation(n) + rng.random(n)) / n
    return out


def _axes(sf: SweepFile, base_data: dict, prefix: str) -> list[SweepAxis]:
    axes: list[SweepAxis] = []
    seen: dict[str, str] = {}

    def claim(key: str, section: str, where: str) -> str:
        canonical = _checked_key(key, where)
        if canonical in seen:
            raise UserInputError(f"{where}: {canonical} is swept twice ({seen[canonical]} and {section})")
        seen[canonical] = section
        return canonical

    for key, spec in sf.grid.items():
        where = f"{prefix}grid.{json.dumps(key)}"
        canonical = claim(key, "[grid]", where)
        values, scale = _axis_values(spec, canonical, base_data, where)
        axes.append(SweepAxis("grid", (canonical,), tuple((v,) for v in values), (scale,)))
    if sf.zip:
        keys, columns, scales = [], [], []
        for key, spec in sf.zip.items():
            where = f"{prefix}zip.{json.dumps(key)}"
            keys.append(claim(key, "[zip]", where))
            values, scale = _axis_values(spec, keys[-1], base_data, where)
            columns.append(values)
            scales.append(scale)
        lengths = {k: len(c) for k, c in zip(sf.zip, columns)}
        if len(set(lengths.values())) > 1:
            shown = ", ".join(f"{json.dumps(k)} has {n}" for k, n in lengths.items())
            raise UserInputError(f"{prefix}zip: conflicting lengths ({shown}); zipped keys need equally many values")
        axes.append(SweepAxis("zip", tuple(keys), tuple(zip(*columns)), tuple(scales)))
    if sf.sample:
        axes.append(_sample_axis(sf.sample, base_data, prefix, claim))
    return axes


def _sample_axis(table: Mapping[str, Any], base_data: dict, prefix: str, claim) -> SweepAxis:
    where = f"{prefix}sample"
    n, seed = table.get("n"), table.get("seed")
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_CASES:
        raise UserInputError(f"{where}.n: expected the number of samples, an integer from 1 to {MAX_CASES}, got "
                             f"{show_value(n) if 'n' in table else 'nothing'}")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UserInputError(f"{where}.seed: expected an integer ≥ 0 (the samples repeat with the seed), got "
                             f"{show_value(seed) if 'seed' in table else 'nothing'}")
    ranges = {k: v for k, v in table.items() if k not in ("n", "seed")}
    if not ranges:
        raise UserInputError(f"{where}: no keys to sample (add e.g. \"pad.permeability\" = "
                             "{low = \"1e-16 m^2\", high = \"1e-13 m^2\", scale = \"log\"})")
    keys, ends = [], []
    for key, spec in ranges.items():
        w = f"{where}.{json.dumps(key)}"
        keys.append(claim(key, "[sample]", w))
        if not isinstance(spec, Mapping):
            raise UserInputError(f"{w}: expected a range {{low, high, scale}}, got {show_value(spec)}")
        a, b, scale = _range(spec, keys[-1], base_data, w, "low", "high", [])
        ends.append((a, b, scale))
    u = latin_hypercube(n, len(keys), seed)
    columns = []
    for j, (a, b, scale) in enumerate(ends):
        x = np.exp(np.log(a) + u[:, j] * (np.log(b) - np.log(a))) if scale == "log" else a + u[:, j] * (b - a)
        columns.append(_round(x))
    return SweepAxis("sample", tuple(keys), tuple(zip(*columns)), tuple(e[2] for e in ends))


def _points(axes: Sequence[SweepAxis], base_data: dict, base_name: str, prefix: str) -> list[SweepPoint]:
    total = math.prod(a.size for a in axes)
    if total > MAX_CASES:
        raise UserInputError(f"{prefix}the design has {total} cases, more than {MAX_CASES}")
    points = []
    for index, rows in enumerate(itertools.product(*(a.values for a in axes))):
        settings = {k: v for a, row in zip(axes, rows) for k, v in zip(a.keys, row)}
        data = _set(base_data, [_setting(k, v) for k, v in settings.items()], f"{prefix}case {index}")
        data["name"] = base_name
        try:
            case = parse_case(data)
        except UserInputError as exc:
            shown = ", ".join(f"{k} = {_shown(v)}" for k, v in settings.items())
            raise UserInputError(f"{prefix}case {index} ({shown}): the case rejects it: {exc}") from None
        resolved = case.to_dict()
        values = {k: value_at(resolved, k) for k in settings}
        points.append(SweepPoint(index, settings, values, case, case_hash(case)))
    return points
