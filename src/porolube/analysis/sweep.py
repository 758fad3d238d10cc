"""``porolube sweep``: many cases of one design, on Dask, resumable, as one table and its maps.

    spec = porolube.io.sweep_file.load_sweep("gait.toml")
    summary = run_sweep(spec, "gait-out", workers=2)

Each distinct case of the sweep (:mod:`porolube.io.sweep_file`) is keyed by its case hash
and runs as one :class:`porolube.analysis.runner.CaseTask`.  The worker runs
:func:`porolube.run`, reduces the result to one row (:func:`case_row`: h_o, minimum film,
K and B, the load capacity, storage, loss, damping and loss factor at each requested
frequency, the loss-factor peak) and commits the case's folder, ``cases/<hash16>/``: the
files ``porolube run`` writes, plus ``sweep_row.json``, as one set.  The moment the
outcome arrives, the row is appended to ``records.jsonl`` and fsynced.

Resuming
--------
A case is finished when ``records.jsonl`` holds a row for its hash made with the same
analyses and every requested frequency, and its folder is there; finished cases are never
computed again, so re-running a sweep, or running a changed one, computes only what is
new.  A case whose folder was committed but whose row did not reach ``records.jsonl``
(the sweep was killed in between) gets its row back from the folder's
``sweep_row.json``, and its attempt log the ``finish`` line of the attempt the folder names.  A failed case (no steady state, a film that closes, a fit that fails
its checks) is finished too: its row holds the step, the reason and the diagnostics.  A
case that raised (status ``"error"``: a defect, or a worker that died) is tried again.

Frequencies
-----------
Storage, loss and damping at a requested frequency come from the direct impedance solved
at exactly that ω = 2πf (``harmonic`` and ``both``: one more complex solve of the
linearised bearing per frequency), or from the fitted chain evaluated there (``creep``).
With ``both``, the fitted chain's values are reported beside the direct ones
(``fitted_...``).  The loss-factor peak is the largest K″/K′ (where K′ > 0) over the
default band 1e-4 … 1e6 rad/s, refined between its neighbours on the grid by a bounded
search in log ω; a maximum at the band's end is not a peak and is left empty.

References
----------
README, "Design sweeps"; docs/design-example.md; docs/theory.md, "Fractional Kelvin–Voigt models".
"""
from __future__ import annotations

import datetime as dt
import functools
import json
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from porolube.analysis.results import json_ready
from porolube.analysis.runner import CaseOutcome, CaseTask, run_tasks
from porolube.errors import UserInputError
from porolube.io.names import at_frequency, error_column
from porolube.io.sweep_table import (ATTEMPTS, CASES, RECORDS, append_json_line, case_folder_name, read_json_lines,
                                     read_records, read_table, table_files)

__all__ = ["case_row", "case_task", "loss_factor_peak", "run_sweep", "SweepSummary", "SweepProgress", "swept_text",
           "sweep_columns", "write_table", "redraw_report", "ROW_FILE", "FINISHED"]

#: The row's file in each case folder (committed with the run files).
ROW_FILE = "sweep_row.json"
#: Statuses of a finished case (never computed again); "error" is tried again.
FINISHED = ("complete", "partial", "failed")
#: Quantities reported at each frequency, in table order.
AT_FREQUENCY = ("storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2", "loss_factor")
#: Scalar outputs of a row, in table order.
SCALARS = ("h_o_m", "min_film_m", "stiffness_N_per_m2", "damping_Ns_per_m2", "capacity_N_per_m",
           "peak_loss_factor", "peak_loss_factor_frequency_hz")
#: Scalars of a history sweep (method "history"): the smallest film over the run, and the contact time.
HISTORY_SCALARS = ("history_min_film_m", "contact_time_s")


# --------------------------------------------------------------------------- one case → one row


