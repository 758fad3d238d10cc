"""The one table of output names: every JSON key, CSV column and plot label with a unit.

A name is the quantity followed by its SI unit as a suffix (``h_o_m``,
``storage_N_per_m2``); a label is what a figure axis or a table header shows
(``"storage K′ (N/m², per unit depth)"``).  Writers, plots and the CLI take both
from :data:`NAMES`, so a JSON key, a CSV column and an axis can never disagree.

Units per unit depth
--------------------
The bearing is infinitely long (docs/theory.md, "Geometry and film thickness"), so the load, and everything derived from
it, is per unit depth of bearing.  Names carry the SI unit of the per-depth quantity
itself:

=====================  ======================  ==============================
quantity               suffix                  unit (per unit depth)
=====================  ======================  ==============================
load W, ΔW             ``_N_per_m``            N/m
stiffness K, K′, K″    ``_N_per_m2``           N/m² (N/m of load per m of h_o)
damping B              ``_Ns_per_m2``          N·s/m²
compliance C           ``_m2_per_N``           m²/N
flow (film, leakage)   ``_m2_per_s``           m²/s
=====================  ======================  ==============================

A creep curve fitted by ``porolube fit`` keeps the unit of its data: a column
``compliance_m_per_N`` (a specimen, not per depth) gives stiffnesses ``_N_per_m``;
``compliance_m2_per_N`` (``porolube run``'s ``creep.csv``) gives ``_N_per_m2``
(:func:`stiffness_suffix`).

References
----------
docs/theory.md, "Geometry and film thickness" (long bearing), "Creep test", "Fractional Kelvin–Voigt models".
"""
from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["Name", "NAMES", "RECORD_NAMES", "PREFIXES", "name", "label", "columns", "stiffness_suffix", "total_key",
           "total_keys",
           "COMPLIANCE_UNITS", "fit_keys", "SWEEP_NAMES", "at_frequency", "case_key_column",
           "frequency_text", "error_column", "ERROR_SUFFIX"]


@dataclass(frozen=True)
class Name:
    """One output quantity.

    Attributes
    ----------
    key : str — JSON key and CSV column, with the SI unit suffix
    text : str — words and symbol for labels ("storage K′")
    unit : str — the SI unit as a label shows it ("N/m²"); "" for a pure number
    per_depth : bool — the quantity is per unit depth of bearing
    """

    key: str
    text: str
    unit: str = ""
    per_depth: bool = False

    @property
    def unit_text(self) -> str:
        """The unit as a label shows it, e.g. ``"(N/m², per unit depth)"``; "" for a pure number."""
        if not self.unit:
            return ""
        return f"({self.unit}{', per unit depth' if self.per_depth else ''})"

    @property
    def label(self) -> str:
        """Axis or column label, e.g. ``"storage K′ (N/m², per unit depth)"``."""
        return f"{self.text} {self.unit_text}" if self.unit else self.text


def _table(*entries: Name) -> dict[str, Name]:
    out: dict[str, Name] = {}
    for e in entries:
        if e.key in out:  # pragma: no cover - a table defect
            raise ValueError(f"duplicate name {e.key!r}")
        out[e.key] = e
    return out


