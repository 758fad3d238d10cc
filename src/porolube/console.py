"""The ``porolube`` console script's entry point: quiet on an interrupt while it starts.

SIGINT or SIGTERM that arrives while the command line is still being imported (a second
or so) ends the process with status 130 and one line, not a traceback; once
:func:`porolube.cli.main` runs, it handles them itself (what was computed is kept).
"""
from __future__ import annotations

import os
import signal
import sys


def _stop_while_starting(signum, frame) -> None:
    sys.stderr.write("interrupted\n")
    sys.stderr.flush()
    os._exit(130)  # nothing has been computed or written yet


def main() -> int:
    """Install the start-up handlers, import the CLI, and run it."""
    handled = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        if signal.getsignal(sig) is not signal.SIG_IGN:
            signal.signal(sig, _stop_while_starting)
            handled.append(sig)
    from porolube.cli import main as cli_main

    for sig in handled:
        signal.signal(sig, signal.default_int_handler)
    try:
        return cli_main()
    except KeyboardInterrupt:  # in the instant before cli.main's own handling begins
        sys.stderr.write("interrupted\n")
        return 130


if __name__ == "__main__":
    sys.exit(main())
