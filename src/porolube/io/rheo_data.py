"""Data files of what instruments measure: creep, stress relaxation, oscillation, load histories.

The kind is found from the header (or given, ``kind=``):

==============  ===========================================================================
kind            columns (the unit suffix sets the stiffness unit of the fit)
==============  ===========================================================================
creep           ``time_s`` and a compliance (``compliance_1_per_Pa``, ``compliance_m_per_N``,
                ``compliance_m2_per_N``) or ``displacement_m`` with a load step
                (:mod:`porolube.io.creep_csv`)
relaxation      ``time_s`` and ``modulus_Pa``, ``stiffness_N_per_m`` or ``stiffness_N_per_m2``
oscillation     ``omega_rad_s`` or ``frequency_Hz``, and ``storage_Pa`` with ``loss_Pa`` (or
                ``storage_N_per_m``/``loss_N_per_m``, ``storage_N_per_m2``/``loss_N_per_m2``,
                so that a bearing run's ``spectra_direct.csv`` is read as it is)
history         ``time_s``, ``stress_Pa`` and ``strain``; one of them is controlled (the
                input), the other the response fitted
==============  ===========================================================================

A header that fits no kind, or two, is refused in one line.  Times of a relaxation and
frequencies of an oscillation may repeat (time–temperature master curves shift several
tests onto one axis) and need no order; a history's times must increase; a creep curve's
too, unless every repeat is a master curve's (then the chains' creep fitter is not used).
Every defect is a :class:`~porolube.errors.UserInputError` naming the file, line and column.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from porolube.errors import UserInputError
from porolube.io.creep_csv import COMPLIANCE_COLUMNS, CreepData, parse_creep_csv
from porolube.io.provenance import sha256_bytes
from porolube.io.table_csv import MAX_BYTES, check_magnitudes, check_times, parse_table

KINDS = ("creep", "relaxation", "oscillation", "history")
#: Stiffness unit (a names.py suffix) of each value column.
UNIT_OF = {
    "modulus_Pa": "Pa", "stiffness_N_per_m": "N_per_m", "stiffness_N_per_m2": "N_per_m2",
    "storage_Pa": "Pa", "storage_N_per_m": "N_per_m", "storage_N_per_m2": "N_per_m2",
    "compliance_1_per_Pa": "Pa", "compliance_m_per_N": "N_per_m", "compliance_m2_per_N": "N_per_m2",
    "stress_Pa": "Pa",
}
UNIT_TEXT = {"Pa": "Pa", "N_per_m": "N/m", "N_per_m2": "N/m²"}
#: Viscosity (stiffness × s) suffix of each stiffness unit.
VISCOSITY_OF = {"Pa": "Pa_s", "N_per_m": "Ns_per_m", "N_per_m2": "Ns_per_m2"}
RELAXATION_COLUMNS = ("modulus_Pa", "stiffness_N_per_m", "stiffness_N_per_m2")
STORAGE_LOSS = (("storage_Pa", "loss_Pa"), ("storage_N_per_m", "loss_N_per_m"), ("storage_N_per_m2", "loss_N_per_m2"))
FREQUENCY_COLUMNS = ("omega_rad_s", "frequency_Hz", "frequency_hz")
HISTORY_COLUMNS = ("stress_Pa", "strain")
#: The magnitudes fitted (as for creep, porolube.io.creep_csv).
VALUE_RANGE, TIME_RANGE, MAX_DECADES = (1e-60, 1e60), (1e-60, 1e60), 40.0
MIN_VALUES = 5
#: A controlled signal is piecewise linear: its second differences vanish, to this
#: fraction of its range, at all but ``CONTROL_KINKS`` of its samples.
CONTROL_REL = 1e-6
CONTROL_KINKS = 0.2


@dataclass(frozen=True, eq=False)
class MeasuredData:
    """One data file, read.

    Attributes
    ----------
    kind : str — ``creep``, ``relaxation``, ``oscillation`` or ``history``
    x : ndarray — times (s), or angular frequencies ω (rad/s) for an oscillation
    values : dict of ndarray — the columns fitted, by name (``modulus_Pa``; ``storage_Pa`` and
        ``loss_Pa``; for a history the response); the compliance of a creep curve
    columns : tuple of str — the data's columns as ``fit_curve.csv`` writes them (x first)
    unit : str — the stiffness unit suffix: ``Pa``, ``N_per_m`` or ``N_per_m2``
    source, source_sha256 : str
    ramp_s : float or None — a creep or relaxation ramp's duration (s)
    control : str or None — ``strain`` or ``stress`` (a history)
    input : ndarray or None — the controlled signal (a history)
    frequency_hz : bool — the file gave frequencies in Hz (ω = 2π f)
    creep : CreepData or None — the creep curve as :mod:`porolube.io.creep_csv` reads it
    notes : tuple of str — what was decided about the file (its kind, its controlled signal)
    """

    kind: str
    x: np.ndarray
    values: dict
    columns: tuple[str, ...]
    unit: str
    source: str = ""
    source_sha256: str = ""
    ramp_s: float | None = None
    control: str | None = None
    input: np.ndarray | None = None
    frequency_hz: bool = False
    creep: CreepData | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def n(self) -> int:
        return int(self.x.size)

    @property
    def x_column(self) -> str:
        return "omega_rad_s" if self.kind == "oscillation" else "time_s"

    @property
    def repeats(self) -> bool:
        """Some abscissa appears twice (a master curve)."""
        return bool(np.unique(self.x).size < self.x.size)


def _kinds_of(names: list[str]) -> dict[str, list[str]]:
    """The kinds a header's names fit, with the columns that make each one."""
    found: dict[str, list[str]] = {}
    has_time = "time_s" in names
    creep = [c for c in COMPLIANCE_COLUMNS if c in names] + (["displacement_m"] if "displacement_m" in names else [])
    creep += [c for c in ("C_m_per_N", "D_m") if c in names]
    if (has_time or "t_s" in names) and creep:
        found["creep"] = creep
    relax = [c for c in RELAXATION_COLUMNS if c in names]
    if has_time and relax:
        found["relaxation"] = relax
    freq = [c for c in FREQUENCY_COLUMNS if c in names]
    osc = [c for pair in STORAGE_LOSS for c in pair if c in names]
    if freq and osc:
        found["oscillation"] = freq + osc
    hist = [c for c in HISTORY_COLUMNS if c in names]
    if has_time and hist:
        found["history"] = hist
    return found


