"""Physical quantities at the input boundary: pint reads them once, into SI floats.

A case-file quantity is either a bare number, taken as SI, or a string with a
unit (``"25 mm"``, ``"0.1 Pa*s"``, ``"1e-16 m^2"``).  Strings are parsed by one
module-level pint registry and converted to the SI unit of the expected
dimension; everything past this module works with plain SI floats.

A quantity string is one number and one unit, nothing else (:func:`check_grammar`):

* the number is ASCII: optional sign, digits, optional point and exponent
  (``1.5``, ``-2e-3``, ``.5``); no decimal comma, no digit separators, no other
  scripts' digits;
* the unit is unit names joined by ``*``, ``/`` or a space, each with an optional
  integer power (``^2`` or ``**2``), with optional parentheses (``kg/(m*s)``).
  Letters are ASCII except the micro sign (``µm``, ``μm``); powers are written
  ``^2``, never ``²``;
* no arithmetic (``25 mm + 1 m``, ``2*3 mm``), no ``=``, no trailing text, no
  numeric constants in the unit (``pi``);
* at most :data:`MAX_QUANTITY_CHARS` characters, so pint never sees a long string.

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
def _registry() -> pint.UnitRegistry:
    """pint's registry, with its parsed definitions cached in the user's cache folder when it can.

    Parsing pint's definition files is most of the ~0.5 s a registry takes to build; the
    cache (pint's own ``cache_folder=":auto:"``) brings it to ~0.07 s.  Where the cache
    cannot be used (no writable cache folder), the registry is built from the files.
    """
    try:
        return pint.UnitRegistry(non_int_type=Decimal, cache_folder=":auto:")
    except Exception:  # pragma: no cover - depends on the file system
        return pint.UnitRegistry(non_int_type=Decimal)


UREG = _registry()

#: Longest quantity string handed to pint (pint's parser is slow on long input).
MAX_QUANTITY_CHARS = 100

# The number at the start of a quantity string: ASCII digits only (re.ASCII), at most
# 30 mantissa digits and a 3-digit exponent, so Decimal never meets an absurd exponent.
_NUMBER = re.compile(r"\s*([+-]?(?:[0-9]{1,30}(?:\.[0-9]{0,30})?|\.[0-9]{1,30})(?:[eE][+-]?[0-9]{1,3})?)", re.ASCII)
# Tokens of the unit part: names (ASCII letters, the micro signs, _), powers, *, /, ( and ).
_UNIT_TOKEN = re.compile(
    r"\s*(?:(?P<name>[A-Za-z\u00b5\u03bc][A-Za-z0-9_\u00b5\u03bc]*(?<![0-9])|%)"
    r"|(?P<power>(?:\^|\*\*)[+-]?[0-9]{1,2}(?![0-9.]))|(?P<op>[*/])|(?P<open>\()|(?P<close>\)))"
)
#: Dimensionless unit names a quantity may carry (others, such as pi, are numbers in disguise).
_DIMENSIONLESS_UNITS = frozenset({"%", "percent", "ppm", "dimensionless"})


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
        Dimension("force", "a force", "N", "N", "15 N"),
        Dimension("speed", "a speed", "m/s", "m/s", "0.02 m/s"),
        Dimension("time", "a time", "s", "s", "7.682 s"),
        Dimension("frequency", "a frequency", "Hz", "Hz", "1 Hz"),
        Dimension("dimensionless", "a pure number", "", "", "2.2"),
    )
}


@dataclass(frozen=True)
class UnitTag:
    """Marks a model field as a quantity of ``dimension`` (read by the TOML writer)."""

    dimension: Dimension


class QuantityError(ValueError):
    """A value that is not a quantity of the expected dimension (message without the key)."""


def printable(text: str, limit: int = 80) -> str:
    """``text`` made safe for a one-line message: non-printable characters (newlines,
    line separators, controls) escaped, and cut to ``limit`` characters."""
    out = "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)
    return out if len(out) <= limit else out[: limit - 3] + "..."


def show_value(value: Any) -> str:
    """A user's value as a case file would write it, for one-line error messages."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        if len(value) > 60:
            return printable(json.dumps(value[:57], ensure_ascii=False)[:-1] + '..."', 80) + f" ({len(value)} characters)"
        return printable(json.dumps(value, ensure_ascii=False))
    if isinstance(value, dict):
        return "a table"
    if isinstance(value, (list, tuple)):
        return f"an array of {len(value)} item{'' if len(value) == 1 else 's'}"
    if isinstance(value, int) and abs(value) >= 10**30:  # str() of a huge int is slow, or refused
        digits = int(abs(value).bit_length() * 0.30102999566398120)
        return f"an integer of {digits + (abs(value) >= 10**digits)} digits"
    return printable(repr(value), 60)


def check_grammar(text: str) -> str | None:
    """Why ``text`` is not one number followed by one unit, or None if it is.

    See the module docstring for the grammar.  The reasons are short phrases for an
    error message, e.g. ``"no arithmetic: one number and one unit"``.
    """
    if len(text) > MAX_QUANTITY_CHARS:
        return f"longer than {MAX_QUANTITY_CHARS} characters"
    odd = next((c for c in text if not (c.isascii() or c in "\u00b5\u03bc")), None)
    if odd is not None:
        return (f"character {printable(odd)!r} is not allowed: write the number in ASCII digits and "
                f"powers as ^2 (e.g. m^2)")
    if not text.isprintable():
        return "contains a control character"
    number = _NUMBER.match(text)
    if number is None or not re.search(r"[0-9]", number.group(1)):
        return "a quantity starts with its number"
    rest = text[number.end():]
    if re.match(r"\s*[,;]", rest):
        return "a decimal comma or list: write one number with a decimal point (1.5, not 1,5)"
    if "=" in rest:
        return "'=' is not part of a quantity"
    if re.match(r"[eE_.0-9]", rest):
        return "not a number (digits, one point and an exponent such as e-3; no digit separators)"
    expect_operand, last, depth, pos = True, "start", 0, 0
    while pos < len(rest):
        if not rest[pos:].strip():
            break
        token = _UNIT_TOKEN.match(rest, pos)
        if token is None:
            return "no arithmetic or trailing text: one number and one unit (e.g. 25 mm, 0.1 Pa*s, 1e-14 m^2)"
        kind, value = token.lastgroup, token.group(token.lastgroup)
        if kind == "name":
            if value not in _DIMENSIONLESS_UNITS:
                try:
                    dimensionless = UREG.get_dimensionality(value) == UREG.get_dimensionality("")
                except Exception:  # an unknown unit: pint names it below
                    dimensionless = False
                if dimensionless:
                    return f"{value!r} is a number, not a unit (no arithmetic)"
            expect_operand, last = False, "name"
        elif kind == "power":
            if last not in ("name", "close"):
                return "a power (^2) must follow a unit name"
            last = "power"
        elif kind == "op":
            if expect_operand:
                return "no arithmetic: one number and one unit (e.g. 25 mm, 0.1 Pa*s, 1e-14 m^2)"
            expect_operand, last = True, "op"
        elif kind == "open":
            if not expect_operand and last != "start":
                return "write * or / before a parenthesis"
            depth, last = depth + 1, "open"
        else:
            if expect_operand or depth == 0:
                return "unbalanced parentheses"
            depth, last = depth - 1, "close"
        pos = token.end()
    if depth or (expect_operand and last != "start"):
        return "the unit is incomplete"
    return None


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
        problem = check_grammar(value)
        if problem is not None:
            raise QuantityError(f"{expected}, got {show_value(value)} ({problem})")
        try:
            quantity = UREG.Quantity(value.strip())
        except Exception as exc:  # pint raises many kinds of parse errors
            raise QuantityError(f"{expected}, got {show_value(value)} ({printable(str(exc))})") from None
        if quantity.dimensionality != dimension.dimensionality:
            raise QuantityError(f"{expected}, got {show_value(value)}")
        try:
            si = float(quantity.to(dimension.si_unit).magnitude)
        except (ArithmeticError, ValueError):  # decimal.Overflow and the like
            si = math.inf
    else:
        try:
            si = float(value)
        except OverflowError:  # an integer beyond the float range
            si = math.inf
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