def loss_factor_peak(impedance: Callable[[np.ndarray], np.ndarray], omega: np.ndarray,
                     k: np.ndarray | None = None) -> tuple[float | None, float | None]:
    """The largest loss factor K″/K′ over ``omega`` (where K′ > 0), refined in log ω.

    Parameters
    ----------
    impedance : callable — K*(ω) (N/m²) of an array of ω (rad/s)
    omega : ndarray — increasing ω (rad/s)
    k : ndarray, optional — K* at ``omega`` if already known

    Returns
    -------
    (peak loss factor, its frequency in Hz), or (None, None) when the largest value is at an
    end of ``omega`` (no interior maximum) or K′ ≤ 0 everywhere

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models" (loss tangent K″/K′).
    """
    from scipy.optimize import minimize_scalar

    k = np.asarray(impedance(omega) if k is None else k, dtype=complex)
    with np.errstate(divide="ignore", invalid="ignore"):
        lf = np.where(k.real > 0, k.imag / k.real, -np.inf)
    i = int(np.argmax(lf))
    if not np.isfinite(lf[i]) or i == 0 or i == omega.size - 1:
        return None, None

    def minus_lf(x: float) -> float:
        z = complex(np.asarray(impedance(np.array([10.0**x])), dtype=complex)[0])
        return -z.imag / z.real if z.real > 0 else np.inf

    res = minimize_scalar(minus_lf, bounds=(np.log10(omega[i - 1]), np.log10(omega[i + 1])), method="bounded",
                          options={"xatol": 1e-7})
    if res.success and -res.fun >= lf[i]:
        return float(-res.fun), float(10.0**res.x / (2 * np.pi))
    return float(lf[i]), float(omega[i] / (2 * np.pi))


def _at_frequencies(k: np.ndarray, omega: np.ndarray, frequencies_hz: Sequence[float], prefix: str = "") -> dict:
    out = {}
    for f, w, z in zip(frequencies_hz, omega, k):
        out[at_frequency(prefix + "storage_N_per_m2", f)] = float(z.real)
        out[at_frequency(prefix + "loss_N_per_m2", f)] = float(z.imag)
        out[at_frequency(prefix + "damping_Ns_per_m2", f)] = float(z.imag / w)
        out[at_frequency(prefix + "loss_factor", f)] = float(z.imag / z.real) if z.real != 0 else None
    return out


#: Headline numbers with an error-estimate column: the result.json key → the table's column.
ESTIMATED = {"steady.h_o_m": "h_o_m", "steady.min_film_m": "min_film_m",
             "linear.stiffness_N_per_m2": "stiffness_N_per_m2", "linear.damping_Ns_per_m2": "damping_Ns_per_m2"}


def _error_columns(result, omega: np.ndarray, frequencies_hz: np.ndarray) -> dict:
    """``<column>_rel_error``: the relative error estimate of each headline column (None where
    there is none), storage and loss at each frequency interpolated in log ω."""
    from porolube.io.names import error_column

    acc = result.accuracy
    out: dict[str, Any] = {error_column(col): (None if acc is None else acc.of(key)) for key, col in ESTIMATED.items()}
    spectra = result.spectra
    for part in ("storage", "loss"):
        values = None if acc is None else acc.estimates.get(f"spectra.{part}_N_per_m2")
        for f, w in zip(frequencies_hz, omega):
            col = error_column(at_frequency(f"{part}_N_per_m2", f))
            band = None if spectra is None else np.asarray(spectra.omega)
            if (values is None or spectra is None or np.size(values) != np.size(spectra.omega)
                    or not band.min() * (1 - 1e-9) <= w <= band.max() * (1 + 1e-9)):  # no estimate outside the band
                out[col] = None
                continue
            v = np.interp(np.log(w), np.log(np.asarray(spectra.omega)), np.asarray(values, dtype=float))
            out[col] = None if not np.isfinite(v) else float(v)
    return out


