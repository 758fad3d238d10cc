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
docs/errors.md, "Output folders" (output folders hold one run; check output paths before computing).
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

from porolube.errors import OutputSpaceError, UserInputError
from porolube.io.provenance import atomic_write_bytes, current_umask

MANIFEST = ".porolube-manifest.json"
_STAGING_PREFIX = ".porolube-staging-"
#: What porolube leaves in a folder besides a committed set: its dot-files and an internal error's log.
PRIVATE_PREFIX = ".porolube-"
#: Entries a command of each kind leaves before its first commit (a sweep stopped early, a study's cases).
EARLY_ENTRIES = {"sweep": {"records.jsonl", "attempts", "cases", "figures"}, "reproduce": {"cases"}}
#: The folders this process created (deepest last), removed again if they are still empty at its end.
CREATED: list[Path] = []
#: errno values that mean "no room": the file system or the quota is full, or a file-size limit.
NO_SPACE = {errno.ENOSPC: "no space left on the device", errno.EDQUOT: "disk quota exceeded",
            errno.EFBIG: "a file-size limit"}


def check_output_folder(path: str | os.PathLike, option: str = "--out", *, kind: str | None = None,
                        force: bool = False, warn=None) -> Path:
    """Make sure porolube can write into the folder ``path``, before anything is computed.

    Creates the folder (and its parents) if needed; they are listed in :data:`CREATED`, so
    that a command that ends without writing can remove them again (:func:`remove_unused`).
    With ``kind`` (the command: "run", "fit", "reproduce", "sweep"), the folder must be new,
    empty, or hold porolube's files of that same kind (see :func:`claim`).

    Raises
    ------
    UserInputError — one line naming ``option``: the path is a file, lies under a file, is
        not writable, has a name too long for the file system or a line break in it, or
        (with ``kind``) holds another command's files or files porolube did not write
    """
    out = Path(path)
    shown = str(path)
    if not shown.strip():
        raise UserInputError(f"{option}: the output folder name is empty")
    if not shown.isprintable():  # as output.directory: a line break would split every message naming it
        raise UserInputError(f"{option}: a folder name cannot hold a line break or control character, got "
                             f"{shown[:60]!r}")
    try:
        for parent in [out, *out.parents]:
            if parent.exists() and not parent.is_dir():
                where = "is a file" if parent == out else f"lies under the file {parent}"
                raise UserInputError(f"{option} {shown}: {where}, not a folder")
        missing = [p for p in [out, *out.parents] if not p.exists()]
        out.mkdir(parents=True, exist_ok=True)
        CREATED.extend(reversed(missing))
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
    if kind is not None:
        claim(out, kind, option=option, force=force, warn=warn)
    return out


def _listed(names, n: int = 4) -> str:
    names = sorted(names)
    return ", ".join(names[:n]) + (f" and {len(names) - n} more" if len(names) > n else "")


def foreign_entries(folder: str | os.PathLike, kind: str | None = None) -> list[str]:
    """The entries of ``folder`` that porolube did not write: neither in its manifest, nor its own
    dot-files, nor an ``error.log``, nor what a command of ``kind`` leaves before its first commit."""
    out = Path(folder)
    manifest = read_manifest(out)
    ours = set(manifest.get("files", [])) | set(manifest.get("replacing", [])) | {"error.log"}
    ours |= EARLY_ENTRIES.get(kind or manifest.get("kind"), set())
    try:
        names = [p.name for p in out.iterdir()]
    except OSError:
        return []
    return sorted(n for n in names if n not in ours and not n.startswith(PRIVATE_PREFIX))


def claim(folder: str | os.PathLike, kind: str, *, option: str = "--out", force: bool = False, warn=None) -> None:
    """Check that a command of ``kind`` may write into ``folder``, before it computes anything.

    * a folder holding another command's set (its manifest's kind differs: ``porolube fit``
      into a run's folder) is refused, unless ``force``;
    * a non-empty folder that porolube did not make (no manifest, entries of its own) is
      refused, unless ``force`` (``--out /`` as root would write into ``/``);
    * files porolube did not write beside its own set are named in a warning: they are left
      as they are.

    Raises
    ------
    UserInputError — one line naming ``option``, the folder and what is in it
    """
    out = Path(folder)
    manifest = read_manifest(out)
    foreign = foreign_entries(out, kind)
    earlier = manifest.get("kind")
    if earlier is not None and earlier != kind and not force:
        listed = _listed(manifest.get("files", [])) or "its manifest"
        raise UserInputError(f"{option} {out}: holds the files of porolube {earlier} ({listed}); porolube {kind} "
                             "would replace them: choose another folder, or give --force to replace them")
    if not manifest and foreign and not force:
        raise UserInputError(f"{option} {out}: the folder is not empty and porolube did not make it ({len(foreign)} "
                             f"entries: {_listed(foreign)}): choose a new or empty folder, or give --force to write "
                             "beside them")
    if foreign and warn is not None:
        warn(f"warning: {option} {out}: also holds {len(foreign)} entries porolube did not write ({_listed(foreign)}); "
             "they are left as they are")