def detect_kind(header: tuple[str, ...], where: str, line: int, kind: str | None = None) -> str:
    """The data kind of a header (module docstring), or ``kind`` checked against it."""
    names = list(header)
    shown = ", ".join(h[:40] for h in header[:12])
    found = _kinds_of(names)
    if kind is not None:
        if kind not in KINDS:
            raise UserInputError(f"--kind must be one of {', '.join(KINDS)}, got {kind[:40]!r}")
        if kind not in found and kind != "creep":
            raise UserInputError(f"{where}line {line}: --kind {kind} needs {_NEEDS[kind]} (found: {shown})")
        return kind
    if not found:
        raise UserInputError(f"{where}line {line}: the header fits no data kind: creep needs time_s and a compliance "
                             "(or displacement_m), relaxation time_s and modulus_Pa, oscillation omega_rad_s and "
                             f"storage_Pa, loss_Pa, a history time_s, stress_Pa and strain (found: {shown})")
    if len(found) > 1:
        which = "; ".join(f"{k}: {', '.join(v)}" for k, v in found.items())
        raise UserInputError(f"{where}line {line}: the header fits {len(found)} data kinds ({which}): name one "
                             "with --kind")
    return next(iter(found))


_NEEDS = {
    "relaxation": "time_s and modulus_Pa, stiffness_N_per_m or stiffness_N_per_m2",
    "oscillation": "omega_rad_s (or frequency_Hz), storage_Pa and loss_Pa (or _N_per_m, _N_per_m2)",
    "history": "time_s, stress_Pa and strain",
}


def parse_data_csv(data: bytes, source: str = "", kind: str | None = None, ramp_s: float | None = None,
                   control: str | None = None, load_step: float | str | None = None,
                   sigma_column: str | None = None) -> MeasuredData:
    """Parse a data file's bytes (module docstring).

    Parameters
    ----------
    data : bytes; source : str — a name for messages and provenance
    kind : str, optional — the data kind (default: from the header)
    ramp_s : float, optional — the duration of a creep or relaxation ramp (s)
    control : str, optional — ``strain`` or ``stress``: which signal of a history is controlled
        (default: the one that is piecewise linear in time)
    load_step, sigma_column — as for :func:`porolube.io.creep_csv.parse_creep_csv`

    Raises
    ------
    UserInputError — naming the line and column of every defect
    """
    table = parse_table(data, source, "time_s,modulus_Pa")
    found = detect_kind(table.header, table.where, table.header_line, kind)
    if ramp_s is not None:
        if found not in ("creep", "relaxation"):
            raise UserInputError(f"--ramp applies to creep and relaxation data, not to {found} data")
        if not (math.isfinite(ramp_s) and ramp_s > 0):
            raise UserInputError(f"--ramp must be a positive duration, got {ramp_s!r}")
    if control is not None and found != "history":
        raise UserInputError(f"--control applies to a load history, not to {found} data")
    if found != "creep" and (load_step is not None or sigma_column is not None):
        raise UserInputError(f"--load-step and --sigma-column apply to creep data, not to {found} data")
    digest = sha256_bytes(data)
    if found == "creep":
        return _creep(data, source, ramp_s, load_step, sigma_column)
    if found == "relaxation":
        return _relaxation(table, source, digest, ramp_s)
    if found == "oscillation":
        return _oscillation(table, source, digest)
    return _history(table, source, digest, control)


