"""Output folders that hold one run: checked before computing, replaced as a whole.

A run's files are written into a staging folder inside the output folder, then moved
into place in one short commit while SIGINT and SIGTERM are held back: the files of the
previous run that porolube wrote (listed in the folder's manifest,
``.porolube-manifest.json``) are removed, the new ones renamed in, and the manifest
rewritten.  So the folder holds one complete set of files, or the earlier set
untouched, whenever the process is interrupted; files porolube did not write are never
deleted.  Every file gets the user's umask.

References
----------
Issue 10 (output folders hold one run; check output paths before computing).
"""
from __future__ import annotations

import errno
import json
import os
import shutil
import signal
import tempfile
import threading
from pathlib import Path

from porolube.errors import UserInputError
from porolube.io.provenance import atomic_write_bytes, current_umask

MANIFEST = ".porolube-manifest.json"
_STAGING_PREFIX = ".porolube-staging-"


def check_output_folder(path: str | os.PathLike, option: str = "--out") -> Path:
    """Make sure porolube can write into the folder ``path``, before anything is computed.

    Creates the folder (and its parents) if needed.

    Raises
    ------
    UserInputError — one line naming ``option``: the path is a file, lies under a file, is
        not writable, or has a name too long for the file system
    """
    out = Path(path)
    shown = str(path)
    if not shown.strip():
        raise UserInputError(f"{option}: the output folder name is empty")
    try:
        for parent in [out, *out.parents]:
            if parent.exists() and not parent.is_dir():
                where = "is a file" if parent == out else f"lies under the file {parent}"
                raise UserInputError(f"{option} {shown}: {where}, not a folder")
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".porolube-write-check-", dir=out)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        if exc.errno == errno.ENAMETOOLONG:
            raise UserInputError(f"{option}: the folder name is too long for the file system ({len(shown)} "
                                 "characters in all)") from None
        if exc.errno in (errno.EACCES, errno.EPERM, errno.EROFS):
            raise UserInputError(f"{option} {shown}: not writable ({exc.strerror})") from None
        raise UserInputError(f"{option} {shown}: cannot write there ({exc.strerror or exc})") from None
    return out


def read_manifest(folder: str | os.PathLike) -> dict:
    """The folder's manifest ({} if it has none or it is unreadable)."""
    try:
        data = json.loads((Path(folder) / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


class held_signals:
    """Hold SIGINT and SIGTERM back for a short critical section, then deliver them.

    Used as ``with held_signals(): ...``; outside the main thread it holds nothing (signals
    are delivered to the main thread only).
    """

    def __enter__(self):
        self.received: list[int] = []
        self.previous: dict[int, object] = {}
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self.previous[sig] = signal.signal(sig, lambda s, _f: self.received.append(s))
        return self

    def __exit__(self, *exc):
        for sig, handler in self.previous.items():
            signal.signal(sig, handler)
        if self.received and exc[0] is None:
            sig = self.received[0]
            handler = self.previous.get(sig)
            if callable(handler):
                handler(sig, None)
            else:
                raise KeyboardInterrupt
        return False


def commit_files(folder: str | os.PathLike, files: dict[str, bytes], kind: str = "run") -> list[Path]:
    """Replace porolube's files in ``folder`` by ``files`` (name → content), as one set.

    Parameters
    ----------
    folder : path — the output folder (created if needed)
    files : dict — file name (no directories) → bytes
    kind : str — what wrote them ("run", "fit", "sweep" …), recorded in the manifest

    Returns
    -------
    list of Path — the files now in the folder, in the order given
    """
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    for name in files:
        if not name or "/" in name or name.startswith(".") or name == MANIFEST:
            raise ValueError(f"bad output file name {name!r}")  # a defect, not user input
    remove_stale_staging(out)
    staging = Path(tempfile.mkdtemp(prefix=f"{_STAGING_PREFIX}{os.getpid()}-", dir=out))
    try:
        mode = 0o777 & ~current_umask()
        os.chmod(staging, mode)
        for name, data in files.items():
            atomic_write_bytes(staging / name, data)
        old = read_manifest(out)
        old_files = [n for n in old.get("files", []) + old.get("replacing", []) if isinstance(n, str)]
        with held_signals():
            # the manifest says a commit is under way, so a later run knows every file listed is ours
            _write_manifest(out, {"state": "committing", "kind": kind, "files": list(files),
                                  "replacing": sorted(set(old_files))})
            for name in old_files:
                target = out / name
                if name not in files and "/" not in name and target.is_file() and not target.is_symlink():
                    target.unlink()
            for name in files:
                os.replace(staging / name, out / name)
            _write_manifest(out, {"state": "complete", "kind": kind, "files": list(files)})
    finally:
        shutil.rmtree(staging, ignore_errors=True)
    return [out / name for name in files]


def _write_manifest(out: Path, record: dict) -> None:
    atomic_write_bytes(out / MANIFEST, (json.dumps(record, indent=1) + "\n").encode("utf-8"))


def remove_stale_staging(folder: str | os.PathLike) -> None:
    """Remove staging folders that killed runs left behind (they never hold a committed file).

    A staging folder is named after the process that made it; one whose process still
    runs is another run's, and is left alone.
    """
    for p in Path(folder).glob(_STAGING_PREFIX + "*"):
        try:
            pid = int(p.name[len(_STAGING_PREFIX):].split("-", 1)[0])
        except ValueError:
            continue
        if p.is_dir() and not _alive(pid):
            shutil.rmtree(p, ignore_errors=True)


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return False  # this process is between runs: its own leftovers are stale
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True

