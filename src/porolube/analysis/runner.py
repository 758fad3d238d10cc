"""Run many cases: one task per case, on a Dask cluster or in this process.

The one way porolube runs many cases (``porolube reproduce``, ``porolube sweep``).  Each
:class:`CaseTask` runs :func:`porolube.run` and, when it has an output folder, writes the
case's files there with :func:`porolube.io.outputs.write_outputs`; what comes back is a
:class:`CaseOutcome` of plain data (the ``result.json`` record), so nothing that cannot
cross a process boundary (LU factors, meshes) has to.  The files in each case's folder
are the interface: a caller that needs curves reads them back.

By default the tasks run on a ``dask.distributed.LocalCluster`` on loopback, one
single-threaded worker process per core; ``scheduler`` names an existing cluster instead
(an HPC cluster through dask-jobqueue, a cloud cluster); ``workers=0`` runs them one
after the other in this process, without Dask.

A task may also carry, for ``porolube sweep``:

* ``extract`` — a function of the :class:`porolube.RunResult`, run in the worker, whose
  plain-data return comes back in :attr:`CaseOutcome.extracted` (and, with
  ``extract_file``, is committed into the case's folder with its run files, as one set);
* ``attempt_log`` — a file the worker appends a ``start`` line to when it begins the case
  and a ``finish`` line when the case's folder is committed, so a caller can prove what
  was computed, where, and how often.

SIGINT or SIGTERM (as KeyboardInterrupt) while tasks run cancels the pending ones and
closes the cluster before the interrupt goes on; outcomes already handed to
``on_outcome`` are kept by the caller.

References
----------
docs/reproduce.md (reproduce); README, "Design sweeps" (sweeps on Dask).
"""
from __future__ import annotations

import os
import signal
import socket
import threading
import time
import traceback
import uuid
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["CaseTask", "CaseOutcome", "run_task", "run_tasks", "default_workers"]


@dataclass(frozen=True)
class CaseTask:
    """One case to run.

    Attributes
    ----------
    key : str — a stable identifier (the case hash, for sweeps)
    case : porolube.io.case.Case
    analyses : tuple of str — as :func:`porolube.run`
    out_dir : str or None — the case's own output folder (None: write nothing)
    plots : bool or None — figures (None: the case's ``output.plots``)
    inputs : dict — recorded in the result as how the case was given
    extract : callable or None — ``extract(result) -> dict`` of plain data, run in the worker
        after the run (a module-level function or a ``functools.partial`` of one: it is pickled)
    extract_file : str or None — with ``out_dir``: the file name the extracted dict is
        committed under, as JSON, together with the run files (with the attempt's id added
        as ``"attempt"``, so the folder says which attempt made it)
    attempt_log : str or None — a file to append this task's ``start`` and ``finish`` lines to
    """

    key: str
    case: Any
    analyses: tuple[str, ...] = ("creep",)
    out_dir: str | None = None
    plots: bool | None = None
    inputs: dict = field(default_factory=dict)
    extract: Callable[[Any], dict] | None = None
    extract_file: str | None = None
    attempt_log: str | None = None


@dataclass(frozen=True)
class CaseOutcome:
    """What came back from one task: plain data only.

    Attributes
    ----------
    key : str
    case_name : str
    status : str — "complete", "partial", "failed" (from the run), or "error" (an exception)
    record : dict — the run's ``result.json`` content ({} for "error")
    exit_status : int — as the CLI's (0, 1, 3; 4 for "error")
    seconds : float — wall time of the task (s)
    error : str or None — the exception and traceback, for "error"
    out_dir : str or None
    extracted : dict — what the task's ``extract`` returned ({} without one, or for "error")
    attempt : str or None — the attempt's id in the task's attempt log
    """

    key: str
    case_name: str
    status: str
    record: dict
    exit_status: int
    seconds: float
    error: str | None = None
    out_dir: str | None = None
    extracted: dict = field(default_factory=dict)
    attempt: str | None = None