NAMES: dict[str, Name] = _table(
    # time and frequency
    Name("time_s", "time t", "s"),
    Name("omega_rad_s", "angular frequency ω", "rad/s"),
    Name("frequency_hz", "frequency f", "Hz"),
    # film profiles and steady scalars
    Name("x_m", "position x", "m"),
    Name("y_m", "position y", "m"),
    Name("h_m", "film thickness h", "m"),
    Name("P_Pa", "film pressure P", "Pa"),
    Name("u_y_m", "surface displacement u_y", "m"),
    Name("h_rigid_m", "film thickness h, rigid pad", "m"),
    Name("P_rigid_Pa", "film pressure P, rigid pad", "Pa"),
    Name("h_o_m", "outlet film h_o", "m"),
    Name("inlet_film_m", "inlet film h(0)", "m"),
    Name("min_film_m", "minimum film", "m"),
    Name("max_deflection_m", "largest surface deflection", "m"),
    Name("load_N_per_m", "load W", "N/m", per_depth=True),
    Name("delta_W_N_per_m", "load step ΔW", "N/m", per_depth=True),
    Name("delta_W_N", "load step ΔW, the pad's total", "N"),
    Name("load_centre_m", "load centre", "m"),
    Name("inlet_flow_m2_per_s", "inlet flow", "m²/s", per_depth=True),
    Name("outlet_flow_m2_per_s", "outlet flow", "m²/s", per_depth=True),
    Name("leakage_m2_per_s", "leakage into the pad", "m²/s", per_depth=True),
    Name("film_volume_rate_m2_per_s", "rate of change of film volume", "m²/s", per_depth=True),
    Name("friction_N_per_m", "friction force", "N/m", per_depth=True),
    Name("min_pressure_Pa", "minimum film pressure", "Pa"),
    Name("max_pressure_Pa", "maximum film pressure", "Pa"),
    Name("subambient_length_m", "length of sub-ambient film", "m"),
    Name("capacity_N_per_m", "load capacity", "N/m", per_depth=True),
    # a finite-width pad (docs/finite-width.md): totals for the pad
    Name("z_m", "position z across the width", "m"),
    Name("width_m", "pad width B", "m"),
    Name("load_N", "load W, the pad's total", "N"),
    Name("max_pressure_x_m", "x of the maximum film pressure", "m"),
    Name("max_pressure_z_m", "z of the maximum film pressure, from a side edge", "m"),
    Name("inlet_flow_m3_per_s", "inlet flow", "m³/s"),
    Name("outlet_flow_m3_per_s", "outlet flow", "m³/s"),
    Name("side_flow_m3_per_s", "flow out through the film's side edges", "m³/s"),
    Name("leakage_m3_per_s", "leakage into the pad", "m³/s"),
    # linear coefficients and spectra
    Name("stiffness_N_per_m2", "stiffness K = −dW/dh_o", "N/m²", per_depth=True),
    Name("damping_Ns_per_m2", "damping B", "N·s/m²", per_depth=True),
    Name("tau_s", "time constant τ = B/K", "s"),
    Name("storage_N_per_m2", "storage K′", "N/m²", per_depth=True),
    Name("loss_N_per_m2", "loss K″", "N/m²", per_depth=True),
    Name("loss_factor", "loss factor K″/K′"),
    Name("static_stiffness_N_per_m2", "static stiffness K(0)", "N/m²", per_depth=True),
    Name("min_storage_N_per_m2", "smallest storage K′ over the band", "N/m²", per_depth=True),
    Name("static_storage_N_per_m2", "storage K′ at the lowest ω", "N/m²", per_depth=True),
    Name("min_storage_N_per_m", "smallest storage K′ over the band, the pad's total", "N/m"),
    Name("static_storage_N_per_m", "storage K′ at the lowest ω, the pad's total", "N/m"),
    # creep
    Name("displacement_m", "displacement D", "m"),
    Name("h_o_creep_m", "slider height h_o(t)", "m"),
    Name("compliance_m2_per_N", "compliance C", "m²/N", per_depth=True),
    Name("final_compliance_m2_per_N", "compliance at the end of the creep test", "m²/N", per_depth=True),
    Name("final_compliance_m_per_N", "compliance at the end of the creep test, the pad's total", "m/N"),
    Name("mass_imbalance", "mass imbalance (relative to the inlet flow)"),
    Name("mass_tolerance", "mass imbalance its Newton tolerance admits"),
    Name("load_imbalance", "load imbalance (relative to W + ΔW)"),
    Name("newton_iterations", "Newton iterations"),
    # fitted chains: per-depth data (porolube run) and a specimen's data (porolube fit)
    Name("K_f_N_per_m2", "element stiffness K_f", "N/m²", per_depth=True),
    Name("K_f_stderr_N_per_m2", "standard error of K_f", "N/m²", per_depth=True),
    Name("K_f_N_per_m", "element stiffness K_f", "N/m"),
    Name("K_f_stderr_N_per_m", "standard error of K_f", "N/m"),
    Name("static_stiffness_N_per_m", "static stiffness K(0)", "N/m"),
    Name("nu_s", "element time constant ν", "s"),
    Name("alpha", "element order α"),
    # fitted against direct, per decade of ω
    Name("omega_low_rad_s", "decade from ω", "rad/s"),
    Name("omega_high_rad_s", "decade to ω", "rad/s"),
    Name("max_relative_error", "largest |K*_fit − K*| / |K*| in the decade"),
    Name("max_storage_error_rel_to_storage", "largest |K′_fit − K′| / |K′| in the decade"),
    Name("max_loss_error_rel_to_loss", "largest |K″_fit − K″| / |K″| in the decade"),
    # fits of a creep CSV (porolube fit): names follow the data's compliance unit
    Name("compliance_m_per_N", "compliance C", "m/N"),
    Name("compliance_1_per_Pa", "compliance C", "1/Pa"),
    Name("K_f_Pa", "element stiffness K_f", "Pa"),
    Name("C0_m2_per_N", "instantaneous compliance C₀", "m²/N", per_depth=True),
    Name("C0_m_per_N", "instantaneous compliance C₀", "m/N"),
    Name("C0_1_per_Pa", "instantaneous compliance C₀", "1/Pa"),
    Name("eta_Ns_per_m2", "series viscosity η", "N·s/m²", per_depth=True),
    Name("eta_Ns_per_m", "series viscosity η", "N·s/m"),
    Name("eta_Pa_s", "series viscosity η", "Pa·s"),
    Name("storage_N_per_m", "storage K′", "N/m"),
    Name("storage_Pa", "storage K′", "Pa"),
    Name("loss_N_per_m", "loss K″", "N/m"),
    Name("loss_Pa", "loss K″", "Pa"),
    Name("damping_Ns_per_m", "damping B", "N·s/m"),
    Name("damping_Pa_s", "damping B", "Pa·s"),
    Name("static_stiffness_Pa", "static stiffness K(0)", "Pa"),
    Name("K_f_stderr_Pa", "standard error of K_f", "Pa"),
    Name("C0_stderr_m2_per_N", "standard error of C₀", "m²/N", per_depth=True),
    Name("C0_stderr_m_per_N", "standard error of C₀", "m/N"),
    Name("C0_stderr_1_per_Pa", "standard error of C₀", "1/Pa"),
    Name("eta_stderr_Ns_per_m2", "standard error of η", "N·s/m²", per_depth=True),
    Name("eta_stderr_Ns_per_m", "standard error of η", "N·s/m"),
    Name("eta_stderr_Pa_s", "standard error of η", "Pa·s"),
    Name("J0_m2_per_N", "model-free instantaneous compliance J₀", "m²/N", per_depth=True),
    Name("J0_m_per_N", "model-free instantaneous compliance J₀", "m/N"),
    Name("J0_1_per_Pa", "model-free instantaneous compliance J₀", "1/Pa"),
    Name("load_step_N_per_m", "load step ΔW", "N/m", per_depth=True),
    Name("load_step_N", "load step ΔF", "N"),
    Name("t_min_s", "first sample fitted", "s"),
    Name("t_max_s", "last sample fitted", "s"),
    Name("at_time_s", "where the largest fall is", "s"),
    Name("time_window_s", "time window fitted", "s"),
    # the reproduce tables: our values beside the study's (docs/reproduce.md)
    Name("permeability_m2", "permeability k", "m²"),
    Name("h_o_rel_difference", "(h_o − published h_o) / published h_o"),
    Name("K_f_rel_difference", "(K_f − published K_f) / published K_f"),
    Name("nu_rel_difference", "(ν − published ν) / published ν"),
    Name("alpha_difference", "α − published α"),
    # the design explorer's exported curves: one text column naming each curve
    Name("curve", "curve shown"),
    # transient operation: load and speed histories (docs/transient.md)
    Name("t_s", "time t", "s"),
    Name("speed_m_per_s", "slider speed U", "m/s"),
    Name("pore_load_share", "share of the load carried by the pore fluid (depth mean)"),
    Name("min_film_time_s", "time of the smallest minimum film", "s"),
    Name("contact_film_m", "film at which the surfaces touch", "m"),
    Name("contact_time_s", "time the film reached contact", "s"),
    Name("history_min_film_m", "smallest minimum film over the history", "m"),
    Name("mean_load_N_per_m", "mean load", "N/m", per_depth=True),
    Name("amplitude_N_per_m", "load amplitude", "N/m", per_depth=True),
    Name("peak_load_N_per_m", "peak load", "N/m", per_depth=True),
    Name("min_h_o_m", "smallest outlet film h_o", "m"),
    Name("max_h_o_m", "largest outlet film h_o", "m"),
    Name("max_friction_N_per_m", "largest friction force", "N/m", per_depth=True),
    Name("mean_h_o_m", "mean outlet film h_o", "m"),
    Name("amplitude_m", "harmonic amplitudes of h_o", "m"),
    Name("linear_amplitude_m", "linear prediction of the first harmonic of h_o", "m"),
    Name("drift_m_per_cycle", "drift of h_o over the cycle", "m"),
    Name("impedance_storage_N_per_m2", "storage K′ of the direct impedance at the mean load", "N/m²",
         per_depth=True),
    Name("impedance_loss_N_per_m2", "loss K″ of the direct impedance at the mean load", "N/m²", per_depth=True),
    # a finite pad's history (docs/finite-width.md, "Histories"): its totals
    Name("friction_N", "friction force, the pad's total", "N"),
    Name("max_friction_N", "largest friction force, the pad's total", "N"),
    Name("mean_load_N", "mean load, the pad's total", "N"),
    Name("amplitude_N", "load amplitude, the pad's total", "N"),
    Name("peak_load_N", "peak load, the pad's total", "N"),
    Name("impedance_storage_N_per_m", "storage K′ of the direct impedance at the mean load, the pad's total", "N/m"),
    Name("impedance_loss_N_per_m", "loss K″ of the direct impedance at the mean load, the pad's total", "N/m"),
    # fits of what instruments measure (porolube fit): relaxation, oscillation, load histories
    Name("modulus_Pa", "relaxation modulus G", "Pa"),
    Name("stiffness_N_per_m", "stiffness K: a relaxation stiffness (a fit), or −dW/dh_o of a finite pad", "N/m"),
    Name("stress_Pa", "stress σ", "Pa"),
    Name("strain", "strain ε"),
    Name("frequency_Hz", "frequency f", "Hz"),
)

