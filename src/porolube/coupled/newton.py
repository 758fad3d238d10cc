"""Damped Newton for the load-controlled bearing systems, rigid and flexible pads alike (docs/theory.md, "Steady state").

The unknowns are the interior film pressures and the slider height h_o, scaled by
:class:`porolube.coupled.bearing.Scales`; the equations are the film's mass balances and
the load balance.  Each kind of bearing supplies ``evaluate(P, h_o)``, returning a
:class:`NewtonSystem`: its scaled residual ``F``, the film thickness ``h`` it implies, and
``newton_step()`` = −J⁻¹F in scaled unknowns (a sparse bordered LU for an impermeable
rigid pad, a dense LU of the condensed system otherwise).  :func:`newton_solve` is the one
line-search loop both use.

References
----------
docs/theory.md, "Steady state"; J. Nocedal and S. J. Wright, Numerical Optimization (2006), §3.1 (backtracking).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol

import numpy as np
import scipy.linalg as la

from porolube.coupled.bearing import Scales
from porolube.errors import UserInputError

#: A Newton update this small (in scaled unknowns, O(1)) with ‖F‖∞ within FLOOR_FACTOR of the
#: tolerance is taken as convergence to the round-off floor (the system is ill-conditioned near a fold).
STAGNATION_STEP = 1e-11
FLOOR_FACTOR = 100.0


class NewtonSystem(Protocol):
    """A bearing system evaluated at one (P, h_o): what :func:`newton_solve` needs of it."""

    F: np.ndarray  #: scaled residual [R/q_s; (vᵀP − W)/W] (dimensionless)
    h: np.ndarray  #: nodal film thickness (m)

    def newton_step(self) -> np.ndarray:
        """−J⁻¹F in the scaled unknowns [P/P_s; h_o/h_s]; raises LinAlgError if J is singular."""


@dataclass(frozen=True)
class NewtonReport:
    """Counters of one Newton solve.

    Attributes
    ----------
    success : bool
    message : str
    iterations : int
    factorizations : int — LU factorisations
    residual_history : tuple of float — ‖F‖∞ after each iteration (dimensionless)
    """

    success: bool
    message: str
    iterations: int
    factorizations: int
    residual_history: tuple[float, ...]


def newton_solve(
    evaluate: Callable[[np.ndarray, float], NewtonSystem],
    P_int: np.ndarray,
    h_o: float,
    scales: Scales,
    *,
    tol: float,
    max_iter: int,
) -> tuple[np.ndarray, float, NewtonSystem, NewtonReport]:
    """Damped Newton on the scaled system with a backtracking line search on ‖F‖₂.

    A trial point where the film would close (h ≤ 0), or whose residual is not finite, is
    a failed trial and the step is halved, so the iterates keep h > 0; h_o never moves by
    more than half of itself in one step.

    Parameters
    ----------
    evaluate : callable — ``evaluate(P_int (Pa), h_o (m)) -> NewtonSystem``; may raise
        UserInputError where the film kernels refuse the state (h ≤ 0)
    P_int : ndarray — start interior pressures (Pa)
    h_o : float — start slider height (m)
    scales : Scales — the scales of the unknowns
    tol : float — convergence on ‖F‖∞ (dimensionless)
    max_iter : int — iteration limit

    Returns
    -------
    (P_int (Pa), h_o (m), the system at the last iterate, NewtonReport); ``success`` False
    (with the reason) when it did not converge — the caller decides what to do.

    References
    ----------
    docs/theory.md, "Steady state".
    """

    def safe(P, h):
        try:
            s = evaluate(P, h)
        except UserInputError:
            return None
        if not np.all(np.isfinite(s.F)):
            return None
        return s

    sys0 = safe(P_int, h_o)
    if sys0 is None or np.min(sys0.h) <= 0:
        return P_int, h_o, sys0, NewtonReport(False, "the film is closed at the start point", 0, 0, ())
    history = [float(np.max(np.abs(sys0.F)))]
    n_lu = 0
    s = sys0
    for it in range(1, max_iter + 1):
        if history[-1] <= tol:
            return P_int, h_o, s, NewtonReport(True, f"converged in {it - 1} Newton iterations", it - 1, n_lu,
                                                tuple(history))
        try:
            dz = s.newton_step()
        except (la.LinAlgError, ValueError, RuntimeError):
            return P_int, h_o, s, NewtonReport(False, "singular Jacobian", it, n_lu, tuple(history))
        n_lu += 1
        if not np.all(np.isfinite(dz)):
            return P_int, h_o, s, NewtonReport(False, "singular Jacobian", it, n_lu, tuple(history))
        dP, dh = dz[:-1] * scales.pressure, dz[-1] * scales.height
        if np.max(np.abs(dz)) <= STAGNATION_STEP and history[-1] <= FLOOR_FACTOR * tol:
            # near a fold the system is ill-conditioned and ‖F‖ stalls at its round-off floor
            return P_int + dP, h_o + dh, s, NewtonReport(
                True, f"converged to the round-off floor ‖F‖∞ = {history[-1]:.1e} in {it - 1} iterations",
                it - 1, n_lu, tuple(history))
        norm = float(np.linalg.norm(s.F))
        lam = 1.0
        # never move h_o by more than half of itself in one step (the film is thin)
        if abs(dh) > 0.5 * h_o:
            lam = 0.5 * h_o / abs(dh)
        accepted = None
        for _ in range(40):
            trial = safe(P_int + lam * dP, h_o + lam * dh)
            if trial is not None and np.min(trial.h) > 0:
                if np.linalg.norm(trial.F) <= (1.0 - 1e-4 * lam) * norm or np.max(np.abs(trial.F)) <= tol:
                    accepted = trial
                    break
            lam *= 0.5
        if accepted is None:
            if history[-1] <= FLOOR_FACTOR * tol:
                return P_int, h_o, s, NewtonReport(
                    True, f"converged to the round-off floor ‖F‖∞ = {history[-1]:.1e} in {it - 1} iterations",
                    it - 1, n_lu, tuple(history))
            return P_int, h_o, s, NewtonReport(False, "the line search found no descent", it, n_lu, tuple(history))
        P_int, h_o, s = P_int + lam * dP, h_o + lam * dh, accepted
        history.append(float(np.max(np.abs(s.F))))
    if history[-1] <= tol:
        return P_int, h_o, s, NewtonReport(True, f"converged in {max_iter} Newton iterations", max_iter, n_lu,
                                            tuple(history))
    return P_int, h_o, s, NewtonReport(False, f"no convergence in {max_iter} iterations", max_iter, n_lu,
                                        tuple(history))
