"""Provenance records and atomic file writes.

Every output file carries the package version, the git revision, a hash of
its input and the date; every file is written to a temporary file in the same
folder and renamed into place, so a crash never leaves a half-written result.
"""
from __future__ import annotations

import datetime as _dt
import functools
import hashlib
import json
import os
import subprocess
import tempfile
from pathlib import Path
from typing import Any



def sha256_bytes(data: bytes) -> str:
    """Hex SHA-256 of ``data``."""
    return hashlib.sha256(data).hexdigest()


@functools.lru_cache(maxsize=1)
def git_revision() -> str:
    """The git revision of the source tree porolube was imported from, or ``"unknown"``."""
    here = Path(__file__).resolve().parents[1]
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=5
        )
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    rev = out.stdout.strip()
    if out.returncode != 0 or not rev:
        return "unknown"
    dirty = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=no"],
        cwd=here, capture_output=True, text=True, timeout=5,
    ).stdout.strip()
    return rev + ("-dirty" if dirty else "")


def package_version() -> str:
    """The installed porolube version ("0.0.0+unknown" when run from an uninstalled tree)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("porolube")
    except PackageNotFoundError:
        return "0.0.0+unknown"


def provenance(input_hash: str | None = None, **extra: Any) -> dict[str, Any]:
    """A provenance record for an output file.

    Parameters
    ----------
    input_hash : str, optional
        SHA-256 of the input (case file or data file) that produced the output.
    **extra
        Further items to record (for example ``input_file``).
    """
    record: dict[str, Any] = {
        "package": "porolube",
        "version": package_version(),
        "git_revision": git_revision(),
        "date_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }
    if input_hash is not None:
        record["input_sha256"] = input_hash
    record.update(extra)
    return record


def current_umask() -> int:
    """The process umask (reading it means setting it; it is set straight back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically (temporary file + rename), with the user's umask.

    ``tempfile.mkstemp`` creates its file with mode 0600 whatever the umask; the file
    gets 0666 & ~umask before it is renamed into place, as ``open(path, "w")`` would.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o666 & ~current_umask())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return path


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_json(path: str | os.PathLike, obj: Any) -> Path:
    """Write ``obj`` as indented JSON to ``path`` atomically."""
    return atomic_write_text(path, json.dumps(obj, indent=2, sort_keys=False, allow_nan=False) + "\n")


def atomic_savefig(fig: Any, path: str | os.PathLike, **kwargs: Any) -> Path:
    """Save a matplotlib figure atomically; the format comes from the suffix."""
    import io as _io

    path = Path(path)
    buf = _io.BytesIO()
    fig.savefig(buf, format=path.suffix.lstrip("."), **kwargs)
    return atomic_write_bytes(path, buf.getvalue())


def csv_text(header: list[str], columns: list[Any]) -> str:
    """CSV text of equal-length columns with the header on line 1, as other tools expect.

    Provenance is not written into CSV files (``pandas.read_csv`` and
    ``numpy.genfromtxt(..., names=True)`` would trip over a preamble); it lives in the
    run's ``result.json``.  Numbers are written with 11 significant digits.
    """
    import numpy as np

    if len(header) != len(columns):
        raise ValueError(f"csv_text: {len(header)} names for {len(columns)} columns")
    lines = [",".join(header)]
    arr = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    lines.extend(",".join(f"{v:.10e}" for v in row) for row in arr)
    return "\n".join(lines) + "\n"