#: The keys of result records that are not physical quantities (words, flags, counters,
#: timings) and the quantities that only a record has; so that every key written has one entry.
RECORD_NAMES: dict[str, Name] = _table(
    *(Name(k, t) for k, t in (
        ("schema_version", "version of the result.json layout"),
        ("status", "complete, partial or failed"),
        ("case", "case name"),
        ("configuration", "rigid or flexible, porous or not (docs/theory.md, \"Configurations\")"),
        ("analyses", "analyses asked for"),
        ("spectra_route", "where storage, loss and damping came from"),
        ("step", "the step that failed"),
        ("kind", "kind of failure"),
        ("message", "what happened, in one line"),
        ("success", "whether the step succeeded"),
        ("strategy", "how the steady state was reached"),
        ("integrator", "time integrator of the creep test"),
        ("settled", "whether C(t) settled"),
        ("selection", "how the element count was chosen"),
        ("rejected", "why a candidate fit was rejected"),
        ("note", "a note"),
        ("film_closes", "whether the film closed"),
        ("storage_positive", "K′ > 0 at every sampled ω"),
        ("fitted_storage_positive", "the fitted chain's K′ > 0 at every sampled ω"),
        ("modes_stable", "every mode decays"),
        ("branch_point_at_zero", "a fractional chain's branch point at s = 0"),
        ("iterations", "Newton iterations"),
        ("lu_factorizations", "LU factorisations"),
        ("steps", "accepted time steps"),
        ("rejected_steps", "rejected time steps"),
        ("pad_factorizations", "pad LU factorisations"),
        ("pad_solves", "pad solves"),
        ("points", "points on the curve"),
        ("solves", "complex linear solves"),
        ("n_frequencies", "frequencies"),
        ("n_elements", "chain elements"),
        ("n_params", "parameters"),
        ("n_samples", "data samples"),
        ("n_sampled_times", "sampled times compared"),
        ("nfev", "residual evaluations"),
        ("starts", "local searches"),
        ("n_modes", "modes found"),
        ("n_impedance_poles", "impedance poles found"),
        ("n_unconfirmed_modes", "modes not confirmed"),
        ("n_unconfirmed_impedance_poles", "impedance poles not confirmed"),
        ("aaa_degree", "degree of the AAA approximant"),
        ("aaa_relative_error", "AAA fit's relative error"),
        ("rms_residual", "weighted RMS residual, relative"),
        ("rss", "residual sum of squares"),
        ("aic", "Akaike information criterion"),
        ("aicc", "corrected AIC"),
        ("bic", "Bayesian information criterion"),
        ("max_mass_imbalance", "largest per-step mass imbalance"),
        ("max_load_imbalance", "largest per-step load imbalance"),
        ("max_relative_deviation", "largest relative deviation"),
        ("alpha_stderr", "standard error of α"),
        ("run_mode", "default or quick numerics (porolube reproduce)"),
        ("fit_model", "which fit a table row belongs to"),
        ("element", "element number, in order of ν"),
        # creep fits (porolube fit, docs/fitting.md)
        ("form", "model form: chain, chain+spring, chain+dashpot or chain+spring+dashpot"),
        ("chosen", "whether this candidate is the model chosen"),
        ("at_bound", "parameters that ended on a bound"),
        ("C0_at_bound", "C₀ ended on this bound"),
        ("C0_fixed", "C₀ was held"),
        ("eta_at_bound", "η ended on this bound"),
        ("eta_fixed", "η was held"),
        ("name", "name"),
        ("description", "what it is"),
        ("reason", "why it was chosen"),
        ("relative_rms", "RMS of (model − data)/data over the samples"),
        ("rms_fraction_of_max", "RMS of model − data over max C"),
        ("rms_model_free", "RMS residual of the model-free spectrum"),
        ("monotone", "whether the data do not fall back beyond their noise"),
        ("largest_drop_fraction_of_max", "largest fall below an earlier maximum, over max C"),
        ("allowed_drop_fraction_of_max", "the fall the data's noise allows there, over max C"),
        ("noise_fraction_of_max", "the data's local noise there, over max C"),
        ("window_samples", "samples in the running median"),
        ("column", "the data's compliance column"),
        ("source", "where the data came from"),
        ("sigma_column", "the column of per-point sigma"),
        ("n_rows", "rows in the data"),
        ("n_fitted", "samples fitted (t > 0, in the window)"),
        ("n_tau", "retardation times on the grid"),
        ("n_active", "retardation times with J > 0"),
        ("n_cells", "log-time cells the spectrum was fitted to"),
        ("thinned", "whether samples were merged into log-time cells"),
        ("storage_max_rel_diff_in_band", "largest |K′_free/K′_fit − 1| inside the data band"),
        ("loss_max_rel_diff_in_band", "largest |K″_free/K″_fit − 1| inside the data band"),
        # numerical error estimates (result.json["accuracy"]; docs/trust.md)
        ("accuracy", "numerical error estimates of the headline numbers"),
        ("warnings", "what a user should know that is not a failure"),
        ("target", "the requested relative accuracy"),
        ("met", "whether every headline estimate meets the target"),
        ("estimates", "relative error estimate of each headline number, by its result.json key"),
        ("components", "the parts each estimate adds up: mesh, time steps, settling, fit"),
        ("method", "how the estimates were made"),
        ("mesh", "the mesh the run used, or the part of an estimate from it"),
        ("time", "the part of an estimate from the creep's time steps"),
        ("settle", "the part of an estimate from how far the creep settled"),
        ("sampling", "the part of an estimate from where the film nodes fall (a nodal maximum)"),
        ("fit", "the part of an estimate from the fitted chain's departure from the direct K*(ω)"),
        ("companion", "the other level of the mesh family the estimates compare with"),
        ("levels", "the meshes (and time tolerances) a run refined to a target tried"),
        ("level", "mesh level relative to the run (−1: every cell twice as large)"),
        ("coarse_level", "the second, coarser companion's level (its creep tests give the time-step part)"),
        ("nx", "cells along x"),
        ("ny", "cells through y"),
        ("nz", "cells across the modelled width (a finite pad)"),
        ("vertices", "pad mesh vertices"),
        ("elements", "pad mesh cells"),
        ("film_nodes", "film nodes (the pad's top vertices)"),
        ("corner_patch", "the refined square at the outlet corner"),
        ("cells", "cells along each edge of a corner-patch ring"),
        ("ring_ratio", "side of a ring over the next inner one"),
        ("rings", "rings of the corner patch"),
        ("time_tol", "relative local time-step tolerance"),
        ("worst", "the key with the largest estimate"),
        ("worst_estimate", "the largest estimate"),
        ("accuracy_target", "the requested relative accuracy"),
        ("target_reached", "whether the target was met"),
        ("headline", "the keys warnings and a target apply to"),
        ("supported_by_creep", "whether ω lies in 1/t_end … 1/t_start of the creep record (1) or outside (0)"),
        # transient operation (docs/transient.md)
        ("parameters", "the history's parameters"),
        ("cycles", "cycles of a periodic history"),
        ("cycle", "the cycle reported"),
        ("cycles_to_periodic", "cycles until the response repeats"),
        ("last_cycle", "extremes of the last cycle"),
        ("harmonics", "harmonics of the response against the linear prediction"),
        ("restart", "whether the slider starts again"),
        ("file", "the history table"),
        ("rows", "rows of the history table"),
        ("shape_source", "where the gait shape comes from"),
        ("first_harmonic_error", "|H₁ − H₁,linear| / |H₁,linear|"),
        ("amplitude_ratio", "|H₁| / |H₁,linear|"),
        ("linear_distance", "RMS of h_o − its linear prediction over the cycle, over |H₁,linear|"),
        ("linear_prediction_error", "why the linear prediction is missing"),
        # robust fits and outliers (porolube fit)
        ("loss", "the least-squares loss: linear or a robust one"),
        ("f_scale", "residual scale of a robust loss (the objective's unit)"),
        ("outliers", "isolated samples far from what their neighbours give"),
        ("value", "the sample's value, in the data's unit"),
        ("expected", "what its neighbours give there, in the data's unit"),
        ("sigmas", "its deviation in units of the data's noise"),
        ("down_weighted", "whether a robust loss down-weighted it"),
        ("weight", "its final weight in the robust fit, or a data set's weight in a joint fit"),
        # material fits (porolube fit on relaxation, oscillation, histories, joint data)
        ("model", "the model fitted: a spring-pot family or a chain form"),
        ("title", "the model in words"),
        ("unit", "the parameter's unit"),
        ("stderr", "the parameter's standard error, in its unit"),
        ("fixed", "whether the parameter was held (--fix)"),
        ("dataset", "which data set (0-based, in the order given)"),
        ("x", "where: time (s) or angular frequency (rad/s)"),
        ("ramp_s", "duration of the load ramp (s)"),
        ("control", "the controlled signal of a load history: stress or strain"),
        ("stiffness_unit", "the data's stiffness unit"),
        ("sha256", "SHA-256 of the input file"),
    )),
    Name("size_m", "side of the corner patch", "m"),
    Name("core_m", "side of the corner patch's core", "m"),
    Name("smallest_film_cell_m", "smallest film cell", "m"),
    Name("largest_film_cell_m", "largest film cell", "m"),
    Name("accuracy_s", "time spent: error estimates", "s"),
    Name("coarse_seconds", "wall-clock time of the coarser companion", "s"),
    *(Name(f"{part}_s", f"time spent: {part.replace('_', ' ')}", "s") for part in (
        "build", "steady", "companions", "linear", "creep", "fit", "spectra", "harmonic", "load_curve", "history",
        "total")),
    Name("seconds", "wall-clock time", "s"),
    Name("t_end_s", "end of the creep record", "s"),
    Name("after_s", "compared after", "s"),
    Name("omega_min_rad_s", "lowest ω", "rad/s"),
    Name("omega_max_rad_s", "highest ω", "rad/s"),
    Name("nu_stderr_s", "standard error of ν", "s"),
    Name("h_o_at_capacity_m", "h_o at the load capacity", "m"),
    Name("last_h_o_m", "h_o at the last point", "m"),
    Name("last_load_N_per_m", "W at the last point", "N/m", per_depth=True),
    Name("last_min_film_m", "minimum film at the last point", "m"),
    Name("nearest_mode_per_s", "mode nearest the imaginary axis", "1/s"),
    Name("nearest_impedance_pole_per_s", "impedance pole nearest the imaginary axis", "1/s"),
    Name("modes_per_s", "modes (Re, Im)", "1/s"),
    Name("start_s", "start of the step, ramp or stop", "s"),
    Name("duration_s", "time simulated after the change", "s"),
    Name("ramp_time_s", "ramp time", "s"),
    Name("dwell_s", "time at rest", "s"),
    Name("hold_s", "time held after the restart", "s"),
    Name("period_s", "period", "s"),
    Name("phase_rad", "phase", "rad"),
    Name("linear_phase_rad", "phase of the linear prediction of the first harmonic", "rad"),
    Name("phase_difference_rad", "phase of H₁ against the linear prediction", "rad"),
)

