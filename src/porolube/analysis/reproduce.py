"""The reference study in one go: every configuration run, read back from its files, compared.

``porolube reproduce`` runs the ten reference configurations of the study (docs/theory.md, "Configurations", "Reference parameters":
rigid and flexible pads, nonporous and k = 1e-16 … 1e-13 m²), each with the creep test
and its fits, the direct impedance K*(ω) and the load curve h_o(W), through the runner
every many-case job uses (:func:`porolube.analysis.runner.run_tasks`).  Each case writes
its own folder, ``cases/<name>/``, with the files ``porolube run`` writes; this module
then reads what it needs back from those files (``result.json`` and the CSVs), so the
tables, figures and report (:mod:`porolube.report.report`) are built from exactly what
a user can open, never from objects that exist only in a worker.

The published values (the study's Tables 2 and 4) ship as package data,
``porolube/data/published.json``, with their citation.

Two modes:

* **default** — the cases' own numerics (the converged resolution of docs/validation.md);
* **quick** — :data:`QUICK`: 40 × 12 cells and a time tolerance ten times looser; the
  differences from the default, measured per quantity and configuration by
  ``benchmarks/reproduce_quick_vs_default.py``, ship as ``porolube/data/quick_bounds.json``
  and are stated wherever quick values are shown.

References
----------
docs/theory.md, "Configurations", "Reference parameters", "Steady state", "Creep test", "Fractional Kelvin–Voigt models"; docs/reproduce.md.  P. A. Smyth and I. Green, ASME J. Tribol. 140 (2018) 041703.
"""
from __future__ import annotations

import datetime as _dt
import json
import math
import os
import time
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from porolube.analysis.runner import CaseOutcome, CaseTask, run_tasks
from porolube.errors import UserInputError
from porolube.io.published import (  # noqa: F401 - the study's data, re-exported for its users
    COMPARE_OMEGAS_RAD_S,
    COMPARE_TIMES_S,
    QUICK,
    QuickSettings,
    published,
    published_chain,
    published_elements,
    published_entry,
    published_micrometres_in_m,
    quick_bounds,
    stated_bound,
)

__all__ = [
    "CONFIGURATIONS", "STUDY_ANALYSES", "QuickSettings", "QUICK", "study_cases", "study_tasks",
    "CaseRecord", "Study", "run_study", "study_cluster", "map_on", "read_study", "read_case", "published",
    "published_entry",
    "published_chain", "case_quantities", "quantity_differences", "quick_bounds",
]

#: The reference configurations, in the order of the study's tables (reference-case names).
CONFIGURATIONS: tuple[str, ...] = (
    "rigid_nonporous", "rigid_porous_k1e-16", "rigid_porous_k1e-15", "rigid_porous_k1e-14",
    "rigid_porous_k1e-13",
    "flexible_nonporous", "flexible_porous_k1e-16", "flexible_porous_k1e-15", "flexible_porous_k1e-14",
    "flexible_porous_k1e-13",
)

#: What every configuration runs: the creep test with its fits (one element and automatic),
#: the direct K*(ω) and the load curve (cheap: 0.1–2 s a case, measured).
STUDY_ANALYSES: tuple[str, ...] = ("creep", "harmonic", "load_curve")

#: Where the case folders go inside the output folder.
CASES_FOLDER = "cases"


def study_cases(quick: bool = False, names: tuple[str, ...] = CONFIGURATIONS) -> tuple:
    """The reference cases of the study, with the quick numerics if asked (Case records)."""
    from porolube.io.case import apply_overrides, reference_case

    cases = []
    for name in names:
        case = reference_case(name)
        cases.append(apply_overrides(case, QUICK.overrides(case)) if quick else case)
    return tuple(cases)


def study_tasks(out_dir: str | Path, quick: bool = False, names: tuple[str, ...] = CONFIGURATIONS,
                plots: bool | None = None) -> list[CaseTask]:
    """One :class:`CaseTask` per configuration, each writing ``out_dir/cases/<name>/``."""
    base = Path(out_dir) / CASES_FOLDER
    tasks = []
    for name, reference, case in zip(names, study_cases(False, names), study_cases(quick, names)):
        inputs = {"reference_case": name, "reproduce_mode": "quick" if quick else "default",
                  "overrides": QUICK.overrides(reference) if quick else [], "analyses": list(STUDY_ANALYSES)}
        tasks.append(CaseTask(key=name, case=case, analyses=STUDY_ANALYSES, out_dir=str(base / name),
                              plots=plots, inputs=inputs))
    return tasks


