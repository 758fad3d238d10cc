"""Frozen records of the pad model: material, boundary conditions, state and results.

They are grouped by lifetime: material and boundary conditions per run, the state per
time, and the surface response and run result per solve (STYLE "State, kernels, solvers").

References
----------
docs/theory.md, "Pad equations and boundary conditions".
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from porolube.errors import UserInputError
from porolube.pad.prony import PronySeries, instantaneous_moduli

_SIDE_KINDS = ("glued", "roller", "free")
_BOTTOM_KINDS = ("glued", "roller")
_TOP_KINDS = ("traction", "rigid_plate")
_TOP_PORE = ("film", "zero", "sealed")


@dataclass(frozen=True)
class PadMaterial:
    """Skeleton, pore fluid and permeability of the pad.

    Attributes
    ----------
    youngs_modulus : float — instantaneous Young's modulus E0 (Pa)
    poisson_ratio : float — instantaneous (drained) Poisson's ratio ν0
    prony : PronySeries — normalised shear/bulk Prony series (ABAQUS convention)
    permeability : float — intrinsic permeability k (m²), ≥ 0
    viscosity : float — pore-fluid viscosity μ (Pa·s), > 0
    saturated : bool — True: Biot mixture (k = 0 → incompressible); False: dry skeleton

    References
    ----------
    docs/theory.md, "Reference parameters", "Pad equations and boundary conditions".
    """

    youngs_modulus: float
    poisson_ratio: float
    prony: PronySeries = field(default_factory=PronySeries)
    permeability: float = 0.0
    viscosity: float = 0.1
    saturated: bool = True

    def __post_init__(self) -> None:
        instantaneous_moduli(self.youngs_modulus, self.poisson_ratio)  # validates E0, ν0
        if not (np.isfinite(self.permeability) and self.permeability >= 0):
            raise UserInputError(f"pad.permeability must be >= 0 (m^2), got {self.permeability!r}")
        if not (np.isfinite(self.viscosity) and self.viscosity > 0):
            raise UserInputError(f"viscosity must be positive (Pa s), got {self.viscosity!r}")

    @classmethod
    def reference(cls, permeability: float = 0.0, saturated: bool = True) -> "PadMaterial":
        """The study's pad solid (docs/theory.md, "Reference parameters"): E0 = 15 MPa, ν0 = 0.3, four Prony terms, μ = 0.1 Pa·s."""
        w = (0.152, 0.135, 0.310, 0.217)
        return cls(
            youngs_modulus=15.0e6,
            poisson_ratio=0.3,
            prony=PronySeries(g=w, k=w, tau=(7.682, 0.238, 2.229, 5.617)),
            permeability=permeability,
            viscosity=0.1,
            saturated=saturated,
        )

    @classmethod
    def from_case(cls, pad, viscosity: float) -> "PadMaterial":
        """From a case-file ``Pad`` record (attributes youngs_modulus, poisson_ratio,
        prony (PronyTerm g, k, tau), permeability, saturated) and the lubricant μ (Pa·s)."""
        return cls(
            youngs_modulus=float(pad.youngs_modulus),
            poisson_ratio=float(pad.poisson_ratio),
            prony=PronySeries.from_terms(pad.prony),
            permeability=float(pad.permeability),
            viscosity=float(viscosity),
            saturated=bool(getattr(pad, "saturated", True)),
        )

    @property
    def shear_modulus(self) -> float:
        """G0 (Pa)."""
        return instantaneous_moduli(self.youngs_modulus, self.poisson_ratio)[0]

    @property
    def bulk_modulus(self) -> float:
        """K0 (Pa)."""
        return instantaneous_moduli(self.youngs_modulus, self.poisson_ratio)[1]

    @property
    def mobility(self) -> float:
        """k/μ (m²/(Pa·s)); zero for a dry pad."""
        return self.permeability / self.viscosity if self.saturated else 0.0

    @property
    def incompressible(self) -> bool:
        """Saturated with k = 0: the mixture cannot change volume (docs/theory.md, "Configurations")."""
        return self.saturated and self.permeability == 0.0


@dataclass(frozen=True)
class PadBoundaryConditions:
    """Boundary conditions of the pad; the defaults are docs/theory.md, "Pad equations and boundary conditions".

    Attributes
    ----------
    left, right : {"glued", "roller", "free"} — x = 0 and x = L: u = 0, u_x = 0, or traction-free
    bottom : {"glued", "roller"} — y = −H: u = 0 or u_y = 0 (always impermeable, ∂p/∂y = 0)
    top : {"traction", "rigid_plate"} — y = 0: σ_xy = 0, σ_yy = −P(x); or a frictionless
        rigid plate (one vertical displacement, total force ∫P dx), used for Mandel's problem
    left_drained, right_drained : bool — p = 0 on x = 0 / x = L (only where k > 0)
    top_pore_pressure : {"film", "zero", "sealed"} — p = P(x) (film contact), p = 0
        (free-draining loaded piston, Terzaghi), or no flux (only where k > 0)
    """

    left: str = "glued"
    right: str = "glued"
    bottom: str = "glued"
    top: str = "traction"
    left_drained: bool = True
    right_drained: bool = True
    top_pore_pressure: str = "film"

    def __post_init__(self) -> None:
        for key, allowed in (("left", _SIDE_KINDS), ("right", _SIDE_KINDS), ("bottom", _BOTTOM_KINDS),
                             ("top", _TOP_KINDS), ("top_pore_pressure", _TOP_PORE)):
            if getattr(self, key) not in allowed:
                raise UserInputError(f"pad boundary '{key}' must be one of {allowed}, got {getattr(self, key)!r}")
        if self.bottom == "roller" and self.left == "free" and self.right == "free":
            raise UserInputError("pad boundaries leave a rigid sliding motion free: make 'left', 'right' or 'bottom' hold u_x")


