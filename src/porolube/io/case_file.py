"""Reading a case file safely: a capped number of bytes of a regular file, then TOML.

``porolube run /dev/zero`` must not fill memory, a FIFO must not block, a file of
gigabytes must not be read, deeply nested TOML must not overflow the stack and a
UTF-8 byte-order mark is accepted (as it is in a CSV).  Every failure is one
:class:`porolube.errors.UserInputError` line naming the file.
"""
from __future__ import annotations

import os
import stat
import tomllib
from pathlib import Path
from typing import Any

from porolube.errors import UserInputError
from porolube.io.units import printable

__all__ = ["read_capped", "parse_toml"]


def read_capped(path: Path, limit: int) -> bytes:
    """At most ``limit`` bytes of a regular file (more is an error); devices, pipes and folders are refused
    before anything is read (``/dev/zero`` never fills memory, a FIFO never blocks)."""
    shown = printable(str(path), 200)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise UserInputError(f"case file not found: {shown}") from None
    except IsADirectoryError:
        raise UserInputError(f"case file is a directory: {shown}") from None
    except (OSError, ValueError) as exc:  # permissions, name too long, a NUL in the name, a loop
        reason = getattr(exc, "strerror", None) or str(exc)
        raise UserInputError(f"{shown}: cannot read: {printable(reason)}") from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise UserInputError(f"case file is a directory: {shown}")
        if not stat.S_ISREG(info.st_mode):
            raise UserInputError(f"{shown}: not a regular file (a device, pipe or socket cannot be a case file)")
        if info.st_size > limit:
            raise UserInputError(f"{shown}: {info.st_size} bytes, larger than a case file can be "
                                 f"({limit} bytes)")
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, limit + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    except OSError as exc:
        raise UserInputError(f"{shown}: cannot read: {printable(exc.strerror or str(exc))}") from None
    finally:
        os.close(fd)
    if size > limit:
        raise UserInputError(f"{shown}: larger than a case file can be ({limit} bytes)")
    return b"".join(chunks)


def parse_toml(raw: bytes, shown: str) -> dict[str, Any]:
    """TOML text (UTF-8, an optional byte-order mark) → nested dicts; every failure one line."""
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
    elif raw.startswith((b"\xff\xfe", b"\xfe\xff")):
        raise UserInputError(f"{shown}: not UTF-8 text (it is UTF-16; save it as UTF-8)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise UserInputError(f"{shown}: not UTF-8 text (byte {exc.start})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UserInputError(f"{shown}: TOML syntax error: {printable(str(exc), 200)}") from None
    except RecursionError:
        raise UserInputError(f"{shown}: TOML nested too deeply") from None
    except ValueError as exc:  # Python refuses to read an integer of more than 4300 digits
        reason = "an integer of more than 4300 digits" if "digits" in str(exc) else printable(str(exc), 200)
        raise UserInputError(f"{shown}: TOML value error: {reason}") from None
