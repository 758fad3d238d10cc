"""The explorer's web server: a Bokeh server on loopback, one :class:`ExplorerPage` per tab.

:func:`serve` binds ``127.0.0.1`` unless told otherwise (:func:`host_warning` says what
another address exposes), prints the page's URL and serves until interrupted.  The
server serves only this application (a Bokeh ``FunctionHandler``), its JavaScript from
the local Bokeh package (no CDN: the page works offline), and accepts websocket
connections only from the origin it printed.

BLAS threads
------------
Each update is a chain of small dense and banded factorisations.  On a machine whose
cores are busy, a multi-threaded OpenBLAS spends most of its time waiting for its own
threads: a coarse flexible update with a new pad measured a median of 9.4 s with the
BLAS's default threads against 0.90 s with one, at a load average of 9–10 on two cores
(docs/performance.md, "Explorer").  :func:`one_blas_thread` therefore runs the server's
BLAS on one thread, unless the user set a thread count in the environment.

References
----------
Issue 16 §1 (the command), §3 (safety: loopback by default, a warning otherwise).
"""
from __future__ import annotations

import contextlib
import ipaddress
import os
import socket
import sys
import threading
from collections.abc import Callable
from pathlib import Path

__all__ = ["serve", "host_warning", "is_loopback", "one_blas_thread", "free_port"]

#: Environment variables that set the BLAS / OpenMP thread counts.
THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def one_blas_thread():
    """A context in which the BLAS libraries run one thread each (process-wide).

    Does nothing where the user set a thread count (``OPENBLAS_NUM_THREADS`` …).  NumPy's
    and SciPy's BLAS are loaded first, so both are limited.
    """
    if any(key in os.environ for key in THREAD_VARIABLES):
        return contextlib.nullcontext()
    import numpy  # noqa: F401 - load the BLAS libraries before limiting them
    import scipy.linalg  # noqa: F401
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


def is_loopback(host: str) -> bool:
    """Whether ``host`` is a loopback address or ``localhost``."""
    if host.strip().lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host.strip("[]")).is_loopback
    except ValueError:
        return False


def host_warning(host: str) -> str | None:
    """The warning for a non-loopback ``--host`` (None for loopback)."""
    if is_loopback(host):
        return None
    return (f"warning: --host {host} is not a loopback address: anyone who can reach this machine on that "
            "address can use the explorer (and run solves on it); it has no login")


def free_port(host: str) -> int:
    """A TCP port free on ``host`` now (the OS's choice)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.bind((host, 0))
        return int(s.getsockname()[1])


def _url_host(host: str) -> str:
    return f"[{host}]" if ":" in host and not host.startswith("[") else host


def _warm_up(explorer) -> None:
    """Solve the starting design once (a failure here is shown by the page's own first solve)."""
    try:
        explorer.update(explorer.base_design)
    except Exception:  # noqa: BLE001 - the page's solve reports it, in one line
        pass


def serve(base, *, host: str = "127.0.0.1", port: int = 5006, export_dir: str | Path = "porolube-explore",
          say: Callable[[str], None] = print, warn: Callable[[str], None] | None = None,
          ready: Callable[[str], None] | None = None) -> None:
    """Serve the explorer for ``base`` until interrupted (SIGINT, or SIGTERM as KeyboardInterrupt).

    Parameters
    ----------
    base : Case — the starting design and everything the controls do not set
    host : str — address to bind (default loopback)
    port : int — TCP port; 0 picks a free one
    export_dir : path — where the page's exports go (created on the first export)
    say : callable — prints a line (the URL)
    warn : callable, optional — prints a warning line (default: to standard error)
    ready : callable, optional — called with the URL once the server listens

    Raises
    ------
    UserInputError — the port cannot be bound (in use, or not allowed)
    """
    from porolube.errors import UserInputError

    warning = host_warning(host)
    if warning:
        (warn or (lambda text: print(text, file=sys.stderr, flush=True)))(warning)
    try:
        port = free_port(host) if port == 0 else port
    except OSError as exc:
        raise UserInputError(f"--host {host}: cannot bind ({exc.strerror or exc})") from None

    with one_blas_thread():
        _serve(base, host, port, export_dir, say, ready)


def _serve(base, host, port, export_dir, say, ready) -> None:
    from bokeh.application import Application
    from bokeh.application.handlers.function import FunctionHandler
    from bokeh.server.server import Server
    from tornado.ioloop import IOLoop

    from porolube.errors import UserInputError
    from porolube.explore.app import ExplorerPage
    from porolube.explore.update import Explorer

    explorer = Explorer(base)  # shared by the tabs: one pad cache, one solve at a time
    pages: list = []

    def make_document(doc) -> None:
        page = ExplorerPage(explorer, export_dir)
        pages.append(page)
        page.attach(doc)
        doc.on_session_destroyed(lambda context: pages.remove(page) if page in pages else None)

    shown = _url_host(host)
    origins = [f"{shown}:{port}"] + ([f"localhost:{port}", f"127.0.0.1:{port}"] if is_loopback(host) else [])
    loop = IOLoop()
    try:
        server = Server({"/": Application(FunctionHandler(make_document))}, io_loop=loop, address=host, port=port,
                        allow_websocket_origin=sorted(set(origins)), num_procs=1)
    except OSError as exc:
        loop.close()
        raise UserInputError(f"--port {port}: cannot listen on {host}:{port} ({exc.strerror or exc})") from None
    url = f"http://{shown}:{port}/"
    server.start()
    # the first solve pays for imports and the first pad: do it before a page asks
    threading.Thread(target=_warm_up, args=(explorer,), name="porolube-explore-warm-up", daemon=True).start()
    say(f"porolube explore: {url} (exports go to {export_dir}; Ctrl+C stops the server)")
    if ready is not None:
        ready(url)
    try:
        loop.start()
    finally:
        server.stop()
        loop.close(all_fds=False)
        for page in pages:  # let each solver thread finish its solve before the interpreter goes
            page.solver.stop()
        for page in pages:
            page.solver.join(timeout=30.0)
