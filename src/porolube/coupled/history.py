"""Transient operation: the bearing under a prescribed load and speed history W(t), U(t).

From the steady state at W(0⁻), U(0⁻) the run follows the massless slider: at the end of each
step the film's mass balances (squeeze, leakage into the pad, the pad's memory through its
one-step map) and the load balance ∫ P dx = W(t) hold with the prescribed U(t) in the wedge
term, exactly as in the creep test (:mod:`porolube.coupled.creep`,
:mod:`porolube.coupled.flexible_creep`), which is the history "a step in W at t = 0, held".

Time stepping: the variable-step BDF of order up to 2 (rigid pads) or 3 (modal and scaled
flexible pads), one rate formula for film and pad (:class:`porolube.pad.stepping.StepRule`).
The local error of h_o, E·y^(k+1)/(k+1)! from divided differences, is held below
time_tol × min(swing, h_o): the swing is the largest |h_o(t) − h_o(0)| so far (a small
response is resolved relative to itself, as the creep test's D), and h_o caps it as the film
thins toward contact.  Steps land on every knot of the history; after a jump in W or U the
formula restarts at order 1 from numerics.t_start (the film pressure and ḣ_o jump, h_o does
not).  A periodic history's step is at most its period / steps_per_cycle.

The run ends at the history's end, when the response has settled (a step or ramp without a
duration: the creep test's rule, :func:`porolube.coupled.records.settled`), or when the
minimum film reaches ``contact_film``: the surfaces touch, a physical result (status
"contact"), with the step shortened so that it ends at that film.  SIGINT or SIGTERM raises
:class:`HistoryInterrupted` carrying the series computed so far.

References
----------
docs/transient.md; docs/theory.md ("Rigid pads: closed forms", "Coupled flexible pad").
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from porolube.coupled import records
from porolube.coupled.history_load import LoadHistory
from porolube.coupled.history_steppers import StepState

__all__ = ["HistoryOptions", "HistoryResult", "HistoryInterrupted", "run_history", "STATUSES"]

#: How a history run ended: its end, settled, surfaces in contact, a failed step, stopped.
STATUSES = ("complete", "settled", "contact", "failed", "interrupted")
_MAX_RATIO, _MIN_RATIO, _SAFETY = 2.0, 0.2, 0.9
#: the local error is never asked below this many Newton tolerances of h_o (its scatter)
NOISE_FLOOR = 10.0


@dataclass(frozen=True)
class HistoryOptions:
    """Numerics of a history run.

    Attributes
    ----------
    t_start : float — first step, and the first after a jump (s)
    time_tol : float — local error of h_o relative to min(swing, h_o) (dimensionless)
    newton_tol : float — scaled residual ∞-norm per step
    max_newton : int — Newton iterations per step
    max_steps : int — accepted steps before the run stops (failed)
    max_step : float — longest step (s)
    contact_film : float — minimum film at which the surfaces touch (m)
    settle_tol : float — settling of a step or ramp without a duration (relative per decade)
    t_max : float — end of a run that has no end of its own and does not settle (s)
    max_order : int — highest BDF order (2 rigid, 3 flexible)
    """

    t_start: float = 1e-7
    time_tol: float = 1e-4
    newton_tol: float = 1e-10
    max_newton: int = 50
    max_steps: int = 20000
    max_step: float = np.inf
    contact_film: float = 1e-7
    settle_tol: float = 1e-4
    t_max: float = 1e6
    max_order: int = 2


@dataclass(frozen=True, eq=False)
class HistoryResult:
    """The series of a history run (one row per accepted state, the steady start first).

    Attributes
    ----------
    success : bool — ended at its end, settled or in contact (not failed or interrupted)
    status : str — one of :data:`STATUSES`
    message : str
    history : LoadHistory
    t, load, speed, h_o, min_film, max_pressure, friction, leakage, inlet_flow, outlet_flow :
        ndarray — per state (s, N/m, m/s, m, m, Pa, N/m, m²/s, m²/s, m²/s)
    pore_load_share : ndarray or None — depth-mean share of W the pore fluid carries (porous
        rigid pads; None otherwise)
    x, P, h, u_y : ndarray — per state × film node: nodes (m), pressure (Pa), film (m), surface
        displacement (m)
    contact_film : float — the film taken as contact (m)
    contact_time : float or None — when the minimum film reached it (s)
    steps, rejected_steps, newton_iterations, lu_factorizations : int
    porous : bool — the pad lets fluid through (leakage reported)
    """

    success: bool
    status: str
    message: str
    history: LoadHistory
    t: np.ndarray
    load: np.ndarray
    speed: np.ndarray
    h_o: np.ndarray
    min_film: np.ndarray
    max_pressure: np.ndarray
    friction: np.ndarray
    leakage: np.ndarray
    inlet_flow: np.ndarray
    outlet_flow: np.ndarray
    pore_load_share: np.ndarray | None
    x: np.ndarray = field(repr=False)
    P: np.ndarray = field(repr=False)
    h: np.ndarray = field(repr=False)
    u_y: np.ndarray = field(repr=False)
    contact_film: float = 1e-7
    contact_time: float | None = None
    steps: int = 0
    rejected_steps: int = 0
    newton_iterations: int = 0
    lu_factorizations: int = 0
    porous: bool = False

    def __repr__(self) -> str:
        return (f"<HistoryResult {self.history.kind} {self.status}: {self.steps} steps to t = {self.t[-1]:.4g} s, "
                f"min film {self.min_film.min() * 1e6:.4g} µm>")

    @property
    def minimum(self) -> tuple[float, float]:
        """(the smallest minimum film (m), its time (s))."""
        i = int(np.argmin(self.min_film))
        return float(self.min_film[i]), float(self.t[i])

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (result.json["history"] adds the analysis)."""
        low, at = self.minimum
        return {
            "kind": self.history.kind,
            "status": self.status,
            "message": self.message,
            "success": self.success,
            "t_end_s": float(self.t[-1]),
            "min_film_m": low,
            "min_film_time_s": at,
            "contact_film_m": self.contact_film,
            "contact_time_s": self.contact_time,
            "max_pressure_Pa": float(np.max(self.max_pressure)),
            "steps": self.steps,
            "rejected_steps": self.rejected_steps,
            "newton_iterations": self.newton_iterations,
            "lu_factorizations": self.lu_factorizations,
        }


class HistoryInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM during a history run; ``partial`` is the :class:`HistoryResult` so far."""

    def __init__(self, partial: HistoryResult):
        super().__init__("interrupted")
        self.partial = partial


class _Series:
    """The accepted states, as lists (turned into a :class:`HistoryResult` at the end)."""

    KEYS = ("t", "load", "speed", "h_o", "min_film", "max_pressure", "friction", "leakage", "inlet_flow",
            "outlet_flow", "share", "x", "P", "h", "u_y")

    def __init__(self):
        self.data = {k: [] for k in self.KEYS}

    def add(self, t: float, s: StepState) -> None:
        d = self.data
        for key, value in (("t", t), ("load", s.load), ("speed", s.speed), ("h_o", s.h_o),
                           ("min_film", s.min_film), ("max_pressure", float(s.P.max())), ("friction", s.friction),
                           ("leakage", s.leakage), ("inlet_flow", s.inlet_flow), ("outlet_flow", s.outlet_flow),
                           ("share", s.pore_load_share), ("x", s.x), ("P", s.P), ("h", s.h), ("u_y", s.u_y)):
            d[key].append(value)

    def result(self, history, status, message, counters, contact_film, contact_time, porous) -> HistoryResult:
        d = {k: (np.asarray(v, dtype=float) if k != "share" else v) for k, v in self.data.items()}
        share = None if any(v is None for v in d["share"]) else np.asarray(d["share"], dtype=float)
        return HistoryResult(
            success=status in ("complete", "settled", "contact"), status=status, message=message, history=history,
            t=d["t"], load=d["load"], speed=d["speed"], h_o=d["h_o"], min_film=d["min_film"],
            max_pressure=d["max_pressure"], friction=d["friction"], leakage=d["leakage"],
            inlet_flow=d["inlet_flow"], outlet_flow=d["outlet_flow"], pore_load_share=share,
            x=d["x"], P=d["P"], h=d["h"], u_y=d["u_y"], contact_film=contact_film, contact_time=contact_time,
            porous=porous, **counters)


def _local_error(ts: list, hs: list, dt: float, h_new: float, rule) -> float:
    """E·y^(k+1)/(k+1)! of h_o for a BDF step of order k, from the last k + 2 values (m)."""
    k = rule.order
    t = np.array(ts[-(k + 1):] + [ts[-1] + dt])
    y = np.array(hs[-(k + 1):] + [h_new], dtype=float) - hs[0]
    for j in range(1, k + 2):
        y[j:] = (y[j:] - y[j - 1:-1]) / (t[j:] - t[:-j])
    return float(y[-1] * rule.error_factor())


def _predict(ts: list, hs: list, Ps: list, xs: list, dt: float) -> tuple:
    """Newton's start: (x, P, h_o) extrapolated linearly through the last two states of this piece."""
    if len(ts) < 2:
        return xs[-1], Ps[-1], hs[-1]
    w = dt / (ts[-1] - ts[-2])
    P_prev = np.interp(xs[-1], xs[-2], Ps[-2])
    return xs[-1], Ps[-1] + w * (Ps[-1] - P_prev), hs[-1] + w * (hs[-1] - hs[-2])


