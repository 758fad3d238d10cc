"""What the solvers can handle: the allowed ranges of case values and the checks across keys.

Every number here was measured by running the solvers at the edges; the measurements
and the reason for each limit are in ``docs/case-files.md``.  Most limits are
dimensionless groups, because that is what the physics needs: the film must stay thin
against the pad length, the pressure peak must be resolved by the film mesh, the pad's
strain must stay small, the creep test must outlast the slowest relaxation.

The checks are pure functions of a validated :class:`porolube.io.case.Case`; each
returns ``None`` or a :class:`Problem` naming one key.  :func:`first_problem` runs
them in order; :func:`inapplicable_settings` lists the settings that a configuration
ignores (the case reader warns about each one it was given).

References
----------
docs/theory.md, "Configurations", "Reference parameters", "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions", "Creep test";
docs/case-files.md (every range and why).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

__all__ = [
    "Problem",
    "first_problem",
    "inapplicable_settings",
    "film_nodes",
    "mean_load",
    "plane_slider_time",
    "plane_slider_film",
    "creep_end",
    "FLEXIBLE_T_END",
]

# --------------------------------------------------------------------------- limits (SI or ratios)

#: Film thinner than this fraction of L (Reynolds' equation, docs/theory.md, "Film: modified Reynolds equation").
THIN_FILM = 0.1
#: Pad height H as a fraction of L: thinner acts as the rigid pad, deeper is held by its glued walls.
MIN_PAD_HEIGHT_PER_LENGTH, MAX_PAD_HEIGHT_PER_LENGTH = 1e-4, 1.0
#: The tilt m = h_i (1 − 1/a) at least this fraction of L (the plane-slider start brackets h_o/m in e^±12).
MIN_TILT_PER_LENGTH = 1e-6
#: Largest relative h_o error of the impermeable plane slider on the case's film mesh, at W and
#: W + ΔW, against its closed form (the heavier the load, the sharper the outlet pressure peak);
#: checked before a run by :mod:`porolube.coupled.film_check`.
MAX_FILM_ERROR = 0.03
#: Smallest plane-slider h_o/m the closed-form start of the steady solver brackets (e^−12 = 6.1e-6, margin).
MIN_OUTLET_PER_TILT = 1e-5
#: Largest k/h_i²: the tangential Darcy velocity, O(k/h²) of the film's, is neglected (docs/theory.md, "Film: modified Reynolds equation").
MAX_PERMEABILITY_PER_FILM2 = 1e-2
#: Largest mean film pressure over the relaxed Young's modulus (small strain, docs/theory.md, "Pad equations and boundary conditions").
MAX_STRAIN = 0.2
#: The slowest Prony retardation time τ_i/(1 − Σw) at most this fraction of the creep's end
#: (a retarded exponential changes by < 1e-4 per decade, the creep's settling test, after ~92 τ).
MAX_RETARDATION_PER_T_END = 1e-2
#: The consolidation time μH²/(k M∞) at most this fraction of the creep's end (Terzaghi: the
#: per-decade change falls below 1e-4 after ~37 consolidation times).
MAX_CONSOLIDATION_PER_T_END = 2e-2
#: The first creep step at most this fraction of the plane slider's time constant B/K.
MAX_T_START_PER_TAU = 1e-3
#: Newton tolerance at most this fraction of ΔW/W (the creep displacement must stand above it).
MAX_NEWTON_TOL_PER_LOAD_FRACTION = 1e-5
#: Largest ratio of neighbouring cells on a graded mesh: along x the film's (the plane slider errs
#: by 2.4 % at 2.5 for nx ≥ 12, 3.3 % at 3), through y the pad's (≤ 0.4 % from uniform at 3, ny = 6).
MAX_GROWTH = {"x": 2.5, "y": 3.0}
#: Smallest first cell as a fraction of its span (the mesh finds its walls within 1e-9 of the span).
MIN_FIRST_CELL = 1e-8
#: Smallest corner cell of a corner mesh as a fraction of the pad length (its coordinates near x = L
#: keep ~7 significant digits at 1e-9 L; the default is 1e-7 L · 80/nx).
MIN_CORNER_CELL = 1e-9
#: Fewest cells along x and through y, per pad kind (h_o error ≤ 6 % at the reference point).
MIN_CELLS = {"rigid": (6, 1), "flexible": (12, 4)}
#: Most film cells of a porous rigid pad, whose condensed pad matrix is dense (nx + 1)².
MAX_NX_RIGID_POROUS = 2000
#: Most pad mesh vertices (nx + 1)(ny + 1): a porous rigid pad (sparse Darcy; 640 × 160 runs a
#: whole case in ~1 min, 200 000 vertices took 200–300 s for the steady state alone), a flexible
#: pad (sparse steady state, K, B and K*(ω); its creep test is capped lower, at
#: MAX_CREEP_VERTICES, by its dense modal basis: 160 × 48 peaked at 3.5 GB, creep 342 s).
MAX_VERTICES = {"rigid": 110_000, "flexible": 40_000}
#: Most pad mesh vertices of a flexible creep test (its modal basis is dense).
MAX_CREEP_VERTICES = 8_000
#: Pad width B as a fraction of L (a finite rigid pad): narrower, the film is a narrow-bearing film
#: whose 0.5 % accuracy the half-width mesh keeps down to here; wider, the plane model is within
#: 2 % (docs/finite-width.md) and the graded mesh across the width is no longer fine near the side edges.
MIN_WIDTH_PER_LENGTH, MAX_WIDTH_PER_LENGTH = 0.05, 100.0
#: End of a flexible creep test when numerics.t_end is unset (s); porolube.coupled.flexible_run uses it.
FLEXIBLE_T_END = 1e6


@dataclass(frozen=True)
class Problem:
    """A value outside what the solvers handle.

    Attributes
    ----------
    key : str — the dotted key to name, e.g. ``"operation.load"``
    reason : str — the rest of the one-line message (the allowed range and the value)
    """

    key: str
    reason: str


# --------------------------------------------------------------------------- derived quantities


def film_nodes(case: Any) -> Any:
    """The film's x nodes (m) the solver will build for ``case`` (the pad mesh's top vertices).

    A flexible pad is always graded toward the walls (``default_first_dx`` when
    numerics.first_dx is unset); a rigid pad is uniform unless first_dx is set.
    """
    import numpy as np

    from porolube.pad.mesh import graded_nodes

    L, num = case.geometry.length, case.numerics
    first = num.first_dx
    if case.pad.kind == "flexible" and num.mesh == "corner":
        from porolube.pad.corner_mesh import corner_spec, corner_top_nodes

        return corner_top_nodes(corner_spec(L, case.geometry.pad_height, num.nx, num.ny, wall_cell=first,
                                            corner_cell=num.corner_cell))
    if first is None and case.pad.kind == "flexible":
        from porolube.pad.mesh_defaults import default_first_dx

        first = default_first_dx(L, num.nx)
    if first is None:
        return np.linspace(0.0, L, num.nx + 1)
    return graded_nodes(0.0, L, num.nx, first, "both")


def mean_load(case: Any) -> float:
    """The load per unit depth (N/m): operation.load, or a finite pad's W/B (its mean over the width)."""
    width = getattr(case.geometry, "width", None)
    return case.operation.load if width is None else case.operation.load / width


