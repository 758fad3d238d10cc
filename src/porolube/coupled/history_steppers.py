"""One implicit step of a bearing under a prescribed load W and speed U, for each kind of pad.

A history run (:mod:`porolube.coupled.history`) generalises the creep test: at the end of
every step the load W(t) and the speed U(t) are prescribed, and the slider height follows
from the load balance with the film's squeeze, the leakage into the pad and the pad's memory.
Each pad kind supplies a step system with the same two calls:

* ``solve(dt, order, W, U, guess)`` — the state at the end of a step of length dt (s) with
  the variable-step BDF of that order (:class:`porolube.pad.stepping.StepRule`), or None when
  Newton fails; it changes nothing;
* ``accept(step)`` — make that state the current one.

:class:`RigidHistoryStepper` carries h_o only (a rigid pad has no memory; its porous pad's
Darcy flow is instantaneous).  Its film lives on its own nodes, graded so that the film
thickness of the slider, h_o + m(1 − x/L), is geometric between the inlet and the outlet:
cells of equal *relative* film change, which follow the outlet zone where a squeeze film's
pressure sits as h_o → 0 (the nodes are rebuilt as h_o moves: every step for an impermeable
pad, when h_o has moved by 25 % for a porous one, whose condensed pad is rebuilt with them).
:class:`FlexibleHistoryStepper` reuses the creep test's pad steppers
(:meth:`PoroviscoelasticPad.creep_stepper`: modal, scaled or full-field) and the condensed
film–pad system of :func:`porolube.coupled.flexible.coupled_system`.

U enters the film's wedge term only (:class:`porolube.film.reynolds.FilmProperties`); with
U = 0 the film is pure squeeze, which drains into a porous pad too.

References
----------
docs/theory.md ("Rigid pads", "Coupled flexible pad"); docs/transient.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from porolube.coupled.bearing import Scales
from porolube.coupled.flexible import ROUNDOFF_SAFETY, FlexibleBearing, coupled_system
from porolube.coupled.newton import newton_solve
from porolube.coupled.rigid import BorderedLU, RigidBearing
from porolube.coupled.steady import newton_step_system
from porolube.film.reynolds import FilmProperties, face_flux, film_grid, shear_force
from porolube.pad.stepping import MAX_ORDER, StepRule

__all__ = ["StepState", "RigidHistoryStepper", "FlexibleHistoryStepper", "outlet_graded_nodes",
           "REGRID_RATIO"]

#: A porous rigid pad's film nodes (and its condensed pad) are rebuilt when h_o has moved by this factor.
REGRID_RATIO = 1.25


def outlet_graded_nodes(length: float, tilt: float, h_o: float, cells: int) -> np.ndarray:
    """Film nodes (m) on [0, L] at which the slider gap h_o + m(1 − x/L) is geometric from h_i to h_o.

    Cell i spans a fixed ratio (h_i/h_o)^(1/cells) of film thickness: for h_i/h_o = 2.2 (the
    reference steady state) the cells differ by 0.8 % from uniform; at h_o = 0.5 µm they shrink
    from 1.2 mm at the inlet to 15 µm at the outlet, where a squeeze film's pressure sits.
    """
    h_i = h_o + tilt
    hs = np.geomspace(h_i, h_o, cells + 1)
    x = length * (h_i - hs) / tilt
    x[0], x[-1] = 0.0, length
    return x


@dataclass(frozen=True, eq=False)
class StepState:
    """The end of one solved step (not yet accepted).

    Attributes
    ----------
    dt : float — step length (s)
    rule : StepRule — its rate formula
    load, speed : float — W (N/m) and U (m/s) prescribed at its end
    h_o : float — slider height (m)
    x, P, h, u_y, leak : ndarray — film nodes (m), nodal pressure (Pa), film (m), surface
        displacement (m, zeros on a rigid pad), nodal flow into the pad (m²/s)
    friction : float — shear force on the slider (N/m)
    inlet_flow, outlet_flow : float — flux through the first and last cells (m²/s)
    iterations : int — Newton iterations
    factorizations : int — LU factorisations
    pore_load_share : float or None — ∫∫ p dA / (H W), the depth-mean share of the load the pore
        fluid carries (None where it is not computed)
    """

    dt: float
    rule: StepRule
    load: float
    speed: float
    h_o: float
    x: np.ndarray
    P: np.ndarray
    h: np.ndarray
    u_y: np.ndarray
    leak: np.ndarray
    friction: float
    inlet_flow: float
    outlet_flow: float
    iterations: int
    factorizations: int
    pore_load_share: float | None = None
    pending: object = field(default=None, repr=False)

    @property
    def min_film(self) -> float:
        return float(self.h.min())

    @property
    def leakage(self) -> float:
        """Σ flow into the pad over the film's interior control volumes (m²/s)."""
        return float(np.sum(self.leak[1:-1]))


