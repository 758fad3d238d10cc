"""Mixed finite-element model of the poroviscoelastic pad (docs/theory.md, "Pad equations and boundary conditions").

Plane strain, small strain, Biot coefficient 1, incompressible fluid and grains.
Displacement is Q2 (vector), pore pressure Q1: the Taylor–Hood pair, inf–sup stable,
so the undrained, early-time and k = 0 incompressible responses carry no pressure
oscillations.  Total stress σ = σ'(history) − p I, with a Prony skeleton
(:mod:`porolube.pad.prony`) whose hereditary integrals are advanced exactly for a
strain linear in each step (quadratic through the previous one at order 3).  Time stepping
is backward Euler for the pore flow, or the variable-step BDF of order 2 or 3 when the states
before are given (:class:`porolube.pad.stepping.StepRule`).

The model is linear, so the four stiffness-like operators (deviatoric, volumetric,
divergence coupling and Darcy Laplacian) are assembled once (:mod:`porolube.pad.operators`);
each time-step matrix is a linear combination of them, and its LU factorisation is cached per
distinct step rule.  The operators, the steady and instantaneous factorisations and the modal
set-up are also kept across pads by value (:mod:`porolube.pad.cache`).

Configurations
--------------
* saturated, k > 0: Biot with Darcy flow; p Dirichlet where drained.
* saturated, k = 0: the same mixed system with no flow term; ∇·u = 0 (weakly, against
  Q1) at all times and p is the Lagrange multiplier fixed by the traction; only the shear
  Prony terms act.  No pressure Dirichlet condition is applied, and none is needed.
* dry (``saturated=False``): no pore fluid, compressible skeleton with ν0.  Its volumetric
  stress is carried by a Q1 solid-pressure multiplier p̂ = −tr σ'/3 (a Herrmann-type
  mixed form, M p̂/K = −B u in the elastic case), so the same Taylor–Hood system stays
  locking-free and tends to the k = 0 solution as ν → 0.5.

The internal variables are held as displacement-like fields H_i (one per Prony term):
H_i(t) = ∫ e^(−(t−s)/τ_i) u̇(s) ds.  Because the material is homogeneous and ε(·) is
linear, ε(H_i) at every quadrature point *is* the quadrature-point hereditary strain
integral, so this is the usual quadrature-point recursion, exactly, at the cost of two
sparse products per step (docs/theory.md).

References
----------
docs/theory.md, "Configurations", "Pad equations and boundary conditions"; M. A. Biot, J. Appl. Phys. 12 (1941) 155; ABAQUS Theory Manual §4.8
(Prony series); docs/theory.md, "Pad: poroviscoelastic finite elements".
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp

from porolube.errors import ConvergenceError, UserInputError
from porolube.pad.cache import SETUP_CACHE, SetupCache
from porolube.pad.linalg import solve_columns, symmetric_superlu
from porolube.pad.mesh import PadMesh
from porolube.pad.modal import same_weights
from porolube.pad.operators import PadOperators, assemble_operators
from porolube.pad.prony import hereditary_weights
from porolube.pad.records import (
    DofMap,
    InterfaceOperator,
    PadBoundaryConditions,
    PadCounters,
    PadMaterial,
    PadRunResult,
    PadState,
    SurfaceResponse,
)
from porolube.pad.stepping import geometric_steps

__all__ = [
    "InterfaceOperator", "PadBoundaryConditions", "PadCounters", "PadMaterial", "PadOperators",
    "PadRunResult", "PadState", "PoroviscoelasticPad", "SurfaceResponse", "assemble_operators",
    "geometric_steps",
]


def _affine(x0: np.ndarray, columns_t: np.ndarray, P: np.ndarray) -> np.ndarray:
    """x0 + Xᵀ-stored columns · P, accumulated column by column.

    A dense (n_full × n_top) product would be one BLAS call, but a threaded one whose idle
    threads then compete with the solver on a shared 2-core machine; n_top vector updates
    cost about the same (≈ 1 ms at 80 × 24) and stay on one core.
    """
    x = x0.copy()
    for j in range(P.size):
        x += P[j] * columns_t[j]
    return x


def _weighted(weights, fields: np.ndarray) -> np.ndarray:
    """Σ_i w_i fields[i] for the few Prony terms, as vector updates (no threaded BLAS call)."""
    out = weights[0] * fields[0]
    for w, f in zip(weights[1:], fields[1:]):
        out += w * f
    return out


class _ScaledSolve:
    """S(Δt)⁻¹ = diag(I/φ, I) S(∞)⁻¹ diag(I, φ I) in reduced unknowns (``is_p`` marks the pressures)."""

    def __init__(self, lu, phi: float, is_p: np.ndarray):
        self.lu, self.phi, self.is_p = lu, float(phi), is_p

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        r = np.array(rhs, dtype=float)
        r[self.is_p] *= self.phi
        z = self.lu.solve(r)
        z[~self.is_p] /= self.phi
        return z


@dataclass
class _Factorised:
    lu: object                  # SuperLU of the reduced matrix
    load_red: sp.csr_matrix     # reduced right-hand side per unit nodal P (n_red × n_top)
    interface: np.ndarray | None = None
    columns: np.ndarray | None = None   # full-field response per unit nodal P, transposed (n_top × n_full)
    output: sp.csr_matrix | None = None  # rows of [u_y; flux] in terms of x_full
    u_factor: float = 1.0               # the columns' u part is multiplied by this ("scaled": 1/φ)


@dataclass(frozen=True, eq=False)
class _StepContext:
    rule: object                # StepRule (None for the instantaneous jump)
    weights: tuple              # (a, b₊, b₀, b₋) per Prony term (hereditary_weights)
    past: np.ndarray            # a H_n + b₀ uₙ + b₋ uₙ₋₁ per term (m, n_u): H_{n+1} = past + b₊ u_{n+1}
    base_u: np.ndarray          # û of the rule's rate (uₙ for backward Euler)


def _as_states(previous) -> tuple:
    """``previous`` as a tuple of states, most recent first (None: none; one PadState: one)."""
    if previous is None:
        return ()
    if isinstance(previous, PadState):
        return (previous,)
    return tuple(previous)


class PoroviscoelasticPad:
    """The pad model: operators, boundary conditions and cached factorisations.

    Parameters
    ----------
    pad_mesh : PadMesh — graded structured mesh of [0, L] × [−H, 0]
    material : PadMaterial
    bcs : PadBoundaryConditions, optional — docs/theory.md, "Pad equations and boundary conditions" by default
    operators : PadOperators, optional — assembled on the same mesh (they do not depend on the material)
    step_method : {"auto", "direct", "modal", "scaled"} — :attr:`step_method`
    setup_cache : SetupCache or None — where the operators and the modal set-up are looked up
        by value and kept for other pads on the same mesh and moduli
        (:mod:`porolube.pad.cache`; default the package's :data:`~porolube.pad.cache.SETUP_CACHE`);
        None computes them for this pad alone

    Notes
    -----
    The model owns its factorisation cache (keyed by step rule) and its work counters (work
    done: a set-up found in ``setup_cache`` counts nothing); the states and results it
    returns are frozen records.

    References
    ----------
    docs/theory.md, "Pad equations and boundary conditions", "Pad: poroviscoelastic finite elements".
    """

    def __init__(self, pad_mesh: PadMesh, material: PadMaterial, bcs: PadBoundaryConditions | None = None,
                 operators: PadOperators | None = None, step_method: str = "auto",
                 setup_cache: SetupCache | None = SETUP_CACHE):
        self.pad_mesh = pad_mesh
        self.material = material
        self.bcs = bcs or PadBoundaryConditions()
        self._setup_cache = setup_cache
        if operators is None:
            operators = assemble_operators(pad_mesh) if setup_cache is None else setup_cache.operators(pad_mesh)
        self.ops = operators
        self.n_u = self.ops.basis_u.N
        self.n_p = self.ops.basis_p.N
        self.n_top = self.ops.top_uy.size
        self._drained = material.saturated and material.mobility > 0
        self._top_select: sp.csr_matrix | None = None
        self._build_dof_map()
        pr = material.prony
        equal = same_weights(material)
        self._same_weights = pr.n_terms > 0 and material.saturated and not material.incompressible and equal
        # instantaneous skeleton stiffness G0 D + K0 V, for the history force when g_i = k_i
        self._skeleton = ((material.shear_modulus * self.ops.deviatoric
                           + material.bulk_modulus * self.ops.volumetric).tocsr() if self._same_weights else None)
        self._cache: dict[tuple, _Factorised] = {}
        # the last step offset solved by interface_operator: (state, (Δt, Δ), x0), so that
        # the step that follows with the same state and rule is x0 + X·P and needs no solve
        self._last_offset: tuple[PadState, tuple, object] | None = None
        if step_method not in ("auto", "direct", "modal", "scaled"):
            raise UserInputError(f"pad step_method must be 'auto', 'direct', 'modal' or 'scaled', got {step_method!r}")
        modal_ok = (self._drained and self._same_weights and self.bcs.top != "rigid_plate")
        # one modulus fraction φ(Δt) scales the whole skeleton and there is no flow term:
        # k = 0 (only the shear terms act) or a dry pad with g_i = k_i
        scaled_ok = pr.n_terms > 0 and not self._drained and (
            (material.saturated and material.incompressible) or (not material.saturated and equal))
        if step_method == "modal" and not modal_ok:
            raise UserInputError("pad step_method 'modal' needs a drained saturated pad (k > 0) with equal shear "
                                 "and bulk Prony weights and no rigid plate")
        if step_method == "scaled" and not scaled_ok:
            raise UserInputError("pad step_method 'scaled' needs k = 0, or a dry pad with equal shear and bulk "
                                 "Prony weights")
        if step_method == "auto":
            step_method = "modal" if modal_ok else ("scaled" if scaled_ok else "direct")
        self._step_method = step_method
        self._modal = None      # ModalPieces, built on first use
        self._stepper = None    # ModalStepper over them
        self._factorizations = 0
        self._solves = 0

    # ------------------------------------------------------------------ set-up
    def _build_dof_map(self) -> None:
        bu, bp, bc = self.ops.basis_u, self.ops.basis_p, self.bcs
        fixed_u: list[np.ndarray] = []
        for side, kind in (("left", bc.left), ("right", bc.right)):
            if kind == "glued":
                fixed_u.append(bu.get_dofs(side).all())
            elif kind == "roller":
                fixed_u.append(bu.get_dofs(side).all("u^1"))
        fixed_u.append(bu.get_dofs("bottom").all() if bc.bottom == "glued" else bu.get_dofs("bottom").all("u^2"))
        fixed = np.unique(np.concatenate(fixed_u))
        # pressure DOFs prescribed by the film (value P_j) and by drained walls (value 0)
        self._p_film = np.zeros(0, dtype=int)
        self._p_film_cols = np.zeros(0, dtype=int)
        if self._drained:
            walls = [bp.get_dofs(s).all() for s, d in (("left", bc.left_drained), ("right", bc.right_drained)) if d]
            wall = np.unique(np.concatenate(walls)) if walls else np.zeros(0, dtype=int)
            top = self.ops.top_vertices
            if bc.top_pore_pressure == "film":
                keep = ~np.isin(top, wall)  # a drained wall wins at a shared corner (P = 0 there anyway)
                self._p_film, self._p_film_cols = top[keep], np.flatnonzero(keep)
            elif bc.top_pore_pressure == "zero":
                wall = np.union1d(wall, top)
            fixed = np.concatenate([fixed, self.n_u + np.union1d(wall, self._p_film)])
        self._plate = bc.top == "rigid_plate"
        cell = np.sqrt(self.pad_mesh.length * self.pad_mesh.height / self.pad_mesh.mesh.nelements)
        self._reduce(fixed, cell)
        if self._plate and self._drained and bc.top_pore_pressure == "film":
            raise UserInputError("pad boundary 'top' = rigid_plate needs top_pore_pressure 'zero' or 'sealed'")

    def _reduce(self, fixed: np.ndarray, cell: float) -> None:
        """The reduction x_full = T z + D P from the fixed DOFs (indices into x_full), the film
        Dirichlet pressures ``_p_film`` (p DOFs) at film columns ``_p_film_cols`` and a mean cell
        size ``cell`` (m), which scales the pressure unknowns."""
        bu = self.ops.basis_u
        n_full = self.n_u + self.n_p
        self._fixed = np.unique(fixed)
        # the film-pressure Dirichlet values, per unit nodal P
        self._dirichlet_P = sp.csr_matrix(
            (np.ones(self._p_film.size), (self.n_u + self._p_film, self._p_film_cols)), shape=(n_full, self.n_top)
        )
        free = np.setdiff1d(np.arange(n_full), self._fixed)
        rows, cols = list(free), list(range(free.size))
        n_red = free.size
        if self._plate:
            tied = bu.get_dofs("top").all("u^2")
            if np.isin(tied, self._fixed).any():
                raise UserInputError("pad boundary 'top' = rigid_plate needs side walls that leave u_y free (roller or free)")
            keep = ~np.isin(free, tied)
            rows = list(free[keep]) + list(tied)
            cols = list(range(int(keep.sum()))) + [int(keep.sum())] * tied.size
            n_red = int(keep.sum()) + 1
        # x_full = T z + x_D: T selects free DOFs, ties the plate DOFs to one master and scales
        # the pressure unknowns by G0/ℓ (ℓ the mean cell size) so that both blocks of the
        # saddle-point matrix have entries of one size, which keeps LU pivoting accurate
        self._p_scale = self.material.shear_modulus / cell
        values = np.where(np.asarray(rows) >= self.n_u, self._p_scale, 1.0)
        self._T = sp.csr_matrix((values, (rows, cols)), shape=(n_full, n_red))
        self._Tt = self._T.T.tocsr()
        self.n_full, self.n_red = n_full, n_red
        # reduced unknowns that are pore (or solid) pressures, for the "scaled" steps
        self._red_is_p = np.asarray((self._T[self.n_u:] != 0).sum(axis=0)).ravel() > 0
        # outputs: surface u_y rows of x_full
        self._out_u = sp.csr_matrix(
            (np.ones(self.n_top), (np.arange(self.n_top), self.ops.top_uy)), shape=(self.n_top, n_full)
        )

    def _moduli(self, kind: str, ctx: "_StepContext | None" = None) -> tuple[float, float]:
        """(shear, bulk) coefficients multiplying the deviatoric / volumetric operators (Pa)."""
        m, pr = self.material, self.material.prony
        if kind == "steady":
            cg, ck = pr.g_inf, pr.k_inf
        elif kind == "instantaneous":
            cg, ck = 1.0, 1.0
        else:
            # the step's algorithmic fractions w∞ + Σ w_i b₊_i (b₊ = b for a strain linear in the step)
            b_new = ctx.weights[1]
            cg = 1.0 - float(np.sum(pr.g)) + float(np.asarray(pr.g) @ b_new)
            ck = 1.0 - float(np.sum(pr.k)) + float(np.asarray(pr.k) @ b_new)
        bulk = 0.0 if m.incompressible else m.bulk_modulus * ck  # bulk terms are idle when ∇·u = 0
        return m.shear_modulus * cg, bulk

    def _system(self, kind: str, ctx: "_StepContext | None" = None) -> sp.csr_matrix:
        """The full matrix of a kind; a step's flow term takes the rule's Δ."""
        shear, bulk = self._moduli(kind, ctx)
        B = self.ops.coupling
        if not self.material.saturated:
            # Herrmann mixed form of the compressible skeleton: −B u − M p̂/K = (history)
            return sp.bmat([[shear * self.ops.deviatoric, -B.T], [-B, -self.ops.mass / bulk]], format="csr")
        K = shear * self.ops.deviatoric + bulk * self.ops.volumetric
        mob = self.material.mobility
        if kind == "steady" and self._drained:
            # drained steady flow: ∇·w = 0 (Laplace for p), then equilibrium with the relaxed skeleton
            # rows of a homogeneous, decoupled equation: scaled to G0 L after the unknown scaling
            scale = self.material.shear_modulus / self._p_scale**2
            return sp.bmat([[K, -B.T], [None, scale * self.ops.laplacian]], format="csr")
        C = None if (kind != "step" or not self._drained) else -ctx.rule.flow_dt * mob * self.ops.laplacian
        if C is None:
            C = sp.csr_matrix((self.n_p, self.n_p))
        return sp.bmat([[K, -B.T], [-B, C]], format="csr")

    def _load_full(self) -> sp.csr_matrix:
        """Full right-hand side per unit nodal P (traction only; pressure enters via Dirichlet)."""
        return sp.vstack([self.ops.top_load, sp.csr_matrix((self.n_p, self.n_top))]).tocsr()

    def _key(self, kind: str, ctx: "_StepContext | None") -> tuple:
        """Cache key of a matrix: the kind and, for a step, what it depends on (Δt, Δ where the pad
        has a flow term, the quadratic Prony update's previous step)."""
        if kind != "step":
            return (kind,)
        dt, flow_dt, prev = ctx.rule.key
        return (kind, dt, flow_dt if self._drained else None, prev)

    def _factorised(self, kind: str, ctx: "_StepContext | None" = None) -> _Factorised:
        key = self._key(kind, ctx)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        if kind in ("steady", "instantaneous") and self._setup_cache is not None:
            entry, _ = self._setup_cache.factorisation(self, kind, lambda: self._factorise_kind(kind, ctx))
            self._cache[key] = entry
            return entry
        return self._factorise_kind(kind, ctx)

    def _factorise_kind(self, kind: str, ctx: "_StepContext | None") -> _Factorised:
        key = self._key(kind, ctx)
        if kind == "step" and self._step_method == "scaled":
            # S(Δt) = diag(I, I/φ) S(∞) diag(φ I, I): the instantaneous LU serves every step
            base = self._factorised("instantaneous")
            entry = _Factorised(lu=_ScaledSolve(base.lu, self._phi(ctx), self._red_is_p), load_red=base.load_red)
            self._cache[key] = entry
            return entry
        S = self._system(kind, ctx)
        S_red = (self._Tt @ S @ self._T).tocsc()
        try:
            lu = symmetric_superlu(S_red)
        except RuntimeError as exc:  # SuperLU: "Factor is exactly singular"
            dt = ctx.rule.dt if ctx is not None else (np.inf if kind == "steady" else 0.0)
            raise ConvergenceError(
                f"pad system matrix is singular ({kind}, dt = {dt:g} s): check the boundary conditions",
                diagnostics={"kind": kind, "dt_s": dt, "n_unknowns": S_red.shape[0], "superlu": str(exc)},
            ) from exc
        self._factorizations += 1
        load = self._Tt @ (self._load_full() - S @ self._dirichlet_P)
        entry = _Factorised(lu=lu, load_red=load.tocsr())
        self._cache[key] = entry
        return entry

    def _solve(self, entry: _Factorised, rhs_full: np.ndarray, P_top: np.ndarray) -> np.ndarray:
        rhs = self._Tt @ rhs_full + entry.load_red @ P_top
        z = entry.lu.solve(rhs)
        self._solves += 1
        return self._T @ z + self._dirichlet_P @ P_top

    def _check_pressure(self, P_top) -> np.ndarray:
        P = np.asarray(P_top, dtype=float).reshape(-1)
        if P.size != self.n_top or not np.all(np.isfinite(P)):
            raise UserInputError(f"surface pressure must have {self.n_top} finite nodal values (Pa), got {P.size}")
        return P

    # ------------------------------------------------------------------ history
    def _context(self, state: PadState, dt: float | None, previous=None) -> "_StepContext":
        """The rule of a step Δt (s) from ``state`` (BDF of order 1 + len(previous)), its Prony
        weights, the fixed part of its hereditary fields and its base displacement û.
        ``dt`` None is the instantaneous jump (a_i = b_i = 1, no rule)."""
        pr = self.material.prony
        prev = _as_states(previous)
        if dt is None:
            one = np.ones(pr.n_terms)
            weights = (one, one, -one, np.zeros(pr.n_terms))
            rule, base_u = None, state.u
        else:
            rule = self.step_rule(state, dt, prev)
            weights = hereditary_weights(pr.tau, rule.dt, rule.prony_dt_prev)
            base_u = state.u if rule.order == 1 else rule.base(state.u, *[p.u for p in prev])
        a, _, b_now, b_prev = weights
        past = a[:, None] * state.history + b_now[:, None] * state.u[None, :]
        if rule is not None and rule.prony_dt_prev is not None:
            past += b_prev[:, None] * prev[0].u[None, :]
        return _StepContext(rule, weights, past, base_u)

    def _history_rhs(self, ctx: "_StepContext") -> np.ndarray:
        """−f_hist: the part of the step's internal force fixed by the state (N/m per DOF)."""
        pr, m = self.material.prony, self.material
        if pr.n_terms == 0:
            return np.zeros(self.n_u)
        if m.saturated and not m.incompressible:
            if self._same_weights:
                # identical shear and bulk weights (the study's series): one product with G0 D + K0 V
                return -(self._skeleton @ self._history_displacement(ctx))
            f = self.ops.deviatoric @ (m.shear_modulus * _weighted(pr.g, ctx.past))
            return -(f + self.ops.volumetric @ (m.bulk_modulus * _weighted(pr.k, ctx.past)))
        return -(self.ops.deviatoric @ (m.shear_modulus * _weighted(pr.g, ctx.past)))

    def _history_displacement(self, ctx: "_StepContext") -> np.ndarray:
        """v = Σ g_i (a_i H_i + b₀_i uₙ + b₋_i uₙ₋₁): for g_i = k_i the step's hereditary force is −K₀ v."""
        pr = self.material.prony
        if pr.n_terms == 0:
            return np.zeros(self.n_u)
        return _weighted(pr.g, ctx.past)

    def _step_rhs(self, state: PadState, ctx: "_StepContext", kind: str = "step") -> np.ndarray:
        """The step's right-hand side; the mass row is −B û with û the rule's base displacement
        (uₙ for backward Euler, :class:`porolube.pad.stepping.StepRule`)."""
        rhs_u = self._history_rhs(ctx)
        if self.material.saturated:
            return np.concatenate([rhs_u, -(self.ops.coupling @ ctx.base_u)])
        pr = self.material.prony
        if pr.n_terms == 0:
            return np.concatenate([rhs_u, np.zeros(self.n_p)])
        # dry: the bulk hereditary integrals enter the solid-pressure row, M p̂ = −K_alg B u − K0 B Σ k_i(…)
        past = _weighted(pr.k, ctx.past)
        bulk = self._moduli(kind, ctx)[1]
        return np.concatenate([rhs_u, (self.material.bulk_modulus / bulk) * (self.ops.coupling @ past)])

    # ------------------------------------------------------------------ public API
    @property
    def counters(self) -> PadCounters:
        """LU factorisations and solves done by this model so far."""
        return PadCounters(self._factorizations, self._solves)

    def forget(self, dt_below: float | None = None) -> int:
        """Drop cached step factorisations with Δt < ``dt_below`` (s), or all of them if None.

        Each cached LU holds tens of MB at mesh-converged size; a log-time schedule rarely
        returns to a small step.  The steady and instantaneous ones are kept.  Returns the
        number dropped.
        """
        keys = [k for k in self._cache if k[0] == "step" and (dt_below is None or k[1] < dt_below)]
        for key in keys:
            del self._cache[key]
        if self._stepper is not None:
            self._stepper.forget(dt_below)
        return len(keys)

    @property
    def dof_map(self) -> DofMap:
        """The reduction x = T z + D P of the full unknowns (:class:`porolube.pad.records.DofMap`)."""
        return DofMap(self._T, self._Tt, self._dirichlet_P, self.n_u)

    @property
    def step_method(self) -> str:
        """How steps are solved: "modal" (drained, g_i = k_i: one eigendecomposition, no LU per Δt;
        :mod:`porolube.pad.modal`), "scaled" (k = 0, or dry with g_i = k_i: the step matrix is
        the instantaneous one scaled by φ(Δt), so one LU serves every Δt) or "direct" (a sparse
        LU of the step matrix per distinct Δt)."""
        return self._step_method

    def modal_pieces(self):
        """The modal reduction of this pad (:func:`porolube.pad.modal.modal_pieces`), built once.

        Shared by the time steps and by :class:`porolube.pad.harmonic.FrequencyPad`.
        Raises UserInputError for a pad it does not apply to (not drained, or g_i ≠ k_i).
        """
        if self._modal is None:
            if not (self._drained and self._same_weights and self.bcs.top != "rigid_plate"):
                raise UserInputError("the modal reduction needs a drained saturated pad (k > 0) with equal shear "
                                     "and bulk Prony weights and no rigid plate")
            from porolube.pad.modal import modal_pieces

            if self._setup_cache is None:
                self._modal, computed = modal_pieces(self), True
            else:
                self._modal, computed = self._setup_cache.modal(self, lambda: modal_pieces(self))
            if computed:  # a cache hit did no work
                self._factorizations += 1
                self._solves += self._modal.solves
        return self._modal

    def creep_stepper(self, state: PadState, reduced: bool = True):
        """A stepper that carries this pad through a creep test from ``state``.

        A modal pad (``reduced``) steps in projected modal coordinates with no full fields
        (:class:`porolube.pad.stepping.ModalCreepStepper`), a scaled one (k = 0, or dry) in the
        coordinates of its instantaneous response when the state lies in their span (the steady
        state does; :class:`porolube.pad.stepping.ScaledCreepStepper`); otherwise the full
        fields are kept (:class:`porolube.pad.stepping.FieldStepper`).
        """
        from porolube.pad.stepping import FieldStepper, ModalCreepStepper, ScaledCreepStepper

        if reduced and self._step_method == "modal":
            return ModalCreepStepper(self, state)
        if reduced and self._step_method == "scaled":
            try:
                return ScaledCreepStepper(self, state)
            except ValueError:
                pass  # a state outside the instantaneous response's span: step the full fields
        # a direct pad factorises per step size: drop those far below the step (each is tens of MB)
        return FieldStepper(self, state, forget_below=1.0 / 64.0)

    def _modal_stepper(self):
        if self._stepper is None:
            from porolube.pad.modal import ModalStepper

            self._stepper = ModalStepper(self, self.modal_pieces())
        return self._stepper

    @property
    def top_select(self) -> sp.csr_matrix:
        """(n_top, n_p): the film nodes' rows of a pressure-space vector (a reaction or a divergence);
        the top vertices of a plane pad, whose film nodes they are."""
        if self._top_select is None:
            top = self.ops.top_vertices
            self._top_select = sp.csr_matrix((np.ones(top.size), (np.arange(top.size), top)),
                                             shape=(self.n_top, self.n_p))
        return self._top_select

    @property
    def drained(self) -> bool:
        """Saturated with k > 0: pore flow is modelled and p has Dirichlet conditions."""
        return self._drained

    @property
    def x_top(self) -> np.ndarray:
        """Film-node coordinates (m): the top mesh vertices."""
        return self.pad_mesh.x_nodes

    def initial_state(self, t: float = 0.0) -> PadState:
        """Stress-free, undeformed state with p = 0 and no history (docs/theory.md, "Pad equations and boundary conditions")."""
        return PadState(np.zeros(self.n_u), np.zeros(self.n_p), np.zeros((self.material.prony.n_terms, self.n_u)), t)

    def split(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(u, p) from a full solution vector."""
        return x[: self.n_u], x[self.n_u:]

    def steady_state(self, P_top, t: float = 0.0) -> tuple[PadState, SurfaceResponse]:
        """The state held at constant surface pressure forever.

        The skeleton is fully relaxed (G∞, K∞); for k > 0 the pore flow is drained and
        steady (∇·w = 0); for k = 0 the mixture is undrained and incompressible.  Every
        hereditary integral of a constant-strain history is zero, so the returned history is
        zero: each Prony term's viscous strain equals the total strain (docs/theory.md).

        Parameters
        ----------
        P_top : array_like — nodal surface pressure at the film nodes (Pa)
        t : float — time stamp of the state (s)
        """
        P = self._check_pressure(P_top)
        entry = self._factorised("steady")
        x = self._solve(entry, np.zeros(self.n_full), P)
        u, p = self.split(x)
        flux = np.zeros(self.n_top)
        if self._drained:
            flux = -(self.top_select @ (self.material.mobility * (self.ops.laplacian @ p)))
        state = PadState(u, p, np.zeros((self.material.prony.n_terms, self.n_u)), t)
        return state, SurfaceResponse(self.x_top.copy(), u[self.ops.top_uy], flux, t)

    def step_rule(self, state: PadState, dt: float, previous=None):
        """The time discretisation of a step Δt (s) from ``state``: backward Euler, or the
        variable-step BDF of order 1 + k given the k states before it (``previous``: one state
        or a sequence, most recent first; :class:`porolube.pad.stepping.StepRule`)."""
        from porolube.pad.stepping import StepRule

        prev = _as_states(previous)
        times = [float(state.t)] + [float(p.t) for p in prev]
        return StepRule.bdf(dt, tuple(t0 - t1 for t0, t1 in zip(times[:-1], times[1:])))

    def step(self, state: PadState, dt: float, P_top, previous=None) -> tuple[PadState, SurfaceResponse]:
        """Advance one step of size ``dt`` (s) with nodal surface pressure ``P_top`` (Pa) at its end.

        Backward Euler for the pore flow, or the variable-step BDF of order 1 + k when the k
        states before ``state`` are given (``previous``: one state or a sequence, most recent
        first); the Prony integrals by their exact update for a strain linear in the step
        (quadratic through the previous step at order 3), unconditionally stable.

        Returns
        -------
        (PadState, SurfaceResponse) — the state at t + dt and the surface displacement
        there, with the consistent nodal flux (the rate of the step's rule).

        Notes
        -----
        Right after :meth:`interface_operator` for the same ``state`` object, ``dt`` and
        ``previous``, the step reuses that call's solve and the operator's full-field columns
        (the response is affine in P), so it costs no solve; it equals a fresh solve to round-off.
        """
        ctx = self._context(state, dt, previous)
        P = self._check_pressure(P_top)
        memo = self._last_offset
        reuse = memo is not None and memo[0] is state and memo[1] == ctx.rule.key
        if self._step_method == "modal":
            stepper = self._modal_stepper()
            pieces = memo[2] if reuse else stepper.offset(state, ctx.rule, self._history_displacement(ctx),
                                                          ctx.base_u)[1]
            x = stepper.advance(ctx.rule, P, pieces)
            self._solves += 1
            return self._finish_step(state, ctx, x)
        entry = self._factorised("step", ctx)
        if reuse and entry.columns is not None:
            # the response is affine in P: x = x0 + X·P with both already solved for this
            # state and step by interface_operator (equal to a fresh solve to round-off)
            if entry.u_factor == 1.0:
                x = _affine(memo[2], entry.columns, P)
            else:
                dx = _affine(np.zeros_like(memo[2]), entry.columns, P)
                dx[: self.n_u] *= entry.u_factor
                x = memo[2] + dx
        else:
            x = self._solve(entry, self._step_rhs(state, ctx), P)
        return self._finish_step(state, ctx, x)

    def _finish_step(self, state: PadState, ctx: "_StepContext", x: np.ndarray) -> tuple[PadState, SurfaceResponse]:
        """The new state (with the Prony history update) and its surface response from x = [u; p]."""
        u, p = self.split(x)
        history = ctx.past + ctx.weights[1][:, None] * u[None, :]
        new = PadState(u, p, history, state.t + ctx.rule.dt)
        flux = self._step_flux(ctx.base_u, new, ctx.rule.flow_dt)
        return new, SurfaceResponse(self.x_top.copy(), u[self.ops.top_uy], flux, new.t)

    def _step_flux(self, base_u: np.ndarray, new: PadState, flow_dt: float) -> np.ndarray:
        if not self._drained:
            return np.zeros(self.n_top)
        # reaction of the mass balance at the top pressure DOFs: ∮ψ_j w·n = −[B (u − û)/Δ + (k/μ) L p]_j
        rate = self.ops.coupling @ (new.u - base_u) / flow_dt + self.material.mobility * (self.ops.laplacian @ new.p)
        return -(self.top_select @ rate)

    def _output_matrix(self, kind: str, dt: float) -> sp.csr_matrix:
        """Rows of [u_y; flux] in terms of x_full (the û part is added separately); ``dt`` is
        the step of the flux's rate (Δ of the step's rule)."""
        zero = sp.csr_matrix((self.n_top, self.n_full))
        if not self._drained:
            return sp.vstack([self._out_u, zero]).tocsr()
        sel = self.top_select
        B, L, mob = self.ops.coupling, self.ops.laplacian, self.material.mobility
        if kind == "steady":
            rows = sp.hstack([sp.csr_matrix((self.n_top, self.n_u)), -mob * (sel @ L)])
        elif kind == "instantaneous":
            rows = sp.hstack([-(sel @ B), sp.csr_matrix((self.n_top, self.n_p))])
        else:
            rows = sp.hstack([-(sel @ B) / dt, -mob * (sel @ L)])
        return sp.vstack([self._out_u, rows]).tocsr()

    def _output_rows(self, entry: _Factorised, kind: str, dt: float) -> sp.csr_matrix:
        if entry.output is None:
            entry.output = self._output_matrix(kind, dt)
        return entry.output

    def step_fraction(self, rule) -> float:
        """Algorithmic shear-modulus fraction φ of a step's rule (= the bulk one when g_i = k_i):
        g∞ + Σ g_i b₊_i (:func:`porolube.pad.prony.hereditary_weights`)."""
        pr = self.material.prony
        if pr.n_terms == 0:
            return 1.0
        b_new = hereditary_weights(pr.tau, rule.dt, rule.prony_dt_prev)[1]
        return 1.0 - float(np.sum(pr.g)) + float(np.asarray(pr.g) @ b_new)

    def _phi(self, ctx: "_StepContext") -> float:
        return self.step_fraction(ctx.rule)

    def _interface_matrix(self, kind: str, ctx: "_StepContext | None" = None) -> np.ndarray:
        entry = self._factorised(kind, ctx)
        if entry.interface is None and kind == "step" and self._step_method == "scaled":
            # x(Δt) = diag(I/φ, I) x(∞) per unit P (the load has no pressure rows): no solve,
            # and no copy of the columns (their u part is scaled where they are used)
            base = self._factorised("instantaneous")
            self._interface_matrix("instantaneous")
            inv_phi = 1.0 / self._phi(ctx)
            entry.columns, entry.u_factor = base.columns, inv_phi
            # not drained: the output rows are [u_y; 0], so the matrix is the instantaneous one over φ
            interface = base.interface.copy()
            interface[: self.n_top] *= inv_phi
            entry.interface = interface
        if entry.interface is None:
            # in blocks of SOLVE_BLOCK unit pressures: half the cost of one column at a time,
            # and far less than one n_top-column call (see SOLVE_BLOCK)
            X = self._T @ solve_columns(entry.lu, entry.load_red.toarray()) + self._dirichlet_P.toarray()
            self._solves += self.n_top
            rate_dt = ctx.rule.flow_dt if kind == "step" else (np.inf if kind == "steady" else 0.0)
            entry.interface = np.asarray(self._output_rows(entry, kind, rate_dt) @ X)
            if kind == "step" or (kind == "instantaneous" and self._step_method == "scaled"):
                entry.columns = np.ascontiguousarray(X.T)  # kept for step(): x = x0 + X·P
        return entry.interface

    def interface_operator(self, state: PadState, dt: float, previous=None) -> InterfaceOperator:
        """Affine map from the end-of-step surface pressure to the step's surface response.

        ``step(state, dt, P, previous)`` returns exactly ``op.displacement(P)`` and ``op.flux(P)``.
        The matrix depends on the step's rule (Δt, and for the BDF steps the step ratios) only
        and is cached with its factorisation; the offset costs one solve, which a following
        :meth:`step` with the same state, ``dt`` and ``previous`` reuses.

        Parameters
        ----------
        state : PadState — the state at the start of the step
        dt : float — the step (s), > 0
        previous : PadState or sequence of PadState, optional — the states before ``state``
            (most recent first): the variable-step BDF of order 1 + len(previous) instead of
            backward Euler (:class:`porolube.pad.stepping.StepRule`)
        """
        ctx = self._context(state, dt, previous)
        rule = ctx.rule
        if self._step_method == "modal":
            stepper = self._modal_stepper()
            A = stepper.matrix(rule)[0]
            offset, pieces = stepper.offset(state, rule, self._history_displacement(ctx), ctx.base_u)
            self._last_offset = (state, rule.key, pieces)
            return InterfaceOperator(A, offset, rule.dt, "step")
        A = self._interface_matrix("step", ctx)
        entry = self._factorised("step", ctx)
        x0 = self._solve(entry, self._step_rhs(state, ctx), np.zeros(self.n_top))
        self._last_offset = (state, rule.key, x0)
        offset = self._output_rows(entry, "step", rule.flow_dt) @ x0
        if self._drained:
            offset[self.n_top:] += (self.top_select @ (self.ops.coupling @ ctx.base_u)) / rule.flow_dt
        return InterfaceOperator(A, offset, rule.dt, "step")

    def steady_operator(self) -> InterfaceOperator:
        """Linear map P → [u_y; flux] of the steady state (relaxed; drained if k > 0, undrained if k = 0)."""
        A = self._interface_matrix("steady")
        return InterfaceOperator(A, np.zeros(2 * self.n_top), float("inf"), "steady")

    def instantaneous_operator(self) -> InterfaceOperator:
        """Linear map ΔP → [Δu_y; ΔV] of an instantaneous (undrained, unrelaxed) jump.

        The second block is the fluid volume exchanged through each node's share of the
        surface in the jump (m² per unit depth, positive into the film).
        """
        A = self._interface_matrix("instantaneous")
        return InterfaceOperator(A, np.zeros(2 * self.n_top), 0.0, "instantaneous")

    def instantaneous_columns(self) -> np.ndarray:
        """The instantaneous response per unit nodal P, full fields transposed (n_top, n_full);
        kept with the instantaneous factorisation (a "scaled" pad's every step uses it)."""
        self._interface_matrix("instantaneous")
        entry = self._factorised("instantaneous")
        if entry.columns is None:
            X = self._T @ solve_columns(entry.lu, entry.load_red.toarray()) + self._dirichlet_P.toarray()
            self._solves += self.n_top
            entry.columns = np.ascontiguousarray(X.T)
        return entry.columns

    def instantaneous_jump(self, state: PadState, P_top) -> tuple[PadState, SurfaceResponse]:
        """Apply a pressure jump to ``P_top`` with no time passing (G0, K0; no drainage).

        Equivalent to the limit dt → 0 of :meth:`step`; the history integrals take the
        whole jump (a_i = b_i = 1).  The response's flux is the volume exchanged (m²).
        """
        P = self._check_pressure(P_top)
        entry = self._factorised("instantaneous")
        x = self._solve(entry, self._step_rhs(state, self._context(state, None), "instantaneous"), P)
        u, p = self.split(x)
        history = state.history + (u - state.u)[None, :]
        new = PadState(u, p, history, state.t)
        volume = np.zeros(self.n_top)
        if self._drained:
            volume = -(self.top_select @ (self.ops.coupling @ (u - state.u)))
        return new, SurfaceResponse(self.x_top.copy(), u[self.ops.top_uy], volume, state.t)


    def run(self, state: PadState, dts, P_top: np.ndarray | Callable[[float], np.ndarray],
            order: int = 1) -> PadRunResult:
        """Step through the sizes ``dts`` (s) under ``P_top`` (Pa; an array, or a function of t).

        ``order`` 1 is backward Euler for the pore flow; 2 and 3 are the variable-step BDF of
        that order (its first steps of lower order, :class:`porolube.pad.stepping.StepRule`).  Equal steps reuse one factorisation; a geometric schedule with
        runs of equal steps keeps the number of factorisations small (BDF2: two per run, the
        first step of a run having another step ratio).
        """
        if order not in (1, 2, 3):
            raise UserInputError(f"pad run: order must be 1 (backward Euler), 2 or 3 (BDF), got {order!r}")
        dts = np.asarray(dts, dtype=float).reshape(-1)
        f0, s0 = self._factorizations, self._solves
        times = [state.t]
        disp = [np.asarray(state.u[self.ops.top_uy])]
        fluxes = []
        previous: tuple = ()
        for dt in dts:
            P = P_top(state.t + dt) if callable(P_top) else P_top
            new, resp = self.step(state, float(dt), P, previous=previous)
            previous, state = ((state,) + previous)[: order - 1], new
            times.append(state.t)
            disp.append(resp.displacement)
            fluxes.append(resp.flux)
        return PadRunResult(
            success=True,
            message=f"{dts.size} steps",
            times=np.asarray(times),
            displacement=np.asarray(disp),
            flux=np.asarray(fluxes).reshape(dts.size, self.n_top),
            final_state=state,
            n_steps=int(dts.size),
            factorizations=self._factorizations - f0,
            solves=self._solves - s0,
        )

    # ------------------------------------------------------------------ diagnostics
    def divergence_residual(self, state: PadState) -> float:
        """max_q |∫ q ∇·u| over the Q1 basis (m²): zero to solver precision at k = 0."""
        return float(np.max(np.abs(self.ops.coupling @ state.u)))
