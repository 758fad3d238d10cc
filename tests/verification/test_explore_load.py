"""The design explorer under load: a real ``porolube explore`` server, many page loads at once.

A page load used to build its document on the server's one event loop (about a second or
two), so nothing else was answered meanwhile: 30 page loads abandoned after 10 s left it
deaf for 91 s, 200 concurrent ones for over 6 minutes, and its memory rose by 580 MB and
stayed.  Now (``porolube.explore.server``):

* while page loads are built, the server keeps answering: a small request's latency stays
  within seconds, and an open tab keeps updating (with Chromium, if there is one);
* what it cannot serve is shed at once with 503 and Retry-After, never queued without end;
* right after a burst a fresh page load is served (within 30 s, retrying after a 503's Retry-After
  as a browser would);
* the tabs nobody opened expire, and the memory goes back near its idle level;
* a tab closed while its request waited for the explorer costs no solve.
"""
from __future__ import annotations

import os
import queue
import re
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request
from collections import Counter
from pathlib import Path

import pytest

from porolube.explore.server import CHECK_UNUSED_MS, MAX_SESSIONS, RETRY_AFTER_S, UNUSED_SESSION_LIFETIME_MS
from porolube.explore.state import Band
from porolube.explore.update import Explorer
from porolube.io.case import reference_case

PROGRAM = Path(sys.executable).with_name("porolube")
ROOT = Path(__file__).resolve().parents[2]
needs_proc = pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="reads memory from /proc")


def _rss_mb(pid: int) -> float:
    text = Path(f"/proc/{pid}/status").read_text()
    return int(text.split("VmRSS:")[1].split()[0]) / 1024.0


