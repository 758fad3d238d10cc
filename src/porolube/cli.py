"""The ``porolube`` command line: parse → load_case → run → write_outputs → print.

Exit status (docs/errors.md):

====  =====================================================================
code  meaning
====  =====================================================================
0     finished, every check passed
1     finished with a failed check (a fit): everything written and marked
2     bad input or usage: one line naming the key, line, option or range
3     a solver found no solution: diagnostics printed, what was computed kept
4     internal error: one line; the traceback in ``error.log`` (``--debug`` shows it)
5     the results could not be written (disk or quota full, a file-size limit):
      one line naming the folder and the bytes needed; what was computed is kept
      in a folder the line names
130   interrupted (SIGINT or SIGTERM): what was computed is kept, marked partial
====  =====================================================================

No traceback reaches the terminal in any case.  Messages are written as whole lines
(never wrapped to the terminal width), so a script can read them.
"""
from __future__ import annotations

import signal
import sys
import warnings
from pathlib import Path

import typer

from porolube.errors import ConvergenceError, OutputSpaceError, RunInterrupted, UserInputError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,
    help="Biomimetic poroviscoelastic thrust bearings: steady state, creep, fits, storage and loss.",
)

#: the command's output folder once it is known: where error.log goes on an internal error
_STATE: dict = {"out": None, "debug": False}

EXIT_OK, EXIT_CHECK, EXIT_USAGE, EXIT_SOLVER, EXIT_INTERNAL, EXIT_INTERRUPTED = 0, 1, 2, 3, 4, 130
EXIT_NO_SPACE = 5

#: --force: what it allows, for every command that writes a folder.
FORCE_HELP = ("write into a folder that holds another command's files (replacing them) or files porolube did "
              "not write (left beside)")
STYLE_HELP = ("figures: paper (no titles; the caption in the files' metadata, a run's status in a corner note) or "
              "screen (the caption above the axes)")


def _style(text: str) -> str:
    """``--style``: one of porolube.report.style.STYLES (checked before anything is computed)."""
    from porolube.report.style import STYLES

    if text not in STYLES:
        raise UserInputError(f"--style must be one of {', '.join(STYLES)}, got {text!r}")
    return text


def _warn(text: str) -> None:
    _say(text, err=True)


def _say(text: str, err: bool = False) -> None:
    """One message, as whole lines (no terminal wrapping)."""
    stream = sys.stderr if err else sys.stdout
    stream.write(text.rstrip("\n") + "\n")
    stream.flush()
    if err and text.startswith("interrupted"):
        _STATE["interrupt_said"] = True


def _version(value: bool) -> None:
    if value:
        from porolube.io.provenance import package_version

        _say(f"porolube {package_version()}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="print the version"),
    debug: bool = typer.Option(False, "--debug", help="show the traceback of an internal error"),
) -> None:
    """porolube: simulate cartilage-like thrust bearings and fit their creep."""
    _STATE["debug"] = debug


class _Progress:
    """A creep progress bar on a terminal (rich), nothing otherwise."""

    def __init__(self, t_start: float):
        self.t_start = t_start
        self.bar = None
        if sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

            self.bar = Progress(TextColumn("creep"), BarColumn(), TextColumn("t = {task.fields[t]:.3e} s"),
                                TimeElapsedColumn(), console=Console(stderr=True), transient=True)

    def __enter__(self):
        if self.bar is not None:
            self.bar.__enter__()
            self.task = self.bar.add_task("creep", total=1.0, t=0.0)
        return self

    def __exit__(self, *exc):
        if self.bar is not None:
            self.bar.__exit__(*exc)
        return False

    def __call__(self, t: float, t_expected: float) -> None:
        if self.bar is None:
            return
        import math

        span = math.log(max(t_expected, 10.0 * self.t_start) / self.t_start)
        self.bar.update(self.task, completed=min(1.0, math.log(max(t, self.t_start) / self.t_start) / span), t=t)


