"""The reference of every output: the files, result.json's blocks, every key and column.

Rendered from the names table (:mod:`porolube.io.names`), so it cannot drift from what the
commands write: ``python3 dev.py docs`` writes :func:`markdown` to ``docs/outputs.md`` and
:func:`result_schema` to ``porolube/data/result.schema.json`` (the JSON Schema of
``result.json``, shipped with the package: :func:`schema_path`).  The tests check that both
files equal what this module renders, that every key and column a run writes is documented
(:func:`documented`) and that real ``result.json`` files validate against the schema.

=======================  ===============================================================
name                     what
=======================  ===============================================================
:data:`FILES`            every file a command writes: command, when, what, CSV columns
:data:`RESULT_BLOCKS`    the top-level keys of ``result.json`` and what each holds
:func:`markdown`         docs/outputs.md
:func:`result_schema`    the JSON Schema (draft 2020-12) of ``result.json``
:func:`documented`       whether a written key or column is in the reference
=======================  ===============================================================

References
----------
docs/outputs.md; docs/theory.md, "Geometry and film thickness" (per unit depth).
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from porolube.io.names import ERROR_SUFFIX, NAMES, PREFIXES, RECORD_NAMES, SWEEP_NAMES, Name

__all__ = ["OutputFile", "FILES", "RESULT_BLOCKS", "markdown", "result_schema", "documented", "schema_path",
           "SCHEMA_ID"]

#: The schema's ``$id`` (a name, not a URL that must answer).
SCHEMA_ID = "porolube/result.schema.json"


@dataclass(frozen=True)
class OutputFile:
    """One file a command writes.

    Attributes
    ----------
    name : str — its name in the output folder (``<...>`` marks a part that varies)
    command : str — the command that writes it
    when : str — when it is written ("always", an option, a kind of pad)
    what : str — what it holds, in one line
    columns : tuple of str — a CSV's columns, in order (a column written only sometimes is
        listed too); empty for other files
    """

    name: str
    command: str
    when: str
    what: str
    columns: tuple[str, ...] = ()


_SPECTRA = ("omega_rad_s", "storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2", "loss_factor",
            "storage_N_per_m2_rel_error", "loss_N_per_m2_rel_error", "supported_by_creep")
_FIT_SPECTRA = ("omega_rad_s", "storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m", "loss_factor")

#: a finite pad's spectra columns: its totals (N/m, N·s/m)
_TOTAL_SPECTRA = ("storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m", "storage_N_per_m_rel_error",
                  "loss_N_per_m_rel_error")

#: Every file of every command.
FILES: tuple[OutputFile, ...] = (
    OutputFile("result.json", "run", "always", "every scalar result, its error estimates, status, the failed "
               "step and its diagnostics, warnings, timings, the inputs as typed and the resolved case, provenance "
               "(keys: below; JSON Schema: `porolube/data/result.schema.json`)"),
    OutputFile("case.toml", "run", "always", "the resolved case: `porolube run case.toml` runs it again"),
    OutputFile("profiles.csv", "run", "a steady state", "the film at the steady state (a finite pad: along its "
               "mid-width line)", ("x_m", "h_m", "P_Pa")),
    OutputFile("film_map.csv", "run", "finite pads", "the film pressure over the pad's whole face, at every node of "
               "the film mesh (docs/finite-width.md)", ("x_m", "z_m", "h_m", "P_Pa")),
    OutputFile("profiles_vs_rigid.csv", "run", "flexible pads", "the film beside the rigid pad's with the same k",
               ("x_m", "h_m", "P_Pa", "u_y_m", "h_rigid_m", "P_rigid_Pa")),
    OutputFile("creep.csv", "run", "a creep test", "the creep test (`porolube fit` reads it as it is; a finite "
               "pad's compliance in m/N)", ("time_s", "displacement_m", "compliance_m2_per_N", "compliance_m_per_N")),
    OutputFile("creep_balances.csv", "run", "flexible pads' creep", "mass and load balance at every step",
               ("time_s", "inlet_flow_m2_per_s", "outlet_flow_m2_per_s", "leakage_m2_per_s",
                "film_volume_rate_m2_per_s", "mass_imbalance", "mass_tolerance", "load_imbalance",
                "newton_iterations")),
    OutputFile("spectra.csv", "run", "a fit or a direct K*(ω)", "the headline spectra (`spectra_route` in "
               "result.json says from which route); error columns where estimated; `supported_by_creep` for the "
               "fitted chain; a finite pad's in N/m and N·s/m", _SPECTRA + _TOTAL_SPECTRA),
    OutputFile("spectra_direct.csv", "run", "`--method harmonic` or `both`", "the direct K*(ω): one complex "
               "linear solve per frequency", _SPECTRA[:7] + _TOTAL_SPECTRA),
    OutputFile("spectra_fitted_vs_direct.csv", "run", "`--method both`", "the two routes side by side",
               ("omega_rad_s", "fitted_storage_N_per_m2", "direct_storage_N_per_m2", "fitted_loss_N_per_m2",
                "direct_loss_N_per_m2", "fitted_damping_Ns_per_m2", "direct_damping_Ns_per_m2")
               + tuple(k[:-1] for k in ("fitted_storage_N_per_m2", "direct_storage_N_per_m2", "fitted_loss_N_per_m2",
                                        "direct_loss_N_per_m2", "fitted_damping_Ns_per_m2",
                                        "direct_damping_Ns_per_m2"))),
    OutputFile("fit_error.csv", "run", "`--method both`", "the fitted chain's error per decade of ω",
               ("omega_low_rad_s", "omega_high_rad_s", "max_relative_error", "max_storage_error_rel_to_storage",
                "max_loss_error_rel_to_loss")),
    OutputFile("load_curve.csv", "run", "`--load-curve`", "h_o(W) up to the load capacity",
               ("load_N_per_m", "h_o_m", "min_film_m", "max_pressure_Pa")),
    OutputFile("history.csv", "run", "a `[history]` case", "one row per state of a load or speed history "
               "(leakage and pore share: porous pads)",
               ("t_s", "load_N_per_m", "speed_m_per_s", "h_o_m", "min_film_m", "max_pressure_Pa", "friction_N_per_m",
                "leakage_m2_per_s", "pore_load_share", "inlet_flow_m2_per_s", "outlet_flow_m2_per_s",
                # a finite pad's totals
                "load_N", "friction_N", "leakage_m3_per_s", "inlet_flow_m3_per_s", "outlet_flow_m3_per_s")),
    OutputFile("history_snapshots.csv", "run", "a `[history]` case", "film profiles at the snapshot times",
               ("t_s", "x_m", "P_Pa", "h_m", "u_y_m")),
    OutputFile("<field>.vtu, history_<i>.vtu", "run", "`output.vtu = true`", "pad fields (or a history's film) "
               "for ParaView; a finite pad: film.vtu and pad_steady.vtu (docs/finite-width.md)"),
    OutputFile("<figure>.png, <figure>.pdf", "run, fit, sweep, reproduce", "unless `--no-plots`",
               "the figures, provenance in their metadata"),
    OutputFile(".porolube-manifest.json", "every command", "always", "the files of the last run in the folder "
               "(docs/errors.md, \"Output folders\")"),
    OutputFile("fit.json", "fit", "always", "the fit: every term with its standard error and at-bound flag, "
               "correlations, every candidate's criteria, the objective and why, provenance (the keys: below)"),
    OutputFile("fit_curve.csv", "fit", "always", "the data and the model at the data's times (the compliance "
               "column is the data's: `compliance_m_per_N`, `compliance_1_per_Pa` or `compliance_m2_per_N`; "
               "other data kinds: their own columns and a `model_` column beside each)",
               ("time_s", "compliance_m_per_N", "model_compliance_m_per_N")),
    OutputFile("spectra.csv", "fit", "always", "the fitted model's spectra; stiffnesses in the data's unit "
               "(`_N_per_m` here, `_Pa` for 1/Pa data, `_N_per_m2` for per-depth data)", _FIT_SPECTRA),
    OutputFile("spectra_model_free.csv", "fit", "creep data", "the same from the model-free retardation spectrum",
               _FIT_SPECTRA),
    OutputFile("sweep.csv, sweep.parquet", "sweep", "always", "one row per case: the swept keys (a column per key, "
               "its unit as suffix), status, the scalars, storage, loss, damping and loss factor at each "
               "frequency (`_at_<f>Hz`), their error estimates, the loss-factor peak, a failed case's step, reason "
               "and diagnostics", ("case_index", "<key>_<unit>", "status", "h_o_m", "min_film_m",
                                   "stiffness_N_per_m2", "damping_Ns_per_m2", "capacity_N_per_m",
                                   "storage_N_per_m2_at_<f>Hz", "peak_loss_factor", "peak_loss_factor_frequency_hz",
                                   "h_o_m_rel_error", "storage_N_per_m2_at_<f>Hz_rel_error",
                                   "spectra_route", "failed_step", "failure_message", "diagnostics", "wall_time_s",
                                   "case_hash", "folder")),
    OutputFile("sweep.json", "sweep", "always", "the design: base case, keys, points, frequencies"),
    OutputFile("cases/<hash>/", "sweep", "always", "each case's own `porolube run` files"),
    OutputFile("report.html, report.md", "reproduce", "always", "the study's report: parameters, tables beside the "
               "published values, every figure with its caption, differences explained, provenance"),
    OutputFile("table_rigid.csv, table_rigid.md", "reproduce", "always", "the study's Table 2 beside ours",
               ("case", "permeability_m2", "status", "h_o_m", "published_h_o_m", "h_o_rel_difference",
                "K_f_N_per_m2", "published_K_f_N_per_m2", "K_f_rel_difference", "nu_s", "published_nu_s",
                "nu_rel_difference", "alpha", "published_alpha", "alpha_difference", "stiffness_N_per_m2",
                "damping_Ns_per_m2", "tau_s", "run_mode")),
    OutputFile("table_flexible.csv, table_flexible.md", "reproduce", "always", "the study's Table 4 beside ours, "
               "one row per element",
               ("case", "permeability_m2", "status", "capacity_N_per_m", "h_o_m", "published_h_o_m",
                "h_o_rel_difference", "fit_model", "n_elements", "element", "K_f_N_per_m2", "published_K_f_N_per_m2",
                "K_f_rel_difference", "nu_s", "published_nu_s", "nu_rel_difference", "alpha", "published_alpha",
                "alpha_difference", "run_mode")),
    OutputFile("cases/<name>/", "reproduce", "always", "each configuration's own `porolube run` files"),
    OutputFile("explore-<n>.toml", "explore", "Export", "the design as a case file `porolube run` takes"),
    OutputFile("explore-<n>_curves.csv", "explore", "Export", "every curve shown, one row per frequency",
               ("curve", "frequency_hz", "omega_rad_s", "storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2",
                "loss_factor")),
    OutputFile("explore-<n>_profiles.csv", "explore", "Export", "the design's film profiles", ("x_m", "h_m", "P_Pa")),
)

#: The top-level keys of result.json, in the order written, and what each holds.
RESULT_BLOCKS: dict[str, str] = {
    "schema_version": "version of this layout (2); a change that renames or removes a key raises it",
    "status": "`complete`, `partial` (a step failed after others succeeded: what was computed is kept) or "
              "`failed`",
    "case": "the case's name",
    "configuration": "`rigid/nonporous`, `rigid/porous`, `flexible/nonporous`, `flexible/porous` or "
                     "`flexible/dry` (docs/theory.md, \"Configurations\")",
    "analyses": "what was asked for: `creep`, `harmonic`, `load_curve`, `history`",
    "failed_step": "where a step failed: `step`, `kind` (`solver`: exit 3, `check`: exit 1, `interrupted`: "
                   "130), `message`, `diagnostics` (plain numbers, e.g. the load capacity)",
    "later_failures": "further failed steps, as `failed_step`",
    "steady": "the steady state at W: h_o, minimum film, inlet film, load centre, flows, friction, pressures, "
              "solver counters; a finite pad (docs/finite-width.md): totals, `load_N`, `width_m`, flows in m³/s "
              "(`side_flow_m3_per_s`, `leakage_m3_per_s`) and where the maximum pressure sits",
    "companions": "flexible pads: `rigid_pad`, the steady state of the rigid pad with the same k; finite pads: "
                  "`plane`, the plane pad at the same mean load W/B",
    "linear": "the linearised bearing: stiffness K = −dW/dh_o, damping B, τ = B/K (a finite pad: totals, "
              "`stiffness_N_per_m`, `damping_Ns_per_m`)",
    "creep": "the creep test: ΔW, whether and when C(t) settled, its final value, step counters and, for "
             "flexible pads, the worst mass and load balance",
    "fit": "the run's automatic fit of C(t): form, `elements` (K_f, ν, α and their standard errors), the "
           "objective (`name`, `description`, `reason`), residuals, correlations, every candidate's criteria "
           "(`criteria`), the selection, the monotonicity check",
    "fit_one_element": "one fractional Kelvin–Voigt element fitted to the same C(t) (the study's rigid-pad model), "
                       "as `fit`",
    "spectra_route": "`fitted chain` or `direct impedance`: where spectra.csv comes from",
    "harmonic": "the direct K*(ω): `direct` (band, solves, K′ > 0), the static stiffness and damping, the modes "
                "(`modes_per_s`, `modes_stable`), the poles of the direct and fitted impedances, the fitted chain "
                "per decade (`fit_error_per_decade`), the creep against the inverted compliance",
    "load_curve": "h_o(W) traced to the load capacity: `capacity_N_per_m`, the last point, whether the film closes",
    "history": "a load or speed history: its parameters, the smallest film and when, contact, cycles, harmonics",
    "accuracy": "error estimates (docs/trust.md): `estimates` (relative error of each headline number, keyed by "
                "its path in result.json, e.g. `steady.h_o_m`, `fit.elements[0].nu_s`; arrays over ω for the "
                "spectra; null where none can be given), `components` (mesh, time, settle, fit parts), `target` "
                "and `met`, the `mesh` and its `companion`, refinement `levels`, `headline`",
    "warnings": "what a user should know that is not a failure, one line each",
    "timings": "wall time of each step (s)",
    "inputs": "the case file and the `--set` overrides as typed, and `resolved_case` (every key, SI)",
    "provenance": "package version, git revision, Python and platform, date, input hash",
}

_VERBATIM = ("inputs", "provenance")

#: Key patterns, beside the table's keys.
PATTERNS: tuple[tuple[str, str], ...] = (
    *((f"`{p}<key>`", f"`<key>` of the {w} route or value (e.g. `{p}storage_N_per_m2`)") for p, w in
      PREFIXES.items()),
    (f"`<key>{ERROR_SUFFIX}`", "relative error estimate of `<key>` (a fraction: 0.01 is 1 %; docs/trust.md)"),
    ("`<key>_at_<f>Hz`", "`<key>` at the frequency f in Hz of a sweep file's `frequencies_hz` "
                         "(`storage_N_per_m2_at_1Hz`)"),
    ("`<section>.<key>_<unit>`", "a swept case key with its SI unit as suffix (`pad.permeability_m2`, "
                                 "`operation.load_N_per_m`); a key without a unit has no suffix"),
    ("`<block>.<key>`, `<block>.elements[<i>].<key>`", "in `accuracy.estimates` and `accuracy.components`: the "
                                                      "result.json path of the number estimated"),
)

_INTRO = """# Outputs: every file, key and column

