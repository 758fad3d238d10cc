"""The figures of one run, assembled from the plot functions, and rendered to file bytes.

:func:`run_figures` takes a :class:`porolube.analysis.results.RunResult` and returns its
figures by name; :func:`figure_files` renders each as PNG and PDF, with the run's
provenance in the files' metadata; :func:`run_figure_files` does both, sharing the
figures between two cores where it can (:mod:`porolube.report.parallel`).  Figures are pyplot-free :class:`matplotlib.figure.Figure`
objects, so nothing here touches a backend or pyplot's global state.  Every figure
names its case and the parameters that differ from the reference study (:func:`case_caption`,
values in engineering form): in its files' metadata, and in the ``screen`` style
(:mod:`porolube.report.style`) above its axes too.
The line plots' margins are measured from their labels once (:mod:`porolube.report.layout`);
the maps with colour bars keep matplotlib's constrained layout.

References
----------
docs/reproduce.md (figures ready for a paper: captions, units per unit depth, log scales).
"""
from __future__ import annotations

import io


from porolube.report import bearing_plots as bp
from porolube.report import harmonic_plots as hp
from porolube.report import history_plots as hip
from porolube.report import pad_plots as pp
from porolube.report import rheology_plots as rp
from porolube.report.layout import measured_layout
from porolube.report.ticks import unicode_log_labels

#: Formats every figure is written in.
FORMATS = ("png", "pdf")


def _flat(d: dict, prefix: str = "") -> dict:
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out |= _flat(v, key + ".")
        else:
            out[key] = v
    return out


def case_differences(case) -> dict:
    """Keys (dotted) whose values differ from the reference study's case of the same configuration.

    The reference of a case is the reference-study case with the same pad kind, saturation
    and permeability (docs/theory.md, "Reference parameters"); names, output settings and numerics are not compared.
    """
    from porolube.io.case import parse_case

    ref = parse_case({"pad": {"kind": case.pad.kind, "permeability": case.pad.permeability,
                              "saturated": case.pad.saturated}})
    mine, theirs = _flat(case.to_dict()), _flat(ref.to_dict())
    # a [history] differs by the keys it sets away from the section's defaults
    theirs |= {f"history.{k}": v for k, v in type(case.history)().model_dump(mode="json").items()}
    skip = ("name", "output.", "numerics.")
    return {k: v for k, v in mine.items() if not k.startswith(skip) and theirs.get(k) != v}


def case_caption(case) -> str:
    """"<name> — <configuration>, k = …" and what differs from the reference, in one line."""
    k = case.pad.permeability
    head = f"{case.name} — {case.configuration}" + (f", k = {k:.3g} m²" if k > 0 else "")
    diff = case_differences(case)
    if not diff:
        return head + " (reference parameters)"
    from porolube.io.sweep_file import key_unit
    from porolube.report.style import quantity_text

    shown = ", ".join(f"{key} = {quantity_text(v, key_unit(key))}" for key, v in list(diff.items())[:4])
    more = f" and {len(diff) - 4} more" if len(diff) > 4 else ""
    return f"{head}; differs from the reference: {shown}{more}"


def _figure(figsize, layout=None):
    """A pyplot-free figure; a grid of line plots gets its margins from
    :func:`porolube.report.layout.measured_layout` when it is complete (``layout=None``)."""
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout=layout)


def _per_depth(result) -> bool:
    """A plane pad's numbers are per unit depth (C in m²/N); a finite pad's are totals (m/N)."""
    return not getattr(result.model, "finite_width", False)


def _creep_fit(result, caption):
    """Creep data and fit, residuals; the axes labelled per unit depth (a plane bearing's C is in m²/N,
    a finite pad's in m/N)."""
    from porolube.io.names import label

    fig = _figure((6.5, 6))
    a, b = fig.subplots(2, 1, sharex=True, height_ratios=[3, 1.3])
    rp.plot_creep_fit(result.fit, a)
    rp.plot_residuals(result.fit, b)
    a.set_xlabel("")
    a.set_ylabel(label("compliance_m2_per_N" if _per_depth(result) else "compliance_m_per_N"))
    b.set_xlabel(label("time_s"))
    return fig


