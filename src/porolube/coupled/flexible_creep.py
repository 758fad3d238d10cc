"""Creep test of a flexible-pad bearing: the load step followed in time (docs/theory.md, "Creep test").

Time integrators, one driver loop:

* ``"bdf3"`` (default for the modal and scaled pads) and ``"bdf2"``: the variable-step BDF of
  that order for the film's squeeze term and the pad's pore flow, the Prony integrals by their
  exact update for a strain linear (BDF2) or quadratic (BDF3) in the step; the local error of
  h_o from the divided difference of order k + 1 of the last k + 2 values (for BDF2 the rigid
  creep's estimator, :func:`porolube.coupled.creep.bdf2_truncation_error`), steps growing by at
  most 2 per step;
* ``"euler"`` (the direct pad's default, whose every new step size costs a factorisation):
  backward Euler on the geometric ladder t_start·r^j.

The film and the pad use one rate formula per step, ẋ ≈ (x − x̂)/Δ
(:class:`porolube.pad.stepping.StepRule`), so the discrete film balance telescopes exactly:
inlet − outlet = leakage + change of film volume, to solver tolerance, at every step.  The pad
is carried by a stepper (:meth:`PoroviscoelasticPad.creep_stepper`): a modal pad in projected
modal coordinates, with no sparse solve per step.

References
----------
docs/theory.md, "Creep test", "Coupled flexible pad"; E. Hairer and G. Wanner, Solving ODEs II
(1996), §III.5; Z. Li and H.-L. Liao, "Stability of variable-step BDF2 and BDF3 methods",
arXiv:2201.00527.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from porolube.coupled.bearing import bearing_scales
from porolube.coupled.flexible import ROUNDOFF_SAFETY, FlexibleBearing, coupled_system
from porolube.coupled.flexible_steady import FlexibleSteadyResult
from porolube.coupled.newton import newton_solve
from porolube.coupled import records
from porolube.coupled.records import CreepResult
from porolube.errors import UserInputError
from porolube.film.reynolds import face_flux, film_load

#: time integrators of :func:`flexible_creep` and the highest BDF order of each
INTEGRATORS = {"auto": None, "bdf3": 3, "bdf2": 2, "euler": 1}
#: step ratio bounds (BDF2 is zero stable for ω < 1 + √2, BDF3 for ω < 2.553: Z. Li and
#: H.-L. Liao, arXiv:2201.00527) and the safety factor of the step update
MAX_RATIO, MIN_RATIO, STEP_SAFETY = 2.0, 0.2, 0.9
#: a BDF step shorter than this fraction of t ends the run (the error estimate is then round-off)
_MIN_STEP_FRACTION = 1e-10


@dataclass(frozen=True, eq=False, kw_only=True)
class FlexibleCreepResult(CreepResult):
    """The creep response after a load step, with the per-step balances (docs/theory.md, "Creep test").

    Attributes
    ----------
    (those of :class:`porolube.coupled.records.CreepResult`; ``lu_factorizations`` counts the
    dense interface LUs, the pad's sparse ones are in ``pad_factorizations``), and:
    pad_factorizations, pad_solves : int — the pad model's sparse LUs and solves in the run
    inlet_flow, outlet_flow, leakage, film_volume_rate : ndarray — per step (m²/s):
        q through the first and last cells, Σ flow into the pad, d/dt Σ|V_i|h_i (the step's rate formula)
    mass_imbalance : ndarray — per step, (inlet − outlet − leakage − film_volume_rate)/inlet
    mass_tolerance : ndarray — per step, the largest mass_imbalance its Newton tolerance
        admits: (N − 1)·tol·U h_o/inlet, the residual summed over the interior nodes.  tol is
        the creep's ``newton_tol`` except on steps so short that the squeeze term's
        round-off (~ε h |V|/Δt) floors it
    load_imbalance : ndarray — per step, (∫P dx − (W + ΔW))/(W + ΔW)
    newton_per_step : ndarray — Newton iterations of each accepted step
    integrator : str — "bdf3", "bdf2" or "euler" (:func:`flexible_creep`)
    """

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
    integrator: str = "euler"

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json); the rigid keys plus the balances."""
        return {
            **super().to_dict(),
            "pad_factorizations": self.pad_factorizations,
            "pad_solves": self.pad_solves,
            "max_mass_imbalance": float(np.max(np.abs(self.mass_imbalance))) if self.steps else 0.0,
            "max_load_imbalance": float(np.max(np.abs(self.load_imbalance))) if self.steps else 0.0,
            "integrator": self.integrator,
        }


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
    integrator: str = "auto",
    step_sizes=None,
    progress: Callable[[float], None] | None = None,
) -> FlexibleCreepResult:
    """Follow the slider after the load steps from W to W + ΔW at t0 = 0 (docs/theory.md, "Creep test").

    Each step of size Δt is one dense Newton solve on the condensed system: the pad's
    one-step map is affine in the end-of-step pressure given the history, and the film's
    squeeze term uses the step's rate formula.  ``integrator`` (module docstring):

    * "bdf3", "bdf2": the local error of h_o in a step of order k (for BDF2,
      LTE ≈ y‴Δt²(Δt + Δt_prev)(1 + ω)/(6(1 + 2ω))) is held below time_tol·|D|; a step above
      it is redone shorter, and the next step is 0.9·err^(−1/(k+1)) times this one, within
      [0.2, 2]; a step below 1e-10 t ends the run (the tolerance is below the round-off);
    * "euler": steps from the ladder t_start·r^j, LTE ≈ Δt/(Δt + Δt_prev)·|d − d_pred|; a step
      with a larger error is redone one rung lower, and the step moves one rung up when the
      error is below 1/r² of it;
    * "auto": "bdf3" unless the pad's step method is "direct" (a sparse LU per step size).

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
    ladder_ratio : float — "euler": ratio of successive step sizes on the ladder (> 1); a
        larger ratio means fewer pad factorisations (each costs an LU and n_top solves) but more steps
    integrator : {"auto", "bdf3", "bdf2", "euler"}
    step_sizes : array_like, optional — prescribed steps (s) instead of the error control, for
        convergence studies: every step is taken (none rejected), ``success`` means all were
    progress : callable, optional — called with each accepted time t (s)

    Returns
    -------
    FlexibleCreepResult

    Raises
    ------
    UserInputError — a zero load step, W + ΔW ≤ 0, bad times or an unknown integrator.  A step
        that cannot be solved even at a tiny Δt ends the run with ``success`` False and the
        reason in ``message`` (no exception).

    References
    ----------
    docs/theory.md, "Creep test".
    """
    if not (np.isfinite(delta_W) and delta_W != 0):
        raise UserInputError(f"perturbation: the load step must be non-zero, got {delta_W!r} N/m")
    if not (0 < t_start < t_end):
        raise UserInputError(f"numerics: need 0 < t_start < t_end, got {t_start!r}, {t_end!r} s")
    if not (np.isfinite(ladder_ratio) and ladder_ratio > 1.0):
        raise UserInputError(f"creep: the step ladder ratio must be > 1, got {ladder_ratio!r}")
    if integrator not in INTEGRATORS:
        raise UserInputError(f"creep: integrator must be one of {tuple(INTEGRATORS)}, got {integrator!r}")
    prescribed = None
    if step_sizes is not None:
        prescribed = np.asarray(step_sizes, dtype=float).reshape(-1)
        if prescribed.size == 0 or not np.all(np.isfinite(prescribed) & (prescribed > 0)):
            raise UserInputError("creep: step_sizes must be positive, finite step lengths (s)")
    load = steady.load + delta_W
    if load <= 0:
        raise UserInputError(f"perturbation: W + ΔW must stay positive, got {load!r} N/m")
    pad = bearing.pad
    if integrator == "auto":
        integrator = "euler" if pad.step_method == "direct" else "bdf3"
    max_order = INTEGRATORS[integrator]
    bdf = max_order > 1
    grid, film = bearing.grid, bearing.film
    scales = bearing_scales(bearing, load, steady.h_o)
    c0 = pad.counters
    stepper = pad.creep_stepper(steady.pad_state)
    inner = slice(1, grid.n_nodes - 1)
    V = grid.volume[inner]
    eps_h_V = np.finfo(float).eps * float(np.max(steady.h) * np.max(V))

    h0 = steady.h_o
    # h_o is carried as its deviation d = h_o − h_o(t0), so that the error estimate does not
    # difference numbers of the size of h_o
    ts, ds, Ps = [0.0], [0.0], [steady.P[1:-1].copy()]
    films = [steady.h.copy()]   # nodal film of the last accepted states, most recent first
    out = {k: [] for k in ("inlet", "outlet", "leak", "vol", "mass", "mass_tol", "load", "newton")}
    rejected, newton_total, lu_total = 0, 0, 0
    rung, dt_next = 0, t_start
    message, settled = "", False
    while True:
        n = len(ts) - 1
        if prescribed is not None and n == prescribed.size:
            settled = records.settled(np.asarray(ts), np.abs(np.asarray(ds)), settle_tol)
            message = f"took the {n} prescribed steps to t = {ts[-1]:.3e} s"
            break
        if n >= max_steps:
            message = (f"creep: stopped after {max_steps} steps at t = {ts[-1]:.3e} s without settling "
                       "(loosen numerics.time_tol)")
            break
        if prescribed is not None:
            dt = float(prescribed[n])
        else:
            dt = dt_next if bdf else t_start * ladder_ratio**rung
            if ts[-1] + dt > t_end:
                dt = t_end - ts[-1]
        if bdf and prescribed is None and dt < _MIN_STEP_FRACTION * ts[-1]:
            message = (f"creep: the step fell to {dt:.2e} s at t = {ts[-1]:.3e} s: time_tol = {time_tol:g} is "
                       f"below what the round-off of h_o allows there")
            break
        op, rule = stepper.prepare(dt, min(max_order, n + 1))
        h_base = rule.base(*films[: rule.order])
        d_pred, P_guess = predict_step(ts, ds, Ps, dt, quadratic=bdf)
        h_pred = h0 + d_pred

        def ev(P_, h_, op=op, rule=rule, h_base=h_base):
            return coupled_system(bearing, op, P_, h_, load, scales, dt=rule.flow_dt, h_prev=h_base)

        # the squeeze term (h − ĥ)/Δ carries a round-off of ~ε h |V| (|c_n| + |c_{n−1}|)/Δ: below
        # that no tolerance can be met, so the step's tolerance is floored there
        tol = max(newton_tol, ROUNDOFF_SAFETY * eps_h_V * rule.weight_sum_abs / (rule.flow_dt * scales.flux))
        P_new, h_new, s, rep = newton_solve(ev, P_guess, h_pred, scales, tol=tol, max_iter=max_newton)
        if not rep.success:
            P_new, h_new, s, rep = newton_solve(ev, Ps[-1].copy(), h0 + ds[-1], scales, tol=tol, max_iter=max_newton)
        newton_total += rep.iterations
        lu_total += rep.factorizations
        if not rep.success:
            if prescribed is not None:
                message = f"creep: Newton failed at t = {ts[-1]:.3e} s on a prescribed step ({rep.message})"
                break
            rejected += 1
            rung -= 2
            dt_next = 0.25 * dt
            if (bdf and dt_next < 1e-6 * t_start) or (not bdf and ladder_ratio**rung < 1e-6):
                message = f"creep: Newton failed at t = {ts[-1]:.3e} s even with tiny steps ({rep.message})"
                break
            continue
        d_new = h_new - h0
        err = 0.0
        if prescribed is None:
            if bdf and n >= rule.order:
                lte = bdf_local_error(ts, ds, dt, d_new, rule)
                err = abs(lte) / (time_tol * max(abs(d_new), np.finfo(float).eps * h0))
            elif not bdf and n >= 1:
                err = (dt / (dt + ts[-1] - ts[-2])) * abs(d_new - d_pred) / (time_tol * max(abs(d_new), 1e-300))
            if err > 1.0 and (bdf or ladder_ratio**rung > 1e-6):
                rejected += 1
                rung -= 1
                dt_next = dt * max(MIN_RATIO, STEP_SAFETY * err ** (-1.0 / (rule.order + 1)))
                continue
        # accept: advance the pad with the converged pressure (the same affine map)
        stepper.accept(s.P)
        q = face_flux(s.P, s.h, grid, film)
        vol_rate = float(V @ (s.h[inner] - h_base[inner]) / rule.flow_dt)
        leak = float(np.sum(s.leak[inner]))
        out["inlet"].append(float(q[0]))
        out["outlet"].append(float(q[-1]))
        out["leak"].append(leak)
        out["vol"].append(vol_rate)
        out["mass"].append((q[0] - q[-1] - leak - vol_rate) / q[0])
        out["mass_tol"].append(V.size * tol * scales.flux / abs(q[0]))  # a magnitude, as the bound it is
        out["load"].append((film_load(s.P, grid) - load) / load)
        out["newton"].append(rep.iterations)
        ts.append(ts[-1] + dt)
        ds.append(d_new)
        Ps.append(P_new)
        films = [s.h] + films[: max_order - 1]   # most recent first
        if len(Ps) > 3:
            Ps.pop(0)
        if progress is not None:
            progress(ts[-1])
        if prescribed is not None:
            continue
        if records.settled(np.asarray(ts), np.abs(np.asarray(ds)), settle_tol):
            settled = True
            message = f"settled at t = {ts[-1]:.3e} s after {len(ts) - 1} steps"
            break
        if ts[-1] >= t_end * (1.0 - 1e-12):
            message = (f"creep: C(t) had not settled by t_end = {t_end:.3e} s "
                       "(raise numerics.t_end, or leave it unset to run until C(t) settles)")
            break
        if bdf:
            dt_next = next_bdf_step(dt, n, rule.order, err)
        elif err < ladder_ratio**-2:  # the LTE of backward Euler grows as Δt²
            rung += 1
    c1 = pad.counters
    t = np.asarray(ts)
    h = h0 + np.asarray(ds)
    D = np.abs(np.asarray(ds))
    arr = {k: np.asarray(v, dtype=float) for k, v in out.items()}
    success = settled if prescribed is None else (len(ts) - 1 == prescribed.size)
    return FlexibleCreepResult(
        success=success,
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
        integrator=integrator,
    )


def next_bdf_step(dt: float, n: int, order: int, err: float) -> float:
    """The step after an accepted BDF step ``dt`` (s), the ``n``-th of the run (from 0), of ``order``,
    whose local error was ``err`` × the tolerance: two equal steps to start, then as fast as allowed
    until an error estimate exists, then 0.9·err^(−1/(k+1)) times this one within [0.2, 2]."""
    if n == 0:
        return dt  # the BDF starts on two equal steps
    if n < order:
        return MAX_RATIO * dt  # not yet an error estimate: grow as fast as allowed
    growth = STEP_SAFETY * err ** (-1.0 / (order + 1)) if err > 0 else MAX_RATIO
    return dt * min(MAX_RATIO, max(MIN_RATIO, growth))


def bdf_local_error(ts: list, ds: list, dt: float, d_new: float, rule) -> float:
    """Local error of h_o in a BDF step of order k: E·y^{(k+1)}/(k+1)!, the derivative from the
    (k+1)-th divided difference of the last k + 2 values of d = h_o − h_o(t0) (m).

    For k = 2 this is :func:`porolube.coupled.creep.bdf2_truncation_error` (the rigid creep's).
    """
    k = rule.order
    t = np.array(ts[-(k + 1):] + [ts[-1] + dt])
    y = np.array(ds[-(k + 1):] + [d_new], dtype=float)
    for j in range(1, k + 2):
        y[j:] = (y[j:] - y[j - 1:-1]) / (t[j:] - t[:-j])
    return float(y[-1] * rule.error_factor())


def predict_step(ts: list, ds: list, Ps: list, dt: float, quadratic: bool) -> tuple[float, np.ndarray]:
    """Newton's start for the next step: extrapolation of (d, P) through the last two points
    (linear) or, with ``quadratic`` and three points, the last three."""
    if len(ts) < 2:
        return ds[-1], Ps[-1].copy()
    t_new = ts[-1] + dt
    if quadratic and len(ts) >= 3 and len(Ps) >= 3:
        t0, t1, t2 = ts[-3], ts[-2], ts[-1]
        l0 = (t_new - t1) * (t_new - t2) / ((t0 - t1) * (t0 - t2))
        l1 = (t_new - t0) * (t_new - t2) / ((t1 - t0) * (t1 - t2))
        l2 = (t_new - t0) * (t_new - t1) / ((t2 - t0) * (t2 - t1))
        return l0 * ds[-3] + l1 * ds[-2] + l2 * ds[-1], l0 * Ps[-3] + l1 * Ps[-2] + l2 * Ps[-1]
    w = dt / (ts[-1] - ts[-2])
    return ds[-1] + w * (ds[-1] - ds[-2]), Ps[-1] + w * (Ps[-1] - Ps[-2])
