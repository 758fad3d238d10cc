"""The finite width of a pad in a case: ``geometry.width``, and the load a finite pad carries.

``geometry.width`` is a length; absent (or ``"inf"``) the pad is infinitely wide and the
model is the plane one, with ``operation.load`` per unit depth (N/m).  A finite width
makes ``operation.load`` a force, the pad's total (N): written with its unit (``"15 N"``),
or a bare number taken as newtons.  A load per unit depth on a finite pad, or a finite pad
whose load was left at the plane default, is refused naming ``operation.load``, so a plane
case given a width by ``--set geometry.width=25mm`` cannot silently read 600 N/m as 600 N.

References
----------
docs/finite-width.md; docs/case-files.md.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from pydantic_core import PydanticCustomError

from porolube.io.units import DIMENSIONS, QuantityError, show_value, to_si

__all__ = ["INFINITE_WIDTH", "infinite_to_none", "finite_load", "is_finite_width"]

#: How a case says "infinitely wide" (the plane model).
INFINITE_WIDTH = ("inf", "infinite", "infinity")


def infinite_to_none(value: Any) -> Any:
    """``"inf"`` (any case, spaces allowed) or +∞ → None (the plane model); anything else unchanged."""
    if isinstance(value, str) and value.strip().lower() in INFINITE_WIDTH:
        return None
    if isinstance(value, float) and math.isinf(value) and value > 0:
        return None
    return value


def is_finite_width(geometry: Any) -> bool:
    """Whether a raw ``[geometry]`` table gives a width that reads as a length (the field itself checks its range)."""
    if not isinstance(geometry, Mapping):
        return False
    width = infinite_to_none(geometry.get("width"))
    if width is None:
        return False
    try:
        to_si(width, DIMENSIONS["length"])
    except QuantityError:
        return False
    return True


def _error(reason: str, field: str = "operation.load") -> PydanticCustomError:
    return PydanticCustomError("range", "{reason}", {"field": field, "reason": reason})


#: The ``[history]`` loads of a finite pad, forces in N like operation.load (docs/finite-width.md, "Histories").
HISTORY_LOADS = ("load", "mean_load", "amplitude", "peak_load")


def _force(value: Any, key: str, shown: str) -> Any:
    """A finite pad's load ``value`` (a string with its unit) as newtons; a bare number is kept (newtons)."""
    if not isinstance(value, str):
        return value
    try:
        return to_si(value, DIMENSIONS["force"])
    except QuantityError:
        try:
            to_si(value, DIMENSIONS["load_per_depth"])
        except QuantityError:
            raise _error(f"expected a force (e.g. \"15 N\") on a finite pad (geometry.width = {shown}), got "
                         f"{show_value(value)}", key) from None
        raise _error(f"a finite pad (geometry.width = {shown}) carries a force in N (e.g. \"15 N\"), not a load "
                     f"per unit depth, got {show_value(value)}", key) from None


def _history_forces(history: Any, shown: str) -> Any:
    """A finite pad's ``[history]`` with its loads as newtons; a table history is refused (its CSV's
    loads are per unit depth)."""
    if not isinstance(history, Mapping):
        return history
    if history.get("kind") == "table":
        raise _error(f"a table history (t_s, load_N_per_m, speed_m_per_s) is per unit depth; a finite pad "
                     f"(geometry.width = {shown}) takes step, ramp, sine, gait or start_stop in this version",
                     "history.kind")
    return {**history, **{k: _force(history[k], f"history.{k}", shown) for k in HISTORY_LOADS if k in history}}


def finite_load(data: Any) -> Any:
    """The raw case with a finite pad's ``operation.load`` as a force in N (a Case "before" hook).

    Raises
    ------
    PydanticCustomError — naming ``operation.load``: a load per unit depth, or no load, on a finite pad
    """
    if not isinstance(data, Mapping) or not is_finite_width(data.get("geometry")):
        return data
    shown = show_value(data["geometry"]["width"])
    operation = data.get("operation")
    if not isinstance(operation, Mapping) or "load" not in operation:
        raise _error(f"a finite pad (geometry.width = {shown}) carries a force: give operation.load in N "
                     "(e.g. \"15 N\"); the default is a load per unit depth, for the plane model")
    load = operation["load"]
    if not isinstance(load, str):
        return data  # a bare number is newtons (SI), or a type error the field reports
    try:
        force = to_si(load, DIMENSIONS["force"])
    except QuantityError:
        try:
            to_si(load, DIMENSIONS["load_per_depth"])
        except QuantityError:
            raise _error(f"expected a force (e.g. \"15 N\") on a finite pad (geometry.width = {shown}), got "
                         f"{show_value(load)}") from None
        raise _error(f"a finite pad (geometry.width = {shown}) carries a force in N (e.g. \"15 N\"), not a load "
                     f"per unit depth, got {show_value(load)}") from None
    out = {**data, "operation": {**operation, "load": force}}
    if "history" in data:
        out["history"] = _history_forces(data["history"], shown)
    return out
