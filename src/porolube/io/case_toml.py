"""Writing a case as TOML: SI values with their units spelled out, reading back to an equal case.

:meth:`porolube.io.case.Case.to_toml_text` calls :func:`toml_text`.  A finite pad's
``operation.load`` is a force, so it is written in N (docs/finite-width.md).
"""
from __future__ import annotations

import json
from typing import Any

from pydantic import BaseModel

from porolube.io.units import DIMENSIONS, UnitTag, format_quantity

__all__ = ["toml_text"]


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


def toml_text(case: Any) -> str:
    """The case as a TOML file, every key written (an unset option as a comment)."""
    lines = [
        f"# porolube case {case.name!r}: SI values with units written out.",
        "# Quantities may also be written in other units, e.g. \"25 mm\", \"40 um\", \"15 MPa\".",
        f"name = {_toml_scalar(case.name)}",
    ]
    for section in type(case).model_fields:
        if section == "name":
            continue
        model = getattr(case, section)
        if section == "history" and model.kind == "none":
            continue
        lines += ["", f"[{section}]"]
        for field, info in type(model).model_fields.items():
            value = getattr(model, field)
            note = f"  # {info.description}" if info.description else ""
            finite = getattr(case.geometry, "width", None) is not None
            if section == "geometry" and field == "width" and not finite:
                continue  # a plane case's file reads as before the key existed
            if section == "operation" and field == "load" and finite:
                lines.append(f"load = {_toml_scalar(format_quantity(value, DIMENSIONS['force']))}  # the pad's total "
                             "load W (a finite pad: a force)")
            elif value is None:  # TOML has no null: an unset option is left out
                lines.append(f"# {field} not set ({info.description})")
            elif isinstance(value, tuple) and value:
                lines += [f"{field} = [{note}", *(f"  {_inline_table(item)}," for item in value), "]"]
            elif isinstance(value, tuple):
                lines.append(f"{field} = []{note}")
            else:
                lines.append(f"{field} = {_toml_value(model, field)}{note}")
    return "\n".join(lines) + "\n"
