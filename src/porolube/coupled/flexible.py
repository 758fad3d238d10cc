"""Flexible pads coupled to the film: the condensed system and the steady state (docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions", "Steady state").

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
docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions", "Steady state", "Creep test", "Coupled flexible pad".
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg as la

from porolube.coupled.bearing import Scales, SliderBearing, bearing_scales
from porolube.coupled.rigid import rigid_bearing
from porolube.coupled.steady import solve_steady
from porolube.errors import UserInputError
# FilmGrid: the annotation of SliderBearing's inherited field, resolved here by the API reference
from porolube.film.reynolds import FilmGrid, FilmProperties, film_grid, film_jacobian, film_residual, fischer_burmeister
from porolube.pad.cache import SETUP_CACHE
from porolube.pad.corner_mesh import corner_mesh, corner_spec
from porolube.pad.mesh import PadMesh, pad_mesh
from porolube.pad.mesh_defaults import default_first_dx, default_first_dy
from porolube.pad.poroviscoelastic import InterfaceOperator, PadMaterial, PoroviscoelasticPad

#: multiple of the squeeze term's round-off that floors a creep step's Newton tolerance
ROUNDOFF_SAFETY = 20.0


# --------------------------------------------------------------------------- the bearing


@dataclass(frozen=True, eq=False)
class FlexibleBearing(SliderBearing):
    """A rigid slider of fixed tilt over a flexible pad, discretised.

    Attributes
    ----------
    grid, film, tilt, length, cavitation : as :class:`SliderBearing`
    pad : PoroviscoelasticPad — the finite-element pad (owns its factorisation cache)
    permeability : float — k (m²), for the rigid comparison bearing
    slip_coefficient : float — α_BJ (dimensionless)
    """

    pad: PoroviscoelasticPad | None = None
    permeability: float = 0.0
    slip_coefficient: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.pad is None:
            raise UserInputError("a flexible-pad bearing needs its pad model")

    @property
    def pad_mesh(self) -> PadMesh:
        return self.pad.pad_mesh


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
    mesh: str = "walls",
    corner_cell: float | None = None,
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
    nx, ny : int — pad cells along x and through y (of the outer mesh, for a corner mesh)
    first_dx, first_dy : float, optional — smallest cells at the walls and the surface (m);
        default :func:`default_first_dx`, :func:`default_first_dy`; a corner mesh takes
        ``first_dx`` as its wall cell (default 1e-4 L · 80/nx) and has no ``first_dy``
        (its top cells are the wall cell)
    cavitation : str — "none" or "swift_stieber"
    operators : PadOperators, optional — operators already assembled on the same mesh
        (they do not depend on the material, so sweeps over E0 or k can share them)
    setup_cache : SetupCache or None — the pad's operators and modal set-up are looked up here
        by value and kept for later bearings on the same mesh and moduli (sweeps over W, U, μ
        or k; :mod:`porolube.pad.cache`); None computes them for this bearing alone
    mesh : {"walls", "corner"} — a tensor mesh graded toward both walls and the surface, or
        one graded toward the walls with a geometric patch at the outlet corner
        (:mod:`porolube.pad.corner_mesh`)
    corner_cell : float, optional — the corner patch's core cell (m); default 1e-7 L · 80/nx

    Returns
    -------
    FlexibleBearing

    References
    ----------
    docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions".
    """
    if slip_coefficient <= 0:
        raise UserInputError(f"pad.slip_coefficient must be > 0, got {slip_coefficient!r}")
    mesh = flexible_pad_mesh(length, pad_height, nx, ny, mesh=mesh, first_dx=first_dx, first_dy=first_dy,
                             corner_cell=corner_cell)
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


def flexible_pad_mesh(length: float, pad_height: float, nx: int, ny: int, *, mesh: str = "walls",
                      first_dx: float | None = None, first_dy: float | None = None,
                      corner_cell: float | None = None) -> PadMesh:
    """The pad mesh of a flexible bearing (see :func:`flexible_bearing` for the parameters)."""
    if mesh == "corner":
        return corner_mesh(corner_spec(length, pad_height, nx, ny, wall_cell=first_dx, corner_cell=corner_cell))
    if mesh != "walls":
        raise UserInputError(f"numerics.mesh must be 'corner' or 'walls', got {mesh!r}")
    first_dx = default_first_dx(length, nx) if first_dx is None else first_dx
    first_dy = default_first_dy(pad_height, ny) if first_dy is None else first_dy
    return pad_mesh(length, pad_height, nx, ny, first_dx=first_dx, first_dy=first_dy)


def flexible_bearing_from_case(case, operators=None) -> FlexibleBearing:
    """A :class:`FlexibleBearing` from a case (SI floats), with the case's mesh, graded by default.

    Parameters
    ----------
    case : porolube.io.case.Case — a flexible pad (``pad.kind = "flexible"``)
    operators : PadOperators, optional — assembled on the same mesh already (see
        :func:`flexible_bearing`)

    Raises
    ------
    UserInputError — a rigid pad
    """
    if case.pad.kind != "flexible":
        raise UserInputError(f"pad.kind = {case.pad.kind!r}: a flexible-pad bearing needs pad.kind = \"flexible\"")
    g, num = case.geometry, case.numerics
    return flexible_bearing(
        length=g.length,
        pad_height=g.pad_height,
        tilt=g.tilt,
        viscosity=case.lubricant.viscosity,
        speed=case.operation.speed,
        material=PadMaterial.from_case(case.pad, case.lubricant.viscosity),
        slip_coefficient=case.pad.slip_coefficient,
        nx=num.nx,
        ny=num.ny,
        first_dx=num.first_dx,
        first_dy=num.first_dy,
        cavitation=num.cavitation,
        operators=operators,
        mesh=num.mesh,
        corner_cell=num.corner_cell,
    )


def rigid_counterpart(bearing: FlexibleBearing):
    """The rigid-pad bearing with the same film grid, k and slip (for comparisons and start values)."""
    pm = bearing.pad_mesh
    if pm.patch is not None:  # a corner mesh: the rigid pad on the same mesh and film grid
        return rigid_bearing(
            length=bearing.length, pad_height=pm.height, tilt=bearing.tilt, viscosity=bearing.film.viscosity,
            speed=bearing.film.speed, permeability=bearing.permeability,
            slip_coefficient=bearing.slip_coefficient, cavitation=bearing.cavitation, pad_mesh=pm,
        )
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

    def newton_step(self) -> np.ndarray:
        """−J⁻¹F (scaled unknowns), one dense LU (:func:`porolube.coupled.newton.newton_solve`)."""
        return -la.lu_solve(la.lu_factor(self.J, check_finite=False), self.F, check_finite=False)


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
    docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation".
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


def rigid_start(bearing: FlexibleBearing, load: float) -> tuple[np.ndarray, float]:
    """(interior P (Pa), h_o (m)) of the rigid pad with the same k at ``load`` (N/m): a Newton start."""
    rs = solve_steady(rigid_counterpart(bearing), load)
    return rs.P[1:-1].copy(), rs.h_o