def case_row(result, frequencies_hz: Sequence[float] = ()) -> dict:
    """One sweep row from a :class:`porolube.RunResult` (plain data; this runs in the worker).

    Parameters
    ----------
    result : RunResult
    frequencies_hz : sequence of float — where to report storage, loss, damping, loss factor (Hz)

    Returns
    -------
    dict — ``status``, ``analyses``, ``frequencies_hz``, ``spectra_route``, ``outputs``
    (column → value, None where not computed), ``failed_step``, ``failure_message``,
    ``diagnostics``, ``wall_time_s``

    References
    ----------
    Module docstring; docs/theory.md, "Steady state", "Creep test", "Fractional Kelvin–Voigt models".
    """
    from porolube.rheology.spectrum import default_omega

    outputs: dict[str, Any] = dict.fromkeys(SCALARS)
    s = result.steady
    if s is not None:
        outputs |= {"h_o_m": float(s.h_o), "min_film_m": float(s.min_film)}
    h = result.harmonic
    width = result.case.geometry.width  # a finite pad's totals, per unit width here (docs/finite-width.md)
    if result.linear is not None:
        per = 1.0 if width is None else width
        outputs |= {"stiffness_N_per_m2": float(result.linear.stiffness) / per,
                    "damping_Ns_per_m2": float(result.linear.damping) / per}
    elif h is not None and hasattr(h.system, "coefficients"):  # a rigid pad: K and B of the same system
        outputs["stiffness_N_per_m2"], outputs["damping_Ns_per_m2"] = h.system.coefficients()
    if result.load_curve is not None:
        outputs["capacity_N_per_m"] = result.load_curve.capacity
    elif result.failure is not None:
        outputs["capacity_N_per_m"] = result.failure.diagnostics.get("capacity_N_per_m")
    f = np.asarray(frequencies_hz, dtype=float)
    omega = 2 * np.pi * f
    fit = result.fit if result.fit is not None and result.fit.success else None
    route = None
    blank = _at_frequencies(np.full(f.size, np.nan + 0j), omega, f)
    outputs |= {k: None for k in blank}
    if h is not None:
        route = "direct impedance"
        impedance = lambda w: h.system.impedance(1j * np.asarray(w))  # noqa: E731
        if f.size:
            outputs |= _at_frequencies(impedance(omega), omega, f)
        peak = loss_factor_peak(impedance, h.direct.omega, h.direct.impedance)
    elif fit is not None:
        route = "fitted chain"
        if f.size:
            outputs |= _at_frequencies(fit.chain.impedance(omega), omega, f)
        peak = loss_factor_peak(fit.chain.impedance, default_omega())
    else:
        peak = (None, None)
    outputs["peak_loss_factor"], outputs["peak_loss_factor_frequency_hz"] = peak
    outputs |= _error_columns(result, omega, f)
    if "creep" in result.analyses and "harmonic" in result.analyses and f.size:
        fitted = _at_frequencies(np.full(f.size, np.nan + 0j), omega, f, "fitted_")
        outputs |= {k: None for k in fitted}
        if fit is not None:
            outputs |= _at_frequencies(fit.chain.impedance(omega), omega, f, "fitted_")
    if "history" in result.analyses:
        hist = result.history
        outputs |= {"history_min_film_m": None if hist is None else hist.result.minimum[0],
                    "contact_time_s": None if hist is None else hist.result.contact_time}
    failure = result.failure
    return json_ready({
        "status": result.status,
        "analyses": list(result.analyses),
        "frequencies_hz": [float(x) for x in f],
        "spectra_route": route,
        "outputs": outputs,
        "failed_step": failure.step if failure else None,
        "failure_message": failure.message if failure else None,
        "diagnostics": failure.diagnostics if failure else {},
        "wall_time_s": result.timings.total,
    })


# --------------------------------------------------------------------------- the table