def _load_case(case_file: str, settings: list[str]):
    """(Case, CaseInputs); each InputWarning (a setting that does not apply) as one line."""
    from porolube.io.case import load_case_with_inputs

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        case, inputs = load_case_with_inputs(case_file, settings)
    for w in caught:
        if issubclass(w.category, UserWarning):
            _say(f"warning: {w.message}", err=True)
    return case, inputs


def _print_failure(result) -> None:
    f = result.failure
    if f.kind == "interrupted":
        _say(f"interrupted: {f.message}", err=True)
        return
    label = {"check": "check failed", "solver": "solver failed"}[f.kind]
    _say(f"{label}: {f.step}: {f.message}", err=True)
    for key, value in f.diagnostics.items():
        if isinstance(value, (int, float, str, bool)) or value is None:
            _say(f"  {key}: {value}", err=True)


@app.command("run")
def run_command(
    case_file: str = typer.Argument(..., metavar="CASE.toml", help="case file (see cases/)"),
    out: str = typer.Option(None, "--out", help="output folder (default: the case's output.directory)"),
    settings: list[str] = typer.Option(None, "--set", help="override a case value, KEY=VALUE (repeatable)"),
    method: str = typer.Option(
        None, "--method",
        help="creep (creep test + fit; the default), harmonic (direct K*(ω) only), both, or history (the case's "
             "[history]; the default when the case has one)",
    ),
    load_curve: bool = typer.Option(
        False, "--load-curve",
        help="trace h_o(W) from light loads up to the load capacity (instead of the creep test, unless --method "
             "is given too)",
    ),
    no_plots: bool = typer.Option(False, "--no-plots", help="write no figures (batch use)"),
    accuracy: str = typer.Option(
        None, "--accuracy", metavar="REL",
        help="refine the mesh until every headline number's error estimate is at most REL (1%, 0.5 %, 0.01)",
    ),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
    style: str = typer.Option("paper", "--style", help=STYLE_HELP),
) -> None:
    """Run a case: steady state, creep test, fits and spectra; write results and plots."""
    from porolube.analysis.run import METHODS, resolve_analyses
    from porolube.io.folder import check_output_folder, folder_lock

    if method is not None and method not in METHODS:
        raise UserInputError(f"--method must be one of {', '.join(METHODS)}, got {method!r}")
    style = _style(style)
    case, case_inputs = _load_case(case_file, settings or [])
    # a case with a [history] runs it unless --method says otherwise (docs/transient.md)
    default = ["history"] if case.history.kind != "none" else ["creep"]
    analyses = list(METHODS[method]) if method is not None else ([] if load_curve else default)
    if load_curve:
        analyses.append("load_curve")
    analyses = resolve_analyses(analyses)
    wanted = None if accuracy is None else relative_accuracy(accuracy)
    from porolube.coupled.film_check import check_film_mesh

    check_film_mesh(case)  # before the output folder is made
    option = "--out" if out is not None else "output.directory"
    target = check_output_folder(out if out is not None else case.output.directory, option, kind="run", force=force,
                                 warn=_warn)
    _STATE["out"] = target
    inputs = {**case_inputs.to_dict(), "analyses": list(analyses)}
    if wanted is not None:
        inputs["accuracy"] = accuracy
    with folder_lock(target, option):
        _run_and_write(case, analyses, target, inputs, plots=False if no_plots else None, accuracy=wanted,
                       style=style)