def run_task(task: CaseTask) -> CaseOutcome:
    """Run one task here and now (this is what a worker does); never raises for a failed case."""
    from porolube.analysis.run import run

    t0 = time.perf_counter()
    attempt = uuid.uuid4().hex[:16] if task.attempt_log else None
    _log_attempt(task, attempt, "start")
    try:
        result = run(task.case, task.analyses, inputs=task.inputs)
        extracted = dict(task.extract(result)) if task.extract is not None else {}
        if task.out_dir is not None:
            _write_case(task, result, extracted, attempt)
        _log_attempt(task, attempt, "finish", status=result.status)
        return CaseOutcome(task.key, task.case.name, result.status, result.to_dict(), result.exit_status,
                           time.perf_counter() - t0, None, task.out_dir, extracted, attempt)
    except Exception as exc:  # a defect or a bad case: recorded against the case, the others go on
        text = "".join(traceback.format_exception(exc))
        _log_attempt(task, attempt, "error", error=f"{type(exc).__name__}: {exc}")
        return CaseOutcome(task.key, task.case.name, "error", {}, 4, time.perf_counter() - t0,
                           text, task.out_dir, {}, attempt)


def _write_case(task: CaseTask, result, extracted: dict, attempt: str | None) -> None:
    """The run's files, and the extracted record if asked, committed to the case's folder as one set."""
    from porolube.io.outputs import write_outputs

    if task.extract_file is None:
        write_outputs(result, task.out_dir, plots=task.plots)
        return
    from porolube.io.folder import commit_files
    from porolube.io.outputs import json_bytes, run_files

    files = run_files(result, plots=task.plots)
    last = files.pop("result.json")
    files[task.extract_file] = json_bytes({**extracted, "attempt": attempt})
    files["result.json"] = last
    commit_files(task.out_dir, files, kind="run")


def _log_attempt(task: CaseTask, attempt: str | None, event: str, **extra) -> None:
    if task.attempt_log is None:
        return
    import datetime as dt

    from porolube.io.sweep_table import append_json_line

    append_json_line(task.attempt_log, {
        "event": event, "case_hash": task.key, "attempt": attempt, "host": socket.gethostname(),
        "pid": os.getpid(), "time_utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="milliseconds"),
        **extra})


