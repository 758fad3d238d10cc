"""Parsing of the ``porolube`` command's option values: numbers, counts, NAME=VALUE pairs, spans, the
relative accuracy, and the options of ``porolube fit`` checked together.

Each raises :class:`porolube.errors.UserInputError` with one line naming the option and the
value it could not read; the CLI turns that into exit status 2.
"""
from __future__ import annotations

from porolube.errors import UserInputError

__all__ = ["ASCII_NUMBER", "number", "count", "assignments", "span", "relative_accuracy", "fit_options",
           "material_options"]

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


def relative_accuracy(text: str) -> float:
    """``--accuracy``: "1%", "1 %", "0.5%" or a plain fraction "0.01", in (0, 50 %]."""
    import re

    from porolube.analysis.run import MAX_ACCURACY

    shown = text if len(text) <= 40 else text[:40] + "..."
    m = re.fullmatch(r"\s*(" + ASCII_NUMBER + r")\s*(%?)\s*", text, flags=re.ASCII)
    if m is None:
        raise UserInputError(f"--accuracy: expected a relative accuracy such as 1% or 0.01, got {shown!r}")
    value = float(m.group(1)) / (100.0 if m.group(2) else 1.0)
    if not (0.0 < value <= MAX_ACCURACY):
        raise UserInputError(f"--accuracy: must be above 0 and at most {100 * MAX_ACCURACY:g} % (e.g. 1% or 0.01), "
                             f"got {shown!r}")
    return value


def fit_options(model, elements, objective, fix, bounds, max_elements, time_window, robust=False, loss=None,
                 f_scale=None) -> dict:
    """The options of ``porolube fit``, checked: one line naming the option for each bad value."""
    from porolube.rheology.fitting import MODELS
    from porolube.rheology.objectives import OBJECTIVES
    from porolube.rheology.springpots import FAMILIES

    if model not in MODELS and model not in FAMILIES:
        raise UserInputError(f"--model must be one of {', '.join(MODELS)} or a family: {', '.join(FAMILIES)}; "
                             f"got {model[:40]!r}")
    n_max = count(max_elements, "--max-elements", 1, 8)
    n = "auto" if elements == "auto" else count(elements, "--elements", 1, n_max)
    if objective is not None and objective not in OBJECTIVES:
        raise UserInputError(f"--objective must be one of {', '.join(OBJECTIVES)}, got {objective[:40]!r}")
    held = {name: number(v, "--fix", f"a number for {name}") for name, v in assignments(fix, "--fix")}
    spans = {name: span(v, "--bounds", "NAME=LO:HI") for name, v in assignments(bounds, "--bounds")}
    window = None if time_window is None else span(time_window, "--time-window", "T0:T1 in seconds")
    if window is not None and window[0] is not None and window[0] < 0:
        raise UserInputError(f"--time-window: times are >= 0 s, got {time_window[:60]!r}")
    from porolube.rheology.fitting import LOSSES

    if loss is not None and loss not in LOSSES:
        raise UserInputError(f"--loss must be one of {', '.join(LOSSES)}, got {loss[:40]!r}")
    if robust and loss is not None and loss != "cauchy":
        raise UserInputError(f"--robust is --loss cauchy; it cannot go with --loss {loss[:40]}")
    scale = None if f_scale is None else number(f_scale, "--f-scale")
    if scale is not None and not scale > 0:
        raise UserInputError(f"--f-scale must be > 0, got {f_scale[:40]!r}")
    return {"model": model, "elements": n, "max_elements": n_max, "objective": objective, "fix": held,
            "bounds": spans, "time_window": window, "loss": "cauchy" if robust else (loss or "linear"),
            "f_scale": scale}


def material_options(kind, ramp, control, weights, n_files: int) -> dict:
    """The options of ``porolube fit`` for data other than one creep curve, checked."""
    from porolube.io.rheo_data import KINDS
    from porolube.io.units import DIMENSIONS, QuantityError, to_si

    if kind is not None and kind not in KINDS:
        raise UserInputError(f"--kind must be one of {', '.join(KINDS)}, got {kind[:40]!r}")
    ramps = []
    for text in ramp or []:
        if text.strip().lower() == "none":
            ramps.append(None)
            continue
        try:
            value = to_si(text, DIMENSIONS["time"]) if not text.strip().replace(".", "", 1).isdigit() else float(text)
        except QuantityError as exc:
            raise UserInputError(f"--ramp: {exc}") from None
        if not value > 0:
            raise UserInputError(f"--ramp must be a positive duration, got {text[:40]!r}")
        ramps.append(value)
    if len(ramps) > 1 and len(ramps) != n_files:
        raise UserInputError(f"--ramp: {len(ramps)} durations for {n_files} file(s); give one for all, or one per "
                             "file in order ('none' for a file without a ramp)")
    ramp_s = (ramps * n_files if len(ramps) == 1 else ramps) if ramps else [None] * n_files
    if control is not None and control not in ("stress", "strain"):
        raise UserInputError(f"--control must be stress or strain, got {control[:40]!r}")
    values = [number(w, "--weight", "a positive number") for w in (weights or [])]
    if any(not w > 0 for w in values):
        raise UserInputError("--weight: every weight must be > 0")
    if values and len(values) != n_files:
        raise UserInputError(f"--weight: {len(values)} weight(s) for {n_files} file(s); give one per file, in order")
    return {"kind": kind, "ramp_s": ramp_s, "control": control, "weights": values or None}
