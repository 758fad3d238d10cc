"""Conservative finite volumes for the modified Reynolds equation (docs/theory.md, "Film: modified Reynolds equation").

The film lives on the pad mesh's top vertices x_0 < … < x_N (so the film and a
pad share nodes).  Node i owns the control volume [x_{i−½}, x_{i+½}] between
cell midpoints; nodes 0 and N carry P = 0.  The mass balance of control volume i
is

    R_i = q_{i+½} − q_{i−½} + |V_i| ∂h_i/∂t + L_i = 0,   i = 1 … N−1,

where L_i is the volume flow per unit depth leaving the film into the pad through
the control volume's base (L_i = −∫_{V_i} w_y dx, the pad's consistent nodal
flux).  The face flux of cell c = [x_c, x_{c+1}] comes from integrating
q = −(h³Φ/12μ) P′ + U hΨ/2 exactly across the cell with q held constant:

    P_{c+1} − P_c = (U/2) I₂ − q I₃,   I₃ = ∫ 12μ/(h³Φ) dx,   I₂ = ∫ 12μ Ψ/(h²Φ) dx,

so q_c = ((U/2) I₂ − (P_{c+1} − P_c)) / I₃ — a harmonic-mean (exact-integral) face
coefficient.  h is linear between nodes and the integrals use Gauss–Legendre
points, so when q is constant (a steady impermeable film) the nodal pressures are
exact on any graded grid, and the only discretisation error left is the
trapezoidal load integral, which is second order.  The tangential Darcy velocity
in the pad (O(k/h²) against the film's) is neglected (docs/theory.md, "Film: modified Reynolds equation").

Every kernel here is a pure function of arrays.  :func:`film_jacobian` gives the
exact derivatives of R with respect to P, the nodal film thickness, its rate and
the nodal leakage flux as sparse matrices; derivatives with respect to h_o and
the pad surface displacement u_y follow by the chain rule
(∂h/∂h_o = 1, ∂h/∂u_y = −1).

References
----------
docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation".
"""
from __future__ import annotations

import functools

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from porolube.errors import UserInputError


@dataclass(frozen=True)
class FilmProperties:
    """Material and operating constants of the film.

    Attributes
    ----------
    viscosity : float — lubricant viscosity μ (Pa·s)
    speed : float — slider speed U (m/s)
    slip_length : float — Beavers–Joseph slip length φ = √k/α_BJ (m); 0 for an impermeable pad
    """

    viscosity: float
    speed: float
    slip_length: float = 0.0

    def __post_init__(self) -> None:
        if not (np.isfinite(self.viscosity) and self.viscosity > 0):
            raise UserInputError(f"viscosity must be positive (Pa·s), got {self.viscosity!r}")
        if not np.isfinite(self.speed):
            raise UserInputError(f"speed must be finite (m/s), got {self.speed!r}")
        if not (np.isfinite(self.slip_length) and self.slip_length >= 0):
            raise UserInputError(f"slip length must be ≥ 0 (m), got {self.slip_length!r}")


@dataclass(frozen=True, eq=False)
class FilmGrid:
    """A node-centred 1-D grid on the pad surface.

    Attributes
    ----------
    x : ndarray — node positions x_0 = 0 < … < x_N = L (m)
    dx : ndarray — cell widths x_{c+1} − x_c (m), length N
    volume : ndarray — control-volume widths |V_i| (m), length N + 1 (half cells at the ends)
    gauss_xi : ndarray — Gauss–Legendre points on [0, 1] used inside each cell
    gauss_w : ndarray — their weights (sum 1)
    """

    x: np.ndarray
    dx: np.ndarray
    volume: np.ndarray
    gauss_xi: np.ndarray
    gauss_w: np.ndarray

    @property
    def n_nodes(self) -> int:
        return int(self.x.size)

    @property
    def interior(self) -> slice:
        """Nodes that carry an unknown pressure (all but the two ends)."""
        return slice(1, self.x.size - 1)


def film_grid(x_nodes: np.ndarray, n_gauss: int = 4) -> FilmGrid:
    """Build the film grid on the given nodes (e.g. ``PadMesh.x_nodes``).

    Parameters
    ----------
    x_nodes : ndarray — increasing node positions, first 0 and last L (m)
    n_gauss : int — Gauss–Legendre points per cell for the face integrals

    Returns
    -------
    FilmGrid
    """
    x = np.array(x_nodes, dtype=float)
    if x.ndim != 1 or x.size < 3:
        raise UserInputError(f"the film needs at least 3 nodes, got {x.size}")
    dx = np.diff(x)
    if np.any(dx <= 0):
        raise UserInputError("film nodes must be strictly increasing")
    volume = np.zeros_like(x)
    volume[:-1] += 0.5 * dx
    volume[1:] += 0.5 * dx
    xi, w = np.polynomial.legendre.leggauss(n_gauss)
    for arr in (x, dx, volume):
        arr.setflags(write=False)
    return FilmGrid(x=x, dx=dx, volume=volume, gauss_xi=0.5 * (xi + 1.0), gauss_w=0.5 * w)


