"""Monolithic Newton for the steady bearing on the independent discretisation.

One sparse system in all unknowns — the pad's displacement and pore pressure (or its
incompressibility multiplier for k = 0), the film's P2 pressure on the top nodes and the
slider height h_o — with its exact Jacobian, factorised by SuperLU at every Newton
iteration.  Nothing is condensed, so the pad's mesh can be as fine as the film needs.

Unknown vector (k > 0): [u on free DOFs, p on the non-wall DOFs (the top ones are the film
pressure P), h_o]; rows: skeleton equilibrium, steady Darcy (interior p DOFs), the film's
Galerkin balances plus the pad's Darcy reaction (top p DOFs), the load ∫P dx = W.
(k = 0): [u, q (P1 multiplier, scaled by G), P on the interior top nodes, h_o]; rows:
equilibrium, −∇·u = 0, film, load.

References
----------
docs/theory.md, "Coupled flexible pad", "Frequency domain"; the film's weak form is
−∫q ψ′ dx + ∫ḣ ψ dx − ∫w_y ψ dx = 0, q = −(h³Φ/12μ)P′ + UhΨ/2.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import thin_film_fe as fe


#: relative size of the k = 0 multiplier block's regularisation in the factorised matrix
REGULARISATION = 1e-8


class NoSolution(RuntimeError):
    """Newton or a continuation did not converge."""


@dataclass(frozen=True)
class State:
    """A converged steady state on one mesh."""

    x: np.ndarray          # the monolithic unknown vector (SI)
    P: np.ndarray          # film pressure at the top P2 nodes (Pa), ends included
    h: np.ndarray          # film thickness there (m)
    h_o: float             # outlet film (m)
    load: float            # W (N/m)
    iterations: int
    residual: float        # scaled ‖F‖∞


def _positions(index: np.ndarray, among: np.ndarray) -> np.ndarray:
    pos = np.searchsorted(among, index)
    if np.any(pos >= among.size) or np.any(among[np.minimum(pos, among.size - 1)] != index):
        raise RuntimeError("index not among the free DOFs")
    return pos


class Bearing:
    """Residual, Jacobian and Newton for one pad mesh and one design (E0, k)."""

    def __init__(self, pad: fe.PadMatrices, fraction: complex = fe.G_INF_FRACTION):
        self.pad = pad
        self.k = pad.k
        self.phi = fe.slip_length(pad.k)
        g = pad.grid
        self.n_top = g.n
        self.v = g.load_weights()
        nu, npf = pad.u_free.size, pad.p_free.size
        self.nu = nu
        # positions in x of the top u_y (interior nodes; the corners are glued)
        self.uy_pos = _positions(pad.uy_top[1:-1], pad.u_free)
        if self.k > 0:
            self.P_pos = nu + _positions(pad.p_top[1:-1], pad.p_free)
            self.size = nu + npf + 1
        else:
            self.P_pos = nu + npf + np.arange(g.n - 2)
            self.size = nu + npf + g.n - 1
        self.h_pos = self.size - 1
        self.fraction = fraction
        self._constant = self._pad_block(fraction)
        self.factorisations = 0
        self.last = None
        self._pad_solver = None

    # -- the linear pad block (with the traction coupling) --------------------------
    def _pad_block(self, fraction) -> sp.csr_matrix:
        pad = self.pad
        uf, pf = pad.u_free, pad.p_free
        K = fraction * pad.elastic[uf][:, uf]
        n = self.size
        blocks = []
        if self.k > 0:
            Bt = pad.div[uf][:, pf]
            Lap = pad.laplace[pf][:, pf]
            top = sp.bmat([[K, -Bt], [None, Lap]], format="coo")
        else:
            G = abs(fraction) * pad.E0 / (2 * (1 + fe.NU0))
            self.q_scale = G
            Bt = pad.div[uf][:, pf] * G
            top = sp.bmat([[K, -Bt], [-Bt.T, None]], format="coo")
        blocks.append(top)
        # traction: rows u_y(top), columns P (interior top nodes): + top_mass
        M = pad.top_mass[1:-1][:, 1:-1].tocoo()
        trac = sp.coo_matrix((M.data, (self.uy_pos[M.row], self.P_pos[M.col])), shape=(n, n))
        big = sp.coo_matrix((top.data, (top.row, top.col)), shape=(n, n))
        return (big + trac).tocsr()

    # -- unpacking ------------------------------------------------------------------
    def fields(self, x: np.ndarray):
        """(u on all DOFs, p on all DOFs, P at the top nodes, h_o) from x."""
        pad = self.pad
        u = np.zeros(pad.u_basis.N, dtype=x.dtype)
        u[pad.u_free] = x[:self.nu]
        p = np.zeros(pad.p_basis.N, dtype=x.dtype)
        p[pad.p_free] = x[self.nu:self.nu + pad.p_free.size]
        P = np.zeros(self.n_top, dtype=x.dtype)
        P[1:-1] = x[self.P_pos]
        return u, p, P, x[self.h_pos]

    def film_thickness(self, x: np.ndarray, s: float = 1.0) -> np.ndarray:
        u, _, _, h_o = self.fields(x)
        return fe.gap(self.pad.grid, h_o) - s * u[self.pad.uy_top]

    # -- residual and Jacobian ------------------------------------------------------
    def residual(self, x: np.ndarray, W: float, s: float = 1.0):
        """F(x) and the film terms at x (compliance scaled by s for the continuation)."""
        _, _, P, _ = self.fields(x)
        h = self.film_thickness(x, s)
        t = fe.film_terms(self.pad.grid, P, h, self.phi)
        F = self._constant @ x
        F[self.P_pos] += t.R[1:-1]
        F[self.h_pos] = self.v @ P - W
        return F, t, h

    def jacobian(self, t: fe.FilmTerms, s: float = 1.0, regularise: bool = True):
        """The exact Jacobian (k = 0: plus −ε G M on the multiplier block when
        ``regularise``; with q scaled by G its Schur complement is ~G M, so ε = 1e-8 is a
        relative perturbation that Newton tolerates and iterative refinement removes)."""
        n = self.size
        parts = [self._constant.tocoo()]
        g = self.pad.grid
        A = t.dR_dP[1:-1][:, 1:-1].tocoo()
        parts.append(sp.coo_matrix((A.data, (self.P_pos[A.row], self.P_pos[A.col])),
                                   shape=(n, n)))
        D = t.dR_dh[1:-1][:, 1:-1].tocoo()     # the corners' u_y are fixed at zero
        parts.append(sp.coo_matrix((-s * D.data, (self.P_pos[D.row], self.uy_pos[D.col])),
                                   shape=(n, n)))
        dh = np.asarray(t.dR_dh.sum(axis=1)).ravel()[1:-1]
        parts.append(sp.coo_matrix((dh, (self.P_pos, np.full(g.n - 2, self.h_pos))),
                                   shape=(n, n)))
        parts.append(sp.coo_matrix((self.v[1:-1], (np.full(g.n - 2, self.h_pos), self.P_pos)),
                                   shape=(n, n)))
        J = sum(parts[1:], parts[0]).tocsr()
        Jreg = J
        if self.k == 0 and regularise:
            pm = self.pad.pmass
            i0 = self.nu
            reg = sp.coo_matrix(pm * (-REGULARISATION * self.q_scale))
            Jreg = J + sp.coo_matrix((reg.data, (reg.row + i0, reg.col + i0)), shape=(n, n))
        return J, Jreg.tocsr()

    # -- scaling --------------------------------------------------------------------
    def column_scales(self, W: float, h_o: float) -> np.ndarray:
        """Unknown scales: u ~ W/G∞, p ~ W/L, q ~ W/(L G), h_o ~ h_o."""
        c = np.empty(self.size)
        G = self.pad.E0 / (2 * (1 + fe.NU0)) * fe.G_INF_FRACTION
        c[:self.nu] = W / G
        c[self.nu:] = W / fe.L
        if self.k == 0:
            c[self.nu:self.nu + self.pad.p_free.size] = W / fe.L / self.q_scale
        c[self.h_pos] = h_o
        return c

    # -- Newton ---------------------------------------------------------------------
    def newton(self, x0: np.ndarray, W: float, s: float = 1.0, tol: float = 1e-10,
               max_iter: int = 40) -> State:
        """Affine-invariant damped Newton (Deuflhard's natural monotonicity test).

        The trial point x + λΔx is accepted when the simplified correction
        Δx̄ = −J(x)⁻¹F(x + λΔx), from the same factorisation, is shorter than (1 − λ/4)Δx
        (and h > 0 at every Gauss point).  When a full step contracts by 10× or more,
        Δx̄ is the next (chord) step and the factorisation is kept; otherwise J is
        factorised anew.  Rows are equilibrated once; unknowns are scaled (column_scales).
        Converged when the scaled residual is below ``tol``.
        """
        x = x0.copy()
        col = self.column_scales(W, x[self.h_pos])
        F, t, h = self.residual(x, W, s)
        J, Jreg = self.jacobian(t, s)
        row = 1.0 / np.maximum(abs(J) @ col, 1e-300)      # rows to unit size
        Dr, Dc = sp.diags(row), sp.diags(col)
        norm = np.abs(row * F).max()
        lu, dz = None, None
        for it in range(1, max_iter + 1):
            if lu is None:
                lu = splu(Dr @ Jreg @ Dc)
                self.factorisations += 1
                rhs = -row * F
                dz = lu.solve(rhs)
                dz += lu.solve(rhs - (Dr @ J @ Dc) @ dz)
            size = np.linalg.norm(dz)
            dh = col[self.h_pos] * dz[self.h_pos]
            lam = min(1.0, 0.5 * x[self.h_pos] / abs(dh)) if dh != 0 else 1.0
            while True:
                xt = x + lam * (col * dz)
                if xt[self.h_pos] > 0:
                    Ft, tt, ht = self.residual(xt, W, s)
                    if _min_gauss(self.pad.grid, ht) > 0:
                        dzb = lu.solve(-row * Ft)
                        theta = np.linalg.norm(dzb) / max(size, 1e-300)
                        if theta <= 1 - lam / 4 or np.abs(row * Ft).max() < tol:
                            break
                lam *= 0.5
                if lam < 1e-6:
                    raise NoSolution(f"damped Newton failed at iteration {it} (‖F‖ = {norm:.3g})")
            x, F, t, h = xt, Ft, tt, ht
            norm = np.abs(row * F).max()
            if norm < tol:
                _, _, P, h_o = self.fields(x)
                self.last = (lu, row, col, x)
                return State(x=x, P=P, h=h, h_o=float(h_o), load=W, iterations=it,
                             residual=float(norm))
            J, Jreg = self.jacobian(t, s)
            if lam == 1.0 and theta < 0.1:
                dz = dzb                                     # chord step, same LU
            else:
                lu = None
        raise NoSolution(f"Newton did not converge in {max_iter} iterations (‖F‖ = {norm:.3g})")

    def initial(self, P: np.ndarray, h_o: float) -> np.ndarray:
        """x with the film pressure P (top nodes), h_o, and the pad fields of that P (the
        pad rows are linear in u, p given P: one solve, factorisation cached)."""
        x = np.zeros(self.size)
        x[self.P_pos] = P[1:-1]
        x[self.h_pos] = h_o
        if self._pad_solver is None:
            if self.k > 0:
                free = np.setdiff1d(np.arange(self.size - 1), self.P_pos)
            else:
                free = np.arange(self.P_pos.min())
            A_ff = self._constant[free][:, free]
            A_reg = A_ff
            if self.k == 0:
                pm = self.pad.pmass
                reg = sp.coo_matrix(pm * (-REGULARISATION * self.q_scale))
                A_reg = A_ff + sp.coo_matrix((reg.data, (reg.row + self.nu, reg.col + self.nu)),
                                             shape=A_ff.shape)
            col = self.column_scales(1.0, 1.0)[free]
            row = 1.0 / np.maximum(abs(A_ff) @ col, 1e-300)
            lu = splu(sp.diags(row) @ A_reg @ sp.diags(col))
            self.factorisations += 1
            self._pad_solver = (free, row, col, lu, sp.diags(row) @ A_ff @ sp.diags(col))
        free, row, col, lu, Ae = self._pad_solver
        fixed = np.setdiff1d(np.arange(self.size), free)
        b = -row * (self._constant[free][:, fixed] @ x[fixed])
        z = lu.solve(b)
        for _ in range(3):
            z += lu.solve(b - Ae @ z)
        x[free] = col * z
        return x

    def continuation(self, W: float, log=None) -> State:
        """From the rigid pad (s = 0, closed-form start) to the flexible one (s = 1)."""
        h_r = fe.rigid_slider(W)
        x = self.initial(fe.rigid_pressure(self.pad.grid.x, h_r), h_r)
        st = self.newton(x, W, s=0.0)
        s, ds, prev = 0.0, 0.02, None
        while s < 1.0:
            s_new = min(1.0, s + ds)
            x0 = st.x
            if prev is not None:                       # secant predictor
                w = (s_new - s) / (s - prev[0])
                x0 = st.x + w * (st.x - prev[1])
                x0[self.h_pos] = st.h_o * (st.h_o / prev[1][self.h_pos]) ** w
            try:
                new = self.newton(x0, W, s=s_new, max_iter=20)
            except NoSolution:
                ds *= 0.5
                if ds < 1e-5:
                    raise NoSolution(f"compliance continuation stalled at s = {s:.6g}")
                continue
            prev = (s, st.x)
            s, st = s_new, new
            if log:
                log(f"    s = {s:.4f}  h_o = {st.h_o * 1e6:.6f} um  ({st.iterations} it)")
            ds = min(0.3, ds * (1.6 if new.iterations < 7 else 0.8))
        return st

    def follow(self, st: State, W: float, log=None) -> State:
        """The steady state at load W from the one at st.load: Euler predictor along the
        branch tangent, Newton corrector, the load step halved on failure."""
        W0 = st.load
        step = W - W0
        while st.load != W:
            target = W if abs(W - st.load) <= abs(step) else st.load + step
            _, z = self.tangent(st)
            try:
                new = self.newton(st.x + z * (target - st.load), target, max_iter=25)
            except NoSolution:
                step *= 0.5
                if abs(step) < 1e-6 * abs(W - W0):
                    raise NoSolution(f"load continuation stalled at W = {st.load:.6g} N/m")
                continue
            st = new
            if log:
                log(f"    W = {st.load:.6g} N/m  h_o = {st.h_o * 1e6:.6f} um")
            step *= 1.5
        return st

    # -- linear coefficients --------------------------------------------------------
    def tangent(self, st: State) -> tuple[float, np.ndarray]:
        """K = −dW/dh_o along the steady branch, and the branch tangent dx/dW.

        With M the bordered Jacobian (film, pad and load rows; h_o a column), M z = e_W
        gives z = dx/dW along the branch of solutions, so dh_o/dW = z[h_o] and
        K = −1/z[h_o].  Solved by iterative refinement against the exact Jacobian at the
        solution, with the last Newton factorisation (or a new one), to 1e-14 or its
        round-off floor (at most 1e-10).
        """
        F, t, _ = self.residual(st.x, st.load)
        J, Jreg = self.jacobian(t)
        for attempt in range(2):
            if attempt == 0 and self.last is not None and self.last[3] is st.x:
                lu, row, col, _ = self.last
            else:
                col = self.column_scales(st.load, st.h_o)
                row = 1.0 / np.maximum(abs(J) @ col, 1e-300)
                lu = splu(sp.diags(row) @ Jreg @ sp.diags(col))
                self.factorisations += 1
            Ae = sp.diags(row) @ J @ sp.diags(col)
            target = np.zeros(self.size)
            target[self.h_pos] = row[self.h_pos]
            z = lu.solve(target)
            scale = np.abs(target).max()
            best = np.inf
            for _ in range(40):
                r = target - Ae @ z
                rn = np.abs(r).max() / scale
                if rn < 1e-14 or rn > 0.5 * best:          # converged, or at round-off
                    break
                best = rn
                z += lu.solve(r)
            if rn < 1e-10:
                break
        else:
            raise NoSolution("the tangent's refinement did not converge")
        dx_dW = col * z
        return float(-1.0 / dx_dW[self.h_pos]), dx_dW

    def damping(self, st: State) -> float:
        """B = −∂W/∂ḣ_o of the film alone on the frozen deformed pad (N·s/m²):
        R_P δP = −(∫ψ_i) ḣ_o, with the pad's deflection and leakage held."""
        g = self.pad.grid
        t = fe.film_terms(g, st.P, st.h, self.phi)
        A = t.dR_dP[1:-1][:, 1:-1].tocsc()
        v = self.v[1:-1]
        return float(v @ spla.spsolve(A, v))


def splu(A: sp.spmatrix):
    """SuperLU with a symmetric minimum-degree ordering and diagonal pivots.  The scaled
    Jacobian is nearly symmetric with a dominant diagonal, so this keeps the fill 2× below
    partial pivoting; every solve is followed by a refinement step against the exact
    matrix, and Newton checks the true residual."""
    return spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                     options=dict(SymmetricMode=True))


def _min_gauss(grid: fe.FilmGrid, h: np.ndarray) -> float:
    return float(min(h.min(), fe.gauss_values(grid, h).min()))


def prolong(coarse: Bearing, st: State, fine: Bearing) -> np.ndarray:
    """Initial x on a nested finer mesh: P interpolated (exact for the P2 trace), the pad
    fields re-solved for that P, h_o kept."""
    P = fe.interpolate_p2(coarse.pad.grid, st.P, fine.pad.grid.x)
    P[0] = P[-1] = 0.0
    return fine.initial(P, st.h_o)
