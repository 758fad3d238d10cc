"""The ``[history]`` section of a case: a prescribed load and speed history, and its table files.

``history.kind`` picks the history (docs/transient.md lists every key):

=============  =========================================================================
kind           keys
=============  =========================================================================
``none``       no history run (the default)
``step``       ``load`` and/or ``speed`` jump at ``start``; ``duration`` after it (unset:
               until the response settles)
``ramp``       the same over ``ramp_time``
``sine``       ``mean_load`` (default: operation.load), ``amplitude``, ``frequency``,
               ``cycles``, ``phase``
``gait``       the walking load scaled to ``peak_load`` and ``period``, ``cycles`` times
``start_stop`` at ``load``, the speed falls to 0 over ``ramp_time`` from ``start``, dwells
               ``dwell``; with ``restart`` it rises back and is held ``hold``
``table``      ``file``: a CSV ``t_s,load_N_per_m,speed_m_per_s``, linearly interpolated
=============  =========================================================================

Every run also takes ``contact_film`` (the minimum film at which the surfaces touch),
``time_tol``, ``steps_per_cycle``, ``max_steps`` and ``periodic_tol``.  Speeds must be ≥ 0: a
reversing slider is refused (its fixed tilt makes the film diverging; docs/transient.md).

A table file's header names its columns with a unit suffix, ``t_s`` (or ``time_s``, ``t_ms``),
``load_N_per_m`` (or ``load_kN_per_m``), ``speed_m_per_s`` (or ``speed_mm_per_s``); every
defect is a :class:`porolube.errors.UserInputError` naming the file and the line.
"""
from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, StrictBool, StrictInt, model_validator
from pydantic_core import PydanticCustomError

from porolube.errors import UserInputError
from porolube.io.units import DIMENSIONS, QuantityError, printable, quantity, to_si

__all__ = ["History", "HISTORY_KINDS", "read_history_table", "MAX_TABLE_BYTES", "MAX_TABLE_ROWS",
           "history_inapplicable"]

HISTORY_KINDS = ("none", "step", "ramp", "sine", "gait", "start_stop", "table")
#: Largest history table read (bytes) and most rows.
MAX_TABLE_BYTES = 16 * 2**20
MAX_TABLE_ROWS = 200_000
#: The keys each kind reads (besides the ones every run takes).
KIND_KEYS = {
    "step": ("load", "speed", "start", "duration"),
    "ramp": ("load", "speed", "start", "ramp_time", "duration"),
    "sine": ("mean_load", "amplitude", "frequency", "cycles", "phase", "speed"),
    "gait": ("peak_load", "period", "cycles", "speed"),
    "start_stop": ("load", "speed", "start", "ramp_time", "dwell", "restart", "hold"),
    "table": ("file",),
    "none": (),
}
COMMON_KEYS = ("kind", "contact_film", "time_tol", "steps_per_cycle", "max_steps", "periodic_tol")


def _range(field: str, reason: str) -> PydanticCustomError:
    return PydanticCustomError("range", "{reason}", {"field": field, "reason": reason})


