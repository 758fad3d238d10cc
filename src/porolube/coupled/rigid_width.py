"""A finite-width rigid pad: the 2-D film over the pad's face, load-controlled (docs/finite-width.md).

The slider of fixed tilt runs over a rigid pad of length L and width B; the film
thickness h = h_o + m(1 − x/L) depends on x only, the pressure on x and z, with ambient
pressure on all four edges (:mod:`porolube.film.reynolds2d`).  The case is symmetric about
the mid-width line, so by default only 0 ≤ z ≤ B/2 is solved, with a zero-flux symmetry
edge, and every integral is doubled.

Unknowns are the film pressures at the free DOFs and h_o.  At a given h_o the film is
linear in P (one sparse solve; the Swift–Stieber complementarity takes a few semismooth
Newton steps, as the plane film does); the load W(h_o) = ∫∫ P dA is matched by Newton in
log h_o, whose derivative is the exact −K.  The linear coefficients are those of the
plane rigid pad (docs/theory.md, "Closed-form checks"), now totals for the pad:

    K = −dW/dh_o = vᵀ J⁻¹ ∂R/∂h_o   (N/m),     B = −∂W/∂ḣ_o = vᵀ J⁻¹ ∂R/∂ḣ_o   (N·s/m),

with J the Jacobian of the film's equations in P and v the load weights.

References
----------
docs/theory.md, "Film: modified Reynolds equation", "Steady state", "Closed-form checks"; docs/finite-width.md.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from porolube.coupled.bearing import CAVITATION_MODELS
from porolube.errors import NoSteadyStateError, UserInputError
from porolube.film.closed_form import wedge_outlet_film
from porolube.film.reynolds import FilmProperties, fischer_burmeister
from porolube.film.reynolds2d import FilmForms, FilmMesh2D, film_forms, film_mesh_2d, restrict

__all__ = ["FiniteRigidBearing", "finite_rigid_bearing", "finite_rigid_bearing_from_case", "WidthSteadyResult",
           "WidthLinear", "solve_width_steady", "width_linear", "film_pressure", "DEFAULT_NZ"]

#: Cells across the half width when the case does not say (numerics.nx sets the cells along x).
DEFAULT_NZ = 24
#: Most Q2 cells along x of a porous finite pad's film (its condensed pad is dense on the film's DOFs).
POROUS_CELLS_X = 12


@dataclass(frozen=True, eq=False)
class FiniteRigidBearing:
    """A rigid slider of fixed tilt over a rigid pad of finite width, discretised.

    Attributes
    ----------
    mesh : FilmMesh2D — the film's Q2 mesh (a half model by default)
    film : FilmProperties — μ (Pa·s), U (m/s), slip length φ (m)
    tilt, length, width : float — m, L and B (m)
    cavitation : str — "none" or "swift_stieber"
    pad : object or None — a porous pad's Dirichlet-to-Neumann operator on the film's free
        DOFs (``.dtn``, sparse or dense, m³/(Pa·s)); None for an impermeable pad
    """

    mesh: FilmMesh2D
    film: FilmProperties
    tilt: float
    length: float
    width: float
    cavitation: str = "none"
    pad: object | None = None

    def __post_init__(self) -> None:
        if self.cavitation not in CAVITATION_MODELS:
            raise UserInputError(f"numerics.cavitation must be one of {CAVITATION_MODELS}, got {self.cavitation!r}")

    def gap(self, h_o: float):
        """h(x) = h_o + m(1 − x/L) as a callable of x (m)."""
        m, L = self.tilt, self.length
        return lambda x: h_o + m * (1.0 - x / L)

    def forms(self, h_o: float) -> FilmForms:
        """The film's forms at ``h_o`` on the free DOFs."""
        f = self.film
        return restrict(film_forms(self.mesh, self.gap(h_o), f.viscosity, f.speed, f.slip_length), self.mesh.free)

    def full_pressure(self, P_free: np.ndarray) -> np.ndarray:
        P = np.zeros(self.mesh.basis.N)
        P[self.mesh.free] = P_free
        return P


