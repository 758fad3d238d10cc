"""The study's report: ``report.md`` and ``report.html``, one self-contained page.

The page holds the parameters (docs/theory.md, "Reference parameters"), the two tables beside the published values, every
figure with its caption, for every difference from the study the explanation we have
(docs/validation.md), the evidence of convergence for the settings used (mesh, wall cell,
step counts, mass and load balances, fitted against direct spectra), the quick-run bounds
where they apply, and provenance.  The Markdown is built as Python strings; the HTML is
that Markdown converted by the ``markdown`` package, with the figures embedded as data
URIs so that the page opens offline on its own (``report.md`` links the files beside it).

:func:`write_report` writes the study's files into its output folder as one set.

References
----------
docs/reproduce.md; docs/validation.md; docs/theory.md, "Reference parameters".
"""
from __future__ import annotations

import base64
import math
import re
from pathlib import Path

import numpy as np

from porolube.io.published import (
    COMPARE_OMEGAS_RAD_S,
    COMPARE_TIMES_S,
    QUICK,
    published,
    published_chain,
    quick_bounds,
    stated_bound,
)
from porolube.report.reproduce_tables import (
    FLEXIBLE_COLUMNS,
    RIGID_COLUMNS,
    csv_bytes,
    flexible_markdown,
    flexible_rows,
    markdown_table,
    rigid_markdown,
    rigid_rows,
)

__all__ = ["write_report", "report_markdown", "report_html", "study_files", "quick_note", "bound_groups", "format_bound",
           "FIGURE_CAPTIONS"]

#: The caption of each study figure (the quick-run statement is added where it applies).
FIGURE_CAPTIONS = {
    "creep_displacement": "Creep displacement D(t) of the slider after the load step ΔW = 0.02 W = 12 N/m, "
                          "(a) rigid and (b) flexible pads (analogue of the study's creep-displacement figure).",
    "compliance_fits": "Creep compliance C(t) = D/ΔW with its fits: (a) rigid/nonporous pad and its one-element "
                       "fractional Kelvin–Voigt fit, (b) flexible/nonporous pad with the automatic (BIC) fit and a "
                       "two-element fit; the study's published chains dashed.",
    "rigid_storage_loss": "Storage K′(ω) and loss K″(ω) of the rigid pads from their one-element fits (solid) and "
                          "from the study's chains (dashed). Grey: frequencies below 1/t_end of the creep record.",
    "rigid_porous_compliance": "Rigid pads, nonporous and porous: (a) compliance, one-element fits and the published "
                               "chains (dashed); (b) the computed compliance relative to the published chain.",
    "rigid_vs_flexible": "The rigid against the flexible nonporous pad: (a) compliance on log axes, (b) storage and "
                         "(c) loss of the fits; the published chains dashed.",
    "film_profiles": "Steady film thickness h(x) and pressure P(x) at W = 600 N/m of every configuration with a "
                     "steady state (flexible pads solid, rigid pads dashed).",
    "flexible_porous": "Flexible pads: (a) compliance on log axes (computed: circles; automatic fit: solid; published: "
                       "dashed), (b) storage and (c) loss of the automatic fits and of the published chains.",
    "fitted_vs_direct": "The fitted chain (automatic fit) against the direct impedance K*(ω) of the same linearised "
                        "bearing, per configuration: |K′_fit − K′|/|K′| and |K″_fit − K″|/|K″|, each relative to its "
                        "own direct value (fit_error.csv of each case gives them per decade).",
    "damping_all": "Damping B(ω) = K″(ω)/ω of the direct impedance of every configuration on one axis.",
    "load_curves": "Load curves h_o(W) traced from light loads; × marks a load capacity (the film closes or W has "
                   "a maximum); the dotted line is the study's load.",
}


# --------------------------------------------------------------------------- quick-run bounds

#: Quantity groups the report states bounds for: title → predicate on the quantity key.
_GROUPS = {
    "h_o": lambda k: k == "h_o",
    "linear K, B": lambda k: k in ("K", "B"),
    "fitted K_f, ν": lambda k: k.startswith(("K_f", "nu")),
    "fitted α (absolute)": lambda k: k.startswith("alpha"),
    "C(t), t ≥ 1e-5 s": lambda k: k.startswith("C("),
    "direct K′, K″": lambda k: k.startswith(("K′", "K″")),
    "load capacity": lambda k: k == "capacity",
}


