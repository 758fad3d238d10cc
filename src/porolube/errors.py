"""Exceptions a user can see.

A :class:`UserInputError` is a mistake in a case file, CSV or flag: the CLI
prints its message as one line and exits non-zero, never a traceback.  A
:class:`ConvergenceError` is a solver that did not converge: it carries its
diagnostics, and nothing that looks like a complete result is written.  An
:class:`InputWarning` is a setting that was read but does not apply to the
configuration (a Young's modulus on a rigid pad): the run goes on without it and
the CLI prints the warning as one line.
"""
from __future__ import annotations

from typing import Any


class PorolubeError(Exception):
    """Base class of porolube's own errors."""


class UserInputError(PorolubeError, ValueError):
    """Bad user input; the message is one line naming the key, line or range."""


class InputWarning(UserWarning):
    """A setting the case gave that its configuration ignores; the message is one line naming the key."""


class ConvergenceError(PorolubeError, RuntimeError):
    """A solver failed to converge.

    Parameters
    ----------
    message : str
        What failed and why, in one line.
    diagnostics : dict, optional
        Iteration counts, residual history and whatever else helps diagnose it.
    """

    def __init__(self, message: str, diagnostics: dict[str, Any] | None = None):
        super().__init__(message)
        self.diagnostics = dict(diagnostics or {})


class NoSteadyStateError(ConvergenceError):
    """No steady state exists (load above capacity, or the film would close)."""


class RunInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM stopped a run; ``partial`` is the :class:`porolube.RunResult` computed so far.

    A KeyboardInterrupt, so code that does not know porolube still stops; the CLI writes
    ``partial`` (marked ``"status": "partial"``) and exits with 130.
    """

    def __init__(self, partial):
        super().__init__("interrupted")
        self.partial = partial


class OutputSpaceError(PorolubeError, OSError):
    """The results could not be written: the disk (or the quota) is full, or a file-size limit.

    Parameters
    ----------
    folder : path — the output folder, left as it was (its earlier files untouched)
    files : dict — name → bytes of what was to be written (so that the caller can keep them)
    reason : str — "no space left on the device", "disk quota exceeded" or "file-size limit of N bytes"
    """

    def __init__(self, folder, files: dict[str, bytes], reason: str):
        super().__init__(f"{folder}: {reason}")
        self.folder = folder
        self.files = dict(files)
        self.reason = reason

    @property
    def needed_bytes(self) -> int:
        """Bytes of all the files together."""
        return sum(len(data) for data in self.files.values())