def _storage_loss(result, caption):
    """The fit's storage and loss, shaded outside the band the creep record constrains."""
    from porolube.io.names import label, name

    fig = _figure((6.5, 4.5))
    ax = fig.subplots()
    rp.plot_storage_loss(result.fit, ax=ax)
    ax.set_ylabel(f"storage K′, loss K″ {name('storage_N_per_m2' if _per_depth(result) else 'storage_N_per_m').unit_text}")
    for line in ax.get_lines():  # the primes as on every other figure
        line.set_label(line.get_label().replace("K''", "K″").replace("K'", "K′"))
    ax.legend(loc="upper left", fontsize="small")
    ax.set_xlabel(label("omega_rad_s"))
    return fig


def _damping(result, caption):
    from porolube.io.names import label

    fig = _figure((6.5, 4.5))
    ax = fig.subplots()
    rp.plot_damping(result.fit, ax=ax)
    ax.set_ylabel(label("damping_Ns_per_m2" if _per_depth(result) else "damping_Ns_per_m"))
    ax.set_xlabel(label("omega_rad_s"))
    return fig


def _profiles(result, caption):
    return bp.profiles_figure(result.steady, _figure((11, 4)))


def _film_vs_rigid(result, caption):
    s, rigid_pad = result.steady, result.companions["rigid_pad"]
    fig = _figure((11, 4))
    a, b = fig.subplots(1, 2)
    bp.plot_pressure_against_rigid(s, rigid_pad, ax=a)
    bp.plot_film_against_rigid(s, rigid_pad, ax=b)
    return fig


def _pad_fields(result, caption):
    from porolube.pad.fields import pad_fields

    s = result.steady
    return pp.pad_fields_figure(
        pad_fields(result.model.bearing.pad, s.pad_state), _figure((8, 8.5), layout="constrained"),
        title=(f"{caption}\n" if caption else "") + f"the steady state at W = {s.load:g} N/m (t = 0, before the load step)",
        when="steady state at W (t = 0)")


def _pore_pressure(result, caption):
    fig = _figure((7, 3), layout="constrained")  # an equal-aspect map and its colour bar
    bp.plot_pore_pressure(result.steady, result.model.bearing.pad.pad_mesh, ax=fig.subplots())
    return fig


def _width_pressure(result, caption):
    from porolube.report.width_plots import width_figure

    return width_figure(result.steady, result.companions.get("plane"), _figure((12, 4.5), layout="constrained"))


def _creep(result, caption):
    """The creep compliance of a creep test without a fitted chain."""
    fig = _figure((6.5, 4.5))
    ax = fig.subplots()
    c = result.creep
    ax.semilogx(c.t[1:], c.C[1:], "o-", ms=2)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("compliance C (m²/N, per unit depth)" if _per_depth(result) else "compliance C (m/N)")
    reason = result.failure.message if result.failure is not None else ""
    ax.set_title(f"creep compliance; no chain fitted: {reason[:90]}", fontsize="small")
    return fig


def _spectra_direct(result, caption):
    fig = _figure((12, 3.8))
    hp.plot_direct_spectra(result.harmonic, axes=fig.subplots(1, 3), per_depth=_per_depth(result))
    return fig


def _harmonic_comparison(result, caption):
    fig = _figure((12, 3.8))
    hp.plot_harmonic_comparison(result.harmonic, axes=fig.subplots(1, 3), per_depth=_per_depth(result))
    return fig


def _load_curve(result, caption):
    fig = _figure((6, 4))
    bp.plot_load_curve(result.load_curve, ax=fig.subplots())
    return fig


