"""Does the case's film mesh resolve its load?  Checked before a run solves anything.

At a heavy load the outlet pressure peak sharpens (it sits at L (1 − h_o/m)); a film mesh
that does not resolve it gives a silently wrong h_o (nx = 80 uniform: −87 % at h_o/m =
0.003).  :func:`film_mesh_problem` solves the impermeable plane slider on the case's own
film nodes at W and W + ΔW (a few tridiagonal Newton solves, milliseconds) and requires
h_o within :data:`porolube.io.ranges.MAX_FILM_ERROR` of its closed form.

Reading a case runs no solver (:mod:`porolube.io.ranges` holds the checks that are closed
forms); this one needs the film solve, so it runs where a run starts:
:func:`porolube.analysis.run.run`, and the commands before they make an output folder.
The measurements behind the limit are in docs/case-files.md.
"""
from __future__ import annotations

import math
from typing import Any

from porolube.errors import UserInputError
from porolube.io.ranges import MAX_FILM_ERROR, Problem, film_nodes, mean_load, plane_slider_film

__all__ = ["film_mesh_problem", "plane_slider_error", "check_film_mesh"]


def plane_slider_error(case: Any, x: Any, load: float) -> float:
    """Relative h_o error of the impermeable plane slider on film nodes ``x`` (m) at ``load`` (N/m),
    against its closed form; ``inf`` if Newton does not converge."""
    from porolube.coupled.rigid import RigidBearing
    from porolube.coupled.steady import solve_steady
    from porolube.errors import NoSteadyStateError
    from porolube.film.reynolds import FilmProperties, film_grid

    g = case.geometry
    film = FilmProperties(viscosity=case.lubricant.viscosity, speed=case.operation.speed, slip_length=0.0)
    bearing = RigidBearing(grid=film_grid(x), film=film, tilt=g.tilt, length=g.length)
    try:
        h_o = solve_steady(bearing, load, tol=1e-10, max_iter=50).h_o
    except NoSteadyStateError:
        return math.inf
    return h_o / plane_slider_film(case, load) - 1.0


def film_mesh_problem(case: Any) -> Problem | None:
    """None if the case's film mesh resolves W and W + ΔW, else the :class:`Problem` naming the key.

    The key is ``operation.load``, or the mesh key (``numerics.first_dx`` or ``numerics.nx``)
    when the load is the default and the mesh was changed.
    """
    W = mean_load(case)  # a finite pad's W/B
    heavy = W * (1.0 + case.perturbation.load_fraction)
    x = film_nodes(case)
    for load, which in ((heavy, "W + ΔW"), (W, "W")):
        error = plane_slider_error(case, x, load)
        if abs(error) <= MAX_FILM_ERROR:
            continue
        shown = "does not converge" if math.isinf(error) else f"errs by {100 * abs(error):.2g} % in h_o"
        num = case.numerics
        mesh_changed = num.first_dx is not None or num.nx != type(num).model_fields["nx"].default
        load_default = W == type(case.operation).model_fields["load"].default
        key = ("numerics.first_dx" if num.first_dx is not None else "numerics.nx") if (
            mesh_changed and load_default) else "operation.load"
        got = f"{num.first_dx:g} m" if key == "numerics.first_dx" else (
            f"{num.nx}" if key == "numerics.nx" else f"{W:g} N/m")
        return Problem(key, f"the film mesh does not resolve the load: the impermeable plane slider on it "
                            f"{shown} at {which} = {load:.4g} N/m (at most {100 * MAX_FILM_ERROR:g} %; refine "
                            f"numerics.nx or numerics.first_dx, or lower the load), got {got}")
    return None


def check_film_mesh(case: Any) -> None:
    """Raise :class:`UserInputError` ("key: reason", one line) if the film mesh does not resolve the load."""
    problem = film_mesh_problem(case)
    if problem is not None:
        raise UserInputError(f"{problem.key}: {problem.reason}")