def film_thickness(x: np.ndarray, h_o: float, tilt: float, length: float, u_y: np.ndarray | None = None) -> np.ndarray:
    """Film thickness h = h_o + m(1 − x/L) − u_y (m).

    Parameters
    ----------
    x : ndarray — positions (m)
    h_o : float — slider height above the undeformed outlet corner (m)
    tilt : float — fixed tilt m = h_i − h_i/a (m)
    length : float — pad length L (m)
    u_y : ndarray, optional — pad surface displacement (m), compression negative

    References
    ----------
    docs/theory.md, "Geometry and film thickness".
    """
    h = h_o + tilt * (1.0 - np.asarray(x, dtype=float) / length)
    if u_y is not None:
        h = h - u_y
    return h


def slip_factors(h: np.ndarray, slip_length: float) -> tuple[np.ndarray, np.ndarray]:
    """Beavers–Joseph factors Φ = (h + 4φ)/(h + φ) and Ψ = (h + 2φ)/(h + φ) (dimensionless).

    Parameters
    ----------
    h : ndarray — film thickness (m)
    slip_length : float — φ (m)

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    h = np.asarray(h, dtype=float)
    phi = slip_length
    return (h + 4.0 * phi) / (h + phi), (h + 2.0 * phi) / (h + phi)


def _poiseuille_kernel(h: np.ndarray, mu: float, phi: float) -> tuple[np.ndarray, np.ndarray]:
    """f₃ = 12μ/(h³Φ) and df₃/dh."""
    f = 12.0 * mu * (h + phi) / (h**3 * (h + 4.0 * phi))
    return f, f * (1.0 / (h + phi) - 3.0 / h - 1.0 / (h + 4.0 * phi))


def _couette_kernel(h: np.ndarray, mu: float, phi: float) -> tuple[np.ndarray, np.ndarray]:
    """f₂ = 12μΨ/(h²Φ) and df₂/dh."""
    f = 12.0 * mu * (h + 2.0 * phi) / (h**2 * (h + 4.0 * phi))
    return f, f * (1.0 / (h + 2.0 * phi) - 2.0 / h - 1.0 / (h + 4.0 * phi))


@dataclass(frozen=True, eq=False)
class FaceCoefficients:
    """Cell integrals I₃, I₂ and their derivatives with respect to the two end-node films.

    Attributes
    ----------
    I3 : ndarray — ∫ 12μ/(h³Φ) dx over each cell (Pa·s/m²)
    I2 : ndarray — ∫ 12μΨ/(h²Φ) dx over each cell (Pa·s/m)
    dI3_left, dI3_right : ndarray — ∂I₃/∂h_c, ∂I₃/∂h_{c+1}
    dI2_left, dI2_right : ndarray — ∂I₂/∂h_c, ∂I₂/∂h_{c+1}
    """

    I3: np.ndarray
    I2: np.ndarray
    dI3_left: np.ndarray
    dI3_right: np.ndarray
    dI2_left: np.ndarray
    dI2_right: np.ndarray


def face_coefficients(h: np.ndarray, grid: FilmGrid, film: FilmProperties) -> FaceCoefficients:
    """Exact-integral face coefficients of every cell for nodal film ``h`` (m), linear in each cell.

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation"; the module docstring gives the construction.
    """
    h = np.asarray(h, dtype=float)
    if np.any(h <= 0):
        raise UserInputError(f"film thickness must stay positive, min h = {h.min():.3e} m")
    xi, w = grid.gauss_xi, grid.gauss_w
    hl, hr = h[:-1, None], h[1:, None]
    hg = (1.0 - xi) * hl + xi * hr
    f3, d3 = _poiseuille_kernel(hg, film.viscosity, film.slip_length)
    f2, d2 = _couette_kernel(hg, film.viscosity, film.slip_length)
    dx = grid.dx
    return FaceCoefficients(
        I3=dx * (f3 @ w),
        I2=dx * (f2 @ w),
        dI3_left=dx * ((d3 * (1.0 - xi)) @ w),
        dI3_right=dx * ((d3 * xi) @ w),
        dI2_left=dx * ((d2 * (1.0 - xi)) @ w),
        dI2_right=dx * ((d2 * xi) @ w),
    )


def face_flux(P: np.ndarray, h: np.ndarray, grid: FilmGrid, film: FilmProperties) -> np.ndarray:
    """Volume flux per unit depth through each cell q_c (m²/s).

    Parameters
    ----------
    P : ndarray — nodal film pressure, length N + 1 (Pa)
    h : ndarray — nodal film thickness, length N + 1 (m)
    grid : FilmGrid
    film : FilmProperties

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    fc = face_coefficients(h, grid, film)
    return (0.5 * film.speed * fc.I2 - np.diff(P)) / fc.I3