def run_history(system, start: StepState, history: LoadHistory, options: HistoryOptions, *,
                porous: bool = False, progress: Callable[[float], None] | None = None) -> HistoryResult:
    """Follow the bearing through ``history`` from the steady state ``start`` (module docstring).

    Parameters
    ----------
    system : RigidHistoryStepper or FlexibleHistoryStepper — the bearing's step system
    start : StepState — the steady state at W(0⁻), U(0⁻) as a step record (dt = 0)
    history : LoadHistory
    options : HistoryOptions
    porous : bool — the pad lets fluid through
    progress : callable, optional — called with each accepted time (s)

    Returns
    -------
    HistoryResult — ``status`` "complete", "settled", "contact" or "failed" (with the reason)

    Raises
    ------
    HistoryInterrupted — SIGINT or SIGTERM; ``.partial`` holds the series so far
    """
    o = options
    t_stop = history.t_end if history.t_end is not None else o.t_max
    breaks = history.breakpoints(t_stop)
    if not breaks or breaks[-1][0] < t_stop * (1 - 1e-12):
        breaks.append((t_stop, False))
    series = _Series()
    series.add(0.0, start)
    counters = {"steps": 0, "rejected_steps": 0, "newton_iterations": 0, "lu_factorizations": 0}
    h0 = start.h_o
    floor = max(NOISE_FLOOR * o.newton_tol, 1e3 * np.finfo(float).eps) * h0 / o.time_tol
    swing = 0.0
    t = 0.0
    # the current smooth piece: times, h_o, P and nodes since the last restart (a jump)
    ts, hs, Ps, xs = [0.0], [h0], [start.P], [start.x]
    t_piece, h_piece = 0.0, h0
    dt_next = o.t_start if history.jump_at_start() or not history.periodic else min(o.t_start, o.max_step)
    status, message, contact_time = "failed", "", None
    bi = 0
    last = start
    try:
        while True:
            if counters["steps"] >= o.max_steps:
                message = (f"history: stopped after {o.max_steps} steps at t = {t:.4g} s (raise history.max_steps, "
                           f"or loosen history.time_tol)")
                break
            while bi < len(breaks) and breaks[bi][0] <= t * (1 + 1e-13) + 1e-300:
                bi += 1
            t_break, jump = breaks[bi]
            dt = min(dt_next, o.max_step)
            if t + 1.05 * dt >= t_break:
                dt = t_break - t
            n_piece = len(ts) - 1
            order = min(o.max_order, n_piece + 1)
            W, U = history.load(t + dt, "left"), history.speed_at(t + dt, "left")
            step = system.solve(dt, order, W, U, _predict(ts, hs, Ps, xs, dt))
            if step is None:
                counters["rejected_steps"] += 1
                dt_next = 0.25 * dt
                if dt_next < 1e-6 * o.t_start:
                    message = f"history: Newton failed at t = {t:.4g} s even with tiny steps"
                    break
                continue
            counters["newton_iterations"] += step.iterations
            counters["lu_factorizations"] += step.factorizations
            err = 0.0
            if n_piece >= step.rule.order:
                # the floor is the Newton tolerance's scatter of h_o (a response still smaller than it,
                # the first steps of a smooth load, is controlled absolutely)
                scale = o.time_tol * max(min(max(swing, abs(step.h_o - h0)), step.h_o), floor)
                err = abs(_local_error(ts, hs, dt, step.h_o, step.rule)) / scale
                if err > 1.0:
                    counters["rejected_steps"] += 1
                    dt_next = dt * max(_MIN_RATIO, _SAFETY * err ** (-1.0 / (step.rule.order + 1)))
                    if dt_next < 1e-10 * max(t, o.t_start):
                        message = (f"history: the step fell to {dt_next:.2e} s at t = {t:.4g} s: history.time_tol "
                                   "is below what the round-off of h_o allows there")
                        break
                    continue
            if step.min_film <= o.contact_film:
                step = _to_contact(system, last, step, order, history, t, o, counters)
                contact_time = t + step.dt
            system.accept(step)
            counters["steps"] += 1
            t += step.dt
            last = step
            series.add(t, step)
            swing = max(swing, abs(step.h_o - h0))
            if progress is not None:
                progress(t)
            if contact_time is not None:
                status, message = "contact", (f"the film reached the contact film {o.contact_film:.3g} m at "
                                              f"t = {contact_time:.6g} s")
                break
            landed = abs(t - t_break) <= 1e-12 * max(t_break, 1.0)
            if landed:
                t = t_break
            if landed and bi == len(breaks) - 1 and history.t_end is not None:
                status, message = "complete", f"reached the end of the history, t = {t:.6g} s, in {counters['steps']} steps"
                break
            ts.append(t)
            hs.append(step.h_o)
            Ps.append(step.P)
            xs.append(step.x)
            del ts[:-4], hs[:-4], Ps[:-3], xs[:-3]
            if landed and jump:
                ts, hs, Ps, xs = [t], [step.h_o], [step.P], [step.x]
                t_piece, h_piece = t, step.h_o
                dt_next = o.t_start
                continue
            if landed and not jump and not history.periodic:
                t_piece, h_piece = t, step.h_o  # a kink: settling is measured from it
            if history.t_end is None:
                rec = series.data
                tt = np.asarray(rec["t"]) - t_piece
                keep = tt >= 0
                if records.settled(tt[keep], np.abs(np.asarray(rec["h_o"])[keep] - h_piece), o.settle_tol):
                    status, message = "settled", f"the response settled at t = {t:.6g} s after {counters['steps']} steps"
                    break
                if t >= o.t_max * (1 - 1e-12):
                    message = f"history: the response had not settled by t = {t:.4g} s (give history.duration)"
                    break
            if n_piece == 0:
                dt_next = dt
            elif n_piece < step.rule.order:
                dt_next = _MAX_RATIO * dt
            else:
                growth = _SAFETY * err ** (-1.0 / (step.rule.order + 1)) if err > 0 else _MAX_RATIO
                dt_next = dt * min(_MAX_RATIO, max(_MIN_RATIO, growth))
    except KeyboardInterrupt:
        partial = series.result(history, "interrupted", f"stopped by SIGINT or SIGTERM at t = {t:.4g} s",
                                counters, o.contact_film, contact_time, porous)
        raise HistoryInterrupted(partial) from None
    return series.result(history, status, message, counters, o.contact_film, contact_time, porous)