def _run_and_write(case, analyses, target: Path, inputs: dict, plots=None, accuracy=None, style=None) -> None:
    from porolube.analysis.run import run
    from porolube.io.outputs import write_outputs

    interrupted = False
    try:
        with _Progress(case.numerics.t_start) as bar:
            result = run(case, analyses, progress=bar, inputs=inputs, accuracy=accuracy)
    except RunInterrupted as exc:
        result, interrupted = exc.partial, True
    if interrupted and result.steady is None and result.load_curve is None:
        _say(NOTHING_WRITTEN, err=True)
        raise typer.Exit(EXIT_INTERRUPTED)
    earlier = target
    if interrupted:
        target = _beside_a_complete_run(target)
    try:
        files = write_outputs(result, target, plots=plots, style=style)
    except KeyboardInterrupt:
        # interrupted while drawing the figures: keep the data files, without figures, marked
        from porolube.io.folder import held_signals

        result = result.with_failure("interrupted", "stopped by SIGINT or SIGTERM while the figures were drawn: "
                                     "the data files are written, the figures are not", kind="interrupted")
        with held_signals():
            target = _beside_a_complete_run(target)
            files = write_outputs(result, target, plots=False)
        interrupted = True
    _say(f"{result.summary(failure=False)}; {len(files)} files in {target}")
    for line in result.warnings:
        _say(f"warning: {line}", err=True)
    if result.failure is not None:
        _print_failure(result)
    if target != earlier:
        _say(f"interrupted: the complete earlier results in {earlier} are kept; this run's partial results are in "
             f"{target}", err=True)
    raise typer.Exit(EXIT_INTERRUPTED if interrupted else result.exit_status)


def _beside_a_complete_run(target: Path) -> Path:
    """Where an interrupted run's partial set goes: ``target``, unless that holds a complete run,
    which a run that did not complete must not replace; then ``<target>-interrupted`` beside it."""
    import json

    from porolube.io.folder import check_output_folder, read_manifest

    manifest = read_manifest(target)
    if manifest.get("state") != "complete" or manifest.get("kind") != "run":
        return target
    try:
        status = json.loads((target / "result.json").read_text(encoding="utf-8")).get("status")
    except (OSError, ValueError, AttributeError):
        return target
    if status != "complete":
        return target
    return check_output_folder(target.with_name(target.name + "-interrupted"), kind="run", warn=_warn)


# --- fit: creep models fitted to a creep CSV -------------------------------
from porolube.cli_options import fit_options, material_options, number as _number, relative_accuracy  # noqa: E402,E501


def _write_fit_files(target: Path, files: dict[str, bytes]) -> None:
    """Write the fit's files into ``target`` as one set (the folder holds one run)."""
    from porolube.io.folder import commit_files

    commit_files(target, files, kind="fit")


def _fit_and_write(data, options: dict, target: Path, plots: bool = True) -> None:
    """Fit ``data`` (CreepData) with ``options``, write its files into ``target``, print the report;
    exit 1 (after writing, marked ``success: false``) if the fit fails its checks."""
    from porolube.analysis.fit_creep import fit_creep
    from porolube.io.fit_files import fit_output_files

    result = fit_creep(data, **options)
    files = fit_output_files(result, plots=plots)
    _write_fit_files(target, files)
    _say(result.report())
    _say(f"wrote {', '.join(n for n in files if not n.endswith(('.png', '.pdf')))}"
         f"{' and figures' if plots else ''} in {target}")
    if not result.success:
        _say(f"check failed: fit: {result.fit.message}", err=True)
        raise typer.Exit(EXIT_CHECK)


def _fit_material_and_write(data: list, options: dict, material: dict, target_of, plots: bool) -> None:
    """Fit one model to every data file read, write the files, print the report; exit 1 when the
    fit fails its checks (everything written, marked ``success: false``)."""
    from porolube.analysis.fit_data import check_joint, fit_data
    from porolube.io.data_fit_files import data_fit_files

    n = options["elements"] if options["elements"] != "auto" else None
    model = "auto" if options["model"] == "auto" else options["model"]
    check_joint(data, material["weights"])
    target = target_of()
    result = fit_data(data, material["weights"], model=model, elements=n, fix=options["fix"],
                      bounds=options["bounds"], loss=options["loss"], f_scale=options["f_scale"])
    written = data_fit_files(result, plots=plots)
    _write_fit_files(target, written)
    _say(result.report())
    _say(f"wrote {', '.join(n for n in written if not n.endswith(('.png', '.pdf')))}"
         f"{' and figures' if plots else ''} in {target}")
    if not result.success:
        _say(f"check failed: fit: {result.fit.message}", err=True)
        raise typer.Exit(EXIT_CHECK)