Generated from the names table (`porolube.io.names`) by `python3 dev.py docs`; do not edit
by hand (`tests/test_output_names.py` fails when this page and the table differ, or when a run
writes a key or a column that is not here).  SI units throughout; the unit is the name's
suffix (`h_o_m`: metres, `storage_N_per_m2`: N/m²).  The bearing is infinitely long, so loads
and everything derived from them are **per unit depth** of bearing (the "per depth" column;
docs/theory.md, "Geometry and film thickness").  Spectra are functions of the angular
frequency ω in rad/s (`omega_rad_s`) in every file, figure, report and the explorer; a
frequency in Hz appears only where a name says so (`frequency_hz`, `_at_<f>Hz`).

Every CSV has its header on line 1 and one number (or word) per cell, so
`pandas.read_csv(path)` and `numpy.genfromtxt(path, delimiter=",", names=True)` read it with
their defaults.  A value that could not be computed is empty in a CSV and `null` in JSON.
The JSON Schema of `result.json` ships with the package: `porolube/data/result.schema.json`
(`porolube.io.output_reference.schema_path()`).
"""


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def _key_rows(table: dict[str, Name]) -> list[str]:
    rows = []
    for key, n in sorted(table.items(), key=lambda kv: kv[0].lower()):
        rows.append(f"| `{key}` | {_cell(n.unit) or '—'} | {'yes' if n.per_depth else ''} | {_cell(n.text)} |")
    return rows


def markdown() -> str:
    """docs/outputs.md: the files by command, result.json's blocks, every key and column."""
    out = [_INTRO, "## Files", ""]
    commands = []
    for f in FILES:
        for c in f.command.split(", "):
            if c not in commands and c != "every command":
                commands.append(c)
    for command in commands:
        out += [f"### `porolube {command}`", "", "| file | written | what | columns |", "|---|---|---|---|"]
        for f in FILES:
            if command in f.command.split(", ") or f.command == "every command" and command == "run":
                cols = ", ".join(f"`{c}`" for c in f.columns)
                out.append(f"| `{f.name}` | {_cell(f.when)} | {_cell(f.what)} | {cols} |")
        out.append("")
    out += ["## result.json", "",
            "The top-level keys, in the order written.  `fit.json` (`porolube fit`) has the layout of the `fit` "
            "block, with `data`, `model_free` and `provenance` beside it.", "",
            "| key | holds |", "|---|---|"]
    out += [f"| `{k}` | {_cell(v)} |" for k, v in RESULT_BLOCKS.items()]
    out += ["", "## Keys and columns", "",
            "Every JSON key (at any depth) and CSV column, with its unit.  Quantities:", "",
            "| key | unit | per depth | meaning |", "|---|---|---|---|"]
    out += _key_rows(NAMES)
    out += ["", "Words, flags, counters and the quantities only a record holds:", "",
            "| key | unit | per depth | meaning |", "|---|---|---|---|"]
    out += _key_rows(RECORD_NAMES)
    out += ["", "Columns of a sweep table only:", "", "| key | unit | per depth | meaning |", "|---|---|---|---|"]
    out += _key_rows(SWEEP_NAMES)
    out += ["", "### Names built from others", "", "| pattern | meaning |", "|---|---|"]
    out += [f"| {_cell(p)} | {_cell(m)} |" for p, m in PATTERNS]
    return "\n".join(out).rstrip() + "\n"


