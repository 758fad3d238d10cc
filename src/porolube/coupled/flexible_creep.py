"""Creep test of a flexible-pad bearing: the load step followed in time (SPEC §7).

Backward Euler in time for the film's squeeze term, matching the pad's backward-Euler pore
flow, so the discrete film balance telescopes exactly: inlet − outlet = leakage + change
of film volume, to solver tolerance, at every step.  Step sizes are chosen from a
geometric ladder t_start·r^j (r = 4 by default, so a pad factorisation is made only for a
new rung) by local-error control on h_o.  Each attempted step asks the pad for its affine
map (interface operator and offset) and each accepted one for the state update that reuses
it; what that costs depends on the pad's ``step_method`` (docs/performance.md, "Pad").

References
----------
SPEC §7; docs/theory.md, "Coupled flexible pad".
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from porolube.coupled.bearing import bearing_scales
from porolube.coupled.flexible import ROUNDOFF_SAFETY, FlexibleBearing, coupled_system
from porolube.coupled.flexible_steady import FlexibleSteadyResult
from porolube.coupled.newton import newton_solve
from porolube.coupled.records import CreepResult
from porolube.errors import UserInputError
from porolube.film.reynolds import face_flux, film_load


@dataclass(frozen=True, eq=False)
class FlexibleCreepResult:
    """The creep response after a load step, with the per-step balances (SPEC §7).

    Attributes
    ----------
    success : bool — True when C(t) settled before t_end
    message : str
    t : ndarray — times after the step, from t0 = 0 (s)
    h_o : ndarray — slider height (m)
    D : ndarray — |h_o(t) − h_o(t0)| (m)
    C : ndarray — D/ΔW (m²/N per unit depth, as the rigid cases)
    delta_W : float — load step ΔW (N/m)
    load : float — W before the step (N/m)
    settled : bool
    steps, rejected_steps, newton_iterations, lu_factorizations : int — counters; the
        last counts the dense interface LUs (the pad's sparse ones are in pad_factorizations)
    pad_factorizations, pad_solves : int — the pad model's sparse LUs and solves in the run
    inlet_flow, outlet_flow, leakage, film_volume_rate : ndarray — per step (m²/s):
        q through the first and last cells, Σ flow into the pad, d/dt Σ|V_i|h_i (backward Euler)
    mass_imbalance : ndarray — per step, (inlet − outlet − leakage − film_volume_rate)/inlet
    mass_tolerance : ndarray — per step, the largest mass_imbalance its Newton tolerance
        admits: (N − 1)·tol·U h_o/inlet, the residual summed over the interior nodes.  tol is
        the creep's ``newton_tol`` except on steps so short that the squeeze term's
        round-off (~ε h |V|/Δt) floors it
    load_imbalance : ndarray — per step, (∫P dx − (W + ΔW))/(W + ΔW)
    newton_per_step : ndarray — Newton iterations of each accepted step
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
    pad_factorizations: int
    pad_solves: int
    inlet_flow: np.ndarray = field(repr=False)
    outlet_flow: np.ndarray = field(repr=False)
    leakage: np.ndarray = field(repr=False)
    film_volume_rate: np.ndarray = field(repr=False)
    mass_imbalance: np.ndarray = field(repr=False)
    mass_tolerance: np.ndarray = field(repr=False)
    load_imbalance: np.ndarray = field(repr=False)
    newton_per_step: np.ndarray = field(repr=False)

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json); the rigid keys plus the balances."""
        return {
            **CreepResult.to_dict(self),
            "pad_factorizations": self.pad_factorizations,
            "pad_solves": self.pad_solves,
            "max_mass_imbalance": float(np.max(np.abs(self.mass_imbalance))) if self.steps else 0.0,
            "max_load_imbalance": float(np.max(np.abs(self.load_imbalance))) if self.steps else 0.0,
        }


def _settled(t: np.ndarray, D: np.ndarray, tol: float) -> bool:
    """Every sample of the last decade of time is within tol·D(t) of D(t).

    Comparing only D(t) with D(t/10) would call an overshoot settled at its extremum
    (the dry pad's creep rises and falls back), so the whole decade is checked.
    """
    if t.size < 3 or t[-1] <= 10.0 * t[1] or D[-1] <= 0:
        return False
    recent = t >= t[-1] / 10.0
    then = np.interp(np.log(t[-1] / 10.0), np.log(t[1:]), D[1:])
    return bool(np.max(np.abs(D[recent] - D[-1])) <= tol * D[-1] and abs(then - D[-1]) <= tol * D[-1])


def flexible_creep(
    bearing: FlexibleBearing,
    steady: FlexibleSteadyResult,
    delta_W: float,
    *,
    t_start: float = 1e-7,
    t_end: float = 1e5,
    time_tol: float = 1e-4,
    settle_tol: float = 1e-4,
    newton_tol: float = 1e-10,
    max_newton: int = 30,
    max_steps: int = 2000,
    ladder_ratio: float = 4.0,
    progress: Callable[[float], None] | None = None,
) -> FlexibleCreepResult:
    """Follow the slider after the load steps from W to W + ΔW at t0 = 0 (SPEC §7).

    Each step of size Δt is one dense Newton solve on the condensed system: the pad's
    one-step map (:meth:`PoroviscoelasticPad.interface_operator`) is affine in the
    end-of-step pressure given the history, its matrix depends on Δt only and is cached,
    and the film is backward Euler.  Step sizes are taken from the ladder t_start·r^j; the
    local error of h_o is estimated by the backward-Euler predictor–corrector difference
    LTE ≈ Δt/(Δt + Δt_prev)·|d − d_pred| and held below time_tol·|D|: a step with a
    larger error is redone one rung lower, and the step moves one rung up when the error
    is below 1/r² of it (the LTE of backward Euler scales as Δt²).

    Parameters
    ----------
    bearing : FlexibleBearing
    steady : FlexibleSteadyResult — the state at W (history consistent with W held forever)
    delta_W : float — load step ΔW (N/m), non-zero; |ΔW| ≤ 0.5 W
    t_start : float — first step (s)
    t_end : float — give up (success False) if C has not settled by then (s)
    time_tol : float — local error tolerance relative to D (dimensionless)
    settle_tol : float — relative change of C per decade that counts as settled
    newton_tol : float — ‖F‖∞ of the scaled system per step
    max_newton : int — Newton iterations per step
    max_steps : int — accepted steps before giving up
    ladder_ratio : float — ratio of successive step sizes on the ladder (> 1); a larger
        ratio means fewer pad factorisations (each costs an LU and n_top solves) but more steps
    progress : callable, optional — called with each accepted time t (s)

    Returns
    -------
    FlexibleCreepResult

    Raises
    ------
    UserInputError — a zero load step, W + ΔW ≤ 0, or bad times.  A step that cannot be
        solved even at a tiny Δt ends the run with ``success`` False and the reason in
        ``message`` (no exception).

    References
    ----------
    SPEC §7.
    """
    if not (np.isfinite(delta_W) and delta_W != 0):
        raise UserInputError(f"perturbation: the load step must be non-zero, got {delta_W!r} N/m")
    if not (0 < t_start < t_end):
        raise UserInputError(f"numerics: need 0 < t_start < t_end, got {t_start!r}, {t_end!r} s")
    if not (np.isfinite(ladder_ratio) and ladder_ratio > 1.0):
        raise UserInputError(f"creep: the step ladder ratio must be > 1, got {ladder_ratio!r}")
    load = steady.load + delta_W
    if load <= 0:
        raise UserInputError(f"perturbation: W + ΔW must stay positive, got {load!r} N/m")
    pad = bearing.pad
    grid, film = bearing.grid, bearing.film
    scales = bearing_scales(bearing, load, steady.h_o)
    c0 = pad.counters
    inner = slice(1, grid.n_nodes - 1)
    V = grid.volume[inner]

    state = steady.pad_state
    h0 = steady.h_o
    ts, hs = [0.0], [h0]
    P_prev, P_prev2 = steady.P[1:-1].copy(), None
    h_film = steady.h.copy()
    out = {k: [] for k in ("inlet", "outlet", "leak", "vol", "mass", "mass_tol", "load", "newton")}
    rejected, newton_total, lu_total = 0, 0, 0
    rung = 0
    message, settled = "", False
    while True:
        if len(ts) - 1 >= max_steps:
            message = f"creep: stopped after {max_steps} steps at t = {ts[-1]:.3e} s without settling"
            break
        dt = t_start * ladder_ratio**rung
        if ts[-1] + dt > t_end:
            dt = t_end - ts[-1]
        op = pad.interface_operator(state, dt)
        if len(ts) >= 2:
            w = dt / (ts[-1] - ts[-2])
            P_guess = P_prev + w * (P_prev - P_prev2)
            h_pred = hs[-1] + w * (hs[-1] - hs[-2])
        else:
            P_guess, h_pred = P_prev.copy(), hs[-1]
        h_start = h_film

        def ev(P_, h_, op=op, dt=dt, h_start=h_start):
            return coupled_system(bearing, op, P_, h_, load, scales, dt=dt, h_prev=h_start)

        # the squeeze term |V|(h − h_n)/Δt carries a round-off of ~ε h |V|/Δt: below that no
        # tolerance can be met, so the step's tolerance is floored there
        tol = max(newton_tol, ROUNDOFF_SAFETY * np.finfo(float).eps * float(np.max(h_start) * np.max(V))
                  / (dt * scales.flux))
        P_new, h_new, s, rep = newton_solve(ev, P_guess, h_pred, scales, tol=tol, max_iter=max_newton)
        if not rep.success:
            P_new, h_new, s, rep = newton_solve(ev, P_prev.copy(), hs[-1], scales, tol=tol, max_iter=max_newton)
        newton_total += rep.iterations
        lu_total += rep.factorizations
        if not rep.success:
            rejected += 1
            rung -= 2
            if ladder_ratio**rung < 1e-6:
                message = f"creep: Newton failed at t = {ts[-1]:.3e} s even with tiny steps ({rep.message})"
                break
            continue
        if len(ts) >= 2:
            d_new = abs(h_new - h0)
            err = (dt / (dt + ts[-1] - ts[-2])) * abs(h_new - h_pred) / (time_tol * max(d_new, 1e-300))
        else:
            err = 0.0
        if err > 1.0 and ladder_ratio**rung > 1e-6:
            rejected += 1
            rung -= 1
            continue
        # accept: advance the pad with the converged pressure (the same affine map)
        state, resp = pad.step(state, dt, s.P)
        q = face_flux(s.P, s.h, grid, film)
        vol_rate = float(V @ (s.h[inner] - h_start[inner]) / dt)
        leak = float(np.sum(s.leak[inner]))
        out["inlet"].append(float(q[0]))
        out["outlet"].append(float(q[-1]))
        out["leak"].append(leak)
        out["vol"].append(vol_rate)
        out["mass"].append((q[0] - q[-1] - leak - vol_rate) / q[0])
        out["mass_tol"].append(V.size * tol * scales.flux / abs(q[0]))  # a magnitude, as the bound it is
        out["load"].append((film_load(s.P, grid) - load) / load)
        out["newton"].append(rep.iterations)
        P_prev2, P_prev = P_prev, P_new
        h_film = s.h
        ts.append(ts[-1] + dt)
        hs.append(h_new)
        if progress is not None:
            progress(ts[-1])
        if _settled(np.asarray(ts), np.abs(np.asarray(hs) - h0), settle_tol):
            settled = True
            message = f"settled at t = {ts[-1]:.3e} s after {len(ts) - 1} steps"
            break
        if ts[-1] >= t_end * (1.0 - 1e-12):
            message = f"creep: C(t) had not settled by t_end = {t_end:.3e} s"
            break
        if err < ladder_ratio**-2:  # the LTE of backward Euler grows as Δt²
            rung += 1
            # a log-time schedule rarely comes back three rungs down, and each cached LU is tens of MB
            pad.forget(t_start * ladder_ratio ** (rung - 3))
    c1 = pad.counters
    t = np.asarray(ts)
    h = np.asarray(hs)
    D = np.abs(h - h0)
    arr = {k: np.asarray(v, dtype=float) for k, v in out.items()}
    return FlexibleCreepResult(
        success=settled,
        message=message,
        t=t,
        h_o=h,
        D=D,
        C=D / abs(delta_W),
        delta_W=float(delta_W),
        load=float(steady.load),
        settled=settled,
        steps=len(ts) - 1,
        rejected_steps=rejected,
        newton_iterations=newton_total,
        lu_factorizations=lu_total,
        pad_factorizations=c1.factorizations - c0.factorizations,
        pad_solves=c1.solves - c0.solves,
        inlet_flow=arr["inlet"],
        outlet_flow=arr["outlet"],
        leakage=arr["leak"],
        film_volume_rate=arr["vol"],
        mass_imbalance=arr["mass"],
        mass_tolerance=arr["mass_tol"],
        load_imbalance=arr["load"],
        newton_per_step=arr["newton"].astype(int),
    )
