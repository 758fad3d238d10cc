"""The explorer's exports: the current design as a case file, the shown curves as CSV.

The only files the explorer writes.  An export is three files with one stem, written
atomically (with the user's umask) into the export folder given on the command line
(``porolube explore --export-dir DIR``; the page cannot choose another):

* ``<stem>.toml`` — the design's case (:meth:`porolube.io.case.Case.to_toml_text`):
  ``porolube run <stem>.toml`` runs it unchanged, at the design's mesh level;
* ``<stem>_curves.csv`` — every curve shown, one row per frequency: the columns
  ``curve, frequency_hz, omega_rad_s, storage_N_per_m2, loss_N_per_m2, damping_Ns_per_m2,
  loss_factor`` (header on line 1, names from :mod:`porolube.io.names`), ``curve`` the
  curve's label as the page shows it;
* ``<stem>_profiles.csv`` — the design's film profiles ``x_m, h_m, P_Pa``.

An export never replaces an earlier one: the stem is ``explore-001``, ``explore-002``, …,
the first number not yet used in the folder.

References
----------
docs/explore.md (export; the app writes no files except the exports).
"""
from __future__ import annotations

import csv
import io
import re
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from porolube.errors import UserInputError
from porolube.io.names import columns

__all__ = ["CURVE_COLUMNS", "PROFILE_COLUMNS", "check_export_folder", "export_files", "next_stem",
           "write_export", "curves_csv", "profiles_csv"]

#: Columns of ``<stem>_curves.csv``.
CURVE_COLUMNS = ("curve", "frequency_hz", "omega_rad_s", "storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2",
                 "loss_factor")
#: Columns of ``<stem>_profiles.csv``.
PROFILE_COLUMNS = ("x_m", "h_m", "P_Pa")

_STEM = re.compile(r"^explore-(\d{3,})\.toml$")


def check_export_folder(path: str | Path, option: str = "--export-dir") -> Path:
    """Refuse an export folder that cannot be one, without creating anything.

    Raises
    ------
    UserInputError — one line naming ``option``: the name is empty, or it or a parent is a file
    """
    shown = str(path)
    if not shown.strip():
        raise UserInputError(f"{option}: the folder name is empty")
    folder = Path(path)
    for parent in [folder, *folder.parents]:
        if parent.exists() and not parent.is_dir():
            where = "is a file" if parent == folder else f"lies under the file {parent}"
            raise UserInputError(f"{option} {shown}: {where}, not a folder")
    return folder


def _number(value: float) -> str:
    return f"{value:.10e}"


def curves_csv(curves: Sequence) -> bytes:
    """``<stem>_curves.csv``: each :class:`porolube.explore.update.Curves`, one row per frequency."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns(*CURVE_COLUMNS))
    for c in curves:
        table = c.table()
        for row in zip(*(np.asarray(table[k], dtype=float) for k in CURVE_COLUMNS[1:])):
            writer.writerow([c.label, *(_number(v) for v in row)])
    return buffer.getvalue().encode("utf-8")


def profiles_csv(steady) -> bytes:
    """``<stem>_profiles.csv``: x (m), h (m), P (Pa) at the film nodes of a steady state."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(columns(*PROFILE_COLUMNS))
    for row in zip(steady.x, steady.h, steady.P):
        writer.writerow([_number(float(v)) for v in row])
    return buffer.getvalue().encode("utf-8")


def export_files(stem: str, case, curves: Sequence, steady=None) -> dict[str, bytes]:
    """The files of one export, name → bytes.

    Parameters
    ----------
    stem : str — file stem, also the case name (letters, digits, ``_ . + -``)
    case : Case — the design's case (its name is replaced by ``stem``)
    curves : sequence of Curves — the curves shown (current design, pins, overlays)
    steady : SteadyResult, optional — the design's steady state (for the profiles)
    """
    named = case.model_copy(update={"name": stem})
    files = {f"{stem}.toml": named.to_toml_text().encode("utf-8")}
    if curves:
        files[f"{stem}_curves.csv"] = curves_csv(curves)
    if steady is not None:
        files[f"{stem}_profiles.csv"] = profiles_csv(steady)
    return files


def next_stem(folder: Path) -> str:
    """``explore-NNN`` with the first number not yet used by a case file in ``folder``."""
    used = [int(m.group(1)) for p in (folder.iterdir() if folder.is_dir() else ()) if (m := _STEM.match(p.name))]
    return f"explore-{max(used, default=0) + 1:03d}"


def write_export(folder: str | Path, case, curves: Sequence, steady=None) -> list[Path]:
    """Write one export into ``folder`` (created if needed); the paths written.

    Raises
    ------
    UserInputError — the folder cannot be written (one line)
    """
    from porolube.io.provenance import atomic_write_bytes

    folder = check_export_folder(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        files = export_files(next_stem(folder), case, curves, steady)
        return [atomic_write_bytes(folder / name, data) for name, data in files.items()]
    except OSError as exc:
        raise UserInputError(f"export to {folder}: {exc.strerror or exc}") from None