def sweep_columns(spec, records: dict[str, dict]) -> dict[str, list]:
    """The sweep table: one row per case of the design (in design order), columns named from io.names.

    A case without a usable record is ``"pending"`` with its outputs empty.
    """
    freq = list(spec.frequencies_hz)
    out_keys = list(SCALARS) + (list(HISTORY_SCALARS) if "history" in spec.analyses else []) + [
        at_frequency(q, f) for f in freq for q in AT_FREQUENCY]
    if "creep" in spec.analyses and "harmonic" in spec.analyses:
        out_keys += [at_frequency("fitted_" + q, f) for f in freq for q in AT_FREQUENCY]
    # the error estimates of the headline numbers and of storage and loss at each frequency
    out_keys += [error_column(c) for c in ESTIMATED.values()] + [
        error_column(at_frequency(f"{part}_N_per_m2", f)) for f in freq for part in ("storage", "loss")]
    inputs = spec.columns()
    cols: dict[str, list] = {"case_index": []}
    cols |= {c: [] for c in inputs.values()}
    cols |= {"status": []} | {k: [] for k in out_keys}
    cols |= {k: [] for k in ("spectra_route", "failed_step", "failure_message", "diagnostics", "wall_time_s",
                             "case_hash", "folder")}
    for p in spec.points:
        r = records.get(p.key) if _usable(records.get(p.key), spec) else None
        cols["case_index"].append(p.index)
        for key, column in inputs.items():
            cols[column].append(p.values[key])
        cols["status"].append(r["status"] if r else "pending")
        outputs = (r or {}).get("outputs", {})
        for k in out_keys:
            cols[k].append(outputs.get(k))
        for k in ("spectra_route", "failed_step", "failure_message", "wall_time_s"):
            cols[k].append((r or {}).get(k))
        cols["diagnostics"].append(json.dumps(r["diagnostics"]) if r and r.get("diagnostics") else None)
        cols["case_hash"].append(p.key)
        cols["folder"].append(f"{CASES}/{case_folder_name(p.key)}")
    return cols


def _usable(record: dict | None, spec) -> bool:
    """A record that answers this sweep: finished, same analyses, every requested frequency."""
    if not record or record.get("status") not in FINISHED:
        return False
    if set(record.get("analyses", [])) != set(spec.analyses):
        return False
    return set(spec.frequencies_hz) <= set(record.get("frequencies_hz", []))


# --------------------------------------------------------------------------- progress


def swept_text(settings: dict | None) -> str:
    """The swept values of a case as the progress line shows them, e.g.
    ``" (pad.permeability = 1e-15 m^2, operation.load = 600 N/m)"``; "" for none.

    >>> swept_text({"pad.permeability": "1e-15 m^2", "numerics.nx": 40})
    ' (pad.permeability = 1e-15 m^2, numerics.nx = 40)'
    """
    if not settings:
        return ""
    return " (" + ", ".join(f"{k} = {v}" for k, v in settings.items()) + ")"


class SweepProgress:
    """Progress across cases: a rich bar on a terminal, one line per case otherwise.

    Parameters
    ----------
    total : int — distinct cases in the sweep
    finished, failed : int — already finished before this run (complete; failed or partial)
    stream : file — where the lines go (default stdout)
    """

    def __init__(self, total: int, finished: int = 0, failed: int = 0, stream=None):
        self.total, self.finished, self.failed = total, finished, failed
        self.stream = stream or sys.stdout
        self.bar = None
        if self.stream.isatty():
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self.bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(),
                                TextColumn("finished {task.fields[ok]}, failed {task.fields[bad]}, "
                                           "remaining {task.fields[left]}"), TextColumn("{task.fields[last]}"),
                                TimeElapsedColumn(), console=Console(file=self.stream), transient=False)

    @property
    def remaining(self) -> int:
        return self.total - self.finished - self.failed

    def __enter__(self):
        if self.bar is not None:
            self.bar.__enter__()
            self.task = self.bar.add_task("sweep", total=self.total, completed=self.finished + self.failed,
                                          ok=self.finished, bad=self.failed, left=self.remaining, last="")
        return self

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.__exit__(*exc)
        return False

    def __call__(self, outcome: CaseOutcome, row: dict) -> None:
        if outcome.status == "complete":
            self.finished += 1
        else:
            self.failed += 1
        if self.bar is not None:
            self.bar.update(self.task, completed=self.finished + self.failed, ok=self.finished, bad=self.failed,
                            left=self.remaining, last=f"last:{swept_text(row.get('swept')) or ' ' + outcome.key[:6]} "
                                                     f"{outcome.status}")
            return
        why = f": {row.get('failed_step')}: {row.get('failure_message')}" if outcome.status != "complete" else ""
        if outcome.status == "error":
            why = f": {(outcome.error or '').strip().splitlines()[-1] if outcome.error else 'error'}"
        self.stream.write(f"case {case_folder_name(outcome.key)}{swept_text(row.get('swept'))} {outcome.status} in "
                          f"{outcome.seconds:.1f} s{why} (finished {self.finished}, failed {self.failed}, "
                          f"remaining {self.remaining})\n")
        self.stream.flush()


