"""The ``porolube`` command line.

User errors (:class:`porolube.errors.UserInputError`) print one line and exit
with status 2; solver failures print their diagnostics and exit with status 3.
No traceback is shown for either.
"""
from __future__ import annotations

import sys

import typer
from rich.console import Console

from porolube.errors import ConvergenceError, UserInputError

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="Biomimetic poroviscoelastic thrust bearings: steady state, creep, fits, storage and loss.",
)
err_console = Console(stderr=True)


@app.callback()
def _root() -> None:
    """porolube: simulate cartilage-like thrust bearings and fit their creep."""


@app.command("run")
def run_command(
    case_file: str = typer.Argument(..., metavar="CASE.toml", help="case file (see cases/)"),
    out: str = typer.Option(None, "--out", help="output folder (default: the case's output.directory)"),
    settings: list[str] = typer.Option(None, "--set", help="override a case value, KEY=VALUE (repeatable)"),
    method: str = typer.Option(
        "creep", "--method",
        help="creep (creep test + fit), harmonic (direct K*(ω) only) or both (adds fitted-vs-direct comparison)",
    ),
    load_curve: bool = typer.Option(
        False, "--load-curve",
        help="flexible pads: trace h_o(W) from light loads up to the load capacity (continuation past folds)",
    ),
) -> None:
    """Run a case: steady state, creep test, fits and spectra; write results and plots."""
    import math

    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from porolube.coupled.run import run_case
    from porolube.io.case import load_case

    case = load_case(case_file, settings or [])
    out_console = Console()
    if load_curve:  # issue 5
        from pathlib import Path

        from porolube.coupled.flexible_run import run_load_curve

        if case.pad.kind != "flexible":
            raise UserInputError(f"--load-curve needs pad.kind = \"flexible\", got {case.pad.kind!r}")
        curve, files = run_load_curve(case, Path(out if out is not None else case.output.directory))
        cap = "none found" if curve.capacity is None else f"{curve.capacity:.4g} N/m at h_o = {curve.h_o_at_capacity * 1e6:.4f} µm"
        out_console.print(f"{case.name}: load capacity {cap}; {curve.message}; {len(files)} files in "
                          f"{files[-1].parent}", markup=False, highlight=False)
        return
    # the bar runs over log-time from t_start to ~100 τ, where a rigid pad's creep settles
    with Progress(
        TextColumn("creep"), BarColumn(), TextColumn("t = {task.fields[t]:.3e} s"), TimeElapsedColumn(),
        console=out_console, transient=True,
    ) as bar:
        task = bar.add_task("creep", total=1.0, t=0.0)
        t_start = case.numerics.t_start

        def on_step(t: float, t_expected: float) -> None:
            span = math.log(max(t_expected, 10.0 * t_start) / t_start)
            bar.update(task, completed=min(1.0, math.log(max(t, t_start) / t_start) / span), t=t)

        run, files = run_case(case, out, progress=on_step, method=method)
    if method == "harmonic":
        d = run.direct
        out_console.print(
            f"{case.name}: h_o = {run.steady.h_o * 1e6:.4f} µm, direct K*(ω) at {d.omega.size} frequencies, "
            f"K' > 0: {d.storage_positive}; {len(files)} files in {files[-1].parent}",
            markup=False, highlight=False,
        )
        return
    s, lin, fit = run.steady, run.linear, run.fit
    out_console.print(
        f"{case.name}: h_o = {s.h_o * 1e6:.4f} µm, K = {lin.stiffness:.4e} N/m, B = {lin.damping:.4e} N·s/m, "
        f"fit: {fit.n_elements} element(s); {len(files)} files in {files[-1].parent}",
        markup=False, highlight=False,
    )


# --- fit and demo: fractional Kelvin–Voigt fits of a creep CSV (issue 2) --------------
SPECTRA_COLUMNS = ["omega_rad_s", "storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m"]


