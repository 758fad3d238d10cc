"""An independent discretisation of the steady flexible-pad bearing (docs/theory.md).

Written from the equations only; nothing here imports ``porolube``.  It is the converged
reference against which the package's own error estimates are judged, so it shares no
code and no discretisation choice with the package:

* pad: triangular elements (scikit-fem ``MeshTri``) graded toward the outlet corner
  (x = L, y = 0) by conforming local refinement, then refined uniformly for each level;
  displacement P2; drained pore pressure P2 (k > 0, steady Darcy), or Taylor–Hood P2/P1
  with the incompressibility multiplier (k = 0);
* film: Galerkin P2 finite elements on the pad's top-edge P2 nodes (vertices and
  midpoints), six Gauss points per element, instead of the package's finite volumes
  with integral-mean face fluxes on the pad's vertices;
* coupling: the film's P2 pressure is the pad's P2 top traction and its Dirichlet pore
  pressure, and the pad returns its P2 surface displacement and its consistent nodal
  Darcy flux (the finite-element reaction), so film and pad exchange exactly the same
  trace space.

Units are SI throughout; per unit bearing depth.

References
----------
docs/theory.md, "Film: modified Reynolds equation", "Pad: poroviscoelastic finite
elements", "Coupled flexible pad", "Frequency domain".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from skfem import (Basis, BilinearForm, ElementTriP1, ElementTriP2, ElementVector,
                   MeshTri, asm)
from skfem.helpers import ddot, div, dot, grad, sym_grad

# ---------------------------------------------------------------------------------------
# the bearing (docs/theory.md; the study's Table 1 and Table 3)
L = 25e-3           # pad length (m)
H = 6.25e-3         # pad height (m)
MU = 0.1            # viscosity (Pa s)
U = 0.02            # slider speed (m/s)
ALPHA_BJ = 0.1      # Beavers–Joseph coefficient (-)
H_INLET = 40e-6     # initial inlet film (m)
RATIO = 2.2         # initial inlet/outlet ratio (-)
TILT = H_INLET - H_INLET / RATIO   # m (m)
NU0 = 0.3           # Poisson's ratio, instantaneous and relaxed (g_i = k_i)
PRONY_WEIGHTS = np.array([0.152, 0.135, 0.310, 0.217])
PRONY_TIMES = np.array([7.682, 0.238, 2.229, 5.617])   # s
G_INF_FRACTION = 1.0 - PRONY_WEIGHTS.sum()             # 0.186


def slip_length(k: float) -> float:
    """φ = √k / α_BJ (m); 0 for an impermeable pad."""
    return float(np.sqrt(k) / ALPHA_BJ) if k > 0 else 0.0


def relaxed_moduli(E0: float) -> tuple[float, float]:
    """(G∞, λ∞) of the relaxed skeleton (Pa): E∞ = 0.186 E0, ν∞ = 0.3, plane strain Lamé."""
    E = G_INF_FRACTION * E0
    return E / (2 * (1 + NU0)), E * NU0 / ((1 + NU0) * (1 - 2 * NU0))


def prony_fraction(s: complex | np.ndarray) -> complex | np.ndarray:
    """G*(s)/G0 = K*(s)/K0 = 1 − Σg_i + Σ g_i sτ_i/(1 + sτ_i) (ABAQUS convention)."""
    s = np.asarray(s, dtype=complex)[..., None]
    return G_INF_FRACTION + np.sum(PRONY_WEIGHTS * s * PRONY_TIMES / (1 + s * PRONY_TIMES),
                                   axis=-1)


# ---------------------------------------------------------------------------------------
# graded triangulation


@dataclass(frozen=True)
class MeshSpec:
    """Target element size (longest edge, m) of the base mesh (level 0).

    s = min(s_outlet(r_out), s_in + c_far r_in, s_top + c_far |y|, s_max), with r_out and
    r_in the distances to the outlet corner (L, 0) and the inlet corner (0, 0), and
    s_outlet(r) = s0 + c_near r up to r_t, growing at c_far beyond: a geometric grading
    into the outlet corner, where the glued wall meets the loaded surface (a corner
    singularity of the displacement and of the drained pore flow) and the film is thinnest.
    Level ℓ halves every element ℓ times (uniform refinement), which halves every size and
    both gradings together: a nested family for Richardson extrapolation.  Bisection
    leaves elements at about 0.5–0.7 of the target.
    """

    s0: float = 0.1e-6
    c_near: float = 0.15
    r_t: float = 100e-6
    c_far: float = 0.3
    s_in: float = 100e-6
    s_top: float = 0.4e-3
    s_max: float = 2e-3

    def size(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        r_out = np.hypot(x - L, y)
        r_in = np.hypot(x, y)
        outlet = np.where(r_out <= self.r_t, self.s0 + self.c_near * r_out,
                          self.s0 + self.c_near * self.r_t + self.c_far * (r_out - self.r_t))
        return np.minimum.reduce([outlet, self.s_in + self.c_far * r_in,
                                  self.s_top + self.c_far * np.abs(y),
                                  np.full_like(x, self.s_max)])


def graded_mesh(spec: MeshSpec, level: int = 0) -> MeshTri:
    """Conforming triangulation of [0, L] × [−H, 0] graded by ``spec``, refined ``level`` times.

    Starts from 8 × 2 squares split in two, bisects (scikit-fem's conforming red–green–blue
    refinement) every triangle whose longest edge exceeds the target size at its nearest
    centroid, until none does, then refines uniformly.
    """
    m = MeshTri.init_tensor(np.linspace(0.0, L, 9), np.linspace(-H, 0.0, 3))
    for _ in range(200):
        p, t = m.p, m.t
        edges = [np.hypot(*(p[:, t[i]] - p[:, t[(i + 1) % 3]])) for i in range(3)]
        diam = np.max(edges, axis=0)
        centre = p[:, t].mean(axis=1)
        marked = np.nonzero(diam > spec.size(centre[0], centre[1]))[0]
        if marked.size == 0:
            break
        m = m.refined(marked)
    else:  # pragma: no cover - a size function that never closes
        raise RuntimeError("graded_mesh: refinement did not finish")
    return m.refined(level) if level else m


# ---------------------------------------------------------------------------------------
# the film on the top edge: 1-D P2 elements


_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(6)
_XI = 0.5 * (_GAUSS_X + 1.0)
_WQ = 0.5 * _GAUSS_W
# P2 shape functions on [0, 1] with nodes 0, ½, 1, and their ξ-derivatives (6 × 3)
_N = np.column_stack([(1 - _XI) * (1 - 2 * _XI), 4 * _XI * (1 - _XI), _XI * (2 * _XI - 1)])
_DN = np.column_stack([4 * _XI - 3, 4 - 8 * _XI, 4 * _XI - 1])


@dataclass(frozen=True)
class FilmGrid:
    """P2 nodes x_0 < … < x_{n−1} of the top edge; element e owns nodes 2e, 2e+1, 2e+2."""

    x: np.ndarray

    @property
    def n(self) -> int:
        return self.x.size

    @property
    def elements(self) -> np.ndarray:
        e = np.arange((self.n - 1) // 2)
        return np.column_stack([2 * e, 2 * e + 1, 2 * e + 2])

    @property
    def lengths(self) -> np.ndarray:
        return self.x[2::2] - self.x[:-2:2]

    def load_weights(self) -> np.ndarray:
        """v_j = ∫ψ_j dx (m): Simpson's weights, so vᵀP is exact for the P2 pressure."""
        v = np.zeros(self.n)
        ell = self.lengths
        np.add.at(v, self.elements, ell[:, None] * np.array([1, 4, 1]) / 6)
        return v