# --------------------------------------------------------------------------- running a sweep


@dataclass(frozen=True)
class SweepSummary:
    """What one ``run_sweep`` call did.

    Attributes
    ----------
    out_dir : Path
    n_cases : int — rows in the table (points of the design)
    n_distinct : int — distinct cases (by hash)
    reused : int — distinct cases finished before this call (not computed)
    computed : int — cases computed by this call
    complete, failed, errors, pending : int — distinct cases by final state
    interrupted : bool
    seconds : float — wall time (s)
    files : tuple of str — the table and figure files written
    """

    out_dir: Path
    n_cases: int
    n_distinct: int
    reused: int
    computed: int
    complete: int
    failed: int
    errors: int
    pending: int
    interrupted: bool = False
    seconds: float = 0.0
    files: tuple[str, ...] = field(default=())

    @property
    def exit_status(self) -> int:
        """0: every case complete; 1: finished with failed or erroneous cases (each recorded); 130: interrupted."""
        if self.interrupted:
            return 130
        return 0 if self.complete == self.n_distinct else 1

    def line(self) -> str:
        head = (f"sweep: {self.n_distinct} cases ({self.reused} already finished, {self.computed} computed now): "
                f"{self.complete} complete, {self.failed} failed, {self.errors} errors, {self.pending} pending")
        where = ("the table of what finished" if self.interrupted else "table and figures")
        return f"{head}; {self.seconds:.1f} s; {where} in {self.out_dir}"