class History(BaseModel):
    """A prescribed load and speed history (module docstring).

    Attributes
    ----------
    kind : str — one of :data:`HISTORY_KINDS`
    load : float or None — step/ramp target load, start_stop load (N/m); default operation.load
    speed : float or None — step/ramp target speed, sine/gait/start_stop speed (m/s, ≥ 0);
        default operation.speed
    start : float — when a step, ramp or stop begins (s)
    ramp_time : float or None — ramp length (s); start_stop: the deceleration (default 0, at once)
    duration : float or None — time simulated after a step or ramp (s); unset: until settled
    mean_load, amplitude : float — sine W(t) = mean_load + amplitude·sin(2πft + phase) (N/m)
    frequency : float or None — sine frequency f (Hz)
    cycles : int — sine or gait cycles
    phase : float — sine phase at t = 0 (rad)
    peak_load : float or None — gait peak (N/m); default operation.load
    period : float — gait period (s)
    dwell : float — start_stop time at rest (s)
    restart : bool — start_stop: the slider starts again after the dwell
    hold : float or None — start_stop: time held after the restart (s); default the dwell
    file : str or None — table CSV (relative to the working folder or the case file's)
    contact_film : float — minimum film at which the surfaces touch (m)
    time_tol : float or None — local error of h_o relative to min(swing, h_o); default 1e-5
        (rigid pads) or 1e-4 (flexible pads)
    steps_per_cycle : int — fewest steps per cycle of a periodic history
    max_steps : int — most time steps of the run
    periodic_tol : float — a cycle repeats when its h_o is within this × the swing of the last
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    kind: Literal["none", "step", "ramp", "sine", "gait", "start_stop", "table"] = Field(
        "none", description="none, step, ramp, sine, gait, start_stop or table")
    load: quantity("load_per_depth", ge=0, optional=True) = Field(
        None, description="step/ramp target load, start_stop load; unset = operation.load")
    speed: quantity("speed", ge=-1e3, le=1e3, optional=True) = Field(
        None, description="step/ramp target speed, sine/gait/start_stop speed (≥ 0); unset = operation.speed")
    start: quantity("time", ge=0) = Field(0.0, description="when a step, ramp or stop begins")
    ramp_time: quantity("time", ge=0, optional=True) = Field(
        None, description="ramp length; start_stop: time to stop (unset = at once)")
    duration: quantity("time", gt=0, optional=True) = Field(
        None, description="time after a step or ramp; unset = until the response settles")
    mean_load: quantity("load_per_depth", ge=0, optional=True) = Field(
        None, description="sine mean load; unset = operation.load")
    amplitude: quantity("load_per_depth", ge=0, optional=True) = Field(None, description="sine amplitude")
    frequency: quantity("frequency", gt=0, le=1e6, optional=True) = Field(None, description="sine frequency")
    cycles: StrictInt = Field(5, ge=1, le=100_000, description="sine or gait cycles")
    phase: quantity("dimensionless", ge=-1e3, le=1e3) = Field(0.0, description="sine phase at t = 0 (rad)")
    peak_load: quantity("load_per_depth", gt=0, optional=True) = Field(
        None, description="gait peak load; unset = operation.load")
    period: quantity("time", gt=0, le=1e6) = Field(1.0, description="gait period (> 0)")
    dwell: quantity("time", gt=0) = Field(600.0, description="start_stop: time at rest")
    restart: StrictBool = Field(False, description="start_stop: start again after the dwell")
    hold: quantity("time", gt=0, optional=True) = Field(
        None, description="start_stop: time held after the restart; unset = the dwell")
    file: str | None = Field(None, description="table: CSV t_s,load_N_per_m,speed_m_per_s")
    contact_film: quantity("length", gt=0) = Field(1e-7, description="minimum film at which the surfaces touch")
    time_tol: quantity("dimensionless", ge=1e-9, le=0.1, optional=True) = Field(
        None, description="local error of h_o per step; unset = 1e-5 (rigid) or 1e-4 (flexible)")
    steps_per_cycle: StrictInt = Field(64, ge=8, le=100_000, description="fewest steps per cycle (periodic)")
    max_steps: StrictInt = Field(50_000, ge=10, le=5_000_000, description="most time steps of the run")
    periodic_tol: quantity("dimensionless", gt=0, lt=1) = Field(
        1e-3, description="a cycle repeats within this × the swing of h_o")

    @model_validator(mode="after")
    def _consistent(self) -> "History":
        k = self.kind
        if self.speed is not None and self.speed < 0:
            raise _range("speed", "a reversing slider (U < 0) is not supported: the slider's fixed tilt makes its film "
                                  "diverging for U < 0, where the wedge pulls the pressure below ambient "
                                  f"(docs/transient.md); give a speed ≥ 0 m/s, got {self.speed:g} m/s")
        if k == "ramp" and self.ramp_time is None:
            raise _range("ramp_time", "must be set for kind = \"ramp\" (the time over which W and U change)")
        if k in ("step", "ramp") and self.load is None and self.speed is None:
            raise _range("load", f"kind = \"{k}\" needs history.load or history.speed (the values it goes to)")
        if k == "sine":
            if self.amplitude is None:
                raise _range("amplitude", "must be set for kind = \"sine\" (N/m)")
            if self.frequency is None:
                raise _range("frequency", "must be set for kind = \"sine\" (Hz)")
            if self.mean_load is not None and self.amplitude > self.mean_load:
                raise _range("amplitude", f"must be ≤ history.mean_load = {self.mean_load:g} N/m (the load would "
                                          f"turn negative), got {self.amplitude:g} N/m")
        if k == "table" and not self.file:
            raise _range("file", "must name a CSV for kind = \"table\" (columns t_s, load_N_per_m, speed_m_per_s)")
        if k in ("sine", "gait") and self.cycles * self.steps_per_cycle > self.max_steps:
            raise _range("cycles", f"{self.cycles} cycles at {self.steps_per_cycle} steps per cycle need at least "
                                   f"{self.cycles * self.steps_per_cycle} steps, above history.max_steps = "
                                   f"{self.max_steps}, got {self.cycles}")
        return self


def history_inapplicable(history: History) -> list[tuple[str, str]]:
    """(key, why) for each history key set away from its default that the kind does not read."""
    if history.kind == "none":
        out = [(f"history.{f}", "history.kind is \"none\"") for f in History.model_fields
               if f != "kind" and getattr(history, f) != History.model_fields[f].default]
        return out
    used = set(KIND_KEYS[history.kind]) | set(COMMON_KEYS)
    return [(f"history.{f}", f"history.kind = \"{history.kind}\" does not read it") for f in History.model_fields
            if f not in used and getattr(history, f) != History.model_fields[f].default]


# --------------------------------------------------------------------------- table files

_COLUMN = re.compile(r"^(t|time|load|speed)_([A-Za-z][A-Za-z0-9_]*)$")
_WHAT = {"t": "time", "time": "time", "load": "load_per_depth", "speed": "speed"}
_NUMBER = re.compile(r"^\s*[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?\s*$", re.ASCII)


def _unit_factor(suffix: str, dimension: str, where: str) -> float:
    unit = suffix.replace("_per_", "/").replace("_", " ")
    try:
        return to_si(f"1 {unit}", DIMENSIONS[dimension])
    except QuantityError:
        raise UserInputError(f"{where}: the column suffix {suffix!r} is not {DIMENSIONS[dimension].phrase} "
                             f"unit (e.g. {DIMENSIONS[dimension].label.replace('/', '_per_')})") from None


def read_history_table(path: str | Path) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """(t (s), W (N/m), U (m/s), the path as given) of a history table (module docstring).

    Raises
    ------
    UserInputError — a missing or oversized file, a missing column, a value that is not a
        number, unsorted or duplicate-with-equal-values times, a negative load or speed; the
        message names the file and the line
    """
    p = Path(path)
    shown = printable(str(path), 200)
    try:
        if p.stat().st_size > MAX_TABLE_BYTES:
            raise UserInputError(f"history.file {shown}: larger than {MAX_TABLE_BYTES >> 20} MiB")
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise UserInputError(f"history.file: no such file {shown}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise UserInputError(f"history.file {shown}: cannot be read ({printable(str(exc))})") from None
    lines = [(i + 1, ln) for i, ln in enumerate(text.splitlines()) if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise UserInputError(f"history.file {shown}: empty (a header t_s,load_N_per_m,speed_m_per_s, then rows)")
    head_no, head = lines[0]
    names = [c.strip() for c in head.split(",")]
    cols: dict[str, tuple[int, float]] = {}
    for j, name in enumerate(names):
        m = _COLUMN.match(name)
        if not m:
            continue
        what = _WHAT[m.group(1)]
        if what in cols:
            raise UserInputError(f"history.file {shown}, line {head_no}: two {what.replace('_', ' ')} columns")
        cols[what] = (j, _unit_factor(m.group(2), what, f"history.file {shown}, line {head_no}"))
    for what, example in (("time", "t_s"), ("load_per_depth", "load_N_per_m"), ("speed", "speed_m_per_s")):
        if what not in cols:
            raise UserInputError(f"history.file {shown}, line {head_no}: missing column {example} (the header "
                                 f"must name t_s, load_N_per_m and speed_m_per_s, got {printable(head, 120)!r})")
    rows = lines[1:]
    if len(rows) < 2:
        raise UserInputError(f"history.file {shown}: needs at least two rows of data, got {len(rows)}")
    if len(rows) > MAX_TABLE_ROWS:
        raise UserInputError(f"history.file {shown}: more than {MAX_TABLE_ROWS} rows")
    out = np.empty((len(rows), 3))
    for r, (no, ln) in enumerate(rows):
        cells = ln.split(",")
        for c, what in enumerate(("time", "load_per_depth", "speed")):
            j, factor = cols[what]
            if j >= len(cells) or not _NUMBER.match(cells[j]):
                got = cells[j].strip() if j < len(cells) else "nothing"
                raise UserInputError(f"history.file {shown}, line {no}: expected a number in column "
                                     f"{names[j]!r}, got {printable(got, 40)!r}")
            v = float(cells[j]) * factor
            if not math.isfinite(v):
                raise UserInputError(f"history.file {shown}, line {no}: {names[j]} must be finite")
            out[r, c] = v
    t, W, U = out[:, 0], out[:, 1], out[:, 2]
    for r in range(len(rows)):
        no = rows[r][0]
        if t[r] < 0:
            raise UserInputError(f"history.file {shown}, line {no}: times must be ≥ 0 s, got {t[r]:g} s")
        if W[r] < 0:
            raise UserInputError(f"history.file {shown}, line {no}: the load must be ≥ 0 N/m, got {W[r]:g} N/m")
        if U[r] < 0:
            raise UserInputError(f"history.file {shown}, line {no}: the speed must be ≥ 0 m/s (a reversing slider "
                                 f"is not supported: docs/transient.md), got {U[r]:g} m/s")
        if r and t[r] < t[r - 1]:
            raise UserInputError(f"history.file {shown}, line {no}: times must be sorted, {t[r]:g} s follows "
                                 f"{t[r - 1]:g} s")
        if r and t[r] == t[r - 1]:
            if r >= 2 and t[r - 2] == t[r]:
                raise UserInputError(f"history.file {shown}, line {no}: the time {t[r]:g} s appears three times "
                                     "(twice marks a jump)")
            if W[r] == W[r - 1] and U[r] == U[r - 1]:
                raise UserInputError(f"history.file {shown}, line {no}: duplicate time {t[r]:g} s with the same "
                                     "values (a repeated time marks a jump: give the values after it)")
    if t[-1] <= 0:
        raise UserInputError(f"history.file {shown}: the last time must be > 0 s")
    return t, W, U, str(path)