def _get(url: str, timeout: float):
    """(status or the exception's name, seconds, Retry-After header)."""
    t0 = time.monotonic()
    try:
        with urllib.request.urlopen(url, timeout=timeout) as r:
            r.read()
            return r.status, time.monotonic() - t0, r.headers.get("Retry-After")
    except urllib.error.HTTPError as exc:
        return exc.code, time.monotonic() - t0, exc.headers.get("Retry-After")
    except Exception as exc:  # noqa: BLE001 - a client that gave up (timeout) is an outcome here
        return type(exc).__name__, time.monotonic() - t0, None


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """``porolube explore --port 0`` on loopback: (url, pid); idle once its warm-up solve is done."""
    work = tmp_path_factory.mktemp("explore-load")
    env = dict(os.environ)
    for key in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(key, "1")
    proc = subprocess.Popen([str(PROGRAM), "explore", "--port", "0", "--export-dir", str(work / "exports")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=work, env=env)
    lines: queue.Queue = queue.Queue()
    errors: list[str] = []
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    threading.Thread(target=lambda: [errors.append(x) for x in proc.stderr], daemon=True).start()
    try:
        first = lines.get(timeout=60)
    except queue.Empty:
        proc.kill()
        pytest.fail(f"porolube explore printed no URL within 60 s; stderr: {''.join(errors)[-2000:]}")
    url = re.search(r"(http://127\.0\.0\.1:\d+/)", first).group(1)
    assert _get(url, 60)[0] == 200  # one page, so that the imports and the warm-up are behind it
    time.sleep(UNUSED_SESSION_LIFETIME_MS / 1000 + 5)  # ... and that page has expired
    yield url, proc.pid
    proc.terminate()
    assert proc.wait(timeout=30) == 0
    assert not any("Traceback" in e for e in errors), "".join(errors)


def _burst(url: str, n: int, client_timeout: float) -> tuple[list, list[float]]:
    """``n`` page loads at once (each given up after ``client_timeout``), and the latency of a small
    request sent every 0.2 s meanwhile."""
    results: list = []
    probes: list[float] = []
    done = threading.Event()

    def probe() -> None:
        while not done.is_set():
            probes.append(_get(url + "static/js/bokeh.min.js", 60)[1])
            time.sleep(0.2)

    loads = [threading.Thread(target=lambda: results.append(_get(url, client_timeout))) for _ in range(n)]
    watcher = threading.Thread(target=probe)
    for t in loads:
        t.start()
    watcher.start()
    for t in loads:
        t.join()
    done.set()
    watcher.join()
    return results, probes


@needs_proc
@pytest.mark.parametrize("n", [30, 200])
def test_a_burst_of_page_loads_is_served_or_shed_and_the_server_stays_responsive(server, n):
    url, pid = server
    idle = _rss_mb(pid)
    results, probes = _burst(url, n, client_timeout=10.0)
    codes = Counter(r[0] for r in results)
    assert set(codes) <= {200, 503, "TimeoutError", "timeout"}, codes
    assert codes[200] >= 1, codes  # it serves what it can ...
    shed = [r for r in results if r[0] == 503]
    assert all(r[2] == str(RETRY_AFTER_S) for r in shed)  # ... sheds the rest, saying when to come back
    assert all(r[1] < 5.0 for r in shed), sorted(r[1] for r in shed)[-5:]  # at once, not after a wait
    assert codes[200] <= MAX_SESSIONS, codes
    assert max(probes) < 8.0, probes  # never deaf (it was for 91 s and 6 minutes)
    # a fresh page load is served within 30 s, as a browser gets it: retrying after the Retry-After
    # of a 503 (the burst's abandoned loads may still hold the waiting slots for a few seconds)
    t0, tries = time.monotonic(), []
    while True:
        fresh = _get(url, 30)
        tries.append(fresh)
        if fresh[0] != 503 or time.monotonic() - t0 > 30:
            break
        time.sleep(float(fresh[2] or RETRY_AFTER_S))
    assert fresh[0] == 200 and time.monotonic() - t0 < 40, tries
    # the tabs nobody opened expire, and their memory is handed back
    time.sleep((UNUSED_SESSION_LIFETIME_MS + CHECK_UNUSED_MS) / 1000 + 4)
    assert _rss_mb(pid) < idle + 40, (idle, _rss_mb(pid))  # it was +580 MB, staying at +450


def test_a_request_whose_tab_closed_costs_no_solve():
    explorer = Explorer(reference_case("rigid_porous_k1e-14"))
    design = explorer.base_design
    assert explorer.update(design, Band(n_points=11), cancelled=lambda: True) is None
    assert explorer.counts["updates"] == 0 and explorer.counts["dropped"] == 1
    u = explorer.update(design, Band(n_points=11), cancelled=lambda: False)
    assert u.ok and explorer.counts["updates"] == 1


CHROMIUM = os.environ.get("POROLUBE_CHROMIUM") or "/usr/bin/chromium"


@pytest.mark.skipif(not Path(CHROMIUM).exists(), reason=f"no Chromium at {CHROMIUM}")
def test_an_open_tab_keeps_updating_while_others_load(server):
    pytest.importorskip("playwright")
    from playwright.sync_api import sync_playwright

    url, _ = server
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking"]
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=flags)
        try:
            tab = browser.new_page()
            tab.goto(url)

            def status():
                s = tab.locator(".po-status")
                return {k: s.get_attribute(f"data-{k}") for k in ("state", "seq", "submitted", "h-o")}

            def settled(after: int, within: float) -> dict:
                deadline = time.monotonic() + within
                while time.monotonic() < deadline:
                    try:
                        st = status()
                    except Exception:  # noqa: BLE001 - not drawn yet
                        st = None
                    if st and st["state"] == "idle" and st["seq"] == st["submitted"] and int(st["seq"]) > after:
                        return st
                    tab.wait_for_timeout(100)
                pytest.fail(f"the tab did not update within {within} s: {st}")

            first = settled(0, 90)
            burst = threading.Thread(target=_burst, args=(url, 60, 10.0))
            burst.start()
            time.sleep(0.5)
            tab.locator(".po-reset button").click()
            t0 = time.monotonic()
            after = settled(int(first["seq"]), 45)
            burst.join()
            assert float(after["h-o"]) == pytest.approx(float(first["h-o"]), rel=1e-9)
            assert time.monotonic() - t0 < 45
        finally:
            browser.close()
