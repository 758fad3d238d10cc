"""The study's tables beside ours: ``table_rigid`` (Table 2) and ``table_flexible`` (Table 4).

Each row holds our value, the published one and the difference beside every number the
study printed: relative, (ours − published)/published, for h_o, K_f and ν; absolute for
the order α.  Rows are plain dicts keyed by names of :mod:`porolube.io.names`; the CSV keeps
every value at full precision (``repr``), the Markdown shows them rounded for reading.

* ``table_rigid``: one row per rigid configuration, the one-element fit (the study's model
  for rigid pads) and the linear K, B, τ = B/K.
* ``table_flexible``: one row per fitted element with the case's h_o, for the automatic fit
  (element count by BIC, the run's fit) and for a two-element fit of the same creep curve
  (the study's model).  A published element is put beside the element of ours nearest to
  it in log ν (two-element rows: in order of ν).  A configuration without a steady state
  at W has one row saying so, with its load capacity.

References
----------
docs/reproduce.md; the study's Tables 2 and 4 (``porolube/data/published.json``).
"""
from __future__ import annotations

import csv
import io
import math

import numpy as np

from porolube.io.published import published_elements, published_entry, published_micrometres_in_m
from porolube.io.names import columns

__all__ = ["RIGID_COLUMNS", "FLEXIBLE_COLUMNS", "rigid_rows", "flexible_rows", "csv_bytes", "markdown_table",
           "rigid_markdown", "flexible_markdown", "NO_STEADY_STATE"]

RIGID_COLUMNS = (
    "case", "permeability_m2", "status",
    "h_o_m", "h_o_m_rel_error", "published_h_o_m", "h_o_rel_difference",
    "K_f_N_per_m2", "published_K_f_N_per_m2", "K_f_rel_difference",
    "nu_s", "published_nu_s", "nu_rel_difference",
    "alpha", "published_alpha", "alpha_difference",
    "stiffness_N_per_m2", "damping_Ns_per_m2", "tau_s", "run_mode",
)

FLEXIBLE_COLUMNS = (
    "case", "permeability_m2", "status", "capacity_N_per_m",
    "h_o_m", "h_o_m_rel_error", "published_h_o_m", "h_o_rel_difference",
    "fit_model", "n_elements", "element",
    "K_f_N_per_m2", "published_K_f_N_per_m2", "K_f_rel_difference",
    "nu_s", "published_nu_s", "nu_rel_difference",
    "alpha", "published_alpha", "alpha_difference", "run_mode",
)

#: The status of a configuration whose load capacity is below its load.
NO_STEADY_STATE = "no steady state"

#: fit_model values
FIT_AUTO = "automatic (BIC)"
FIT_TWO = "two elements (the study's model)"


def _rel(ours, theirs):
    if ours is None or theirs is None or theirs == 0:
        return None
    return (ours - theirs) / theirs


def _abs(ours, theirs):
    return None if ours is None or theirs is None else ours - theirs


def _status(c) -> str:
    if c.no_steady_state:
        return NO_STEADY_STATE
    return c.status


def _element_cells(ours: dict | None, theirs: dict | None) -> dict:
    k, nu, a = (None, None, None) if ours is None else (ours["K_f"], float(ours["nu_s"]), float(ours["alpha"]))
    pk, pnu, pa = (None, None, None) if theirs is None else (theirs["K_f_N_per_m"], theirs["nu_s"], theirs["alpha"])
    return {"K_f_N_per_m2": k, "published_K_f_N_per_m2": pk, "K_f_rel_difference": _rel(k, pk),
            "nu_s": nu, "published_nu_s": pnu, "nu_rel_difference": _rel(nu, pnu),
            "alpha": a, "published_alpha": pa, "alpha_difference": _abs(a, pa)}


def _h_o_cells(c) -> dict:
    entry = published_entry(c.name)
    ph = None if entry is None else published_micrometres_in_m(entry["h_o_um"])
    est = ((c.record.get("accuracy") or {}).get("estimates") or {}).get("steady.h_o_m")
    return {"h_o_m": c.h_o, "h_o_m_rel_error": est, "published_h_o_m": ph, "h_o_rel_difference": _rel(c.h_o, ph)}


def rigid_rows(study) -> list[dict]:
    """One row per rigid configuration (see the module docstring)."""
    rows = []
    for c in study.rigid:
        els = c.elements("fit_one")
        pub = published_elements(c.name)
        lin = c.linear or {}
        rows.append({"case": c.name, "permeability_m2": c.permeability, "status": _status(c), **_h_o_cells(c),
                     **_element_cells(els[0] if els else None, pub[0] if pub else None),
                     "stiffness_N_per_m2": lin.get("stiffness_N_per_m2"),
                     "damping_Ns_per_m2": lin.get("damping_Ns_per_m2"), "tau_s": lin.get("tau_s"),
                     "run_mode": study.mode})
    return rows


def nearest_pairs(ours: list[dict], theirs: list[dict]) -> dict[int, int]:
    """Our element index → published element index: each published element beside the one of
    ours nearest to it in log ν (an element of ours gets at most one)."""
    pairs: dict[int, int] = {}
    for j, e in enumerate(theirs):
        free = [i for i in range(len(ours)) if i not in pairs]
        if not free:
            break
        i = min(free, key=lambda i: abs(math.log(float(ours[i]["nu_s"]) / e["nu_s"])))
        pairs[i] = j
    return pairs