# --------------------------------------------------------------------------- documented keys

_AT = re.compile(r"^(?P<base>.+)_at_[0-9][0-9.]*(?:e[+-]?[0-9]+)?Hz$")
#: The case file's sections: a sweep table's swept keys are ``<section>.<key>_<unit>``.
CASE_SECTIONS = ("geometry", "operation", "lubricant", "pad", "perturbation", "numerics", "output", "history")


def _base(key: str) -> str:
    if key.endswith(ERROR_SUFFIX):
        key = key[: -len(ERROR_SUFFIX)]
    m = _AT.match(key)
    if m:
        key = m.group("base")
    for prefix in PREFIXES:
        if key.startswith(prefix) and key[len(prefix):] in NAMES:
            return key[len(prefix):]
    return key


def documented(key: str, text: str | None = None) -> bool:
    """Whether a written key or column is in the reference ``text`` (default: :func:`markdown`).

    A key is documented when it is a row of the page's tables or a top-level block, or is
    built from a row by a pattern (a prefix, ``_rel_error``, ``_at_<f>Hz``); a dotted key is a
    swept case key (``pad.permeability_m2``) or an ``accuracy`` path (``steady.h_o_m``,
    ``fit.elements[0].nu_s``) whose last part is documented.
    """
    text = markdown() if text is None else text
    if "." in key:
        return key.split(".", 1)[0] in CASE_SECTIONS or documented(key.rsplit(".", 1)[1], text)
    return f"| `{_base(key)}` |" in text or key in RESULT_BLOCKS


