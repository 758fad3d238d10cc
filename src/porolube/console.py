"""The ``porolube`` console script's entry point: quiet on an interrupt while it starts.

SIGINT or SIGTERM that arrives while the command line is still being imported (a second
or so) ends the process with status 130 and one line, not a traceback; once
:func:`porolube.cli.main` runs, it handles them itself (what was computed is kept); once it
has returned, they are ignored, so that the exit status is the command's.
"""
from __future__ import annotations

import gc
import os
import signal
import sys


#: The one line of an interrupt that came before anything was computed (as porolube.cli says it).
NOTHING_WRITTEN = "interrupted before anything was computed; nothing written\n"


def _stop_while_starting(signum, frame) -> None:
    sys.stderr.write(NOTHING_WRITTEN)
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
        status = cli_main()
    except KeyboardInterrupt:  # in the instant before (or after) cli.main's own handling
        sys.stderr.write(NOTHING_WRITTEN)
        status = 130
    # Everything is written.  The interpreter's shutdown resets handled signals to the
    # default action, so a signal arriving now would kill it (status -2, -15) and the status
    # would be lost; ignored signals are left alone, so the real status reaches the caller.
    for sig in handled:
        signal.signal(sig, signal.SIG_IGN)
    # The shutdown's garbage collections would walk every object of every imported module
    # (numpy, scipy, matplotlib: ~0.3 s after a run with figures); frozen, they are skipped.
    # Nothing needs collecting: every file is written and closed, the streams are flushed.
    gc.freeze()
    return status


if __name__ == "__main__":
    sys.exit(main())
