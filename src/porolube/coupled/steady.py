"""Load-controlled steady state of a rigid-pad bearing (SPEC §6).

Find the film pressure P and the slider height h_o such that every control
volume balances with ∂h/∂t = 0 (the porous pad's steady Darcy leakage included)
and the film carries the load, ∫ P dx = W.  Newton's method on the exact
Jacobian, with a backtracking line search on the scaled residual, started from
the closed-form plane inclined slider (which is the exact answer for k = 0 up to
the trapezoidal load integral).

References
----------
SPEC §4 (Reynolds, load balance), §6 (steady state).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from porolube.coupled.rigid import BorderedLU, RigidBearing, rigid_system
from porolube.errors import NoSteadyStateError, UserInputError
from porolube.film.closed_form import wedge_outlet_film, wedge_pressure
from porolube.film.reynolds import face_flux, film_load, load_centre, shear_force, sub_ambient


@dataclass(frozen=True, eq=False)
class SteadyResult:
    """A steady operating state.

    Attributes
    ----------
    success : bool
    message : str
    iterations : int — Newton iterations
    lu_factorizations : int
    residual_history : tuple of float — scaled residual ∞-norm after each iteration
    load : float — W carried, ∫ P dx (N/m)
    h_o : float — outlet film thickness (m)
    x : ndarray — film nodes (m)
    P : ndarray — nodal film pressure (Pa)
    h : ndarray — nodal film thickness (m)
    load_centre : float — ∫ x P dx / W (m)
    min_film : float — minimum film thickness (m)
    inlet_flow : float — flux through the first cell (m²/s)
    outlet_flow : float — flux through the last cell (m²/s)
    leakage : float — flow into the pad through the film's control volumes (m²/s)
    friction : float — shear force on the slider (N/m), against the motion
    min_pressure : float — min P (Pa); negative means sub-ambient pressure
    subambient_length : float — length of the zone with P < 0 (m)
    pore_pressure : ndarray or None — nodal pore pressure on the pad mesh (Pa)
    """

    success: bool
    message: str
    iterations: int
    lu_factorizations: int
    residual_history: tuple[float, ...]
    load: float
    h_o: float
    x: np.ndarray
    P: np.ndarray
    h: np.ndarray
    load_centre: float
    min_film: float
    inlet_flow: float
    outlet_flow: float
    leakage: float
    friction: float
    min_pressure: float
    subambient_length: float
    pore_pressure: np.ndarray | None = field(default=None, repr=False)

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json)."""
        return steady_summary(self)


def steady_summary(result) -> dict:
    """The result.json scalars every steady state has (rigid or flexible pad)."""
    return {
        "success": result.success,
        "message": result.message,
        "iterations": result.iterations,
        "lu_factorizations": result.lu_factorizations,
        "h_o_m": result.h_o,
        "load_N_per_m": result.load,
        "min_film_m": result.min_film,
        "inlet_film_m": float(result.h[0]),
        "load_centre_m": result.load_centre,
        "inlet_flow_m2_per_s": result.inlet_flow,
        "outlet_flow_m2_per_s": result.outlet_flow,
        "leakage_m2_per_s": result.leakage,
        "friction_N_per_m": result.friction,
        "min_pressure_Pa": result.min_pressure,
        "subambient_length_m": result.subambient_length,
        "max_pressure_Pa": float(result.P.max()),
    }


@dataclass(frozen=True)
class Scales:
    """Scales that make the Newton unknowns and equations O(1).

    Attributes
    ----------
    pressure : float — W/L (Pa)
    height : float — h_o guess (m)
    flux : float — U·h_o guess (m²/s)
    load : float — W (N/m)
    """

    pressure: float
    height: float
    flux: float
    load: float


def bearing_scales(bearing: RigidBearing, load: float, h_guess: float) -> Scales:
    """Unknown and equation scales for a bearing at ``load`` (N/m) near ``h_guess`` (m)."""
    return Scales(
        pressure=load / bearing.length,
        height=h_guess,
        flux=abs(bearing.film.speed) * h_guess,
        load=load,
    )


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


def solve_steady(
    bearing: RigidBearing,
    load: float,
    *,
    tol: float = 1e-12,
    max_iter: int = 50,
    initial: tuple[np.ndarray, float] | None = None,
) -> SteadyResult:
    """Solve the load-controlled steady state of a rigid-pad bearing.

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
    NoSteadyStateError — Newton did not converge (the diagnostics carry the history)

    References
    ----------
    SPEC §6.
    """
    if not (np.isfinite(load) and load > 0):
        raise UserInputError(f"operation.load must be positive (N/m), got {load!r}")
    P_int, h_o = initial if initial is not None else closed_form_guess(bearing, load)
    P_int = np.array(P_int, dtype=float)
    scales = bearing_scales(bearing, load, h_o)
    history: list[float] = []
    n_lu = 0
    F, jac = newton_step_system(bearing, P_int, h_o, 0.0, load, scales)
    norm = float(np.max(np.abs(F)))
    history.append(norm)
    it = 0
    while norm > tol:
        if it >= max_iter:
            raise NoSteadyStateError(
                f"steady state: Newton did not converge in {max_iter} iterations "
                f"(scaled residual {norm:.2e} > {tol:.0e})",
                diagnostics={"residual_history": history, "h_o_m": h_o},
            )
        lu = BorderedLU(*jac)
        n_lu += 1
        dz = -lu.solve(F)
        dP, dh = dz[:-1] * scales.pressure, dz[-1] * scales.height
        # keep the film open: never step h_o below half its current value
        lam = 1.0 if h_o + dh > 0.5 * h_o else 0.5 * h_o / abs(dh)
        for _ in range(30):
            P_try, h_try = P_int + lam * dP, h_o + lam * dh
            F_try, jac_try = newton_step_system(bearing, P_try, h_try, 0.0, load, scales)
            norm_try = float(np.max(np.abs(F_try)))
            if norm_try <= (1.0 - 1e-4 * lam) * norm or norm_try <= tol:
                break
            lam *= 0.5
        else:
            raise NoSteadyStateError(
                "steady state: the line search failed (no descent along the Newton step)",
                diagnostics={"residual_history": history, "h_o_m": h_o},
            )
        P_int, h_o, F, jac, norm = P_try, h_try, F_try, jac_try, norm_try
        history.append(norm)
        it += 1
    return _steady_result(bearing, P_int, h_o, it, n_lu, history)


def _steady_result(bearing, P_int, h_o, iterations, n_lu, history) -> SteadyResult:
    grid, film = bearing.grid, bearing.film
    P = bearing.full_pressure(P_int)
    h = bearing.thickness(h_o)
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
    SPEC §4.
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