def _history(result, caption):
    fig = _figure((7, 5.5))
    hip.plot_history_series(result.history, fig.subplots(2, 1, sharex=True))
    return fig


def _history_loop(result, caption):
    fig = _figure((6, 4.5))
    hip.plot_load_film_loop(result.history, fig.subplots())
    return fig


def _history_snapshots(result, caption):
    fig = _figure((7, 5.5))
    hip.plot_snapshots(result.history, fig.subplots(2, 1, sharex=True))
    return fig


#: stem → (drawing function, its cost to build and render as PNG and PDF in 0.1 s, measured
#: warm on the reference cases (benchmarks/bench_rigid.py --command): how the figures are
#: shared between two cores
_FIGURES = {
    "profiles": (_profiles, 3.0), "film_vs_rigid": (_film_vs_rigid, 3.2), "pad_fields": (_pad_fields, 9.7),
    "pore_pressure": (_pore_pressure, 3.0), "creep_fit": (_creep_fit, 3.4), "storage_loss": (_storage_loss, 2.2),
    "damping": (_damping, 2.0), "creep": (_creep, 2.0), "spectra_direct": (_spectra_direct, 4.0),
    "harmonic_comparison": (_harmonic_comparison, 5.5), "load_curve": (_load_curve, 2.5),
    "history": (_history, 3.0), "history_loop": (_history_loop, 2.5), "history_snapshots": (_history_snapshots, 3.0),
    "width_pressure": (_width_pressure, 4.0),
}


def figure_stems(result) -> list[str]:
    """The stems of the figures :func:`run_figures` draws for ``result``, in order (none drawn)."""
    stems = []
    s = result.steady
    if s is not None and hasattr(s, "P_dofs"):  # a finite-width pad (docs/finite-width.md)
        stems.append("width_pressure")
    elif s is not None:
        stems.append("profiles")
        if result.companions.get("rigid_pad") is not None:
            stems.append("film_vs_rigid")
        if getattr(s, "pad_state", None) is not None:
            stems.append("pad_fields")
        elif s.pore_pressure is not None and getattr(result.model.bearing, "pad", None) is not None:
            stems.append("pore_pressure")
    if result.fit is not None and result.fit.success:
        stems += ["creep_fit", "storage_loss", "damping"]
    elif result.creep is not None:
        stems.append("creep")
    if result.harmonic is not None:
        stems.append("spectra_direct")
        if result.harmonic.fit is not None:
            stems.append("harmonic_comparison")
    if result.load_curve is not None and result.load_curve.load.size:
        stems.append("load_curve")
    h = getattr(result, "history", None)
    if h is not None and h.result.t.size > 1:
        stems.append("history")
        if h.history.periodic and h.result.t[-1] >= h.history.period:
            stems.append("history_loop")
        stems.append("history_snapshots")
    return stems


def run_figures(result, stems=None, style: str | None = None) -> dict:
    """The figures of a run, by file stem.

    profiles (P and h), pore_pressure (a rigid porous pad), film_vs_rigid and pad_fields
    (a flexible pad), creep_fit, storage_loss and damping (a creep test with a successful
    fit), creep (a creep test without one), spectra_direct (the direct K*(ω)),
    harmonic_comparison (fitted against direct) and load_curve.

    Parameters
    ----------
    result : RunResult
    stems : iterable of str, optional — draw only these of :func:`figure_stems` (default: all)
    style : str, optional — ``paper`` (default: no title; the caption is the figure's label and
        metadata) or ``screen`` (the caption above the axes); :mod:`porolube.report.style`

    Returns
    -------
    dict — stem → matplotlib Figure
    """
    from porolube.report.style import check_style, title as style_title

    caption = case_caption(result.case)
    screen = check_style(style) == "screen"
    wanted = figure_stems(result)
    if stems is not None:
        chosen = set(stems)
        wanted = [s for s in wanted if s in chosen]
    figs: dict = {}
    for name in wanted:
        fig = figs[name] = _FIGURES[name][0](result, caption if screen else "")
        title = style_title(fig, caption, style) if name != "pad_fields" else None
        fig.set_label(caption)
        unicode_log_labels(fig)  # "10⁻³" as text: mathtext labels cost more than the rest of a figure
        if fig.get_layout_engine() is None:
            measured_layout(fig, title)  # fixed margins, measured once: no layout solved while drawing
    return figs