def finite_rigid_bearing(*, length: float, width: float, tilt: float, viscosity: float, speed: float,
                         nx: int = 40, nz: int = DEFAULT_NZ, half: bool = True, cavitation: str = "none",
                         permeability: float = 0.0, slip_coefficient: float = 0.1, pad_height: float = 6.25e-3,
                         ny: int = 4) -> FiniteRigidBearing:
    """Build a finite-width rigid pad, impermeable or porous, from plain numbers (SI).

    Parameters
    ----------
    length, width, tilt : float — L, B and m (m)
    viscosity : float — μ (Pa·s)
    speed : float — U (m/s)
    nx, nz : int — Q2 cells along x and across the modelled width
    half : bool — solve the half 0 ≤ z ≤ B/2 with a symmetry edge (True) or the whole width
    cavitation : str — "none" or "swift_stieber"
    permeability : float — k (m²); 0 for an impermeable pad
    slip_coefficient : float — Beavers–Joseph α_BJ (unused for k = 0)
    pad_height : float — H (m), the porous pad's depth (unused for k = 0)
    ny : int — Hex2 cells through a porous pad's depth (:mod:`porolube.pad.darcy3d`)
    """
    if permeability < 0:
        raise UserInputError(f"pad.permeability must be ≥ 0 (m²), got {permeability!r}")
    if slip_coefficient <= 0:
        raise UserInputError(f"pad.slip_coefficient must be > 0, got {slip_coefficient!r}")
    mesh = film_mesh_2d(length, width, nx, nz, half=half)
    porous = permeability > 0
    pad = None
    if porous:
        from porolube.pad.darcy3d import darcy_pad_3d

        pad = darcy_pad_3d(mesh, pad_height, permeability, viscosity, ny=ny)
    slip = float(np.sqrt(permeability) / slip_coefficient) if porous else 0.0
    return FiniteRigidBearing(mesh=mesh, film=FilmProperties(viscosity=viscosity, speed=speed, slip_length=slip),
                              tilt=tilt, length=length, width=width, cavitation=cavitation, pad=pad)


def finite_rigid_bearing_from_case(case, *, half: bool = True, nx: int | None = None, nz: int | None = None,
                                   ny: int | None = None) -> FiniteRigidBearing:
    """The :class:`FiniteRigidBearing` of a case with ``geometry.width`` set (SI floats).

    Cells: :func:`width_cells_x` Q2 cells along x, and across the half width ``numerics.nx``/2
    scaled by B/L (at least :data:`DEFAULT_NZ` / 3 and at most 2 × :data:`DEFAULT_NZ`).
    """
    g, num = case.geometry, case.numerics
    if g.width is None:
        raise UserInputError("geometry.width: the case is a plane (infinitely wide) pad; set a finite width")
    if case.pad.kind != "rigid":
        raise UserInputError("geometry.width: finite widths are available for rigid pads only (pad.kind = \"rigid\")")
    porous = case.pad.permeability > 0
    cells_x = width_cells_x(num.nx, porous) if nx is None else nx
    cells_z = width_cells_z(cells_x, g.width / g.length) if nz is None else nz
    return finite_rigid_bearing(length=g.length, width=g.width, tilt=g.tilt, viscosity=case.lubricant.viscosity,
                                speed=case.operation.speed, nx=cells_x, nz=cells_z, half=half,
                                cavitation=num.cavitation, permeability=case.pad.permeability,
                                slip_coefficient=case.pad.slip_coefficient, pad_height=g.pad_height,
                                ny=width_cells_y(num.ny) if ny is None else ny)


def width_cells_x(nx: int, porous: bool = False) -> int:
    """Q2 cells along x for a case's ``numerics.nx`` (linear cells of the plane film): nx/5, at least 8.

    A Q2 cell has three nodes along x and the film's error falls as the fourth power of the
    cell size there (docs/validation.md, "Finite-width rigid slider"), so nx/5 Q2 cells are
    far finer than the plane film's nx linear cells.  A porous pad's film has at most
    :data:`POROUS_CELLS_X` (its 3-D pad is condensed onto every film DOF, a dense matrix).
    """
    cells = max(8, int(round(nx / 5)))
    return min(cells, POROUS_CELLS_X) if porous else cells


def width_cells_y(ny: int) -> int:
    """Hex2 cells through a porous finite pad's depth for a case's ``numerics.ny`` (Q1 cells of the plane pad): ny/6, at least 3."""
    return max(3, int(round(ny / 6)))