def remove_unused() -> None:
    """Remove the folders :func:`check_output_folder` created in this process that are still empty."""
    while CREATED:
        path = CREATED.pop()
        try:
            path.rmdir()  # only an empty folder
        except OSError:
            pass


class folder_lock:
    """An exclusive lock on an output folder for one command, so two never write one folder at once.

    ``with folder_lock(path, option): ...``; a second command gets a one-line refusal.  The lock
    is ``flock`` on the folder itself (no lock file is left in it) and goes with the process.
    Where the system has no ``flock`` it does nothing.

    Raises
    ------
    UserInputError — another porolube command holds the folder
    """

    def __init__(self, folder: str | os.PathLike, option: str = "--out"):
        self.folder, self.option, self.fd = Path(folder), option, None

    def __enter__(self):
        try:
            import fcntl
        except ImportError:  # pragma: no cover - not POSIX
            return self
        self.fd = os.open(self.folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(self.fd)
            self.fd = None
            raise UserInputError(f"{self.option} {self.folder}: another porolube command is writing there; wait for "
                                 "it to finish or choose another folder") from None
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None
        return False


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
    try:
        staging = Path(tempfile.mkdtemp(prefix=f"{_STAGING_PREFIX}{os.getpid()}-", dir=out))
    except OSError as exc:
        if exc.errno not in NO_SPACE:
            raise
        raise OutputSpaceError(out, files, _no_space_reason(exc.errno, files)) from None
    try:
        mode = 0o777 & ~current_umask()
        os.chmod(staging, mode)
        try:
            for name, data in files.items():
                atomic_write_bytes(staging / name, data)
        except OSError as exc:
            if exc.errno not in NO_SPACE:
                raise
            raise OutputSpaceError(out, files, _no_space_reason(exc.errno, files)) from None
        old = read_manifest(out)
        old_files = [n for n in old.get("files", []) + old.get("replacing", []) if isinstance(n, str)]
        with held_signals():
            # the manifest says a commit is under way, so a later run knows every file listed is ours
            try:
                _write_manifest(out, {"state": "committing", "kind": kind, "files": list(files),
                                      "replacing": sorted(set(old_files))})
            except OSError as exc:  # nothing has changed in the folder yet
                if exc.errno not in NO_SPACE:
                    raise
                raise OutputSpaceError(out, files, _no_space_reason(exc.errno, files)) from None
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


def _no_space_reason(code: int, files: dict[str, bytes]) -> str:
    if code != errno.EFBIG:
        return NO_SPACE[code]
    try:
        import resource

        limit = resource.getrlimit(resource.RLIMIT_FSIZE)[0]
    except (ImportError, OSError, ValueError):  # pragma: no cover - not POSIX
        limit = -1
    largest = max(files.items(), key=lambda item: len(item[1]))
    shown = f"of {limit} bytes" if limit >= 0 else ""
    return f"a file-size limit {shown} (ulimit -f; {largest[0]} needs {len(largest[1])} bytes)".replace("  ", " ")


def save_elsewhere(files: dict[str, bytes], label: str = "run") -> tuple[Path | None, list[str]]:
    """Write ``files`` into a new folder under the temporary folder, each file that fits.

    For results that could not be written where asked (:class:`OutputSpaceError`): what was
    computed is kept where there is room.

    Returns
    -------
    (folder or None, names written) — None when not even the folder could be made
    """
    try:
        folder = Path(tempfile.mkdtemp(prefix=f"porolube-unsaved-{label}-"))
    except OSError:
        return None, []
    written = []
    for name, data in files.items():
        try:
            atomic_write_bytes(folder / name, data)
            written.append(name)
        except OSError:
            continue
    if not written:
        shutil.rmtree(folder, ignore_errors=True)
        return None, []
    return folder, written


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