def flexible_rows(study) -> list[dict]:
    """Rows per flexible configuration: its elements (automatic fit, then two elements)."""
    rows = []
    for c in study.flexible:
        head = {"case": c.name, "permeability_m2": c.permeability, "status": _status(c),
                "capacity_N_per_m": c.capacity, **_h_o_cells(c)}
        pub = published_elements(c.name)
        fits = [(FIT_AUTO, c.elements("fit")), (FIT_TWO, c.elements("fit_two"))]
        if not any(els for _, els in fits):
            rows.append({**head, "fit_model": None, "n_elements": None, "element": None,
                         **_element_cells(None, None), "run_mode": study.mode})
            continue
        for model, els in fits:
            if not els:
                continue
            pairs = nearest_pairs(els, pub) if model == FIT_AUTO else {i: i for i in range(min(len(els), len(pub)))}
            for i, e in enumerate(els):
                theirs = pub[pairs[i]] if i in pairs else None
                rows.append({**head, "fit_model": model, "n_elements": len(els), "element": i + 1,
                             **_element_cells(e, theirs), "run_mode": study.mode})
    return rows


def csv_bytes(rows: list[dict], keys: tuple[str, ...]) -> bytes:
    """CSV of ``rows`` (header on line 1, names checked against the names table; numbers in full)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(columns(*keys))
    for row in rows:
        writer.writerow(["" if row.get(k) is None else (repr(float(row[k])) if isinstance(row[k], (float, np.floating))
                                                        else str(row[k])) for k in keys])
    return buf.getvalue().encode("utf-8")


# --------------------------------------------------------------------------- Markdown

def _g(v, digits: int = 4) -> str:
    return "—" if v is None else f"{v:.{digits}g}"


def _pub(v) -> str:
    """A published number as printed (shortest form that reads back to the same float)."""
    return "—" if v is None else f"{v:g}"


def _pct(v) -> str:
    """A relative difference in per cent; beyond +900 % as the ratio ours/published (×9.6e+04)."""
    if v is None:
        return "—"
    text = f"×{1 + v:.3g}" if v > 9 else f"{100 * v:+.2f} %"
    return text.replace("-", "−")


def _alpha(v) -> str:
    return "—" if v is None else f"{v:.4f}"


def _dalpha(v) -> str:
    return "—" if v is None else f"{v:+.4f}".replace("-", "−")


def _um(v, estimate=None) -> str:
    """h_o in µm, with its numerical error estimate ("5.809 ± 0.21 %", docs/trust.md) where there is one."""
    if v is None:
        return "—"
    text = f"{v * 1e6:.4g}"
    return text if estimate is None else f"{text} ± {100 * estimate:.2g} %"


def _pub_um(v) -> str:
    return "—" if v is None else f"{v * 1e6:.6g}"


def markdown_table(header: list[str], body: list[list[str]]) -> str:
    """A pipe table (the ``tables`` extension of python-markdown reads it)."""
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(cells) + " |" for cells in body]
    return "\n".join(lines)


def _k(v) -> str:
    return "0" if v == 0 else f"{v:.0e}"


def rigid_markdown(rows: list[dict]) -> str:
    """``table_rigid`` for reading: ours, published (as printed), difference."""
    header = ["case", "k (m²)", "h_o (µm)", "pub.", "Δ", "K_f (N/m²)", "pub.", "Δ", "ν (s)", "pub.", "Δ",
              "α", "pub.", "Δα", "linear K (N/m²)", "B (N·s/m²)", "τ = B/K (s)"]
    body = [[r["case"], _k(r["permeability_m2"]), _um(r["h_o_m"], r.get("h_o_m_rel_error")),
             _pub_um(r["published_h_o_m"]),
             _pct(r["h_o_rel_difference"]), _g(r["K_f_N_per_m2"]), _pub(r["published_K_f_N_per_m2"]),
             _pct(r["K_f_rel_difference"]), _g(r["nu_s"]), _pub(r["published_nu_s"]), _pct(r["nu_rel_difference"]),
             _alpha(r["alpha"]), _pub(r["published_alpha"]), _dalpha(r["alpha_difference"]),
             _g(r["stiffness_N_per_m2"]), _g(r["damping_Ns_per_m2"]), _g(r["tau_s"])] for r in rows]
    return markdown_table(header, body)


def flexible_markdown(rows: list[dict]) -> str:
    """``table_flexible`` for reading; a configuration without a steady state says so with its capacity."""
    header = ["case", "k (m²)", "h_o (µm)", "pub.", "Δ", "fit", "n", "K_f (N/m²)", "pub.", "Δ", "ν (s)", "pub.",
              "Δ", "α", "pub.", "Δα"]
    body = []
    for r in rows:
        if r["status"] == NO_STEADY_STATE:
            cap = r["capacity_N_per_m"]
            body.append([r["case"], _k(r["permeability_m2"]),
                         f"**no steady state**: load capacity {cap:.4g} N/m < W", "—", "—"] + ["—"] * 11)
            continue
        fit = "" if r["fit_model"] is None else ("auto" if r["fit_model"] == FIT_AUTO else "2 el.")
        n = "" if r["element"] is None else f"{r['element']}/{r['n_elements']}"
        body.append([r["case"], _k(r["permeability_m2"]), _um(r["h_o_m"], r.get("h_o_m_rel_error")),
                     _pub_um(r["published_h_o_m"]),
                     _pct(r["h_o_rel_difference"]), fit, n, _g(r["K_f_N_per_m2"]), _pub(r["published_K_f_N_per_m2"]),
                     _pct(r["K_f_rel_difference"]), _g(r["nu_s"]), _pub(r["published_nu_s"]),
                     _pct(r["nu_rel_difference"]), _alpha(r["alpha"]), _pub(r["published_alpha"]),
                     _dalpha(r["alpha_difference"])])
    return markdown_table(header, body)