def gap(grid: FilmGrid, h_o: float) -> np.ndarray:
    """Slider gap above the undeformed pad, h_s = h_o + m (1 − x/L) (m)."""
    return h_o + TILT * (1.0 - grid.x / L)


@dataclass(frozen=True)
class FilmTerms:
    """Film residual R_i = ∫(aP′ − b)ψ_i′ dx (m²/s) and its exact derivatives (sparse)."""

    R: np.ndarray
    dR_dP: sp.csr_matrix   # ∂R_i/∂P_j = ∫ a ψ_j′ ψ_i′ dx (m²/(Pa s))
    dR_dh: sp.csr_matrix   # ∂R_i/∂h_j = ∫ (a′P′ − b′) ψ_j ψ_i′ dx (m/s)


def film_coefficients(h: np.ndarray, phi: float):
    """a = h³Φ/12μ, b = UhΨ/2 and their h-derivatives (Φ, Ψ: Beavers–Joseph slip)."""
    Phi = (h + 4 * phi) / (h + phi)
    Psi = (h + 2 * phi) / (h + phi)
    dPhi = -3 * phi / (h + phi) ** 2
    dPsi = -phi / (h + phi) ** 2
    a = h**3 * Phi / (12 * MU)
    da = (3 * h**2 * Phi + h**3 * dPhi) / (12 * MU)
    b = U * h * Psi / 2
    db = U * (Psi + h * dPsi) / 2
    return a, da, b, db