def width_cells_z(cells_x: int, aspect: float) -> int:
    """Q2 cells across the half width for ``cells_x`` along x and B/L = ``aspect``."""
    return int(min(2 * DEFAULT_NZ, max(DEFAULT_NZ // 3, round(0.6 * cells_x * min(aspect, 2.0)))))


# --------------------------------------------------------------------------- the film at one h_o


@dataclass(frozen=True, eq=False)
class _FilmState:
    """The film solved at one h_o: pressures, the Jacobian and the load's derivatives."""

    P: np.ndarray  # free DOFs
    J: sp.csc_matrix | np.ndarray
    dR_dh: np.ndarray
    dR_dhdot: np.ndarray
    load: float
    iterations: int
    weights: np.ndarray  # ∫φ_i on the free DOFs (m²)


def _operator(bearing: FiniteRigidBearing, forms: FilmForms):
    """The film's operator on its free DOFs: sparse, or dense with a porous pad's S added."""
    if bearing.pad is not None:
        return forms.A.toarray() + bearing.pad.dtn
    return sp.csc_matrix(forms.A)


def _factor(J):
    """A ``solve(rhs)`` for J, sparse (SuperLU) or dense (LAPACK)."""
    if sp.issparse(J):
        return spla.splu(sp.csc_matrix(J)).solve
    import scipy.linalg as la

    lu = la.lu_factor(J, check_finite=False)
    return lambda rhs: la.lu_solve(lu, rhs, check_finite=False)


def _diag_scale(d: np.ndarray, A, shift: np.ndarray):
    """diag(d) A + diag(shift), sparse or dense as A."""
    if sp.issparse(A):
        return sp.csc_matrix(sp.diags(d) @ A + sp.diags(shift))
    return d[:, None] * A + np.diag(shift)


def film_pressure(bearing: FiniteRigidBearing, h_o: float, P0: np.ndarray | None = None,
                  *, tol: float = 1e-12, max_iter: int = 40) -> _FilmState:
    """The steady film at slider height ``h_o`` (m): one sparse solve, or semismooth Newton with Swift–Stieber.

    Raises
    ------
    NoSteadyStateError — the complementarity does not converge
    """
    forms = bearing.forms(h_o)
    A = _operator(bearing, forms)
    sym = bearing.mesh.symmetry_factor
    P = _factor(A)(forms.b)
    it = 1
    dR_dh = forms.dA @ P - forms.db
    J, dR_dhdot = A, forms.mass
    if bearing.cavitation == "swift_stieber":
        p_s = max(float(np.max(np.abs(P))), 1e-30)
        r_s = max(float(np.max(np.abs(forms.b))), 1e-300)
        P = np.maximum(P, 0.0) if P0 is None else np.array(P0, dtype=float)
        for it in range(1, max_iter + 1):
            R = A @ P - forms.b
            psi, da, db = fischer_burmeister(P / p_s, R / r_s)
            if np.max(np.abs(psi)) <= tol and it > 1:
                break
            J = _diag_scale(db / r_s, A, da / p_s)
            P = P - _factor(J)(psi)
        else:
            raise NoSteadyStateError(f"finite-width film: the Swift–Stieber complementarity did not converge in "
                                     f"{max_iter} semismooth Newton steps at h_o = {h_o:.4e} m",
                                     diagnostics={"h_o_m": h_o})
        R = A @ P - forms.b
        psi, da, db = fischer_burmeister(P / p_s, R / r_s)
        J = _diag_scale(db / r_s, A, da / p_s)
        dR_dh = (db / r_s) * (forms.dA @ P - forms.db)
        dR_dhdot = (db / r_s) * forms.mass
    return _FilmState(P=P, J=J, dR_dh=dR_dh, dR_dhdot=dR_dhdot, load=sym * float(forms.mass @ P), iterations=it,
                      weights=forms.mass)


def _load_derivatives(bearing: FiniteRigidBearing, state: _FilmState, h_o: float) -> tuple[float, float]:
    """(K, B): −dW/dh_o (N/m) and −∂W/∂ḣ_o (N·s/m) from the exact Jacobian."""
    sym = bearing.mesh.symmetry_factor
    solve = _factor(state.J)
    k = sym * float(state.weights @ solve(state.dR_dh))
    b = sym * float(state.weights @ solve(state.dR_dhdot))
    return k, b


# --------------------------------------------------------------------------- results


@dataclass(frozen=True, eq=False)
class WidthSteadyResult:
    """The steady state of a finite-width rigid pad.

    Attributes
    ----------
    success : bool
    message : str
    iterations : int — Newton iterations in h_o
    residual_history : tuple of float — |W(h_o)/W − 1| after each iteration
    load : float — W carried, ∫∫ P dA (N)
    width : float — B (m)
    h_o : float — outlet film (m)
    min_film : float — minimum film thickness (m): h_o on a rigid pad
    max_pressure : float — max P (Pa), and where: ``max_pressure_x``, ``max_pressure_z`` (m;
        z from a side edge, the mid-width line at B/2)
    inlet_flow, outlet_flow, side_flow : float — flow in at x = 0, out at x = L and out through
        the two side edges (m³/s)
    leakage : float — flow into the pad (m³/s); 0 for an impermeable pad
    x, P, h : ndarray — the mid-width section z = B/2: nodes (m), pressure (Pa), film (m)
    P_dofs : ndarray — the film pressure at every DOF of ``mesh`` (Pa)
    mesh : FilmMesh2D
    """

    success: bool
    message: str
    iterations: int
    residual_history: tuple[float, ...]
    load: float
    width: float
    h_o: float
    min_film: float
    max_pressure: float
    max_pressure_x: float
    max_pressure_z: float
    inlet_flow: float
    outlet_flow: float
    side_flow: float
    leakage: float
    x: np.ndarray = field(repr=False)
    P: np.ndarray = field(repr=False)
    h: np.ndarray = field(repr=False)
    P_dofs: np.ndarray = field(repr=False)
    mesh: FilmMesh2D = field(repr=False)
    pore_pressure: None = None

    def __repr__(self) -> str:
        return (f"<WidthSteadyResult h_o = {self.h_o * 1e6:.4f} µm, W = {self.load:.4g} N, B = {self.width * 1e3:g} "
                f"mm: {self.message}>")

    def to_dict(self) -> dict:
        """Scalars with unit-suffixed keys (for result.json): totals for the pad."""
        return {
            "success": self.success,
            "message": self.message,
            "iterations": self.iterations,
            "h_o_m": self.h_o,
            "load_N": self.load,
            "width_m": self.width,
            "min_film_m": self.min_film,
            "inlet_film_m": float(self.h[0]),
            "max_pressure_Pa": self.max_pressure,
            "max_pressure_x_m": self.max_pressure_x,
            "max_pressure_z_m": self.max_pressure_z,
            "inlet_flow_m3_per_s": self.inlet_flow,
            "outlet_flow_m3_per_s": self.outlet_flow,
            "side_flow_m3_per_s": self.side_flow,
            "leakage_m3_per_s": self.leakage,
        }


@dataclass(frozen=True)
class WidthLinear:
    """Small-motion coefficients of a finite pad's film (totals for the pad).

    Attributes
    ----------
    stiffness : float — K = −dW/dh_o (N/m)
    damping : float — B = −∂W/∂ḣ_o (N·s/m)
    """

    stiffness: float
    damping: float

    @property
    def tau(self) -> float:
        """B/K (s)."""
        return self.damping / self.stiffness

    def to_dict(self) -> dict:
        return {"stiffness_N_per_m": self.stiffness, "damping_Ns_per_m": self.damping, "tau_s": self.tau}


def _edge_flows(bearing: FiniteRigidBearing, P: np.ndarray, h_o: float) -> tuple[float, float, float]:
    """(inlet, outlet, side) flows (m³/s) from the reactions at the ambient DOFs.

    The film's residual at an ambient DOF i is −∮ q·n φ_i: its reaction is the flow out of
    the film through the edge near i.  A corner DOF's reaction is shared half and half
    between its two edges.
    """
    fm, f = bearing.mesh, bearing.film
    forms = film_forms(fm, bearing.gap(h_o), f.viscosity, f.speed, f.slip_length)
    out = -(forms.A @ P - forms.b)
    x, z = fm.dof_x, fm.dof_z
    tol = 1e-9 * bearing.length
    inlet, outlet = x < tol, x > bearing.length - tol
    side = (z < tol) | ((z > bearing.width - tol) if not fm.half else False)
    w_side = np.where(side, np.where(inlet | outlet, 0.5, 1.0), 0.0)
    w_in = np.where(inlet, np.where(side, 0.5, 1.0), 0.0)
    w_out = np.where(outlet, np.where(side, 0.5, 1.0), 0.0)
    sym = fm.symmetry_factor
    return -sym * float(w_in @ out), sym * float(w_out @ out), sym * float(w_side @ out)


def _probe(fm: FilmMesh2D, P: np.ndarray, x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The Q2 pressure field at points (x, z) (Pa)."""
    return fm.basis.probes(np.vstack([np.ravel(x), np.ravel(z)])) @ P


def _mid_section(fm: FilmMesh2D, P: np.ndarray, n: int = 401) -> tuple[np.ndarray, np.ndarray]:
    """(x, P) along the mid-width line z = B/2 at ``n`` points (the Q2 field sampled; a half model's
    symmetry edge)."""
    x = np.linspace(0.0, fm.length, n)
    z = np.full(n, 0.5 * fm.width * (1.0 - 1e-12))  # inside the mesh of a half model
    return x, _probe(fm, P, x, z)


def _pressure_peak(fm: FilmMesh2D, P: np.ndarray) -> tuple[float, float, float]:
    """(max P, x, z) of the Q2 field: the largest DOF value refined on a 41 × 41 sampling of the
    cells around it (Pa, m, m)."""
    i = int(np.argmax(P))
    x0, z0 = fm.dof_x[i], fm.dof_z[i]
    xs, zs = np.unique(fm.mesh.p[0]), np.unique(fm.mesh.p[1])
    def span(v, nodes):
        j = np.searchsorted(nodes, v)
        return nodes[max(j - 1, 0)], nodes[min(j + 1, nodes.size - 1)]
    (xa, xb), (za, zb) = span(x0, xs), span(z0, zs)
    gx, gz = np.meshgrid(np.linspace(xa, xb, 41), np.linspace(za, zb * (1.0 - 1e-12), 41))
    values = _probe(fm, P, gx, gz)
    k = int(np.argmax(values))
    if values[k] <= P[i]:
        return float(P[i]), float(x0), float(z0)
    return float(values[k]), float(gx.ravel()[k]), float(gz.ravel()[k])


def _steady_result(bearing, state: _FilmState, h_o: float, iterations: int, history) -> WidthSteadyResult:
    fm = bearing.mesh
    P = bearing.full_pressure(state.P)
    inlet, outlet, side = _edge_flows(bearing, P, h_o)
    peak, peak_x, peak_z = _pressure_peak(fm, P)
    x, p_mid = _mid_section(fm, P)
    return WidthSteadyResult(
        success=True, message=f"converged in {iterations} Newton iterations in h_o",
        iterations=iterations, residual_history=tuple(history), load=state.load, width=bearing.width, h_o=h_o,
        min_film=h_o, max_pressure=peak, max_pressure_x=peak_x, max_pressure_z=peak_z,
        inlet_flow=inlet, outlet_flow=outlet, side_flow=side,
        leakage=0.0 if bearing.pad is None else fm.symmetry_factor * float(np.sum(bearing.pad.dtn @ state.P)),
        x=x, P=p_mid, h=bearing.gap(h_o)(x), P_dofs=P, mesh=fm)


def solve_width_steady(bearing: FiniteRigidBearing, load: float, *, tol: float = 1e-12,
                       max_iter: int = 50) -> WidthSteadyResult:
    """The load-controlled steady state: h_o such that the film carries ``load`` (N).

    Newton in log h_o from the plane slider at the mean load W/B (which the finite pad
    carries at a thinner film), the step limited to a factor e per iteration.

    Raises
    ------
    NoSteadyStateError — Newton did not converge (the diagnostics carry the history)
    """
    if not (np.isfinite(load) and load > 0):
        raise UserInputError(f"operation.load must be positive (N), got {load!r}")
    f = bearing.film
    h_o = wedge_outlet_film(load / bearing.width, bearing.tilt, bearing.length, f.viscosity, f.speed)
    history: list[float] = []
    state = None
    for it in range(1, max_iter + 1):
        state = film_pressure(bearing, h_o, None if state is None else state.P)
        excess = state.load / load - 1.0
        history.append(abs(excess))
        if abs(excess) <= tol:
            return _steady_result(bearing, state, h_o, it, history)
        k, _ = _load_derivatives(bearing, state, h_o)
        if not (np.isfinite(k) and k > 0):
            break
        # W(h_o) − W = 0 in s = log h_o: dW/ds = −K h_o
        step = float(np.clip((state.load - load) / (k * h_o), -1.0, 1.0))
        h_o = h_o * np.exp(step)
    raise NoSteadyStateError(
        f"finite-width steady state: Newton in h_o did not converge in {max_iter} iterations; last |W/W_target − 1| "
        f"= {history[-1] if history else float('nan'):.2e} > {tol:.0e}",
        diagnostics={"residual_history": history, "h_o_m": h_o})


def width_linear(bearing: FiniteRigidBearing, steady: WidthSteadyResult) -> WidthLinear:
    """K = −dW/dh_o (N/m) and B = −∂W/∂ḣ_o (N·s/m) at the steady state, from the exact Jacobian."""
    state = film_pressure(bearing, steady.h_o, steady.P_dofs[bearing.mesh.free])
    k, b = _load_derivatives(bearing, state, steady.h_o)
    return WidthLinear(stiffness=k, damping=b)


# public names of the section samplers, shared with the finite flexible pad (coupled/flexible_width.py)
probe_field = _probe
mid_section = _mid_section
pressure_peak = _pressure_peak