def default_workers() -> int:
    """One worker per core this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


#: BLAS and OpenMP thread counts of the workers: one case per core, one thread per case.
_SINGLE_THREAD = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}


def run_tasks(
    tasks: Sequence[CaseTask],
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    on_outcome: Callable[[CaseOutcome], None] | None = None,
) -> list[CaseOutcome]:
    """Run ``tasks`` and return their outcomes in the order given.

    Parameters
    ----------
    tasks : sequence of CaseTask
    workers : int, optional — local worker processes (default: one per core); 0 runs the
        tasks in this process, one after the other
    scheduler : str, optional — address of an existing Dask scheduler ("tcp://host:8786");
        then ``workers`` is ignored
    on_outcome : callable, optional — called with each outcome as it finishes (in
        completion order), e.g. to record it at once or to advance a progress bar

    Returns
    -------
    list of CaseOutcome
    """
    tasks = list(tasks)
    outcomes: dict[int, CaseOutcome] = {}
    if not tasks:
        return []
    if scheduler is None and workers == 0:
        for i, task in enumerate(tasks):
            outcomes[i] = run_task(task)
            if on_outcome is not None:
                on_outcome(outcomes[i])
        return [outcomes[i] for i in range(len(tasks))]
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = client = futures = None
    saved = {k: os.environ.get(k) for k in _SINGLE_THREAD}
    try:
        if scheduler is None:
            os.environ.update(_SINGLE_THREAD)
            n = min(default_workers() if workers is None else int(workers), len(tasks))
            # no dashboard, and the scheduler's HTTP server on a free loopback port (its default,
            # 8787, may be another cluster's); Dask's own log only for critical messages (a worker
            # that dies shows as an "error" outcome; heartbeats cut off by the close are not news)
            with _workers_ignore_sigint():
                cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                                       dashboard_address=None, silence_logs=50,
                                       scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"})
            client = Client(cluster)
        else:
            client = Client(scheduler)
        futures = client.map(run_task, tasks, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        for future in as_completed(futures):
            i = index[future.key]
            try:
                outcomes[i] = future.result()
            except Exception as exc:  # the task never returned (a worker died, say): recorded, the others go on
                task = tasks[i]
                outcomes[i] = CaseOutcome(task.key, task.case.name, "error", {}, 4, 0.0,
                                          "".join(traceback.format_exception(exc)), task.out_dir)
            if on_outcome is not None:
                on_outcome(outcomes[i])
    finally:
        with _signals_ignored():
            _shut_down(client, cluster, futures)
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return [outcomes[i] for i in range(len(tasks))]


def _shut_down(client, cluster, futures) -> None:
    """Cancel what has not run, close the client and the local cluster (its workers end with it)."""
    if client is not None and futures:
        pending = [f for f in futures if not f.done()]
        if pending:
            try:
                client.cancel(pending, force=True)
            except Exception:  # noqa: BLE001 - shutting down: the cluster is closed next anyway
                pass
    if client is not None:
        try:
            client.close(timeout=10)
        except Exception:  # noqa: BLE001
            pass
    if cluster is not None:
        cluster.close(timeout=20)


class _workers_ignore_sigint:
    """Start worker processes with SIGINT ignored: Ctrl-C reaches the whole process group, and only
    this process should act on it (cancel, close the cluster), not each worker with a traceback.

    An ignored signal stays ignored across exec, and Python then installs no KeyboardInterrupt
    handler of its own; this process's handler is put back as soon as the workers have started
    (a Ctrl-C during those seconds is lost).
    """

    def __enter__(self):
        self.previous = None
        if threading.current_thread() is threading.main_thread():
            self.previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
        return self

    def __exit__(self, *exc):
        if self.previous is not None:
            signal.signal(signal.SIGINT, self.previous)
        return False


class _signals_ignored:
    """Ignore SIGINT and SIGTERM for a short shutdown, so a second signal cannot orphan the workers."""

    def __enter__(self):
        self.previous = {}
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self.previous[sig] = signal.signal(sig, signal.SIG_IGN)
        return self

    def __exit__(self, *exc):
        for sig, handler in self.previous.items():
            signal.signal(sig, handler)
        return False


#: How long ``porolube sweep --scheduler`` waits to reach the scheduler, unless --scheduler-timeout says (s).
SCHEDULER_TIMEOUT_S = 10.0


def check_scheduler(address: str, timeout: float = SCHEDULER_TIMEOUT_S, option: str = "--scheduler") -> None:
    """Make sure the Dask scheduler at ``address`` answers within ``timeout`` seconds, before a job starts.

    Raises
    ------
    UserInputError — one line naming ``option``: the address is not ``PROTOCOL://HOST:PORT``, its
        host is not an address, or nothing answered there in time
    """
    import ipaddress
    import re
    from urllib.parse import urlsplit

    from porolube.errors import UserInputError

    shown = address if len(address) <= 80 else address[:80] + "..."
    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    try:
        host, port = parts.hostname, parts.port
    except ValueError:
        host, port = None, None
    if parts.scheme not in ("tcp", "tls") or not host or port is None or not 0 < port < 65536:
        raise UserInputError(f"{option} {shown}: expected tcp://HOST:PORT (e.g. tcp://10.0.0.5:8786)")
    if re.fullmatch(r"[0-9.]+", host):
        try:
            ipaddress.IPv4Address(host)
        except ValueError:
            raise UserInputError(f"{option} {shown}: {host} is not an IPv4 address") from None
    if not timeout > 0:
        raise UserInputError(f"--scheduler-timeout must be > 0 s, got {timeout:g}")
    from dask.distributed import Client

    try:
        client = Client(address, timeout=timeout, set_as_default=False)
    except Exception as exc:  # noqa: BLE001 - OSError, TimeoutError, a refused or unresolvable host
        first = (str(exc).splitlines() or [type(exc).__name__])[0][:160]
        raise UserInputError(f"{option} {shown}: no Dask scheduler answered within {timeout:g} s ({first}); "
                             "check the address, or give --scheduler-timeout SECONDS") from None
    client.close()
