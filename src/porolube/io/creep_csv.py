"""Creep-test CSV files: sampled compliance C(t) for fitting (SPEC §7).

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
``displacement_m``         with a load step ΔW: C = D/ΔW (SPEC §7); ``D_m`` too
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
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from porolube.errors import UserInputError
from porolube.io.provenance import sha256_bytes

TIME = "time_s"
COMPLIANCE = "compliance_m_per_N"
DISPLACEMENT = "displacement_m"
#: Compliance columns, in the order they are looked for.
COMPLIANCE_COLUMNS = ("compliance_m2_per_N", "compliance_m_per_N", "compliance_1_per_Pa")
#: Old ``porolube run`` creep.csv columns and what they are.
ALIASES = {"t_s": TIME, "D_m": DISPLACEMENT, "C_m_per_N": "compliance_m2_per_N"}
MIN_SAMPLES = 10
#: Largest file read (bytes) and most data rows parsed.
MAX_BYTES = 64 * 2**20
MAX_ROWS = 1_000_000
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_NUMBERS = re.compile(rf"(?:{_NUMBER}\n)*{_NUMBER}", re.ASCII)  # ASCII digits only: no '٣'
_ONE_NUMBER = re.compile(_NUMBER, re.ASCII)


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

    References
    ----------
    SPEC §7: C(t) = D(t)/ΔW.
    """

    time_s: np.ndarray
    compliance: np.ndarray
    column: str = COMPLIANCE
    source_sha256: str = ""
    source: str = ""
    load_step: float | None = None
    sigma: np.ndarray | None = None
    sigma_column: str | None = None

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
                         self.load_step, None if self.sigma is None else self.sigma[keep], self.sigma_column)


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