#: Prefixes that qualify a name (``direct_storage_N_per_m2``): prefix → words put before its text.
PREFIXES: dict[str, str] = {
    "fitted_": "fitted",
    "direct_": "direct",
    "model_": "model",
    "published_": "published",
}


def name(key: str) -> Name:
    """The :class:`Name` of ``key``, also a prefixed one (``direct_storage_N_per_m2``).

    A ``KeyError`` names the missing key (a defect, not user input).
    """
    if key in NAMES:
        return NAMES[key]
    if key in RECORD_NAMES:
        return RECORD_NAMES[key]
    for prefix, words in PREFIXES.items():
        if key.startswith(prefix) and key[len(prefix):] in NAMES:
            base = NAMES[key[len(prefix):]]
            return Name(key, f"{words} {base.text}", base.unit, base.per_depth)
    found = _sweep_name(key)
    if found is not None:
        return found
    raise KeyError(f"{key!r} is not in porolube.io.names.NAMES")


def error_name(key: str) -> Name:
    """The Name of ``key``'s relative error estimate (``h_o_m_rel_error``)."""
    return name(error_column(key))


def label(key: str) -> str:
    """The label of ``key`` (see :attr:`Name.label`)."""
    return name(key).label


def columns(*keys: str) -> list[str]:
    """The CSV header for ``keys``, each checked against the table."""
    return [name(k).key for k in keys]