def bound_groups(case_bounds: dict) -> dict[str, float | None]:
    """The largest stated bound in each quantity group of one configuration (None: no such quantity)."""
    out = {}
    for title, pick in _GROUPS.items():
        values = [v for k, v in case_bounds.items() if pick(k)]
        out[title] = max(values) if values else None
    return out


def format_bound(v, absolute: bool = False) -> str:
    if v is None:
        return "—"
    return f"{v:.2g}" if absolute else f"{100 * v:.2g} %"


def quick_note(bounds: dict | None) -> str:
    """The one line every quick figure and table carries: the settings and the largest differences."""
    head = "Quick run: " + QUICK.describe()
    if not bounds:
        return head + "; its difference from the default run is not measured for this code"
    groups = [bound_groups(b) for b in bounds["bounds"].values()]

    def worst(title):
        vals = [g[title] for g in groups if g[title] is not None]
        return max(vals) if vals else None

    return (f"{head}; differs from the default run by at most {format_bound(worst('h_o'))} in h_o, "
            f"{format_bound(worst('C(t), t ≥ 1e-5 s'))} in C(t) and {format_bound(worst('direct K′, K″'))} in the direct "
            "K′, K″ (measured; per configuration in the report)")


def _bounds_section(study, bounds: dict | None) -> list[str]:
    lines = ["## Quick against default", ""]
    if not bounds:
        lines += ["The quick settings' difference from the default run has not been measured for this code "
                  "(``porolube/data/quick_bounds.json`` is missing): run `benchmarks/reproduce_quick_vs_default.py`.",
                  ""]
        return lines
    lines += [
        f"Quick run: {QUICK.describe()}. The differences from the default run were measured by running both "
        f"({bounds.get('measured_with', 'benchmarks/reproduce_quick_vs_default.py')}) and are stated here rounded up "
        "to two significant figures: |quick − default| / |default|, except for α (absolute). Element parameters are "
        "compared where both runs fit the same number of elements. A test "
        "(`tests/verification/test_reproduce_quick.py`) keeps one rigid and one flexible configuration within them.",
        "",
    ]
    titles = list(_GROUPS)
    body = []
    for name, case_bounds in bounds["bounds"].items():
        g = bound_groups(case_bounds)
        same = bounds.get("same_elements", {}).get(name)
        n = "" if same is None else ("same" if same else "**differs**")
        body.append([name] + [format_bound(g[t], absolute="absolute" in t) for t in titles] + [n])
    lines += [markdown_table(["configuration", *titles, "element count"], body), ""]
    lines += [f"C(t) is compared at t = {', '.join(f'{t:g}' for t in COMPARE_TIMES_S)} s and the direct K′, K″ at "
              f"ω = {', '.join(f'{w:g}' for w in COMPARE_OMEGAS_RAD_S)} rad/s. "
              f"Measured on {bounds.get('date_utc', '?')} at git revision {bounds.get('git_revision', '?')}.", ""]
    return lines


# --------------------------------------------------------------------------- sections

def _parameters_section(study) -> list[str]:
    ref = study.cases[0].case
    flex = next((c.case for c in study.cases if c.kind == "flexible"), ref)
    g, o, pad = ref["geometry"], ref["operation"], flex["pad"]
    tilt = g["inlet_film"] - g["inlet_film"] / g["film_ratio"]
    prony = ", ".join(f"{t['g']:g}" for t in pad["prony"])
    taus = ", ".join(f"{t['tau']:g}" for t in pad["prony"])
    rows = [
        ["load per unit depth", "W", f"{o['load']:g} N/m"],
        ["load step", "ΔW", f"{ref['perturbation']['load_fraction']:g} W = {ref['perturbation']['load_fraction'] * o['load']:g} N/m"],
        ["pad length", "L", f"{g['length'] * 1e3:g} mm"],
        ["pad height", "H", f"{g['pad_height'] * 1e3:g} mm"],
        ["slider velocity", "U", f"{o['speed']:g} m/s"],
        ["lubricant viscosity (also in the pores)", "μ", f"{ref['lubricant']['viscosity']:g} Pa·s"],
        ["Beavers–Joseph slip coefficient", "α_BJ", f"{pad['slip_coefficient']:g}"],
        ["initial inlet film", "h_i", f"{g['inlet_film'] * 1e6:g} µm"],
        ["initial inlet/outlet ratio (fixes the tilt)", "a", f"{g['film_ratio']:g} (m = h_i − h_i/a = {tilt * 1e6:.4g} µm)"],
        ["instantaneous Young's modulus", "E0", f"{pad['youngs_modulus'] * 1e-6:g} MPa"],
        ["instantaneous Poisson's ratio", "ν0", f"{pad['poisson_ratio']:g}"],
        ["Prony weights (shear = bulk)", "g_i = k_i", prony],
        ["Prony times", "τ_i", f"{taus} s"],
        ["permeabilities", "k", "0 (nonporous), 1e-16, 1e-15, 1e-14, 1e-13 m²"],
    ]
    return ["## Parameters", "",
            "The study's Tables 1 and 3 as every case here uses them (each case's `case.toml` holds its resolved "
            "values; docs/theory.md, \"Reference parameters\"). The bearing is infinitely long: loads, stiffnesses and damping are per unit depth of bearing "
            "(N/m, N/m², N·s/m²); the study's K_f, printed as \"N/m per unit depth\", are the same numbers.", "",
            markdown_table(["quantity", "symbol", "value"], rows), ""]


