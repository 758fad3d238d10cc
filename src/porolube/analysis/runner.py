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

References
----------
Issue 13 (reproduce), issue 15 (sweeps on Dask).
"""
from __future__ import annotations

import os
import time
import traceback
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
    """

    key: str
    case: Any
    analyses: tuple[str, ...] = ("creep",)
    out_dir: str | None = None
    plots: bool | None = None
    inputs: dict = field(default_factory=dict)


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
    """

    key: str
    case_name: str
    status: str
    record: dict
    exit_status: int
    seconds: float
    error: str | None = None
    out_dir: str | None = None


def run_task(task: CaseTask) -> CaseOutcome:
    """Run one task here and now (this is what a worker does); never raises for a failed case."""
    from porolube.analysis.run import run
    from porolube.io.outputs import write_outputs

    t0 = time.perf_counter()
    try:
        result = run(task.case, task.analyses, inputs=task.inputs)
        if task.out_dir is not None:
            write_outputs(result, task.out_dir, plots=task.plots)
        return CaseOutcome(task.key, task.case.name, result.status, result.to_dict(), result.exit_status,
                           time.perf_counter() - t0, None, task.out_dir)
    except Exception as exc:  # a defect or a bad case: recorded against the case, the others go on
        return CaseOutcome(task.key, task.case.name, "error", {}, 4, time.perf_counter() - t0,
                           "".join(traceback.format_exception(exc)), task.out_dir)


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

    cluster = None
    saved = {k: os.environ.get(k) for k in _SINGLE_THREAD}
    try:
        if scheduler is None:
            os.environ.update(_SINGLE_THREAD)
            n = min(default_workers() if workers is None else int(workers), len(tasks))
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                                   dashboard_address=None, silence_logs=40)
            client = Client(cluster)
        else:
            client = Client(scheduler)
        try:
            futures = client.map(run_task, tasks, pure=False)
            index = {f.key: i for i, f in enumerate(futures)}
            for future in as_completed(futures):
                i = index[future.key]
                outcomes[i] = future.result()
                if on_outcome is not None:
                    on_outcome(outcomes[i])
        finally:
            client.close()
    finally:
        if cluster is not None:
            cluster.close()
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return [outcomes[i] for i in range(len(tasks))]

