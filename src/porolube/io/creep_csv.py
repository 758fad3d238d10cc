"""Creep-test CSV files: sampled compliance C(t) for fitting (docs/theory.md, "Creep test").

A file has a header line naming its columns, then one sample per line:

    # comment lines start with '#', anywhere
    time_s,compliance_m2_per_N
    1.0e-07,3.1e-12
    ...

Columns understood (extra columns are ignored):

=========================  ===================================================
``time_s``                 time since the load step (s); ``t_s`` is read too
``compliance_m2_per_N``    per unit depth (what ``porolube run`` writes)
``compliance_m_per_N``     a specimen or a lumped element
``compliance_1_per_Pa``    a material compliance
``displacement_m``         with a load step ΔW: C = D/ΔW (docs/theory.md, "Creep test"); ``D_m`` too
``C_m_per_N``              the old ``porolube run`` column, which held m²/N per depth
=========================  ===================================================

A load step given as a force per depth ("12 N/m", or a bare number, in N/m) gives
``compliance_m2_per_N``; as a force ("12 N") ``compliance_m_per_N``.  A column of
per-point standard deviations (in the compliance's unit, or the displacement's)
may be named with ``sigma_column``.  Every defect is a
:class:`~porolube.errors.UserInputError` naming the line; a file larger than
``MAX_BYTES`` or with more than ``MAX_ROWS`` data rows is refused before parsing.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from porolube.errors import UserInputError
from porolube.io.provenance import sha256_bytes
from porolube.io.table_csv import MAX_BYTES, MAX_ROWS, check_magnitudes, check_times, parse_table

TIME = "time_s"
COMPLIANCE = "compliance_m_per_N"
DISPLACEMENT = "displacement_m"
#: Compliance columns, in the order they are looked for.
COMPLIANCE_COLUMNS = ("compliance_m2_per_N", "compliance_m_per_N", "compliance_1_per_Pa")
#: Old ``porolube run`` creep.csv columns and what they are.
ALIASES = {"t_s": TIME, "D_m": DISPLACEMENT, "C_m_per_N": "compliance_m2_per_N"}
MIN_SAMPLES = 10
#: Magnitudes the fitter handles: the largest |value| of the fitted column within
#: ``VALUE_RANGE`` of its unit, positive times within ``TIME_RANGE`` s spanning at most
#: ``MAX_TIME_DECADES`` decades (wider ranges overflow the fit's scales; no test spans more
#: than a dozen decades).  :mod:`porolube.rheology.fitting` checks the same limits.
VALUE_RANGE = (1e-60, 1e60)
TIME_RANGE = (1e-60, 1e60)
MAX_TIME_DECADES = 40.0
#: A compliance and a displacement column in one file must agree, D = C ΔW with one ΔW, to this
#: relative tolerance (porolube run's creep.csv holds both); otherwise the file is ambiguous.
CONSISTENT_REL = 1e-6
_UNIT_TEXT = {"compliance_m2_per_N": "m²/N", "compliance_m_per_N": "m/N", "compliance_1_per_Pa": "1/Pa"}
__all__ = ["CreepData", "parse_creep_csv", "read_creep_csv", "parse_load_step", "MAX_BYTES", "MAX_ROWS"]


@dataclass(frozen=True, eq=False)
class CreepData:
    """A sampled creep compliance.

    Attributes
    ----------
    time_s : ndarray — sample times (s), ≥ 0, strictly increasing
    compliance : ndarray — creep compliance C(t), ≥ 0, in the unit of ``column``
    column : str — the compliance column (one of ``COMPLIANCE_COLUMNS``)
    source_sha256 : str — SHA-256 of the bytes the data came from
    source : str — where they came from (a path, or a description)
    load_step : float or None — ΔW used to turn displacement into compliance
        (N/m per depth for ``compliance_m2_per_N``, N for ``compliance_m_per_N``);
        ``None`` when the file gave compliance
    sigma : ndarray or None — per-sample standard deviation of C (unit of ``column``)
    sigma_column : str or None — the column it came from
    displacement_column : str or None — a displacement column beside the compliance, which
        agreed with it (D = C ΔW): ``load_step`` is then the ΔW it implies

    References
    ----------
    docs/theory.md, "Creep test": C(t) = D(t)/ΔW.
    """

    time_s: np.ndarray
    compliance: np.ndarray
    column: str = COMPLIANCE
    source_sha256: str = ""
    source: str = ""
    load_step: float | None = None
    sigma: np.ndarray | None = None
    sigma_column: str | None = None
    displacement_column: str | None = None

    def __post_init__(self) -> None:
        for name in ("time_s", "compliance", "sigma"):
            value = getattr(self, name)
            if value is None:
                continue
            arr = np.array(value, dtype=float, copy=True)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.time_s.shape != self.compliance.shape or self.time_s.ndim != 1:
            raise UserInputError("time_s and compliance must be 1-D arrays of equal length")
        if self.sigma is not None and self.sigma.shape != self.time_s.shape:
            raise UserInputError("sigma must be shaped like time_s")
        if self.column not in COMPLIANCE_COLUMNS:
            raise UserInputError(f"column must be one of {', '.join(COMPLIANCE_COLUMNS)}, got {self.column!r}")

    def __len__(self) -> int:
        return int(self.time_s.size)

    @property
    def compliance_m_per_N(self) -> np.ndarray:
        """The compliance (kept under its earlier name; its unit is that of ``column``)."""
        return self.compliance

    @property
    def load_step_N_per_m(self) -> float | None:
        """ΔW (N/m) when it was a load per unit depth, else ``None``."""
        return self.load_step if self.column == "compliance_m2_per_N" else None

    def window(self, t0: float | None, t1: float | None) -> "CreepData":
        """The samples with t0 ≤ t ≤ t1 (s); ``None`` leaves that end open."""
        keep = np.ones(self.time_s.size, dtype=bool)
        if t0 is not None:
            keep &= self.time_s >= t0
        if t1 is not None:
            keep &= self.time_s <= t1
        return CreepData(self.time_s[keep], self.compliance[keep], self.column, self.source_sha256, self.source,
                         self.load_step, None if self.sigma is None else self.sigma[keep], self.sigma_column,
                         self.displacement_column)


def parse_load_step(text: str | float) -> tuple[float, str]:
    """A load step ΔW and the compliance column it gives with ``displacement_m`` data.

    Parameters
    ----------
    text : str or float — ``"12"`` (N/m), ``"12 N/m"``, ``"0.012 kN/m"`` (per unit
        depth: ``compliance_m2_per_N``) or ``"12 N"``, ``"0.5 kN"`` (a force:
        ``compliance_m_per_N``)

    Returns
    -------
    (value, column) — ΔW in N/m or N, positive and finite; the compliance column.
    """
    from porolube.io.units import DIMENSIONS, Dimension, QuantityError, to_si

    force = Dimension("force", "a force", "N", "N", "12 N")
    try:
        value, column = float(text), "compliance_m2_per_N"
    except (TypeError, ValueError):
        value = None
        for dimension, column in ((DIMENSIONS["load_per_depth"], "compliance_m2_per_N"),
                                  (force, "compliance_m_per_N")):
            try:
                value = to_si(str(text), dimension)
                break
            except QuantityError:
                continue
        if value is None:
            raise UserInputError(f"--load-step: expected a load per depth (e.g. \"12 N/m\") or a force "
                                 f"(e.g. \"12 N\"), got {str(text)[:80]!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise UserInputError(f"--load-step must be positive and finite, got {str(text)[:80]!r}")
    return value, column


def parse_creep_csv(data: bytes, source: str = "", load_step: float | str | None = None,
                    sigma_column: str | None = None, repeats: bool = False) -> CreepData:
    """Parse creep-test CSV bytes (see the module docstring for the format).

    Parameters
    ----------
    data : bytes — the file's contents (UTF-8)
    source : str — a name for messages and provenance
    load_step : float or str, optional — ΔW (see :func:`parse_load_step`); required for
        ``displacement_m`` data
    sigma_column : str, optional — the column of per-sample standard deviations
    repeats : bool — accept a time equal to the one before (a master curve), not one before it

    Returns
    -------
    CreepData

    Raises
    ------
    UserInputError — with the line number: empty or oversized file, missing columns,
    unparsable, NaN or infinite numbers, negative or non-increasing times, negative
    compliance or displacement, non-positive sigma, displacement without a load step,
    fewer than 10 samples.
    """
    step, step_column = (None, None) if load_step is None else (
        parse_load_step(load_step) if isinstance(load_step, str) else _numeric_step(load_step))
    table = parse_table(data, source, f"{TIME},{COMPLIANCE}")
    where, header, header_line, shown = table.where, table.header, table.header_line, table.shown
    names = [ALIASES.get(h, h) for h in header]
    if TIME not in names:
        raise table.fail(header_line, f"header has no column '{TIME}' (found: {shown})")
    found = [c for c in COMPLIANCE_COLUMNS if c in names]
    if step is None:
        if not found:
            if DISPLACEMENT in names:
                raise table.fail(header_line, f"column '{DISPLACEMENT}' needs --load-step to give compliance")
            raise table.fail(header_line, f"header has no column '{COMPLIANCE}', "
                                          f"{', '.join(repr(c) for c in COMPLIANCE_COLUMNS if c != COMPLIANCE)} or "
                                          f"'{DISPLACEMENT}' (found: {shown})")
        if len(found) > 1:
            raise table.fail(header_line, f"header has more than one compliance column ({', '.join(found)})")
        value_name, column = found[0], found[0]
    else:
        if DISPLACEMENT not in names:
            raise table.fail(header_line, f"--load-step needs a column '{DISPLACEMENT}' (found: {shown})")
        value_name, column = DISPLACEMENT, step_column
    if len(set(names)) != len(names):
        raise table.fail(header_line, f"header names a column twice ({shown})")
    if sigma_column is not None and sigma_column not in header:
        raise UserInputError(f"--sigma-column: the header (line {header_line}) has no column "
                             f"{sigma_column[:40]!r} (found: {shown})")
    as_written = {n: h for n, h in zip(names, header)}
    wanted = [as_written[TIME], as_written[value_name]] + ([sigma_column] if sigma_column is not None else [])
    # a compliance and a displacement column: the other one must agree with the one fitted
    also = (as_written.get(DISPLACEMENT) if DISPLACEMENT in names else None) if step is None else (
        as_written[found[0]] if found else None)
    values, lines = table.values(wanted + ([also] if also else []), MIN_SAMPLES)
    columns = {TIME: values[wanted[0]], header[names.index(value_name)]: values[wanted[1]]}
    if sigma_column is not None:
        columns[sigma_column] = values[sigma_column]
    i_v = names.index(value_name)
    record = _checked(columns, lines, header, i_v, sigma_column, step, column, data, source, where, repeats)
    if also is not None and step is None:
        record = _with_consistent_displacement(record, values[also], lines, header[i_v], where)
    elif also is not None:
        _consistent(values[also], record.compliance, 1.0, lines, also, f"{DISPLACEMENT} / --load-step", where)
    return record


def _with_consistent_displacement(record: "CreepData", D: np.ndarray, lines, column: str, where: str) -> "CreepData":
    """A compliance with a displacement column beside it: D = C ΔW with one ΔW (porolube run's
    creep.csv), or the file is refused as ambiguous."""
    C = record.compliance
    both = (C > 0) & (D > 0)
    if not np.any(both):
        raise UserInputError(f"{where}line {int(lines[0])}: {column} and {DISPLACEMENT} cannot be compared (no "
                             "positive pair): which to fit is ambiguous; drop one column")
    step = float(np.median(D[both] / C[both]))
    _consistent(D, C, step, lines, column, DISPLACEMENT, where)
    return CreepData(record.time_s, C, record.column, record.source_sha256, record.source, step, record.sigma,
                     record.sigma_column, displacement_column=DISPLACEMENT)


def _consistent(D: np.ndarray, C: np.ndarray, step: float, lines, column: str, other: str, where: str) -> None:
    """Refuse D ≠ step·C (beyond ``CONSISTENT_REL``), naming the first line where they differ."""
    misfit = np.abs(D - step * C) > CONSISTENT_REL * np.maximum(np.abs(D), np.abs(step * C)) + 1e-300
    if np.any(misfit):
        i = int(np.flatnonzero(misfit)[0])
        ratio = D[i] / C[i] if C[i] else float("inf")
        raise UserInputError(f"{where}line {int(lines[i])}: {column} and {other} disagree ({other}/{column} is "
                             f"{ratio:.6g} there, {step:.6g} elsewhere): which to fit is ambiguous; drop one column")


def _checked(columns: dict, lines, header, i_v, sigma_column, step, column, data, source, where,
             repeats: bool = False) -> CreepData:
    """Signs, order, magnitudes and σ of the parsed columns; the compliance from a load step."""
    t, v = columns[TIME], columns[header[i_v]]
    for name, values in ((TIME, t), (header[i_v], v)):
        bad = np.flatnonzero(values < 0)
        if bad.size:
            raise UserInputError(f"{where}line {lines[bad[0]]}: {name} = {float(values[bad[0]])!r} is negative")
    steps = np.flatnonzero(np.diff(t) < 0 if repeats else np.diff(t) <= 0)
    if steps.size:
        i = int(steps[0]) + 1
        kind = "duplicates" if t[i] == t[i - 1] else "is before"
        raise UserInputError(f"{where}line {lines[i]}: time {float(t[i])!r} s {kind} the time on line {lines[i - 1]}; "
                             "times must increase")
    check_times(t, lines, where, TIME_RANGE, MAX_TIME_DECADES)
    sigma = None
    if sigma_column is not None:
        sigma = columns[sigma_column]
        bad = np.flatnonzero(sigma <= 0)
        if bad.size:
            raise UserInputError(f"{where}line {lines[bad[0]]}: {sigma_column} = {float(sigma[bad[0]])!r} must be > 0")
    unit = _UNIT_TEXT[column]
    if step is not None:
        check_magnitudes(v / step, lines, f"{header[i_v]} / --load-step", where, VALUE_RANGE, unit,
                         f" (check --load-step {step:g})")
        v = v / step
        sigma = None if sigma is None else sigma / step
    else:
        check_magnitudes(v, lines, header[i_v], where, VALUE_RANGE, unit)
    return CreepData(t, v, column, sha256_bytes(data), source, step, sigma, sigma_column)


def _numeric_step(value: float) -> tuple[float, str]:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
        raise UserInputError(f"--load-step must be positive and finite (N/m), got {value!r}")
    return float(value), "compliance_m2_per_N"


def read_creep_csv(path: str | os.PathLike, load_step: float | str | None = None,
                   sigma_column: str | None = None) -> CreepData:
    """Read a creep-test CSV file (at most ``MAX_BYTES``).

    Parameters
    ----------
    path : path — the file
    load_step : float or str, optional — ΔW for files with ``displacement_m``
    sigma_column : str, optional — the column of per-sample standard deviations

    Returns
    -------
    CreepData — with ``source_sha256`` the hash of the file's bytes.

    Raises
    ------
    UserInputError — the file cannot be read or is too large, or any defect listed in
    :func:`parse_creep_csv`.
    """
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            data = fh.read(MAX_BYTES + 1)
    except OSError as exc:
        raise UserInputError(f"cannot read {path}: {exc.strerror}") from None
    if len(data) > MAX_BYTES:
        raise UserInputError(f"{path}: file exceeds the {MAX_BYTES // 2**20} MiB limit")
    return parse_creep_csv(data, source=str(path), load_step=load_step, sigma_column=sigma_column)
