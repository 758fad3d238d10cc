"""Figure files drawn on two cores: a forked process renders part of them.

Drawing a figure is pure Python in matplotlib, one core's work; a run's figures are
independent of one another.  :func:`drawn_on_two_cores` splits them in two parts of about
equal cost, forks a process that renders one part and sends the bytes back through a
pipe, renders the other part itself, and returns all the files.  The forked process
shares everything already computed and imported (nothing is pickled but its files).

It is careful not to leave anything behind, whatever happens:

* the forked process ignores SIGINT (a terminal's Ctrl-C reaches the whole process
  group: this process handles it), dies at SIGTERM, and is killed by the kernel when this
  process dies (``PR_SET_PDEATHSIG``, Linux); it never returns into the caller's code
  (``os._exit`` whatever happens) and never touches a file;
* this process kills and reaps it on any exception, an interrupt included, before the
  exception goes on; a forked process that fails, dies or takes far longer than expected
  costs only time: its part is rendered here.

Only a single-threaded process on Linux with two usable cores forks (:func:`can_fork`):
forking a process that runs other threads (a notebook kernel, a Dask worker) could copy a
lock another thread holds.  Anywhere else the figures are rendered in this process.
"""
from __future__ import annotations

import itertools
import os
import pickle
import select
import signal
import sys
import threading
import time
import warnings
from typing import Callable

_SIGNALS = {signal.SIGINT, signal.SIGTERM}

#: The forked process's part must arrive within this many times this process's own
#: rendering time (and at least :data:`MIN_WAIT_S`); else it is killed and its part
#: rendered here.
WAIT_FACTOR = 20.0
MIN_WAIT_S = 30.0


def can_fork() -> bool:
    """True where :func:`drawn_on_two_cores` forks: Linux, two usable cores, one thread."""
    if not sys.platform.startswith("linux") or not hasattr(os, "fork"):
        return False
    try:
        cores = len(os.sched_getaffinity(0))
    except OSError:  # pragma: no cover - sched_getaffinity is there on Linux
        return False
    return cores >= 2 and threading.active_count() == 1 and threading.current_thread() is threading.main_thread()


def split(costs: dict[str, float]) -> tuple[list[str], list[str]]:
    """The keys of ``costs`` in two parts whose costs' sums are as near equal as can be
    (an exhaustive search; a run has a dozen figures at most), each in the given order,
    the costlier part first (this process's: the forked one also pays for the fork and
    for sending its files).

    >>> split({"a": 3.0, "b": 2.5, "c": 1.0})
    (['b', 'c'], ['a'])
    """
    keys = list(costs)
    total = sum(costs.values())
    best, best_gap = (), total
    for n in range(len(keys) + 1):
        for part in itertools.combinations(keys, n):
            gap = abs(total - 2.0 * sum(costs[k] for k in part))
            if gap < best_gap - 1e-12:
                best, best_gap = part, gap
    part = [k for k in keys if k in best]
    rest = [k for k in keys if k not in best]
    cost = sum(costs[k] for k in part)
    return (part, rest) if cost >= total - cost else (rest, part)


def _die_with_parent(parent: int) -> None:
    """Ask the kernel to kill this (forked) process when its parent dies (Linux prctl)."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, signal.SIGKILL, 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):  # pragma: no cover - no prctl: the pipe still tells
        pass
    if os.getppid() != parent:  # the parent died before prctl took effect
        os._exit(1)


def _child(render: Callable[[list[str]], dict], part: list[str], write_fd: int, parent: int) -> None:
    """The forked process: render ``part``, pickle the files into the pipe, exit. Never returns."""
    status = 1
    try:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _SIGNALS)
        _die_with_parent(parent)
        payload = pickle.dumps(render(part), protocol=pickle.HIGHEST_PROTOCOL)
        with os.fdopen(write_fd, "wb") as pipe:
            pipe.write(payload)
        status = 0
    except BaseException:  # noqa: BLE001 - whatever it was, the parent renders this part itself
        pass
    finally:
        os._exit(status)


def _read_all(fd: int, timeout_s: float) -> bytes | None:
    """Everything until end-of-file on ``fd``, or None if it does not come within ``timeout_s``."""
    chunks = []
    deadline = time.monotonic() + timeout_s
    while True:
        ready, _, _ = select.select([fd], [], [], max(0.0, deadline - time.monotonic()))
        if not ready:
            return None
        chunk = os.read(fd, 1 << 20)
        if not chunk:
            return b"".join(chunks)
        chunks.append(chunk)


def drawn_on_two_cores(render: Callable[[list[str]], dict], costs: dict[str, float],
                       prepare: Callable[[], None] | None = None) -> dict:
    """``render(list(costs))``, its work split between this process and a forked one.

    Parameters
    ----------
    render : callable — list of figure names → {file name: bytes}; called once in each
        process, on its part (and again here on the forked process's part if that failed)
    costs : dict — figure name → its relative cost of rendering (any unit)
    prepare : callable, optional — run once before forking (imports both processes need)

    Returns
    -------
    dict — the files of every figure: this process's part first, then the forked one's
    """
    names = list(costs)
    if len(names) < 2 or not can_fork():
        return render(names)
    if prepare is not None:
        prepare()
    mine, theirs = split(costs)
    parent = os.getpid()
    read_fd, write_fd = os.pipe()
    pid, reaped, payload, status = None, False, None, 0
    signal.pthread_sigmask(signal.SIG_BLOCK, _SIGNALS)  # until the child has set its handlers
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", DeprecationWarning)  # Python >= 3.12: fork with threads
            pid = os.fork()
        if pid == 0:
            os.close(read_fd)
            _child(render, theirs, write_fd, parent)  # never returns
        os.close(write_fd)
        write_fd = None
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _SIGNALS)  # a signal held back is raised now
        t0 = time.monotonic()
        files = render(mine)
        payload = _read_all(read_fd, max(MIN_WAIT_S, WAIT_FACTOR * (time.monotonic() - t0)))
        if payload is None:  # far too slow: stop waiting for it
            os.kill(pid, signal.SIGKILL)
        _, status = os.waitpid(pid, 0)
        reaped = True
    finally:
        # whatever happened (an interrupt included), the forked process goes first
        if pid and not reaped:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:  # pragma: no cover - it had just exited
                pass
            os.waitpid(pid, 0)
        for fd in (read_fd, write_fd):
            if fd is not None:
                os.close(fd)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _SIGNALS)
    theirs_files = None
    if payload and os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0:
        try:
            theirs_files = pickle.loads(payload)
        except Exception:  # noqa: BLE001 - a truncated payload: render the part here
            theirs_files = None
    if not isinstance(theirs_files, dict):
        theirs_files = render(theirs)
    return files | theirs_files


__all__ = ["drawn_on_two_cores", "can_fork", "split"]