def _fit_and_write(data, elements: str, out: str) -> None:
    """Fit ``data`` (CreepData), write fit.json, spectra CSVs and plots into ``out``;
    exit 1 (after writing, marked ``success: false``) if the fit fails its checks."""
    from pathlib import Path

    import numpy as np
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    from porolube.io.provenance import atomic_write_json, atomic_write_text, csv_text, provenance
    from porolube.report.rheology_plots import write_fit_figures
    from porolube.rheology.fitting import MAX_ELEMENTS, fit_chain, log_time_weights
    from porolube.rheology.spectrum import default_omega, retardation_spectrum, spectra

    if elements == "auto":
        n = "auto"
    elif elements.isdigit() and 1 <= int(elements) <= MAX_ELEMENTS:
        n = int(elements)
    else:
        raise UserInputError(f"--elements must be 'auto' or an integer 1-{MAX_ELEMENTS}, got {elements!r}")
    with Progress(
        TextColumn("fitting {task.fields[label]}"), BarColumn(), MofNCompleteColumn(), TextColumn("starts"),
        console=err_console, transient=True,
    ) as bar:
        task = bar.add_task("fit", total=None, label="")
        fit = fit_chain(
            data.time_s, data.compliance_m_per_N, n,
            progress=lambda done, total, label: bar.update(task, completed=done, total=total, label=label),
        )
    free = retardation_spectrum(data.time_s, data.compliance_m_per_N, weights=np.sqrt(log_time_weights(data.time_s)))
    omega = default_omega()
    fitted, model_free = spectra(fit.chain, omega), spectra(free, omega)
    t = data.time_s[data.time_s > 0]
    band = (omega >= 1.0 / t[-1]) & (omega <= 1.0 / t[0])  # where the data speak directly
    prov = provenance(input_hash=data.source_sha256, input_file=data.source, load_step_N_per_m=data.load_step_N_per_m)
    record = fit.to_dict()
    record["model_free"] = {
        "n_tau": len(free),
        "n_active": free.n_active,
        "omega_band_rad_s": [1.0 / t[-1], 1.0 / t[0]],
        "storage_max_rel_diff_in_band": float(np.max(np.abs(model_free.storage / fitted.storage - 1)[band])),
        "loss_max_rel_diff_in_band": float(np.max(np.abs(model_free.loss / fitted.loss - 1)[band])),
    }
    record["provenance"] = prov
    out_dir = Path(out)
    comment = {k: prov[k] for k in ("package", "version", "git_revision", "date_utc", "input_sha256")}
    for name, table in (("spectra.csv", fitted), ("spectra_model_free.csv", model_free)):
        columns = [table.omega, table.storage, table.loss, table.damping]
        atomic_write_text(out_dir / name, csv_text(SPECTRA_COLUMNS, columns, comment))
    write_fit_figures(fit, out_dir, model_free=free, omega=omega)
    atomic_write_json(out_dir / "fit.json", record)
    out_console = Console()
    out_console.print(fit.report(), markup=False, highlight=False, soft_wrap=True)
    mf = record["model_free"]
    lo, hi = mf["omega_band_rad_s"]
    out_console.print(
        f"model-free spectrum ({free.n_active} of {len(free)} retardation times): within the data band "
        f"{lo:.3g}-{hi:.3g} rad/s it differs from the fit by at most "
        f"{100 * mf['storage_max_rel_diff_in_band']:.3g} % in storage, "
        f"{100 * mf['loss_max_rel_diff_in_band']:.3g} % in loss",
        markup=False, highlight=False, soft_wrap=True,
    )
    out_console.print(f"wrote fit.json, spectra.csv, spectra_model_free.csv and plots in {out_dir}", markup=False)
    if not fit.success:
        err_console.print(f"fit failed its checks: {fit.message}", markup=False, highlight=False, soft_wrap=True)
        raise typer.Exit(code=1)


@app.command("fit")
def fit_command(
    data_file: str = typer.Argument(
        None, metavar="DATA.csv", help="columns time_s and compliance_m_per_N (or displacement_m)"
    ),
    elements: str = typer.Option("auto", "--elements", metavar="N|auto", help="number of elements, or choose by BIC"),
    out: str = typer.Option("porolube-out", "--out", metavar="DIR", help="output folder"),
    load_step: str = typer.Option(
        None, "--load-step", metavar="N_PER_M", help="load step ΔW for displacement_m data, e.g. 12 or '12 N/m'"
    ),
    example: bool = typer.Option(
        False, "--example", help="fit the bundled example creep curve (a stated two-element chain plus noise)"
    ),
) -> None:
    """Fit a fractional Kelvin–Voigt chain to a creep curve; write fit.json, spectra and plots."""
    from porolube.io.creep_csv import parse_load_step, read_creep_csv

    if example:
        if data_file is not None or load_step is not None:
            raise UserInputError("--example takes no DATA.csv and no --load-step")
        from porolube.rheology.examples import example_creep

        _fit_and_write(example_creep(), elements, out)
        return
    if data_file is None:
        raise UserInputError("give a DATA.csv to fit, or --example for the bundled example curve")
    step = None if load_step is None else parse_load_step(load_step)
    _fit_and_write(read_creep_csv(data_file, load_step=step), elements, out)


#: The built-in default bearing of ``porolube demo``: the reference cartilage-like pad.
DEMO_CASE = "flexible_porous_k1e-15"


@app.command("demo")
def demo_command(
    case_name: str = typer.Option(
        DEMO_CASE, "--case", metavar="NAME",
        help="a reference case: rigid_nonporous, rigid_porous_k1e-14, flexible_nonporous, flexible_porous_k1e-15, ...",
    ),
    out: str = typer.Option("porolube-out", "--out", metavar="DIR", help="output folder"),
) -> None:
    """Run a built-in reference bearing (steady state, creep, fit, spectra) and write the results."""
    import tempfile
    from pathlib import Path

    from porolube.io.case import reference_case

    case = reference_case(case_name)
    # run the same path as `porolube run`, from the case written out as TOML
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / f"{case.name}.toml"
        path.write_text(case.to_toml_text())
        run_command(str(path), out=out, settings=[], method="creep", load_curve=False)


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``porolube`` script; returns the exit status."""
    try:
        # without standalone mode click returns the code of a raised typer.Exit
        status = app(args=argv, standalone_mode=False)
    except UserInputError as exc:
        err_console.print(f"error: {exc}", markup=False, highlight=False, soft_wrap=True)
        return 2
    except ConvergenceError as exc:
        err_console.print(f"solver failed: {exc}", markup=False, highlight=False)
        for key, value in exc.diagnostics.items():
            err_console.print(f"  {key}: {value}", markup=False, highlight=False)
        return 3
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except typer.Abort:
        err_console.print("aborted", markup=False)
        return 130
    except Exception as exc:  # click usage errors
        import click

        if isinstance(exc, click.ClickException):
            exc.show()
            return exc.exit_code
        raise
    return status if isinstance(status, int) else 0


if __name__ == "__main__":
    sys.exit(main())