def plane_slider_film(case: Any, load: float) -> float:
    """h_o (m) of the rigid impermeable plane slider at ``load`` (N/m), in closed form."""
    from porolube.film.closed_form import wedge_outlet_film

    g = case.geometry
    return wedge_outlet_film(load, g.tilt, g.length, case.lubricant.viscosity, case.operation.speed)


def plane_slider_time(case: Any) -> float:
    """Time constant τ = B/K (s) of the rigid impermeable plane slider at the case's load.

    B = 2LW/(mU) and K = −dW/dh_o (docs/theory.md, "Closed-form checks"): the rigid pads' creep time; flexible pads
    respond earlier still.
    """
    from porolube.film.closed_form import wedge_stiffness

    g, W = case.geometry, mean_load(case)
    h = plane_slider_film(case, W)
    damping = 2.0 * g.length * W / (g.tilt * case.operation.speed)
    return damping / wedge_stiffness(h, g.tilt, g.length, case.lubricant.viscosity, case.operation.speed)


def creep_end(case: Any) -> float | None:
    """The end of the creep test (s): numerics.t_end, or the flexible default; None for a rigid
    pad without t_end (it runs to 1e4 × its time constant)."""
    if case.numerics.t_end is not None:
        return float(case.numerics.t_end)
    return FLEXIBLE_T_END if case.pad.kind == "flexible" else None