class _Lock:
    """An exclusive lock on the sweep folder, so two sweeps never write one folder at once."""

    def __init__(self, folder: Path):
        self.path = folder / ".porolube-sweep.lock"

    def __enter__(self):
        import fcntl

        self.fh = open(self.path, "a+")
        try:
            fcntl.flock(self.fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self.fh.close()
            raise UserInputError(f"--out {self.path.parent}: another porolube sweep is writing there; wait for it "
                                 "or choose another folder") from None
        return self

    def __exit__(self, *exc):
        self.fh.close()
        return False


def _recover(out: Path, records: dict[str, dict]) -> int:
    """Rows of committed case folders that did not reach records.jsonl (killed in between): appended now."""
    from porolube.io.folder import read_manifest

    added = 0
    for row_file in sorted((out / CASES).glob(f"*/{ROW_FILE}")):
        folder = row_file.parent
        if read_manifest(folder).get("state") != "complete":
            continue
        try:
            row = json.loads(row_file.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            continue
        key = row.get("case_hash")
        if not isinstance(key, str) or not isinstance(row.get("computed_utc"), str):
            continue
        if str(records.get(key, {}).get("computed_utc", "")) >= row["computed_utc"]:
            continue  # recorded already (or a later computation was)
        row["recovered_from_folder"] = True
        append_json_line(out / RECORDS, row)
        records[key] = row
        _finish_attempt(out, key, row.get("attempt"))
        added += 1
    return added


def _finish_attempt(out: Path, key: str, attempt: str | None) -> None:
    """The attempt log's ``finish`` line of a case whose folder was committed but whose worker was
    stopped before it could log it (the committed folder names the attempt)."""
    if not attempt:
        return
    log = out / ATTEMPTS / f"{key}.jsonl"
    lines, _ = read_json_lines(log)
    if any(a.get("attempt") == attempt and a.get("event") == "finish" for a in lines):
        return
    append_json_line(log, {"event": "finish", "case_hash": key, "attempt": attempt, "recovered_from_folder": True,
                           "time_utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="milliseconds")})


def _with_folder(record: dict | None, out: Path) -> dict | None:
    """The record, if the case's folder still holds its result (a removed folder is computed again)."""
    if record is None:
        return None
    return record if (out / record.get("folder", "") / "result.json").is_file() else None


def _row_extract(result, frequencies_hz, key, folder):
    """The worker's row: :func:`case_row` with the case's hash and folder, and when and where it was made."""
    row = case_row(result, frequencies_hz)
    return {"case_hash": key, "folder": folder, **row, "pid": os.getpid(),
            "computed_utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="microseconds")}


def check_film_meshes(spec) -> None:
    """Refuse a sweep one of whose cases has a film mesh that does not resolve its load (one line
    naming the case, as the sweep file's other case errors do), before anything is computed.

    Raises
    ------
    UserInputError — ``<file>: case <i> (<key> = <value>, …): the case rejects it: <key>: <reason>``
    """
    from porolube.coupled.film_check import film_mesh_problem

    seen: set[str] = set()
    for p in spec.points:
        if p.key in seen:
            continue
        seen.add(p.key)
        problem = film_mesh_problem(p.case)
        if problem is not None:
            shown = ", ".join(f"{k} = {json.dumps(v) if isinstance(v, str) else v}" for k, v in p.settings.items())
            raise UserInputError(f"{spec.source}: case {p.index} ({shown}): the case rejects it: "
                                 f"{problem.key}: {problem.reason}")


def run_sweep(spec, out: str | os.PathLike, *, workers: int | None = None, scheduler: str | None = None,
              progress: Callable[[int, int, int], Any] | None = None, figures: bool = True) -> SweepSummary:
    """Run (or resume) a sweep into the folder ``out``; write its table and summary figures.

    Parameters
    ----------
    spec : SweepSpec — from :func:`porolube.io.sweep_file.load_sweep`
    out : path — the sweep folder (created if needed; checked by the caller)
    workers : int, optional — local Dask workers (default one per core; 0 runs in this process)
    scheduler : str, optional — address of an existing Dask scheduler
    progress : callable, optional — ``progress(total, finished, failed)`` returns a context
        manager that is called with ``(outcome, row)`` after each case (e.g. :class:`SweepProgress`)
    figures : bool — draw the summary figures (when the table changed or they are missing)

    Returns
    -------
    SweepSummary — ``interrupted`` set if SIGINT/SIGTERM stopped it (the table is still written)
    """
    t0 = time.perf_counter()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    with _Lock(out):
        records, _torn = read_records(out)
        _recover(out, records)
        unique = spec.unique_cases()
        usable = {k: r for k, r in records.items() if _usable(_with_folder(r, out), spec)}
        todo = [k for k in unique if k not in usable]
        finished = sum(1 for k in unique if k in usable and usable[k]["status"] == "complete")
        first = {}
        for p in spec.points:
            first.setdefault(p.key, p)
        tasks = [case_task(spec, out, first[k]) for k in todo]
        interrupted = False
        computed: list[str] = []
        bar = progress(len(unique), finished, len(usable) - finished) if progress else None

        def record(outcome: CaseOutcome) -> None:
            computed.append(outcome.key)
            row = outcome.extracted or _error_row(spec, outcome, out)
            row = {**row, "attempt": outcome.attempt,
                   "recorded_utc": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds")}
            append_json_line(out / RECORDS, row)
            records[outcome.key] = row
            if bar is not None:  # the progress line names the case by its swept values
                point = first.get(outcome.key)
                bar(outcome, {**row, "swept": dict(point.settings) if point is not None else {}})

        try:
            if bar is not None:
                bar.__enter__()
            if tasks:
                run_tasks(tasks, workers=workers, scheduler=scheduler, on_outcome=record)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            if bar is not None:
                bar.__exit__(None, None, None)
        files = write_table(spec, out, records, figures=figures and not interrupted)
    states = [records[k]["status"] if _usable(records.get(k), spec) else
              ("error" if records.get(k, {}).get("status") == "error" else "pending") for k in unique]
    return SweepSummary(
        out_dir=out, n_cases=len(spec.points), n_distinct=len(unique), reused=len(unique) - len(todo),
        computed=len(computed), complete=states.count("complete"),
        failed=states.count("failed") + states.count("partial"), errors=states.count("error"),
        pending=states.count("pending"), interrupted=interrupted, seconds=time.perf_counter() - t0,
        files=tuple(files))


def case_task(spec, out: Path, point) -> CaseTask:
    """The task of one distinct case of ``spec`` (its first :class:`SweepPoint`): run it, extract its
    row, commit its folder, log the attempt."""
    key = point.key
    folder = f"{CASES}/{case_folder_name(key)}"
    out = Path(out).resolve()  # a worker of an existing cluster need not share this process's working folder
    return CaseTask(
        key=key, case=point.case, analyses=spec.analyses, out_dir=str(out / folder), plots=spec.plots,
        inputs={"sweep_file": spec.source, "sweep_file_sha256": spec.source_sha256, "base": spec.base,
                "overrides": list(spec.overrides), "swept": json_ready(point.settings)},
        extract=functools.partial(_row_extract, frequencies_hz=tuple(spec.frequencies_hz), key=key, folder=folder),
        extract_file=ROW_FILE, attempt_log=str(out / ATTEMPTS / f"{key}.jsonl"))


def _error_row(spec, outcome: CaseOutcome, out: Path) -> dict:
    text = (outcome.error or "").strip().splitlines()
    return {"case_hash": outcome.key, "folder": f"{CASES}/{case_folder_name(outcome.key)}", "status": "error",
            "analyses": list(spec.analyses), "frequencies_hz": list(spec.frequencies_hz), "spectra_route": None,
            "outputs": {}, "failed_step": None, "failure_message": text[-1] if text else "error",
            "diagnostics": {"traceback": outcome.error}, "wall_time_s": outcome.seconds}


def write_table(spec, out: Path, records: dict[str, dict], figures: bool = True) -> list[str]:
    """Commit ``sweep.csv``, ``sweep.parquet`` and ``sweep.json`` (one set), then the figures."""
    from porolube.io.folder import commit_files
    from porolube.io.outputs import json_bytes
    from porolube.io.provenance import provenance

    from porolube.io.folder import read_manifest

    design = spec.to_dict() | {"provenance": provenance(input_hash=spec.source_sha256, input_kind="sweep file")}
    files = table_files(sweep_columns(spec, records)) | {"sweep.json": json_bytes(json_ready(design))}
    try:
        unchanged = (out / "sweep.csv").read_bytes() == files["sweep.csv"]
    except OSError:
        unchanged = False
    written = [str(p) for p in commit_files(out, files, kind="sweep")]
    drawn = read_manifest(out / "figures").get("state") == "complete"
    if figures and not (unchanged and drawn):  # a resume that changed nothing keeps its figures
        written += _draw(out, design)
    return written


def _draw(out: Path, design: dict) -> list[str]:
    from porolube.io.folder import commit_files
    from porolube.report.figures import figure_files
    from porolube.report.sweep_plots import sweep_figures

    figs = sweep_figures(read_table(out), design)
    return [str(p) for p in commit_files(out / "figures", figure_files(figs, design.get("provenance")),
                                         kind="sweep figures")]


def redraw_report(folder: str | os.PathLike) -> list[str]:
    """Redraw a sweep folder's figures from its table (``sweep.parquet`` and ``sweep.json``), computing nothing.

    Raises
    ------
    UserInputError — the folder holds no sweep table
    """
    out = Path(folder)
    try:
        design = json.loads((out / "sweep.json").read_text(encoding="utf-8"))
        if not (out / "sweep.parquet").is_file():
            raise FileNotFoundError
    except (OSError, ValueError):
        raise UserInputError(f"--report {folder}: no sweep table there (sweep.parquet and sweep.json are written "
                             "by porolube sweep SWEEP.toml --out DIR)") from None
    return _draw(out, design)
