"""The explorer's page: Bokeh widgets and figures around :meth:`Explorer.update`.

One :class:`ExplorerPage` per browser tab.  Every control change makes a new
:class:`porolube.explore.state.Design` and hands it to the page's :class:`Solver`, a
background thread that always takes the *newest* request: while one solve runs, further
changes (a slider being dragged) overwrite the one waiting request, so no queue of stale
solves builds up, and the status line says "solving…" until the newest design is shown.
The solver's results come back to the page through Bokeh's ``add_next_tick_callback``,
the one thread-safe way into a server document.

A design without a steady state, or a value the case refuses, shows its one-line message
(and the load capacity where the solver found it) and leaves the last good curves drawn
in grey; no traceback reaches the page.  The page computes nothing itself and writes no
file except an export (:mod:`porolube.explore.export`), into the folder given on the
command line.  Nothing typed into the page is evaluated: the only text-like inputs are
numbers and choices from fixed lists, checked again here.

References
----------
docs/explore.md (controls, views, comparison, export, responsiveness, safety).
"""
from __future__ import annotations

import html
import math
import sys
import threading
from collections.abc import Callable
from pathlib import Path

import numpy as np

from porolube.errors import UserInputError
from porolube.explore.export import write_export
from porolube.explore.overlays import REFERENCE_OVERLAYS, published_chains, published_curves
from porolube.explore.state import CONTROLS, MESH_LEVELS, PAD_KINDS, Band, Design
from porolube.explore.update import Curves, DesignUpdate, Explorer
from porolube.io.names import name as quantity

__all__ = ["Solver", "ExplorerPage", "PIN_SLOTS", "MARKER_HZ"]

#: Pinned designs the page holds at once.
PIN_SLOTS = 6
#: The marker band shown at start (Hz): walking to running gait.
MARKER_HZ = (0.5, 2.0)
#: ω = 2π f: the spectra are drawn against ω (rad/s), the band and marker are entered in Hz.
TWO_PI = 2 * np.pi

CURRENT_COLOR = "#1f4e9c"
GREY = "#b5b5b5"
PIN_COLORS = ("#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2")
REFERENCE_COLORS = ("#17becf", "#7f7f7f", "#bcbd22", "#1f77b4", "#aec7e8", "#ff9896", "#98df8a", "#c5b0d5",
                    "#c49c94", "#f7b6d2")
PUBLISHED_COLORS = ("#393b79", "#637939", "#8c6d31", "#843c39", "#7b4173", "#3182bd", "#e6550d", "#31a354")

#: Controls that only a flexible pad has.
FLEXIBLE_ONLY = ("youngs_modulus_Pa", "poisson_ratio", "prony_time_scale")

#: (source column, names-table key) of the four spectrum figures.
SPECTRA = (("storage", "storage_N_per_m2"), ("loss", "loss_N_per_m2"), ("damping", "damping_Ns_per_m2"),
           ("loss_factor", "loss_factor"))


# --------------------------------------------------------------------------- the solver thread


