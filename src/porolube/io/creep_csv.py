"""Creep-test CSV files: sampled compliance C(t) for fitting (SPEC §7).

A file has a header line naming its columns, then one sample per line:

    # comment lines start with '#'
    time_s,compliance_m_per_N
    1.0e-07,3.1e-12
    ...

or ``time_s,displacement_m`` with the load step ΔW given separately, so that
C = D/ΔW (SPEC §7).  Extra columns are ignored.  Every defect is reported as a
:class:`~porolube.errors.UserInputError` naming the line.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from porolube.errors import UserInputError
from porolube.io.provenance import sha256_bytes

TIME = "time_s"
COMPLIANCE = "compliance_m_per_N"
DISPLACEMENT = "displacement_m"
MIN_SAMPLES = 10


@dataclass(frozen=True, eq=False)
class CreepData:
    """A sampled creep compliance.

    Attributes
    ----------
    time_s : ndarray — sample times (s), ≥ 0, strictly increasing
    compliance_m_per_N : ndarray — creep compliance C(t) (m/N), ≥ 0
    source_sha256 : str — SHA-256 of the bytes the data came from
    source : str — where they came from (a path, or a description)
    load_step_N_per_m : float or None — ΔW (N/m) used to turn displacement into
        compliance; ``None`` when the file gave compliance

    References
    ----------
    SPEC §7: C(t) = D(t)/ΔW.
    """

    time_s: np.ndarray
    compliance_m_per_N: np.ndarray
    source_sha256: str
    source: str = ""
    load_step_N_per_m: float | None = None

    def __post_init__(self) -> None:
        for name in ("time_s", "compliance_m_per_N"):
            arr = np.array(getattr(self, name), dtype=float, copy=True)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.time_s.shape != self.compliance_m_per_N.shape or self.time_s.ndim != 1:
            raise UserInputError("time_s and compliance_m_per_N must be 1-D arrays of equal length")

    def __len__(self) -> int:
        return int(self.time_s.size)


def parse_load_step(text: str | float) -> float:
    """A load step ΔW in N/m from a number (N/m) or a quantity such as ``"12 N/m"``.

    Parameters
    ----------
    text : str or float — ``"12"``, ``"12 N/m"``, ``"0.012 kN/m"`` …

    Returns
    -------
    float — ΔW (N/m), positive and finite.
    """
    from porolube.io.units import DIMENSIONS, QuantityError, to_si

    try:
        value = float(text)
    except (TypeError, ValueError):
        try:
            value = to_si(str(text), DIMENSIONS["load_per_depth"])
        except QuantityError as exc:
            raise UserInputError(f"--load-step: {exc}") from None
    if not (math.isfinite(value) and value > 0):
        raise UserInputError(f"--load-step must be positive and finite (N/m), got {text!r}")
    return value


def parse_creep_csv(data: bytes, source: str = "", load_step: float | None = None) -> CreepData:
    """Parse creep-test CSV bytes (see the module docstring for the format).

    Parameters
    ----------
    data : bytes — the file's contents (UTF-8)
    source : str — a name for messages and provenance
    load_step : float, optional — ΔW (N/m); required for ``displacement_m`` data

    Returns
    -------
    CreepData

    Raises
    ------
    UserInputError — with the line number: empty file, missing columns, unparsable,
    NaN or infinite numbers, negative or non-increasing times, negative compliance or
    displacement, displacement without a load step, fewer than 10 samples.
    """
    where = f"{source}: " if source else ""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{where}not a UTF-8 text file (byte {exc.start})") from None
    if load_step is not None and not (math.isfinite(load_step) and load_step > 0):
        raise UserInputError(f"--load-step must be positive and finite (N/m), got {load_step!r}")

    header, rows, number = None, [], 0
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split(",")]
        if header is None:
            header, header_line = fields, number
            continue
        rows.append((number, fields))
    if header is None:
        raise UserInputError(
            f"{where}line {number + 1}: empty file, expected a header line '{TIME},{COMPLIANCE}'"
        )

    if TIME not in header:
        raise UserInputError(f"{where}line {header_line}: header has no column '{TIME}' (found: {', '.join(header)})")
    if load_step is None:
        if COMPLIANCE not in header:
            if DISPLACEMENT in header:
                raise UserInputError(
                    f"{where}line {header_line}: column '{DISPLACEMENT}' needs --load-step N_PER_M to give compliance"
                )
            raise UserInputError(
                f"{where}line {header_line}: header has no column '{COMPLIANCE}' or '{DISPLACEMENT}' "
                f"(found: {', '.join(header)})"
            )
        value_column = COMPLIANCE
    else:
        if DISPLACEMENT not in header:
            raise UserInputError(
                f"{where}line {header_line}: --load-step needs a column '{DISPLACEMENT}' (found: {', '.join(header)})"
            )
        value_column = DISPLACEMENT
    i_t, i_v = header.index(TIME), header.index(value_column)

    times, values = [], []
    previous = None
    for number, fields in rows:
        if len(fields) != len(header):
            raise UserInputError(f"{where}line {number}: {len(fields)} fields, the header has {len(header)}")
        parsed = []
        for column, index in ((TIME, i_t), (value_column, i_v)):
            try:
                x = float(fields[index])
            except ValueError:
                raise UserInputError(
                    f"{where}line {number}: cannot read {fields[index]!r} in column '{column}' as a number"
                ) from None
            if not math.isfinite(x):
                raise UserInputError(f"{where}line {number}: {column} is {fields[index]}, not a finite number")
            if x < 0:
                raise UserInputError(f"{where}line {number}: {column} = {x!r} is negative")
            parsed.append(x)
        t, v = parsed
        if previous is not None and t <= previous[1]:
            kind = "duplicates" if t == previous[1] else "is before"
            raise UserInputError(
                f"{where}line {number}: time {t!r} s {kind} the time on line {previous[0]}; times must increase"
            )
        previous = (number, t)
        times.append(t)
        values.append(v)
    if len(times) < MIN_SAMPLES:
        last = f" (last on line {rows[-1][0]})" if rows else ""
        raise UserInputError(
            f"{where}line {header_line}: {len(times)} data rows{last}, at least {MIN_SAMPLES} are needed"
        )
    compliance = np.asarray(values) if load_step is None else np.asarray(values) / load_step
    return CreepData(
        time_s=np.asarray(times),
        compliance_m_per_N=compliance,
        source_sha256=sha256_bytes(data),
        source=source,
        load_step_N_per_m=None if load_step is None else float(load_step),
    )


def read_creep_csv(path: str | os.PathLike, load_step: float | None = None) -> CreepData:
    """Read a creep-test CSV file.

    Parameters
    ----------
    path : path — the file
    load_step : float, optional — ΔW (N/m) for files with ``displacement_m``

    Returns
    -------
    CreepData — with ``source_sha256`` the hash of the file's bytes.

    Raises
    ------
    UserInputError — the file cannot be read, or any defect listed in
    :func:`parse_creep_csv`.
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise UserInputError(f"cannot read {path}: {exc.strerror}") from None
    return parse_creep_csv(data, source=str(path), load_step=load_step)
