"""Per-case overhead of the Dask path of ``porolube sweep`` against running the same cases directly.

    .venv/bin/python benchmarks/bench_sweep.py                 # 20 rigid cases, 3 repeats
    .venv/bin/python benchmarks/bench_sweep.py --cases 40 --repeats 5

The tasks are those ``porolube sweep`` makes (:func:`porolube.analysis.sweep.run_sweep`'s:
run, extract the row, commit the case's folder, append to its attempt log) for rigid/nonporous
harmonic cases at loads from 400 to 800 N/m, without figures.  Each repeat runs them

* directly: :func:`porolube.analysis.runner.run_tasks` with ``workers=0`` (in this process,
  one after the other, with one BLAS thread as the workers have), after a warm-up case that
  pays for imports;
* on Dask: ``run_tasks(workers=1)``, a LocalCluster of one single-threaded worker, so the
  computing is the same and serial, and the difference is Dask's.

It prints, per repeat: the cluster's start-up (until its first result, less that case's
own time) and close, and the per-case time of each path as the median interval between
consecutive results (start-up excluded).  The per-case overhead is the difference of the two
medians; its spread shows the machine's noise.
"""
from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path


def _tasks(n: int, out: Path):
    from porolube.analysis.sweep import case_task
    from porolube.io.sweep_file import parse_sweep

    spec = parse_sweep({"base": "rigid_nonporous", "method": "harmonic", "frequencies_hz": [0.5, 1, 2],
                        "grid": {"operation.load": {"start": "400 N/m", "stop": "800 N/m", "num": n}}})
    return [case_task(spec, out, p) for p in spec.points]


def _timed(tasks, workers: int) -> tuple[float, list[float], list[float]]:
    from porolube.analysis.runner import run_tasks

    arrivals: list[float] = []
    seconds: list[float] = []
    t0 = time.perf_counter()
    run_tasks(tasks, workers=workers, on_outcome=lambda o: (arrivals.append(time.perf_counter() - t0),
                                                            seconds.append(o.seconds)))
    return time.perf_counter() - t0, arrivals, seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=20)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    import os

    # the Dask workers compute with one BLAS thread (analysis/runner.py); so does the direct path here
    os.environ.update({k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")})
    from porolube.analysis.runner import run_task

    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        run_task(_tasks(1, root / "warm")[0])  # imports and first-call costs of this process
        rows = []
        for r in range(args.repeats):
            direct_wall, direct_at, direct_s = _timed(_tasks(args.cases, root / f"d{r}"), 0)
            dask_wall, dask_at, dask_s = _timed(_tasks(args.cases, root / f"k{r}"), 1)
            per_direct = statistics.median(b - a for a, b in zip(direct_at, direct_at[1:]))
            per_dask = statistics.median(b - a for a, b in zip(dask_at, dask_at[1:]))
            start = dask_at[0] - dask_s[0]
            close = dask_wall - dask_at[-1]
            rows.append((direct_wall, dask_wall, start, close, per_direct, per_dask))
            print(f"repeat {r}: direct {direct_wall:.2f} s ({per_direct * 1e3:.0f} ms/case); dask, 1 worker "
                  f"{dask_wall:.2f} s: start-up {start:.2f} s, {per_dask * 1e3:.0f} ms/case, close {close:.2f} s; "
                  f"first case in the worker {dask_s[0]:.2f} s; overhead {(per_dask - per_direct) * 1e3:.0f} ms/case",
                  flush=True)
    med = [statistics.median(c) for c in zip(*rows)]
    print(f"median of {args.repeats}: direct {med[0]:.2f} s, dask {med[1]:.2f} s, start-up {med[2]:.2f} s, close "
          f"{med[3]:.2f} s, per case {med[4] * 1e3:.0f} ms direct and {med[5] * 1e3:.0f} ms on dask "
          f"({args.cases} rigid harmonic cases)")


if __name__ == "__main__":
    main()