def film_terms(grid: FilmGrid, P: np.ndarray, h: np.ndarray, phi: float) -> FilmTerms:
    """Galerkin P2 form of −∫q ψ_i′ dx with q = −aP′ + b, at every node (ends included)."""
    el = grid.elements
    ell = grid.lengths[:, None]                      # (ne, 1)
    hg = h[el] @ _N.T                                # (ne, ng)
    dP = (P[el] @ _DN.T) / ell                       # P′ at the Gauss points
    a, da, b, db = film_coefficients(hg, phi)
    w = _WQ[None, :] * ell                           # dx weights
    dpsi = _DN[None, :, :] / ell[:, :, None]         # (ne, ng, 3)
    flux = (a * dP - b) * w                          # (ne, ng)
    Re = np.einsum("eg,egi->ei", flux, dpsi)
    R = np.zeros(grid.n)
    np.add.at(R, el, Re)
    kPP = np.einsum("eg,egi,egj->eij", a * w, dpsi, dpsi)
    kPh = np.einsum("eg,egi,gj->eij", (da * dP - db) * w, dpsi, _N)
    ii = np.repeat(el[:, :, None], 3, axis=2).ravel()
    jj = np.repeat(el[:, None, :], 3, axis=1).ravel()
    shape = (grid.n, grid.n)
    dR_dP = sp.csr_matrix((kPP.ravel(), (ii, jj)), shape=shape)
    dR_dh = sp.csr_matrix((kPh.ravel(), (ii, jj)), shape=shape)
    return FilmTerms(R=R, dR_dP=dR_dP, dR_dh=dR_dh)


def film_integrals(grid: FilmGrid, P: np.ndarray, h: np.ndarray, phi: float) -> dict:
    """Friction ∫τ dx, τ = μU/(h + φ) + (hΨ/2)P′ (N/m), and the extremes of the P2 fields."""
    el = grid.elements
    ell = grid.lengths[:, None]
    hg = h[el] @ _N.T
    dP = (P[el] @ _DN.T) / ell
    Psi = (hg + 2 * phi) / (hg + phi)
    tau = MU * U / (hg + phi) + 0.5 * hg * Psi * dP
    friction = float(np.sum(tau * _WQ[None, :] * ell))
    return {"friction": friction,
            "min_film": _p2_extreme(h[el], min),
            "max_pressure": _p2_extreme(P[el], max)}


def _p2_extreme(values: np.ndarray, pick) -> float:
    """min or max over x of the piecewise-quadratic interpolant (nodes and parabola vertices)."""
    f0, f1, f2 = values.T
    c2 = 2 * f0 - 4 * f1 + 2 * f2            # f(ξ) = f0 + c1 ξ + c2 ξ²
    c1 = -3 * f0 + 4 * f1 - f2
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = np.where(c2 != 0, -c1 / (2 * c2), -1.0)
    inside = (xs > 0) & (xs < 1)
    fv = f0[inside] + c1[inside] * xs[inside] + c2[inside] * xs[inside] ** 2
    return float(pick(np.concatenate([values.ravel(), fv])))


