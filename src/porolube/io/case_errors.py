"""One-line messages for case-file mistakes: a pydantic ``ValidationError`` in words.

The message names the key (``pad.prony[2].tau``), says what was wrong and what is
allowed, and suggests the nearest valid name for a misspelt one.  Every user text in
it is escaped (:func:`porolube.io.units.printable`), so it is always one line.
"""
from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from typing import Any, get_args, get_origin

from pydantic import BaseModel, ValidationError

from porolube.io.overrides import dotted, split_key
from porolube.io.units import printable, show_value

__all__ = ["one_line", "submodel"]


def submodel(annotation: Any) -> type[BaseModel] | None:
    """The pydantic section model a field annotation holds (a model, or a tuple of them), else None."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if get_origin(annotation) is tuple:
        args = [a for a in get_args(annotation) if a is not Ellipsis]
        if args and isinstance(args[0], type) and issubclass(args[0], BaseModel):
            return args[0]
    return None


def _model_at(root: type[BaseModel], loc: Sequence[str | int]) -> type[BaseModel] | None:
    """The section model a location inside a case refers to (None if it is not one)."""
    model: type[BaseModel] | None = root
    for part in loc:
        if isinstance(part, int):
            continue
        if model is None or part not in model.model_fields:
            return None
        model = submodel(model.model_fields[part].annotation)
    return model


def suggest(word: str, choices: Sequence[str]) -> str:
    """``"; did you mean 'x'?"`` for the closest of ``choices``, or ``""``."""
    close = difflib.get_close_matches(word[:100], list(choices), n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def _literals(root: type[BaseModel], loc: Sequence[str | int]) -> list[str]:
    parent = _model_at(root, loc[:-1])
    if parent is None or loc[-1] not in parent.model_fields:
        return []
    return [str(a) for a in get_args(parent.model_fields[loc[-1]].annotation)]


def _describe(root: type[BaseModel], error: Mapping[str, Any]) -> str:
    """The reason of one pydantic error, in words, with the allowed values."""
    kind, loc, value, ctx = error["type"], tuple(error["loc"]), error.get("input"), error.get("ctx") or {}
    if kind == "extra_forbidden":
        parent = _model_at(root, loc[:-1])
        valid = list(parent.model_fields) if parent else []
        what = "section" if len(loc) == 1 else "key"
        return f"unknown {what} (valid: {', '.join(valid)}){suggest(str(loc[-1]), valid)}"
    if kind == "missing":
        model = _model_at(root, loc)
        if model is not None:
            required = [n for n, f in model.model_fields.items() if f.is_required()]
            return f"required section missing (it must set {', '.join(required)})"
        return "required key missing"
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return f"expected a table, got {show_value(value)}"
    if kind == "literal_error":
        return (f"expected one of {ctx.get('expected')}, got {show_value(value)}"
                f"{suggest(str(value), _literals(root, loc))}")
    if kind.startswith("int_"):
        return f"expected an integer, got {show_value(value)}"
    if kind.startswith("bool_"):
        return f"expected true or false, got {show_value(value)}"
    if kind.startswith("string_type"):
        return f"expected a string, got {show_value(value)}"
    if kind == "string_pattern_mismatch":
        return f"expected letters, digits and _ . + - (starting with a letter or digit), got {show_value(value)}"
    if kind == "string_too_long":
        return f"must be at most {ctx.get('max_length')} characters, got {show_value(value)}"
    if kind in ("tuple_type", "list_type"):
        return f"expected an array, got {show_value(value)}"
    bounds = {"greater_than": ">", "greater_than_equal": "≥", "less_than": "<", "less_than_equal": "≤"}
    if kind in bounds:
        bound = next(iter(ctx.values()))
        return f"must be {bounds[kind]} {bound}, got {show_value(value)}"
    return printable(str(error["msg"]), 300)


def one_line(root: type[BaseModel], exc: ValidationError, set_keys: Sequence[Sequence[str | int]] = ()) -> str:
    """One line for a ValidationError of ``root``: ``key: reason (allowed range)``, first error only.

    ``set_keys`` are the key paths given with --set; an error at or under one of them
    says ``(from --set)``.
    """
    errors = exc.errors(include_url=False)
    # An unknown key is usually a misspelt known one, which then also shows up as missing.
    first = min(errors, key=lambda e: e["type"] != "extra_forbidden")
    loc = tuple(first["loc"])
    field = (first.get("ctx") or {}).get("field")
    if field:  # a cross-field check, raised on the section but about one key
        loc += tuple(split_key(field))
    key = dotted(loc) if loc else "case"
    line = f"{key}: {_describe(root, first)}"
    if any(list(loc[: len(k)]) == list(k) or list(k[: len(loc)]) == list(loc) for k in set_keys if loc):
        line += " (from --set)"
    if len(errors) > 1:
        line += f" (and {len(errors) - 1} more problem{'s' if len(errors) > 2 else ''})"
    return line