class Solver:
    """Solves the newest design request in a background thread; stale requests are skipped.

    Parameters
    ----------
    explorer : Explorer
    deliver : callable — ``deliver(kind, tag, update)`` with each result, from the solver's
        thread (the page passes it through ``add_next_tick_callback``)
    threaded : bool — False solves at once in the caller's thread (tests, scripts)

    Attributes
    ----------
    skipped : int — design requests overwritten before they were solved
    solved : int — updates computed
    """

    def __init__(self, explorer: Explorer, deliver: Callable[[str, object, DesignUpdate], None], threaded: bool = True):
        self.explorer = explorer
        self._deliver = deliver
        self._threaded = threaded
        self._cv = threading.Condition()
        self._design_job: tuple | None = None
        self._extra_jobs: list[tuple] = []
        self._stopped = False
        self.skipped = 0
        self.solved = 0
        self._thread = None
        if threaded:
            self._thread = threading.Thread(target=self._loop, name="porolube-explore-solver", daemon=True)
            self._thread.start()

    def submit(self, seq: int, design: Design, band: Band) -> None:
        """Ask for ``design``; a request still waiting is replaced (and counted as skipped)."""
        if not self._threaded:
            self._run(("design", seq, design, band, None))
            return
        with self._cv:
            if self._design_job is not None:
                self.skipped += 1
            self._design_job = ("design", seq, design, band, None)
            self._cv.notify()

    def submit_extra(self, tag, design: Design, band: Band, base=None) -> None:
        """Ask for an overlay (solved after any waiting design request)."""
        job = ("extra", tag, design, band, base)
        if not self._threaded:
            self._run(job)
            return
        with self._cv:
            self._extra_jobs.append(job)
            self._cv.notify()

    def stop(self) -> None:
        """End the thread after the solve in progress (requests still waiting are dropped)."""
        with self._cv:
            self._stopped = True
            self._design_job, self._extra_jobs = None, []
            self._cv.notify()

    def join(self, timeout: float | None = None) -> None:
        """Wait for the thread to end (after :meth:`stop`)."""
        if self._thread is not None:
            self._thread.join(timeout)

    def _loop(self) -> None:
        while True:
            with self._cv:
                while not self._stopped and self._design_job is None and not self._extra_jobs:
                    self._cv.wait()
                if self._stopped:
                    return
                if self._design_job is not None:
                    job, self._design_job = self._design_job, None
                else:
                    job = self._extra_jobs.pop(0)
            self._run(job)

    def _run(self, job: tuple) -> None:
        kind, tag, design, band, base = job
        try:
            # a tab closed while its request waited for the explorer: its work is dropped
            update = self.explorer.update(design, band, base=base, cancelled=lambda: self._stopped)
            if update is None:
                return
        except Exception as exc:  # a defect: one line on the page and the terminal, never a traceback
            first = str(exc).splitlines()[0] if str(exc) else ""
            sys.stderr.write(f"porolube explore: internal error (please report): {type(exc).__name__}: {first}\n")
            update = DesignUpdate(design=design, band=band, status="failed",
                                  message=f"internal error (please report): {type(exc).__name__}: {first}")
        self.solved += 1
        self._deliver(kind, tag, update)


# --------------------------------------------------------------------------- formatting


def _fmt(value: float | None, scale: float = 1.0, unit: str = "", digits: int = 4) -> str:
    if value is None or not math.isfinite(value):
        return "–"
    return f"{value / scale:.{digits}g} {unit}".strip()


def _pm(estimate: float | None) -> str:
    """" ± 0.4 %" after a number with an error estimate (docs/trust.md), "" without one."""
    if estimate is None or not math.isfinite(estimate):
        return ""
    return f" <span class='po-pm'>± {100 * estimate:.2g} %</span>"


def _js_format(control) -> str:
    """JavaScript (a fixed template, no user text) that shows a slider position as its value."""
    unit = f' + " {control.unit}"' if control.unit else ""
    if control.log:
        floor = f'if (tick < {control.floor!r}) return "nonporous"; ' if control.floor is not None else ""
        return f"{floor}return Number(Math.pow(10, tick).toPrecision(3)).toString(){unit};"
    decimals = max(0, -math.floor(math.log10(control.step) + 1e-9))
    return f"return Number(tick.toFixed({decimals})).toString(){unit};"


def _positive(values: np.ndarray) -> np.ndarray:
    """Values for a log axis: non-positive ones become NaN (a gap, said in the verdict)."""
    out = np.asarray(values, dtype=float).copy()
    out[~(out > 0)] = np.nan
    return out


def spectra_columns(curves: Curves | None) -> dict[str, list]:
    """The columns of a spectra source (empty without curves)."""
    if curves is None:
        return {"omega": [], "f": [], **{col: [] for col, _ in SPECTRA}}
    return {"omega": (2 * np.pi * curves.frequency_hz).tolist(), "f": curves.frequency_hz.tolist(),
            "storage": _positive(curves.storage).tolist(),
            "loss": _positive(curves.loss).tolist(), "damping": _positive(curves.damping).tolist(),
            "loss_factor": _positive(curves.loss_factor).tolist()}