#: Compliance columns a creep CSV may have, and the stiffness suffix each implies.
COMPLIANCE_UNITS: dict[str, str] = {
    "compliance_m2_per_N": "N_per_m2",  # per unit depth (porolube run)
    "compliance_m_per_N": "N_per_m",  # a specimen or a lumped element
    "compliance_1_per_Pa": "Pa",  # a material compliance
}


def stiffness_suffix(compliance_column: str) -> str:
    """Unit suffix of stiffnesses fitted to data in ``compliance_column``.

    >>> stiffness_suffix("compliance_m2_per_N")
    'N_per_m2'
    """
    try:
        return COMPLIANCE_UNITS[compliance_column]
    except KeyError:
        raise KeyError(f"{compliance_column!r} is not one of {sorted(COMPLIANCE_UNITS)}") from None


#: Viscosity (and damping) suffix of each compliance column: η and B are stiffness × s.
VISCOSITY_UNITS: dict[str, str] = {
    "compliance_m2_per_N": "Ns_per_m2",
    "compliance_m_per_N": "Ns_per_m",
    "compliance_1_per_Pa": "Pa_s",
}


def fit_keys(compliance_column: str) -> dict[str, str]:
    """The keys of a fit of data in ``compliance_column``, each checked against the table.

    Returns
    -------
    dict — ``stiffness`` (K_f_…), ``compliance`` (C0_…), ``viscosity`` (eta_…),
    ``storage``, ``loss``, ``damping``, ``static_stiffness``, ``data`` (the column),
    ``model`` (model_<column>), and the bare suffixes ``stiffness_suffix``,
    ``compliance_suffix``, ``viscosity_suffix``.

    >>> fit_keys("compliance_m_per_N")["stiffness"]
    'K_f_N_per_m'
    """
    s = stiffness_suffix(compliance_column)
    c = compliance_column.removeprefix("compliance_")
    v = VISCOSITY_UNITS[compliance_column]
    keys = {"stiffness": f"K_f_{s}", "compliance": f"C0_{c}", "viscosity": f"eta_{v}", "storage": f"storage_{s}",
            "loss": f"loss_{s}", "damping": f"damping_{v}", "static_stiffness": f"static_stiffness_{s}",
            "data": compliance_column, "model": f"model_{compliance_column}"}
    for key in keys.values():
        name(key)
    return {**keys, "stiffness_suffix": s, "compliance_suffix": c, "viscosity_suffix": v}


