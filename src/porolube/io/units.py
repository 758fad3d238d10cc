"""Physical quantities at the input boundary: pint reads them once, into SI floats.

A case-file quantity is either a bare number, taken as SI, or a string with a
unit (``"25 mm"``, ``"0.1 Pa*s"``, ``"1e-16 m^2"``).  Strings are parsed by one
module-level pint registry and converted to the SI unit of the expected
dimension; everything past this module works with plain SI floats.

The registry does its arithmetic in :class:`decimal.Decimal`, so a decimal
prefix conversion is exact and ``"40 um"`` becomes the float nearest to 4e-5
(binary floats would give 3.9999999999999996e-05); the one rounding to a
binary float happens at the end.
"""
from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from decimal import Decimal
from typing import Annotated, Any

import pint
from pydantic import BeforeValidator
from pydantic_core import PydanticCustomError

from porolube.errors import UserInputError

#: The one unit registry of the package (decimal arithmetic, see the module docstring).
UREG = pint.UnitRegistry(non_int_type=Decimal)

# A quantity string must start with its number: pint would read a bare "mm" as 1 mm.
_LEADING_NUMBER = re.compile(r"^\s*[+-]?(\d[\d_]*\.?[\d_]*|\.\d[\d_]*)([eE][+-]?\d+)?")


@dataclass(frozen=True)
class Dimension:
    """A physical dimension a case-file quantity may have.

    Attributes
    ----------
    name : str — key of :data:`DIMENSIONS`
    phrase : str — how an error message names it ("a length")
    si_unit : str — the SI unit as a pint expression, to convert to
    label : str — the SI unit as case files write it ("" for a pure number)
    example : str — an example value for error messages
    """

    name: str
    phrase: str
    si_unit: str
    label: str
    example: str

    @property
    def dimensionality(self) -> Any:
        """pint dimensionality of the SI unit."""
        return UREG.Quantity(1, self.si_unit).dimensionality


DIMENSIONS: dict[str, Dimension] = {
    d.name: d
    for d in (
        Dimension("length", "a length", "m", "m", "25 mm"),
        Dimension("area", "an area", "m**2", "m^2", "1e-16 m^2"),
        Dimension("pressure", "a pressure or modulus", "Pa", "Pa", "15 MPa"),
        Dimension("viscosity", "a dynamic viscosity", "Pa*s", "Pa*s", "0.1 Pa*s"),
        Dimension("load_per_depth", "a load per unit depth", "N/m", "N/m", "600 N/m"),
        Dimension("speed", "a speed", "m/s", "m/s", "0.02 m/s"),
        Dimension("time", "a time", "s", "s", "7.682 s"),
        Dimension("dimensionless", "a pure number", "", "", "2.2"),
    )
}


@dataclass(frozen=True)
class UnitTag:
    """Marks a model field as a quantity of ``dimension`` (read by the TOML writer)."""

    dimension: Dimension


class QuantityError(ValueError):
    """A value that is not a quantity of the expected dimension (message without the key)."""


