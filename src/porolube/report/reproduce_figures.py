"""The study's figures, drawn from the case folders of a :class:`porolube.analysis.reproduce.Study`.

Analogues of the study's Figures 3, 4(a,b), 5, 7(a,b), 9(a,b) and 10(a,b) — creep
displacement; compliance with its fits; rigid storage and loss; rigid/porous compliance;
rigid against flexible compliance, storage and loss; film thickness and pressure profiles;
flexible/porous compliance, storage and loss — with the published chains as dashed curves
wherever a compliance, storage or loss is drawn; and three figures only this model can
draw: the fitted against the direct K*(ω) of every configuration (each error relative to
its own direct value), the damping B(ω) of all configurations on one axis, and the load
curves h_o(W).

Every function returns pyplot-free :class:`matplotlib.figure.Figure` objects (no backend is
chosen); :func:`study_figures` gives them by file stem with a caption each.  One units
convention on every axis: the labels of :mod:`porolube.io.names` (per unit depth), with an
SI prefix where a linear axis needs one (µm, mm, kPa).  Log scales where data span decades.

References
----------
docs/reproduce.md; docs/theory.md, "Creep test", "Fractional Kelvin–Voigt models".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from porolube.io.published import published_chain
from porolube.io.names import label, name

__all__ = ["study_figures", "build_figure", "FIGURES", "FigureNote", "case_colour", "prefixed_label"]

#: Figure stems in the order the report shows them.
FIGURES = ("creep_displacement", "compliance_fits", "rigid_storage_loss", "rigid_porous_compliance",
           "rigid_vs_flexible", "film_profiles", "flexible_porous", "fitted_vs_direct", "damping_all",
           "load_curves")

_K_COLOURS = {0.0: "k", 1e-16: "C0", 1e-15: "C2", 1e-14: "C1", 1e-13: "C3"}


def case_colour(c) -> str:
    """One colour per permeability, the same for the rigid and the flexible pad."""
    for k, colour in _K_COLOURS.items():
        if np.isclose(c.permeability, k, rtol=1e-9, atol=0.0):
            return colour
    return "C4"


def _short(c) -> str:
    k = c.permeability
    return f"{c.kind}, {'k = 0' if k == 0 else f'k = {k:.0e} m²'}"


def prefixed_label(key: str, unit: str) -> str:
    """The names-table label of ``key`` with its unit written with an SI prefix (``µm``)."""
    n = name(key)
    return f"{n.text} ({unit}{', per unit depth' if n.per_depth else ''})"


def _figure(width: float, height: float):
    from matplotlib.figure import Figure

    return Figure(figsize=(width, height), layout="constrained")


def _panel_tag(ax, tag: str) -> None:
    """``(a)`` and the panel's own title, left above the axes."""
    words = ax.get_title()
    # padded, so that a linear axis's offset text (1e−8) sits below it, not on it
    ax.set_title(f"({tag}) {words}".rstrip(), loc="left", fontsize="small", pad=14)
    ax.set_title("")


def _creep(c):
    t = c.table("creep")
    if t is None:
        return None
    keep = t["time_s"] > 0
    return t["time_s"][keep], t["displacement_m"][keep], t["compliance_m2_per_N"][keep]


def _times(c, n: int = 300):
    cr = _creep(c)
    return None if cr is None else np.logspace(np.log10(cr[0][0]), np.log10(cr[0][-1]), n)


def _omega():
    from porolube.rheology.spectrum import default_omega

    return default_omega()


def _legend(ax, **kw) -> None:
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(fontsize="x-small", **kw)


def _published_note(ax) -> None:
    ax.plot([], [], "--", color="0.4", label="published chain (dashed)")


def _data_band(ax, cases) -> None:
    """Grey outside ω ≥ 1/t_end of every case's creep record (where the fits are extrapolations)."""
    ends = [_creep(c)[0][-1] for c in cases if _creep(c) is not None]
    starts = [_creep(c)[0][0] for c in cases if _creep(c) is not None]
    if not ends:
        return
    lo, hi = ax.get_xlim()
    ax.axvspan(lo, 1.0 / min(ends), color="0.92", zorder=0, lw=0)
    if 1.0 / max(starts) < hi:
        ax.axvspan(1.0 / max(starts), hi, color="0.92", zorder=0, lw=0)
    ax.set_xlim(lo, hi)