def _tables_section(study, note: str) -> list[str]:
    pub = published()
    lines = ["## Tables: ours beside the study's", ""]
    if note:
        lines += [f"> {note}.", ""]
    lines += [
        f"Published values: {pub['source']}. {pub['note']}", "",
        "Δ is (ours − published)/published; Δα is ours − published. CSV with every value in full precision: "
        "[table_rigid.csv](table_rigid.csv), [table_flexible.csv](table_flexible.csv).", "",
        "### Rigid pads (the study's Table 2): one element, linear K and B", "",
        rigid_markdown(rigid_rows(study)), "",
        "ν and α are the one-element fit of each computed creep curve (`fit_one_element` in the case's result.json); "
        "K, B and τ = B/K are the linearised bearing's (docs/theory.md, \"Rigid pads: closed forms\").", "",
        "### Flexible pads (the study's Table 4): one row per element", "",
        flexible_markdown(flexible_rows(study)), "",
        "\"auto\": the automatic fit (element count by BIC, the run's fit); \"2 el.\": a two-element fit of the same "
        "creep curve, the study's model. Elements in order of ν. A published element stands beside the element of "
        "ours nearest to it in log ν (two-element rows: in order of ν).", "",
    ]
    return lines


def _figures_section(figures: list[str], note: str, src) -> list[str]:
    lines = ["## Figures", "",
             "Analogues of the study's Figures 3, 4(a,b), 5, 7(a,b), 9(a,b) and 10(a,b) (creep displacement; "
             "compliance with its fits; rigid storage and loss; rigid/porous compliance; rigid against flexible "
             "compliance, storage and loss; film thickness and pressure profiles; flexible/porous compliance, storage "
             "and loss), then three that only this model can draw: the fitted against the direct K*(ω), the damping "
             "B(ω) of every configuration, and the load curves. Every axis is labelled per unit depth of bearing; "
             "each figure is also a PDF beside this page.", ""]
    for i, stem in enumerate(figures, 1):
        caption = FIGURE_CAPTIONS.get(stem, stem)  # a quick run is said once, at the top of the page
        lines += [f"### Figure {i}: {stem.replace('_', ' ')}", "", f"![Figure {i}]({src(stem)})", "",
                  f"**Figure {i}.** {caption} [PDF]({stem}.pdf)", ""]
    return lines


def _pct(v: float) -> str:
    return f"{100 * v:+.1f} %".replace("-", "−")


def _alpha_span(rigid: list[dict]) -> str:
    """The rigid fits' α in words: "α = 1 (on its bound)" when every fit ends there, else |1 − α| ≤ …."""
    worst = max(abs(1 - r["alpha"]) for r in rigid)
    return "α = 1 in every case (the fit ends on its bound)" if worst == 0 else f"|1 − α| ≤ {worst:.1g}"


def _span(values) -> str:
    values = [v for v in values if v is not None and np.isfinite(v)]
    if not values:
        return "—"
    lo, hi = min(values), max(values)
    return _pct(lo) if math.isclose(lo, hi, rel_tol=1e-3) else f"{_pct(lo)} … {_pct(hi)}"


