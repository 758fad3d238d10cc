"""Error estimates of a finite-width run's headline numbers (docs/theory.md, "Error estimates"; docs/finite-width.md).

The plane runs' two-level estimate (:mod:`porolube.analysis.accuracy`) on the finite pad's own
mesh family: the same solves on a companion with every cell twice as large (half the Q2
cells along x and across the width, and through a porous pad's depth), and the run's error

    e ≈ F_s |Q − Q_c| / (ρ − 1),   ρ = 2^p,  F_s = 1.25,

with p the order each number is measured to converge at (docs/validation.md, "Finite-width
rigid slider"): 4 for h_o, K and B (functionals of the Q2 film), 3 for the peak pressure
(sampled from the Q2 field: 2.9 measured), 2 for the flows (edge reactions: 2.1–2.3 measured).  The estimates go into ``result.json["accuracy"]`` under the
same keys as the numbers (``steady.h_o_m``, ``linear.stiffness_N_per_m``, …).

References
----------
P. J. Roache, J. Fluids Eng. 116 (1994) 405–413 (F_s); docs/theory.md, "Error estimates".
"""
from __future__ import annotations

import time

import numpy as np

from porolube.analysis.accuracy import SAFETY, AccuracyReport
from porolube.analysis.estimate_parts import relative

__all__ = ["width_estimate", "KEYS", "FLEXIBLE_KEYS"]

#: What a finite flexible pad's creep test adds to the estimates (mesh part only: the creep's settled
#: compliance equals the steady branch's secant to 1e-8, so its time error is negligible there;
#: docs/validation.md, "Finite-width flexible pad")
CREEP_KEYS = ("creep.final_compliance_m_per_N", "spectra.storage_N_per_m", "spectra.loss_N_per_m")

#: The headline numbers estimated: (result.json key, record, attribute, order under cell halving).
KEYS = (("steady.h_o_m", "steady", "h_o", 4), ("steady.min_film_m", "steady", "min_film", 4),
        ("steady.max_pressure_Pa", "steady", "max_pressure", 3),
        ("steady.side_flow_m3_per_s", "steady", "side_flow", 2), ("steady.leakage_m3_per_s", "steady", "leakage", 2),
        ("linear.stiffness_N_per_m", "linear", "stiffness", 4), ("linear.damping_Ns_per_m", "linear", "damping", 4))
#: A flexible finite pad's: its glued outlet edge under the film's load is a singular corner, and the
#: cells there do not halve with the rest (the wall cells are fixed fractions of L), so no clean
#: order is seen; p = 2 for every number overestimates the error against a finer mesh about 5×
#: (docs/validation.md, "Finite-width flexible pad").
FLEXIBLE_ORDER = 2
FLEXIBLE_KEYS = tuple((key, block, attr, FLEXIBLE_ORDER) for key, block, attr, _ in KEYS) + (
    ("steady.max_deflection_m", "steady", "max_deflection", FLEXIBLE_ORDER),)