# --------------------------------------------------------------------------- the panels

def plot_displacement(ax, cases) -> None:
    for c in cases:
        cr = _creep(c)
        if cr is not None:
            ax.loglog(cr[0], cr[1], color=case_colour(c), label=_short(c))
    ax.set_xlabel(label("time_s"))
    ax.set_ylabel(label("displacement_m"))
    _legend(ax, loc="lower right")


def plot_compliance(ax, cases, fits=("fit",), log_y: bool = False, data: bool = True, published: bool = True,
                    colour: str | None = None, labels: str = "case"):
    """C(t) of ``cases``: the data (circles), the fitted chains (``fits``) and the published chains (dashed).

    ``labels="case"`` labels one line per case (add :func:`_style_key` for the line styles);
    ``labels="all"`` labels every line.
    """
    styles = {"fit": ("-", "fit"), "fit_one": ("-", "1 element"), "fit_two": (":", "2 elements")}
    for c in cases:
        cr, hue = _creep(c), colour or case_colour(c)
        if cr is None:
            continue
        t = _times(c)
        every = labels == "all"
        if data:
            step = max(1, cr[0].size // 60)
            ax.plot(cr[0][::step], cr[2][::step], "o", ms=2.5, mfc="none", color=hue, alpha=0.8,
                    label=f"{_short(c)}: computed" if every else None)
        for i, which in enumerate(fits):
            chain = c.chain(which)
            if chain is not None:
                ls, words = styles[which]
                text = f"{_short(c)}: {words}" + (f" ({len(chain)} el.)" if which == "fit" else "")
                ax.plot(t, chain.compliance(t), ls, color=hue, lw=1.2,
                        label=text if every else (_short(c) if i == 0 else None))
        pub = published_chain(c.name) if published else None
        if pub is not None:
            ax.plot(t, pub.compliance(t), "--", color=hue, lw=1.0, alpha=0.9,
                    label=f"{_short(c)}: published" if every else None)
    ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    ax.set_xlabel(label("time_s"))
    ax.set_ylabel(label("compliance_m2_per_N"))


def _style_key(ax, fit_words: str = "fit", data: bool = True, two: bool = False) -> None:
    """Legend entries for the line styles of :func:`plot_compliance` (grey proxies)."""
    if data:
        ax.plot([], [], "o", ms=3, mfc="none", color="0.4", label="computed")
    ax.plot([], [], "-", color="0.4", label=fit_words)
    if two:
        ax.plot([], [], ":", color="0.4", label="2 elements")
    ax.plot([], [], "--", color="0.4", label="published chain")


def plot_storage_loss(axes, cases, which: str = "fit", published: bool = True, direct: bool = False,
                      colour: str | None = None):
    """K′ (axes[0]) and K″ (axes[1]) of the fitted chains (solid), published (dashed), direct (dotted)."""
    w = _omega()
    given = colour
    for c in cases:
        colour = given or case_colour(c)
        chain = c.chain(which)
        pub = published_chain(c.name) if published else None
        d = c.table("spectra_direct") if direct else None
        for ax, part in ((axes[0], np.real), (axes[1], np.imag)):
            if chain is not None:
                ax.loglog(w, part(chain.impedance(w)), "-", color=colour, lw=1.2, label=_short(c))
            if pub is not None:
                ax.loglog(w, part(pub.impedance(w)), "--", color=colour, lw=1.0)
            if d is not None:
                col = "storage_N_per_m2" if part is np.real else "loss_N_per_m2"
                ax.loglog(d["omega_rad_s"], np.abs(d[col]), ":", color=colour, lw=1.0)
    for ax, key in ((axes[0], "storage_N_per_m2"), (axes[1], "loss_N_per_m2")):
        ax.set_xlabel(label("omega_rad_s"))
        ax.set_ylabel(label(key))
        _data_band(ax, cases)


# --------------------------------------------------------------------------- the figures

@dataclass(frozen=True)
class FigureNote:
    """What a study figure carries besides its drawing: the quick-run statement in full (the
    screen style's second title line) and short (the paper style's corner note), and the style."""

    text: str = ""
    short: str = ""
    style: str = "paper"


def _suptitle(fig, title: str, note: "FigureNote | str") -> None:
    from porolube.report.style import title as style_title

    if not isinstance(note, FigureNote):
        note = FigureNote(note, note)
    style_title(fig, title, note.style, note.text if note.style == "screen" else note.short)
    if note.text:  # the files' metadata hold the quick-run statement in full, whatever the style
        fig.set_label(" ".join(f"{title}. {note.text}".split()))


def fig_creep_displacement(study, note: str):
    fig = _figure(10, 3.8)
    a, b = fig.subplots(1, 2, sharey=True)
    plot_displacement(a, study.rigid)
    plot_displacement(b, study.flexible)
    b.set_ylabel("")
    a.set_title("rigid pads")
    b.set_title("flexible pads")
    _panel_tag(a, "a")
    _panel_tag(b, "b")
    _suptitle(fig, "Creep displacement D(t) = |h_o(t) − h_o(0)| after the load step ΔW = 0.02 W", note)
    return fig


def fig_compliance_fits(study, note: str):
    fig = _figure(10, 4.0)
    a, b = fig.subplots(1, 2)
    for ax, case, fits, tag in ((a, "rigid_nonporous", ("fit_one",), "a"),
                                (b, "flexible_nonporous", ("fit", "fit_two"), "b")):
        try:
            c = study.case(case)
        except KeyError:
            continue
        plot_compliance(ax, [c], fits=fits, labels="all")
        _legend(ax, loc="upper left")
        ax.set_ylim(bottom=0)
        ax.set_title(_short(c))
        _panel_tag(ax, tag)
    _suptitle(fig, "Creep compliance and its fractional Kelvin–Voigt fits; published chains dashed", note)
    return fig


def fig_rigid_storage_loss(study, note: str):
    fig = _figure(10, 4.0)
    axes = fig.subplots(1, 2)
    plot_storage_loss(axes, study.rigid, which="fit_one")
    axes[0].plot([], [], "-", color="0.4", label="one-element fit")
    _published_note(axes[0])
    _legend(axes[0], loc="upper left")
    axes[0].set_title("storage")
    axes[1].set_title("loss")
    _panel_tag(axes[0], "a")
    _panel_tag(axes[1], "b")
    _suptitle(fig, "Rigid pads: storage and loss of the one-element fits (solid) and the published chains (dashed)",
              note)
    return fig


def fig_rigid_porous_compliance(study, note: str):
    fig = _figure(10, 4.0)
    a, b = fig.subplots(1, 2)
    plot_compliance(a, study.rigid, fits=("fit_one",))
    _style_key(a, "one-element fit")
    a.set_ylim(bottom=0)
    _legend(a, loc="upper left")
    for c in study.rigid:
        cr, pub = _creep(c), published_chain(c.name)
        if cr is None or pub is None:
            continue
        b.semilogx(cr[0], cr[2] / pub.compliance(cr[0]) - 1.0, color=case_colour(c), label=_short(c))
    b.axhline(0.0, color="0.6", lw=0.8)
    b.set_xlabel(label("time_s"))
    b.set_ylabel("C(t) computed / C(t) published − 1")
    _legend(b, loc="upper right")
    a.set_title("compliance")
    b.set_title("computed against published")
    _panel_tag(a, "a")
    _panel_tag(b, "b")
    _suptitle(fig, "Rigid pads, nonporous and porous: compliance (a) and its difference from the published chains (b)",
              note)
    return fig


def fig_rigid_vs_flexible(study, note: str):
    fig = _figure(14, 4.0)
    a, b, c = fig.subplots(1, 3)
    pair = [x for x in study.cases if x.name in ("rigid_nonporous", "flexible_nonporous")]
    for x in pair:  # both are k = 0: a colour per pad kind here
        colour = "C0" if x.kind == "rigid" else "C3"
        which = "fit_one" if x.kind == "rigid" else "fit"
        plot_compliance(a, [x], fits=(which,), log_y=True, colour=colour)
        plot_storage_loss((b, c), [x], which=which, colour=colour)
    _style_key(a, "fit (rigid: 1 element; flexible: automatic)")
    _legend(a, loc="lower right")
    for ax, words, tag in ((a, "compliance", "a"), (b, "storage", "b"), (c, "loss", "c")):
        ax.set_title(words)
        _panel_tag(ax, tag)
    _suptitle(fig, "Rigid against flexible nonporous pad: compliance (a), storage (b) and loss (c); published dashed",
              note)
    return fig


def fig_film_profiles(study, note: str):
    fig = _figure(10, 4.0)
    a, b = fig.subplots(1, 2)
    for c in study.cases:
        p = c.table("profiles")
        if p is None:
            continue
        ls = "-" if c.kind == "flexible" else "--"
        lw = 1.4 if c.kind == "flexible" else 1.0
        a.plot(p["x_m"] * 1e3, p["h_m"] * 1e6, ls, color=case_colour(c), lw=lw, label=_short(c))
        b.plot(p["x_m"] * 1e3, p["P_Pa"] * 1e-3, ls, color=case_colour(c), lw=lw, label=_short(c))
    a.set_ylim(bottom=0)
    b.axhline(0.0, color="0.6", lw=0.8)
    for ax in (a, b):
        ax.set_xlabel(prefixed_label("x_m", "mm"))
    a.set_ylabel(prefixed_label("h_m", "µm"))
    b.set_ylabel(prefixed_label("P_Pa", "kPa"))
    _legend(b, loc="upper left")
    a.set_title("film thickness")
    b.set_title("film pressure")
    _panel_tag(a, "a")
    _panel_tag(b, "b")
    _suptitle(fig, "Steady film thickness (a) and pressure (b) at W = 600 N/m: flexible pads solid, rigid pads dashed",
              note)
    return fig


def fig_flexible_porous(study, note: str):
    fig = _figure(14, 4.2)
    a, b, c = fig.subplots(1, 3)
    cases = [x for x in study.flexible if x.fit is not None]
    plot_compliance(a, cases, fits=("fit",), log_y=True)
    _style_key(a, "automatic fit")
    _legend(a, loc="lower right")
    plot_storage_loss((b, c), cases, which="fit")
    b.plot([], [], "-", color="0.4", label="automatic fit")
    _published_note(b)
    _legend(b, loc="upper left")
    for ax, words, tag in ((a, "compliance", "a"), (b, "storage", "b"), (c, "loss", "c")):
        ax.set_title(words)
        _panel_tag(ax, tag)
    _suptitle(fig, "Flexible pads: compliance (a; log axes, the early creep spans decades), storage (b) and loss (c) "
              "of the automatic fits; published chains dashed", note)
    return fig


def fig_fitted_vs_direct(study, note: str):
    cases = [c for c in study.cases if c.table("spectra_fitted_vs_direct") is not None]
    n = max(1, len(cases))
    cols = 3
    rows = int(np.ceil(n / cols))
    fig = _figure(12, 2.9 * rows + 0.6)
    axes = np.atleast_1d(fig.subplots(rows, cols, sharex=True, sharey=True)).ravel()
    for ax, c in zip(axes, cases):
        t = c.table("spectra_fitted_vs_direct")
        w = t["omega_rad_s"]
        with np.errstate(divide="ignore", invalid="ignore"):
            es = np.abs(t["fitted_storage_N_per_m2"] / t["direct_storage_N_per_m2"] - 1.0)
            el = np.abs(t["fitted_loss_N_per_m2"] / t["direct_loss_N_per_m2"] - 1.0)
        ax.loglog(w, es, color="C0", label="|K′_fit − K′| / |K′|")
        ax.loglog(w, el, color="C3", label="|K″_fit − K″| / |K″|")
        ax.axhline(0.01, color="0.6", lw=0.7, ls=":")
        els = c.elements("fit")
        ax.set_title(f"{_short(c)} ({len(els)} el.)", fontsize="small")
        _data_band(ax, [c])
    for ax in axes[len(cases):]:
        ax.set_axis_off()
    for ax in axes[:len(cases)]:
        if ax.get_subplotspec().is_last_row() or ax is axes[len(cases) - 1]:
            ax.set_xlabel(label("omega_rad_s"))
        if ax.get_subplotspec().is_first_col():
            ax.set_ylabel("relative error")
    if cases:
        _legend(axes[0], loc="upper left")
    _suptitle(fig, "Fitted chain (automatic fit) against the direct K*(ω): storage and loss errors, each relative to "
              "its own direct value; grey: outside the band the creep record constrains; dotted: 1 %", note)
    return fig


def fig_damping_all(study, note: str):
    fig = _figure(7.5, 4.8)
    ax = fig.subplots()
    for c in study.cases:
        d = c.table("spectra_direct")
        if d is None:
            continue
        ls = "-" if c.kind == "flexible" else "--"
        ax.loglog(d["omega_rad_s"], d["damping_Ns_per_m2"], ls, color=case_colour(c), label=_short(c))
    ax.set_xlabel(label("omega_rad_s"))
    ax.set_ylabel(label("damping_Ns_per_m2"))
    _legend(ax, loc="lower left", ncols=2)
    _suptitle(fig, "Damping B(ω) = K″/ω of the direct impedance, every configuration (flexible solid, rigid dashed)",
              note)
    return fig


def fig_load_curves(study, note: str):
    fig = _figure(7.5, 4.8)
    ax = fig.subplots()
    load = None
    for c in study.cases:
        lc = c.table("load_curve")
        if lc is None or not lc["load_N_per_m"].size:
            continue
        load = c.load
        ls = "-" if c.kind == "flexible" else "--"
        ax.loglog(lc["load_N_per_m"], lc["h_o_m"] * 1e6, ls, color=case_colour(c), label=_short(c))
        if c.capacity is not None:
            i = int(np.argmax(lc["load_N_per_m"]))
            ax.plot(lc["load_N_per_m"][i], lc["h_o_m"][i] * 1e6, "x", color=case_colour(c), ms=7)
    if load is not None:
        ax.axvline(load, color="0.5", lw=0.8, ls=":", label=f"W = {load:g} N/m (the study's load)")
    ax.plot([], [], "x", color="0.3", label="load capacity")
    ax.set_xlabel(label("load_N_per_m"))
    ax.set_ylabel(prefixed_label("h_o_m", "µm"))
    _legend(ax, loc="lower left", ncols=2)
    _suptitle(fig, "Load curves h_o(W) from light loads to the load capacity (flexible solid, rigid dashed)", note)
    return fig


_BUILDERS = {
    "creep_displacement": fig_creep_displacement,
    "compliance_fits": fig_compliance_fits,
    "rigid_storage_loss": fig_rigid_storage_loss,
    "rigid_porous_compliance": fig_rigid_porous_compliance,
    "rigid_vs_flexible": fig_rigid_vs_flexible,
    "film_profiles": fig_film_profiles,
    "flexible_porous": fig_flexible_porous,
    "fitted_vs_direct": fig_fitted_vs_direct,
    "damping_all": fig_damping_all,
    "load_curves": fig_load_curves,
}


def _note(study, note: str, style: str | None) -> FigureNote:
    from porolube.report.style import check_style

    short = "quick settings: see the report" if getattr(study, "quick", False) and note else ""
    return FigureNote(note, short, check_style(style))


def build_figure(stem: str, study, note: str = "", style: str | None = None):
    """One study figure (a stem of :data:`FIGURES`); ``style`` as for :func:`study_figures`."""
    return _BUILDERS[stem](study, _note(study, note, style))


def study_figures(study, note: str = "", style: str | None = None) -> dict:
    """The study's figures by stem (:data:`FIGURES` order).

    Parameters
    ----------
    study : Study
    note : str — the quick-run statement: under the title in the ``screen`` style, a short
        corner note in the ``paper`` style (the report states it in full, once)
    style : str, optional — ``paper`` (default: no titles; the title is the files' metadata) or
        ``screen`` (:mod:`porolube.report.style`)

    Returns
    -------
    dict — stem → matplotlib Figure
    """
    return {stem: _BUILDERS[stem](study, _note(study, note, style)) for stem in FIGURES}