def film_residual(
    P: np.ndarray,
    h: np.ndarray,
    hdot: np.ndarray,
    leak: np.ndarray,
    grid: FilmGrid,
    film: FilmProperties,
) -> np.ndarray:
    """Mass-balance residual of every interior control volume (m²/s).

    Parameters
    ----------
    P : ndarray — nodal pressure, length N + 1, with P_0 = P_N = 0 (Pa)
    h : ndarray — nodal film thickness (m)
    hdot : ndarray — nodal ∂h/∂t (m/s)
    leak : ndarray — nodal flow into the pad L_i (m²/s), length N + 1
    grid : FilmGrid
    film : FilmProperties

    Returns
    -------
    ndarray — R_i, i = 1 … N−1 (m²/s); zero at a solution.

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    q = face_flux(P, h, grid, film)
    i = grid.interior
    return q[1:] - q[:-1] + grid.volume[i] * np.asarray(hdot)[i] + np.asarray(leak)[i]


@dataclass(frozen=True, eq=False)
class FilmJacobian:
    """Exact derivatives of :func:`film_residual` (rows: interior nodes 1 … N−1).

    Attributes
    ----------
    dP : sparse (N−1, N−1) — ∂R/∂P at the interior nodes (m²/(s·Pa))
    dh : sparse (N−1, N+1) — ∂R/∂h at every node (m/s)
    dhdot : sparse (N−1, N+1) — ∂R/∂(∂h/∂t) (m)
    dleak : sparse (N−1, N+1) — ∂R/∂L (dimensionless; a selection)
    """

    dP: sp.csr_matrix
    dh: sp.csr_matrix
    dhdot: sp.csr_matrix
    dleak: sp.csr_matrix

    def dh_o(self) -> np.ndarray:
        """∂R/∂h_o for a rigid slider: h depends on h_o with ∂h/∂h_o = 1 at every node (m/s)."""
        return np.asarray(self.dh.sum(axis=1)).ravel()

    def du_y(self) -> sp.csr_matrix:
        """∂R/∂u_y at the nodes: h = h_s − u_y, so it is −∂R/∂h (m/s)."""
        return -self.dh


def film_jacobian(P: np.ndarray, h: np.ndarray, grid: FilmGrid, film: FilmProperties) -> FilmJacobian:
    """Exact Jacobian of :func:`film_residual` with respect to P, h, ∂h/∂t and L.

    The residual is linear in ∂h/∂t and L, so those blocks do not depend on them.

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    fc = face_coefficients(h, grid, film)
    n = grid.n_nodes
    q = (0.5 * film.speed * fc.I2 - np.diff(P)) / fc.I3
    inv = 1.0 / fc.I3
    # ∂q_c/∂h_c and ∂q_c/∂h_{c+1}
    half_u = 0.5 * film.speed
    dq_dl = (half_u * fc.dI2_left - q * fc.dI3_left) * inv
    dq_dr = (half_u * fc.dI2_right - q * fc.dI3_right) * inv

    rows = np.arange(n - 2)  # row r is node i = r + 1; cells r + 1 (right) and r (left)
    right, left = rows + 1, rows
    # R_i = q_i − q_{i−1}: full-node columns i−1, i, i+1 (tridiagonal, built straight in CSR:
    # this runs once per Newton iteration of every creep step)
    # fresh copies of the cached patterns: a consumer may edit a matrix's indices in place
    full, inner, one = ([a.copy() for a in pat] for pat in _tridiagonal_pattern(n))
    dP_bands = np.column_stack([-inv[left], inv[right] + inv[left], -inv[right]]).ravel()
    dP = sp.csr_matrix((dP_bands[1:-1], *inner), shape=(n - 2, n - 2))  # interior columns only
    dh = sp.csr_matrix((np.column_stack([-dq_dl[left], dq_dl[right] - dq_dr[left], dq_dr[right]]).ravel(), *full),
                       shape=(n - 2, n))
    dhdot = sp.csr_matrix((grid.volume[1:-1].copy(), *one), shape=(n - 2, n))
    dleak = sp.csr_matrix((np.ones(n - 2), *one), shape=(n - 2, n))
    return FilmJacobian(dP=dP, dh=dh, dhdot=dhdot, dleak=dleak)