# ---------------------------------------------------------------------------------------
# the pad's finite-element matrices


@BilinearForm
def elastic_form(u, v, w):
    return 2 * w["G"] * ddot(sym_grad(u), sym_grad(v)) + w["lam"] * div(u) * div(v)


@BilinearForm
def laplace_form(p, q, w):
    return dot(grad(p), grad(q))


@BilinearForm
def div_form(p, v, w):   # ∫ p ∇·v  (rows: v, columns: p)
    return p * div(v)


@BilinearForm
def mass_form(p, q, w):
    return p * q


def _boundary_facets(mesh: MeshTri):
    mid = mesh.p[:, mesh.facets].mean(axis=1)
    bnd = mesh.boundary_facets()
    tol = 1e-9 * L
    top = bnd[np.abs(mid[1, bnd]) < tol]
    walls = bnd[(np.abs(mid[0, bnd]) < tol) | (np.abs(mid[0, bnd] - L) < tol)]
    bottom = bnd[np.abs(mid[1, bnd] + H) < tol]
    return top, walls, bottom


def _sorted_top(basis: Basis, facets: np.ndarray, key: str | None = None) -> np.ndarray:
    d = basis.get_dofs(facets)
    dofs = d.all(key) if key else d.all()
    return dofs[np.argsort(basis.doflocs[0, dofs], kind="stable")]


@dataclass(frozen=True)
class PadMatrices:
    """The pad's assembled operators on one mesh (SI; per unit depth).

    ``elastic`` is the instantaneous skeleton's stiffness ∫2G0 ε:ε + λ0 (∇·u)(∇·v) for
    k > 0 (G0, λ0 from E0, ν0; every Prony modulus is φ(s) times it since g_i = k_i) and
    ∫2G0 ε:ε for k = 0 (shear only).  ``div`` = ∫ p ∇·v (u rows, p columns), ``laplace`` =
    (k/μ)∫∇p·∇q (k > 0), ``pmass`` = ∫pq (k = 0, P1).  The top P2 nodes, in x order, carry
    the film: ``uy_top`` and ``p_top`` (k > 0) are the pad's DOFs there, ``top_mass`` the
    1-D P2 mass matrix, so the traction −P n gives the load −top_mass @ P on ``uy_top``.
    """

    mesh: MeshTri
    E0: float
    k: float
    u_basis: Basis
    p_basis: Basis
    elastic: sp.csr_matrix
    div: sp.csr_matrix
    laplace: sp.csr_matrix | None
    pmass: sp.csr_matrix | None
    u_free: np.ndarray
    p_free: np.ndarray
    uy_top: np.ndarray
    p_top: np.ndarray | None
    grid: FilmGrid
    top_mass: sp.csr_matrix