def _column_values(tokens: list[str], lines: list[int], column: str, where: str) -> np.ndarray:
    """Floats of one column's tokens; a token that is not a plain ASCII number names its line."""
    joined = "\n".join(tokens)
    if not _NUMBERS.fullmatch(joined):
        for token, number in zip(tokens, lines):
            if not _ONE_NUMBER.fullmatch(token):
                if token.lower() in ("nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "-infinity"):
                    raise UserInputError(f"{where}line {number}: {column} is {token}, not a finite number")
                shown = token if len(token) <= 40 else token[:40] + "..."
                raise UserInputError(f"{where}line {number}: cannot read {shown!r} in column '{column}' as a number")
    values = np.array(tokens, dtype=float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise UserInputError(f"{where}line {lines[bad[0]]}: {column} = {tokens[bad[0]]} is not a finite number")
    return values


def parse_creep_csv(data: bytes, source: str = "", load_step: float | str | None = None,
                    sigma_column: str | None = None) -> CreepData:
    """Parse creep-test CSV bytes (see the module docstring for the format).

    Parameters
    ----------
    data : bytes — the file's contents (UTF-8)
    source : str — a name for messages and provenance
    load_step : float or str, optional — ΔW (see :func:`parse_load_step`); required for
        ``displacement_m`` data
    sigma_column : str, optional — the column of per-sample standard deviations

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
    where = f"{source}: " if source else ""
    if len(data) > MAX_BYTES:
        raise UserInputError(f"{where}file of {len(data)} bytes exceeds the {MAX_BYTES // 2**20} MiB limit")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{where}not a UTF-8 text file (byte {exc.start})") from None
    step, step_column = (None, None) if load_step is None else (
        parse_load_step(load_step) if isinstance(load_step, str) else _numeric_step(load_step))

    text = text.replace("\r\n", "\n")
    header, header_line, number, body = None, 0, 0, ""
    position = 0
    while position < len(text):  # the header is the first line that is neither blank nor '#'
        end = text.find("\n", position)
        end = len(text) if end < 0 else end
        number += 1
        line = text[position:end].strip()
        position = end + 1
        if line and not line.startswith("#"):
            header, header_line, body = [f.strip() for f in line.split(",")], number, text[position:]
            break
    if header is None:
        raise UserInputError(f"{where}line {number + 1}: empty file, expected a header line '{TIME},{COMPLIANCE}'")
    names = [ALIASES.get(h, h) for h in header]
    shown = ", ".join(h[:40] for h in header[:12])
    if TIME not in names:
        raise UserInputError(f"{where}line {header_line}: header has no column '{TIME}' (found: {shown})")
    if step is None:
        found = [c for c in COMPLIANCE_COLUMNS if c in names]
        if not found:
            if DISPLACEMENT in names:
                raise UserInputError(f"{where}line {header_line}: column '{DISPLACEMENT}' needs --load-step "
                                     "to give compliance")
            raise UserInputError(f"{where}line {header_line}: header has no column '{COMPLIANCE}', "
                                 f"{', '.join(repr(c) for c in COMPLIANCE_COLUMNS if c != COMPLIANCE)} or "
                                 f"'{DISPLACEMENT}' (found: {shown})")
        if len(found) > 1:
            raise UserInputError(f"{where}line {header_line}: header has more than one compliance column "
                                 f"({', '.join(found)})")
        value_name, column = found[0], found[0]
    else:
        if DISPLACEMENT not in names:
            raise UserInputError(f"{where}line {header_line}: --load-step needs a column '{DISPLACEMENT}' "
                                 f"(found: {shown})")
        value_name, column = DISPLACEMENT, step_column
    if len(set(names)) != len(names):
        raise UserInputError(f"{where}line {header_line}: header names a column twice ({shown})")
    if sigma_column is not None and sigma_column not in header:
        raise UserInputError(f"--sigma-column: the header (line {header_line}) has no column "
                             f"{sigma_column[:40]!r} (found: {shown})")
    i_t, i_v = names.index(TIME), names.index(value_name)
    i_s = None if sigma_column is None else header.index(sigma_column)

    width = len(header)
    table = _plain_table(body, width)
    if table is not None:  # plain numbers only: parsed in one pass
        if table.shape[0] > MAX_ROWS:
            raise UserInputError(f"{where}line {header_line + MAX_ROWS + 1}: more than {MAX_ROWS} data rows; "
                                 "thin the data first")
        if table.shape[0] < MIN_SAMPLES:
            last = f" (last on line {header_line + table.shape[0]})" if table.shape[0] else ""
            raise UserInputError(f"{where}line {header_line}: {table.shape[0]} data rows{last}, at least "
                                 f"{MIN_SAMPLES} are needed")
        lines = np.arange(header_line + 1, header_line + 1 + table.shape[0])
        columns = {name: table[:, index] for name, index in
                   [(TIME, i_t), (header[i_v], i_v)] + ([(sigma_column, i_s)] if i_s is not None else [])}
        bad = [(name, np.flatnonzero(~np.isfinite(v))) for name, v in columns.items()]
        for name, idx in bad:
            if idx.size:
                raise UserInputError(f"{where}line {lines[idx[0]]}: {name} = {columns[name][idx[0]]} is not a "
                                     "finite number")
        return _checked(columns, lines, header, i_v, sigma_column, step, column, data, source, where)
    rows, lines = [], []
    for number, raw in enumerate(body.split("\n"), start=header_line + 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        rows.append(line)
        lines.append(number)
        if len(rows) > MAX_ROWS:
            raise UserInputError(f"{where}line {number}: more than {MAX_ROWS} data rows; thin the data first")
    fields = [r.split(",") for r in rows]
    for f, n in zip(fields, lines):
        if len(f) != width:
            raise UserInputError(f"{where}line {n}: {len(f)} fields, the header has {width}")
    if len(rows) < MIN_SAMPLES:
        last = f" (last on line {lines[-1]})" if rows else ""
        raise UserInputError(f"{where}line {header_line}: {len(rows)} data rows{last}, at least {MIN_SAMPLES} are needed")
    wanted = [(TIME, i_t), (header[i_v], i_v)] + ([(sigma_column, i_s)] if i_s is not None else [])
    columns = {}
    for name, index in wanted:
        columns[name] = _column_values([f[index].strip() for f in fields], lines, name, where)
    return _checked(columns, lines, header, i_v, sigma_column, step, column, data, source, where)


_NOT_PLAIN = re.compile(r"[^0-9eE+\-.,\n]")


def _plain_table(body: str, width: int) -> np.ndarray | None:
    """The rows of ``body`` as an array when every line is ``width`` plain numbers, else None.

    One scan for characters a plain decimal number cannot hold (or an empty field), then
    numpy's C parser; a token it cannot read ends its parse early, so the count tells.
    Anything else goes the line-by-line way, which names the line at fault.
    """
    import warnings

    body = body.rstrip("\n")
    if not body:
        return np.zeros((0, width))
    if _NOT_PLAIN.search(body) or any(s in body for s in (",,", ",\n", "\n,", "\n\n")) or body[0] == "," \
            or body[-1] == ",":
        return None
    rows = body.count("\n") + 1
    if body.count(",") != rows * (width - 1):
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        try:
            values = np.fromstring(body.replace("\n", ","), dtype=float, sep=",")
        except (DeprecationWarning, ValueError):
            return None
    if values.size != rows * width:
        return None
    return values.reshape(rows, width)


def _checked(columns: dict, lines, header, i_v, sigma_column, step, column, data, source, where) -> CreepData:
    """Signs, order and σ of the parsed columns; the compliance from a load step."""
    t, v = columns[TIME], columns[header[i_v]]
    for name, values in ((TIME, t), (header[i_v], v)):
        bad = np.flatnonzero(values < 0)
        if bad.size:
            raise UserInputError(f"{where}line {lines[bad[0]]}: {name} = {float(values[bad[0]])!r} is negative")
    steps = np.flatnonzero(np.diff(t) <= 0)
    if steps.size:
        i = int(steps[0]) + 1
        kind = "duplicates" if t[i] == t[i - 1] else "is before"
        raise UserInputError(f"{where}line {lines[i]}: time {float(t[i])!r} s {kind} the time on line {lines[i - 1]}; "
                             "times must increase")
    sigma = None
    if sigma_column is not None:
        sigma = columns[sigma_column]
        bad = np.flatnonzero(sigma <= 0)
        if bad.size:
            raise UserInputError(f"{where}line {lines[bad[0]]}: {sigma_column} = {float(sigma[bad[0]])!r} must be > 0")
    if step is not None:
        v = v / step
        sigma = None if sigma is None else sigma / step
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