def figure_bytes(fig, fmt: str, metadata: dict | None = None, dpi: int = 150) -> bytes:
    """One figure rendered in ``fmt`` ("png" or "pdf"), with ``metadata`` in the file."""
    buf = io.BytesIO()
    meta = None
    if metadata:
        keys = {"png": ("Title", "Software", "Source", "Comment", "Description"),
                "pdf": ("Title", "Creator", "Subject", "Keywords")}[fmt]
        meta = {k: str(v) for k, v in metadata.items() if k in keys}
    fig.savefig(buf, format=fmt, dpi=dpi, metadata=meta)
    return buf.getvalue()


def figure_files(figures: dict, provenance: dict | None = None) -> dict[str, bytes]:
    """``{stem.png: bytes, stem.pdf: bytes, …}`` for ``figures`` (stem → Figure)."""
    prov = provenance or {}
    text = ", ".join(f"{k}={prov[k]}" for k in ("version", "git_revision", "input_sha256", "date_utc") if k in prov)
    files = {}
    for stem, fig in figures.items():
        title = fig.get_label() or " ".join(fig.get_suptitle().split()) or stem
        png_meta = {"Title": title, "Software": f"porolube {prov.get('version', '')}".strip(), "Source": text,
                    "Comment": text, "Description": title}
        pdf_meta = {"Title": title, "Creator": f"porolube {prov.get('version', '')}".strip(), "Subject": text}
        files[f"{stem}.png"] = figure_bytes(fig, "png", png_meta)
        # the layout solved for the PNG holds for the PDF too (the same figure size): keep it
        # instead of solving it again (constrained layout is half of a figure's drawing time)
        fig.set_layout_engine("none")
        files[f"{stem}.pdf"] = figure_bytes(fig, "pdf", pdf_meta)
    return files


def _import_backends() -> None:
    """The renderers both processes of :func:`run_figure_files` use, imported once before forking."""
    import matplotlib.backends.backend_agg  # noqa: F401
    import matplotlib.backends.backend_pdf  # noqa: F401
    import matplotlib.figure  # noqa: F401


def run_figure_files(result, provenance: dict | None = None, workers: int | None = None,
                     style: str | None = None) -> dict[str, bytes]:
    """``figure_files(run_figures(result), provenance)``, drawn on two cores where it can.

    Parameters
    ----------
    result : RunResult
    provenance : dict, optional — as for :func:`figure_files`
    workers : int, optional — 1: draw in this process; default: share the figures with a
        forked process where :func:`porolube.report.parallel.can_fork` (Linux, a
        single-threaded caller, two cores), else draw here
    style : str, optional — ``paper`` (default) or ``screen`` (:func:`run_figures`)

    Returns
    -------
    dict — ``{stem.png: bytes, stem.pdf: bytes, …}`` in the order of :func:`figure_stems`
    """
    from porolube.report.parallel import drawn_on_two_cores

    stems = figure_stems(result)

    def draw(part):
        return figure_files(run_figures(result, part, style), provenance)

    if workers == 1:
        files = draw(stems)
    else:
        files = drawn_on_two_cores(draw, {s: _FIGURES[s][1] for s in stems}, prepare=_import_backends)
    return {f"{s}.{fmt}": files[f"{s}.{fmt}"] for s in stems for fmt in FORMATS}


__all__ = ["run_figures", "run_figure_files", "figure_stems", "figure_files", "figure_bytes", "case_caption",
           "case_differences", "FORMATS"]
