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

Under load
----------
A page load builds its page's widgets and figures (about half a second of CPU) in a
worker thread, so the event loop keeps answering the other tabs; at most
:data:`MAX_BUILDING` are built at once and :data:`MAX_SESSIONS` tabs kept, and a page load
beyond that gets ``503`` with ``Retry-After`` at once (:class:`Gate`).  A page's first solve
starts when the browser has the page, so a load its client abandoned costs no solve, and
a tab closed while its request waited drops that request.  A tab with no browser connected
is dropped after :data:`UNUSED_SESSION_LIFETIME_MS`, and its memory handed back.

References
----------
docs/explore.md (the command; safety: loopback by default, a warning otherwise).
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

__all__ = ["serve", "host_warning", "is_loopback", "one_blas_thread", "free_port", "Gate"]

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


#: Page loads whose documents are being built at once (each in a worker thread, off the event loop).
MAX_BUILDING = 2
#: Page loads that may wait for a building slot (without holding up the event loop) ...
MAX_WAITING = 8
#: ... for at most this long (s); beyond either, a page load is shed.
MAX_WAIT_S = 15.0
#: Tabs kept at once (each has its page's models and a solver thread); more are shed with 503.
MAX_SESSIONS = 16
#: What a shed page load is told: try again after this many seconds.
RETRY_AFTER_S = 5
#: A tab with no browser connected (closed, or a page load never followed up) is dropped after this (ms).
UNUSED_SESSION_LIFETIME_MS = 10_000
#: How often the server looks for such tabs (ms).
CHECK_UNUSED_MS = 2_000


class Gate:
    """Admission of page loads, on the server's event loop.

    At most :data:`MAX_BUILDING` documents are built at once; up to :data:`MAX_WAITING`
    more page loads wait for a slot (at most :data:`MAX_WAIT_S`), and at most
    :data:`MAX_SESSIONS` tabs are kept.  A page load beyond these is shed (503 with
    Retry-After); one whose client left while it waited is dropped before anything is built.

    Attributes
    ----------
    building, waiting, live : int — documents being built, page loads waiting, tabs kept
    shed, dropped : int — page loads refused, and abandoned ones never built, so far
    """

    def __init__(self, max_building: int = MAX_BUILDING, max_waiting: int = MAX_WAITING,
                 max_sessions: int = MAX_SESSIONS, max_wait_s: float = MAX_WAIT_S):
        self.max_building, self.max_waiting, self.max_sessions = max_building, max_waiting, max_sessions
        self.max_wait_s = max_wait_s
        self.building = self.waiting = self.live = self.shed = self.dropped = 0
        self._slots = None

    async def enter(self, left) -> bool:
        """Wait for a building slot; False if the page load is shed, or its client ``left()``."""
        import asyncio

        if self._slots is None:
            self._slots = asyncio.Semaphore(self.max_building)
        if (self.live + self.building + self.waiting >= self.max_sessions
                or (self._slots.locked() and self.waiting >= self.max_waiting)):
            self.shed += 1
            return False
        self.waiting += 1
        try:
            await asyncio.wait_for(self._slots.acquire(), timeout=self.max_wait_s)
        except (asyncio.TimeoutError, TimeoutError):
            self.shed += 1
            return False
        finally:
            self.waiting -= 1
        if left():
            self._slots.release()
            self.dropped += 1
            return False
        self.building += 1
        return True

    def built(self, kept: bool) -> None:
        self.building -= 1
        self.live += 1 if kept else 0
        self._slots.release()

    def ended(self) -> None:
        self.live = max(0, self.live - 1)


def _give_memory_back_soon(loop, state: dict) -> None:
    """:func:`_give_memory_back` a second from now, once for tabs that close together."""
    if not state.get("scheduled"):
        state["scheduled"] = True

        def run() -> None:
            state["scheduled"] = False
            _give_memory_back()

        loop.call_later(1.0, run)


def _give_memory_back() -> None:
    """Collect the closed tabs' objects and hand freed heap back to the system (glibc's malloc_trim),
    so the server's memory returns near its idle level once they are gone."""
    import ctypes
    import gc

    gc.collect()
    try:
        ctypes.CDLL("libc.so.6").malloc_trim(0)
    except (OSError, AttributeError):  # not glibc: the memory is reused, if not returned
        pass