def _to_contact(system, last: StepState, step: StepState, order: int, history: LoadHistory, t: float,
                o: HistoryOptions, counters: dict) -> StepState:
    """The step shortened so that its minimum film is the contact film (regula falsi on its length)."""
    cf = o.contact_film
    lo_dt, lo_f = 0.0, last.min_film - cf
    hi_dt, hi_f = step.dt, step.min_film - cf
    best = step
    for _ in range(8):
        if abs(hi_f) <= 1e-3 * cf or hi_dt - lo_dt <= 1e-12 * max(t, 1.0):
            break
        dt = lo_dt + (hi_dt - lo_dt) * lo_f / (lo_f - hi_f)
        dt = min(max(dt, lo_dt + 0.01 * (hi_dt - lo_dt)), hi_dt - 0.01 * (hi_dt - lo_dt))
        W, U = history.load(t + dt, "left"), history.speed_at(t + dt, "left")
        trial = system.solve(dt, order, W, U, (best.x, best.P, best.h_o))
        if trial is None:
            hi_dt = dt
            continue
        counters["newton_iterations"] += trial.iterations
        counters["lu_factorizations"] += trial.factorizations
        f = trial.min_film - cf
        if f > 0:
            lo_dt, lo_f = dt, f
        else:
            hi_dt, hi_f, best = dt, f, trial
        if abs(f) <= 1e-3 * cf:
            best = trial
            break
    return best
