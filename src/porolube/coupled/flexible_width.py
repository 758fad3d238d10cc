"""A flexible pad of finite width: the 2-D film over the relaxed, steady 3-D pad, load-controlled (docs/finite-width.md).

The steady state of the plane flexible pad (docs/theory.md, "Steady state") in 3-D: the film of
:mod:`porolube.film.reynolds2d` over the pad of :mod:`porolube.pad.elastic3d`, whose relaxed,
steady response is condensed onto the film's free DOFs as a compliance C (u_y = C P) and, for a
porous pad, the leakage operator S (L = S P).  The film thickness is the Q2 field

    h = h_o + m(1 − x/L) − u_y,

and the unknowns are the film pressures at the free DOFs and h_o, with the equations

    R(P, h_o) = A(h) P − b(h) + S P = 0,    2 ∫∫ P dA − W = 0

(a half model; Swift–Stieber cavitation as in the rigid finite pad, by the Fischer–Burmeister
function).  The exact Jacobian is ∂R/∂P = A + S − D C, ∂R/∂h_o = D 1, with D = ∂R/∂h
(:func:`porolube.film.reynolds2d_field.thickness_jacobian`), dense on the film's free DOFs.
Newton runs from the rigid finite pad with the same k, damped by backtracking on the residual
while the film stays open, and by continuation in the pad's compliance (C scaled by s from 0
to 1) where the direct solve fails.

The linear coefficients are those of the plane flexible pad (:func:`porolube.coupled.linear.flexible_linear_coefficients`):
K = −dW/dh_o the relaxed static stiffness along the steady branch (the exact coupled Jacobian),
and B = −∂W/∂ḣ_o the squeeze damping of the film on the deformed pad held still.

References
----------
docs/theory.md, "Steady state", "Pad equations and boundary conditions"; docs/finite-width.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la

from porolube.coupled.bearing import CAVITATION_MODELS
from porolube.coupled.rigid_width import (WidthLinear, WidthSteadyResult, mid_section, pressure_peak, probe_field,
                                          FiniteRigidBearing, solve_width_steady, width_cells_z)
from porolube.errors import NoSteadyStateError, UserInputError
from porolube.film.reynolds import FilmProperties, fischer_burmeister
from porolube.film.reynolds2d import FilmMesh2D, film_mesh_2d
from porolube.film.reynolds2d_field import film_forms_nodal, thickness_jacobian
from porolube.pad.poroviscoelastic3d import PoroviscoelasticPad3D
from porolube.pad.records import PadMaterial

__all__ = ["FiniteFlexibleBearing", "finite_flexible_bearing", "finite_flexible_bearing_from_case",
           "FlexibleWidthSteadyResult", "solve_flexible_width_steady", "flexible_width_linear", "FLEXIBLE_CELLS_X",
           "FLEXIBLE_CELLS_Y", "StepTerms", "damped_newton", "flexible_width_linearise"]

#: Q2 cells along x of a flexible finite pad's film at the default numerics.nx = 80 (in proportion to it).
FLEXIBLE_CELLS_X = 12
#: Hex2 cells through a flexible finite pad's depth at the default numerics.ny = 24 (in proportion to it).
FLEXIBLE_CELLS_Y = 4
#: The first Q2 cell at the inlet and outlet walls (fraction of L): the glued edges pin u_y = 0 under
#: the film, so h rises steeply from h_o there (docs/validation.md, "Finite-width flexible pad").
FIRST_CELL = 1e-3
#: The first Hex2 cell under the surface (fraction of L), geometric below: the same corner.
FIRST_CELL_Y = 4e-3
#: Newton iterations allowed per compliance-continuation step.
CONTINUATION_ITERATIONS = 12


@dataclass(frozen=True, eq=False)
class FiniteFlexibleBearing:
    """A rigid slider of fixed tilt over a relaxed flexible pad of finite width, discretised.

    Attributes
    ----------
    mesh : FilmMesh2D — the film's Q2 mesh (a half model by default)
    film : FilmProperties — μ (Pa·s), U (m/s), slip length φ (m)
    tilt, length, width : float — m, L and B (m)
    pad : PoroviscoelasticPad3D — the 3-D pad (its relaxed, steady compliance and a porous pad's leakage
        operator condensed on the film's free DOFs; its time steps for the creep test)
    cavitation : str — "none" or "swift_stieber"
    permeability, slip_coefficient, pad_height : float — k (m²), α_BJ, H (m): for the rigid start
    """

    mesh: FilmMesh2D
    film: FilmProperties
    tilt: float
    length: float
    width: float
    pad: PoroviscoelasticPad3D
    cavitation: str = "none"
    permeability: float = 0.0
    slip_coefficient: float = 0.1
    pad_height: float = 6.25e-3

    def __post_init__(self) -> None:
        if self.cavitation not in CAVITATION_MODELS:
            raise UserInputError(f"numerics.cavitation must be one of {CAVITATION_MODELS}, got {self.cavitation!r}")

    def deflection(self, P_free: np.ndarray, compliance: float = 1.0) -> np.ndarray:
        """u_y at every film DOF (m; compression negative) for the pressures at the free DOFs."""
        u = np.zeros(self.mesh.basis.N)
        u[self.mesh.free] = compliance * (self.pad.compliance @ P_free)
        return u

    def thickness(self, P_free: np.ndarray, h_o: float, compliance: float = 1.0) -> np.ndarray:
        """The film thickness at every film DOF (m)."""
        x = self.mesh.dof_x
        return h_o + self.tilt * (1.0 - x / self.length) - self.deflection(P_free, compliance)

    def full_pressure(self, P_free: np.ndarray) -> np.ndarray:
        P = np.zeros(self.mesh.basis.N)
        P[self.mesh.free] = P_free
        return P


def finite_flexible_bearing(*, length: float, width: float, tilt: float, speed: float, material: PadMaterial,
                            slip_coefficient: float = 0.1,
                            pad_height: float = 6.25e-3, nx: int = FLEXIBLE_CELLS_X, nz: int | None = None,
                            ny: int = FLEXIBLE_CELLS_Y, half: bool = True, cavitation: str = "none",
                            first_cell: float = FIRST_CELL, first_dy: float | None = FIRST_CELL_Y) -> FiniteFlexibleBearing:
    """Build a finite flexible pad from plain numbers (SI).

    Parameters
    ----------
    length, width, tilt : float — L, B and m (m)
    speed : float — U (m/s)
    material : PadMaterial — the pad's skeleton (E0, ν0, Prony series), k (m²; 0 for the nonporous,
        incompressible pad) and μ (Pa·s), the lubricant's and the pore fluid's
    slip_coefficient : float — Beavers–Joseph α_BJ
    pad_height : float — H (m)
    nx, nz, ny : int — Q2 cells along x and across the modelled width, Hex2 cells through the depth
        (nz default :func:`porolube.coupled.rigid_width.width_cells_z`)
    half : bool — the half model with a symmetry plane (True) or the whole width
    cavitation : str — "none" or "swift_stieber"
    first_cell : float — the Q2 cells at the inlet and outlet walls, as a fraction of L
        (:func:`wall_graded_nodes`)
    first_dy : float or None — the Hex2 cells at the surface, as a fraction of L
        (:func:`porolube.pad.elastic3d.surface_graded_depths`); None: a cosine map
    """
    permeability, viscosity = material.permeability, material.viscosity
    if slip_coefficient <= 0:
        raise UserInputError(f"pad.slip_coefficient must be > 0, got {slip_coefficient!r}")
    nz = width_cells_z(nx, width / length) if nz is None else nz
    mesh = film_mesh_2d(length, width, nx, nz, half=half, x_nodes=wall_graded_nodes(nx, length, first_cell * length))
    pad = PoroviscoelasticPad3D(mesh, pad_height, material, ny=ny,
                                first_dy=None if first_dy is None else first_dy * length)
    slip = float(np.sqrt(permeability) / slip_coefficient) if permeability > 0 else 0.0
    return FiniteFlexibleBearing(mesh=mesh, film=FilmProperties(viscosity=viscosity, speed=speed, slip_length=slip),
                                 tilt=tilt, length=length, width=width, pad=pad, cavitation=cavitation,
                                 permeability=float(permeability), slip_coefficient=float(slip_coefficient),
                                 pad_height=float(pad_height))


def wall_graded_nodes(n: int, length: float, first: float) -> np.ndarray:
    """``n + 1`` cell edges on [0, L] (m), geometric from a cell ``first`` (m) at both walls to the middle
    (``n`` even; a cosine map where ``first`` is no smaller than the cosine map's own first cell)."""
    from porolube.film.reynolds2d import edge_nodes

    cosine = edge_nodes(n, length, "both")
    half = n // 2
    if n % 2 or first >= cosine[1]:
        return cosine
    # first (r^half − 1)/(r − 1) = L/2: the growth ratio r by bisection
    lo, hi = 1.0 + 1e-12, 100.0
    for _ in range(200):
        r = 0.5 * (lo + hi)
        lo, hi = (r, hi) if first * (r**half - 1.0) / (r - 1.0) < 0.5 * length else (lo, r)
    sizes = first * r ** np.arange(half)
    left = np.concatenate([[0.0], np.cumsum(sizes)])
    left *= 0.5 * length / left[-1]
    return np.concatenate([left, length - left[-2::-1]])


def flexible_cells(case) -> tuple[int, int, int]:
    """The (nx, nz, ny) cells of a case's flexible finite pad, in proportion to numerics.nx and ny:
    :data:`FLEXIBLE_CELLS_X` Q2 cells along x at nx = 80 (at least 8, an even count),
    :func:`width_cells_z` across, :data:`FLEXIBLE_CELLS_Y` Hex2 cells through the depth at ny = 24
    (at least 3), so that refining numerics.nx, ny refines the 3-D pad too."""
    g, num = case.geometry, case.numerics
    nx = max(8, 2 * int(round(FLEXIBLE_CELLS_X * num.nx / 160)))
    ny = max(3, int(round(FLEXIBLE_CELLS_Y * num.ny / 24)))
    return nx, width_cells_z(nx, g.width / g.length), ny


def finite_flexible_bearing_from_case(case, *, half: bool = True, nx: int | None = None, nz: int | None = None,
                                      ny: int | None = None, stiffening: float = 1.0,
                                      first_cell: float = FIRST_CELL, first_dy: float | None = FIRST_CELL_Y) -> FiniteFlexibleBearing:
    """The :class:`FiniteFlexibleBearing` of a flexible case with ``geometry.width`` set (SI floats).

    ``stiffening`` multiplies both moduli (a verification knob: the stiff-pad limit).
    """
    from dataclasses import replace

    g, num = case.geometry, case.numerics
    if g.width is None or case.pad.kind != "flexible":
        raise UserInputError("geometry.width: a finite flexible pad needs pad.kind = \"flexible\" and a finite width")
    material = PadMaterial.from_case(case.pad, case.lubricant.viscosity)
    if not material.saturated:
        raise UserInputError("pad.saturated: a finite flexible pad is a saturated pad in this version (a dry pad "
                             "is not available yet); leave pad.saturated out")
    d_nx, d_nz, d_ny = flexible_cells(case)
    nx = d_nx if nx is None else nx
    nz = (d_nz if nx == d_nx else width_cells_z(nx, g.width / g.length)) if nz is None else nz
    if stiffening != 1.0:
        material = replace(material, youngs_modulus=stiffening * material.youngs_modulus)
    return finite_flexible_bearing(
        length=g.length, width=g.width, tilt=g.tilt, speed=case.operation.speed, material=material,
        slip_coefficient=case.pad.slip_coefficient, pad_height=g.pad_height,
        nx=nx, nz=nz, ny=d_ny if ny is None else ny, half=half, cavitation=num.cavitation, first_cell=first_cell,
        first_dy=first_dy)


# --------------------------------------------------------------------------- the coupled system


@dataclass(frozen=True, eq=False)
class _System:
    """The scaled coupled system at one (P, h_o): residual F and Jacobian J (dense)."""

    F: np.ndarray
    J: np.ndarray
    h: np.ndarray      # film thickness at every film DOF (m)
    A: object          # the film's A(h) on the free DOFs (sparse)
    mass: np.ndarray   # ∫ φ_i on the free DOFs (m²)
    load: float        # W carried (N)
    row_scale: np.ndarray  # the film rows' Fischer–Burmeister factor (1 without cavitation)


@dataclass(frozen=True, eq=False)
class StepTerms:
    """One time step's pad and squeeze terms (:mod:`porolube.coupled.flexible_width_creep`): the pad's
    affine step map on the film's free DOFs, u_y = U P + u₀ and the leakage into the pad L = S P + l₀,
    and the squeeze term M (h − ĥ)/Δ with M the film's consistent mass on its free rows (m²)."""

    U: np.ndarray
    u0: np.ndarray
    S: np.ndarray
    l0: np.ndarray
    mass_rate: object   # M/Δ, sparse (free rows, every DOF)
    h_base: np.ndarray  # ĥ at every film DOF (m)

    @classmethod
    def of_step(cls, op, rule, mass, h_base: np.ndarray) -> "StepTerms":
        """The terms of a step from the pad's step map ``op`` ([u_y; flux] on the film's free DOFs, the
        flux positive into the film), its ``rule`` and the film's mass on its free rows."""
        n = op.matrix.shape[1]
        return cls(U=op.matrix[:n], u0=op.offset[:n], S=-op.matrix[n:], l0=-op.offset[n:],
                   mass_rate=mass / rule.flow_dt, h_base=h_base)


def _system(b: FiniteFlexibleBearing, P: np.ndarray, h_o: float, W: float, scales, compliance: float,
            step: StepTerms | None = None) -> _System:
    """F = [R(P, h_o)/r_s (or FB of it); W(P)/W − 1] and its exact Jacobian in (P/p_s, h_o/h_s): the
    relaxed steady pad (its compliance scaled by ``compliance``), or one time step's ``step`` terms."""
    p_s, r_s, h_s = scales
    fm, f = b.mesh, b.film
    free = fm.free
    if step is None:
        U, u0, S, l0 = compliance * b.pad.compliance, 0.0, b.pad.dtn, 0.0
    else:
        U, u0, S, l0 = step.U, step.u0, step.S, step.l0
    u_y = np.zeros(fm.basis.N)
    u_y[free] = U @ P + u0
    h = h_o + b.tilt * (1.0 - fm.dof_x / b.length) - u_y
    if np.min(h) <= 0:
        raise UserInputError(f"film thickness must stay positive, min h = {np.min(h):.3e} m")
    forms = film_forms_nodal(fm, h, f.viscosity, f.speed, f.slip_length)
    A = forms.A[free][:, free].tocsr()
    D = thickness_jacobian(fm, h, b.full_pressure(P), f.viscosity, f.speed, f.slip_length)[free]
    R = A @ P - forms.b[free]
    if step is not None:  # the squeeze term M (h − ĥ)/Δ: ∂h/∂P = −U, ∂h/∂h_o = 1
        D = (D + step.mass_rate).tocsr()
        R = R + step.mass_rate @ (h - step.h_base)
    J_P = A.toarray() - D[:, free] @ U
    if S is not None:
        R = R + S @ P + l0
        J_P = J_P + S
    J_h = np.asarray(D.sum(axis=1)).ravel()
    mass = forms.mass[free]
    sym = fm.symmetry_factor
    load = sym * float(mass @ P)
    n = P.size
    J = np.zeros((n + 1, n + 1))
    if b.cavitation == "swift_stieber":
        psi, da, db = fischer_burmeister(P / p_s, R / r_s)
        F_film = psi
        J[:n, :n] = (db / r_s)[:, None] * J_P * p_s + np.diag(da)
        J[:n, n] = (db / r_s) * J_h * h_s
        row = db / r_s
    else:
        F_film = R / r_s
        J[:n, :n] = J_P * (p_s / r_s)
        J[:n, n] = J_h * (h_s / r_s)
        row = np.full(n, 1.0 / r_s)
    J[n, :n] = sym * mass * p_s / W
    F = np.append(F_film, load / W - 1.0)
    return _System(F=F, J=J, h=h, A=A, mass=mass, load=load, row_scale=row)


def damped_newton(b, P, h_o, W, scales, compliance, *, tol, max_iter, step: StepTerms | None = None):
    """Damped Newton on the scaled system; returns (P, h_o, system, iterations, history, ok)."""
    p_s, _, h_s = scales
    history: list[float] = []
    try:
        s = _system(b, P, h_o, W, scales, compliance, step)
    except UserInputError:
        return P, h_o, None, 0, history, False
    for it in range(1, max_iter + 1):
        norm = float(np.max(np.abs(s.F)))
        history.append(norm)
        if norm <= tol:
            return P, h_o, s, it, history, True
        try:
            dz = la.solve(s.J, -s.F, check_finite=False)
        except (la.LinAlgError, ValueError):
            break
        dP, dh = dz[:-1] * p_s, dz[-1] * h_s
        # keep h_o positive, and the film open: backtrack on ‖F‖₂
        t = 1.0
        if h_o + dh <= 0:
            t = 0.5 * h_o / abs(dh)
        f0 = float(np.linalg.norm(s.F))
        for _ in range(30):
            try:
                trial = _system(b, P + t * dP, h_o + t * dh, W, scales, compliance, step)
            except UserInputError:
                t *= 0.5
                continue
            if np.linalg.norm(trial.F) <= (1.0 - 1e-4 * t) * f0 or t < 1e-3:
                break
            t *= 0.5
        else:
            break
        P, h_o, s = P + t * dP, h_o + t * dh, trial
    return P, h_o, s, max_iter, history, False


# --------------------------------------------------------------------------- results


@dataclass(frozen=True, eq=False)
class FlexibleWidthSteadyResult(WidthSteadyResult):
    """The steady state of a finite flexible pad: that of a finite rigid pad (:class:`WidthSteadyResult`;
    ``h`` is the mid-width section of the deformed film) and:

    strategy : str — "direct" or "compliance continuation"
    max_deflection : float — the largest compression of the pad's surface, −min u_y (m)
    u_y_dofs, h_dofs : ndarray — the surface displacement and the film thickness at every film DOF (m)
    """

    strategy: str = "direct"
    max_deflection: float = 0.0
    u_y_dofs: np.ndarray = field(default=None, repr=False)
    h_dofs: np.ndarray = field(default=None, repr=False)

    def __repr__(self) -> str:
        return (f"<FlexibleWidthSteadyResult h_o = {self.h_o * 1e6:.4f} µm, W = {self.load:.4g} N, "
                f"B = {self.width * 1e3:g} mm: {self.message}>")

    def to_dict(self) -> dict:
        return {**super().to_dict(), "strategy": self.strategy, "max_deflection_m": self.max_deflection}


def _edge_flows(b: FiniteFlexibleBearing, P_full: np.ndarray, h: np.ndarray) -> tuple[float, float, float]:
    """(inlet, outlet, side) flows (m³/s) from the film's reactions at its ambient DOFs
    (:func:`porolube.coupled.rigid_width._edge_flows`, on the deformed film)."""
    fm, f = b.mesh, b.film
    forms = film_forms_nodal(fm, h, f.viscosity, f.speed, f.slip_length)
    out = -(forms.A @ P_full - forms.b)
    x, z = fm.dof_x, fm.dof_z
    tol = 1e-9 * b.length
    inlet, outlet = x < tol, x > b.length - tol
    side = (z < tol) | ((z > b.width - tol) if not fm.half else False)
    w_side = np.where(side, np.where(inlet | outlet, 0.5, 1.0), 0.0)
    w_in = np.where(inlet, np.where(side, 0.5, 1.0), 0.0)
    w_out = np.where(outlet, np.where(side, 0.5, 1.0), 0.0)
    sym = fm.symmetry_factor
    return -sym * float(w_in @ out), sym * float(w_out @ out), sym * float(w_side @ out)


def _result(b: FiniteFlexibleBearing, P: np.ndarray, h_o: float, s: _System, iterations: int, history,
            strategy: str) -> FlexibleWidthSteadyResult:
    fm = b.mesh
    P_full = b.full_pressure(P)
    u_y = b.deflection(P)
    inlet, outlet, side = _edge_flows(b, P_full, s.h)
    peak, peak_x, peak_z = pressure_peak(fm, P_full)
    x, p_mid = mid_section(fm, P_full)
    h_mid = probe_field(fm, s.h, x, np.full(x.size, 0.5 * fm.width * (1.0 - 1e-12)))
    S = b.pad.dtn
    return FlexibleWidthSteadyResult(
        success=True, message=f"{strategy}: converged in {iterations} Newton iterations",
        iterations=iterations, residual_history=tuple(history), load=s.load, width=b.width, h_o=float(h_o),
        min_film=float(np.min(s.h)), max_pressure=peak, max_pressure_x=peak_x, max_pressure_z=peak_z,
        inlet_flow=inlet, outlet_flow=outlet, side_flow=side,
        leakage=0.0 if S is None else fm.symmetry_factor * float(np.sum(S @ P)),
        x=x, P=p_mid, h=h_mid, P_dofs=P_full, mesh=fm, strategy=strategy,
        max_deflection=float(max(0.0, -np.min(u_y))), u_y_dofs=u_y, h_dofs=s.h)


def rigid_counterpart(b: FiniteFlexibleBearing) -> FiniteRigidBearing:
    """The finite rigid pad with the same film mesh and k, sharing the porous pad's condensed steady Darcy
    flow (its leakage operator S: the Newton's start, and the stiff-pad limit)."""
    return FiniteRigidBearing(mesh=b.mesh, film=b.film, tilt=b.tilt, length=b.length, width=b.width,
                              cavitation=b.cavitation, pad=b.pad if b.pad.drained else None)


def solve_flexible_width_steady(b: FiniteFlexibleBearing, load: float, *, tol: float = 1e-10,
                                max_iter: int = 50) -> FlexibleWidthSteadyResult:
    """The load-controlled steady state of a finite flexible pad: h_o and P such that the film on the
    relaxed, steady pad carries ``load`` (N).

    Newton from the rigid finite pad with the same k; where it fails, continuation in the pad's
    compliance s = 0 → 1 with step halving.

    Raises
    ------
    NoSteadyStateError — neither converges (the diagnostics carry the last residual history)
    """
    if not (np.isfinite(load) and load > 0):
        raise UserInputError(f"operation.load must be positive (N), got {load!r}")
    rigid = solve_width_steady(rigid_counterpart(b), load, tol=max(tol, 1e-12), max_iter=max_iter)
    P0, h0 = rigid.P_dofs[b.mesh.free], rigid.h_o
    forms = film_forms_nodal(b.mesh, b.thickness(np.zeros_like(P0), h0, 0.0), b.film.viscosity, b.film.speed,
                             b.film.slip_length)
    scales = (max(float(np.max(np.abs(P0))), 1e-30), max(float(np.max(np.abs(forms.b))), 1e-300), h0)
    P, h_o, s, it, history, ok = damped_newton(b, P0, h0, load, scales, 1.0, tol=tol, max_iter=max_iter)
    iterations, strategy = it, "direct"
    if not ok:
        strategy = "compliance continuation"
        P, h_o, c, dc = P0, h0, 0.0, 0.25
        while c < 1.0:
            c_try = min(1.0, c + dc)
            P2, h2, s2, it, history, ok = damped_newton(b, P, h_o, load, scales, c_try, tol=tol,
                                                  max_iter=min(max_iter, CONTINUATION_ITERATIONS))
            iterations += it
            if ok:
                c, P, h_o, s = c_try, P2, h2, s2
                dc = min(2.0 * dc, 0.5)
            else:
                dc *= 0.5
                if dc < 1e-3:
                    raise NoSteadyStateError(
                        f"finite flexible pad: no steady state; compliance continuation stalled at s = {c:.3f} "
                        f"(last |F| = {history[-1] if history else float('nan'):.2e}): the load may exceed the "
                        "pad's capacity, or the film closes", diagnostics={"residual_history": history,
                                                                           "compliance_fraction": c, "h_o_m": h_o})
    return _result(b, P, h_o, s, iterations, history, strategy)


def flexible_width_linear(b: FiniteFlexibleBearing, steady: FlexibleWidthSteadyResult) -> WidthLinear:
    """K = −dW/dh_o along the relaxed steady branch (N/m) and B = −∂W/∂ḣ_o of the film on the deformed pad
    held still (N·s/m), as the plane flexible pad's (:func:`porolube.coupled.linear.flexible_linear_coefficients`)."""
    fm = b.mesh
    P = steady.P_dofs[fm.free]
    h_s = steady.h_o
    forms = film_forms_nodal(fm, steady.h_dofs, b.film.viscosity, b.film.speed, b.film.slip_length)
    scales = (max(float(np.max(np.abs(P))), 1e-30), max(float(np.max(np.abs(forms.b))), 1e-300), h_s)
    s = _system(b, P, steady.h_o, steady.load, scales, 1.0)
    n = P.size
    sym = fm.symmetry_factor
    # δh_o fixed: J_PP δ(P/p_s) = −J_Ph δ(h_o/h_s); K = −δW/δh_o
    dP = -la.solve(s.J[:n, :n], s.J[:n, n], check_finite=False) * scales[0] / h_s
    stiffness = -sym * float(s.mass @ dP)
    # the pad held still: the film's own Jacobian in P, the squeeze source ∫φ_i per unit ḣ_o
    if b.cavitation == "swift_stieber":
        psi, da, db = fischer_burmeister(P / scales[0], (s.A @ P - forms.b[fm.free] +
                                                         (0.0 if b.pad.dtn is None else b.pad.dtn @ P)) / scales[1])
        J_film = (db / scales[1])[:, None] * s.A.toarray() + np.diag(da / scales[0])
        rhs = (db / scales[1]) * s.mass
    else:
        J_film, rhs = s.A.toarray(), s.mass
    damping = sym * float(s.mass @ la.solve(J_film, rhs, check_finite=False))
    return WidthLinear(stiffness=stiffness, damping=damping)


def flexible_width_linearise(b: FiniteFlexibleBearing, steady: FlexibleWidthSteadyResult):
    """The film's linearised mass balances about a finite flexible pad's steady state, the pad in the
    s-domain (:class:`porolube.coupled.harmonic.FlexibleLinearSystem`): R_P = A(h), R_h = ∂R/∂h and
    R_ḣ = M (the film's Q2 mass) on the film's free DOFs, where the pad's interface lives, R_L = I (the
    leakage L enters each balance as itself), b(s) = (∂R/∂h + s M)·1 over every film DOF (δh_o moves the
    ambient edges too) and v = the load weights 2∫φ_i dA, so that K*(s) = vᵀA(s)⁻¹b(s) in N/m.

    Raises
    ------
    UserInputError — a cavitated Swift–Stieber film (its linearisation is not smooth)
    """
    from porolube.coupled.harmonic import FlexibleLinearSystem
    from porolube.film.reynolds2d_field import film_mass
    from porolube.pad.harmonic import FrequencyPad

    fm, f = b.mesh, b.film
    free = fm.free
    if b.cavitation == "swift_stieber" and np.min(steady.P_dofs[free]) <= 0.0:
        raise UserInputError("harmonic: the steady film has a cavitated zone (numerics.cavitation = swift_stieber); "
                             "its linearisation is not smooth — use --method creep")
    forms = film_forms_nodal(fm, steady.h_dofs, f.viscosity, f.speed, f.slip_length)
    D = thickness_jacobian(fm, steady.h_dofs, steady.P_dofs, f.viscosity, f.speed, f.slip_length)[free].tocsc()
    M = film_mass(fm)[free].tocsc()
    sums = tuple(np.asarray(X.sum(axis=1)).ravel() for X in (D, M))
    return FlexibleLinearSystem(R_P=forms.A[free][:, free].toarray(), R_h=D[:, free].toarray(),
                                R_hdot=M[:, free].toarray(), R_L=np.eye(free.size),
                                v=fm.symmetry_factor * np.asarray(forms.mass[free]), pad=FrequencyPad(b.pad),
                                columns=slice(None), b=sums)
