"""Flexible pads coupled to the film: the condensed system and the steady state (SPEC §3–§6).

The pad is linear, so it is condensed onto the film nodes (its top vertices).  Over
any one step (or at steady state) the pad model gives an affine interface map

    u_y = A_u P + b_u,     flux = A_f P + b_f      (pad → film positive),

(:class:`porolube.pad.poroviscoelastic.InterfaceOperator`).  The film's leakage into
the pad is L = −flux, and the film thickness is h = h_o + m(1 − x/L) − u_y.  The
remaining unknowns are the interior film pressures P_1 … P_{N−1} and h_o, and the
equations are the film's control-volume mass balances plus the load balance:

    R(P, h_o) = film_residual(P, h(P, h_o), ∂h/∂t, L(P)),   vᵀP − W = 0.

The exact Jacobian follows by the chain rule from the film's exact derivatives,

    ∂R/∂P = R_P − (R_h + R_ḣ/Δt) A_u − R_L A_f,   ∂R/∂h_o = Σ R_h (+ R_ḣ/Δt),

dense (N−1) × (N−1) — N is 100–300, so a dense LU is a few milliseconds.  Newton runs
with a backtracking line search on ‖F‖₂ that also keeps the film open, and, when the
direct solve from the rigid solution fails, continuation in the pad compliance (A
scaled by s from 0 to 1) with step halving.

The load curve (pseudo-arclength continuation past folds) is in
:mod:`porolube.coupled.continuation`, the creep test in :mod:`porolube.coupled.flexible_creep`.

References
----------
SPEC §3 (film thickness), §4 (Reynolds, leakage, load balance), §5 (pad), §6 (steady
state), §7 (creep test); docs/theory.md, "Coupled flexible pad".
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg as la

from porolube.coupled.rigid import CAVITATION_MODELS, rigid_bearing
from porolube.coupled.steady import solve_steady, steady_summary
from porolube.errors import NoSteadyStateError, UserInputError
from porolube.film.reynolds import (
    FilmGrid,
    FilmProperties,
    face_flux,
    film_grid,
    film_jacobian,
    film_load,
    film_residual,
    film_thickness,
    fischer_burmeister,
    load_centre,
    shear_force,
    sub_ambient,
)
from porolube.pad.cache import SETUP_CACHE
from porolube.pad.mesh import PadMesh, pad_mesh
from porolube.pad.poroviscoelastic import InterfaceOperator, PadMaterial, PadState, PoroviscoelasticPad


# --------------------------------------------------------------------------- the bearing


@dataclass(frozen=True, eq=False)
class FlexibleBearing:
    """A rigid slider of fixed tilt over a flexible pad, discretised.

    Attributes
    ----------
    grid : FilmGrid — film nodes (the pad mesh's top vertices)
    film : FilmProperties — μ (Pa·s), U (m/s), slip length φ (m)
    tilt : float — m = h_i − h_i/a (m)
    length : float — L (m)
    pad : PoroviscoelasticPad — the finite-element pad (owns its factorisation cache)
    permeability : float — k (m²), for the rigid comparison bearing
    slip_coefficient : float — α_BJ (dimensionless)
    cavitation : str — "none" or "swift_stieber"
    """

    grid: FilmGrid
    film: FilmProperties
    tilt: float
    length: float
    pad: PoroviscoelasticPad
    permeability: float
    slip_coefficient: float
    cavitation: str = "none"

    def __post_init__(self) -> None:
        if self.cavitation not in CAVITATION_MODELS:
            raise UserInputError(f"numerics.cavitation must be one of {CAVITATION_MODELS}, got {self.cavitation!r}")
        if not (self.tilt > 0 and self.length > 0):
            raise UserInputError("geometry: the tilt and the length must be positive (m)")

    @property
    def pad_mesh(self) -> PadMesh:
        return self.pad.pad_mesh

    def slider_gap(self, h_o: float) -> np.ndarray:
        """h_s = h_o + m(1 − x/L) at the film nodes (m)."""
        return film_thickness(self.grid.x, h_o, self.tilt, self.length)

    def full_pressure(self, P_interior: np.ndarray) -> np.ndarray:
        """Nodal pressure with the two ambient end nodes added (Pa)."""
        P = np.zeros(self.grid.n_nodes)
        P[1:-1] = P_interior
        return P


def default_first_dx(length: float, nx: int) -> float:
    """Smallest x cell at the walls when the case leaves it unset (m).

    The load is carried by a pressure spike at the glued outlet corner and the pore
    pressure has boundary layers at both drained walls: a porous pad's h_o and its early
    creep depend on the wall cell far more than on nx (docs/validation.md, "Flexible
    pads").  The wall cell is 1e-4 L (80/nx)² (2.5 µm for L = 25 mm at nx = 80), so refining
    nx refines the corners with it, never more than L/(8 nx) and never less than 1e-5 L.
    (An earlier floor of 2e-4 L came from scikit-fem's inverse isoparametric map failing on
    µm facets next to x = L; the top operators are now assembled with that wall at x = 0.)
    """
    return max(1e-5 * length, min(1e-4 * length * (80.0 / nx) ** 2, length / (8.0 * nx)))


def default_first_dy(height: float, ny: int) -> float:
    """Smallest y cell at the surface when the case leaves it unset: H/(6 ny) (m)."""
    return height / (6.0 * ny)


def flexible_bearing(
    *,
    length: float,
    pad_height: float,
    tilt: float,
    viscosity: float,
    speed: float,
    material: PadMaterial,
    slip_coefficient: float = 0.1,
    nx: int = 80,
    ny: int = 24,
    first_dx: float | None = None,
    first_dy: float | None = None,
    cavitation: str = "none",
    operators=None,
    setup_cache=SETUP_CACHE,
) -> FlexibleBearing:
    """Build a flexible-pad bearing from plain numbers (SI).

    Parameters
    ----------
    length : float — pad length L (m)
    pad_height : float — pad height H (m)
    tilt : float — fixed tilt m (m)
    viscosity : float — lubricant (and pore fluid) viscosity μ (Pa·s)
    speed : float — slider speed U (m/s)
    material : PadMaterial — E0 (Pa), ν0, Prony series, k (m²), saturated
    slip_coefficient : float — Beavers–Joseph α_BJ (dimensionless), > 0
    nx, ny : int — pad cells along x and through y
    first_dx, first_dy : float, optional — smallest cells at the walls and the surface (m);
        default :func:`default_first_dx`, :func:`default_first_dy`
    cavitation : str — "none" or "swift_stieber"
    operators : PadOperators, optional — operators already assembled on the same mesh
        (they do not depend on the material, so sweeps over E0 or k can share them)
    setup_cache : SetupCache or None — the pad's operators and modal set-up are looked up here
        by value and kept for later bearings on the same mesh and moduli (sweeps over W, U, μ
        or k; :mod:`porolube.pad.cache`); None computes them for this bearing alone

    Returns
    -------
    FlexibleBearing

    References
    ----------
    SPEC §3–§5.
    """
    if slip_coefficient <= 0:
        raise UserInputError(f"pad.slip_coefficient must be > 0, got {slip_coefficient!r}")
    first_dx = default_first_dx(length, nx) if first_dx is None else first_dx
    first_dy = default_first_dy(pad_height, ny) if first_dy is None else first_dy
    mesh = pad_mesh(length, pad_height, nx, ny, first_dx=first_dx, first_dy=first_dy)
    k = material.permeability if material.saturated else 0.0
    slip = float(np.sqrt(k) / slip_coefficient) if k > 0 else 0.0
    return FlexibleBearing(
        grid=film_grid(mesh.x_nodes),
        film=FilmProperties(viscosity=viscosity, speed=speed, slip_length=slip),
        tilt=tilt,
        length=length,
        pad=PoroviscoelasticPad(mesh, material, operators=operators, setup_cache=setup_cache),
        permeability=float(k),
        slip_coefficient=float(slip_coefficient),
        cavitation=cavitation,
    )


def rigid_counterpart(bearing: FlexibleBearing):
    """The rigid-pad bearing with the same film grid, k and slip (for comparisons and start values)."""
    pm = bearing.pad_mesh
    dx = np.diff(pm.x_nodes)
    dy = np.diff(pm.y_nodes)
    return rigid_bearing(
        length=bearing.length,
        pad_height=pm.height,
        tilt=bearing.tilt,
        viscosity=bearing.film.viscosity,
        speed=bearing.film.speed,
        permeability=bearing.permeability,
        slip_coefficient=bearing.slip_coefficient,
        nx=pm.n_cells_x,
        ny=pm.n_cells_y,
        first_dx=float(dx.min()) if dx.max() > dx.min() * (1 + 1e-9) else None,
        first_dy=float(dy.min()) if dy.max() > dy.min() * (1 + 1e-9) else None,
        cavitation=bearing.cavitation,
    )


# --------------------------------------------------------------------------- one coupled system


@dataclass(frozen=True, eq=False)
class CoupledSystem:
    """Scaled residual and exact Jacobian of the condensed film–pad equations at one state.

    Attributes
    ----------
    F : ndarray — [R/q_s; (vᵀP − W)/W] (dimensionless), length N
    J : ndarray — ∂F/∂[P/P_s; h_o/h_s] (dimensionless), N × N, dense
    h : ndarray — nodal film thickness (m)
    P : ndarray — nodal pressure with the ends (Pa)
    u_y : ndarray — surface displacement (m)
    leak : ndarray — nodal flow into the pad (m²/s; for the instantaneous kind, m²)
    """

    F: np.ndarray
    h: np.ndarray
    P: np.ndarray
    u_y: np.ndarray
    leak: np.ndarray
    jacobian: Callable[[], np.ndarray] = field(repr=False, compare=False)

    @functools.cached_property
    def J(self) -> np.ndarray:
        """∂F/∂[P/P_s; h_o/h_s], built on first use: a line-search trial or a converged
        state never needs it."""
        return self.jacobian()


@dataclass(frozen=True)
class Scales:
    """Unknown and equation scales that make the Newton system O(1).

    Attributes
    ----------
    pressure : float — W/L (Pa)
    height : float — h_o guess (m)
    flux : float — U h_o guess (m²/s)
    load : float — W (N/m)
    """

    pressure: float
    height: float
    flux: float
    load: float


def coupled_system(
    bearing: FlexibleBearing,
    op: InterfaceOperator,
    P_int: np.ndarray,
    h_o: float,
    load: float,
    scales: Scales,
    *,
    compliance: float = 1.0,
    dt: float | None = None,
    h_prev: np.ndarray | None = None,
) -> CoupledSystem:
    """Evaluate the condensed system for one steady solve or one backward-Euler step.

    Parameters
    ----------
    bearing : FlexibleBearing
    op : InterfaceOperator — the pad's steady or one-step map
    P_int : ndarray — interior nodal pressures (Pa)
    h_o : float — slider height (m)
    load : float — W to carry (N/m)
    scales : Scales
    compliance : float — s ∈ [0, 1] multiplying the pad's response (continuation; 1 = the pad)
    dt : float, optional — step (s); None for the steady state (∂h/∂t = 0)
    h_prev : ndarray, optional — nodal film at the start of the step (m), needed with dt

    Returns
    -------
    CoupledSystem

    Raises
    ------
    UserInputError — from the film kernels when h ≤ 0 somewhere (the caller turns this
        into a line-search cut or a "film closes" error)

    References
    ----------
    SPEC §3, §4.
    """
    grid, film = bearing.grid, bearing.film
    n = grid.n_nodes
    P = bearing.full_pressure(P_int)
    A_u = compliance * op.matrix[:n]
    A_f = compliance * op.matrix[n:]
    u_y = A_u @ P + compliance * op.offset[:n]
    flux = A_f @ P + compliance * op.offset[n:]
    leak = -flux
    h = bearing.slider_gap(h_o) - u_y
    if dt is None:
        hdot = np.zeros(n)
    else:
        hdot = (h - h_prev) / dt
    R = film_residual(P, h, hdot, leak, grid, film)
    weights = grid.volume[1:n - 1]
    fb = None
    if bearing.cavitation == "swift_stieber":
        F_R, *fb = fischer_burmeister(P_int / scales.pressure, R / scales.flux)
    else:
        F_R = R / scales.flux
    F = np.concatenate([F_R, [(weights @ P_int - load) / scales.load]])

    def jacobian() -> np.ndarray:
        return _coupled_jacobian(bearing, P, h, A_u, A_f, scales, dt, fb)

    return CoupledSystem(F=F, h=h, P=P, u_y=u_y, leak=leak, jacobian=jacobian)


def _coupled_jacobian(bearing, P, h, A_u, A_f, scales, dt, fb) -> np.ndarray:
    """The exact Jacobian of :func:`coupled_system`'s F (module docstring); ``fb`` holds the
    Fischer–Burmeister derivatives (∂ψ/∂P̂, ∂ψ/∂R̂) of a Swift–Stieber film, else None."""
    grid, film = bearing.grid, bearing.film
    n = grid.n_nodes
    jac = film_jacobian(P, h, grid, film)
    # kept sparse (banded): a dense dh @ A_u is a threaded BLAS product on this size, whose
    # idle threads slow the pad solves on a shared machine (docs/performance.md)
    dh = jac.dh if dt is None else (jac.dh + jac.dhdot / dt).tocsr()
    inner = slice(1, n - 1)
    dR_dP = jac.dP.toarray() - np.asarray(dh @ A_u[:, inner]) - A_f[inner, inner]  # leak = −flux
    dR_dho = np.asarray(dh.sum(axis=1)).ravel()
    weights = grid.volume[inner]
    if fb is not None:
        da, db = fb
        dR_dP = db[:, None] * dR_dP + np.diag(da * scales.flux / scales.pressure)
        dR_dho = db * dR_dho
    J = np.zeros((n - 1, n - 1))
    J[:-1, :-1] = dR_dP * (scales.pressure / scales.flux)
    J[:-1, -1] = dR_dho * (scales.height / scales.flux)
    J[-1, :-1] = weights * (scales.pressure / scales.load)
    return J


# --------------------------------------------------------------------------- Newton


@dataclass(frozen=True)
class NewtonReport:
    """Counters of one Newton solve.

    Attributes
    ----------
    success : bool
    message : str
    iterations : int
    factorizations : int — dense LU factorisations
    residual_history : tuple of float — ‖F‖∞ after each iteration (dimensionless)
    """

    success: bool
    message: str
    iterations: int
    factorizations: int
    residual_history: tuple[float, ...]


#: A Newton update this small (in scaled unknowns, O(1)) with ‖F‖∞ within _FLOOR_FACTOR of the
#: tolerance is taken as convergence to the round-off floor (the system is ill-conditioned near a fold).
_STAGNATION_STEP = 1e-11
_FLOOR_FACTOR = 100.0
#: multiple of the squeeze term's round-off that floors a creep step's Newton tolerance
_ROUNDOFF_SAFETY = 20.0
#: Newton iterations allowed per compliance-continuation step before the step is halved
_CONTINUATION_ITERATIONS = 12


def newton_solve(
    evaluate: Callable[[np.ndarray, float], CoupledSystem],
    P_int: np.ndarray,
    h_o: float,
    scales: Scales,
    *,
    tol: float,
    max_iter: int,
) -> tuple[np.ndarray, float, CoupledSystem, NewtonReport]:
    """Damped Newton on the scaled system with a backtracking line search on ‖F‖₂.

    A trial point where the film would close (h ≤ 0) is treated as a failed trial and the
    step is halved, so the iterates keep h > 0.

    Returns
    -------
    (P_int (Pa), h_o (m), CoupledSystem at the solution, NewtonReport); ``success`` False
    (with the reason) when it did not converge — the caller decides what to do.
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
            dz = -la.lu_solve(la.lu_factor(s.J, check_finite=False), s.F, check_finite=False)
        except (la.LinAlgError, ValueError):
            return P_int, h_o, s, NewtonReport(False, "singular Jacobian", it, n_lu, tuple(history))
        n_lu += 1
        dP, dh = dz[:-1] * scales.pressure, dz[-1] * scales.height
        if np.max(np.abs(dz)) <= _STAGNATION_STEP and history[-1] <= _FLOOR_FACTOR * tol:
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
            if history[-1] <= _FLOOR_FACTOR * tol:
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


# --------------------------------------------------------------------------- steady state


@dataclass(frozen=True, eq=False)
class FlexibleSteadyResult:
    """A steady operating state of a flexible-pad bearing (SPEC §6).

    Attributes
    ----------
    success : bool
    message : str
    iterations : int — Newton iterations (all stages)
    lu_factorizations : int — dense LU factorisations (all stages)
    residual_history : tuple of float — ‖F‖∞ of the final Newton stage (dimensionless)
    strategy : str — "direct", "compliance continuation" or "load continuation"
    load : float — W carried, ∫ P dx (N/m)
    h_o : float — outlet film thickness (m)
    x : ndarray — film nodes (m)
    P : ndarray — nodal film pressure (Pa)
    h : ndarray — nodal film thickness (m)
    u_y : ndarray — surface displacement (m), compression negative
    leak : ndarray — nodal flow from the film into the pad (m²/s)
    load_centre : float — ∫ x P dx / W (m)
    min_film : float — minimum film thickness (m)
    inlet_flow, outlet_flow : float — flux through the first and last cells (m²/s)
    leakage : float — flow into the pad through the film's control volumes (m²/s)
    friction : float — shear force on the slider (N/m)
    min_pressure : float — min P (Pa); negative means sub-ambient
    subambient_length : float — length with P < 0 (m)
    pad_state : PadState — the relaxed, steady pad (displacement, pore pressure, zero history)
    pore_pressure : ndarray or None — nodal pore pressure on the pad mesh vertices (Pa); None for a dry pad
    """

    success: bool
    message: str
    iterations: int
    lu_factorizations: int
    residual_history: tuple[float, ...]
    strategy: str
    load: float
    h_o: float
    x: np.ndarray
    P: np.ndarray
    h: np.ndarray
    u_y: np.ndarray
    leak: np.ndarray
    load_centre: float
    min_film: float
    inlet_flow: float
    outlet_flow: float
    leakage: float
    friction: float
    min_pressure: float
    subambient_length: float
    pad_state: PadState = field(repr=False)
    pore_pressure: np.ndarray | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json); the rigid keys plus the pad's."""
        return {
            **steady_summary(self),
            "strategy": self.strategy,
            "max_deflection_m": float(-self.u_y.min()) if self.u_y.size else 0.0,
        }


def _scales(bearing: FlexibleBearing, load: float, h_guess: float) -> Scales:
    return Scales(pressure=load / bearing.length, height=h_guess, flux=abs(bearing.film.speed) * h_guess, load=load)


def _rigid_start(bearing: FlexibleBearing, load: float) -> tuple[np.ndarray, float]:
    rs = solve_steady(rigid_counterpart(bearing), load)
    return rs.P[1:-1].copy(), rs.h_o


def solve_flexible_steady(
    bearing: FlexibleBearing,
    load: float,
    *,
    tol: float = 1e-10,
    max_iter: int = 50,
    initial: tuple[np.ndarray, float] | None = None,
) -> FlexibleSteadyResult:
    """Load-controlled steady state with the relaxed, steadily draining pad (SPEC §6).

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
    SPEC §6.
    """
    if not (np.isfinite(load) and load > 0):
        raise UserInputError(f"operation.load must be positive (N/m), got {load!r}")
    op = bearing.pad.steady_operator()
    P0, h0 = initial if initial is not None else _rigid_start(bearing, load)
    scales = _scales(bearing, load, h0)
    iters, lus = 0, 0

    def solve_at(s: float, P, h, iterations=max_iter):
        ev = lambda P_, h_: coupled_system(bearing, op, P_, h_, load, scales, compliance=s)  # noqa: E731
        return newton_solve(ev, np.asarray(P, dtype=float), float(h), scales, tol=tol, max_iter=iterations)

    P, h, sys_, rep = solve_at(1.0, P0, h0)
    iters, lus = rep.iterations, rep.factorizations
    strategy = "direct"
    if not rep.success:
        strategy = "compliance continuation"
        P, h = _rigid_start(bearing, load) if initial is not None else (P0, h0)
        s, ds = 0.0, 0.25
        ok = True
        while s < 1.0:
            s_try = min(1.0, s + ds)
            # a continuation step that needs many iterations is better halved
            P2, h2, sys2, rep = solve_at(s_try, P, h, min(max_iter, _CONTINUATION_ITERATIONS))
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
            from porolube.coupled.continuation import load_curve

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