# --------------------------------------------------------------------------- JSON Schema


def _describe(key: str) -> str:
    for table in (NAMES, RECORD_NAMES):
        if key in table:
            n = table[key]
            return n.label + (", per unit depth" if n.per_depth and "per unit depth" not in n.label else "")
    return RESULT_BLOCKS.get(key, key)


_NUMBER = {"type": ["number", "null"]}


def _numbers(*keys: str, required: tuple[str, ...] = ()) -> dict:
    return {"type": "object", "properties": {k: {**_NUMBER, "description": _describe(k)} for k in keys},
            "required": list(required)}


def _step(*numbers: str, required: tuple[str, ...] = ()) -> dict:
    schema = _numbers(*numbers, required=required)
    schema["properties"] |= {"success": {"type": "boolean", "description": _describe("success")},
                             "message": {"type": "string", "description": _describe("message")}}
    return schema


def _fit_schema() -> dict:
    # a plane bearing's stiffnesses are per unit depth (N/m²), a finite pad's totals (N/m)
    element = _numbers("K_f_N_per_m2", "nu_s", "alpha", "K_f_stderr_N_per_m2", "nu_stderr_s", "alpha_stderr",
                       "K_f_N_per_m", "K_f_stderr_N_per_m", required=("nu_s", "alpha"))
    element["anyOf"] = [{"required": ["K_f_N_per_m2"]}, {"required": ["K_f_N_per_m"]}]
    element["properties"] |= {"at_bound": {"type": "array"}, "fixed": {"type": "array"}}
    schema = _step("rms_residual", "relative_rms", "static_stiffness_N_per_m2", "static_stiffness_N_per_m",
                   required=("form", "elements"))
    schema["properties"] |= {
        "form": {"type": "string", "enum": ["chain", "chain+spring", "chain+dashpot", "chain+spring+dashpot"],
                 "description": _describe("form")},
        "n_elements": {"type": "integer", "minimum": 1, "description": _describe("n_elements")},
        "elements": {"type": "array", "minItems": 1, "items": element, "description": "the fitted elements"},
        "objective": {"type": "object", "required": ["name", "reason"],
                      "properties": {"name": {"enum": ["scaled", "relative", "sigma"]},
                                     "description": {"type": "string"}, "reason": {"type": "string"}},
                      "description": "the objective the fit minimised, and why it was chosen"},
        "criteria": {"type": "array", "items": {"type": "object"}, "description": "every candidate's criteria"},
        "selection": {"type": "string", "description": _describe("selection")},
    }
    return schema


