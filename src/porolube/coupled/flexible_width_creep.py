"""Creep test of a finite flexible pad: the load step followed in time (docs/finite-width.md, "Creep test").

The plane flexible pad's creep test (:mod:`porolube.coupled.flexible_creep`; docs/theory.md,
"Creep test") on the 2-D film over the 3-D pad.  From the relaxed steady state at the load W (N)
the load steps at t0 = 0 to W + ΔW and is held; each step solves the film's mass balances at the
free DOFs and the load balance for (P, h_o):

    A(h) P − b(h) + M (h − ĥ)/Δ + L = 0,   2 ∫∫ P dA = W + ΔW,

with h = h_o + m(1 − x/L) − u_y, the pad's response over the step affine in the end-of-step
pressure, u_y = U P + u₀ and L = S P + l₀ (:meth:`porolube.pad.poroviscoelastic3d.PoroviscoelasticPad3D.creep_stepper`:
modal steps for the drained pad with equal Prony weights, no sparse solve per step), M the film's
consistent Q2 mass and ĥ, Δ the step rule's base and length (variable-step BDF of order up to 3,
:class:`porolube.pad.stepping.StepRule`).  The step size follows the local error of h_o as in the
plane creep (the divided difference of order k + 1), and the creep has settled by the rule every
bearing shares (:func:`porolube.coupled.records.settled`).

Results are totals for the pad: C(t) = |h_o(t) − h_o(0)|/|ΔW| in m/N.

References
----------
docs/finite-width.md; docs/theory.md, "Creep test"; Z. Li and H.-L. Liao, arXiv:2201.00527.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from porolube.coupled import records
from porolube.coupled.flexible_creep import MIN_RATIO, STEP_SAFETY, bdf_local_error, next_bdf_step, predict_step
from porolube.coupled.flexible_width import FiniteFlexibleBearing, FlexibleWidthSteadyResult, StepTerms, damped_newton
from porolube.coupled.records import CreepResult
from porolube.film.reynolds2d_field import film_forms_nodal, film_mass
from porolube.pad.stepping import MAX_ORDER

__all__ = ["WidthCreepResult", "flexible_width_creep"]


@dataclass(frozen=True, eq=False, kw_only=True, repr=False)
class WidthCreepResult(CreepResult):
    """The creep response of a finite pad (:class:`porolube.coupled.records.CreepResult`, totals for the
    pad: ``C`` in m/N, ``delta_W`` and ``load`` in N), and ``load_imbalance``: per step,
    (2∫∫P dA − (W + ΔW))/(W + ΔW)."""

    load_imbalance: np.ndarray

    def __repr__(self) -> str:
        return (f"<WidthCreepResult ΔW = {self.delta_W:.4g} N, C(t_end = {self.t[-1]:.3g} s) = {self.C[-1]:.4e} m/N, "
                f"{self.steps} steps ({self.rejected_steps} rejected): {self.message}>")

    def to_dict(self) -> dict:
        d = super().to_dict()
        renamed = {"delta_W_N_per_m": "delta_W_N", "load_N_per_m": "load_N",
                   "final_compliance_m2_per_N": "final_compliance_m_per_N"}
        return {renamed.get(k, k): v for k, v in d.items()}


def flexible_width_creep(bearing: FiniteFlexibleBearing, steady: FlexibleWidthSteadyResult, delta_W: float, *,
                         t_start: float = 1e-7, t_end: float = 1e5, time_tol: float = 1e-4, settle_tol: float = 1e-4,
                         newton_tol: float = 1e-10, max_newton: int = 30, max_steps: int = 2000,
                         progress: Callable[[float], None] | None = None) -> WidthCreepResult:
    """Follow a finite flexible pad after the load steps from W to W + ΔW (N) at t0 = 0 (module docstring).

    Parameters
    ----------
    bearing : FiniteFlexibleBearing
    steady : FlexibleWidthSteadyResult — the relaxed steady state at W (N)
    delta_W : float — the load step ΔW (N), non-zero, W + ΔW > 0
    t_start, t_end : float — the first step, and the time by which C(t) must have settled (s)
    time_tol : float — the local error of h_o per step, relative to h_o(t) − h_o(0)
    settle_tol : float — the relative change of C per decade that counts as settled
    newton_tol : float — ‖F‖∞ of the scaled system per step
    max_newton, max_steps : int — Newton iterations per step; accepted steps before giving up
    progress : callable, optional — called with each accepted time t (s)

    Returns
    -------
    WidthCreepResult — ``success`` False, with the reason, where it did not settle or a step failed
    """
    load = records.checked_load_step(delta_W, steady.load, t_start, t_end, "N")
    b, fm, pad = bearing, bearing.mesh, bearing.pad
    free = fm.free
    P0 = steady.P_dofs[free].copy()
    stepper = pad.creep_stepper(pad.steady_state(P0)[0])
    mass = film_mass(fm)[free]
    forms = film_forms_nodal(fm, steady.h_dofs, b.film.viscosity, b.film.speed, b.film.slip_length)
    scales = (max(float(np.max(np.abs(P0))), 1e-30), max(float(np.max(np.abs(forms.b))), 1e-300), steady.h_o)
    # the squeeze term's round-off, ~ε h |M| Σ|c_j|/Δ relative to the residual scale, floors the tolerance
    eps_h_M = np.finfo(float).eps * float(np.max(steady.h_dofs)) * float(np.max(np.abs(mass).sum(axis=1)))
    h0 = steady.h_o
    ts, ds, Ps = [0.0], [0.0], [P0]
    films = [steady.h_dofs.copy()]
    load_imbalance: list[float] = []
    rejected = newton_total = 0
    dt_next, message, settled = t_start, "", False
    while True:
        k = len(ts) - 1
        if k >= max_steps:
            message = f"creep: stopped after {max_steps} steps at t = {ts[-1]:.3e} s without settling"
            break
        dt = min(dt_next, t_end - ts[-1])
        if dt < 1e-10 * ts[-1]:
            message = (f"creep: the step fell to {dt:.2e} s at t = {ts[-1]:.3e} s: time_tol = {time_tol:g} is "
                       "below what the round-off of h_o allows there")
            break
        op, rule = stepper.prepare(dt, min(MAX_ORDER, k + 1))
        step = StepTerms.of_step(op, rule, mass, rule.base(*films[: rule.order]))
        d_pred, P_guess = predict_step(ts, ds, Ps, dt, quadratic=True)
        tol = max(newton_tol, 10.0 * eps_h_M * rule.weight_sum_abs / (rule.flow_dt * scales[1]))
        P_new, h_new, s, it, _, ok = damped_newton(b, P_guess, h0 + d_pred, load, scales, 1.0, tol=tol,
                                             max_iter=max_newton, step=step)
        if not ok:
            P_new, h_new, s, it2, _, ok = damped_newton(b, Ps[-1].copy(), h0 + ds[-1], load, scales, 1.0, tol=tol,
                                                  max_iter=max_newton, step=step)
            it += it2
        newton_total += it
        if not ok:
            rejected += 1
            dt_next = 0.25 * dt
            if dt_next < 1e-6 * t_start:
                message = f"creep: Newton failed at t = {ts[-1]:.3e} s even with tiny steps"
                break
            continue
        d_new = h_new - h0
        err = 0.0
        if k >= rule.order:
            lte = bdf_local_error(ts, ds, dt, d_new, rule)
            err = abs(lte) / (time_tol * max(abs(d_new), np.finfo(float).eps * h0))
            if err > 1.0:
                rejected += 1
                dt_next = dt * max(MIN_RATIO, STEP_SAFETY * err ** (-1.0 / (rule.order + 1)))
                continue
        stepper.accept(P_new)
        load_imbalance.append(s.load / load - 1.0)
        ts.append(ts[-1] + dt)
        ds.append(d_new)
        Ps = (Ps + [P_new])[-3:]
        films = [s.h] + films[: MAX_ORDER - 1]
        if progress is not None:
            progress(ts[-1])
        if records.settled(np.asarray(ts), np.abs(np.asarray(ds)), settle_tol):
            settled = True
            message = f"settled at t = {ts[-1]:.3e} s after {len(ts) - 1} steps"
            break
        if ts[-1] >= t_end * (1.0 - 1e-12):
            message = (f"creep: C(t) had not settled by t_end = {t_end:.3e} s "
                       "(raise numerics.t_end, or leave it unset to run until C(t) settles)")
            break
        dt_next = next_bdf_step(dt, k, rule.order, err)
    D = np.abs(np.asarray(ds))
    return WidthCreepResult(
        success=settled, message=message, t=np.asarray(ts), h_o=h0 + np.asarray(ds), D=D, C=D / abs(delta_W),
        delta_W=float(delta_W), load=float(steady.load), settled=settled, steps=len(ts) - 1, rejected_steps=rejected,
        newton_iterations=newton_total, lu_factorizations=newton_total, load_imbalance=np.asarray(load_imbalance))
