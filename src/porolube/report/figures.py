"""The figures of one run, assembled from the plot functions, and rendered to file bytes.

:func:`run_figures` takes a :class:`porolube.analysis.results.RunResult` and returns its
figures by name; :func:`figure_files` renders each as PNG and PDF, with the run's
provenance in the files' metadata.  Figures are pyplot-free :class:`matplotlib.figure.Figure`
objects, so nothing here touches a backend or pyplot's global state.  Every figure
names its case and the parameters that differ from the reference study (:func:`case_caption`).
The line plots' margins are measured from their labels once (:mod:`porolube.report.layout`);
the maps with colour bars keep matplotlib's constrained layout.

References
----------
Issue 13 (figures ready for a paper: captions, units per unit depth, log scales).
"""
from __future__ import annotations

import io


from porolube.report import bearing_plots as bp
from porolube.report import harmonic_plots as hp
from porolube.report import pad_plots as pp
from porolube.report import rheology_plots as rp
from porolube.report.layout import measured_layout
from porolube.report.ticks import unicode_log_labels
from porolube.report.titles import suptitle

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
    and permeability (SPEC §2); names, output settings and numerics are not compared.
    """
    from porolube.io.case import parse_case

    ref = parse_case({"pad": {"kind": case.pad.kind, "permeability": case.pad.permeability,
                              "saturated": case.pad.saturated}})
    mine, theirs = _flat(case.to_dict()), _flat(ref.to_dict())
    skip = ("name", "output.", "numerics.")
    return {k: v for k, v in mine.items() if not k.startswith(skip) and theirs.get(k) != v}


def case_caption(case) -> str:
    """"<name> — <configuration>, k = …" and what differs from the reference, in one line."""
    k = case.pad.permeability
    head = f"{case.name} — {case.configuration}" + (f", k = {k:.3g} m²" if k > 0 else "")
    diff = case_differences(case)
    if not diff:
        return head + " (reference parameters)"
    shown = ", ".join(f"{key} = {_short(v)}" for key, v in list(diff.items())[:4])
    more = f" and {len(diff) - 4} more" if len(diff) > 4 else ""
    return f"{head}; differs from the reference: {shown}{more}"


def _short(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[…]"
    return str(v)


def _figure(figsize, layout=None):
    """A pyplot-free figure; a grid of line plots gets its margins from
    :func:`porolube.report.layout.measured_layout` when it is complete (``layout=None``)."""
    from matplotlib.figure import Figure

    return Figure(figsize=figsize, layout=layout)


def _fit_figures(fit) -> dict:
    """The fit's figures, their axes labelled per unit depth (a bearing's creep is C in m²/N).

    The fitted spectra are shaded outside the band the creep record constrains.
    """
    from porolube.io.names import label, name

    creep = _figure((6.5, 6))
    a, b = creep.subplots(2, 1, sharex=True, height_ratios=[3, 1.3])
    rp.plot_creep_fit(fit, a)
    rp.plot_residuals(fit, b)
    a.set_xlabel("")
    a.set_ylabel(label("compliance_m2_per_N"))
    b.set_xlabel(label("time_s"))
    storage = _figure((6.5, 4.5))
    ax = storage.subplots()
    rp.plot_storage_loss(fit, ax=ax)
    ax.set_ylabel(f"storage K′, loss K″ {name('storage_N_per_m2').unit_text}")
    for line in ax.get_lines():  # the primes as on every other figure
        line.set_label(line.get_label().replace("K''", "K″").replace("K'", "K′"))
    ax.legend(loc="upper left", fontsize="small")
    ax.set_xlabel(label("omega_rad_s"))
    damping = _figure((6.5, 4.5))
    ax = damping.subplots()
    rp.plot_damping(fit, ax=ax)
    ax.set_ylabel(label("damping_Ns_per_m2"))
    ax.set_xlabel(label("omega_rad_s"))
    return {"creep_fit": creep, "storage_loss": storage, "damping": damping}


def run_figures(result) -> dict:
    """The figures of a run, by file stem.

    profiles (P and h), pore_pressure (a rigid porous pad), film_vs_rigid and pad_fields
    (a flexible pad), creep_fit, storage_loss and damping (a creep test with a successful
    fit), creep (a creep test without one), spectra_direct (the direct K*(ω)),
    harmonic_comparison (fitted against direct) and load_curve.

    Parameters
    ----------
    result : RunResult

    Returns
    -------
    dict — stem → matplotlib Figure
    """
    figs: dict = {}
    caption = case_caption(result.case)
    s = result.steady
    if s is not None:
        figs["profiles"] = bp.profiles_figure(s, _figure((11, 4)))
        rigid_pad = result.companions.get("rigid_pad")
        if rigid_pad is not None:
            fig = _figure((11, 4))
            a, b = fig.subplots(1, 2)
            bp.plot_pressure_against_rigid(s, rigid_pad, ax=a)
            bp.plot_film_against_rigid(s, rigid_pad, ax=b)
            figs["film_vs_rigid"] = fig
        model = result.model
        if getattr(s, "pad_state", None) is not None:
            from porolube.pad.fields import pad_fields

            figs["pad_fields"] = pp.pad_fields_figure(
                pad_fields(model.bearing.pad, s.pad_state), _figure((8, 8.5), layout="constrained"),
                title=f"{caption}\nthe steady state at W = {s.load:g} N/m (t = 0, before the load step)",
                when="steady state at W (t = 0)")
        elif s.pore_pressure is not None and getattr(model.bearing, "pad", None) is not None:
            fig = _figure((7, 3), layout="constrained")  # an equal-aspect map and its colour bar
            bp.plot_pore_pressure(s, model.bearing.pad.pad_mesh, ax=fig.subplots())
            figs["pore_pressure"] = fig
    if result.fit is not None and result.fit.success:
        figs |= _fit_figures(result.fit)
    elif result.creep is not None:
        fig = _figure((6.5, 4.5))
        ax = fig.subplots()
        c = result.creep
        ax.semilogx(c.t[1:], c.C[1:], "o-", ms=2)
        ax.set_xlabel("time t (s)")
        ax.set_ylabel("compliance C (m²/N, per unit depth)")
        reason = result.failure.message if result.failure is not None else ""
        ax.set_title(f"creep compliance; no chain fitted: {reason[:90]}", fontsize="small")
        figs["creep"] = fig
    h = result.harmonic
    if h is not None:
        fig = _figure((12, 3.8))
        hp.plot_direct_spectra(h, axes=fig.subplots(1, 3))
        figs["spectra_direct"] = fig
        if h.fit is not None:
            fig = _figure((12, 3.8))
            hp.plot_harmonic_comparison(h, axes=fig.subplots(1, 3))
            figs["harmonic_comparison"] = fig
    if result.load_curve is not None and result.load_curve.load.size:
        fig = _figure((6, 4))
        bp.plot_load_curve(result.load_curve, ax=fig.subplots())
        figs["load_curve"] = fig
    for name, fig in figs.items():
        title = suptitle(fig, caption, fontsize="small") if name != "pad_fields" else None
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
        title = " ".join(fig.get_suptitle().split()) or stem
        png_meta = {"Title": title, "Software": f"porolube {prov.get('version', '')}".strip(), "Source": text,
                    "Comment": text}
        pdf_meta = {"Title": title, "Creator": f"porolube {prov.get('version', '')}".strip(), "Subject": text}
        files[f"{stem}.png"] = figure_bytes(fig, "png", png_meta)
        # the layout solved for the PNG holds for the PDF too (the same figure size): keep it
        # instead of solving it again (constrained layout is half of a figure's drawing time)
        fig.set_layout_engine("none")
        files[f"{stem}.pdf"] = figure_bytes(fig, "pdf", pdf_meta)
    return files


__all__ = ["run_figures", "figure_files", "figure_bytes", "case_caption", "case_differences", "FORMATS"]