def _creep(data, source, ramp_s, load_step, sigma_column) -> MeasuredData:
    curve = parse_creep_csv(data, source, load_step=load_step, sigma_column=sigma_column, repeats=True)
    notes = ()
    if np.any(np.diff(curve.time_s) == 0):
        notes = ("repeated times (a master curve): fitted by the material fitter, not the chains' creep fitter",)
    if ramp_s is not None and not ramp_s < float(curve.time_s[-1]):
        raise UserInputError(f"--ramp {ramp_s:g} s must end before the last time, {float(curve.time_s[-1]):g} s")
    unit = UNIT_OF[curve.column]
    return MeasuredData("creep", curve.time_s, {curve.column: curve.compliance}, ("time_s", curve.column), unit,
                        source, curve.source_sha256, ramp_s, creep=curve, notes=notes)


def _checked_values(v: np.ndarray, lines, name: str, where: str, unit: str, allow_zero: bool = True) -> None:
    bad = np.flatnonzero(v < 0) if allow_zero else np.flatnonzero(v <= 0)
    if bad.size:
        i = int(bad[0])
        raise UserInputError(f"{where}line {int(lines[i])}: {name} = {float(v[i])!r} is "
                             f"{'negative' if v[i] < 0 else 'zero'}; moduli are positive")
    check_magnitudes(v, lines, name, where, VALUE_RANGE, UNIT_TEXT[unit])


def _times_checked(t, lines, where, strict: bool) -> None:
    bad = np.flatnonzero(t < 0)
    if bad.size:
        raise UserInputError(f"{where}line {int(lines[bad[0]])}: time_s = {float(t[bad[0]])!r} is negative")
    steps = np.diff(t)
    wrong = np.flatnonzero(steps <= 0 if strict else steps < 0)
    if wrong.size:
        i = int(wrong[0]) + 1
        what = "duplicates" if t[i] == t[i - 1] else "is before"
        raise UserInputError(f"{where}line {int(lines[i])}: time_s = {float(t[i])!r} s {what} the time on line "
                             f"{int(lines[i - 1])}; a history's times must increase" if strict else
                             f"{where}line {int(lines[i])}: time_s = {float(t[i])!r} s is before the time on line "
                             f"{int(lines[i - 1])}; times must not decrease")
    check_times(t, lines, where, TIME_RANGE, MAX_DECADES)


def _relaxation(table, source, digest, ramp_s) -> MeasuredData:
    found = [c for c in RELAXATION_COLUMNS if c in table.header]
    if len(found) > 1:
        raise table.fail(table.header_line, f"header has more than one modulus column ({', '.join(found)})")
    column = found[0]
    values, lines = table.values(["time_s", column], MIN_VALUES)
    t, G = values["time_s"], values[column]
    _times_checked(t, lines, table.where, strict=False)
    _checked_values(G, lines, column, table.where, UNIT_OF[column])
    if np.count_nonzero(t > 0) < MIN_VALUES:
        raise table.fail(table.header_line, f"fewer than {MIN_VALUES} samples with time_s > 0")
    if ramp_s is not None and not ramp_s < float(t[-1]):
        raise UserInputError(f"--ramp {ramp_s:g} s must end before the last time, {float(t[-1]):g} s")
    return MeasuredData("relaxation", t, {column: G}, ("time_s", column), UNIT_OF[column], source, digest, ramp_s)


