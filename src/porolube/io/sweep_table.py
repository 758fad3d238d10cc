"""A sweep's files: the per-case record, the attempt logs and the table (CSV and Parquet).

=========================  ============================================================
file (in the sweep folder)  what it holds
=========================  ============================================================
``records.jsonl``          one JSON line per finished case, appended and fsynced the
                           moment the case finishes; the last line of a case hash wins
``attempts/<hash>.jsonl``  every attempt at one case: a ``start`` line when a worker
                           begins it, a ``finish`` line when its folder is committed
``cases/<hash16>/``        the case's run files (``porolube run``'s) and ``sweep_row.json``
``sweep.csv``              the table, one row per case of the design, header on line 1
``sweep.parquet``          the same table (pyarrow), typed columns, nulls where not computed
``sweep.json``             the design (keys, axes, frequencies) and provenance
=========================  ============================================================

A line is written with one ``write`` on a file opened for appending and then fsynced,
so a killed sweep leaves every finished case's line whole; a torn last line (a power
cut mid-write) is skipped on reading and counted.

References
----------
README, "Design sweeps" (resume: finished cases are never recomputed).
"""
from __future__ import annotations

import csv
import io
import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from porolube.io.names import name

__all__ = ["RECORDS", "ATTEMPTS", "CASES", "append_json_line", "read_records", "read_json_lines",
           "table_files", "read_table", "case_folder_name"]

RECORDS = "records.jsonl"
ATTEMPTS = "attempts"
CASES = "cases"
#: Hex digits of the case hash in a case folder's name (64 bits: no collision in any sweep).
FOLDER_DIGITS = 16


def case_folder_name(case_hash: str) -> str:
    """The case's folder under ``cases/``: the first 16 hex digits of its hash."""
    return case_hash[:FOLDER_DIGITS]


def append_json_line(path: str | os.PathLike, record: Mapping[str, Any]) -> None:
    """Append ``record`` as one JSON line to ``path`` and fsync it (the folder too, for a new file).

    A file whose last line was torn (no final newline) gets one first, so the new line is whole.
    """
    path = Path(path)
    line = (json.dumps(record, allow_nan=False, separators=(",", ":")) + "\n").encode("utf-8")
    new = not path.exists()
    if new:
        path.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
    try:
        size = os.fstat(fd).st_size
        if size:
            with open(path, "rb") as fh:
                fh.seek(size - 1)
                if fh.read(1) != b"\n":
                    line = b"\n" + line
        os.write(fd, line)
        os.fsync(fd)
    finally:
        os.close(fd)
    if new:
        _fsync_dir(path.parent)


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - not every platform opens folders
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(fd)


def read_json_lines(path: str | os.PathLike) -> tuple[list[dict], int]:
    """Every whole JSON-object line of ``path`` (none if it is missing) and the count of torn ones."""
    try:
        text = Path(path).read_text(encoding="utf-8", errors="replace")
    except FileNotFoundError:
        return [], 0
    out, torn = [], 0
    for line in text.splitlines():
        if not line.strip():
            continue
        try:
            item = json.loads(line)
        except ValueError:
            torn += 1
            continue
        if isinstance(item, dict):
            out.append(item)
        else:
            torn += 1
    return out, torn


def read_records(folder: str | os.PathLike) -> tuple[dict[str, dict], int]:
    """The sweep folder's records by case hash (the last line of each hash wins), and the torn lines."""
    lines, torn = read_json_lines(Path(folder) / RECORDS)
    out: dict[str, dict] = {}
    for item in lines:
        key = item.get("case_hash")
        if isinstance(key, str):
            out[key] = item
    return out, torn


# --------------------------------------------------------------------------- the table


def _kind(values: Sequence[Any]) -> str:
    present = [v for v in values if v is not None]
    if all(isinstance(v, bool) for v in present) and present:
        return "bool"
    if all(isinstance(v, int) and not isinstance(v, bool) for v in present) and present:
        return "int"
    if all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in present):
        return "float"
    return "string"


def _cell(value: Any, kind: str) -> Any:
    if value is None:
        return None
    if kind == "float":
        v = float(value)
        return v if math.isfinite(v) else None
    if kind == "string" and not isinstance(value, str):
        return json.dumps(value, separators=(",", ":"))
    return value


def _csv_text(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def table_files(columns: Mapping[str, Sequence[Any]]) -> dict[str, bytes]:
    """``sweep.csv`` and ``sweep.parquet`` of ``{column: values}`` (every name from :mod:`porolube.io.names`).

    Numbers are written in full (``repr``: they read back to the same double); a value not
    computed is empty in the CSV and null in Parquet.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    for key in columns:
        name(key)  # a column outside the names table is a defect
    kinds = {k: _kind(v) for k, v in columns.items()}
    cells = {k: [_cell(v, kinds[k]) for v in vals] for k, vals in columns.items()}
    types = {"bool": pa.bool_(), "int": pa.int64(), "float": pa.float64(), "string": pa.string()}
    table = pa.table({k: pa.array(v, type=types[kinds[k]]) for k, v in cells.items()})
    buf = io.BytesIO()
    pq.write_table(table, buf)
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(list(columns))
    n = len(next(iter(cells.values()))) if cells else 0
    for i in range(n):
        writer.writerow([_csv_text(cells[k][i]) for k in columns])
    return {"sweep.csv": text.getvalue().encode("utf-8"), "sweep.parquet": buf.getvalue()}


def read_table(folder: str | os.PathLike) -> dict[str, list]:
    """A sweep folder's table as ``{column: list}`` (None where not computed), from Parquet.

    Raises
    ------
    FileNotFoundError — no ``sweep.parquet`` there
    """
    import pyarrow.parquet as pq

    table = pq.read_table(Path(folder) / "sweep.parquet")
    return {k: table.column(k).to_pylist() for k in table.column_names}