def _finish(bearing, film, P, h, dt, rule, load, speed, h_o, u_y, leak, rep, share=None, pending=None):
    q = face_flux(P, h, bearing.grid, film)
    return StepState(dt=dt, rule=rule, load=load, speed=speed, h_o=float(h_o), x=bearing.grid.x, P=P, h=h,
                     u_y=u_y, leak=leak, friction=shear_force(P, h, bearing.grid, film), inlet_flow=float(q[0]),
                     outlet_flow=float(q[-1]), iterations=rep.iterations, factorizations=rep.factorizations,
                     pore_load_share=share, pending=pending)


@dataclass(frozen=True, eq=False)
class _BorderedSystem:
    """One evaluation of the rigid bordered system, for :func:`newton_solve`."""

    F: np.ndarray
    h: np.ndarray
    blocks: tuple = field(repr=False)

    def newton_step(self) -> np.ndarray:
        return -BorderedLU(*self.blocks).solve(self.F)


def _area_weights(mesh) -> np.ndarray:
    """Lumped vertex areas of a quadrilateral mesh (m²): Σ_j w_j p_j = ∫ p dA for bilinear p to O(h²)."""
    p, t = mesh.p, mesh.t
    x, y = p[0, t], p[1, t]
    area = 0.5 * np.abs((x[0] - x[2]) * (y[1] - y[3]) - (x[1] - x[3]) * (y[0] - y[2]))
    w = np.zeros(p.shape[1])
    np.add.at(w, t.ravel(), np.repeat(area[None, :] / 4.0, 4, axis=0).ravel())
    return w