def _oscillation(table, source, digest) -> MeasuredData:
    header = table.header
    freq = [c for c in FREQUENCY_COLUMNS if c in header]
    if len(freq) > 1:
        raise table.fail(table.header_line, f"header has more than one frequency column ({', '.join(freq)})")
    pairs = [(s, lo) for s, lo in STORAGE_LOSS if s in header or lo in header]
    if len(pairs) > 1:
        raise table.fail(table.header_line, "header has storage or loss columns in two units "
                                            f"({', '.join(c for p in pairs for c in p if c in header)})")
    storage, loss = pairs[0]
    for have, need in ((loss, storage), (storage, loss)):
        if have in header and need not in header:
            raise table.fail(table.header_line, f"column '{have}' needs a column '{need}' beside it: an oscillation "
                                                "is fitted over storage and loss together")
    values, lines = table.values([freq[0], storage, loss], MIN_VALUES)
    w = values[freq[0]]
    hz = freq[0] != "omega_rad_s"
    bad = np.flatnonzero(w <= 0)
    if bad.size:
        i = int(bad[0])
        raise table.fail(int(lines[i]), f"{freq[0]} = {float(w[i])!r} must be > 0")
    omega = 2.0 * np.pi * w if hz else w
    check_times(1.0 / omega, lines, table.where, TIME_RANGE, MAX_DECADES, column=freq[0])
    unit = UNIT_OF[storage]
    for name in (storage, loss):
        _checked_values(values[name], lines, name, table.where, unit)
    columns = (("omega_rad_s",) + ((freq[0],) if hz else ()) + (storage, loss))
    return MeasuredData("oscillation", omega, {storage: values[storage], loss: values[loss]}, columns, unit, source,
                        digest, frequency_hz=hz)


def controlled(t: np.ndarray, u: np.ndarray) -> bool:
    """A signal that is piecewise linear in time (a ramp, a hold, steps of rate): its second
    divided differences vanish (to ``CONTROL_REL`` of its range) at all but ``CONTROL_KINKS``
    of the samples."""
    span = float(np.max(u) - np.min(u))
    if span == 0.0 or u.size < 3:
        return span == 0.0
    slopes = np.diff(u) / np.diff(t)
    change = np.abs(np.diff(slopes)) * np.diff(t)[1:]
    return bool(np.count_nonzero(change > CONTROL_REL * span) <= CONTROL_KINKS * u.size)


def _history(table, source, digest, control) -> MeasuredData:
    missing = [c for c in HISTORY_COLUMNS if c not in table.header]
    if missing:
        raise table.fail(table.header_line, f"a load history needs columns time_s, stress_Pa and strain; "
                                            f"'{missing[0]}' is missing (found: {table.shown})")
    values, lines = table.values(["time_s", "stress_Pa", "strain"], MIN_VALUES)
    t = values["time_s"]
    _times_checked(t, lines, table.where, strict=True)
    check_magnitudes(values["stress_Pa"], lines, "stress_Pa", table.where, VALUE_RANGE, "Pa")
    notes = []
    if control is None:
        stress_held, strain_held = controlled(t, values["stress_Pa"]), controlled(t, values["strain"])
        if stress_held == strain_held:
            raise table.fail(table.header_line,
                             "a load history needs one controlled signal: " + (
                                 "both stress_Pa and strain" if stress_held else "neither stress_Pa nor strain")
                             + " are piecewise linear in time; say which is controlled with --control stress|strain")
        control = "stress" if stress_held else "strain"
        notes.append(f"{'stress_Pa' if control == 'stress' else 'strain'} is piecewise linear in time: taken as "
                     "the controlled signal")
    if control not in ("stress", "strain"):
        raise UserInputError(f"--control must be stress or strain, got {control[:40]!r}")
    given = "stress_Pa" if control == "stress" else "strain"
    response = "strain" if control == "stress" else "stress_Pa"
    if np.all(values[given] == 0):
        raise table.fail(int(lines[0]), f"the controlled {given} is zero throughout: nothing was applied")
    if np.all(values[response] == 0):
        raise table.fail(int(lines[0]), f"the response {response} is zero throughout: nothing to fit")
    return MeasuredData("history", t, {response: values[response]}, ("time_s", "stress_Pa", "strain"), "Pa", source,
                        digest, control=control, input=values[given], notes=tuple(notes))


def example_data() -> MeasuredData:
    """The bundled example creep curve (porolube.rheology.examples) as a data file read."""
    from porolube.rheology.examples import example_creep

    curve = example_creep()
    return MeasuredData("creep", curve.time_s, {curve.column: curve.compliance}, ("time_s", curve.column),
                        UNIT_OF[curve.column], curve.source, curve.source_sha256, creep=curve)


def read_data_csv(path: str | os.PathLike, **options) -> MeasuredData:
    """Read a data file (at most ``MAX_BYTES``); ``options`` as for :func:`parse_data_csv`."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except OSError as exc:
        raise UserInputError(f"cannot read {path}: {exc.strerror}") from None
    if len(data) > MAX_BYTES:
        raise UserInputError(f"{path}: file exceeds the {MAX_BYTES // 2**20} MiB limit")
    return parse_data_csv(data, source=str(path), **options)