def _differences_section(study) -> list[str]:
    """Every difference from the study, with the explanation we have (docs/validation.md)."""
    from porolube.film.closed_form import fixed_tilt_slider

    lines = ["## Where we differ from the study, and why", "",
             "Each item gives the numbers of this run and what docs/validation.md (the project's record of checks) "
             "says about them. Nothing in the model was adjusted toward the published values.", ""]
    rows = {r["case"]: r for r in rigid_rows(study)}
    ref = study.cases[0].case
    g, o = ref["geometry"], ref["operation"]
    exact = fixed_tilt_slider(o["load"], g["inlet_film"] - g["inlet_film"] / g["film_ratio"], g["length"],
                              ref["lubricant"]["viscosity"], o["speed"])
    rigid = [r for r in rows.values() if r["nu_s"] is not None]
    if rigid:
        nonporous = rows.get("rigid_nonporous")
        pub_nu = nonporous["published_nu_s"] if nonporous else None
        lines += [
            f"1. **Rigid time constants.** Our one-element fits give ν = {min(r['nu_s'] for r in rigid):.4g} … "
            f"{max(r['nu_s'] for r in rigid):.4g} s, the study's 1.363 … 1.888 s (Δν "
            f"{_span([r['nu_rel_difference'] for r in rigid])}). For the rigid/nonporous pad the closed form of the "
            f"plane inclined slider gives τ = B/K = {exact.tau:.5g} s (K = {exact.stiffness:.5g} N/m², "
            f"B = 2LW/(mU) = {exact.damping:.5g} N·s/m²), which the finite-volume solution reproduces to 6e-5 "
            "(docs/validation.md, \"Rigid pads\")"
            + (f"; the study's ν = {pub_nu:g} s is {_pct(pub_nu / exact.tau - 1)} longer than the closed form itself"
               if pub_nu else "")
            + ". The study's K_f agree with ours (ΔK_f "
            f"{_span([r['K_f_rel_difference'] for r in rigid])}), so its longer ν amounts to a damping K_f ν "
            f"about 30 % above the squeeze-film damping of the stated model. Our fitted ν lies about 1.5 % below τ "
            "because the 2 % step follows the secant, not the tangent, stiffness (docs/validation.md, \"Creep of the "
            "rigid cases\"). We have no explanation for the study's longer time constants within the described model.",
            "",
            f"2. **Rigid α.** Ours: {_alpha_span(rigid)}; the study's 0.988 … 0.993. "
            "A rigid pad has no memory: for small steps its creep is exactly Kelvin–Voigt, α = 1 (docs/theory.md, \"Closed-form checks\"; asserted "
            "for all five rigid cases in tests/verification/test_rigid_creep.py).",
            "",
            f"3. **Rigid h_o.** Δh_o {_span([r['h_o_rel_difference'] for r in rigid])}: ours is larger. For the "
            f"nonporous pad the closed form gives h_o = {exact.h_o * 1e6:.5f} µm (the study: 18.1 µm); the porous "
            "pads' h_o is mesh-converged to 0.02 % at the default 80 × 24 (docs/validation.md, \"Rigid porous pad: "
            "mesh convergence of h_o\"). The difference grows with k (largest at 1e-13 m², where the leakage into the "
            "pad matters most); the study's discretisation cannot be checked from the paper.",
            "",
            "4. **Rigid K_f and the linear K.** Our fitted K_f exceeds the linear K by ≈ 1.3 %: the fit carries the "
            "secant stiffness ΔW/Δh_o of the 2 % step, and W(h_o) is convex (docs/validation.md, \"Creep of the rigid "
            "cases\": the departure halves with the step).",
            "",
        ]
    lines += _flexible_differences(study)
    return lines


def _c_at(c, t: float) -> float | None:
    cr = c.table("creep")
    if cr is None:
        return None
    keep = cr["time_s"] > 0
    return float(np.interp(np.log(t), np.log(cr["time_s"][keep]), cr["compliance_m2_per_N"][keep]))


def _direct_at(c, w: float) -> complex | None:
    d = c.table("spectra_direct")
    if d is None:
        return None
    x = np.log(d["omega_rad_s"])
    return complex(np.interp(np.log(w), x, d["storage_N_per_m2"]), np.interp(np.log(w), x, d["loss_N_per_m2"]))