class RigidHistoryStepper:
    """Steps of a rigid-pad bearing under prescribed W and U (module docstring).

    Parameters
    ----------
    bearing : RigidBearing — the case's bearing (its film properties, tilt and pad)
    h_o : float — the slider height of the starting steady state (m)
    cells : int — film cells
    permeability, slip_coefficient, pad_height, ny, first_dy : the porous pad to rebuild on new nodes
    scales : Scales — Newton scales (fixed for the run)
    newton_tol : float, max_newton : int
    """

    def __init__(self, bearing: RigidBearing, h_o: float, cells: int, *, permeability: float = 0.0,
                 pad_height: float = 1.0, ny: int = 1, first_dy: float | None = None, scales: Scales,
                 newton_tol: float, max_newton: int):
        self.base = bearing
        self.cells = int(cells)
        self.k, self.H, self.ny, self.first_dy = permeability, pad_height, ny, first_dy
        self.scales, self.tol, self.max_newton = scales, newton_tol, max_newton
        self.times: tuple[float, ...] = (0.0,)
        self.heights: tuple[float, ...] = (float(h_o),)
        self.regrids = 0
        self._grid_h = None
        self._bearing = None
        self._weights = None
        self.bearing_at(h_o)

    def bearing_at(self, h_ref: float) -> RigidBearing:
        """The bearing on nodes graded for the slider height h_ref (m), rebuilt only when needed."""
        porous = self.k > 0
        if self._bearing is not None and (not porous and h_ref == self._grid_h or porous and
                                          1.0 / REGRID_RATIO <= h_ref / self._grid_h <= REGRID_RATIO):
            return self._bearing
        b = self.base
        x = outlet_graded_nodes(b.length, b.tilt, h_ref, self.cells)
        pad = None
        if porous:
            from porolube.pad.darcy import rigid_porous_pad
            from porolube.pad.mesh import PadMesh, graded_nodes
            from skfem import MeshQuad

            H = self.H
            y = (graded_nodes(-H, 0.0, self.ny, self.first_dy, "stop") if self.first_dy
                 else np.linspace(-H, 0.0, self.ny + 1))
            tx, ty = 1e-9 * b.length, 1e-9 * H
            mesh = MeshQuad.init_tensor(x, y).with_boundaries({
                "top": lambda p: np.abs(p[1]) < ty, "bottom": lambda p: np.abs(p[1] + H) < ty,
                "left": lambda p: np.abs(p[0]) < tx, "right": lambda p: np.abs(p[0] - b.length) < tx})
            pad = rigid_porous_pad(PadMesh(mesh=mesh, x_nodes=x, y_nodes=y, length=b.length, height=H),
                                   self.k, b.film.viscosity)
            self._weights = _area_weights(mesh)
            self.regrids += self._bearing is not None
        self._bearing = RigidBearing(grid=film_grid(x), film=b.film, tilt=b.tilt, length=b.length, pad=pad,
                                     cavitation=b.cavitation)
        self._grid_h = h_ref
        return self._bearing

    @property
    def bearing(self) -> RigidBearing:
        return self._bearing

    def pore_load_share(self, P: np.ndarray, load: float) -> float | None:
        """∫∫ p dA / (H W) of the porous pad under the nodal film pressure P (Pa); None if impermeable."""
        if self._bearing.pad is None or not load > 0:
            return None
        return float(self._weights @ self._bearing.pad.pore_pressure(P)) / (self.H * load)

    def start_steady(self, load: float):
        """The steady state at ``load`` (N/m) on nodes graded for its own h_o (solved twice: the
        nodes follow the first solution); the run starts from it."""
        from porolube.coupled.steady import solve_steady

        st = solve_steady(self._bearing, load, tol=self.tol, max_iter=self.max_newton)
        self._bearing = None
        self.bearing_at(st.h_o)
        st = solve_steady(self._bearing, load, tol=self.tol, max_iter=self.max_newton,
                          initial=(np.interp(self._bearing.grid.x, st.x, st.P)[1:-1], st.h_o))
        self.heights, self.times = (float(st.h_o),), (0.0,)
        self.regrids = 0
        return st

    def solve(self, dt: float, order: int, load: float, speed: float, guess) -> StepState | None:
        """The end of a step of length dt (s) to W = ``load`` (N/m), U = ``speed`` (m/s); None if Newton fails.

        ``guess`` is (x (m), P (Pa), h_o (m)) of a predicted end state.
        """
        k = min(max(order, 1), len(self.times))
        past = tuple(t0 - t1 for t0, t1 in zip(self.times[:k - 1], self.times[1:k]))
        rule = StepRule.bdf(dt, past)
        base_h = rule.base(*self.heights[:rule.order])
        x_g, P_g, h_g = guess
        h_g = max(float(h_g), 0.5 * self.heights[0])
        bearing = self.bearing_at(h_g if self.k == 0 else self.heights[0])
        film = replace(bearing.film, speed=speed)
        b = replace(bearing, film=film)
        P0 = np.interp(b.grid.x, x_g, P_g)[1:-1]
        a0 = 1.0 / rule.flow_dt
        sc = self.scales

        def evaluate(P, h):
            F, blocks = newton_step_system(b, P, h, (h - base_h) * a0, load, sc, hdot_dh=a0)
            return _BorderedSystem(F=F, h=b.slider_gap(h), blocks=blocks)

        P, h_o, _, rep = newton_solve(evaluate, P0, h_g, sc, tol=self.tol, max_iter=self.max_newton)
        if not rep.success:
            P, h_o, _, rep = newton_solve(evaluate, P0, self.heights[0], sc, tol=self.tol, max_iter=self.max_newton)
        if not rep.success:
            return None
        full = b.full_pressure(P)
        h = b.slider_gap(h_o)
        leak = b.leakage(full)
        return _finish(b, film, full, h, dt, rule, load, speed, h_o, np.zeros_like(h), leak, rep,
                       self.pore_load_share(full, load))

    def accept(self, step: StepState) -> None:
        self.times = ((self.times[0] + step.dt,) + self.times)[:MAX_ORDER]
        self.heights = ((step.h_o,) + self.heights)[:MAX_ORDER]