# --------------------------------------------------------------------------- a case read back

def read_table(path: str | Path) -> dict[str, np.ndarray]:
    """A CSV written by porolube (header on line 1, numbers below) as {column: array}."""
    path = Path(path)
    with path.open(encoding="utf-8") as fh:
        header = fh.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.size == 0:
        return {k: np.empty(0) for k in header}
    return {k: data[:, i] for i, k in enumerate(header)}


#: The CSVs a case folder may hold that the study reads (stem).
TABLES = ("creep", "creep_balances", "spectra", "spectra_direct", "spectra_fitted_vs_direct", "fit_error",
          "profiles", "profiles_vs_rigid", "load_curve")


def _element_stiffness(element: dict) -> float:
    """K_f of a fitted element, whatever unit suffix the fit record gives it (N/m² per depth here)."""
    for key in ("K_f_N_per_m2", "K_f_N_per_m"):
        if key in element:
            return float(element[key])
    raise KeyError("a fitted element without K_f")


@dataclass(frozen=True, eq=False)
class CaseRecord:
    """One configuration as read back from its folder.

    Attributes
    ----------
    name : str — the reference-case name (the folder's name)
    folder : Path
    record : dict — ``result.json``
    tables : dict — CSV stem → {column: array} (SI, names from :mod:`porolube.io.names`)
    seconds : float or None — wall time of the case's task (s), when it was run now
    fit_two : dict or None — a two-element fit of ``creep.csv`` (the study's model for the
        flexible pads), in the layout of ``result.json``'s ``fit``; flexible pads only
    """

    name: str
    folder: Path
    record: dict
    tables: dict = field(default_factory=dict, repr=False)
    seconds: float | None = None
    fit_two: dict | None = field(default=None, repr=False)

    @property
    def case(self) -> dict:
        """The resolved case (SI), as recorded in ``result.json``."""
        return self.record["inputs"]["resolved_case"]

    @property
    def kind(self) -> str:
        return self.case["pad"]["kind"]

    @property
    def configuration(self) -> str:
        return self.record["configuration"]

    @property
    def permeability(self) -> float:
        return float(self.case["pad"]["permeability"])

    @property
    def status(self) -> str:
        return self.record["status"]

    @property
    def load(self) -> float:
        """The case's load W (N/m per unit depth)."""
        return float(self.case["operation"]["load"])

    @property
    def steady(self) -> dict | None:
        return self.record.get("steady")

    @property
    def h_o(self) -> float | None:
        """Outlet film at W (m), None without a steady state."""
        return None if self.steady is None else float(self.steady["h_o_m"])

    @property
    def linear(self) -> dict | None:
        return self.record.get("linear")

    @property
    def fit(self) -> dict | None:
        """The automatic fit (BIC), the run's fit."""
        return self.record.get("fit")

    @property
    def fit_one(self) -> dict | None:
        return self.record.get("fit_one_element")

    @property
    def load_curve(self) -> dict | None:
        return self.record.get("load_curve")

    @property
    def capacity(self) -> float | None:
        """Load capacity from the load curve (N/m), None if the branch has none in its range."""
        lc = self.load_curve
        return None if lc is None or lc.get("capacity_N_per_m") is None else float(lc["capacity_N_per_m"])

    @property
    def failure(self) -> dict | None:
        return self.record.get("failed_step")

    @property
    def no_steady_state(self) -> bool:
        """No steady state at W because the bearing's load capacity is below W: a result, not a failure."""
        cap = self.capacity
        return self.steady is None and cap is not None and cap < self.load

    @property
    def as_expected(self) -> bool:
        """Complete, or without a steady state because the capacity is below W."""
        return self.status == "complete" or (self.no_steady_state and self.failure is not None
                                             and self.failure["step"] == "steady")

    def table(self, stem: str) -> dict[str, np.ndarray] | None:
        return self.tables.get(stem)

    def elements(self, which: str = "fit") -> list[dict]:
        """Fitted elements ({K_f, nu_s, alpha, …}, by ν) of "fit", "fit_one" or "fit_two"; [] if none."""
        fit = {"fit": self.fit, "fit_one": self.fit_one, "fit_two": self.fit_two}[which]
        if fit is None or not fit.get("success", False):
            return []
        return [dict(e, K_f=_element_stiffness(e)) for e in fit["elements"]]

    def chain(self, which: str = "fit"):
        """The fitted chain of ``which`` as a :class:`porolube.rheology.Chain`, or None."""
        from porolube.rheology.models import Chain, FractionalKelvinVoigt

        els = self.elements(which)
        return Chain(FractionalKelvinVoigt(e["K_f"], e["nu_s"], e["alpha"]) for e in els) if els else None