def _flexible_differences(study) -> list[str]:
    lines = []
    flex = {r["case"]: r for r in flexible_rows(study) if r["h_o_m"] is not None}
    if flex:
        lines += [
            f"5. **Flexible h_o.** Δh_o: nonporous {_span([flex[k]['h_o_rel_difference'] for k in flex if 'nonporous' in k])}, "
            f"porous {_span([flex[k]['h_o_rel_difference'] for k in flex if 'porous_k' in k])}. As docs/theory.md, \"Configurations\" says, an independent "
            "check of the incompressible reading of the nonporous pad reproduces the study's flexible film thickness "
            "to about 1 %. The flexible pads' mesh is refined geometrically into the glued outlet corner, where "
            "the film closes; its h_o agrees with an independent discretisation to ≈ 0.15 % at the default 80 × 24 "
            "(docs/validation.md, \"Mesh convergence across the design space\"), and every h_o in the tables "
            "carries its own error estimate (docs/trust.md).",
            "",
        ]
    counts = {c.name: len(c.elements("fit")) for c in study.flexible if c.elements("fit")}
    if counts:
        lines += [
            "6. **Element counts.** The automatic fit picks "
            + ", ".join(f"{n} ({k})" for k, n in counts.items())
            + " elements by BIC where the study used two; a one-element fit is rejected by BIC in every flexible "
            "case. The two-element rows of the flexible table fit our curves with the study's model.",
            "",
        ]
    fast = [c for c in study.flexible if "porous_k" in c.name and published_chain(c.name) is not None
            and c.table("creep") is not None]
    if fast:
        parts = []
        for c in fast:
            pub = published_chain(c.name)
            ours1, theirs1 = _c_at(c, 1e-5), float(pub.compliance(np.array([1e-5]))[0])
            frac = _c_at(c, 1e-4) / float(c.table("creep")["compliance_m2_per_N"][-1])
            d = _direct_at(c, 1e5)
            ratio = abs(d) / abs(complex(pub.impedance(np.array([1e5]))[0])) if d is not None else None
            parts.append(f"{c.name}: computed C(1e-5 s) = {ours1:.3g} m²/N against the published chain's "
                         f"{theirs1:.3g} m²/N; by 1e-4 s our pad has given {100 * frac:.2g} % of its final compliance"
                         + (f"; the direct |K*(1e5 rad/s)| is {ratio:.3g}× the published chain's" if ratio else ""))
        fastest = min((float(e["nu_s"]) for c in study.flexible for w in ("fit", "fit_two") for e in c.elements(w)),
                      default=math.nan)
        shares = [(1.0 / pub.elements[0].K_f) / sum(1.0 / e.K_f for e in pub.elements)
                  for pub in (published_chain(c.name).sorted() for c in fast)]
        lines += [
            "7. **The fast porous element (the study's ν₁ ≈ 5–8 µs).** The fastest element of any of our fits has "
            f"ν = {fastest:.3g} s. " + "; ".join(parts) + ". The direct impedance involves neither time stepping "
            "nor a fit, so the described model (incompressible fluid and grains: docs/theory.md, \"Pad equations and boundary conditions\") is stiffer at these "
            "frequencies by the factor shown: the study's fast element, which gives "
            f"{100 * min(shares):.2g}–{100 * max(shares):.2g} % of its chain's static compliance within about 1e-4 s, "
            "cannot arise from it. The early porous creep is converged in the wall cell at the default (C(1e-5 s) → ≈ 3.50e-12 m²/N for "
            "k = 1e-15, within 2–3 %; docs/validation.md, \"Wall cell at 80 × 24\" and \"Early creep of the porous "
            "pad\"); what remains open there is the refinement through the surface cells.",
            "",
        ]
    np_case = next((c for c in study.flexible if c.name == "flexible_nonporous"), None)
    pub_np, pub_rigid = published_chain("flexible_nonporous"), published_chain("rigid_nonporous")
    if np_case is not None and np_case.chain("fit") is not None and pub_np is not None and pub_rigid is not None:
        ours = np_case.chain("fit").static_stiffness
        theirs = pub_np.static_stiffness
        els = published()["table_4_flexible"][0]["elements"]
        alt = 1.0 / (1.0 / els[0]["K_f_N_per_m"] + 10.0 / els[1]["K_f_N_per_m"])
        lines += [
            "8. **Flexible/nonporous static stiffness.** The published chain's K*(0) = "
            f"{theirs:.3g} N/m² is above the published rigid K_f = {pub_rigid.static_stiffness:.3g} N/m², while the "
            "study finds the flexible pad \"far more compliant\" with \"lower storage at low frequency\" than the rigid "
            f"one (docs/theory.md, \"Findings of the reference study\"). Ours, {ours:.3g} N/m², is {ours / pub_rigid.static_stiffness:.2g}× the rigid pad's and "
            f"agrees with that finding. With its second element's K_f ten times smaller ({els[1]['K_f_N_per_m'] / 10:.3g}"
            f" N/m²) the published chain's K*(0) would be {alt:.3g} N/m², {_pct(alt / ours - 1)} from ours: a misprint "
            "would explain it, but we do not assume one.",
            "",
        ]
    for c in study.flexible:
        if c.no_steady_state:
            lines += [
                f"9. **{c.name}: no steady state at W = {c.load:g} N/m.** The load curve from light loads reaches "
                f"its load capacity {c.capacity:.4g} N/m, where the film closes at the outlet (leakage into the pad "
                "empties it; docs/validation.md, \"Robustness and no-steady-state errors\": 515 N/m at 40 × 12, "
                "523 N/m at 80 × 24). The study printed no row for this case; the rigid pad with the same k carries "
                "the load (docs/theory.md, \"Reference parameters\": beyond 1e-13 m² the rigid pad cannot).",
                "",
            ]
    lines += [
        "10. **Fitted against direct spectra.** The study's route is to fit the creep curve and evaluate the chain "
        "across frequency. The direct K*(ω) of the same linearised bearing checks it (the fitted-against-direct figure): for the rigid pads "
        "the fits agree to ≈ 1 % at low ω (the secant stiffness of the 2 % step) and their storage departs at high ω "
        "as soon as α < 1; the flexible fits depart by tens of per cent above 1e2–1e3 rad/s, beyond what the creep "
        "record's first microseconds pin down (docs/validation.md, \"Fitted chain vs direct K*(ω)\").",
        "",
    ]
    return lines