def width_estimate(result) -> AccuracyReport:
    """The accuracy report of a finite-width run (a RunResult with a FiniteRigidModel) from its coarser companion."""
    from porolube.coupled.rigid_width import (finite_rigid_bearing_from_case, solve_width_steady, width_linear)

    model = result.model
    b = model.bearing
    xs, zs = (int(np.unique(b.mesh.mesh.p[i]).size - 1) for i in (0, 1))
    flexible = getattr(model, "kind", "rigid") == "flexible"
    ny = b.pad.cells_y if flexible else getattr(b.pad, "cells_y", None)
    t0 = time.perf_counter()
    n = model.case.numerics
    coarse_cells = dict(nx=max(2, xs // 2), nz=max(2, zs // 2), ny=None if ny is None else max(1, ny // 2))
    if flexible:
        from porolube.coupled.flexible_width import (finite_flexible_bearing_from_case, flexible_width_linear,
                                                     solve_flexible_width_steady)

        coarse = finite_flexible_bearing_from_case(model.case, **coarse_cells)
        c_steady = solve_flexible_width_steady(coarse, result.steady.load, tol=n.newton_tol, max_iter=n.max_newton)
        c_linear = flexible_width_linear(coarse, c_steady)
    else:
        coarse = finite_rigid_bearing_from_case(model.case, **coarse_cells)
        c_steady = solve_width_steady(coarse, result.steady.load, tol=n.newton_tol, max_iter=n.max_newton)
        c_linear = width_linear(coarse, c_steady)
    c_creep = None
    if flexible and result.creep is not None and result.creep.success:
        from porolube.coupled.flexible_width_creep import flexible_width_creep

        c_creep = flexible_width_creep(coarse, c_steady, result.creep.delta_W, t_start=n.t_start,
                                       t_end=float(result.creep.t[-1]) * 10.0, time_tol=n.time_tolerance("flexible"),
                                       newton_tol=n.newton_tol, max_newton=n.max_newton)
    c_impedance = None
    harmonic = getattr(result, "harmonic", None)
    if flexible and harmonic is not None:
        from porolube.coupled.flexible_width import flexible_width_linearise

        c_impedance = flexible_width_linearise(coarse, c_steady).impedance(1j * harmonic.direct.omega)
    seconds = time.perf_counter() - t0
    records = {"steady": (result.steady, c_steady), "linear": (result.linear, c_linear)}
    parts = {}
    for key, block, attr, order in (FLEXIBLE_KEYS if flexible else KEYS):
        ours, theirs = (getattr(r, attr) for r in records[block])
        if key == "steady.leakage_m3_per_s" and getattr(b.pad, "dtn", None) is None:
            continue
        parts[key] = {"mesh": SAFETY / (2.0**order - 1.0) * relative(ours, theirs)}
    if c_creep is not None and c_creep.success:
        parts |= _creep_parts(result, c_creep)
    if c_impedance is not None:
        parts |= _impedance_parts(result, c_impedance)
    estimates = {k: v["mesh"] for k, v in parts.items()}
    cells = {"kind": "finite width: Q2 film" + (", Hex2 pad" if b.pad is not None else ""), "nx": xs, "nz": zs,
             "film_nodes": int(b.mesh.basis.N)}
    if ny is not None:
        cells["ny"] = ny
    return AccuracyReport(
        estimates=estimates, components=parts, mesh=cells,
        companion={"level": -1.0, "seconds": seconds, "nx": max(2, xs // 2), "nz": max(2, zs // 2)},
        method=(f"two-level: the same solves with every cell twice as large, {SAFETY:g} |Q - Q_c| / (rho - 1) with "
                + (f"rho = 2^p: p = {FLEXIBLE_ORDER} for every number of a flexible pad (conservative, docs/validation.md)" if flexible else
                   "rho = 2^p: p = 4 for h_o, K and B, 3 for the peak pressure, 2 for the flows (measured, "
                   "docs/validation.md)")),
        headline=tuple(estimates),
        remedy="refine the mesh (numerics.nx, numerics.ny) to lower them; --accuracy is not available for a "
               "finite-width pad yet (docs/finite-width.md)")


def _creep_parts(result, c_creep) -> dict:
    """The creep's settled compliance and the fitted spectra, from the companion's creep (fitted the same
    way, tabulated at the same ω; storage and loss relative to |K*|), order 2 as the pad's other numbers."""
    from porolube.rheology.fitting import fit_chain
    from porolube.rheology.spectrum import spectra as tabulate

    factor = SAFETY / (2.0**FLEXIBLE_ORDER - 1.0)
    parts = {CREEP_KEYS[0]: {"mesh": factor * relative(result.creep.C[-1], c_creep.C[-1])}}
    sp = result.spectra
    if sp is not None and result.fit is not None and result.fit.success:
        fit = fit_chain(c_creep.t, c_creep.C, "auto", units="m/N")
        if fit.success:
            other = tabulate(fit.chain, sp.omega)
            k = np.abs(np.asarray(sp.storage) + 1j * np.asarray(sp.loss))
            for key, ours, theirs in ((CREEP_KEYS[1], sp.storage, other.storage), (CREEP_KEYS[2], sp.loss, other.loss)):
                parts[key] = {"mesh": factor * relative(np.asarray(ours), np.asarray(theirs), scale=k)}
    return parts


def _impedance_parts(result, c_impedance: np.ndarray) -> dict:
    """The direct K*(ω)'s storage and loss from the companion's at the same ω (relative to |K*|, order 2),
    and the reported spectra's where they are the direct ones."""
    from porolube.analysis.results import ROUTE_DIRECT

    factor = SAFETY / (2.0**FLEXIBLE_ORDER - 1.0)
    k = np.asarray(result.harmonic.direct.impedance)
    parts = {}
    for part, take in (("storage", np.real), ("loss", np.imag)):
        est = {"mesh": factor * relative(take(k), take(c_impedance), scale=np.abs(k))}
        parts[f"harmonic.direct.{part}_N_per_m"] = est
        if result.spectra_route == ROUTE_DIRECT:
            parts[f"spectra.{part}_N_per_m"] = est
    return parts