def _fit_two(record: dict, creep: dict | None) -> dict | None:
    """A two-element fit of the creep curve (the study's model for flexible pads), or None."""
    if creep is None or record.get("creep") is None or not record["creep"].get("success"):
        return None
    from porolube.rheology.fitting import fit_chain

    return fit_chain(creep["time_s"], creep["compliance_m2_per_N"], 2, units="m2/N").to_dict()


def read_case(folder: str | Path, seconds: float | None = None, fit_two: bool | None = None) -> CaseRecord:
    """Read one case's folder back (``result.json`` and its CSVs).

    Parameters
    ----------
    folder : path — a folder written by ``porolube run`` (or by a study's task)
    seconds : float, optional — the task's wall time (s)
    fit_two : bool, optional — also fit two elements to ``creep.csv``; default: flexible pads

    Raises
    ------
    UserInputError — the folder holds no readable ``result.json``
    """
    folder = Path(folder)
    try:
        record = json.loads((folder / "result.json").read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise UserInputError(f"{folder}: no readable result.json ({exc})") from None
    tables = {stem: read_table(folder / f"{stem}.csv") for stem in TABLES if (folder / f"{stem}.csv").is_file()}
    kind = record["inputs"]["resolved_case"]["pad"]["kind"]
    two = _fit_two(record, tables.get("creep")) if (kind == "flexible" if fit_two is None else fit_two) else None
    return CaseRecord(folder.name, folder, record, tables, seconds, two)


# --------------------------------------------------------------------------- the study

@dataclass(frozen=True, eq=False)
class Study:
    """Every configuration of one ``porolube reproduce`` run, read back.

    Attributes
    ----------
    cases : tuple of CaseRecord — in the order of :data:`CONFIGURATIONS`
    quick : bool — run with :data:`QUICK`
    workers : int — worker processes (0: in this process)
    seconds : float — wall time of running the cases (s)
    date_utc : str
    outcomes : tuple of CaseOutcome — as the runner returned them (status, exit status, error)
    """

    cases: tuple[CaseRecord, ...]
    quick: bool
    workers: int
    seconds: float
    date_utc: str
    outcomes: tuple = field(default=(), repr=False)

    def case(self, name: str) -> CaseRecord:
        for c in self.cases:
            if c.name == name:
                return c
        raise KeyError(name)

    @property
    def rigid(self) -> tuple[CaseRecord, ...]:
        return tuple(c for c in self.cases if c.kind == "rigid")

    @property
    def flexible(self) -> tuple[CaseRecord, ...]:
        return tuple(c for c in self.cases if c.kind == "flexible")

    @property
    def mode(self) -> str:
        return "quick" if self.quick else "default"

    @property
    def settings(self) -> str:
        """What the numerics were, in one line."""
        return ("quick run: " + QUICK.describe()) if self.quick else \
            "default run: the cases' own numerics (the converged resolution of docs/validation.md)"

    @property
    def exit_status(self) -> int:
        """0 when every case ended as expected; else the worst of 1 (check), 3 (solver), 4 (error)."""
        worst = 0
        names = {c.name for c in self.cases}
        for o in self.outcomes:
            if o.status == "error" or o.key not in names:
                worst = max(worst, 4)
            elif not self.case(o.key).as_expected:
                worst = max(worst, o.exit_status if o.exit_status in (1, 3) else 4)
        return worst


def _expected_cost_rank(case) -> int:
    """0 for the slowest cases (flexible porous pads with a steady state), then flexible nonporous, then the rest."""
    if case.pad.kind != "flexible":
        return 3
    if case.pad.permeability >= 1e-13:
        return 2  # no steady state at the reference load: the load curve only
    return 0 if case.pad.permeability > 0 else 1


#: The workers of a study's cluster: one case per core, one BLAS thread per case (as the runner's).
ONE_THREAD = {k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}


@contextmanager
def study_cluster(workers: int | None = None):
    """A Dask LocalCluster on loopback for one study, as :func:`run_tasks` makes its own.

    The study keeps it for the cases (``run_tasks(..., scheduler=…)``), then reads the case
    folders back and draws its figures on the same warm workers.  Yields the scheduler
    address, or None for ``workers=0`` (everything in this process).
    """
    from porolube.analysis.runner import default_workers

    n = default_workers() if workers is None else int(workers)
    if n == 0:
        yield None
        return
    from dask.distributed import LocalCluster

    saved = {k: os.environ.get(k) for k in ONE_THREAD}
    os.environ.update(ONE_THREAD)
    try:
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                               dashboard_address=None, silence_logs=40)
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