@functools.lru_cache(maxsize=8)
def _tridiagonal_pattern(n: int) -> tuple[tuple[np.ndarray, np.ndarray], ...]:
    """CSR (indices, indptr) of the film's (n−2)-row Jacobian blocks for n nodes.

    * against all n nodes: row r holds columns r, r+1, r+2;
    * against the n−2 interior nodes: columns r−1, r, r+1, less the two that fall off the ends;
    * the diagonal selection: column r+1 of row r.
    """
    rows = np.arange(n - 2)
    full = ((rows[:, None] + np.arange(3)).ravel(), 3 * np.arange(n - 1))
    inner_ptr = np.clip(3 * np.arange(n - 1) - 1, 0, 3 * (n - 2) - 2)
    inner = ((rows[:, None] + np.arange(-1, 2)).ravel()[1:-1], inner_ptr)
    one = (rows + 1, np.arange(n - 1))
    return full, inner, one


def film_load(P: np.ndarray, grid: FilmGrid) -> float:
    """Load per unit depth ∫ P dx = Σ |V_i| P_i (N/m), the trapezoidal rule on the nodes.

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation" (load balance).
    """
    return float(grid.volume @ np.asarray(P))


def load_centre(P: np.ndarray, grid: FilmGrid) -> float:
    """Centre of pressure x̄ = ∫ x P dx / ∫ P dx (m), trapezoidal on the nodes."""
    P = np.asarray(P)
    return float((grid.volume * grid.x) @ P / (grid.volume @ P))


def shear_force(P: np.ndarray, h: np.ndarray, grid: FilmGrid, film: FilmProperties) -> float:
    """Shear force per unit depth on the slider, F = ∫ τ dx (N/m), positive against the motion.

    The slider's wall shear from the Couette–Poiseuille profile with slip is
    τ = μU/(h + φ) + (hΨ/2) ∂P/∂x.  The Couette part is integrated with the cell's
    Gauss points; the pressure part uses the cell-average hΨ/2 times the cell's
    pressure jump.  The horizontal pressure force on the tilted slider is not included.

    References
    ----------
    Derivation in docs/theory.md ("Film: modified Reynolds equation").
    """
    xi, w = grid.gauss_xi, grid.gauss_w
    hg = (1.0 - xi) * np.asarray(h)[:-1, None] + xi * np.asarray(h)[1:, None]
    phi = film.slip_length
    couette = grid.dx * ((film.viscosity * film.speed / (hg + phi)) @ w)
    half_h_psi = (0.5 * hg * (hg + 2.0 * phi) / (hg + phi)) @ w
    return float(np.sum(couette + half_h_psi * np.diff(P)))


@dataclass(frozen=True)
class SubAmbient:
    """Where the film pressure falls below ambient.

    Attributes
    ----------
    min_pressure : float — min P (Pa); ≥ 0 when nothing is sub-ambient
    length : float — length of the zone with P < 0, P linear between nodes (m)
    """

    min_pressure: float
    length: float


def sub_ambient(P: np.ndarray, x: np.ndarray) -> SubAmbient:
    """Minimum pressure and the length of the sub-ambient zone (P linear between nodes).

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    P = np.asarray(P, dtype=float)
    x = np.asarray(x, dtype=float)
    pl, pr, dx = P[:-1], P[1:], np.diff(x)
    both = (pl < 0) & (pr < 0)
    length = float(np.sum(dx[both]))
    cross = (pl < 0) != (pr < 0)
    frac = np.where(pl[cross] < 0, pl[cross], pr[cross]) / (pl[cross] - pr[cross])
    length += float(np.sum(dx[cross] * np.abs(frac)))
    return SubAmbient(min_pressure=float(P.min()), length=length)


def fischer_burmeister(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fischer–Burmeister function ψ(a, b) = a + b − √(a² + b²) and its derivatives.

    ψ = 0 ⇔ a ≥ 0, b ≥ 0, a·b = 0.  At a = b = 0 (not differentiable) the
    generalised derivative (1 − 1/√2, 1 − 1/√2) is returned.

    Returns
    -------
    (ψ, ∂ψ/∂a, ∂ψ/∂b)
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    r = np.hypot(a, b)
    safe = np.where(r > 0, r, 1.0)
    da = np.where(r > 0, 1.0 - a / safe, 1.0 - 1.0 / np.sqrt(2.0))
    db = np.where(r > 0, 1.0 - b / safe, 1.0 - 1.0 / np.sqrt(2.0))
    return a + b - r, da, db
