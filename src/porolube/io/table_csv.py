"""Numeric CSV tables with a header line: the reader under every data file ``porolube fit`` takes.

A file is UTF-8 text (a byte-order mark is allowed); lines end with LF, CRLF or a lone CR;
lines that are blank or start with ``#`` are skipped anywhere; the first other line is the
header, a comma-separated list of column names; every later line holds one number per
column.  :func:`parse_table` finds the header; :meth:`Table.values` parses the columns
asked for, naming the line of any field that is not a plain, finite ASCII number.  A file
larger than ``MAX_BYTES`` or with more than ``MAX_ROWS`` data rows is refused before its
numbers are parsed.  Every defect is a :class:`~porolube.errors.UserInputError` whose one
line names the file, the line and the column.
"""
from __future__ import annotations

import re
import warnings
from dataclasses import dataclass, field

import numpy as np

from porolube.errors import UserInputError

#: Largest file read (bytes) and most data rows parsed.
MAX_BYTES = 64 * 2**20
MAX_ROWS = 1_000_000
_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_NUMBERS = re.compile(rf"(?:{_NUMBER}\n)*{_NUMBER}", re.ASCII)  # ASCII digits only: no '٣'
_ONE_NUMBER = re.compile(_NUMBER, re.ASCII)
_NOT_PLAIN = re.compile(r"[^0-9eE+\-.,\n]")
_NON_FINITE = ("nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "-infinity")


@dataclass(frozen=True, eq=False)
class Table:
    """A CSV table whose header has been read and whose numbers are parsed on demand.

    Attributes
    ----------
    header : tuple of str — the column names as written
    header_line : int — the header's line number (1-based)
    body : str — the text after the header, LF line endings
    where : str — ``"<source>: "`` for messages ("" without a source)
    """

    header: tuple[str, ...]
    header_line: int
    body: str
    where: str = ""
    _parsed: dict = field(default_factory=dict, repr=False)

    @property
    def shown(self) -> str:
        """The header as a message shows it (12 names, 40 characters each)."""
        return ", ".join(h[:40] for h in self.header[:12])

    def fail(self, line: int, text: str) -> UserInputError:
        """The error ``<source>: line <line>: <text>``."""
        return UserInputError(f"{self.where}line {line}: {text}")

    def rows(self, min_rows: int) -> tuple[np.ndarray | None, list[list[str]] | None, np.ndarray]:
        """(the table as floats, or None; the split rows, or None; the data lines' numbers)."""
        if "rows" in self._parsed:
            return self._parsed["rows"]
        width = len(self.header)
        table = _plain_table(self.body, width)
        if table is not None:  # plain numbers only: parsed in one pass
            if table.shape[0] > MAX_ROWS:
                raise self.fail(self.header_line + MAX_ROWS + 1, f"more than {MAX_ROWS} data rows; thin the data first")
            lines = np.arange(self.header_line + 1, self.header_line + 1 + table.shape[0])
            out = (table, None, lines)
        else:
            rows, numbers = [], []
            for number, raw in enumerate(self.body.split("\n"), start=self.header_line + 1):
                line = raw.strip()
                if not line or line.startswith("#"):
                    continue
                rows.append(line)
                numbers.append(number)
                if len(rows) > MAX_ROWS:
                    raise self.fail(number, f"more than {MAX_ROWS} data rows; thin the data first")
            fields = [r.split(",") for r in rows]
            for f, n in zip(fields, numbers):
                if len(f) != width:
                    raise self.fail(n, f"{len(f)} fields, the header has {width}")
            out = (None, fields, np.asarray(numbers, dtype=int))
        n = out[2].size
        if n < min_rows:
            last = f" (last on line {int(out[2][-1])})" if n else ""
            raise self.fail(self.header_line, f"{n} data rows{last}, at least {min_rows} are needed")
        self._parsed["rows"] = out
        return out

    def values(self, names: list[str], min_rows: int = 1) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """The columns ``names`` (header names as written) as finite floats, and the lines' numbers.

        Raises
        ------
        UserInputError — too few rows, a row with the wrong number of fields, a field that
        is not a plain ASCII number, NaN or infinity (naming the line and the column)
        """
        table, fields, lines = self.rows(min_rows)
        out = {}
        for name in names:
            index = self.header.index(name)
            if table is not None:
                values = table[:, index]
                bad = np.flatnonzero(~np.isfinite(values))
                if bad.size:
                    raise self.fail(int(lines[bad[0]]), f"{name} = {values[bad[0]]} is not a finite number")
            else:
                values = _column_values([f[index].strip() for f in fields], lines, name, self)
            out[name] = values
        return out, lines


def decode(data: bytes, source: str = "") -> str:
    """The text of a data file, LF line endings; refuses a file over ``MAX_BYTES`` or not UTF-8."""
    where = f"{source}: " if source else ""
    if len(data) > MAX_BYTES:
        raise UserInputError(f"{where}file of {len(data)} bytes exceeds the {MAX_BYTES // 2**20} MiB limit")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{where}not a UTF-8 text file (byte {exc.start})") from None
    return text.replace("\r\n", "\n").replace("\r", "\n")  # CRLF and CR-only (old Mac) line endings


def parse_table(data: bytes, source: str = "", expected: str = "time_s,...") -> Table:
    """The header of CSV bytes and the text after it (numbers are parsed by :meth:`Table.values`).

    Parameters
    ----------
    data : bytes — the file's contents
    source : str — a name for messages
    expected : str — the header an empty file is told to have

    Raises
    ------
    UserInputError — oversized, not UTF-8, or no header line
    """
    where = f"{source}: " if source else ""
    text = decode(data, source)
    number, position = 0, 0
    while position < len(text):  # the header is the first line that is neither blank nor '#'
        end = text.find("\n", position)
        end = len(text) if end < 0 else end
        number += 1
        line = text[position:end].strip()
        position = end + 1
        if line and not line.startswith("#"):
            return Table(tuple(f.strip() for f in line.split(",")), number, text[position:], where)
    raise UserInputError(f"{where}line {number + 1}: empty file, expected a header line '{expected}'")


def _column_values(tokens: list[str], lines, column: str, table: Table) -> np.ndarray:
    """Floats of one column's tokens; a token that is not a plain ASCII number names its line."""
    joined = "\n".join(tokens)
    if not _NUMBERS.fullmatch(joined):
        for token, number in zip(tokens, lines):
            if not _ONE_NUMBER.fullmatch(token):
                if token.lower() in _NON_FINITE:
                    raise table.fail(int(number), f"{column} is {token}, not a finite number")
                shown = token if len(token) <= 40 else token[:40] + "..."
                raise table.fail(int(number), f"cannot read {shown!r} in column '{column}' as a number")
    values = np.array(tokens, dtype=float)
    bad = np.flatnonzero(~np.isfinite(values))
    if bad.size:
        raise table.fail(int(lines[bad[0]]), f"{column} = {tokens[bad[0]]} is not a finite number")
    return values


def _plain_table(body: str, width: int) -> np.ndarray | None:
    """The rows of ``body`` as an array when every line is ``width`` plain numbers, else None.

    One scan for characters a plain decimal number cannot hold (or an empty field), then
    numpy's C parser; a token it cannot read ends its parse early, so the count tells.
    Anything else goes the line-by-line way, which names the line at fault.
    """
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


def first_bad(values: np.ndarray, bad: np.ndarray, lines: np.ndarray) -> tuple[int, float] | None:
    """(line, value) of the first True in ``bad``, or None."""
    idx = np.flatnonzero(bad)
    return (int(lines[idx[0]]), float(values[idx[0]])) if idx.size else None


def check_magnitudes(values: np.ndarray, lines: np.ndarray, column: str, where: str, bounds: tuple[float, float],
                     unit: str, cause: str = "") -> None:
    """Refuse a column whose largest |value| lies outside ``bounds`` (in ``unit``), naming its line."""
    if values.size == 0:
        return
    i = int(np.argmax(np.abs(values)))
    top = abs(float(values[i]))
    if top == 0.0 or bounds[0] <= top <= bounds[1]:
        return
    raise UserInputError(f"{where}line {int(lines[i])}: {column} = {float(values[i]):.3g} is outside the "
                         f"{bounds[0]:g} ... {bounds[1]:g} {unit} the fitter handles{cause}")


def check_times(t: np.ndarray, lines: np.ndarray, where: str, bounds: tuple[float, float], max_decades: float,
                column: str = "time_s") -> None:
    """Refuse positive times outside ``bounds`` (s) or spanning more than ``max_decades``, naming the line."""
    positive = np.flatnonzero(t > 0)
    if positive.size == 0:
        return
    lo, hi = int(positive[np.argmin(t[positive])]), int(positive[np.argmax(t[positive])])
    for i in (lo, hi):
        if not bounds[0] <= t[i] <= bounds[1]:
            raise UserInputError(f"{where}line {int(lines[i])}: {column} = {float(t[i]):.3g} s is outside the "
                                 f"{bounds[0]:g} ... {bounds[1]:g} s the fitter handles")
    decades = float(np.log10(t[hi]) - np.log10(t[lo]))
    if decades > max_decades:
        raise UserInputError(f"{where}line {int(lines[hi])}: {column} spans {decades:.0f} decades "
                             f"({float(t[lo]):.3g} ... {float(t[hi]):.3g} s); the fitter handles at most "
                             f"{max_decades:g}")