# --------------------------------------------------------------------------- sweep tables (porolube sweep)

#: Columns of a sweep table (``porolube sweep``) that are not quantities of one run
#: (``status`` and ``spectra_route`` are :data:`RECORD_NAMES`'; a sweep's status may also be
#: "error", a case that raised, or "pending", one not computed yet).
SWEEP_NAMES: dict[str, Name] = _table(
    Name("case_index", "case number in the sweep (from 0)"),
    Name("case_hash", "case hash (SHA-256 of the resolved case)"),
    Name("folder", "the case's folder, relative to the sweep's"),
    Name("failed_step", "the step that failed"),
    Name("failure_message", "what failed and why, in one line"),
    Name("diagnostics", "the failure's diagnostics (JSON)"),
    Name("wall_time_s", "wall time of the case", "s"),
    Name("peak_loss_factor", "largest loss factor K″/K′ over ω"),
    Name("peak_loss_factor_frequency_hz", "frequency of the largest loss factor", "Hz"),
)

#: Unit suffix of a case-key column (``pad.permeability_m2``) → the unit as a label shows it;
#: and the case-file unit label (:mod:`porolube.io.units`) → that suffix.
CASE_KEY_SUFFIXES: dict[str, tuple[str, str]] = {
    "m": ("m", "m"),
    "m^2": ("m2", "m²"),
    "Pa": ("Pa", "Pa"),
    "Pa*s": ("Pa_s", "Pa·s"),
    "N/m": ("N_per_m", "N/m"),
    "m/s": ("m_per_s", "m/s"),
    "s": ("s", "s"),
    "Hz": ("Hz", "Hz"),
}