def marker_summary(curves: Curves | None, lo_hz: float, hi_hz: float) -> str:
    """One line: the ranges of K′, K″, B and K″/K′ over the marker band (log-log interpolation)."""
    if curves is None:
        return ""
    f = curves.frequency_hz
    lo, hi = max(lo_hz, f[0]), min(hi_hz, f[-1])
    if not lo < hi:
        return f"marker band {lo_hz:g}–{hi_hz:g} Hz lies outside the computed band"
    grid = np.concatenate([[lo], f[(f > lo) & (f < hi)], [hi]])
    parts = []
    for col, key in SPECTRA:
        y = getattr(curves, col)
        if np.all(y > 0):
            v = np.exp(np.interp(np.log(grid), np.log(f), np.log(y)))
        else:
            v = np.interp(np.log(grid), np.log(f), y)
        n = quantity(key)
        parts.append(f"{n.text} {v.min():.3g}–{v.max():.3g} {n.unit}".strip())
    return f"in the marker band {lo_hz:g}–{hi_hz:g} Hz: " + "; ".join(parts)


def verdict(update: DesignUpdate) -> str:
    """The stability verdict in words (modes found from the band's samples)."""
    if update.harmonic is None:
        return "no verdict (no spectra)"
    modes = update.modes
    growing = modes[modes.real >= 0]
    if growing.size:
        worst = growing[np.argmax(growing.real)]
        text = f"UNSTABLE: a mode grows, s = {worst.real:.3g} {worst.imag:+.3g}i 1/s"
    elif modes.size:
        slow = modes[np.argmax(modes.real)]
        text = (f"stable: {modes.size} mode{'s' if modes.size > 1 else ''} found, all decaying "
                f"(slowest s = {slow.real:.3g} 1/s)")
    else:
        text = "stable: no mode found in the band (none grows)"
    if not update.storage_positive:
        text += "; K′ ≤ 0 somewhere in the band (not drawn on the log axis)"
    return text


# --------------------------------------------------------------------------- the page