def _relaxed_youngs_modulus(pad: Any) -> float:
    """E∞ (Pa) that carries the steady load: 3 G∞ for the incompressible saturated
    nonporous pad (only shear acts, docs/theory.md, "Configurations"), else 9 K∞ G∞ / (3 K∞ + G∞)."""
    G, K = pad.relaxed_shear_modulus, pad.relaxed_bulk_modulus
    if pad.saturated and pad.permeability == 0.0:
        return 3.0 * G
    return 9.0 * K * G / (3.0 * K + G)


def _constrained_modulus(pad: Any) -> float:
    """Relaxed constrained (oedometric) modulus K∞ + 4 G∞/3 (Pa) of the drained skeleton."""
    return pad.relaxed_bulk_modulus + 4.0 * pad.relaxed_shear_modulus / 3.0


# --------------------------------------------------------------------------- the checks


def _pad_depth(case: Any) -> Problem | None:
    if case.pad.kind == "rigid" and not case.pad.porous:
        return None  # the depth of a rigid impermeable pad plays no part
    L, height = case.geometry.length, case.geometry.pad_height
    low, high = MIN_PAD_HEIGHT_PER_LENGTH * L, MAX_PAD_HEIGHT_PER_LENGTH * L
    if not low <= height <= high:
        return Problem("geometry.pad_height", f"must be in [{MIN_PAD_HEIGHT_PER_LENGTH:g}, "
                                              f"{MAX_PAD_HEIGHT_PER_LENGTH:g}] × geometry.length = [{low:g}, "
                                              f"{high:g}] m (a thinner layer acts as the rigid pad; a deeper one is "
                                              f"carried by its glued walls and needs a mesh graded through y), got "
                                              f"{height:g} m")
    return None