_AT_FREQUENCY = re.compile(r"^(?P<base>.+)_at_(?P<f>[0-9][0-9.]*(?:e[+-]?[0-9]+)?)Hz$")


def frequency_text(frequency_hz: float) -> str:
    """A frequency as column names write it: the shortest decimal, no exponent, no trailing zeros.

    >>> frequency_text(0.5), frequency_text(1.0), frequency_text(2e-3)
    ('0.5', '1', '0.002')
    """
    import numpy as np

    return np.format_float_positional(float(frequency_hz), trim="-")


def at_frequency(key: str, frequency_hz: float) -> str:
    """The column of ``key`` at one frequency: ``at_frequency("storage_N_per_m2", 1) == "storage_N_per_m2_at_1Hz"``."""
    return f"{name(key).key}_at_{frequency_text(frequency_hz)}Hz"


def case_key_column(key: str, unit_label: str) -> str:
    """The column of a swept case key: ``case_key_column("pad.permeability", "m^2") == "pad.permeability_m2"``.

    ``unit_label`` is the SI unit as case files write it ("" for a pure number or a word).
    """
    if not unit_label:
        return key
    return f"{key}_{CASE_KEY_SUFFIXES[unit_label][0]}"


#: Suffix of an error-estimate column: the relative error estimate of the column it follows.
ERROR_SUFFIX = "_rel_error"