class FlexibleHistoryStepper:
    """Steps of a flexible-pad bearing under prescribed W and U, with the creep test's pad steppers.

    Parameters
    ----------
    bearing : FlexibleBearing
    steady : FlexibleSteadyResult — the starting state (its pad state)
    scales : Scales — Newton scales (fixed for the run)
    newton_tol : float, max_newton : int
    """

    def __init__(self, bearing: FlexibleBearing, steady, *, scales: Scales, newton_tol: float, max_newton: int):
        self.bearing = bearing
        self.stepper = bearing.pad.creep_stepper(steady.pad_state)
        self.scales, self.tol, self.max_newton = scales, newton_tol, max_newton
        self.films: tuple[np.ndarray, ...] = (steady.h.copy(),)
        V = bearing.grid.volume[1:-1]
        self._eps_h_V = np.finfo(float).eps * float(np.max(steady.h) * np.max(V))
        self._films_by_speed: dict[float, FlexibleBearing] = {}
        self._prepared: tuple | None = None

    def _with_speed(self, speed: float) -> FlexibleBearing:
        b = self._films_by_speed.get(speed)
        if b is None:
            b = replace(self.bearing, film=FilmProperties(self.bearing.film.viscosity, speed,
                                                          self.bearing.film.slip_length))
            if len(self._films_by_speed) > 8:
                self._films_by_speed.clear()
            self._films_by_speed[speed] = b
        return b

    def solve(self, dt: float, order: int, load: float, speed: float, guess) -> StepState | None:
        """The end of a step of length dt (s) to W = ``load`` (N/m), U = ``speed`` (m/s); None if Newton fails.

        ``guess`` is (x (m), P (Pa), h_o (m)) of a predicted end state.
        """
        op, rule = self.stepper.prepare(dt, min(order, len(self.films)))
        self._prepared = (dt, rule.order)
        h_base = rule.base(*self.films[:rule.order])
        b = self._with_speed(speed)
        sc = self.scales
        _, P_g, h_g = guess

        def evaluate(P, h):
            return coupled_system(b, op, P, h, load, sc, dt=rule.flow_dt, h_prev=h_base)

        tol = max(self.tol, ROUNDOFF_SAFETY * self._eps_h_V * rule.weight_sum_abs / (rule.flow_dt * sc.flux))
        P, h_o, s, rep = newton_solve(evaluate, np.asarray(P_g)[1:-1], h_g, sc, tol=tol, max_iter=self.max_newton)
        if not rep.success:
            return None
        return _finish(b, b.film, s.P, s.h, dt, rule, load, speed, h_o, s.u_y, s.leak, rep, None, pending=s)

    def accept(self, step: StepState) -> None:
        if self._prepared != (step.dt, step.rule.order):  # a later trial was prepared (the contact search)
            self.stepper.prepare(step.dt, step.rule.order)
        self.stepper.accept(step.P)
        self.films = ((step.h,) + self.films)[:MAX_ORDER]