def _page_handler(explorer, export_dir, gate: Gate, pages: list, pool):
    """The Bokeh handler: each page built in ``pool`` (off the event loop), attached to its document
    on the loop (a tenth of a second), its first solve started when the browser has the page."""
    import asyncio

    from bokeh.application.handlers.handler import Handler

    from porolube.explore.app import ExplorerPage

    class PageHandler(Handler):
        def __init__(self):
            super().__init__()
            self.ready: dict[str, ExplorerPage] = {}  # built, not yet attached
            self.open: dict[str, ExplorerPage] = {}  # attached, by session id
            self.trim: dict = {}

        async def on_session_created(self, session_context) -> None:
            loop = asyncio.get_running_loop()
            page = await loop.run_in_executor(pool, ExplorerPage, explorer, export_dir)
            self.ready[session_context.id] = page

        def modify_document(self, doc) -> None:
            context = doc.session_context
            page = self.ready.pop(context.id, None) if context is not None else None
            if page is None:  # not through on_session_created (a direct document): build it here
                page = ExplorerPage(explorer, export_dir)
            pages.append(page)
            if context is not None:
                self.open[context.id] = page
            page.attach(doc, when_ready=True)

        async def on_session_destroyed(self, session_context) -> None:
            page = self.open.pop(session_context.id, None)
            if page is None:
                return
            page.solver.stop()
            if page in pages:
                pages.remove(page)
            gate.ended()
            page.doc = None
            from tornado.ioloop import IOLoop

            _give_memory_back_soon(IOLoop.current(), self.trim)

    return PageHandler()


def _log_request(handler) -> None:
    """Tornado's access log, less the shed page loads (a burst would print a line each)."""
    from tornado.log import access_log

    status = handler.get_status()
    if status == 503:
        return
    log = access_log.info if status < 400 else access_log.warning if status < 500 else access_log.error
    r = handler.request
    log("%d %s %s (%s) %.2fms", status, r.method, r.uri, r.remote_ip, 1000.0 * r.request_time())


def _admitting(doc_handler, gate: Gate):
    """Bokeh's page handler behind the :class:`Gate`: a page load it cannot serve now gets 503 with
    Retry-After at once, instead of waiting behind the others."""

    class AdmittingDocHandler(doc_handler):
        left = False

        def on_connection_close(self) -> None:
            self.left = True  # the client gave up: if it is still waiting, nothing is built for it
            super().on_connection_close()

        async def get(self, *args, **kwargs):
            if not await gate.enter(lambda: self.left):
                if self.left:
                    return
                self.set_status(503)
                self.set_header("Retry-After", str(RETRY_AFTER_S))
                self.set_header("Content-Type", "text/plain; charset=utf-8")
                self.finish(f"porolube explore is busy ({gate.live} tabs open, {gate.building} pages being built, "
                            f"{gate.waiting} waiting); try again in {RETRY_AFTER_S} s\n")
                return
            kept = False
            try:
                await super().get(*args, **kwargs)
                kept = True
            finally:
                gate.built(kept)

    return AdmittingDocHandler


def _serve(base, host, port, export_dir, say, ready) -> None:
    from concurrent.futures import ThreadPoolExecutor

    from bokeh.application import Application
    from bokeh.server.server import BaseServer
    from bokeh.server.tornado import BokehTornado
    from bokeh.server.util import bind_sockets, create_hosts_allowlist
    from bokeh.server.views.doc_handler import DocHandler
    from tornado.httpserver import HTTPServer
    from tornado.ioloop import IOLoop

    from porolube.errors import UserInputError
    from porolube.explore.update import Explorer

    explorer = Explorer(base)  # shared by the tabs: one pad cache, one solve at a time
    pages: list = []
    gate = Gate()
    pool = ThreadPoolExecutor(max_workers=MAX_BUILDING, thread_name_prefix="porolube-explore-page")
    application = Application(_page_handler(explorer, export_dir, gate, pages, pool))

    loop = IOLoop()
    try:
        sockets, port = bind_sockets(host, port)
    except OSError as exc:
        loop.close()
        raise UserInputError(f"--port {port}: cannot listen on {host}:{port} ({exc.strerror or exc})") from None
    shown = _url_host(host)
    origins = [f"{shown}:{port}"] + ([f"localhost:{port}", f"127.0.0.1:{port}"] if is_loopback(host) else [])
    url = f"http://{shown}:{port}/"
    tornado_app = BokehTornado({"/": application}, extra_websocket_origins=create_hosts_allowlist(
        sorted(set(origins)), port), absolute_url=url.rstrip("/"),
        unused_session_lifetime_milliseconds=UNUSED_SESSION_LIFETIME_MS,
        check_unused_sessions_milliseconds=CHECK_UNUSED_MS, log_function=_log_request)
    gated = 0
    for rule in tornado_app.wildcard_router.rules:  # the page route, behind the gate
        if rule.target is DocHandler:
            rule.target = _admitting(DocHandler, gate)
            gated += 1
    if not gated:  # a Bokeh whose routes moved: serve, but say that page loads are not admitted
        say("warning: porolube explore: this Bokeh's page route was not found; page loads are not limited")
    http_server = HTTPServer(tornado_app)
    http_server.add_sockets(sockets)
    server = BaseServer(loop, tornado_app, http_server)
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
        pool.shutdown(wait=False, cancel_futures=True)
        for page in pages:  # let each solver thread finish its solve before the interpreter goes
            page.solver.stop()
        for page in pages:
            page.solver.join(timeout=30.0)
