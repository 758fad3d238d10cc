"""The rigid-pad bearing: film on a rigid (impermeable or porous) pad (docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions").

Unknowns are the interior film pressures P_1 … P_{N−1} and the slider height h_o;
the slider's tilt m is fixed and the pad does not deform, so h = h_o + m(1 − x/L)
and ∂h/∂t = ḣ_o at every node.  A porous pad enters only through its
Dirichlet-to-Neumann matrix (leakage L = S P, :mod:`porolube.pad.darcy`); the
system stays one Newton system in (P, h_o), monolithic in the film and the
condensed pad.  :func:`rigid_system` evaluates the mass balances, the load
balance and their exact Jacobian, which the steady, creep and linear solvers
share.

References
----------
docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions" (rigid porous pad).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from porolube.coupled.bearing import SliderBearing
from porolube.errors import UserInputError
# FilmGrid: the annotation of SliderBearing's inherited field, resolved here by the API reference
from porolube.film.reynolds import FilmGrid, FilmProperties, film_grid, film_jacobian, film_residual, fischer_burmeister
from porolube.pad.darcy import DarcyPad, rigid_porous_pad
from porolube.pad.mesh import PadMesh, pad_mesh as build_pad_mesh

@dataclass(frozen=True, eq=False)
class RigidBearing(SliderBearing):
    """A rigid slider of fixed tilt over a rigid pad, discretised.

    Attributes
    ----------
    grid, film, tilt, length, cavitation : as :class:`SliderBearing`; the film thickness
        is the slider gap, h = h_o + m(1 − x/L)
    pad : DarcyPad or None — the condensed porous pad; None for an impermeable pad
    """

    pad: DarcyPad | None = None

    @property
    def porous(self) -> bool:
        return self.pad is not None

    def leakage(self, P: np.ndarray) -> np.ndarray:
        """Nodal flow into the pad (m²/s); zeros for an impermeable pad."""
        if self.pad is None:
            return np.zeros(self.grid.n_nodes)
        return self.pad.leakage(P)


def rigid_bearing(
    *,
    length: float,
    pad_height: float,
    tilt: float,
    viscosity: float,
    speed: float,
    permeability: float = 0.0,
    slip_coefficient: float = 0.1,
    nx: int = 100,
    ny: int = 30,
    first_dx: float | None = None,
    first_dy: float | None = None,
    cavitation: str = "none",
    pad_mesh: PadMesh | None = None,
) -> RigidBearing:
    """Build a rigid-pad bearing from plain numbers (SI).

    Parameters
    ----------
    length : float — pad length L (m)
    pad_height : float — pad height H (m)
    tilt : float — fixed tilt m (m)
    viscosity : float — lubricant (and pore fluid) viscosity μ (Pa·s)
    speed : float — slider speed U (m/s)
    permeability : float — k (m²); 0 for an impermeable pad
    slip_coefficient : float — Beavers–Joseph α_BJ (dimensionless), > 0
    nx, ny : int — pad cells along x and through y (ny unused when k = 0)
    first_dx, first_dy : float, optional — smallest cells at the walls and the surface (m)
    cavitation : str — "none" or "swift_stieber"
    pad_mesh : PadMesh, optional — a mesh to use instead of the one nx, ny, first_dx and
        first_dy describe (a flexible pad's corner mesh, for its rigid counterpart)

    Returns
    -------
    RigidBearing

    References
    ----------
    docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Pad equations and boundary conditions".
    """
    if permeability < 0:
        raise UserInputError(f"pad.permeability must be ≥ 0 (m²), got {permeability!r}")
    if slip_coefficient <= 0:
        raise UserInputError(f"pad.slip_coefficient must be > 0, got {slip_coefficient!r}")
    mesh = pad_mesh if pad_mesh is not None else build_pad_mesh(length, pad_height, nx, max(ny, 1),
                                                               first_dx=first_dx, first_dy=first_dy)
    porous = permeability > 0
    slip = float(np.sqrt(permeability) / slip_coefficient) if porous else 0.0
    return RigidBearing(
        grid=film_grid(mesh.x_nodes),
        film=FilmProperties(viscosity=viscosity, speed=speed, slip_length=slip),
        tilt=tilt,
        length=length,
        pad=rigid_porous_pad(mesh, permeability, viscosity) if porous else None,
        cavitation=cavitation,
    )


def rigid_bearing_from_case(case) -> RigidBearing:
    """A :class:`RigidBearing` from a case (SI floats), with the case's mesh.

    Parameters
    ----------
    case : porolube.io.case.Case — a rigid pad (``pad.kind = "rigid"``)

    Raises
    ------
    UserInputError — a flexible pad
    """
    if case.pad.kind != "rigid":
        raise UserInputError(f"pad.kind = {case.pad.kind!r}: a rigid-pad bearing needs pad.kind = \"rigid\"")
    g, num = case.geometry, case.numerics
    return rigid_bearing(
        length=g.length,
        pad_height=g.pad_height,
        tilt=g.tilt,
        viscosity=case.lubricant.viscosity,
        speed=case.operation.speed,
        permeability=case.pad.permeability,
        slip_coefficient=case.pad.slip_coefficient,
        nx=num.nx,
        ny=num.ny,
        first_dx=num.first_dx,
        first_dy=num.first_dy,
        cavitation=num.cavitation,
    )


@dataclass(frozen=True, eq=False)
class RigidSystem:
    """Residuals and exact Jacobian of the rigid-pad equations at one state.

    Attributes
    ----------
    R : ndarray — control-volume mass balances (or their complementarity form) (m²/s)
    dR_dP : sparse or ndarray — ∂R/∂P at the interior nodes
    dR_dh_o : ndarray — ∂R/∂h_o at fixed ḣ_o (m/s)
    dR_dhdot_o : ndarray — ∂R/∂ḣ_o (m)
    load_weights : ndarray — ∂W/∂P_i = |V_i| (m), so W = load_weights · P
    """

    R: np.ndarray
    dR_dP: sp.csr_matrix | np.ndarray
    dR_dh_o: np.ndarray
    dR_dhdot_o: np.ndarray
    load_weights: np.ndarray


def rigid_system(
    bearing: RigidBearing,
    P_interior: np.ndarray,
    h_o: float,
    hdot_o: float,
    *,
    pressure_scale: float = 1.0,
    flux_scale: float = 1.0,
) -> RigidSystem:
    """Evaluate the rigid-pad mass balances and their exact Jacobian.

    Parameters
    ----------
    bearing : RigidBearing
    P_interior : ndarray — P_1 … P_{N−1} (Pa)
    h_o : float — slider height (m)
    hdot_o : float — dh_o/dt (m/s)
    pressure_scale, flux_scale : float — P and R scales for the Swift–Stieber
        complementarity ψ(P/P_s, R/R_s) (Pa, m²/s); unused without cavitation

    Returns
    -------
    RigidSystem — with Swift–Stieber the rows are R_s·ψ(P_i/P_s, R_i/R_s), which
    vanish exactly where P_i ≥ 0, R_i ≥ 0, P_i R_i = 0.

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    grid, film = bearing.grid, bearing.film
    P = bearing.full_pressure(P_interior)
    h = bearing.slider_gap(h_o)
    hdot = np.full(grid.n_nodes, hdot_o)
    leak = bearing.leakage(P)
    R = film_residual(P, h, hdot, leak, grid, film)
    jac = film_jacobian(P, h, grid, film)
    dR_dP: sp.csr_matrix | np.ndarray = jac.dP
    if bearing.pad is not None:
        # dR/dL is the interior selection, and dL/dP = S restricted to interior columns
        dR_dP = jac.dP.toarray() + bearing.pad.dtn[1:-1, 1:-1]
    dR_dh = jac.dh_o()
    dR_dhdot = grid.volume[1:-1].copy()
    if bearing.cavitation == "swift_stieber":
        psi, da, db = fischer_burmeister(P_interior / pressure_scale, R / flux_scale)
        # row-scale by db (∂ψ/∂R) and add da/P_s · R_s on the diagonal
        diag = da * flux_scale / pressure_scale
        if sp.issparse(dR_dP):
            dR_dP = (sp.diags(db) @ dR_dP + sp.diags(diag)).tocsr()
        else:
            dR_dP = db[:, None] * dR_dP + np.diag(diag)
        R = flux_scale * psi
        dR_dh = db * dR_dh
        dR_dhdot = db * dR_dhdot
    return RigidSystem(R=R, dR_dP=dR_dP, dR_dh_o=dR_dh, dR_dhdot_o=dR_dhdot, load_weights=grid.volume[1:-1])


class BorderedLU:
    """LU factors of the bordered matrix [[A, c], [vᵀ, d]] (film block, h_o column, load row).

    A dense A (porous pad, condensed) uses LAPACK; a sparse A (impermeable pad,
    tridiagonal) uses SuperLU.  Unknowns and equations are scaled by the caller.
    """

    def __init__(self, A: sp.csr_matrix | np.ndarray, c: np.ndarray, v: np.ndarray, d: float = 0.0):
        import scipy.linalg as la
        import scipy.sparse.linalg as spla

        if sp.issparse(A):
            M = sp.bmat([[A, c[:, None]], [v[None, :], np.array([[d]])]], format="csc")
            self._lu = spla.splu(M)
            self._solve = self._lu.solve
        else:
            M = np.block([[A, c[:, None]], [v[None, :], np.array([[d]])]])
            self._lu = la.lu_factor(M, check_finite=False)
            self._solve = lambda b: la.lu_solve(self._lu, b, check_finite=False)

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        return self._solve(np.asarray(rhs, dtype=float))
