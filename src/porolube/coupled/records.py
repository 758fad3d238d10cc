"""The result records every kind of bearing shares: steady state, creep response, load curve.

A flexible pad's records extend these with what only it has (the deflected surface,
the pad state, per-step balances); the scalars written to ``result.json`` come from
one place (:meth:`SteadyResult.to_dict`, :meth:`CreepResult.to_dict`), and the creep
test of every kind ends by one rule (:func:`settled`).

References
----------
docs/theory.md, "Steady state", "Creep test".
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True, eq=False)
class SteadyResult:
    """A steady operating state (docs/theory.md, "Steady state").

    Attributes
    ----------
    success : bool
    message : str
    iterations : int — Newton iterations
    lu_factorizations : int
    residual_history : tuple of float — scaled residual ∞-norm after each iteration
    load : float — W carried, ∫ P dx (N/m)
    h_o : float — outlet film thickness (m)
    x : ndarray — film nodes (m)
    P : ndarray — nodal film pressure (Pa)
    h : ndarray — nodal film thickness (m)
    load_centre : float — ∫ x P dx / W (m)
    min_film : float — minimum film thickness (m)
    inlet_flow : float — flux through the first cell (m²/s)
    outlet_flow : float — flux through the last cell (m²/s)
    leakage : float — flow into the pad through the film's control volumes (m²/s)
    friction : float — shear force on the slider (N/m), against the motion
    min_pressure : float — min P (Pa); negative means sub-ambient pressure
    subambient_length : float — length of the zone with P < 0 (m)
    pore_pressure : ndarray or None — nodal pore pressure on the pad mesh (Pa); None
        where the pad has no pore flow
    """

    success: bool
    message: str
    iterations: int
    lu_factorizations: int
    residual_history: tuple[float, ...]
    load: float
    h_o: float
    x: np.ndarray
    P: np.ndarray
    h: np.ndarray
    load_centre: float
    min_film: float
    inlet_flow: float
    outlet_flow: float
    leakage: float
    friction: float
    min_pressure: float
    subambient_length: float
    pore_pressure: np.ndarray | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        return (f"<{type(self).__name__} h_o = {self.h_o * 1e6:.4f} µm, W = {self.load:.4g} N/m, "
                f"min film {self.min_film * 1e6:.4f} µm, {self.x.size} film nodes: {self.message}>")

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json)."""
        return {
            "success": self.success,
            "message": self.message,
            "iterations": self.iterations,
            "lu_factorizations": self.lu_factorizations,
            "h_o_m": self.h_o,
            "load_N_per_m": self.load,
            "min_film_m": self.min_film,
            "inlet_film_m": float(self.h[0]),
            "load_centre_m": self.load_centre,
            "inlet_flow_m2_per_s": self.inlet_flow,
            "outlet_flow_m2_per_s": self.outlet_flow,
            "leakage_m2_per_s": self.leakage,
            "friction_N_per_m": self.friction,
            "min_pressure_Pa": self.min_pressure,
            "subambient_length_m": self.subambient_length,
            "max_pressure_Pa": float(self.P.max()),
        }