def error_column(key: str) -> str:
    """The column of ``key``'s relative error estimate: ``error_column("h_o_m") == "h_o_m_rel_error"``."""
    return key + ERROR_SUFFIX


def _sweep_name(key: str) -> Name | None:
    """A sweep-table name: the table above, a column at a frequency, a case-key column, or the
    relative error estimate of one of them."""
    if key.endswith(ERROR_SUFFIX):
        base = _sweep_name(key[: -len(ERROR_SUFFIX)])
        if base is None:
            try:
                base = name(key[: -len(ERROR_SUFFIX)])
            except KeyError:
                return None
        return Name(key, f"{base.text}: relative error estimate")
    if key in SWEEP_NAMES:
        return SWEEP_NAMES[key]
    match = _AT_FREQUENCY.match(key)
    if match:
        try:
            base = name(match.group("base"))
        except KeyError:
            return None
        return Name(key, f"{base.text} at {match.group('f')} Hz", base.unit, base.per_depth)
    if "." in key and re.match(r"^[a-z_]+\.", key):
        for label_, (suffix, shown) in sorted(CASE_KEY_SUFFIXES.items(), key=lambda kv: -len(kv[1][0])):
            if key.endswith("_" + suffix):
                return Name(key, key[: -len(suffix) - 1], shown, per_depth=label_ == "N/m")
        return Name(key, key)
    return None


#: A plane pad's per-depth key suffixes and a finite pad's totals (docs/finite-width.md), the first match applying
TOTAL_SUFFIXES = (("_N_per_m2", "_N_per_m"), ("_Ns_per_m2", "_Ns_per_m"), ("_m2_per_N", "_m_per_N"),
                  ("_m2_per_s", "_m3_per_s"), ("_N_per_m", "_N"))


def total_key(key: str) -> str:
    """A per-depth key's name for a finite pad's total: ``load_N_per_m`` → ``load_N``,
    ``storage_N_per_m2`` → ``storage_N_per_m``, ``leakage_m2_per_s`` → ``leakage_m3_per_s``."""
    for old, new in TOTAL_SUFFIXES:
        if key.endswith(old):
            return key[: -len(old)] + new
    return key


def total_keys(record):
    """A record (dicts and lists, recursively) with every key renamed by :func:`total_key`."""
    if isinstance(record, dict):
        return {total_key(k): total_keys(v) for k, v in record.items()}
    if isinstance(record, list):
        return [total_keys(v) for v in record]
    return record