class ExplorerPage:
    """The widgets, figures and state of one explorer tab.

    Parameters
    ----------
    explorer : Explorer — the computations (its base case sets the starting design)
    export_dir : path — where exports go (the only files the page writes)
    threaded : bool — solve in a background thread (the server); False solves at once (tests)

    Attributes
    ----------
    design : Design — the design the controls show
    band : Band — the frequency band
    current : DesignUpdate or None — the newest update shown
    last_good : DesignUpdate or None — the newest update with spectra
    pins : list of Curves
    """

    def __init__(self, explorer: Explorer, export_dir: str | Path, threaded: bool = True):
        self.explorer = explorer
        self.export_dir = Path(export_dir)
        self.base_design = explorer.base_design
        self.design = self.base_design
        self.band = Band()
        self.marker = MARKER_HZ
        self.current: DesignUpdate | None = None
        self.last_good: DesignUpdate | None = None
        self.pins: list[Curves] = []
        self.references: dict[str, Curves] = {}
        self.seq = 0
        self.shown_seq = 0
        self.doc = None
        self._quiet = False
        self._threaded = threaded
        self.solver = Solver(explorer, self._deliver, threaded=threaded)
        self._build()

    # ------------------------------------------------------------------ layout
    def _build(self) -> None:
        from bokeh.layouts import column, row
        from bokeh.models import (BoxAnnotation, Button, ColumnDataSource, CustomJS, CustomJSTickFormatter, Div,
                                  LogAxis, MultiChoice, NumericInput, RadioButtonGroup, Range1d, Slider)

        d = self.design
        self.kind = RadioButtonGroup(labels=list(PAD_KINDS), active=PAD_KINDS.index(d.kind), name="kind",
                                     css_classes=["po-kind"])
        self.kind.on_change("active", self._on_kind)
        mesh_labels = []
        for level in MESH_LEVELS:
            nx, ny = d.with_value("mesh", level).mesh_cells(self.explorer.base)
            mesh_labels.append(f"{level} ({nx} × {ny})")
        self.mesh = RadioButtonGroup(labels=mesh_labels, active=MESH_LEVELS.index(d.mesh), name="mesh",
                                     css_classes=["po-mesh"])
        self.mesh.on_change("active", self._on_mesh)
        self.sliders: dict[str, Slider] = {}
        for field, c in CONTROLS.items():
            s = Slider(start=c.start, end=c.end, step=c.step, value=c.position(getattr(d, field)), title=c.title,
                       format=CustomJSTickFormatter(code=_js_format(c)), name=f"slider_{field}",
                       css_classes=[f"po-slider-{field}"], width=300)
            s.on_change("value", self._slider_callback(field))
            self.sliders[field] = s
        self.f_min = NumericInput(value=self.band.f_min_hz, mode="float", title="band from (Hz)", width=140,
                                  name="f_min", css_classes=["po-fmin"])
        self.f_max = NumericInput(value=self.band.f_max_hz, mode="float", title="to (Hz)", width=140, name="f_max",
                                  css_classes=["po-fmax"])
        self.m_lo = NumericInput(value=self.marker[0], mode="float", title="marker from (Hz)", width=140,
                                 name="marker_lo", css_classes=["po-mlo"])
        self.m_hi = NumericInput(value=self.marker[1], mode="float", title="to (Hz)", width=140, name="marker_hi",
                                 css_classes=["po-mhi"])
        for w in (self.f_min, self.f_max):
            w.on_change("value", self._on_band)
        for w in (self.m_lo, self.m_hi):
            w.on_change("value", self._on_marker)
        self.pin_button = Button(label="pin current", name="pin", css_classes=["po-pin"], width=95)
        self.clear_button = Button(label="clear pins", name="clear", css_classes=["po-clear"], width=95)
        self.reset_button = Button(label="reset", name="reset", css_classes=["po-reset"], width=95)
        self.pin_button.on_click(self.pin_current)
        self.clear_button.on_click(self.clear_pins)
        self.reset_button.on_click(self.reset)
        self.ref_choice = MultiChoice(options=list(REFERENCE_OVERLAYS), value=[], title="reference cases",
                                      name="references", css_classes=["po-refs"], width=300)
        self.pub_choice = MultiChoice(options=list(published_chains()), value=[],
                                      title="published chains (Smyth & Green 2018)", name="published",
                                      css_classes=["po-published"], width=300)
        self.ref_choice.on_change("value", self._on_references)
        self.pub_choice.on_change("value", self._on_published)
        self.export_button = Button(label="export case TOML + curves CSV", button_type="success", name="export",
                                    css_classes=["po-export"], width=300)
        self.export_button.on_click(self.export)
        self.export_note = Div(text=f"exports go to <code>{html.escape(str(self.export_dir))}</code>", width=300,
                               name="export_note", css_classes=["po-export-note"])

        self.status = Div(text="", width=900, name="status", css_classes=["po-status-box"])
        self.message = Div(text="", width=900, name="message", css_classes=["po-message-box"])
        self.marker_note = Div(text="", width=900, name="marker_note", css_classes=["po-marker-note"])
        self.legend = Div(text="", width=900, name="legend", css_classes=["po-legend"])

        self.profiles = ColumnDataSource({"x": [], "h": [], "P": []}, name="current_profiles")
        self.spectra = ColumnDataSource(spectra_columns(None), name="current_spectra")
        self.pin_sources = [ColumnDataSource(spectra_columns(None), name=f"pin_{i}") for i in range(PIN_SLOTS)]
        self.ref_sources = {n: ColumnDataSource(spectra_columns(None), name=f"reference_{n}")
                            for n in REFERENCE_OVERLAYS}
        self.pub_sources = {n: ColumnDataSource(spectra_columns(None), name=f"published_{n}")
                            for n in published_chains()}

        h_fig = self._figure("film thickness h(x)", "position x (mm)", f"{quantity('h_m').text} (µm)", log=False)
        P_fig = self._figure("film pressure P(x)", "position x (mm)", f"{quantity('P_Pa').text} (MPa)", log=False)
        self.profile_lines = [h_fig.line("x", "h", source=self.profiles, line_width=2.5, color=CURRENT_COLOR),
                              P_fig.line("x", "P", source=self.profiles, line_width=2.5, color=CURRENT_COLOR)]
        self.current_lines, self.pin_lines, self.ref_lines, self.pub_lines = [], [], {}, {}
        self.boxes = []
        # spectra against ω (rad/s), as in every file, figure and report; f = ω/2π (Hz) on the top axis
        self.x_range = Range1d(TWO_PI * self.band.f_min_hz, TWO_PI * self.band.f_max_hz)
        self.hz_range = Range1d(self.band.f_min_hz, self.band.f_max_hz)
        self.x_range.js_on_change("start", CustomJS(args={"hz": self.hz_range},
                                                    code="hz.start = cb_obj.start / (2 * Math.PI);"))
        self.x_range.js_on_change("end", CustomJS(args={"hz": self.hz_range}, code="hz.end = cb_obj.end / (2 * Math.PI);"))
        figs = []
        for col, key in SPECTRA:
            n = quantity(key)
            fig = self._figure(n.text, quantity("omega_rad_s").label, n.label, log=True)
            fig.extra_x_ranges = {"hz": self.hz_range}
            fig.add_layout(LogAxis(x_range_name="hz", axis_label=quantity("frequency_hz").label), "above")
            for i, src in enumerate(self.pin_sources):
                self.pin_lines.append(fig.line("omega", col, source=src, line_width=1.8, line_dash="dashed",
                                               color=PIN_COLORS[i % len(PIN_COLORS)], visible=False))
            for i, (nm, src) in enumerate(self.ref_sources.items()):
                self.ref_lines.setdefault(nm, []).append(fig.line(
                    "omega", col, source=src, line_width=1.6, line_dash="dotted",
                    color=REFERENCE_COLORS[i % len(REFERENCE_COLORS)], visible=False))
            for i, (nm, src) in enumerate(self.pub_sources.items()):
                self.pub_lines.setdefault(nm, []).append(fig.line(
                    "omega", col, source=src, line_width=1.6, line_dash="dotdash",
                    color=PUBLISHED_COLORS[i % len(PUBLISHED_COLORS)], visible=False))
            self.current_lines.append(fig.line("omega", col, source=self.spectra, line_width=2.5, color=CURRENT_COLOR))
            box = BoxAnnotation(left=TWO_PI * self.marker[0], right=TWO_PI * self.marker[1], fill_color="#f2b134",
                                fill_alpha=0.18)
            fig.add_layout(box)
            self.boxes.append(box)
            figs.append(fig)
        controls = column(
            Div(text="<h3 style='margin:0'>porolube explore</h3>", width=300),
            Div(text="pad kind", width=300), self.kind, Div(text="mesh level", width=300), self.mesh,
            *self.sliders.values(), row(self.f_min, self.f_max), row(self.m_lo, self.m_hi),
            row(self.pin_button, self.clear_button, self.reset_button), self.ref_choice, self.pub_choice,
            self.export_button, self.export_note, width=320,
        )
        views = column(self.status, self.message, row(h_fig, P_fig), row(figs[0], figs[1]), row(figs[2], figs[3]),
                       self.marker_note, self.legend)
        self.root = row(controls, views, name="explorer")
        self._sync_enabled()
        self._show_status()

    def _figure(self, title: str, x_label: str, y_label: str, log: bool):
        from bokeh.models import DataRange1d
        from bokeh.plotting import figure

        kw = dict(x_axis_type="log", y_axis_type="log", x_range=self.x_range) if log else {}
        fig = figure(width=450, height=230, title=title, tools="pan,box_zoom,wheel_zoom,reset",
                     toolbar_location="right", y_range=DataRange1d(only_visible=True), **kw)
        fig.xaxis.axis_label = x_label
        fig.yaxis.axis_label = y_label
        fig.toolbar.logo = None
        fig.toolbar.autohide = True
        return fig

    def attach(self, doc, when_ready: bool = False) -> None:
        """Put the page into a Bokeh document and start its first solve.

        ``when_ready``: start it only when the browser says the page is there (Bokeh's
        ``document_ready`` event), so a page load that its client abandoned costs no solve.
        """
        self.doc = doc
        doc.title = "porolube explore"
        doc.add_root(self.root)
        if self._threaded:
            doc.on_session_destroyed(lambda context: self.solver.stop())
        if when_ready:
            from bokeh.events import DocumentReady

            doc.on_event(DocumentReady, lambda event: self.seq == 0 and self._submit())
        else:
            self._submit()

    # ------------------------------------------------------------------ requests and results
    def _submit(self) -> None:
        self.seq += 1
        self._show_status()
        self.solver.submit(self.seq, self.design, self.band)

    def _deliver(self, kind: str, tag, update: DesignUpdate) -> None:
        if not (self._threaded and self.doc is not None):
            self._apply(kind, tag, update)
            return
        try:
            self.doc.add_next_tick_callback(lambda: self._apply(kind, tag, update))
        except Exception:  # noqa: BLE001 - the tab was closed while its design was solving
            self.solver.stop()

    def _apply(self, kind: str, tag, update: DesignUpdate) -> None:
        if kind == "design":
            self._apply_design(tag, update)
        else:
            self._apply_reference(tag, update)

    def _apply_design(self, seq: int, update: DesignUpdate) -> None:
        if seq < self.shown_seq:
            return  # an older result than the one shown (cannot happen with one solver thread)
        self.shown_seq = seq
        self.current = update
        if update.ok:
            self.last_good = update
            s = update.steady
            self.profiles.data = {"x": (np.asarray(s.x) * 1e3).tolist(), "h": (np.asarray(s.h) * 1e6).tolist(),
                                  "P": (np.asarray(s.P) * 1e-6).tolist()}
            self.spectra.data = spectra_columns(update.curves)
            self._colour(CURRENT_COLOR)
            self.message.text = ""
        else:
            self._colour(GREY)
            self.message.text = self._failure_text(update)
        self._show_status()
        self._show_marker()
        self._show_legend()

    def _failure_text(self, u: DesignUpdate) -> str:
        head = {"invalid": "Not a valid design", "no_steady_state": "No steady state",
                "failed": "Solver failed"}[u.status]
        parts = [f"<b>{head}:</b> {html.escape(u.message.rstrip('.'))}."]
        if u.status == "no_steady_state":
            if u.capacity_N_per_m is not None:
                parts.append(f"Load capacity ≈ {u.capacity_N_per_m:.4g} N/m.")
            else:
                last = u.diagnostics.get("last_load_N_per_m")
                parts.append("Load capacity not found" + (f"; the steady branch from light loads reached {last:.4g} "
                                                          "N/m." if isinstance(last, (int, float)) else "."))
        if self.last_good is not None:
            parts.append("The curves in grey are the last design that solved.")
        return (f"<div class='po-message po-{u.status}' data-status='{u.status}' style='color:#a40000'>"
                + " ".join(parts) + "</div>")

    def _colour(self, color: str) -> None:
        for r in self.current_lines + self.profile_lines:
            r.glyph.line_color = color

    def _show_status(self) -> None:
        busy = self.seq != self.shown_seq
        u = self.current
        attrs = {"data-state": "busy" if busy else "idle", "data-seq": str(self.shown_seq),
                 "data-submitted": str(self.seq), "data-solved": str(self.solver.solved),
                 "data-status": u.status if u is not None else "none"}
        lines = []
        if u is not None and u.steady is not None:
            attrs |= {"data-h-o": repr(u.h_o_m), "data-min-film": repr(u.min_film_m)}
            est = u.estimates or {}
            lines.append(f"<b>computed outlet film h_o = <span class='po-h-o'>{_fmt(u.h_o_m, 1e-6, 'µm')}</span></b>"
                         f"{_pm(est.get('steady.h_o_m'))} · "
                         f"minimum film = <span class='po-min-film'>{_fmt(u.min_film_m, 1e-6, 'µm')}</span>"
                         f"{_pm(est.get('steady.min_film_m'))} · "
                         f"load carried {_fmt(u.steady.load, 1, 'N/m')}")
            if "storage" in est:
                worst = max(float(np.nanmax(est["storage"])), float(np.nanmax(est["loss"])))
                lines.append(f"<span class='po-estimate' data-impedance-estimate='{worst!r}'>numerical error "
                             f"estimate of K*(ω) over the band: up to {100 * worst:.2g} % of |K*| (one mesh level "
                             f"coarser; docs/trust.md)</span>")
        if u is not None and u.ok:
            lines.append(f"<span class='po-verdict'>{html.escape(verdict(u))}</span>")
            lines.append(f"update {u.seconds:.2f} s ({'pad reused' if u.reused_pad else 'new pad'}; "
                         f"{u.design.mesh} mesh, {u.band.n_points} frequencies)")
        state = ("<span class='po-busy' style='color:#b06000'><b>solving…</b></span>" if busy
                 else "<span class='po-idle' style='color:#2a7a2a'>up to date</span>")
        if self.solver.skipped:
            state += f" ({self.solver.skipped} superseded change{'s' if self.solver.skipped > 1 else ''} skipped)"
        attr_text = " ".join(f'{k}="{html.escape(v)}"' for k, v in attrs.items())
        self.status.text = f"<div class='po-status' {attr_text}>{state}<br>{'<br>'.join(lines)}</div>"

    def _show_marker(self) -> None:
        lo, hi = self.marker
        for box in self.boxes:
            box.left, box.right = TWO_PI * lo, TWO_PI * hi
        curves = self.last_good.curves if self.last_good is not None else None
        self.marker_note.text = html.escape(marker_summary(curves, lo, hi))

    def _show_legend(self) -> None:
        items = []

        def swatch(color, dash, label):
            style = f"display:inline-block;width:28px;border-top:3px {dash} {color};margin-right:6px"
            items.append(f"<span style='margin-right:14px'><span style='{style}'></span>{html.escape(label)}</span>")

        if self.last_good is not None:
            swatch(CURRENT_COLOR if self.current is self.last_good else GREY, "solid",
                   "current: " + self.last_good.design.label(self.base_design))
        for i, c in enumerate(self.pins):
            swatch(PIN_COLORS[i % len(PIN_COLORS)], "dashed", c.label)
        for i, nm in enumerate(REFERENCE_OVERLAYS):
            if nm in self.ref_choice.value:
                shown = nm in self.references
                swatch(REFERENCE_COLORS[i % len(REFERENCE_COLORS)], "dotted",
                       f"reference {nm}" + ("" if shown else " (solving…)"))
        for i, nm in enumerate(self.pub_sources):
            if nm in self.pub_choice.value:
                swatch(PUBLISHED_COLORS[i % len(PUBLISHED_COLORS)], "dotted", published_chains()[nm].label)
        self.legend.text = "<div class='po-curves'>" + " ".join(items) + "</div>"

    # ------------------------------------------------------------------ controls
    def _slider_callback(self, field: str):
        def callback(attr, old, new):
            if self._quiet:
                return
            try:
                value = CONTROLS[field].value(new)
            except UserInputError as exc:
                self.message.text = html.escape(str(exc))
                return
            if value == getattr(self.design, field):
                return
            self.design = self.design.with_value(field, value)
            self._submit()
        return callback

    def _on_kind(self, attr, old, new) -> None:
        if self._quiet or not (isinstance(new, int) and 0 <= new < len(PAD_KINDS)):
            return
        self.design = self.design.with_value("kind", PAD_KINDS[int(new)])
        self._sync_enabled()
        self._submit()

    def _sync_enabled(self) -> None:
        """A rigid pad has no skeleton: its modulus, Poisson's ratio and Prony sliders are greyed out."""
        for field in FLEXIBLE_ONLY:
            self.sliders[field].disabled = self.design.kind == "rigid"

    def _on_mesh(self, attr, old, new) -> None:
        if self._quiet or not (isinstance(new, int) and 0 <= new < len(MESH_LEVELS)):
            return
        self.design = self.design.with_value("mesh", MESH_LEVELS[int(new)])
        self._submit()
        self._refresh_references()

    def _on_band(self, attr, old, new) -> None:
        try:
            band = Band(float(self.f_min.value), float(self.f_max.value), self.band.n_points)
        except (TypeError, ValueError, UserInputError) as exc:
            self.message.text = html.escape(str(exc) if isinstance(exc, UserInputError) else
                                            "frequency band: enter two numbers (Hz)")
            return
        self.band = band
        self.x_range.start, self.x_range.end = TWO_PI * band.f_min_hz, TWO_PI * band.f_max_hz
        self.hz_range.start, self.hz_range.end = band.f_min_hz, band.f_max_hz
        self._submit()
        self._refresh_references()
        self._on_published(None, None, self.pub_choice.value)

    def _on_marker(self, attr, old, new) -> None:
        try:
            lo, hi = float(self.m_lo.value), float(self.m_hi.value)
        except (TypeError, ValueError):
            self.message.text = "marker band: enter two numbers (Hz)"
            return
        if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
            self.message.text = html.escape(f"marker band: need 0 < from < to (Hz), got {lo:g} to {hi:g}")
            return
        self.marker = (lo, hi)
        self._show_marker()

    def pin_current(self) -> None:
        """Keep the current design's curves as a reference curve ("pin current")."""
        u = self.current
        if u is None or not u.ok:
            self.message.text = "nothing to pin: the current design has no spectra"
            return
        if len(self.pins) >= PIN_SLOTS:
            self.message.text = f"{PIN_SLOTS} designs are pinned: clear them first"
            return
        label = f"pin {len(self.pins) + 1}: {u.design.label(self.base_design)}"
        self.pins.append(u.curves.relabelled(label))
        self._show_pins()

    def clear_pins(self) -> None:
        """Remove every pinned curve ("clear pins")."""
        self.pins = []
        self._show_pins()

    def _show_pins(self) -> None:
        for i, src in enumerate(self.pin_sources):
            src.data = spectra_columns(self.pins[i] if i < len(self.pins) else None)
        for j, line in enumerate(self.pin_lines):
            line.visible = (j % PIN_SLOTS) < len(self.pins)
        self._show_legend()

    def reset(self) -> None:
        """Return the controls to the starting design, at the current mesh level ("reset")."""
        self.set_design(self.base_design.with_value("mesh", self.design.mesh))

    def set_design(self, design: Design) -> None:
        """Show ``design`` in the controls and solve it (one request, whatever changed)."""
        self._quiet = True
        try:
            for field, s in self.sliders.items():
                s.value = CONTROLS[field].position(getattr(design, field))
            self.kind.active = PAD_KINDS.index(design.kind)
            self.mesh.active = MESH_LEVELS.index(design.mesh)
        finally:
            self._quiet = False
        self.design = design
        self._sync_enabled()
        self._submit()

    # ------------------------------------------------------------------ overlays
    def _reference_key(self, name: str) -> tuple:
        return (name, self.design.mesh, self.band)

    def _refresh_references(self) -> None:
        self.references = {}
        for nm in REFERENCE_OVERLAYS:
            self.ref_sources[nm].data = spectra_columns(None)
        self._on_references(None, None, self.ref_choice.value)

    def _on_references(self, attr, old, new) -> None:
        from porolube.io.case import reference_case

        chosen = [n for n in (new or []) if n in REFERENCE_OVERLAYS]
        for nm, lines in self.ref_lines.items():
            for line in lines:
                line.visible = nm in chosen and nm in self.references
        for nm in chosen:
            if nm not in self.references:
                ref = reference_case(nm)
                self.solver.submit_extra(self._reference_key(nm), Design.from_case(ref, mesh=self.design.mesh),
                                         self.band, base=ref)
        self._show_legend()

    def _apply_reference(self, key: tuple, update: DesignUpdate) -> None:
        nm = key[0]
        if key != self._reference_key(nm):
            return  # computed for another mesh level or band
        if not update.ok:
            self.message.text = html.escape(f"reference {nm}: {update.message}")
            return
        self.references[nm] = update.curves.relabelled(f"reference {nm}")
        self.ref_sources[nm].data = spectra_columns(update.curves)
        self._on_references(None, None, self.ref_choice.value)

    def _on_published(self, attr, old, new) -> None:
        chosen = [n for n in (new or []) if n in self.pub_sources]
        for nm, src in self.pub_sources.items():
            src.data = spectra_columns(published_curves(nm, self.band) if nm in chosen else None)
            for line in self.pub_lines[nm]:
                line.visible = nm in chosen
        self._show_legend()

    # ------------------------------------------------------------------ export
    def shown_curves(self) -> list[Curves]:
        """The curves on the page: the current design (if solved), the pins, the overlays shown."""
        out = []
        if self.current is not None and self.current.ok:
            out.append(self.current.curves.relabelled("current: " + self.current.design.label(self.base_design)))
        out += self.pins
        out += [self.references[n] for n in REFERENCE_OVERLAYS if n in self.ref_choice.value and n in self.references]
        out += [published_curves(n, self.band) for n in self.pub_sources if n in self.pub_choice.value]
        return out

    def export(self) -> None:
        """Write the current design's case and the shown curves into the export folder ("export")."""
        u = self.current
        if u is None or u.case is None:
            self.message.text = "nothing to export: the current design is not a valid case"
            return
        try:
            paths = write_export(self.export_dir, u.case, self.shown_curves(), u.steady)
        except UserInputError as exc:
            self.message.text = html.escape(str(exc))
            return
        names = ", ".join(p.name for p in paths)
        case_file = html.escape(str(paths[0]))
        self.export_note.text = (f"<span class='po-exported' data-case='{case_file}'>wrote {html.escape(names)}"
                                 f" in <code>{html.escape(str(self.export_dir))}</code></span>")