def map_on(scheduler: str | None, fn, *iterables, **kwargs) -> list:
    """``[fn(*args, **kwargs) for args in zip(*iterables)]``, on the cluster at ``scheduler`` if given."""
    if scheduler is None:
        return [fn(*args, **kwargs) for args in zip(*iterables)]
    from dask.distributed import Client

    with Client(scheduler) as client:
        # each shared value goes to every worker once (a one-item list: scatter splits dicts and lists)
        shared = {k: client.scatter([v], broadcast=True)[0] for k, v in kwargs.items()}
        return client.gather(client.map(fn, *iterables, pure=False, **shared))


def run_study(out_dir: str | Path, quick: bool = False, workers: int | None = None,
              on_outcome: Callable[[CaseOutcome], None] | None = None,
              names: tuple[str, ...] = CONFIGURATIONS, plots: bool | None = None,
              scheduler: str | None = None) -> Study:
    """Run every configuration into ``out_dir/cases/`` and read the folders back.

    Parameters
    ----------
    out_dir : path — the study's output folder (checked by the caller)
    quick : bool — the coarser :data:`QUICK` numerics
    workers : int, optional — worker processes (default: one per core; 0: in this process)
    on_outcome : callable, optional — called with each case's outcome as it finishes
    names : tuple of str — the configurations (default: all ten)
    plots : bool, optional — the cases' own figures (default: the cases' ``output.plots``)
    scheduler : str, optional — a running cluster (:func:`study_cluster`) to use; then the case
        folders are read back (and their two-element fits made) on its workers too

    Returns
    -------
    Study — a case whose task raised is left out of ``cases`` (its outcome says why)
    """
    from porolube.analysis.runner import default_workers

    tasks = study_tasks(out_dir, quick, names, plots)
    n_workers = (default_workers() if workers is None else int(workers))
    date = _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")
    # the longest cases first, so that no worker is left with one at the end (outcomes keep the given order)
    order = sorted(range(len(tasks)), key=lambda i: _expected_cost_rank(tasks[i].case))
    t0 = time.perf_counter()
    done = run_tasks([tasks[i] for i in order], workers=n_workers, scheduler=scheduler, on_outcome=on_outcome)
    seconds = time.perf_counter() - t0
    outcomes = [o for _, o in sorted(zip(order, done), key=lambda pair: pair[0])]
    kept = [o for o in outcomes if o.status != "error"]
    cases = tuple(map_on(scheduler, read_case, [o.out_dir for o in kept], [o.seconds for o in kept]))
    return Study(cases, quick, min(n_workers, len(tasks)), seconds, date, tuple(outcomes))