def _convergence_section(study) -> list[str]:
    from porolube.pad.mesh_defaults import default_first_dx

    body = []
    for c in study.cases:
        n = c.case["numerics"]
        mesh = ((c.record.get("accuracy") or {}).get("mesh") or {})
        if c.kind == "flexible" and mesh.get("smallest_film_cell_m") is not None:
            wall = f"{mesh['smallest_film_cell_m'] * 1e9:.3g} nm at the outlet corner" if mesh.get("corner_patch") \
                else f"{mesh['smallest_film_cell_m'] * 1e6:.3g} µm"
        elif c.kind == "flexible":
            dx = n["first_dx"] or default_first_dx(c.case["geometry"]["length"], n["nx"])
            wall = f"{dx * 1e6:.3g} µm"
        else:
            wall = f"{c.case['geometry']['length'] / n['nx'] * 1e6:.3g} µm (uniform)"
        s, cr, h = c.steady, c.record.get("creep"), c.record.get("harmonic") or {}
        fit = c.fit or {}
        decades = h.get("fit_error_per_decade") or []
        low = [d["max_relative_error"] for d in decades if d["omega_high_rad_s"] <= 1e2 * (1 + 1e-9)]
        high = [d["max_relative_error"] for d in decades if d["omega_low_rad_s"] >= 1e2 * (1 - 1e-9)]
        inv = (h.get("creep_vs_inverted") or {}).get("max_relative_deviation")
        tol = n["time_tol"] if n["time_tol"] is not None else (1e-4 if c.kind == "rigid" else 1e-3)
        body.append([
            c.name, f"{n['nx']} × {n['ny']}", wall, f"{tol:g}",
            "—" if s is None else str(s["iterations"]),
            "—" if cr is None else f"{cr['steps']} / {cr['rejected_steps']}",
            "—" if cr is None else f"{cr['t_end_s']:.3g} s" + ("" if cr["settled"] else " (not settled)"),
            "—" if cr is None or cr.get("max_mass_imbalance") is None else f"{cr['max_mass_imbalance']:.2g}",
            "—" if cr is None or cr.get("max_load_imbalance") is None else f"{cr['max_load_imbalance']:.2g}",
            "—" if not fit else f"{fit['n_elements']}, {100 * fit['rms_residual']:.2g} %",
            "—" if not low else f"{max(low):.2g}", "—" if not high else f"{max(high):.2g}",
            "—" if inv is None else f"{inv:.2g}",
        ])
    header = ["case", "mesh", "wall cell", "time tol", "steady Newton its", "creep steps (acc./rej.)", "creep end",
              "max mass imbalance", "max load imbalance", "auto fit: N, rms", "fit vs direct ≤ 1e2 rad/s",
              "> 1e2 rad/s", "creep vs inverted"]
    return [
        "## Evidence of convergence for these settings", "",
        f"Settings: {study.settings}. Per case: the mesh (cells along x × through the pad), the smallest cell at the "
        "drained walls, the time-step tolerance, the steady Newton iterations, the creep test's accepted / rejected "
        "steps and where it settled, the largest per-step mass imbalance (relative to the inlet flow) and load "
        "imbalance (relative to W + ΔW; flexible pads, written per step to each case's creep_balances.csv), the "
        "automatic fit's element count and weighted RMS residual, the largest |K*_fit − K*|/|K*| of the fitted "
        "against the direct impedance below and above 1e2 rad/s, and the largest |C_creep/C_inverted − 1| of the "
        "creep against the inverse Laplace transform of the direct compliance (which includes the film's "
        "nonlinearity at ΔW = 2 % W: ≈ 1.3 % rigid, 2.6–4 % flexible, ∝ ΔW).", "",
        markdown_table(header, body), "",
        "What docs/validation.md establishes for the default numerics: the rigid pads' h_o is mesh-converged to 0.02 % "
        "at 80 × 24 and agrees with the closed form to 1.1e-4 (second-order convergence); the flexible pads' h_o, K "
        "and B converge at second order on the corner-refined mesh and agree with an independent discretisation "
        "to ≈ 0.2 % (h_o), 0.4 % (K) at the reference; every run's own estimates are in its result.json "
        "(\"accuracy\") and the h_o column above (docs/trust.md); the rigid creep fit's τ is within 0.1 % of the "
        "linear τ at time_tol = 1e-4.", "",
    ]


