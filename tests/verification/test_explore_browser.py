"""The design explorer in a real browser: Debian's Chromium driven by Playwright (issue 16).

A server is started with the installed ``porolube explore --port 0`` on loopback and the
tests drive its page as a person would, dragging the sliders' handles with the mouse:

* the page loads with the reference case's numbers: the sliders show its values and h_o
  is a freshly built model's at the same (coarse) mesh, relative 1e-9;
* dragging the permeability slider changes h_o and the loss curve, and the new h_o equals
  ``porolube run --method harmonic`` of that design at the same mesh (relative 1e-6), read
  from result.json; the drag's stale requests are skipped, not queued;
* a design with no steady state (W = 5000 N/m) shows the message and the load capacity,
  keeps the last good curves, and shows no traceback;
* the exported case TOML runs unchanged with ``porolube run`` and gives the page's h_o;
* a screenshot of the page after an update is saved (``POROLUBE_SCREENSHOT_DIR``, default
  the test's temporary folder; docs/explore.png is one).

Without Chromium (``/usr/bin/chromium``, or the path in ``POROLUBE_CHROMIUM``; ``.ci/run``
installs Debian's package) or the Python ``playwright`` package these tests skip, saying
which is missing; the server-side tests in test_explore.py still run.
"""
from __future__ import annotations

import json
import os
import queue
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

