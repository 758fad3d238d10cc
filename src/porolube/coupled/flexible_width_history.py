"""A finite flexible pad under a prescribed load W(t) (N) and speed U(t): the history runs' step system (docs/finite-width.md, "Histories").

The plane pads' history runs (:mod:`porolube.coupled.history`, docs/transient.md) drive a step system
with two calls, ``solve(dt, order, W, U, guess)`` and ``accept(step)``
(:mod:`porolube.coupled.history_steppers`).  :class:`FiniteFlexibleHistoryStepper` is that system
for the 2-D film over the 3-D pad: each step is the creep test's step
(:mod:`porolube.coupled.flexible_width_creep`: the pad's modal step map, the squeeze term of the
deforming film, the load balance at W(t)), with the film's wedge term at U(t).

Its step records are the plane runs' :class:`~porolube.coupled.history_steppers.StepState`, read as
a finite pad's: ``x``, ``P``, ``h`` and ``u_y`` along the mid-width section (what the snapshots
write), ``load`` in N, ``friction`` the shear force on the slider's face (N), the inlet and outlet
flows and the leakage in m³/s, the whole face's state kept for the next step.

References
----------
docs/finite-width.md; docs/transient.md; docs/theory.md, "Creep test".
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
from skfem import Functional

from porolube.coupled.flexible_width import (FiniteFlexibleBearing, FlexibleWidthSteadyResult, StepTerms,
                                             damped_newton, solve_flexible_width_steady)
from porolube.coupled.history_steppers import StepState
from porolube.coupled.rigid_width import mid_section, probe_field
from porolube.film.reynolds import FilmProperties
from porolube.film.reynolds2d_field import film_forms_nodal, film_mass
from porolube.pad.stepping import MAX_ORDER, StepRule

__all__ = ["FiniteFlexibleHistoryStepper", "face_friction", "finite_start"]


def face_friction(b: FiniteFlexibleBearing, P_dofs: np.ndarray, h_dofs: np.ndarray) -> float:
    """The shear force on the slider's face (N, positive against the motion): the plane film's wall
    shear τ = μU/(h + φ) + (hΨ/2) ∂P/∂x with Ψ = (h + 2φ)/(h + φ)
    (:func:`porolube.film.reynolds.shear_force`) integrated over the face."""
    fm, f = b.mesh, b.film
    mu, U, phi = f.viscosity, f.speed, f.slip_length

    @Functional
    def shear(w):
        h = w["h"]
        return mu * U / (h + phi) + 0.5 * h * (h + 2.0 * phi) / (h + phi) * w["P"].grad[0]

    basis = fm.basis
    return fm.symmetry_factor * float(shear.assemble(basis, h=basis.interpolate(h_dofs), P=basis.interpolate(P_dofs)))


def _edge_flows(b: FiniteFlexibleBearing, P_dofs: np.ndarray, h: np.ndarray, squeeze: np.ndarray) -> tuple[float, float]:
    """(inlet, outlet) flows (m³/s) from the film's reactions at its inlet and outlet DOFs, the
    squeeze term's rows there (``squeeze``, every DOF) included."""
    fm, f = b.mesh, b.film
    forms = film_forms_nodal(fm, h, f.viscosity, f.speed, f.slip_length)
    out = -(forms.A @ P_dofs - forms.b + squeeze)
    x, z = fm.dof_x, fm.dof_z
    tol = 1e-9 * b.length
    side = (z < tol) | ((z > b.width - tol) if not fm.half else False)
    weight = np.where(side, 0.5, 1.0)
    sym = fm.symmetry_factor
    return (-sym * float((weight * (x < tol)) @ out), sym * float((weight * (x > b.length - tol)) @ out))


def _record(b, P_free, h_o, h_dofs, dt, rule, load, speed, leak_total, iterations, squeeze, pending) -> StepState:
    fm = b.mesh
    P_dofs = b.full_pressure(P_free)
    x, P_mid = mid_section(fm, P_dofs)
    z = np.full(x.size, 0.5 * fm.width * (1.0 - 1e-12))
    h_mid = probe_field(fm, h_dofs, x, z)
    u_mid = probe_field(fm, h_o + b.tilt * (1.0 - fm.dof_x / b.length) - h_dofs, x, z)
    inlet, outlet = _edge_flows(b, P_dofs, h_dofs, squeeze)
    return StepState(dt=dt, rule=rule, load=float(load), speed=float(speed), h_o=float(h_o), x=x, P=P_mid, h=h_mid,
                     u_y=u_mid, leak=np.array([0.0, leak_total, 0.0]), friction=face_friction(b, P_dofs, h_dofs),
                     inlet_flow=inlet, outlet_flow=outlet, iterations=int(iterations), factorizations=int(iterations),
                     pending=pending)