def _provenance_section(study) -> list[str]:
    prov = study.cases[0].record["provenance"] if study.cases else {}
    body = []
    for c in study.cases:
        p = c.record["provenance"]
        secs = "—" if c.seconds is None else f"{c.seconds:.1f}"
        body.append([c.name, c.status if not c.no_steady_state else "no steady state (capacity < W)",
                     f"`{p.get('input_sha256', '')[:16]}`", f"{c.record['timings']['total_s']:.1f}", secs,
                     f"[cases/{c.name}/](cases/{c.name}/result.json)"])
    workers = "in this process" if study.workers == 0 else f"on {study.workers} worker process(es)"
    wall = "" if not np.isfinite(study.seconds) else f" in {study.seconds:.1f} s"
    return [
        "## Provenance", "",
        f"porolube {prov.get('version', '?')}, git revision `{prov.get('git_revision', '?')}`, run started "
        f"{study.date_utc}; {len(study.cases)} configurations {workers}{wall} (mode: {study.mode}). "
        "Each case folder holds its resolved `case.toml` (`porolube run case.toml --method both --load-curve` runs "
        "it again), `result.json` with its own provenance, and the CSVs this page was built from. Case hashes are "
        "SHA-256 of the resolved case (first 16 hex digits shown).", "",
        markdown_table(["case", "status", "case hash", "compute (s)", "task wall (s)", "folder"], body), "",
    ]


def report_markdown(study, figures: list[str], src=None) -> str:
    """The report as Markdown; ``src(stem)`` gives each figure's image address (default ``stem.png``)."""
    src = src or (lambda stem: f"{stem}.png")
    bounds = quick_bounds() if study.quick else None
    note = quick_note(bounds) if study.quick else ""
    head = ["# Smyth & Green (2018) reproduced: every reference configuration", ""]
    if study.quick:
        head += [f"> **{note}.** Run `porolube reproduce` without `--quick` for the converged values.", ""]
    head += [
        "porolube runs the study's ten configurations — rigid and flexible pads, nonporous and k = 1e-16 … 1e-13 m² — "
        "with the creep test and its fractional Kelvin–Voigt fits, the direct impedance K*(ω) and the load curve "
        "h_o(W), and sets its numbers beside the published ones (P. A. Smyth and I. Green, ASME J. Tribol. 140 (2018) "
        "041703).", "",
        "Contents: [Parameters](#parameters) · [Tables](#tables-ours-beside-the-studys) · [Figures](#figures) · "
        "[Differences](#where-we-differ-from-the-study-and-why) · "
        "[Convergence](#evidence-of-convergence-for-these-settings) · [Quick against default](#quick-against-default)"
        " · [Provenance](#provenance)", "",
    ]
    # a quick run is said once, at the top: not again above the tables or under every figure
    lines = (head + _parameters_section(study) + _tables_section(study, "") + _figures_section(figures, note, src)
             + _differences_section(study) + _convergence_section(study) + _bounds_section(study, bounds)
             + _provenance_section(study))
    return "\n".join(lines).rstrip() + "\n"


_STYLE = ("body{font-family:system-ui,sans-serif;max-width:72em;margin:2em auto;padding:0 1em;line-height:1.45}"
          "table{border-collapse:collapse;font-size:0.82em;margin:0.5em 0}th,td{border:1px solid #ccc;padding:2px 6px}"
          "th{background:#f3f3f3}img{max-width:100%}blockquote{border-left:4px solid #c60;margin:0;padding:0.2em 1em;"
          "background:#fff6ee}code{font-size:0.9em}")