def _estimates() -> dict:
    value = {"anyOf": [{"type": "number", "minimum": 0}, {"type": "null"},
                       {"type": "array", "items": {"type": ["number", "null"]}}]}
    return {"type": "object", "additionalProperties": value,
            "description": "relative error estimate of each headline number, keyed by its result.json path"}


def result_schema() -> dict:
    """The JSON Schema (draft 2020-12) of ``result.json``.

    It fixes the layout a reader relies on: the top-level blocks and their types, the
    status words, the headline numbers (numbers or null), the fitted elements, the error
    estimates.  Blocks may hold further keys (documented in docs/outputs.md); the
    verbatim ``inputs`` and ``provenance`` are objects.
    """
    failure = {"type": "object", "required": ["step", "kind", "message"],
               "properties": {"step": {"type": "string"},
                              "kind": {"enum": ["solver", "check", "interrupted"]},
                              "message": {"type": "string"}, "diagnostics": {"type": "object"}}}
    steady = _step("h_o_m", "load_N_per_m", "min_film_m", "inlet_film_m", "load_centre_m", "inlet_flow_m2_per_s",
                   "outlet_flow_m2_per_s", "leakage_m2_per_s", "friction_N_per_m", "min_pressure_Pa",
                   "max_pressure_Pa", "subambient_length_m", "max_deflection_m", "load_N", "width_m",
                   "max_pressure_x_m", "max_pressure_z_m", "inlet_flow_m3_per_s", "outlet_flow_m3_per_s",
                   "side_flow_m3_per_s", "leakage_m3_per_s", required=("h_o_m",))
    properties = {
        "schema_version": {"const": 2, "description": RESULT_BLOCKS["schema_version"]},
        "status": {"enum": ["complete", "partial", "failed"], "description": RESULT_BLOCKS["status"]},
        "case": {"type": "string", "description": RESULT_BLOCKS["case"]},
        "configuration": {"enum": ["rigid/nonporous", "rigid/porous", "flexible/nonporous", "flexible/porous",
                                   "flexible/dry"], "description": "docs/theory.md, \"Configurations\""},
        "analyses": {"type": "array", "items": {"enum": ["creep", "harmonic", "load_curve", "history"]},
                     "description": RESULT_BLOCKS["analyses"]},
        "failed_step": {**failure, "description": RESULT_BLOCKS["failed_step"]},
        "later_failures": {"type": "array", "items": failure, "description": RESULT_BLOCKS["later_failures"]},
        "steady": {**steady, "description": RESULT_BLOCKS["steady"]},
        "companions": {"type": "object", "additionalProperties": steady, "description": RESULT_BLOCKS["companions"]},
        "linear": {**_numbers("stiffness_N_per_m2", "damping_Ns_per_m2", "stiffness_N_per_m", "damping_Ns_per_m",
                              "tau_s"),
                   "anyOf": [{"required": ["stiffness_N_per_m2", "damping_Ns_per_m2"]},
                             {"required": ["stiffness_N_per_m", "damping_Ns_per_m"]}],
                   "description": RESULT_BLOCKS["linear"]},
        "creep": {**_step("delta_W_N_per_m", "load_N_per_m", "t_end_s", "final_compliance_m2_per_N",
                          "max_mass_imbalance", "max_load_imbalance", "delta_W_N", "load_N",
                          "final_compliance_m_per_N", required=("settled",)),
                  "anyOf": [{"required": ["delta_W_N_per_m"]}, {"required": ["delta_W_N"]}],  # plane, finite
                  "description": RESULT_BLOCKS["creep"]},
        "fit": {**_fit_schema(), "description": RESULT_BLOCKS["fit"]},
        "fit_one_element": {**_fit_schema(), "description": RESULT_BLOCKS["fit_one_element"]},
        "spectra_route": {"enum": ["fitted chain", "direct impedance"], "description": RESULT_BLOCKS["spectra_route"]},
        "harmonic": {"type": "object", "required": ["direct"], "description": RESULT_BLOCKS["harmonic"],
                     "properties": {"direct": _step("omega_min_rad_s", "omega_max_rad_s", "min_storage_N_per_m2",
                                                    "static_storage_N_per_m2"),
                                    "static_stiffness_N_per_m2": _NUMBER, "damping_Ns_per_m2": _NUMBER,
                                    "modes_stable": {"type": ["boolean", "null"]}}},
        "load_curve": {**_step("capacity_N_per_m", "h_o_at_capacity_m", "last_load_N_per_m", "last_h_o_m",
                               "last_min_film_m"), "description": RESULT_BLOCKS["load_curve"]},
        "history": {"type": "object", "description": RESULT_BLOCKS["history"]},
        "accuracy": {"type": "object", "required": ["estimates"], "description": RESULT_BLOCKS["accuracy"],
                     "properties": {"target": {"type": ["number", "null"]}, "met": {"type": ["boolean", "null"]},
                                    "estimates": _estimates(), "components": {"type": "object"},
                                    "mesh": {"type": ["object", "null"]}, "headline": {"type": "array"}}},
        "warnings": {"type": "array", "items": {"type": "string"}, "description": RESULT_BLOCKS["warnings"]},
        "timings": {"type": "object", "additionalProperties": {"type": "number", "minimum": 0},
                    "description": RESULT_BLOCKS["timings"]},
        "inputs": {"type": "object", "description": RESULT_BLOCKS["inputs"]},
        "provenance": {"type": "object", "description": RESULT_BLOCKS["provenance"]},
    }
    for key, value in properties.items():
        if "description" not in value and key in RESULT_BLOCKS:  # pragma: no cover - every block has one
            value["description"] = RESULT_BLOCKS[key]
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "title": "porolube result.json",
        "description": "The record `porolube run` writes (docs/outputs.md); SI units, per unit depth of bearing.",
        "type": "object",
        "required": ["schema_version", "status", "case", "configuration", "analyses", "warnings", "timings",
                     "inputs", "provenance"],
        "properties": properties,
        "additionalProperties": False,
    }


def schema_path() -> Path:
    """Where the shipped JSON Schema of ``result.json`` is (``porolube/data/result.schema.json``)."""
    return Path(__file__).resolve().parents[1] / "data" / "result.schema.json"