def show_value(value: Any) -> str:
    """A user's value as a case file would write it, for error messages."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False)
    if isinstance(value, dict):
        return "a table"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def to_si(value: Any, dimension: Dimension) -> float:
    """Convert a number (taken as SI) or a string with a unit to an SI float.

    Parameters
    ----------
    value : float, int or str — e.g. ``0.025``, ``"25 mm"``
    dimension : Dimension — what the value must be

    Returns
    -------
    float — the value in the SI unit ``dimension.si_unit``

    Raises
    ------
    QuantityError
        Wrong type, unreadable string, wrong dimension or a non-finite value.
    """
    expected = f'expected {dimension.phrase} (e.g. "{dimension.example}")'
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise QuantityError(f"{expected}, got {show_value(value)}")
    if isinstance(value, str):
        if not _LEADING_NUMBER.match(value):
            raise QuantityError(f"{expected}, got {show_value(value)} (a quantity starts with its number)")
        try:
            quantity = UREG.Quantity(value)
        except Exception as exc:  # pint raises many kinds of parse errors
            raise QuantityError(f"{expected}, got {show_value(value)} ({exc})") from None
        if quantity.dimensionality != dimension.dimensionality:
            raise QuantityError(f"{expected}, got {show_value(value)}")
        si = float(quantity.to(dimension.si_unit).magnitude)
    else:
        si = float(value)
    if not math.isfinite(si):
        raise QuantityError(f"must be finite, got {show_value(value)}")
    return si + 0.0  # -0.0 -> 0.0, so equal cases hash equally


def _interval(gt: float | None, ge: float | None, lt: float | None, le: float | None, unit: str) -> str:
    """The allowed range in words, e.g. ``"> 0 m"`` or ``"in [0, 0.5)"``."""
    low = ("(", gt) if gt is not None else ("[", ge) if ge is not None else None
    high = (")", lt) if lt is not None else ("]", le) if le is not None else None
    suffix = f" {unit}" if unit else ""
    if low and high:
        return f"in {low[0]}{low[1]:g}, {high[1]:g}{high[0]}{suffix}"
    if low:
        return f"{'>' if low[0] == '(' else '≥'} {low[1]:g}{suffix}"
    if high:
        return f"{'<' if high[0] == ')' else '≤'} {high[1]:g}{suffix}"
    return "any value"


def quantity(
    dimension: str,
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
    optional: bool = False,
) -> Any:
    """A pydantic field type: a quantity of ``dimension`` stored as an SI float.

    Parameters
    ----------
    dimension : str — a key of :data:`DIMENSIONS`
    gt, ge, lt, le : float, optional — bounds on the SI value
    optional : bool — whether ``None`` (key omitted) is allowed

    Returns
    -------
    An ``Annotated`` type for a pydantic model field.
    """
    dim = DIMENSIONS[dimension]
    allowed = _interval(gt, ge, lt, le, dim.label)

    def validate(value: Any) -> float | None:
        if value is None and optional:
            return None
        try:
            si = to_si(value, dim)
        except QuantityError as exc:
            raise PydanticCustomError("quantity", "{reason}", {"reason": str(exc)}) from None
        if (
            (gt is not None and not si > gt)
            or (ge is not None and not si >= ge)
            or (lt is not None and not si < lt)
            or (le is not None and not si <= le)
        ):
            shown = show_value(value)
            in_si = f"{si:g} {dim.label}".strip()
            if isinstance(value, str) and value.strip() != in_si:
                shown += f" (= {in_si})"
            raise PydanticCustomError("quantity", "{reason}", {"reason": f"must be {allowed}, got {shown}"})
        return si

    base = float | None if optional else float
    return Annotated[base, BeforeValidator(validate), UnitTag(dim)]


def parse_quantity(value: Any, dimension: str, key: str = "value") -> float:
    """Parse one quantity outside a case file (for example a CLI flag).

    Parameters
    ----------
    value : float, int or str — a number (SI) or a string with a unit
    dimension : str — a key of :data:`DIMENSIONS`
    key : str — the name to put in an error message

    Returns
    -------
    float — the SI value

    Raises
    ------
    UserInputError
        One line naming ``key`` when the value is not a quantity of ``dimension``.
    """
    try:
        return to_si(value, DIMENSIONS[dimension])
    except QuantityError as exc:
        raise UserInputError(f"{key}: {exc}") from None


def format_quantity(value: float, dimension: Dimension) -> str | float:
    """An SI value as a case file writes it: ``"0.025 m"``, or the bare float if dimensionless.

    ``repr`` gives the shortest string that reads back to the same float, so
    writing and re-reading a case is exact.
    """
    if not dimension.label:
        return float(value)
    number = repr(float(value))
    return f"{number.removesuffix('.0')} {dimension.label}"