#: An asterisk that is part of a symbol (K*(ω), G* = …), not Markdown emphasis: after a capital
#: or a prime and before a bracket, a space or punctuation (emphasis closes after a small letter).
_SYMBOL_ASTERISK = re.compile(r"(?<=[A-Z′″])\*(?=[(\s,.;:)]|$)", flags=re.M)


def literal_asterisks(markdown_text: str) -> str:
    """``markdown_text`` with the asterisks of symbols escaped, so that "K*(ω) … K*(ω)" is not
    set in italics with its asterisks swallowed.

    >>> print(literal_asterisks("the direct K*(ω), *italic* and **bold** text"))
    the direct K\\*(ω), *italic* and **bold** text
    """
    return _SYMBOL_ASTERISK.sub(r"\\*", markdown_text)


def report_html(markdown_text: str, title: str = "porolube reproduce") -> str:
    """One HTML page from the report's Markdown (python-markdown, ``tables`` and ``toc`` extensions)."""
    import markdown

    body = markdown.markdown(literal_asterisks(markdown_text), extensions=["tables", "toc"], output_format="html")
    return (f"<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n"
            f"<style>{_STYLE}</style>\n</head>\n<body>\n{body}\n</body>\n</html>\n")


def render_figure(stem: str, study, note: str, provenance: dict, style: str | None = None) -> dict[str, bytes]:
    """PNG and PDF bytes of one study figure (≈ 1–2 s of CPU, mostly tick-label layout)."""
    from porolube.report.figures import figure_files
    from porolube.report.reproduce_figures import build_figure

    return figure_files({stem: build_figure(stem, study, note, style)}, provenance)


def render_figures(study, note: str, provenance: dict, map_fn=None, style: str | None = None) -> dict[str, bytes]:
    """PNG and PDF bytes of every study figure.

    ``map_fn(fn, stems, **shared)`` maps :func:`render_figure` over the figure stems (the
    study's job passes one that draws them on its cluster); None draws them here, in turn.
    """
    from porolube.report.reproduce_figures import FIGURES

    kwargs = {"study": study, "note": note, "provenance": provenance, "style": style}
    parts = (map_fn(render_figure, FIGURES, **kwargs) if map_fn is not None
             else [render_figure(stem, **kwargs) for stem in FIGURES])
    return {name: data for part in parts for name, data in part.items()}


def study_files(study, map_fn=None, style: str | None = None) -> dict[str, bytes]:
    """Every file of the study's folder (tables, figures, report), name → bytes.

    ``map_fn``: how the figures are drawn (see :func:`render_figures`; the study's job draws
    them in parallel on its cluster); None draws them here.  ``style``: the figures' style,
    ``paper`` (default) or ``screen`` (:mod:`porolube.report.style`).
    """
    from porolube.io.provenance import provenance
    from porolube.report.reproduce_figures import FIGURES

    note = quick_note(quick_bounds()) if study.quick else ""
    files = {"table_rigid.csv": csv_bytes(rigid_rows(study), RIGID_COLUMNS),
             "table_flexible.csv": csv_bytes(flexible_rows(study), FLEXIBLE_COLUMNS)}
    head = f"<!-- {study.settings} -->\n" + (f"**{note}.**\n\n" if note else "")
    files["table_rigid.md"] = (head + rigid_markdown(rigid_rows(study)) + "\n").encode("utf-8")
    files["table_flexible.md"] = (head + flexible_markdown(flexible_rows(study)) + "\n").encode("utf-8")
    files |= render_figures(study, note, provenance(input_kind="reproduce study", mode=study.mode), map_fn, style)
    figures = list(FIGURES)
    md = report_markdown(study, figures)
    files["report.md"] = md.encode("utf-8")

    def data_uri(stem: str) -> str:
        return "data:image/png;base64," + base64.b64encode(files[f"{stem}.png"]).decode("ascii")

    files["report.html"] = report_html(report_markdown(study, figures, src=data_uri)).encode("utf-8")
    return files


def write_report(study, out_dir: str | Path, map_fn=None, style: str | None = None) -> list[Path]:
    """Write the study's tables, figures and report into ``out_dir`` as one set (its ``cases/`` stay).

    ``map_fn``: how the figures are drawn (see :func:`render_figures`); ``style``: theirs.
    """
    from porolube.io.folder import commit_files

    return commit_files(out_dir, study_files(study, map_fn, style), kind="reproduce")