class FiniteFlexibleHistoryStepper:
    """Steps of a finite flexible pad under prescribed W (N) and U (m/s) (module docstring).

    Parameters
    ----------
    bearing : FiniteFlexibleBearing — at the history's starting speed
    steady : FlexibleWidthSteadyResult — the relaxed steady state the history starts from
    newton_tol : float, max_newton : int
    load_scale, speed_scale : float — the largest load (N) and speed (m/s) of the history (the Newton scales)
    """

    def __init__(self, bearing: FiniteFlexibleBearing, steady: FlexibleWidthSteadyResult, *, newton_tol: float,
                 max_newton: int, load_scale: float, speed_scale: float):
        fm = bearing.mesh
        self.bearing = bearing
        P0 = steady.P_dofs[fm.free].copy()
        self.stepper = bearing.pad.creep_stepper(bearing.pad.steady_state(P0)[0])
        self._mass_all = film_mass(fm)
        self.mass = self._mass_all[fm.free]
        forms = film_forms_nodal(fm, steady.h_dofs, bearing.film.viscosity, bearing.film.speed, bearing.film.slip_length)
        speed_ratio = speed_scale / bearing.film.speed if bearing.film.speed > 0 else 1.0
        self.scales = (max(float(np.max(np.abs(P0))) * max(load_scale / steady.load, 1.0), 1e-30),
                       max(float(np.max(np.abs(forms.b))) * max(speed_ratio, 1.0), 1e-300), steady.h_o)
        self.tol, self.max_newton = newton_tol, max_newton
        self.films: tuple[np.ndarray, ...] = (steady.h_dofs.copy(),)
        self.P = P0
        self._eps_h_M = np.finfo(float).eps * float(np.max(steady.h_dofs)) * float(np.max(np.abs(self.mass).sum(axis=1)))
        self._by_speed: dict[float, FiniteFlexibleBearing] = {}
        self._prepared: tuple | None = None

    def _with_speed(self, speed: float) -> FiniteFlexibleBearing:
        b = self._by_speed.get(speed)
        if b is None:
            f = self.bearing.film
            b = replace(self.bearing, film=FilmProperties(f.viscosity, speed, f.slip_length))
            if len(self._by_speed) > 8:
                self._by_speed.clear()
            self._by_speed[speed] = b
        return b

    def solve(self, dt: float, order: int, load: float, speed: float, guess) -> StepState | None:
        """The end of a step of length dt (s) to W = ``load`` (N), U = ``speed`` (m/s); None if Newton fails.

        ``guess`` is (x, P, h_o) of a predicted end state: its h_o is the start; the pressures start from
        the last accepted face (the guess's are the mid-width section's).
        """
        op, rule = self.stepper.prepare(dt, min(order, len(self.films)))
        self._prepared = (dt, rule.order)
        h_base = rule.base(*self.films[: rule.order])
        step = StepTerms.of_step(op, rule, self.mass, h_base)
        b = self._with_speed(speed)
        tol = max(self.tol, 10.0 * self._eps_h_M * rule.weight_sum_abs / (rule.flow_dt * self.scales[1]))
        P, h_o, s, it, _, ok = damped_newton(b, self.P.copy(), float(guess[2]), load, self.scales, 1.0, tol=tol,
                                             max_iter=self.max_newton, step=step)
        if not ok:
            return None
        leak = b.mesh.symmetry_factor * float(np.sum(step.S @ P + step.l0)) if b.pad.drained else 0.0
        squeeze = self._mass_all @ (s.h - h_base) / rule.flow_dt
        return _record(b, P, h_o, s.h, dt, rule, load, speed, leak, it, squeeze, pending=(P, s.h))

    def accept(self, step: StepState) -> None:
        if self._prepared != (step.dt, step.rule.order):  # a later trial was prepared (the contact search)
            self.stepper.prepare(step.dt, step.rule.order)
        P, h = step.pending
        self.stepper.accept(P)
        self.films = ((h,) + self.films)[:MAX_ORDER]
        self.P = P


def finite_start(model, case, W0: float, U0: float, W_max: float, U_max: float, steady=None):
    """(the step system, the starting record) of a finite flexible pad's history from W0 (N), U0 (m/s)."""
    num = case.numerics
    f = model.bearing.film
    b0 = replace(model.bearing, film=FilmProperties(f.viscosity, U0, f.slip_length))
    if steady is None or W0 != case.operation.load or U0 != case.operation.speed:
        steady = solve_flexible_width_steady(b0, W0, tol=num.newton_tol, max_iter=num.max_newton)
    system = FiniteFlexibleHistoryStepper(b0, steady, newton_tol=num.newton_tol, max_newton=num.max_newton,
                                          load_scale=max(W_max, W0), speed_scale=max(U_max, U0))
    fm = b0.mesh
    squeeze = np.zeros(fm.basis.N)
    start = _record(b0, steady.P_dofs[fm.free], steady.h_o, steady.h_dofs, 0.0, StepRule.euler(1.0), W0, U0,
                    steady.leakage, 0, squeeze, pending=None)
    return system, start
