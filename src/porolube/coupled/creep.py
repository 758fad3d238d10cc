"""Creep test of a rigid-pad bearing: a step in load, followed in time (docs/theory.md, "Creep test").

From the steady state at load W the load steps at t0 = 0 to W + ΔW and is held.
The slider is massless, so the unknowns P(t) and h_o(t) satisfy, at every instant,

    R(P, h_o, ḣ_o) = 0 (film mass balances, porous leakage included),
    Σ |V_i| P_i = W + ΔW (load balance),

a differential–algebraic system of index 1: P is algebraic, h_o differential
(the system is solvable for (P, ḣ_o) given h_o).  It is integrated by the
variable-step, two-step backward differentiation formula (BDF2; the first step
is backward Euler), implicit in every unknown, with Newton on the exact
Jacobian (the LU factors are reused across steps while they still converge).

Local error control uses the BDF2 truncation error for variable steps.  With
ω = Δt_n/Δt_{n−1} the leading error of a step is

    LTE ≈ y‴ Δt_n² (Δt_n + Δt_{n−1}) (1 + ω) / (6 (1 + 2ω)),

with y‴ estimated by six times the third divided difference of h_o over the last
four times.  It is measured against time_tol·|D| (relative error in the
displacement), so steps grow geometrically where D is smooth in log-time.  The
step ratio is capped at 2 (BDF2 is zero-stable for ω < 1 + √2).

The creep has *settled* by the rule every kind of bearing shares,
:func:`porolube.coupled.records.settled`: the compliance changed by less than
settle_tol in the last decade of time.

References
----------
docs/theory.md, "Creep test"; E. Hairer and G. Wanner, Solving ODEs II (1996), §III.5 and §VI.1.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

from porolube.coupled.bearing import bearing_scales
from porolube.coupled.records import CreepResult, SteadyResult, checked_load_step, settled
from porolube.coupled.rigid import BorderedLU, RigidBearing
from porolube.coupled.steady import newton_step_system

_MAX_RATIO = 2.0
_MIN_RATIO = 0.2


def bdf2_truncation_error(t: np.ndarray, y: np.ndarray) -> float:
    """Leading local error of the last BDF2 step, from the last four (t, y) points.

    Parameters
    ----------
    t : ndarray — the last four times, increasing (s)
    y : ndarray — the solution there (any unit)

    Returns
    -------
    float — LTE estimate of y at t[-1] (unit of y)
    """
    t = np.asarray(t, dtype=float)
    d = np.asarray(y, dtype=float).copy()
    for k in range(1, 4):
        d[k:] = (d[k:] - d[k - 1 : -1]) / (t[k:] - t[:-k])
    third = d[3]  # y‴/6
    dt, dt_prev = t[3] - t[2], t[2] - t[1]
    w = dt / dt_prev
    return float(third * dt**2 * (dt + dt_prev) * (1.0 + w) / (1.0 + 2.0 * w))


def creep(
    bearing: RigidBearing,
    steady: SteadyResult,
    delta_W: float,
    *,
    t_start: float = 1e-7,
    t_end: float = 1e4,
    time_tol: float = 1e-5,
    settle_tol: float = 1e-5,
    newton_tol: float = 1e-11,
    max_newton: int = 10,
    max_steps: int = 5000,
    progress: Callable[[float], None] | None = None,
) -> CreepResult:
    """Follow the slider after the load steps from W to W + ΔW at t0 = 0.

    Parameters
    ----------
    bearing : RigidBearing
    steady : SteadyResult — the state at W (consistent initial condition)
    delta_W : float — load step ΔW (N/m), non-zero
    t_start : float — first time step (s)
    t_end : float — give up (success False) if C has not settled by then (s)
    time_tol : float — local error tolerance relative to D (dimensionless)
    settle_tol : float — relative change of C per decade that counts as settled
    newton_tol : float — scaled residual ∞-norm for Newton convergence
    max_newton : int — Newton iterations per attempt
    max_steps : int — accepted steps before giving up
    progress : callable, optional — called with each accepted time t (s)

    Returns
    -------
    CreepResult — ``success`` False (with the reason in ``message``) if C(t) did
    not settle by ``t_end`` or a step could not be completed.

    References
    ----------
    docs/theory.md, "Creep test".
    """
    load = checked_load_step(delta_W, steady.load, t_start, t_end, "N/m")
    scales = bearing_scales(bearing, load, steady.h_o)

    # h_o is carried as its deviation d = h_o − h_o(t0): D is ~1 % of h_o, and the
    # BDF rate a0·h_o + history would otherwise cancel catastrophically at small Δt
    ts = [0.0]
    ds = [0.0]
    Ps = [steady.P[1:-1].copy()]
    h0 = steady.h_o
    counters = {"newton": 0, "lu": 0, "rejected": 0}
    lu_state: dict = {"lu": None, "a0": None}

    def attempt(dt: float) -> tuple[np.ndarray, float] | None:
        """One implicit step of size dt from ts[-1]; None if Newton fails."""
        n = len(ts) - 1
        if n == 0:
            a0, hist = 1.0 / dt, -ds[-1] / dt
            P, d = Ps[-1].copy(), ds[-1]
        else:
            w = dt / (ts[-1] - ts[-2])
            a0 = (1.0 + 2.0 * w) / ((1.0 + w) * dt)
            hist = (-(1.0 + w) * ds[-1] + w * w / (1.0 + w) * ds[-2]) / dt
            # linear extrapolation as the Newton predictor
            P = Ps[-1] + w * (Ps[-1] - Ps[-2])
            d = ds[-1] + w * (ds[-1] - ds[-2])
        for fresh in (False, True):
            if fresh or lu_state["lu"] is None or abs(lu_state["a0"] / a0 - 1.0) > 0.25:
                reuse = False
            else:
                reuse = True
            Pk, dk = P.copy(), d
            for _ in range(max_newton):
                F, jac = newton_step_system(
                    bearing, Pk, h0 + dk, a0 * dk + hist, load, scales, hdot_dh=a0
                )
                if np.max(np.abs(F)) <= newton_tol:
                    return Pk, dk
                if not reuse:
                    lu_state["lu"], lu_state["a0"] = BorderedLU(*jac), a0
                    counters["lu"] += 1
                    reuse = True
                dz = -lu_state["lu"].solve(F)
                counters["newton"] += 1
                Pk = Pk + dz[:-1] * scales.pressure
                dk = dk + dz[-1] * scales.height
                if not (np.all(np.isfinite(Pk)) and np.isfinite(dk) and h0 + dk > 0):
                    break
            F, _ = newton_step_system(bearing, Pk, h0 + dk, a0 * dk + hist, load, scales, hdot_dh=a0)
            if np.max(np.abs(F)) <= newton_tol:
                return Pk, dk
        return None

    dt = t_start
    done = False
    message = ""
    while True:
        if len(ts) - 1 >= max_steps:
            message = (f"creep: stopped after {max_steps} steps at t = {ts[-1]:.3e} s without settling "
                       "(loosen numerics.time_tol)")
            break
        dt = min(dt, t_end - ts[-1])
        step = attempt(dt)
        if step is None:
            counters["rejected"] += 1
            dt *= 0.25
            if dt < 1e-6 * t_start:
                message = f"creep: Newton failed at t = {ts[-1]:.3e} s even with tiny steps"
                break
            continue
        P_new, d_new = step
        n = len(ts) - 1
        ratio = _MAX_RATIO
        if n >= 2:
            lte = bdf2_truncation_error(np.array(ts[-3:] + [ts[-1] + dt]), np.array(ds[-3:] + [d_new]))
            scale = time_tol * max(abs(d_new), np.finfo(float).eps * h0)
            err = abs(lte) / scale
            if err > 1.0:
                counters["rejected"] += 1
                dt *= max(_MIN_RATIO, 0.9 * err ** (-1.0 / 3.0))
                continue
            ratio = min(_MAX_RATIO, max(_MIN_RATIO, 0.9 * err ** (-1.0 / 3.0) if err > 0 else _MAX_RATIO))
        elif n == 0:
            ratio = 1.0  # start BDF2 on equal steps
        ts.append(ts[-1] + dt)
        ds.append(d_new)
        Ps.append(P_new)
        if progress is not None:
            progress(ts[-1])
        if settled(np.array(ts), np.abs(np.array(ds)), settle_tol):
            done = True
            message = f"settled at t = {ts[-1]:.3e} s after {len(ts) - 1} steps"
            break
        if ts[-1] >= t_end * (1.0 - 1e-12):
            message = (f"creep: C(t) had not settled by t_end = {t_end:.3e} s "
                       "(raise numerics.t_end, or leave it unset to run until C(t) settles)")
            break
        dt *= ratio

    t = np.array(ts)
    D = np.abs(np.array(ds))
    h = h0 + np.array(ds)
    return CreepResult(
        success=done,
        message=message,
        t=t,
        h_o=h,
        D=D,
        C=D / abs(delta_W),
        delta_W=float(delta_W),
        load=float(steady.load),
        settled=done,
        steps=len(ts) - 1,
        rejected_steps=counters["rejected"],
        newton_iterations=counters["newton"],
        lu_factorizations=counters["lu"],
    )