@dataclass(frozen=True, eq=False)
class CreepResult:
    """The creep response D(t), C(t) after a load step (docs/theory.md, "Creep test").

    Attributes
    ----------
    success : bool — True when C(t) settled before t_end
    message : str
    t : ndarray — times after the step, starting with t0 = 0 (s)
    h_o : ndarray — slider height (m)
    D : ndarray — |h_o(t) − h_o(t0)| (m)
    C : ndarray — D/ΔW (m²/N, per unit depth)
    delta_W : float — load step ΔW (N/m)
    load : float — W before the step (N/m)
    settled : bool
    steps : int — accepted time steps
    rejected_steps : int
    newton_iterations : int
    lu_factorizations : int
    """

    success: bool
    message: str
    t: np.ndarray
    h_o: np.ndarray
    D: np.ndarray
    C: np.ndarray
    delta_W: float
    load: float
    settled: bool
    steps: int
    rejected_steps: int
    newton_iterations: int
    lu_factorizations: int

    def __repr__(self) -> str:
        return (f"<{type(self).__name__} ΔW = {self.delta_W:.4g} N/m, C(t_end = {self.t[-1]:.3g} s) = "
                f"{self.C[-1]:.4e} m²/N, {self.steps} steps ({self.rejected_steps} rejected): {self.message}>")

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json)."""
        return {
            "success": self.success,
            "message": self.message,
            "delta_W_N_per_m": self.delta_W,
            "load_N_per_m": self.load,
            "settled": self.settled,
            "t_end_s": float(self.t[-1]),
            "final_compliance_m2_per_N": float(self.C[-1]),
            "steps": self.steps,
            "rejected_steps": self.rejected_steps,
            "newton_iterations": self.newton_iterations,
            "lu_factorizations": self.lu_factorizations,
        }


#: An excursion within the last decade larger than this fraction of D(t) means the response is
#: still moving (an overshoot), whatever D(t/10) says.  Real overshoots are tens of per cent (the
#: dry pad's creep falls back by ~40 %, saturated pads' by 16–19 %); samples scatter at the
#: Newton tolerance by 0.14 % of D at the smallest load step the case checks admit (ΔW/W = 1e-5).
OVERSHOOT_FRACTION = 0.01


def checked_load_step(delta_W: float, load: float, t_start: float, t_end: float, unit: str) -> float:
    """W + ΔW after checking a creep test's load step and times (``unit`` of the loads: "N/m" or "N").

    Raises
    ------
    UserInputError — a zero or non-finite ΔW, not 0 < t_start < t_end, or W + ΔW ≤ 0
    """
    from porolube.errors import UserInputError

    if not (np.isfinite(delta_W) and delta_W != 0):
        raise UserInputError(f"perturbation: the load step must be non-zero, got {delta_W!r} {unit}")
    if not (0 < t_start < t_end):
        raise UserInputError(f"numerics: need 0 < t_start < t_end, got {t_start!r}, {t_end!r} s")
    if load + delta_W <= 0:
        raise UserInputError(f"perturbation: W + ΔW must stay positive, got {load + delta_W!r} {unit}")
    return load + delta_W


def settled(t: np.ndarray, D: np.ndarray, tol: float) -> bool:
    """Whether a creep response has settled at its last time.

    The response changed by at most tol·D(t) over the last decade of time,
    |D(t) − D(t/10)| ≤ tol·D(t) (D(t/10) interpolated linearly in log t), and no sample of
    that decade lies further than max(OVERSHOOT_FRACTION, tol)·D(t) from D(t).  For a
    monotone response the second condition follows from the first; it keeps an overshoot (the
    dry pad's creep rises and falls back) from being called settled near its extremum, while a
    response whose samples scatter at the Newton tolerance (a very small ΔW: measured 5e-5 of
    D at ΔW = 2e-4 W and 1.4e-3 at ΔW = 1e-5 W on the rigid pad) still settles.

    Parameters
    ----------
    t : ndarray — times from t0 = 0 (s), increasing
    D : ndarray — |h_o(t) − h_o(t0)| (m)
    tol : float — relative change per decade that counts as settled

    References
    ----------
    docs/theory.md, "Creep test".
    """
    t = np.asarray(t, dtype=float)
    D = np.asarray(D, dtype=float)
    if t.size < 3 or t[-1] <= 10.0 * t[1] or D[-1] <= 0:
        return False
    recent = t >= t[-1] / 10.0
    then = np.interp(np.log(t[-1] / 10.0), np.log(t[1:]), D[1:])
    excursion = float(np.max(np.abs(D[recent] - D[-1])))
    return bool(abs(then - D[-1]) <= tol * D[-1] and excursion <= max(OVERSHOOT_FRACTION, tol) * D[-1])


@dataclass(frozen=True, eq=False)
class LoadCurve:
    """h_o(W) along the steady branch, from a light load up to the load capacity (docs/theory.md, "Steady state").

    Attributes
    ----------
    success : bool — the trace ended for a physical reason (target reached, capacity
        passed, film closing, the load range covered), not because the method broke down
    message : str
    load : ndarray — W along the branch (N/m)
    h_o : ndarray — outlet film along the branch (m)
    min_film : ndarray — min h along the branch (m)
    max_pressure : ndarray — max P along the branch (Pa)
    capacity : float or None — max W on the branch (N/m): at a fold, or where h_o → 0 as the film
        closes; None if neither happened
    h_o_at_capacity : float or None — h_o there (m)
    reached : bool — the target load was reached (with ``stop_at_load``)
    film_closes : bool — the trace stopped because min h fell below the closure threshold
    P_at_load : ndarray or None — interior P at the target load (Pa), a start for Newton
    h_o_at_load : float or None — h_o there (m)
    iterations : int — corrector Newton iterations in all
    factorizations : int — LU factorisations in all
    """

    success: bool
    message: str
    load: np.ndarray
    h_o: np.ndarray
    min_film: np.ndarray
    max_pressure: np.ndarray
    capacity: float | None
    h_o_at_capacity: float | None
    reached: bool
    film_closes: bool
    P_at_load: np.ndarray | None
    h_o_at_load: float | None
    iterations: int
    factorizations: int

    def __repr__(self) -> str:
        return f"<LoadCurve {self.load.size} points: {self.message}>"

    def diagnostics(self) -> dict:
        """Plain numbers for a :class:`ConvergenceError` and for result.json."""
        return {
            "capacity_N_per_m": self.capacity,
            "h_o_at_capacity_m": self.h_o_at_capacity,
            "last_load_N_per_m": float(self.load[-1]) if self.load.size else None,
            "last_h_o_m": float(self.h_o[-1]) if self.h_o.size else None,
            "last_min_film_m": float(self.min_film[-1]) if self.min_film.size else None,
            "points": int(self.load.size),
            "film_closes": self.film_closes,
        }

    def to_dict(self) -> dict:
        return {"success": self.success, "message": self.message, **self.diagnostics()}
