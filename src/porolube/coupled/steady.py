"""Load-controlled steady state of a rigid-pad bearing (docs/theory.md, "Steady state").

Find the film pressure P and the slider height h_o such that every control
volume balances with ∂h/∂t = 0 (the porous pad's steady Darcy leakage included)
and the film carries the load, ∫ P dx = W.  Newton's method on the exact
Jacobian, with a backtracking line search on the scaled residual, started from
the closed-form plane inclined slider (which is the exact answer for k = 0 up to
the trapezoidal load integral).

References
----------
docs/theory.md, "Film: modified Reynolds equation", "Steady state".
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from porolube.coupled.bearing import Scales, bearing_scales
from porolube.coupled.newton import newton_solve
from porolube.coupled.records import LoadCurve, SteadyResult
from porolube.coupled.rigid import BorderedLU, RigidBearing, rigid_system
from porolube.errors import NoSteadyStateError, UserInputError
from porolube.film.closed_form import wedge_outlet_film, wedge_pressure
from porolube.film.reynolds import face_flux, film_load, load_centre, shear_force, sub_ambient

__all__ = [
    "SteadyResult",
    "Scales",
    "bearing_scales",
    "closed_form_guess",
    "newton_step_system",
    "solve_steady",
    "rigid_load_curve",
    "FilmSolution",
    "solve_prescribed_film",
]


def closed_form_guess(bearing: RigidBearing, load: float) -> tuple[np.ndarray, float]:
    """Initial (P interior, h_o) from the impermeable plane inclined slider at ``load``."""
    f = bearing.film
    h_o = wedge_outlet_film(load, bearing.tilt, bearing.length, f.viscosity, f.speed)
    P = wedge_pressure(bearing.grid.x, h_o, bearing.tilt, bearing.length, f.viscosity, f.speed)
    return P[1:-1], h_o


def newton_step_system(bearing, P_int, h_o, hdot_o, load, scales, hdot_dh=0.0):
    """Scaled residual and bordered Jacobian of the load-controlled system.

    Parameters
    ----------
    bearing : RigidBearing
    P_int : ndarray — interior film pressures (Pa)
    h_o : float — slider height (m)
    hdot_o : float — dh_o/dt (m/s)
    load : float — load to carry (N/m)
    scales : Scales — unknown and equation scales
    hdot_dh : float — dḣ_o/dh_o of the time discretisation (1/s); 0 for the steady state

    Returns
    -------
    (F, (A, c, v)) — F = [R/R_s; (Σ|V_i|P_i − W)/W] (dimensionless) and the blocks of its
    Jacobian with respect to (P/P_s, h_o/h_s), for :class:`BorderedLU`.
    """
    s = rigid_system(
        bearing, P_int, h_o, hdot_o, pressure_scale=scales.pressure, flux_scale=scales.flux
    )
    F = np.concatenate([s.R / scales.flux, [(s.load_weights @ P_int - load) / scales.load]])
    A = s.dR_dP * (scales.pressure / scales.flux)
    c = (s.dR_dh_o + hdot_dh * s.dR_dhdot_o) * (scales.height / scales.flux)
    v = s.load_weights * (scales.pressure / scales.load)
    return F, (A, c, v)


@dataclass(frozen=True, eq=False)
class _RigidNewtonSystem:
    """The load-controlled rigid-pad system at one (P, h_o), for :func:`newton_solve`."""

    F: np.ndarray
    h: np.ndarray
    blocks: tuple = field(repr=False)

    def newton_step(self) -> np.ndarray:
        return -BorderedLU(*self.blocks).solve(self.F)


def solve_steady(
    bearing: RigidBearing,
    load: float,
    *,
    tol: float = 1e-12,
    max_iter: int = 50,
    initial: tuple[np.ndarray, float] | None = None,
) -> SteadyResult:
    """Solve the load-controlled steady state of a rigid-pad bearing.

    Newton from ``initial`` (default: the closed-form plane inclined slider); if that
    fails, the film's load is traced against h_o (:func:`rigid_load_curve`), which either
    gives a start on the branch that carries W, or shows that W exceeds the bearing's load
    capacity.

    Parameters
    ----------
    bearing : RigidBearing
    load : float — load per unit depth W (N/m), > 0
    tol : float — convergence on the scaled residual ∞-norm (dimensionless)
    max_iter : int — Newton iteration limit
    initial : (ndarray, float), optional — starting (P interior (Pa), h_o (m));
        default the closed-form plane inclined slider

    Returns
    -------
    SteadyResult

    Raises
    ------
    NoSteadyStateError — W exceeds the load capacity (the diagnostics give it and h_o
        there), or Newton did not converge (the diagnostics carry the history)

    References
    ----------
    docs/theory.md, "Steady state".
    """
    if not (np.isfinite(load) and load > 0):
        raise UserInputError(f"operation.load must be positive (N/m), got {load!r}")
    P0, h0 = initial if initial is not None else closed_form_guess(bearing, load)
    P0 = np.array(P0, dtype=float)
    scales = bearing_scales(bearing, load, h0)

    def evaluate(P, h):
        F, blocks = newton_step_system(bearing, P, h, 0.0, load, scales)
        return _RigidNewtonSystem(F=F, h=bearing.slider_gap(h), blocks=blocks)

    P, h, _, rep = newton_solve(evaluate, P0, h0, scales, tol=tol, max_iter=max_iter)
    iterations, lus = rep.iterations, rep.factorizations
    if not rep.success:
        curve = rigid_load_curve(bearing, load, h_start=h0)
        if curve.capacity is not None and curve.capacity < load:
            where = ("approached as the film closes, h_o → 0" if curve.film_closes
                     else f"reached at h_o = {curve.h_o_at_capacity:.3e} m")
            raise NoSteadyStateError(
                f"no steady state: the load {load:.4g} N/m exceeds the bearing's load capacity "
                f"{curve.capacity:.4g} N/m ({where})",
                diagnostics=curve.diagnostics(),
            )
        if curve.P_at_load is None:
            raise NoSteadyStateError(
                f"steady state: Newton did not converge ({rep.message}) and the film carries "
                f"{load:.4g} N/m at no outlet film between {curve.h_o.min():.3e} and {curve.h_o.max():.3e} m",
                diagnostics={**curve.diagnostics(), "newton": rep.message},
            )
        P, h, _, rep = newton_solve(evaluate, curve.P_at_load, curve.h_o_at_load, scales, tol=tol,
                                    max_iter=max_iter)
        iterations, lus = iterations + rep.iterations, lus + rep.factorizations
        if not rep.success:
            raise NoSteadyStateError(
                f"steady state: Newton did not converge in {max_iter} iterations ({rep.message}); "
                f"last scaled residual {rep.residual_history[-1] if rep.residual_history else float('nan'):.2e} "
                f"> {tol:.0e} (raise numerics.max_newton, or refine the mesh)",
                diagnostics={"residual_history": list(rep.residual_history), "h_o_m": h},
            )
    return _steady_result(bearing, P, h, iterations, lus, rep.residual_history)


def _film_pressure(bearing: RigidBearing, h_o: float, P0: np.ndarray, scales: Scales,
                   tol: float = 1e-12, max_iter: int = 30) -> np.ndarray | None:
    """Interior film pressure (Pa) of the steady film at a prescribed slider height h_o (m).

    Linear in P without cavitation (one Newton step is exact); the Swift–Stieber
    complementarity takes a few semismooth Newton steps.  None if it does not converge.
    """
    import scipy.linalg as la
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    P = np.array(P0, dtype=float)
    for _ in range(max_iter):
        s = rigid_system(bearing, P, h_o, 0.0, pressure_scale=scales.pressure, flux_scale=scales.flux)
        if np.max(np.abs(s.R)) <= tol * scales.flux and _ > 0:
            return P
        if sp.issparse(s.dR_dP):
            dP = -spla.spsolve(sp.csc_matrix(s.dR_dP), s.R)
        else:
            dP = -la.solve(s.dR_dP, s.R, check_finite=False)
        if not np.all(np.isfinite(dP)):
            return None
        P = P + dP
        if bearing.cavitation == "none":
            return P
    return None


def rigid_load_curve(
    bearing: RigidBearing,
    target_load: float,
    *,
    h_start: float | None = None,
    span: float = 1e4,
    points: int = 80,
) -> LoadCurve:
    """The load W(h_o) the rigid-pad film carries, traced down in h_o from a thick film.

    A rigid pad does not deform, so at a prescribed slider height the steady film
    pressure is one (linear, or for Swift–Stieber semismooth) solve: the branch is
    parametrised by h_o, which passes a maximum of W, the load capacity, without any
    continuation in W.  An impermeable pad carries W → ∞ as h_o → 0 (no capacity); a
    porous pad loses its film pressure to the pad as the film thins, so W(h_o) has a
    maximum (docs/theory.md, "Reference parameters": beyond k = 1e-13 m² the rigid pad cannot carry the reference load).

    Parameters
    ----------
    bearing : RigidBearing
    target_load : float — W of interest (N/m); sets the scales and the interpolated start
    h_start : float, optional — the thickest film (m); default 4 × the closed-form h_o at W
    span : float — ratio of the thickest to the thinnest film traced
    points : int — films traced, log-spaced

    Returns
    -------
    LoadCurve — ``capacity`` is the largest W where W(h_o) has an interior maximum (None
    if W still rises at the thinnest film); ``P_at_load``/``h_o_at_load`` interpolate the
    thickest film that carries ``target_load`` (None if none does).

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation", "Steady state".
    """
    h_top = 4.0 * (h_start if h_start is not None else closed_form_guess(bearing, target_load)[1])
    hs = np.geomspace(h_top, h_top / span, points)
    scales = bearing_scales(bearing, target_load, hs[0])
    P = np.zeros(bearing.grid.n_nodes - 2)
    loads, films, mins, pmax, Ps = [], [], [], [], []
    for h in hs:
        P_new = _film_pressure(bearing, float(h), P, scales)
        if P_new is None:
            break
        P = P_new
        full = bearing.full_pressure(P)
        loads.append(film_load(full, bearing.grid))
        films.append(float(h))
        mins.append(float(bearing.slider_gap(h).min()))
        pmax.append(float(full.max()))
        Ps.append(P.copy())
    W = np.asarray(loads)
    capacity = h_cap = None
    closes = False
    if W.size >= 3:
        i = int(np.argmax(W))
        if 0 < i < W.size - 1:
            capacity, h_cap = float(W[i]), films[i]
    per_decade = int(round(points / np.log10(span)))
    if capacity is None and W.size > per_decade:
        # a porous pad's W(h_o) may instead rise to an asymptote as the film closes: once the
        # last decade of h_o adds less than 1 % to W, its supremum is the capacity
        if W[-1] - W[-1 - per_decade] < 0.01 * W[-1]:
            capacity, h_cap, closes = float(W[-1]), films[-1], True
    P_at = h_at = None
    above = np.flatnonzero(W >= target_load)
    if above.size and above[0] > 0:
        j = above[0]
        f = (target_load - W[j - 1]) / (W[j] - W[j - 1])
        P_at, h_at = (1 - f) * Ps[j - 1] + f * Ps[j], float((1 - f) * films[j - 1] + f * films[j])
    reached = P_at is not None
    if closes:
        message = f"load capacity ≈ {capacity:.4g} N/m, approached as the film closes (h_o → 0)"
    elif capacity is not None:
        message = f"load capacity {capacity:.4g} N/m at h_o = {h_cap:.4e} m"
    elif W.size:
        message = f"no load capacity: W rises to {W[-1]:.4g} N/m at h_o = {films[-1]:.3e} m"
    else:
        message = "load curve: no film pressure could be solved"
    return LoadCurve(
        success=bool(W.size), message=message, load=W, h_o=np.asarray(films), min_film=np.asarray(mins),
        max_pressure=np.asarray(pmax), capacity=capacity, h_o_at_capacity=h_cap, reached=reached,
        film_closes=closes, P_at_load=P_at, h_o_at_load=h_at, iterations=len(films), factorizations=len(films),
    )


def _steady_result(bearing, P_int, h_o, iterations, n_lu, history) -> SteadyResult:
    grid, film = bearing.grid, bearing.film
    P = bearing.full_pressure(P_int)
    h = bearing.slider_gap(h_o)
    q = face_flux(P, h, grid, film)
    leak = bearing.leakage(P)
    sub = sub_ambient(P, grid.x)
    return SteadyResult(
        success=True,
        message=f"converged in {iterations} Newton iterations",
        iterations=iterations,
        lu_factorizations=n_lu,
        residual_history=tuple(history),
        load=film_load(P, grid),
        h_o=float(h_o),
        x=grid.x,
        P=P,
        h=h,
        load_centre=load_centre(P, grid),
        min_film=float(h.min()),
        inlet_flow=float(q[0]),
        outlet_flow=float(q[-1]),
        leakage=float(np.sum(leak[1:-1])),
        friction=shear_force(P, h, grid, film),
        min_pressure=sub.min_pressure,
        subambient_length=sub.length,
        pore_pressure=None if bearing.pad is None else bearing.pad.pore_pressure(P),
    )


@dataclass(frozen=True, eq=False)
class FilmSolution:
    """Film pressure on a prescribed film thickness.

    Attributes
    ----------
    success : bool
    message : str
    iterations : int — Newton iterations
    residual_history : tuple of float — scaled residual ∞-norm per iteration
    P : ndarray — nodal pressure (Pa)
    """

    success: bool
    message: str
    iterations: int
    residual_history: tuple[float, ...]
    P: np.ndarray


def solve_prescribed_film(
    grid, film, h: np.ndarray, *, cavitation: str = "none", tol: float = 1e-12, max_iter: int = 100
) -> FilmSolution:
    """Steady film pressure on a prescribed nodal film thickness ``h`` (m), no load balance.

    With ``cavitation="swift_stieber"`` the complementarity P ≥ 0, R ≥ 0, P·R = 0 is
    solved by semismooth Newton on the Fischer–Burmeister function, with a
    backtracking line search on its norm.

    Parameters
    ----------
    grid : FilmGrid
    film : FilmProperties
    h : ndarray — nodal film thickness (m)
    cavitation : {"none", "swift_stieber"}
    tol : float — scaled residual ∞-norm for convergence
    max_iter : int — Newton iterations

    Raises
    ------
    NoSteadyStateError — Newton did not converge

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    import scipy.sparse as sp
    import scipy.sparse.linalg as spla

    from porolube.film.reynolds import film_jacobian, film_residual, fischer_burmeister

    h = np.asarray(h, dtype=float)
    h_mean = float(np.mean(h))
    length = float(grid.x[-1] - grid.x[0])
    p_scale = 6.0 * film.viscosity * abs(film.speed) * length / h_mean**2
    q_scale = abs(film.speed) * h_mean
    zeros = np.zeros(grid.n_nodes)

    def evaluate(P_int):
        P = np.concatenate([[0.0], P_int, [0.0]])
        R = film_residual(P, h, zeros, zeros, grid, film)
        A = film_jacobian(P, h, grid, film).dP
        if cavitation == "swift_stieber":
            psi, da, db = fischer_burmeister(P_int / p_scale, R / q_scale)
            return psi, (sp.diags(db / q_scale) @ A + sp.diags(da / p_scale)).tocsc()
        return R / q_scale, (A / q_scale).tocsc()

    P_int = np.zeros(grid.n_nodes - 2)
    F, A = evaluate(P_int)
    history = [float(np.max(np.abs(F)))]
    for it in range(1, max_iter + 1):
        dP = -spla.spsolve(A, F)
        lam = 1.0
        for _ in range(40):
            F_try, A_try = evaluate(P_int + lam * dP)
            if np.linalg.norm(F_try) <= (1.0 - 1e-4 * lam) * np.linalg.norm(F) or np.max(np.abs(F_try)) <= tol:
                break
            lam *= 0.5
        P_int, F, A = P_int + lam * dP, F_try, A_try
        history.append(float(np.max(np.abs(F))))
        if history[-1] <= tol:
            return FilmSolution(True, f"converged in {it} Newton iterations", it, tuple(history),
                                np.concatenate([[0.0], P_int, [0.0]]))
    raise NoSteadyStateError(
        f"prescribed film: Newton did not converge in {max_iter} iterations",
        diagnostics={"residual_history": history},
    )