def pad_matrices(mesh: MeshTri, E0: float, k: float, *, moduli=None) -> PadMatrices:
    """Assemble the pad on ``mesh``: P2 displacement, P2 (k > 0) or P1 (k = 0) pressure.

    ``moduli`` = (G, λ) replaces the instantaneous skeleton (the manufactured-solution and
    stiff-pad checks).  Boundary conditions (docs/theory.md): u = 0 on x = 0, x = L and
    y = −H; p = 0 on x = 0 and x = L; p = P on the top (k > 0); ∂p/∂y = 0 at y = −H.
    """
    G0 = E0 / (2 * (1 + NU0))
    lam0 = E0 * NU0 / ((1 + NU0) * (1 - 2 * NU0))
    G, lam = moduli if moduli is not None else (G0, lam0)
    top, walls, bottom = _boundary_facets(mesh)
    ub = Basis(mesh, ElementVector(ElementTriP2()), intorder=4)
    u_fixed = ub.get_dofs(np.concatenate([walls, bottom])).all()
    u_free = np.setdiff1d(np.arange(ub.N), u_fixed)
    uy_top = _sorted_top(ub, top, "u^2")
    grid = FilmGrid(ub.doflocs[0, uy_top].copy())
    el = grid.elements
    loc = np.array([[4, 2, -1], [2, 16, 2], [-1, 2, 4]]) / 30.0
    ii = np.repeat(el[:, :, None], 3, axis=2).ravel()
    jj = np.repeat(el[:, None, :], 3, axis=1).ravel()
    top_mass = sp.csr_matrix(((grid.lengths[:, None, None] * loc).ravel(), (ii, jj)),
                             shape=(grid.n, grid.n))
    if k > 0:
        pb = Basis(mesh, ElementTriP2(), intorder=4)
        elastic = asm(elastic_form, ub, G=G, lam=lam).tocsr()
        laplace = (asm(laplace_form, pb) * (k / MU)).tocsr()
        p_top = _sorted_top(pb, top)
        if not np.allclose(pb.doflocs[0, p_top], grid.x, rtol=0, atol=1e-12 * L):
            raise RuntimeError("pad_matrices: top displacement and pressure nodes differ")
        p_free = np.setdiff1d(np.arange(pb.N), pb.get_dofs(walls).all())
        pmass = None
    else:
        pb = Basis(mesh, ElementTriP1(), intorder=4)
        elastic = asm(elastic_form, ub, G=G, lam=0.0).tocsr()
        laplace, p_top = None, None
        p_free = np.arange(pb.N)
        pmass = asm(mass_form, pb).tocsr()
    div_ = asm(div_form, pb, ub).tocsr()
    return PadMatrices(mesh=mesh, E0=E0, k=k, u_basis=ub, p_basis=pb, elastic=elastic,
                       div=div_, laplace=laplace, pmass=pmass, u_free=u_free, p_free=p_free,
                       uy_top=uy_top, p_top=p_top, grid=grid, top_mass=top_mass)


def interpolate_p2(grid: FilmGrid, values: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The piecewise-quadratic function with nodal ``values`` on ``grid``, at points x."""
    e = np.clip(np.searchsorted(grid.x[::2], x, side="right") - 1, 0, grid.elements.shape[0] - 1)
    x0 = grid.x[2 * e]
    xi = (x - x0) / grid.lengths[e]
    f = values[grid.elements[e]]
    return f[:, 0] * (1 - xi) * (1 - 2 * xi) + f[:, 1] * 4 * xi * (1 - xi) + f[:, 2] * xi * (2 * xi - 1)


def gauss_values(grid: FilmGrid, values: np.ndarray) -> np.ndarray:
    """Nodal P2 values evaluated at each element's six Gauss points (ne × 6)."""
    return values[grid.elements] @ _N.T


# ---------------------------------------------------------------------------------------
# the rigid, impermeable plane slider (closed form; the continuation's start)


def rigid_load(h_o: float) -> float:
    """W(h_o) = (6μUL²/m²)[ln(h_i/h_o) − 2m/(h_i + h_o)], h_i = h_o + m (N/m)."""
    h_i = h_o + TILT
    return 6 * MU * U * L**2 / TILT**2 * (np.log(h_i / h_o) - 2 * TILT / (h_i + h_o))


def rigid_slider(W: float) -> float:
    """Outlet film of the rigid impermeable plane slider carrying W (m), by bisection."""
    lo, hi = 1e-12, 1e-2
    for _ in range(200):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if rigid_load(mid) > W else (lo, mid)
    return float(np.sqrt(lo * hi))


def rigid_pressure(x: np.ndarray, h_o: float) -> np.ndarray:
    """P(x) = 6μUL(h_i − h)(h − h_o)/(m h²(h_i + h_o)) of the rigid plane slider (Pa)."""
    h_i = h_o + TILT
    h = h_o + TILT * (1 - x / L)
    return 6 * MU * U * L * (h_i - h) * (h - h_o) / (TILT * h**2 * (h_i + h_o))