def read_study(out_dir: str | Path, names: tuple[str, ...] = CONFIGURATIONS) -> Study:
    """A study from the case folders an earlier run left in ``out_dir/cases/`` (nothing is run)."""
    base = Path(out_dir) / CASES_FOLDER
    cases = tuple(read_case(base / n) for n in names if (base / n / "result.json").is_file())
    if not cases:
        raise UserInputError(f"{base}: no case folders with a result.json")
    quick = {c.record["inputs"].get("reproduce_mode") for c in cases} == {"quick"}
    outcomes = tuple(CaseOutcome(c.name, c.name, c.status, c.record, 0 if c.as_expected else 3,
                                 float(c.record["timings"]["total_s"]), None, str(c.folder)) for c in cases)
    date = min(c.record["provenance"]["date_utc"] for c in cases)
    return Study(cases, quick, 0, math.nan, date, outcomes)


# --------------------------------------------------------------------------- quick against default

#: Quantities compared by an absolute difference (dimensionless orders and counts); the rest
#: are compared relative to the default value.
ABSOLUTE_QUANTITIES = ("alpha", "n_elements")


def _interp_log(x: np.ndarray, y: np.ndarray, at: float) -> float | None:
    """y at ``at`` by linear interpolation in log x (None outside the sampled range)."""
    keep = x > 0
    x, y = x[keep], y[keep]
    if x.size < 2 or not (x[0] <= at <= x[-1]):
        return None
    return float(np.interp(np.log(at), np.log(x), y))


def case_quantities(c: CaseRecord) -> dict[str, float]:
    """The numbers of one case that the study reports, by a short quantity key.

    h_o; linear K and B; the one-element fit (rigid pads) and the automatic fit (its element
    count, and each element's K_f, ν, α in order of ν); C(t) at :data:`COMPARE_TIMES_S`; the
    direct K′, K″ at :data:`COMPARE_OMEGAS_RAD_S`; the load capacity.
    """
    q: dict[str, float] = {}
    if c.h_o is not None:
        q["h_o"] = c.h_o
    if c.linear is not None:
        q["K"] = float(c.linear["stiffness_N_per_m2"])
        q["B"] = float(c.linear["damping_Ns_per_m2"])
    fits = (("fit_one", "1 el."),) if c.kind == "rigid" else ()
    for which, tag in fits + (("fit", "auto"),):
        els = c.elements(which)
        if not els:
            continue
        if which == "fit":
            q["n_elements (auto)"] = float(len(els))
        for i, e in enumerate(els, 1):
            suffix = f" ({tag})" if which == "fit_one" else f"_{i} ({tag})"
            q[f"K_f{suffix}"], q[f"nu{suffix}"], q[f"alpha{suffix}"] = e["K_f"], float(e["nu_s"]), float(e["alpha"])
    creep = c.table("creep")
    if creep is not None:
        for t in COMPARE_TIMES_S:
            v = _interp_log(creep["time_s"], creep["compliance_m2_per_N"], t)
            if v is not None:
                q[f"C({t:g} s)"] = v
    direct = c.table("spectra_direct")
    if direct is not None:
        for w in COMPARE_OMEGAS_RAD_S:
            for part, col in (("K′", "storage_N_per_m2"), ("K″", "loss_N_per_m2")):
                v = _interp_log(direct["omega_rad_s"], direct[col], w)
                if v is not None:
                    q[f"{part}({w:g} rad/s)"] = v
    if c.capacity is not None:
        q["capacity"] = c.capacity
    return q


def _absolute(key: str) -> bool:
    return key.split("_")[0].split(" ")[0] in ABSOLUTE_QUANTITIES or key.startswith("n_elements")


def quantity_differences(quick: dict[str, float], default: dict[str, float]) -> dict[str, float]:
    """|quick − default|, relative to |default| except for α and element counts (absolute).

    Element parameters are compared only where both fits have the same number of elements.
    """
    same_n = quick.get("n_elements (auto)") == default.get("n_elements (auto)")
    out = {}
    for key, d in default.items():
        if key not in quick or ("(auto)" in key and not key.startswith("n_") and not same_n):
            continue
        diff = abs(quick[key] - d)
        out[key] = diff if _absolute(key) else (diff / abs(d) if d != 0 else math.inf)
    return out


