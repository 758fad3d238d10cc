"""Steady state of a flexible-pad bearing: Newton, then continuation where Newton alone fails (docs/theory.md, "Steady state").

The condensed film–pad system of :mod:`porolube.coupled.flexible` is solved by the damped
Newton of :mod:`porolube.coupled.newton`: first directly from the rigid pad's solution
with the same k; then, if that fails, by continuation in the pad compliance (the pad's
response scaled by s from 0 to 1, with step halving); and finally by pseudo-arclength
continuation in W from a light load (:func:`porolube.coupled.continuation.load_curve`),
which either reaches W or shows that the branch from light loads cannot: the load
capacity, or a film that closes.

References
----------
docs/theory.md, "Steady state", "Coupled flexible pad".
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from porolube.coupled.bearing import bearing_scales
from porolube.coupled.continuation import load_curve
from porolube.coupled.flexible import CoupledSystem, FlexibleBearing, coupled_system, rigid_start
from porolube.coupled.newton import newton_solve
from porolube.coupled.records import SteadyResult
from porolube.errors import NoSteadyStateError, UserInputError
from porolube.film.reynolds import face_flux, film_load, load_centre, shear_force, sub_ambient
from porolube.pad.records import PadState

#: Newton iterations allowed per compliance-continuation step before the step is halved
CONTINUATION_ITERATIONS = 12


# --------------------------------------------------------------------------- steady state


@dataclass(frozen=True, eq=False, kw_only=True)
class FlexibleSteadyResult(SteadyResult):
    """A steady operating state of a flexible-pad bearing (docs/theory.md, "Steady state").

    Attributes
    ----------
    (those of :class:`porolube.coupled.records.SteadyResult`; ``iterations`` and
    ``lu_factorizations`` count all stages, ``residual_history`` is the final stage's, and
    ``pore_pressure`` is on the pad mesh vertices, None for a dry or impermeable pad), and:
    strategy : str — "direct", "compliance continuation" or "load continuation"
    u_y : ndarray — surface displacement (m), compression negative
    leak : ndarray — nodal flow from the film into the pad (m²/s)
    pad_state : PadState — the relaxed, steady pad (displacement, pore pressure, zero history)
    """

    strategy: str
    u_y: np.ndarray
    leak: np.ndarray
    pad_state: PadState = field(repr=False)

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json); those of every steady state plus the pad's."""
        return {
            **super().to_dict(),
            "strategy": self.strategy,
            "max_deflection_m": float(-self.u_y.min()) if self.u_y.size else 0.0,
        }


def solve_flexible_steady(
    bearing: FlexibleBearing,
    load: float,
    *,
    tol: float = 1e-10,
    max_iter: int = 50,
    initial: tuple[np.ndarray, float] | None = None,
) -> FlexibleSteadyResult:
    """Load-controlled steady state with the relaxed, steadily draining pad (docs/theory.md, "Steady state").

    Strategy: Newton from ``initial`` (default: the rigid solution with the same k); if
    that fails, continuation in the pad compliance s = 0 → 1 from the rigid solution; if
    that fails too, pseudo-arclength continuation in W from a light load
    (:func:`porolube.coupled.continuation.load_curve`), which either reaches W or shows
    that the branch from light loads cannot.

    Parameters
    ----------
    bearing : FlexibleBearing
    load : float — W (N/m), > 0
    tol : float — ‖F‖∞ of the scaled system (dimensionless)
    max_iter : int — Newton iterations per solve
    initial : (ndarray, float), optional — (interior P (Pa), h_o (m))

    Returns
    -------
    FlexibleSteadyResult

    Raises
    ------
    NoSteadyStateError — W exceeds the bearing's load capacity (the diagnostics give
        the capacity and h_o there), or the film closes before W is reached

    References
    ----------
    docs/theory.md, "Steady state".
    """
    if not (np.isfinite(load) and load > 0):
        raise UserInputError(f"operation.load must be positive (N/m), got {load!r}")
    op = bearing.pad.steady_operator()
    P0, h0 = initial if initial is not None else rigid_start(bearing, load)
    scales = bearing_scales(bearing, load, h0)
    iters, lus = 0, 0

    def solve_at(s: float, P, h, iterations=max_iter):
        ev = lambda P_, h_: coupled_system(bearing, op, P_, h_, load, scales, compliance=s)  # noqa: E731
        return newton_solve(ev, np.asarray(P, dtype=float), float(h), scales, tol=tol, max_iter=iterations)

    P, h, sys_, rep = solve_at(1.0, P0, h0)
    iters, lus = rep.iterations, rep.factorizations
    strategy = "direct"
    if not rep.success:
        strategy = "compliance continuation"
        P, h = rigid_start(bearing, load) if initial is not None else (P0, h0)
        s, ds = 0.0, 0.25
        ok = True
        while s < 1.0:
            s_try = min(1.0, s + ds)
            # a continuation step that needs many iterations is better halved
            P2, h2, sys2, rep = solve_at(s_try, P, h, min(max_iter, CONTINUATION_ITERATIONS))
            iters, lus = iters + rep.iterations, lus + rep.factorizations
            if rep.success:
                s, P, h, sys_ = s_try, P2, h2, sys2
                ds = min(2.0 * ds, 0.5)
            else:
                ds *= 0.5
                if ds < 1e-3:
                    ok = False
                    break
        if not ok:
            curve = load_curve(bearing, load, stop_at_load=True, tol=tol, max_iter=max_iter)
            iters += curve.iterations
            lus += curve.factorizations
            if not curve.reached:
                raise NoSteadyStateError(curve.message, diagnostics=curve.diagnostics())
            strategy = "load continuation"
            P, h, sys_, rep = solve_at(1.0, curve.P_at_load, curve.h_o_at_load)
            iters, lus = iters + rep.iterations, lus + rep.factorizations
            if not rep.success:
                raise NoSteadyStateError(f"steady state: Newton failed at W after continuation ({rep.message})",
                                         diagnostics={"residual_history": list(rep.residual_history)})
    return _steady_result(bearing, op, P, h, sys_, iters, lus, rep, strategy)


def _steady_result(bearing, op, P_int, h_o, s: CoupledSystem, iters, lus, rep, strategy) -> FlexibleSteadyResult:
    grid, film = bearing.grid, bearing.film
    P, h = s.P, s.h
    q = face_flux(P, h, grid, film)
    sub = sub_ambient(P, grid.x)
    state, _ = bearing.pad.steady_state(P)
    saturated = bearing.pad.material.saturated
    return FlexibleSteadyResult(
        success=True,
        message=f"{strategy}: converged ({iters} Newton iterations in all)",
        iterations=iters,
        lu_factorizations=lus,
        residual_history=rep.residual_history,
        strategy=strategy,
        load=film_load(P, grid),
        h_o=float(h_o),
        x=grid.x,
        P=P,
        h=h,
        u_y=s.u_y,
        leak=s.leak,
        load_centre=load_centre(P, grid),
        min_film=float(h.min()),
        inlet_flow=float(q[0]),
        outlet_flow=float(q[-1]),
        leakage=float(np.sum(s.leak[1:-1])),
        friction=shear_force(P, h, grid, film),
        min_pressure=sub.min_pressure,
        subambient_length=sub.length,
        pad_state=state,
        pore_pressure=np.asarray(state.p) if saturated and bearing.permeability > 0 else None,
    )
