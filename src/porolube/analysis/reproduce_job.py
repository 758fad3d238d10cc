"""What ``porolube reproduce`` (and ``porolube demo``) does: run the study, write its report, say so.

:func:`reproduce` checks the output folder, runs every configuration in parallel
(:func:`porolube.analysis.reproduce.run_study`) with a progress display across the cases
(rich, on a terminal; a line per case otherwise), writes the tables, figures and report
(:func:`porolube.report.report.write_report`) and prints a one-screen summary.  Its return
value is the command's exit status: 0 when every configuration ended as expected (complete,
or without a steady state because its load capacity is below W: a result, not a failure),
otherwise 1 (a failed check), 3 (a solver found no solution) or 4 (an internal error in a case).

References
----------
docs/reproduce.md.
"""
from __future__ import annotations

import functools
import sys
import time
from collections.abc import Callable
from pathlib import Path

from porolube.analysis.reproduce import CONFIGURATIONS, map_on, run_study, study_cluster
from porolube.analysis.runner import default_workers
from porolube.io.published import published_entry
from porolube.report.report import write_report

__all__ = ["reproduce", "StudyProgress", "summary_lines"]


def _print(text: str, err: bool = False) -> None:
    stream = sys.stderr if err else sys.stdout
    stream.write(text.rstrip("\n") + "\n")
    stream.flush()


class StudyProgress:
    """Progress across the cases: a rich bar on a terminal (stderr), else one line per finished case."""

    def __init__(self, total: int, say: Callable[..., None] = _print, tty: bool | None = None):
        self.total, self.done, self.say = total, 0, say
        self.t0 = time.perf_counter()
        self.bar = None
        if sys.stderr.isatty() if tty is None else tty:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self.bar = Progress(TextColumn("reproduce"), BarColumn(), MofNCompleteColumn(),
                                TextColumn("{task.fields[last]}"), TimeElapsedColumn(),
                                console=Console(stderr=True), transient=True)

    def __enter__(self):
        if self.bar is not None:
            self.bar.__enter__()
            self.task = self.bar.add_task("cases", total=self.total, last="")
        return self

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.__exit__(*exc)
        return False

    def __call__(self, outcome) -> None:
        self.done += 1
        line = f"{outcome.case_name}: {outcome.status} ({outcome.seconds:.1f} s)"
        if self.bar is not None:
            self.bar.update(self.task, advance=1, last=line)
        else:
            self.say(f"[{self.done}/{self.total}] {line}", err=True)


def _status(c) -> str:
    return "no steady state" if c.no_steady_state else c.status


def _rel(ours, theirs) -> str:
    return "" if ours is None or theirs is None else f" ({100 * (ours / theirs - 1):+.1f} %)".replace("-", "−")


def summary_lines(study, out: str | Path, report_s: float | None = None) -> list[str]:
    """The one-screen summary: a line per configuration, then where the tables and report are."""
    out = Path(out)
    wall = f" in {study.seconds:.1f} s" if study.seconds == study.seconds else ""
    wall += "" if report_s is None else f" (+ {report_s:.1f} s for the report)"
    where = "in this process" if study.workers == 0 else f"on {study.workers} worker process(es)"
    lines = [f"porolube reproduce ({study.settings}): {len(study.cases)} configurations{wall} {where}",
             "  (our value, and in brackets its difference from the published one)",
             f"  {'case':<24} {'status':<16} {'h_o (µm)':<18} fit",]
    for c in study.cases:
        pub = published_entry(c.name) or {}
        h = "—" if c.h_o is None else f"{c.h_o * 1e6:.4g}" + _rel(c.h_o * 1e6, pub.get("h_o_um"))
        if c.no_steady_state:
            fit = f"load capacity {c.capacity:.4g} N/m < W = {c.load:g} N/m"
        elif c.kind == "rigid" and c.elements("fit_one"):
            e = c.elements("fit_one")[0]
            fit = (f"1 el.: K_f {e['K_f']:.4g} N/m²{_rel(e['K_f'], pub.get('K_f_N_per_m'))}, "
                   f"ν {float(e['nu_s']):.4g} s{_rel(float(e['nu_s']), pub.get('nu_s'))}, α {float(e['alpha']):.4f}")
        elif c.elements("fit"):
            els = c.elements("fit")
            fit = f"auto: {len(els)} el., ν = " + ", ".join(f"{float(e['nu_s']):.3g}" for e in els) + " s"
        else:
            fit = (c.failure or {}).get("message", "—")[:60]
        lines.append(f"  {c.name:<24} {_status(c):<16} {h:<18} {fit}")
    missing = [o for o in study.outcomes if o.status == "error"]
    for o in missing:
        lines.append(f"  {o.case_name:<24} {'error':<16} {(o.error or '').strip().splitlines()[-1][:80]}")
    lines += [f"tables: {out / 'table_rigid.md'}, {out / 'table_flexible.md'} (and .csv)",
              f"report: {out / 'report.html'} (self-contained: open it in a browser) and {out / 'report.md'}",
              f"cases:  {out / 'cases'}/<name>/ (the files of porolube run)"]
    return lines


def reproduce(out: str | Path, quick: bool = False, workers: int | None = None,
              say: Callable[..., None] = _print, names: tuple[str, ...] = CONFIGURATIONS,
              progress: bool | None = None, case_figures: bool = False, style: str | None = None) -> int:
    """Run the study into ``out`` and write its report; returns the exit status (module docstring).

    Parameters
    ----------
    out : path — the output folder (made if needed; its earlier report files are replaced)
    quick : bool — the coarser :data:`porolube.analysis.reproduce.QUICK` numerics
    workers : int, optional — worker processes (default: one per core; 0: in this process)
    say : callable — ``say(line, err=False)`` prints a whole line
    names : tuple of str — the configurations (default: all ten)
    progress : bool, optional — force the rich progress bar on or off (default: on a terminal)
    case_figures : bool — also draw each case's own ``porolube run`` figures in its folder (about
        ten a case, 1–2 s of CPU each: as much as a rigid case's computation several times over);
        by default the case folders hold the data files and the study's figures cover them
    style : str, optional — the study's figures: ``paper`` (default) or ``screen``
    """
    from porolube.io.folder import check_output_folder

    target = check_output_folder(out)
    n = default_workers() if workers is None else int(workers)
    with study_cluster(min(n, len(names))) as scheduler:
        with StudyProgress(len(names), say, tty=progress) as bar:
            study = run_study(target, quick=quick, workers=n, on_outcome=bar, names=names, plots=case_figures,
                              scheduler=scheduler)
        t0 = time.perf_counter()
        write_report(study, target, map_fn=functools.partial(map_on, scheduler), style=style)
        report_s = time.perf_counter() - t0
    for line in summary_lines(study, target, report_s):
        say(line)
    return study.exit_status
