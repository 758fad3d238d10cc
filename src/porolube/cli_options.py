"""Parsing of the ``porolube`` command's option values: numbers, counts, NAME=VALUE pairs, spans.

Each raises :class:`porolube.errors.UserInputError` with one line naming the option and the
value it could not read; the CLI turns that into exit status 2.
"""
from __future__ import annotations

from porolube.errors import UserInputError

__all__ = ["ASCII_NUMBER", "number", "count", "assignments", "span"]

ASCII_NUMBER = r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"


def number(text: str, option: str, what: str = "a number") -> float:
    """A finite float written in plain ASCII (no '1,5', '1_0', '٣' or arithmetic)."""
    import math
    import re

    shown = text if len(text) <= 40 else text[:40] + "..."
    if not re.fullmatch(ASCII_NUMBER, text.strip(), flags=re.ASCII):
        raise UserInputError(f"{option}: expected {what}, got {shown!r}")
    value = float(text)
    if not math.isfinite(value):
        raise UserInputError(f"{option}: expected a finite number, got {shown!r}")
    return value


def count(text: str, option: str, lo: int, hi: int) -> int:
    if not (text.isascii() and text.isdigit()) or not lo <= int(text) <= hi:
        raise UserInputError(f"{option} must be an integer {lo}-{hi} (ASCII digits), got {text[:40]!r}")
    return int(text)


def assignments(items: list[str], option: str, sep: str = "=") -> list[tuple[str, str]]:
    from porolube.rheology.parameters import parse_name
    from porolube.rheology.springpots import FAMILIES

    family_names = {p for f in FAMILIES.values() for p in f.parameters}
    out = []
    for item in items or []:
        name, eq, value = item.partition(sep)
        if not eq or not name.strip() or not value.strip():
            raise UserInputError(f"{option}: expected NAME{sep}VALUE, got {item[:60]!r}")
        name = name.strip()
        try:
            parse_name(name)
        except UserInputError as exc:
            if name not in family_names:  # a spring-pot family's parameter (G, V, alpha, eta, …) is one too
                raise UserInputError(f"{option}: {exc}; or a model's: {', '.join(sorted(family_names))}") from None
        if name in dict(out):
            raise UserInputError(f"{option}: {name} given twice")
        out.append((name, value.strip()))
    return out


def span(text: str, option: str, what: str) -> tuple[float | None, float | None]:
    lo, colon, hi = text.partition(":")
    if not colon:
        raise UserInputError(f"{option}: expected {what}, got {text[:60]!r}")
    values = [None if not v.strip() else number(v, option) for v in (lo, hi)]
    if values == [None, None]:
        raise UserInputError(f"{option}: expected {what}, got {text[:60]!r}")
    if None not in values and not values[0] < values[1]:
        raise UserInputError(f"{option}: the lower end must be below the upper, got {text[:60]!r}")
    return values[0], values[1]