#: The browser: POROLUBE_CHROMIUM if set, else Debian's chromium.
CHROMIUM = os.environ.get("POROLUBE_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
if not Path(CHROMIUM).exists():
    pytest.skip(f"browser tests skipped: no Chromium at {CHROMIUM} (apt-get install chromium; .ci/run does "
                "this)", allow_module_level=True)
try:
    from playwright.sync_api import sync_playwright
except ImportError:  # pragma: no cover - the test extra installs it
    pytest.skip("browser tests skipped: the Python package playwright is not installed (pip install playwright)",
                allow_module_level=True)

from porolube.coupled.models import model_for
from porolube.explore.server import THREAD_VARIABLES
from porolube.explore.state import CONTROLS, Design
from porolube.io.case import load_case, reference_case

ROOT = Path(__file__).resolve().parents[2]
PROGRAM = Path(sys.executable).with_name("porolube")
#: The flags this machine's Chromium needs (no sandbox as root, no network beyond loopback).
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync"]
SETTLE_S = 90.0


def _env() -> dict:
    """This source tree first; one BLAS thread, as the explorer itself runs (porolube.explore.server)."""
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src") + os.pathsep + os.environ.get("PYTHONPATH", ""))
    for key in THREAD_VARIABLES:
        env.setdefault(key, "1")
    return env


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """``porolube explore`` on a free loopback port: (url, export folder, the process's stderr lines)."""
    work = tmp_path_factory.mktemp("explore")  # the server's working folder: it must stay empty
    exports = work / "exports"
    proc = subprocess.Popen([str(PROGRAM), "explore", "--port", "0", "--export-dir", str(exports)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env(), cwd=work)
    lines: queue.Queue = queue.Queue()
    errors: list[str] = []
    threading.Thread(target=lambda: [lines.put(x) for x in proc.stdout], daemon=True).start()
    threading.Thread(target=lambda: [errors.append(x) for x in proc.stderr], daemon=True).start()
    try:
        first = lines.get(timeout=60)
    except queue.Empty:
        proc.kill()
        pytest.fail(f"porolube explore printed no URL within 60 s; stderr: {''.join(errors)[-2000:]}")
    match = re.search(r"(http://127\.0\.0\.1:\d+/)", first)
    assert match, first
    yield match.group(1), exports, errors
    proc.terminate()
    assert proc.wait(timeout=30) == 0
    assert not any("Traceback" in e for e in errors), "".join(errors)
    assert [p.name for p in work.iterdir()] in ([], ["exports"])  # no file but the exports (issue 16 §3)


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    with sync_playwright() as p:
        context = p.chromium.launch_persistent_context(
            str(tmp_path_factory.mktemp("chromium-profile")), executable_path=CHROMIUM, headless=True,
            args=CHROMIUM_FLAGS, viewport={"width": 1300, "height": 1240})
        yield context
        context.close()


@pytest.fixture(scope="module")
def tab(server, browser):
    """One tab for the module (a page load costs seconds); each test starts from "reset"."""
    tab = browser.new_page()
    tab.goto(server[0])
    _settled(tab, after=0)
    yield tab
    tab.close()


@pytest.fixture()
def page(tab):
    """The tab, showing the starting design (after the first test, by its "reset" button)."""
    st = _status(tab)
    if st["seq"] != "1":
        tab.locator(".po-reset button").click()
        _settled(tab, after=int(st["seq"]))
    return tab


def _status(tab) -> dict:
    s = tab.locator(".po-status")
    return {k: s.get_attribute(f"data-{k}") for k in ("state", "seq", "submitted", "solved", "status", "h-o")}


def _settled(tab, after: int) -> dict:
    """Wait until the page shows the newest request's result (a sequence number past ``after``)."""
    deadline = time.monotonic() + SETTLE_S
    while time.monotonic() < deadline:
        try:
            st = _status(tab)
        except Exception:  # noqa: BLE001 - the status box is not on the page yet
            st = None
        if st and st["state"] == "idle" and st["seq"] == st["submitted"] and int(st["seq"]) > after:
            return st
        tab.wait_for_timeout(100)
    pytest.fail(f"the page did not settle within {SETTLE_S} s: {st}")


def _drag(tab, field: str, position: float, steps: int = 15) -> None:
    """Drag the slider's handle with the mouse to ``position`` (in the slider's units)."""
    c = CONTROLS[field]
    handle = tab.locator(f".po-slider-{field} .noUi-handle").bounding_box()
    track = tab.locator(f".po-slider-{field} .noUi-base").bounding_box()
    x0, y = handle["x"] + handle["width"] / 2, handle["y"] + handle["height"] / 2
    x1 = track["x"] + track["width"] * min(1.0, max(0.0, (position - c.start) / (c.end - c.start)))
    tab.mouse.move(x0, y)
    tab.mouse.down()
    for i in range(1, steps + 1):
        tab.mouse.move(x0 + (x1 - x0) * i / steps, y)
        tab.wait_for_timeout(25)
    tab.mouse.up()


def _shown(tab, field: str) -> str:
    return tab.locator(f".po-slider-{field} .bk-slider-value").inner_text()


def _data(tab, source: str, column: str) -> list[float]:
    return tab.evaluate(f"() => Array.from(Bokeh.documents[0].get_model_by_name('{source}').data['{column}'])")


def _export(tab) -> Path:
    """Click "export" and wait for the page to name the new case file."""
    marker = tab.locator(".po-exported")
    before = marker.get_attribute("data-case") if marker.count() else None
    tab.locator(".po-export button").click()
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline:
        if marker.count() and marker.get_attribute("data-case") != before:
            return Path(marker.get_attribute("data-case"))
        tab.wait_for_timeout(100)
    pytest.fail("the export did not finish within 30 s")


def _run_harmonic(tmp_path: Path, case_file: Path, *settings: str) -> float:
    out = tmp_path / "run"
    cmd = [str(PROGRAM), "run", str(case_file), "--method", "harmonic", "--no-plots", "--out", str(out)]
    for s in settings:
        cmd += ["--set", s]
    done = subprocess.run(cmd, capture_output=True, text=True, env=_env(), cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr
    result = json.loads((out / "result.json").read_text())
    assert result["status"] == "complete" and result["analyses"] == ["harmonic"]
    return float(result["steady"]["h_o_m"])


def test_page_loads_with_the_reference_case(page):
    base = reference_case("flexible_porous_k1e-15")
    assert _shown(page, "permeability_m2") == "1e-15 m²"
    assert _shown(page, "load_N_per_m") == "600 N/m" and _shown(page, "youngs_modulus_Pa") == "15 MPa"
    assert _shown(page, "inlet_film_m") == "40 µm" and _shown(page, "film_ratio") == "2.2"
    expected = model_for(Design.from_case(base).case(base)).steady().h_o
    st = _status(page)
    assert st["status"] == "ok" and float(st["h-o"]) == pytest.approx(expected, rel=1e-9)
    assert page.locator(".po-h-o").inner_text() == f"{expected * 1e6:.4g} µm"
    assert len(_data(page, "current_spectra", "loss")) == 81


def test_permeability_slider_changes_h_o_and_the_loss(page, server, tmp_path):
    before, loss = _status(page), _data(page, "current_spectra", "loss")
    page.locator(".po-pin button").click()
    _drag(page, "permeability_m2", -14.0)
    st = _settled(page, after=int(before["seq"]))
    k = float(_shown(page, "permeability_m2").removesuffix(" m²"))
    assert 5e-15 < k < 2e-14 and st["status"] == "ok"
    changes = int(st["submitted"]) - int(before["submitted"])
    solves = int(st["solved"]) - int(before["solved"])
    assert 1 <= solves < changes  # the drag's stale requests were skipped, not queued
    h_o = float(st["h-o"])
    assert abs(h_o / float(before["h-o"]) - 1) > 1e-3
    new_loss = _data(page, "current_spectra", "loss")
    assert max(abs(a / b - 1) for a, b in zip(new_loss, loss)) > 1e-2
    # the design as a case file, run by the installed script at the same (coarse) mesh
    exported = _export(page)
    assert exported.parent == server[1] and exported.suffix == ".toml"
    case = load_case(exported)
    assert case.pad.permeability == k and (case.numerics.nx, case.numerics.ny) == (40, 12)
    assert _run_harmonic(tmp_path, exported) == pytest.approx(h_o, rel=1e-6)
    page.locator(".po-published input").click()
    page.keyboard.type("flexible_porous_k1e-14")
    page.keyboard.press("Enter")
    page.locator(".po-legend").filter(has_text="published flexible_porous_k1e-14").wait_for(timeout=10000)
    folder = Path(os.environ.get("POROLUBE_SCREENSHOT_DIR", tmp_path))
    folder.mkdir(parents=True, exist_ok=True)
    shot = folder / "explore.png"
    page.keyboard.press("Escape")  # close the overlay list
    page.locator(".po-legend").click()
    page.mouse.move(0, 0)
    page.screenshot(path=str(shot), full_page=True)
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 50_000


def _current_colours(tab) -> list[str]:
    return tab.evaluate("""() => Array.from(Bokeh.documents[0].all_models)
        .filter(m => m.data_source && m.glyph && m.data_source.name === 'current_spectra')
        .map(m => { const c = m.glyph.line_color; return (c !== null && typeof c === 'object') ? c.value : c; })""")


def test_no_steady_state_shows_the_message(page):
    before = _status(page)
    assert set(_current_colours(page)) == {"#1f4e9c"}
    _drag(page, "load_N_per_m", CONTROLS["load_N_per_m"].end + 100.0)
    st = _settled(page, after=int(before["seq"]))
    assert _shown(page, "load_N_per_m") == "5000 N/m" and st["status"] == "no_steady_state"
    message = page.locator(".po-message").inner_text()
    assert message.startswith("No steady state:") and "Load capacity ≈ 3" in message
    assert "the last design that solved" in message
    text = page.locator("body").inner_text()
    assert "Traceback" not in text and "Error" not in text
    assert len(_data(page, "current_spectra", "storage")) == 81  # the last good curves stay ...
    assert set(_current_colours(page)) == {"#b5b5b5"}  # ... in grey


def test_operating_change_reuses_the_pad_and_exports_its_case(page, server):
    before = _status(page)
    _drag(page, "load_N_per_m", 800.0)
    st = _settled(page, after=int(before["seq"]))
    assert st["status"] == "ok" and "pad reused" in page.locator(".po-status").inner_text()
    load = float(_shown(page, "load_N_per_m").removesuffix(" N/m"))
    exported = _export(page)
    base = reference_case("flexible_porous_k1e-15")
    expected = Design.from_case(base).with_value("load_N_per_m", load).case(base, name=exported.stem)
    assert load_case(exported) == expected
    names = {p.name for p in server[1].iterdir()}
    assert {exported.name, exported.stem + "_curves.csv", exported.stem + "_profiles.csv"} <= names