def _mesh(case: Any) -> Problem | None:
    num, kind = case.numerics, case.pad.kind
    rigid_nonporous = kind == "rigid" and not case.pad.porous
    nx_min, ny_min = MIN_CELLS[kind]
    if num.nx < nx_min:
        return Problem("numerics.nx", f"must be ≥ {nx_min} for a {kind} pad (the h_o error reaches ~6 % there "
                                      f"and grows fast below: docs/case-files.md), got {num.nx}")
    if not rigid_nonporous and num.ny < ny_min:
        return Problem("numerics.ny", f"must be ≥ {ny_min} for a {kind} pad (the h_o error reaches ~6 % there "
                                      f"and grows fast below: docs/case-files.md), got {num.ny}")
    if kind == "rigid" and case.pad.porous and num.nx > MAX_NX_RIGID_POROUS:
        return Problem("numerics.nx", f"must be ≤ {MAX_NX_RIGID_POROUS} for a porous rigid pad (its condensed pad "
                                      f"matrix is dense, (nx + 1)² entries), got {num.nx}")
    corner = kind == "flexible" and num.mesh == "corner"
    vertices = (num.nx + 1) * (num.ny + 1)
    limit = MAX_VERTICES[kind]
    if not rigid_nonporous and vertices > limit:
        key = "numerics.nx" if num.nx / 80 >= num.ny / 24 else "numerics.ny"
        return Problem(key, f"the {kind} pad mesh would have (nx + 1)(ny + 1) = {vertices} vertices, more than "
                            f"{limit} (memory and time; nx = {num.nx}, ny = {num.ny})")
    if corner:
        return _corner_mesh(case)
    for axis, first, span, n, ends in (
        ("x", num.first_dx, case.geometry.length, num.nx, 2),
        ("y", num.first_dy, case.geometry.pad_height, num.ny, 1),
    ):
        if first is None:
            continue
        key = f"numerics.first_d{axis}"
        if axis == "y" and rigid_nonporous:
            # ignored (a warning says so), but the pad mesh is still built from it: only the floor
            if not first >= MIN_FIRST_CELL * span:
                return Problem(key, f"must be ≥ {MIN_FIRST_CELL:g} × geometry.pad_height = {MIN_FIRST_CELL * span:.3g} m "
                                    f"(it is ignored for a rigid nonporous pad, but must still be a cell size), got "
                                    f"{first:g} m")
            continue
        if not first <= span / n:
            return Problem(key, f"must be ≤ the uniform cell size {span / n:g} m, got {first:g} m")
        growth = MAX_GROWTH[axis]
        lowest = max(MIN_FIRST_CELL * span, _first_cell_at_growth(span / ends, n // ends, growth))
        if not first >= lowest:
            return Problem(key, f"must be ≥ {lowest:.3g} m for n{axis} = {n} (smaller first cells make neighbouring "
                                f"cells grow by more than {growth:g}×, or fall below {MIN_FIRST_CELL:g} of the "
                                f"span), got {first:g} m")
    return None


def _corner_mesh(case: Any) -> Problem | None:
    """A corner mesh's wall and corner cells (docs/theory.md, "Corner-refined pad mesh")."""
    from porolube.pad.corner_mesh import corner_spec, outer_growth

    num, g = case.numerics, case.geometry
    spec = corner_spec(g.length, g.pad_height, num.nx, num.ny, corner_cell=num.corner_cell)
    if num.first_dx is not None:
        span = g.length / num.nx
        if not num.first_dx <= span:
            return Problem("numerics.first_dx", f"must be ≤ the uniform cell size {span:g} m, got {num.first_dx:g} m")
        lowest = max(MIN_FIRST_CELL * g.length, _first_cell_at_growth(g.length / 2, (num.nx - spec.cells) // 2,
                                                                       MAX_GROWTH["x"]),
                     _first_cell_at_growth(g.pad_height, num.ny - spec.cells, MAX_GROWTH["y"]))
        if not num.first_dx >= lowest:
            return Problem("numerics.first_dx", f"must be ≥ {lowest:.3g} m for nx = {num.nx}, ny = {num.ny} (a corner "
                                                f"mesh's wall cell is also its top cell; smaller ones make neighbouring "
                                                f"cells grow by more than {MAX_GROWTH['x']:g}×), got {num.first_dx:g} m")
        spec = corner_spec(g.length, g.pad_height, num.nx, num.ny, wall_cell=num.first_dx,
                           corner_cell=num.corner_cell)
    if not spec.cells * spec.wall_cell <= min(g.length, g.pad_height) / 4.0 * (1 + 1e-9):
        return Problem("numerics.first_dx", f"gives a corner patch of {spec.cells} × {spec.wall_cell:g} m, more than a "
                                            f"quarter of the pad's smaller side, got {spec.wall_cell:g} m")
    try:
        gx, gy = outer_growth(spec)
    except ValueError as exc:
        return Problem("numerics.nx", f"no corner mesh of nx = {num.nx}, ny = {num.ny} fits this pad ({exc}); use more "
                                      f"cells or numerics.mesh = \"walls\", got {num.nx}")
    for axis, growth in (("x", gx), ("y", gy)):
        if growth > MAX_GROWTH[axis] * (1 + 1e-9):
            return Problem(f"numerics.n{axis}", f"too few cells for a corner mesh of this pad: neighbouring cells would "
                                                f"grow by {growth:.3g}× (at most {MAX_GROWTH[axis]:g}×); use more cells, a "
                                                f"larger numerics.first_dx or numerics.mesh = \"walls\", got "
                                                f"{getattr(num, 'n' + axis)}")
    if num.corner_cell is not None:
        low, high = MIN_CORNER_CELL * g.length, spec.wall_cell / 2.0
        if not low <= num.corner_cell <= high:
            return Problem("numerics.corner_cell", f"must be in [{low:.3g}, {high:.3g}] m ({MIN_CORNER_CELL:g} × "
                                                   f"geometry.length to half the wall cell), got {num.corner_cell:g} m")
    return None


def _first_cell_at_growth(span: float, n: int, ratio: float) -> float:
    """First cell f of n cells growing by ``ratio`` that fill ``span``: f (r^n − 1)/(r − 1) = span."""
    if n <= 1:
        return 0.0
    log_power = n * math.log(ratio)
    if log_power > 700.0:  # r^n overflows: f is far below any floor
        return 0.0
    return span * (ratio - 1.0) / math.expm1(log_power)


def _permeability(case: Any) -> Problem | None:
    k, h_i = case.pad.permeability, case.geometry.inlet_film
    if k > MAX_PERMEABILITY_PER_FILM2 * h_i**2:
        return Problem("pad.permeability", f"must be ≤ {MAX_PERMEABILITY_PER_FILM2:g} × geometry.inlet_film² = "
                                           f"{MAX_PERMEABILITY_PER_FILM2 * h_i**2:.3g} m^2 (the film model neglects "
                                           f"Darcy flow along the pad, O(k/h²)), got {k:g} m^2")
    return None


def _width(case: Any) -> Problem | None:
    B, L = case.geometry.width, case.geometry.length
    if B is None:
        return None
    if case.pad.kind == "flexible" and not case.pad.saturated:
        return Problem("geometry.width", f"a finite flexible pad is saturated in this version (a dry pad is not "
                                         f"available yet): leave pad.saturated out or geometry.width out, got {B:g} m")
    if not MIN_WIDTH_PER_LENGTH * L <= B <= MAX_WIDTH_PER_LENGTH * L:
        return Problem("geometry.width", f"must be in [{MIN_WIDTH_PER_LENGTH:g}, {MAX_WIDTH_PER_LENGTH:g}] × "
                                         f"geometry.length = [{MIN_WIDTH_PER_LENGTH * L:g}, {MAX_WIDTH_PER_LENGTH * L:g}] "
                                         f"m (what the film mesh across the width resolves; wider, use the plane model: "
                                         f"leave geometry.width out), got {B:g} m")
    return None


def _load_window(case: Any) -> Problem | None:
    from porolube.film.closed_form import wedge_load

    g, W = case.geometry, mean_load(case)
    mu, U, m, L = case.lubricant.viscosity, case.operation.speed, g.tilt, g.length
    mean = "" if g.width is None else f" (the mean load W/B of W = {case.operation.load:g} N)"
    # light load: the plane slider's inlet film h_o + m must stay thin against L
    thin = THIN_FILM * L - m
    lightest = wedge_load(thin, m, L, mu, U)
    if not W >= lightest:
        return Problem("operation.load", f"must be ≥ {lightest:.4g} N/m for this geometry, speed and viscosity "
                                         f"(a lighter load lifts the film above {THIN_FILM:g} × geometry.length: "
                                         f"not a thin film), got {W:g} N/m{mean}")
    # heavy load: h_o/m must stay where the solver's closed-form start brackets it (that the
    # case's film mesh resolves the outlet pressure peak is checked before a run solves, by
    # porolube.coupled.film_check: it takes a film solve, which reading a case never runs)
    heaviest = wedge_load(MIN_OUTLET_PER_TILT * m, m, L, mu, U) / (1.0 + case.perturbation.load_fraction)
    if not W <= heaviest:
        return Problem("operation.load", f"must be ≤ {heaviest:.4g} N/m for this geometry, speed and viscosity "
                                         f"(the plane slider's outlet film would fall below {MIN_OUTLET_PER_TILT:g} × "
                                         f"the tilt), got {W:g} N/m{mean}")
    return None


def _strain(case: Any) -> Problem | None:
    if case.pad.kind != "flexible":
        return None
    E = _relaxed_youngs_modulus(case.pad)
    pressure = case.operation.load * (1.0 + case.perturbation.load_fraction) / case.geometry.length
    if not pressure <= MAX_STRAIN * E:
        return Problem("pad.youngs_modulus", f"the relaxed modulus E∞ = {E:.3g} Pa is too soft for the load: the "
                                             f"mean film pressure (W + ΔW)/L = {pressure:.3g} Pa must be ≤ "
                                             f"{MAX_STRAIN:g} E∞ (small strain), got E0 = "
                                             f"{case.pad.youngs_modulus:g} Pa")
    return None


def _times(case: Any) -> Problem | None:
    num = case.numerics
    tau = plane_slider_time(case)
    if not num.t_start <= MAX_T_START_PER_TAU * tau:
        return Problem("numerics.t_start", f"must be ≤ {MAX_T_START_PER_TAU:g} × the plane slider's time constant "
                                           f"B/K = {MAX_T_START_PER_TAU * tau:.3g} s (a later first step misses the "
                                           f"start of the creep), got {num.t_start:g} s")
    end = creep_end(case)
    if case.pad.kind != "flexible" or end is None:
        return None
    # the creep must outlast every relaxation the steady state assumes complete: the slowest
    # retardation τ_i/(1 − Σw) of the skeleton (w = g, and k where the volume can change) and the
    # consolidation of a saturated porous pad, each against its own settling factor
    pad = case.pad
    weights = sum(t.g for t in pad.prony)
    if not (pad.saturated and not pad.porous):  # the incompressible pad relaxes in shear only
        weights = max(weights, sum(t.k for t in pad.prony))
    slowest = [(f"pad.prony[{i}].tau", term.tau / (1.0 - weights), MAX_RETARDATION_PER_T_END,
                "retardation time τ/(1 - Σw)") for i, term in enumerate(pad.prony)]
    if pad.saturated and pad.porous:
        consolidation = case.lubricant.viscosity * case.geometry.pad_height**2 / (
            pad.permeability * _constrained_modulus(pad))
        slowest.append(("pad.permeability", consolidation, MAX_CONSOLIDATION_PER_T_END,
                        "consolidation time μH²/(k M∞)"))
    if not slowest:
        return None
    key, longest, factor, what = max(slowest, key=lambda item: item[1] / item[2])
    needed = longest / factor
    if needed <= end:
        return None
    if num.t_end is not None:
        return Problem("numerics.t_end", f"must be ≥ {1 / factor:g} × the slowest {what} ({key}: {longest:.4g} s) "
                                         f"= {needed:.4g} s, or the creep cannot settle into the relaxed state the "
                                         f"steady state assumes, got {end:g} s")
    value = f"{pad.permeability:g} m^2" if key == "pad.permeability" else f"{case.pad.prony[int(key[10:-5])].tau:g} s"
    return Problem(key, f"gives a {what} of {longest:.4g} s: the creep would need {1 / factor:g} × that = "
                        f"{needed:.4g} s to settle, beyond its default end {end:g} s (set numerics.t_end ≥ "
                        f"{needed:.4g} s), got {value}")


def _newton(case: Any) -> Problem | None:
    Numerics = type(case.numerics)  # the section's own model (no import of io.case: it imports this)
    tol, f = case.numerics.newton_tol, case.perturbation.load_fraction
    if tol <= MAX_NEWTON_TOL_PER_LOAD_FRACTION * f:
        return None
    if tol == Numerics.model_fields["newton_tol"].default:
        return Problem("perturbation.load_fraction", f"must be ≥ {tol / MAX_NEWTON_TOL_PER_LOAD_FRACTION:g} = "
                                                     f"numerics.newton_tol / {MAX_NEWTON_TOL_PER_LOAD_FRACTION:g} (the "
                                                     f"creep displacement must stand above the Newton tolerance), "
                                                     f"got {f:g}")
    return Problem("numerics.newton_tol", f"must be ≤ {MAX_NEWTON_TOL_PER_LOAD_FRACTION:g} × "
                                          f"perturbation.load_fraction = {MAX_NEWTON_TOL_PER_LOAD_FRACTION * f:g} (the "
                                          f"creep displacement must stand above the Newton tolerance), got {tol:g}")


#: The cross-key checks, in the order they are tried (the first problem is reported).
CHECKS: tuple[Callable[[Any], Problem | None], ...] = (_width, _pad_depth, _mesh, _permeability, _load_window, _strain, _newton, _times)


def first_problem(case: Any) -> Problem | None:
    """The first cross-key problem of a case whose keys are each valid, or None."""
    for check in CHECKS:
        problem = check(case)
        if problem is not None:
            return problem
    return None


# --------------------------------------------------------------------------- settings that do not apply


def inapplicable_settings(case: Any) -> list[tuple[str, str]]:
    """Settings ``case`` holds away from their defaults that its configuration ignores.

    Returns
    -------
    list of (key, why) — e.g. ``("pad.youngs_modulus", "a rigid pad does not deform")``.
    A setting equal to its default is never listed (it changes nothing either way, and
    a case written by ``to_toml_text`` spells every default out).
    """
    # the sections' own models give the defaults (no import of io.case, which imports this module)
    Numerics, Output, Pad, Geometry = (type(case.numerics), type(case.output), type(case.pad), type(case.geometry))
    pad, num = case.pad, case.numerics
    out: list[tuple[str, str]] = []

    def differs(model: Any, section: type, field: str) -> bool:
        return getattr(model, field) != section.model_fields[field].default

    if pad.kind == "rigid":
        for field in ("youngs_modulus", "poisson_ratio", "prony"):
            if differs(pad, Pad, field):
                out.append((f"pad.{field}", "a rigid pad does not deform"))
        if not pad.saturated:
            out.append(("pad.saturated", "a rigid pad has no skeleton to be dry; a nonporous rigid pad is used"))
    if not pad.porous and differs(pad, Pad, "slip_coefficient"):
        out.append(("pad.slip_coefficient", "the Beavers-Joseph slip acts only on a porous pad (k > 0)"))
    if pad.kind == "rigid" and not pad.porous:
        if differs(case.geometry, Geometry, "pad_height"):
            out.append(("geometry.pad_height", "a rigid nonporous pad is not meshed through its depth"))
        for field in ("ny", "first_dy"):
            if differs(num, Numerics, field):
                out.append((f"numerics.{field}", "a rigid nonporous pad is not meshed through its depth"))
        # a finite pad writes its film (film.vtu) whatever the pad (docs/finite-width.md)
        if differs(case.output, Output, "vtu") and getattr(case.geometry, "width", None) is None:
            out.append(("output.vtu", "a rigid nonporous pad has no pad fields to write"))
    if pad.kind == "rigid":
        for field in ("mesh", "corner_cell"):
            if differs(num, Numerics, field):
                out.append((f"numerics.{field}", "a rigid pad's mesh has no corner patch (it does not deform)"))
    elif num.mesh == "corner":
        if differs(num, Numerics, "first_dy"):
            out.append(("numerics.first_dy", "a corner mesh's top cells are its wall cell, numerics.first_dx "
                                             "(numerics.mesh = \"walls\" takes first_dy)"))
    elif differs(num, Numerics, "corner_cell"):
        out.append(("numerics.corner_cell", "only a corner mesh has a corner cell (numerics.mesh = \"corner\")"))
    return out
