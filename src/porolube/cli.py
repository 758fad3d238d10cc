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


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``porolube`` script; returns the exit status."""
    try:
        app(args=argv, standalone_mode=False)
    except UserInputError as exc:
        err_console.print(f"error: {exc}", markup=False, highlight=False)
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
    return 0


if __name__ == "__main__":
    sys.exit(main())