def _is_plain_creep(files, material: dict, options: dict) -> bool:
    """One creep curve with increasing times, no ramp, a chain model: today's creep fitter."""
    from porolube.io.rheo_data import detect_kind
    from porolube.io.table_csv import parse_table
    from porolube.rheology.fitting import MODELS

    if len(files) != 1 or material["ramp_s"][0] is not None or options["model"] not in MODELS:
        return False
    if material["kind"] not in (None, "creep"):
        return False
    try:
        with open(files[0], "rb") as fh:
            head = fh.read(1 << 16)
        table = parse_table(head, files[0])
    except (OSError, UserInputError):
        return True  # the creep reader says what is wrong, as it always has
    try:
        return detect_kind(table.header, table.where, table.header_line, material["kind"]) == "creep"
    except UserInputError:
        return False  # the data reader names the kinds the header fits


@app.command("fit")
def fit_command(
    data_files: list[str] = typer.Argument(
        None, metavar="DATA.csv...",
        help="a creep curve (time_s and compliance_..., or displacement_m with --load-step), a stress relaxation "
             "(time_s, modulus_Pa), an oscillation (omega_rad_s or frequency_Hz, storage_Pa, loss_Pa) or a load "
             "history (time_s, stress_Pa, strain); several files are fitted jointly",
    ),
    model: str = typer.Option("auto", "--model", metavar="MODEL|auto",
                              help="chain, chain+spring, chain+dashpot, chain+spring+dashpot, a family "
                                   "(fractional_maxwell, fractional_zener_solid, ...; docs/fitting.md), or auto "
                                   "(by BIC: the chains for one creep curve, every family and chain otherwise)"),
    elements: str = typer.Option("auto", "--elements", metavar="N|auto", help="number of elements, or choose by BIC"),
    objective: str = typer.Option(None, "--objective", metavar="NAME",
                                  help="scaled, relative or sigma (default: sigma with --sigma-column, else relative "
                                       "where every C > 0, else scaled)"),
    fix: list[str] = typer.Option(None, "--fix", metavar="NAME=VALUE", help="hold a parameter, e.g. alpha_1=1 (repeatable)"),
    bounds: list[str] = typer.Option(None, "--bounds", metavar="NAME=LO:HI",
                                     help="bound a parameter, e.g. nu_1=1e-3:1 (repeatable; an end may be empty)"),
    max_elements: str = typer.Option("4", "--max-elements", metavar="N", help="largest N tried by --elements auto"),
    sigma_column: str = typer.Option(None, "--sigma-column", metavar="NAME", help="column of per-point sigma"),
    time_window: str = typer.Option(None, "--time-window", metavar="T0:T1", help="fit only T0 <= t <= T1 (s)"),
    out: str = typer.Option("porolube-fit-out", "--out", metavar="DIR", help="output folder"),
    load_step: str = typer.Option(
        None, "--load-step", metavar="DW",
        help="load step for displacement_m data: per depth ('12', '12 N/m': m^2/N) or a force ('12 N': m/N)",
    ),
    example: bool = typer.Option(
        False, "--example", help="fit the bundled example creep curve (a stated two-element chain plus noise)"
    ),
    no_plots: bool = typer.Option(False, "--no-plots", help="write no figures (batch use)"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
    robust: bool = typer.Option(False, "--robust", help="down-weight outliers: --loss cauchy"),
    loss: str = typer.Option(None, "--loss", metavar="NAME",
                             help="linear (default), soft_l1, huber, cauchy or arctan (SciPy's robust losses)"),
    f_scale: str = typer.Option(None, "--f-scale", metavar="F",
                                help="residual scale of a robust loss (default: from the residuals' median)"),
    kind: str = typer.Option(None, "--kind", metavar="KIND",
                             help="creep, relaxation, oscillation or history (default: from the header)"),
    ramp: list[str] = typer.Option(None, "--ramp", metavar="DURATION",
                                   help="the load reached its held value over this ramp ('0.5 s'; creep, "
                                        "relaxation); one for every file, or one per file in order ('none')"),
    control: str = typer.Option(None, "--control", metavar="stress|strain",
                                help="a history's controlled signal (default: the piecewise-linear one)"),
    weight: list[str] = typer.Option(None, "--weight", metavar="W",
                                     help="a file's weight in a joint fit (repeatable, one per file, in order)"),
) -> None:
    """Fit a model to creep, relaxation, oscillation or history data; write fit.json, fit_curve.csv, spectra, plots."""
    from porolube.io.creep_csv import parse_load_step, read_creep_csv
    from porolube.io.folder import check_output_folder, folder_lock

    options = fit_options(model, elements, objective, fix, bounds, max_elements, time_window, robust, loss, f_scale)
    if objective == "sigma" and sigma_column is None:
        raise UserInputError("--objective sigma needs --sigma-column NAME (a column of per-point sigma)")
    files = list(data_files or [])
    material = material_options(kind, ramp, control, weight, max(len(files), 1))
    if load_step is not None:
        parse_load_step(load_step)  # a bad value is named before the file is read
    from porolube.rheology.fitting import MODELS

    if (files and not example and not _is_plain_creep(files, material, options)) or (
            example and options["model"] not in MODELS):
        from porolube.io.rheo_data import example_data, read_data_csv

        if objective is not None or time_window is not None:
            raise UserInputError("--objective and --time-window apply to one creep curve fitted with a chain")
        if example and (files or load_step is not None or sigma_column is not None):
            raise UserInputError("--example takes no DATA.csv, --load-step or --sigma-column")
        data = [example_data()] if example else [
            read_data_csv(f, kind=material["kind"], ramp_s=r, control=material["control"], load_step=load_step,
                          sigma_column=sigma_column) for f, r in zip(files, material["ramp_s"])]

        folder = check_output_folder(out, kind="fit", force=force, warn=_warn)
        _STATE["out"] = folder
        with folder_lock(folder):
            _fit_material_and_write(data, options, material, lambda: folder, not no_plots)
        return
    if example:
        if files or load_step is not None or sigma_column is not None:
            raise UserInputError("--example takes no DATA.csv, --load-step or --sigma-column")
        from porolube.rheology.examples import example_creep

        data = example_creep()
    elif not files:
        raise UserInputError("give a DATA.csv to fit, or --example for the bundled example curve")
    else:
        data = read_creep_csv(files[0], load_step=load_step, sigma_column=sigma_column)
    target = check_output_folder(out, kind="fit", force=force, warn=_warn)
    _STATE["out"] = target
    with folder_lock(target):
        _fit_and_write(data, options, target, plots=not no_plots)


# --- reproduce: the whole reference study ----------------------------------------
@app.command("reproduce")
def reproduce_command(
    out: str = typer.Option("porolube-reproduce", "--out", metavar="DIR", help="output folder"),
    quick: bool = typer.Option(
        False, "--quick", help="coarser numerics (40 x 12 cells, looser time steps); the report states how far its "
                               "values are from the default run's",
    ),
    workers: int = typer.Option(
        None, "--workers", metavar="N", min=0, help="worker processes (default: one per core; 0: in this process)",
    ),
    case_figures: bool = typer.Option(
        False, "--case-figures", help="also draw each case's own porolube-run figures in its folder (slower)",
    ),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
    style: str = typer.Option("paper", "--style", help=STYLE_HELP),
) -> None:
    """Run every reference configuration of the study; tables, figures and a report beside the published values."""
    from porolube.analysis.reproduce_job import reproduce
    from porolube.io.folder import check_output_folder, folder_lock

    style = _style(style)
    target = check_output_folder(out, kind="reproduce", force=force, warn=_warn)
    _STATE["out"] = target
    with folder_lock(target):
        status = reproduce(target, quick=quick, workers=workers, say=_say, case_figures=case_figures, style=style)
    raise typer.Exit(status)


# --- demo: the main job on built-in defaults ----------------------------------------------
@app.command("demo")
def demo_command(
    case_name: str = typer.Option(
        None, "--case", metavar="NAME",
        help="run one reference case instead (rigid_nonporous, rigid_porous_k1e-14, flexible_porous_k1e-15, ...)",
    ),
    out: str = typer.Option(None, "--out", metavar="DIR",
                            help="output folder (default: porolube-out; with --case, porolube-out-<NAME>)"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
) -> None:
    """The main job on built-in defaults: the whole reference study, quick (porolube reproduce --quick)."""
    from porolube.io.case import reference_case
    from porolube.io.folder import check_output_folder, folder_lock

    case = None if case_name is None else reference_case(case_name)
    if out is None:  # each demo its own folder: a case's run never replaces the study's report
        out = "porolube-out" if case is None else f"porolube-out-{case_name}"
    target = check_output_folder(out, kind="run" if case is not None else "reproduce", force=force, warn=_warn)
    _STATE["out"] = target
    with folder_lock(target):
        if case is None:
            from porolube.analysis.reproduce_job import reproduce

            status = reproduce(target, quick=True, say=_say)
            _say(f"demo: the quick reference study is in {target}; open {target / 'report.html'}")
            raise typer.Exit(status)
        _run_and_write(case, ("creep",), target, {"reference_case": case_name})


# --- sweep: many cases of one design on Dask, resumable -----------------------------
@app.command("sweep")
def sweep_command(
    sweep_file: str = typer.Argument(None, metavar="SWEEP.toml", help="sweep file (see docs/design-example.md)"),
    out: str = typer.Option(None, "--out", metavar="DIR",
                            help="sweep folder (default: <SWEEP>-out); running again resumes there"),
    workers: int = typer.Option(None, "--workers", metavar="N",
                                help="local Dask workers (default: one per core; 0: in this process, no Dask)"),
    scheduler: str = typer.Option(None, "--scheduler", metavar="ADDRESS",
                                  help="an existing Dask scheduler, e.g. tcp://10.0.0.5:8786 (instead of local workers)"),
    scheduler_timeout: str = typer.Option(None, "--scheduler-timeout", metavar="SECONDS",
                                          help="how long to wait for --scheduler to answer (default 10)"),
    force: bool = typer.Option(False, "--force", help=FORCE_HELP),
    report: str = typer.Option(None, "--report", metavar="DIR",
                               help="redraw the summary figures of the sweep folder DIR from its table; compute nothing"),
) -> None:
    """Run a design sweep (a case per point, keyed by its hash, resumable); write sweep.csv/.parquet and maps."""
    from porolube.analysis.runner import SCHEDULER_TIMEOUT_S, check_scheduler
    from porolube.analysis.sweep import SweepProgress, redraw_report, run_sweep
    from porolube.io.folder import check_output_folder, folder_lock
    from porolube.io.sweep_file import load_sweep

    if report is not None:
        if sweep_file is not None or out is not None or workers is not None or scheduler is not None:
            raise UserInputError("--report DIR redraws an existing sweep's figures; give it alone (no SWEEP.toml, "
                                 "--out, --workers or --scheduler)")
        files = redraw_report(report)
        _say(f"redrew {len(files)} figure files in {Path(report) / 'figures'} from {Path(report) / 'sweep.parquet'}")
        return
    if sweep_file is None:
        raise UserInputError("give a SWEEP.toml to run, or --report DIR to redraw a sweep's figures")
    if workers is not None and workers < 0:
        raise UserInputError(f"--workers must be 0 (in this process) or a number of workers, got {workers}")
    if workers is not None and scheduler is not None:
        raise UserInputError("--workers and --scheduler exclude each other (the scheduler's cluster has its workers)")
    if scheduler_timeout is not None and scheduler is None:
        raise UserInputError("--scheduler-timeout goes with --scheduler ADDRESS")
    wait = SCHEDULER_TIMEOUT_S if scheduler_timeout is None else _number(scheduler_timeout, "--scheduler-timeout",
                                                                           "a number of seconds")
    spec = load_sweep(sweep_file)
    for note in spec.warnings:
        _say(f"warning: {note}", err=True)
    from porolube.analysis.sweep import check_film_meshes

    check_film_meshes(spec)
    if scheduler is not None:
        check_scheduler(scheduler, wait)  # before the folder is made: a wrong address is a usage error
    target = check_output_folder(out if out is not None else f"{Path(sweep_file).stem}-out", "--out", kind="sweep",
                                 force=force, warn=_warn)
    _STATE["out"] = target
    _say(f"sweep {spec.name}: {len(spec.unique_cases())} distinct cases ({len(spec.points)} points), method "
         f"{spec.method}, into {target}")
    with folder_lock(target):
        summary = run_sweep(spec, target, workers=workers, scheduler=scheduler, progress=SweepProgress)
    _say(summary.line())
    if summary.interrupted:
        _say(f"interrupted: {summary.complete + summary.failed} finished cases are kept; run the same command to "
             "resume", err=True)
    elif summary.exit_status:
        _say(f"{summary.failed + summary.errors} cases did not complete; each is recorded in sweep.csv "
             "(status, failed_step, failure_message, diagnostics)", err=True)
    raise typer.Exit(summary.exit_status)


# --- explore: the design explorer in the browser ---------------------------------
#: The explorer's starting design when no --case is given.
EXPLORE_CASE = "flexible_porous_k1e-15"


@app.command("explore")
def explore_command(
    case: str = typer.Option(
        None, "--case", metavar="CASE",
        help=f"starting design: a case file or a reference case (default: {EXPLORE_CASE})",
    ),
    port: int = typer.Option(5006, "--port", metavar="PORT", help="TCP port (0 picks a free one)"),
    host: str = typer.Option("127.0.0.1", "--host", metavar="ADDRESS", help="address to listen on (loopback)"),
    export_dir: str = typer.Option(
        "porolube-explore", "--export-dir", metavar="DIR", help="folder for the page's exports (TOML and CSV)"
    ),
) -> None:
    """Start the design explorer, a local web page: move the pad and operating values, watch K', K'' and B."""
    from pathlib import Path as _Path

    from porolube.explore.export import check_export_folder
    from porolube.explore.server import serve
    from porolube.io.case import reference_case

    if not 0 <= port <= 65535:
        raise UserInputError(f"--port must be 0-65535, got {port}")
    if case is None:
        base = reference_case(EXPLORE_CASE)
    elif case.endswith(".toml") or _Path(case).exists():
        base, _ = _load_case(case, [])  # (Case, CaseInputs)
    else:
        base = reference_case(case)
    check_export_folder(export_dir)
    try:
        serve(base, host=host, port=port, export_dir=export_dir, say=_say, warn=lambda text: _say(text, err=True))
    except KeyboardInterrupt:
        _say("explorer stopped")


def _internal_error(exc: BaseException) -> int:
    import tempfile
    import traceback

    text = "".join(traceback.format_exception(exc))
    folder = _STATE.get("out") or Path(tempfile.gettempdir())
    log = Path(folder) / "error.log"
    try:
        log.write_text(text, encoding="utf-8")
        where = f"the traceback is in {log}"
    except OSError:
        where = "the traceback could not be saved"
    first = str(exc).splitlines()[0] if str(exc) else ""
    _say(f"internal error (please report): {type(exc).__name__}: {first} ({where})", err=True)
    if _STATE.get("debug"):
        _say(text, err=True)
    return EXIT_INTERNAL


def _no_space(folder, reason: str, files: dict[str, bytes] | None) -> int:
    """One line for results that could not be written for want of room; what was computed is kept
    in a folder under the temporary folder (each file that fits there)."""
    from porolube.io.folder import save_elsewhere

    if files is None:
        _say(f"error: cannot write into {folder}: {reason}; free space (or raise the limit) and run the command "
             "again (a sweep resumes where it stopped)", err=True)
        return EXIT_NO_SPACE
    needed = sum(len(d) for d in files.values())
    kept, written = save_elsewhere(files)
    where = (f"the computed results are kept in {kept} ({len(written)} of {len(files)} files)" if kept is not None
             else "there was no room to keep them elsewhere either")
    _say(f"error: cannot write the results into {folder}: {reason}; they need {needed} bytes in {len(files)} files; "
         f"the folder is unchanged; {where}", err=True)
    return EXIT_NO_SPACE


def _usage_error(exc: Exception) -> int | None:
    """A click usage error (typer may vendor click, so duck-typed): one line, its exit code."""
    if not (hasattr(exc, "exit_code") and hasattr(exc, "format_message")):
        return None
    message = " ".join(str(exc.format_message()).split())
    ctx = getattr(exc, "ctx", None)
    command = getattr(ctx, "command_path", None) or "porolube"
    if getattr(exc, "exit_code", 2) == 2 and type(exc).__name__ == "NoArgsIsHelpError":
        _say(ctx.get_help() if ctx is not None else message, err=True)
        return EXIT_USAGE
    _say(f"error: {command}: {message} (see '{command} --help')", err=True)
    return int(exc.exit_code) if exc.exit_code else EXIT_USAGE


def _sigterm(signum, frame):
    _STATE["signalled"] = True
    raise KeyboardInterrupt


#: The line for an interrupt that came before anything was computed.
NOTHING_WRITTEN = "interrupted before anything was computed; nothing written"


#: The BLAS/OpenMP thread counts a user may set; where none is set, the command uses one thread.
THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _one_blas_thread_unless_asked() -> None:
    """One BLAS thread unless the user chose a count (docs/performance.md, "Flexible bearing").

    On a 2-core machine that others also load, a multi-threaded BLAS made the flexible pad's
    dense set-up about ten times slower (threads waiting for each other), against at most
    2× to gain on an idle one.  Set before NumPy is imported, so it holds for this process
    and for the worker processes it starts.
    """
    import os

    if not any(v in os.environ for v in THREAD_VARIABLES):
        for v in THREAD_VARIABLES:
            os.environ[v] = "1"


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``porolube`` script; returns the exit status."""
    _STATE.update(out=None, debug=False, signalled=False, interrupt_said=False)
    if "numpy" not in sys.modules:
        _one_blas_thread_unless_asked()
    previous = previous_int = None
    try:
        previous = signal.signal(signal.SIGTERM, _sigterm)
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
            previous_int = signal.signal(signal.SIGINT, _sigterm)  # the same: note it, raise KeyboardInterrupt
    except ValueError:  # not the main thread (an embedding application)
        pass
    try:
        with warnings.catch_warnings():
            # numerical RuntimeWarnings (overflow in a trial step, say) are not the user's business
            warnings.simplefilter("ignore", RuntimeWarning)
            status = app(args=argv, standalone_mode=False, prog_name="porolube")
    except UserInputError as exc:
        _say(f"error: {exc}", err=True)
        return EXIT_USAGE
    except ConvergenceError as exc:
        _say(f"solver failed: {exc}", err=True)
        for key, value in exc.diagnostics.items():
            if isinstance(value, (int, float, str, bool)) or value is None:
                _say(f"  {key}: {value}", err=True)
        return EXIT_SOLVER
    except typer.Exit as exc:
        status = int(exc.exit_code or 0)
    except (KeyboardInterrupt, typer.Abort):
        status = EXIT_INTERRUPTED
    except OutputSpaceError as exc:
        return _no_space(exc.folder, exc.reason, exc.files)
    except OSError as exc:
        from porolube.io.folder import NO_SPACE

        if exc.errno not in NO_SPACE:
            return _internal_error(exc)
        return _no_space(_STATE.get("out") or exc.filename, NO_SPACE[exc.errno], None)
    except Exception as exc:
        if _STATE.get("signalled"):  # an interrupt inside an import surfaces as ImportError, say
            status = EXIT_INTERRUPTED
        else:
            code = _usage_error(exc)
            if code is not None:
                return code
            return _internal_error(exc)
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
        if previous_int is not None:
            signal.signal(signal.SIGINT, previous_int)
        folder = sys.modules.get("porolube.io.folder")
        if folder is not None:
            folder.remove_unused()  # a folder this command made and left empty (refused, interrupted early)
    status = status if isinstance(status, int) else 0
    if status == EXIT_INTERRUPTED and not _STATE.get("interrupt_said"):
        # typer returns an interrupt during parsing or start-up as a bare 130: always one line
        _say(NOTHING_WRITTEN, err=True)
    return status


if __name__ == "__main__":
    sys.exit(main())