@dataclass(frozen=True)
class PadState:
    """State of the pad at one time.

    Attributes
    ----------
    u : ndarray — Q2 displacement DOFs (m), skfem interleaved (u_x, u_y) ordering
    p : ndarray — Q1 pore-pressure DOFs (Pa); for a dry pad the solid pressure p̂ = −tr σ'/3 (Pa)
    history : ndarray — (n_terms, n_u) hereditary displacement integrals H_i (m)
    t : float — time (s)
    """

    u: np.ndarray
    p: np.ndarray
    history: np.ndarray
    t: float = 0.0

    def __post_init__(self) -> None:
        for name in ("u", "p", "history"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)


@dataclass(frozen=True)
class SurfaceResponse:
    """What the pad returns to the film at its top vertices.

    Attributes
    ----------
    x : ndarray — film-node coordinates (m), the top mesh vertices
    displacement : ndarray — u_y(x, 0) (m); compression is negative
    flux : ndarray — consistent nodal Darcy flux ∫ φ_j w_y ds over each node's share of the
        surface (m²/s per unit depth), positive upward (pad → film).  Summing it gives the
        exact discrete total.  A pointwise w_y (m/s) is ``flux / nodal_length``.
        Corner entries include the share of the drained side wall next to them.
    t : float — time (s)
    """

    x: np.ndarray
    displacement: np.ndarray
    flux: np.ndarray
    t: float


@dataclass(frozen=True)
class InterfaceOperator:
    """Affine surface map [u_y; flux] = matrix · P + offset over one step.

    Attributes
    ----------
    matrix : ndarray — (2 n_top, n_top): rows [displacement (m/Pa); flux (m²/(s·Pa))]
    offset : ndarray — (2 n_top,) response to P = 0 from the state's history (m; m²/s)
    dt : float — the step (s); ``inf`` for the steady operator, 0 for the instantaneous one
    kind : str — "step", "steady" or "instantaneous" (for the latter, the flux rows are the
        fluid volume exchanged in the jump, m² per unit depth, positive into the film)
    """

    matrix: np.ndarray
    offset: np.ndarray
    dt: float
    kind: str

    @property
    def n_top(self) -> int:
        return self.matrix.shape[1]

    def displacement(self, P_top: np.ndarray) -> np.ndarray:
        """u_y at the film nodes (m) for nodal film pressure ``P_top`` (Pa)."""
        return self.matrix[: self.n_top] @ P_top + self.offset[: self.n_top]

    def flux(self, P_top: np.ndarray) -> np.ndarray:
        """Consistent nodal flux (m²/s; m² for the instantaneous kind) for ``P_top`` (Pa)."""
        return self.matrix[self.n_top:] @ P_top + self.offset[self.n_top:]


@dataclass(frozen=True, eq=False)
class DofMap:
    """How the pad's full unknowns x = [u; p] follow from its reduced ones: x = T z + D P.

    z are the free DOFs, with the pressures scaled so that the saddle-point blocks have
    entries of one size (and a rigid plate's DOFs tied to one master); P is the nodal film
    pressure, imposed as Dirichlet data on the top pore pressure.

    Attributes
    ----------
    T : sparse (n_full, n_red) — full ← reduced (a selection, times the pressure scale on p rows)
    Tt : sparse (n_red, n_full) — Tᵀ, kept in CSR
    dirichlet_P : sparse (n_full, n_top) — full ← film pressure (ones on the film-pressure p DOFs)
    n_u : int — displacement DOFs: x[:n_u] is u, x[n_u:] is p
    """

    T: sp.csr_matrix
    Tt: sp.csr_matrix
    dirichlet_P: sp.csr_matrix
    n_u: int


@dataclass(frozen=True)
class PadCounters:
    """Work done by a model so far: LU factorisations and triangular solves (one per RHS column)."""

    factorizations: int
    solves: int


@dataclass(frozen=True)
class PadRunResult:
    """Result of a time-stepping run (creep under a given surface pressure).

    Attributes
    ----------
    success : bool
    message : str
    times : ndarray — (n_steps + 1,) times (s), starting at the initial state's time
    displacement : ndarray — (n_steps + 1, n_top) surface u_y (m)
    flux : ndarray — (n_steps, n_top) consistent nodal flux over each step (m²/s)
    final_state : PadState
    n_steps : int
    factorizations : int — LU factorisations done during the run
    solves : int — triangular solves done during the run
    """

    success: bool
    message: str
    times: np.ndarray
    displacement: np.ndarray
    flux: np.ndarray
    final_state: PadState
    n_steps: int
    factorizations: int
    solves: int
