"""Modal reduction of the drained poroviscoelastic pad, exact in s and in the step size.

When the shear and bulk Prony fractions are equal (g_i = k_i, as in the reference
study) the skeleton's stiffness at any s, or in any backward-Euler step, is one scalar
φ times the instantaneous one K₀.  In the pad's reduced coordinates (free DOFs, scaled
pressure; the film pressure P enters as Dirichlet data) the system is

    [[φ K_r, C], [Cᵀ, −Δ Λ_n]] [z_u; z_p] = [f + F P; g + Δ G P]

with Δ = 1/s in the frequency domain and Δ = Δt in a time step, Λ_n the mobility-weighted
pressure Laplacian, C the divergence coupling, F the top load (traction and the film
Dirichlet pressure) and G the Dirichlet part of the Laplacian.  Eliminating
w = φ z_u = K_r⁻¹(f + F P − C z_p) leaves, with M = Cᵀ K_r⁻¹ C and β = φ Δ,

    (M + β Λ_n) z_p = Cᵀ K_r⁻¹ (f + F P) − φ g − β G P.

One generalised symmetric eigendecomposition M V = Λ_n V Θ (Vᵀ Λ_n V = I) diagonalises
it: z_p = V (Θ + β)⁻¹ Vᵀ(…).  So every s, and every step size, costs a few dense products
of size n_p × n_top, with no new sparse factorisation:

* frequency domain (:func:`modal_interface`): the interface matrices at complex s;
* time domain (:class:`ModalStepper`): the step's interface matrix per Δt, its offset
  from the state, and the state update (one solve with the fixed factor of K_r).  The
  hereditary force of a same-weight Prony skeleton is f = −K₀ v with v = Σ g_i(a_i H_i −
  b_i u), so K_r⁻¹ f = −v on the free DOFs and the offset needs no sparse solve at all.

The eigenvectors are kept as W of the standard problem L⁻¹ M L⁻ᵀ = W Θ Wᵀ, with the banded
Cholesky factor Λ_n = L Lᵀ (a Q1 Laplacian has bandwidth ~ n_y), so V = L⁻ᵀ W is applied
by a band solve and never formed.

References
----------
docs/theory.md, "Pad equations and boundary conditions", "Pad: poroviscoelastic finite elements"; M. A. Biot, J. Appl.
Phys. 12 (1941) 155.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp

from porolube.errors import ConvergenceError
from porolube.pad.linalg import BandedCholesky, band_solve


def same_weights(material) -> bool:
    """True when the Prony shear and bulk fractions are equal (g_i = k_i), so K(s) = φ(s) K₀."""
    pr = material.prony
    return bool(np.array_equal(np.asarray(pr.g), np.asarray(pr.k)))


class EigenBasis:
    """Eigenvectors W = Q Z of a dense symmetric matrix, kept factored until W itself is needed.

    A = Q T Qᵀ (LAPACK dsytrd: Householder reflectors) and T = Z Θ Zᵀ: the steps of dsyevr
    (or dsyevd), whose last one forms W = Q Z (2 n³ flops).  The frequency domain needs W only
    on a few hundred vectors (Wᵀ X = Zᵀ (Qᵀ X)), so W is formed on first use only; the time
    steps in projected coordinates never need it.  The tridiagonal's eigenvectors come from
    :attr:`DRIVER`: "stevd" (divide and conquer, orthogonal to O(ε); the default) or "stemr"
    (MRRR, O(n²) work but orthogonal to O(n ε), and measured slower here on one thread: 0.9–1.7
    against 0.65–0.8 s at order 1 896); the impedance of the reference pad differs between them
    by 8e-12 (docs/performance.md, "Harmonic impedance").

    Raises ConvergenceError when LAPACK reports a failure.
    """

    #: LAPACK driver of the tridiagonal eigenvectors: "stevd" (divide and conquer) or "stemr" (MRRR)
    DRIVER = "stevd"

    def __init__(self, A: np.ndarray):
        from scipy.linalg import lapack

        n = A.shape[0]
        lwork = int(lapack.dsytrd_lwork(n, lower=1)[0])
        c, d, e, tau, info = lapack.dsytrd(A, lower=1, lwork=lwork)
        if info != 0:
            raise ConvergenceError("modal set-up: tridiagonal reduction failed", diagnostics={"dsytrd_info": int(info)})
        if self.DRIVER == "stemr":
            theta, Z, info = _stemr(d, e)
        else:
            theta, Z, info = lapack.dstevd(d, e, compute_v=1)
        if info != 0:
            raise ConvergenceError("modal set-up: tridiagonal eigensolver failed",
                                   diagnostics={"driver": self.DRIVER, "info": int(info)})
        self.theta, self.Z = theta, Z
        # Q = diag(1, Q'), Q' the QR-form product of the reflectors stored below A's subdiagonal
        self._reflectors, self._tau = np.asfortranarray(c[1:, :-1]), tau
        self._W: np.ndarray | None = None

    def _apply_q(self, X: np.ndarray, trans: str) -> np.ndarray:
        from scipy.linalg import lapack

        X = np.array(X, dtype=float, order="F", copy=True)
        if X.shape[0] > 1:
            _, work, _ = lapack.dormqr("L", trans, self._reflectors, self._tau, X[1:], -1)
            out, _, info = lapack.dormqr("L", trans, self._reflectors, self._tau, X[1:], int(work[0]))
            if info != 0:
                raise ConvergenceError("modal set-up: applying the reflectors failed", diagnostics={"dormqr_info": int(info)})
            X[1:] = out
        return X

    def wt(self, X: np.ndarray) -> np.ndarray:
        """Wᵀ X for a matrix X (n × k), without forming W."""
        if self._W is not None:
            return self._W.T @ X
        return self.Z.T @ self._apply_q(X, "T")

    @property
    def W(self) -> np.ndarray:
        """W = Q Z (n × n), formed on first use."""
        if self._W is None:
            self._W = np.ascontiguousarray(self._apply_q(self.Z, "N"))
        return self._W

    @property
    def formed(self) -> bool:
        """Whether W has been formed (:attr:`W`)."""
        return self._W is not None

    @property
    def nbytes(self) -> int:
        """Memory held by the arrays (bytes)."""
        return int(self.theta.nbytes + self.Z.nbytes + self._reflectors.nbytes + self._tau.nbytes
                   + (self._W.nbytes if self._W is not None else 0))


def _stemr(d: np.ndarray, e: np.ndarray):
    """Eigenvalues and eigenvectors of the tridiagonal (d, e) by MRRR (LAPACK dstemr), (θ, Z, info)."""
    from scipy.linalg import LinAlgError, eigh_tridiagonal

    try:
        theta, Z = eigh_tridiagonal(d, e, lapack_driver="stemr", check_finite=False)
    except LinAlgError:
        return None, None, 1
    return theta, np.asfortranarray(Z), 0


@dataclass(eq=False)
class ModalPieces:
    """Precomputed pieces of the modal reduction (module docstring).

    Dense (n_top × n_top, n_top × n_pf, n_pf × n_top): the interface blocks; dense
    (n_pf × n_pf): W, formed on first use; sparse: the reduced operators; ``chol``: the banded
    Cholesky of K_r.
    """

    theta: np.ndarray       # eigenvalues Θ (n_pf,)
    basis: EigenBasis       # eigenvectors W of L⁻¹ M L⁻ᵀ (n_pf, n_pf); V = L⁻ᵀ W
    cb: np.ndarray          # banded lower Cholesky factor of Λ_n
    r0: np.ndarray          # Vᵀ Cᵀ K_r⁻¹ F (n_pf, n_top)
    r1: np.ndarray          # Vᵀ G (n_pf, n_top)
    disp0: np.ndarray       # E K_r⁻¹ F (n_top, n_top): top u_y per unit w
    disp1: np.ndarray       # E K_r⁻¹ C V (n_top, n_pf)
    div0: np.ndarray        # S_B K_r⁻¹ F (n_top, n_top): top rows of B u per unit w
    div1: np.ndarray        # S_B K_r⁻¹ C V (n_top, n_pf)
    lap0: np.ndarray        # k/μ · top rows of Λ on the film Dirichlet values (n_top, n_top)
    lap1: np.ndarray        # k/μ · top rows of Λ T_p V (n_top, n_pf)
    chol: BandedCholesky    # factor of K_r
    C: sp.csr_matrix        # reduced coupling (n_ur, n_pf)
    F: np.ndarray           # reduced top load (n_ur, n_top)
    Tu: sp.csr_matrix       # full u ← reduced u (n_u, n_ur), a selection
    Tp: sp.csr_matrix       # full p ← reduced p (n_p, n_pf), selection times the pressure scale
    DPp: sp.csr_matrix      # full p ← film pressure (n_p, n_top)
    SB: sp.csr_matrix       # top rows of B Tu (n_top, n_ur)
    top_u: sp.csr_matrix    # top u_y rows of Tu (n_top, n_ur)
    solves: int             # right-hand sides through K_r's factor (the columns of S)
    _stack: np.ndarray | None = field(default=None, repr=False)

    @property
    def stack(self) -> np.ndarray:
        """[disp1; div1; lap1] (3 n_top, n_pf), built once."""
        if self._stack is None:
            self._stack = np.ascontiguousarray(np.vstack([self.disp1, self.div1, self.lap1]))
        return self._stack

    @property
    def W(self) -> np.ndarray:
        """The eigenvectors W (n_pf, n_pf), formed on first use (:class:`EigenBasis`)."""
        return self.basis.W

    def to_modal(self, x: np.ndarray) -> np.ndarray:
        """Vᵀ x = Wᵀ L⁻¹ x (through the reflectors while W is not formed)."""
        lx = band_solve(self.cb, x)
        if self.basis.formed:
            return self.W.T @ lx
        return self.basis.wt(lx.reshape(lx.shape[0], -1)).reshape(lx.shape)

    def with_mobility(self, factor: float) -> "ModalPieces":
        """The same reduction for the mobility k/μ multiplied by ``factor`` (> 0).

        Λ_n and G scale with the mobility, so with c = ``factor`` the factor of Λ_n is √c L, the
        eigenvalues of L⁻¹ M L⁻ᵀ are Θ/c with the same W, and V = L⁻ᵀ W is V/√c: r₀, disp1 and
        div1 scale by 1/√c, r₁ and lap1 by √c, lap0 by c.  Everything else (the factor of K_r,
        M, the load and coupling blocks) does not involve the mobility.  ``factor`` 1 returns
        these pieces themselves.
        """
        c = float(factor)
        if not (np.isfinite(c) and c > 0):
            raise ValueError(f"mobility factor must be positive and finite, got {factor!r}")
        if c == 1.0:
            return self
        rc = np.sqrt(c)
        return replace(self, theta=self.theta / c, cb=self.cb * rc, r0=self.r0 / rc, r1=self.r1 * rc,
                       disp1=self.disp1 / rc, div1=self.div1 / rc, lap0=self.lap0 * c, lap1=self.lap1 * rc,
                       _stack=None)

    @property
    def nbytes(self) -> int:
        """Memory held by the dense arrays and the factors (bytes; the shared sparse operators not counted)."""
        dense = (self.theta, self.cb, self.r0, self.r1, self.disp0, self.disp1, self.div0, self.div1,
                 self.lap0, self.lap1, self.F)
        return int(sum(a.nbytes for a in dense) + self.basis.nbytes + self.chol.nbytes
                   + (self._stack.nbytes if self._stack is not None else 0))

    def project(self, fields: np.ndarray) -> np.ndarray:
        """ξ(x) = [Vᵀ Cᵀ x; E x; S_B x] of full displacement vectors x (rows of ``fields``, n_u each).

        The modal step reads a displacement-like field only through these n_pf + 2 n_top numbers
        (:class:`porolube.pad.stepping.ModalCreepStepper`).
        """
        red = np.atleast_2d(fields) @ self.Tu            # rows: Tuᵀ x (x vanishes on the fixed DOFs)
        eta = self.to_modal(np.ascontiguousarray((self.C.T @ red.T)))
        return np.hstack([eta.T, (self.top_u @ red.T).T, (self.SB @ red.T).T])

    def from_modal(self, y: np.ndarray) -> np.ndarray:
        """V y = L⁻ᵀ W y."""
        return band_solve(self.cb, self.W @ y, transpose=True)


def modal_pieces(pad) -> ModalPieces:
    """Set up the modal reduction of a drained, same-weight :class:`PoroviscoelasticPad`.

    One banded Cholesky of K_r and one symmetric product Sᵀ K_r⁻¹ S with S = [C, F, Eᵀ, S_Bᵀ]
    (:meth:`BandedCholesky.congruence`: K_r⁻¹ C itself is never stored), a banded Cholesky of
    Λ_n and a dense symmetric eigendecomposition of order n_pf.
    """
    ops, m = pad.ops, pad.material
    dofs = pad.dof_map
    T = dofs.T.tocsc()
    n_u = dofs.n_u
    is_u = np.asarray((T[:n_u] != 0).sum(axis=0)).ravel() > 0
    Tu, Tp = T[:n_u][:, is_u].tocsr(), T[n_u:][:, ~is_u].tocsr()
    DPp = dofs.dirichlet_P[n_u:].tocsr()
    sel = pad.top_select
    K0 = m.shear_modulus * ops.deviatoric + m.bulk_modulus * ops.volumetric
    Kr = (Tu.T @ K0 @ Tu).tocsc()
    C = (Tu.T @ (-ops.coupling.T) @ Tp).tocsc()
    F_s = (Tu.T @ (ops.top_load + ops.coupling.T @ DPp)).tocsc()
    F = F_s.toarray()
    Ln = (m.mobility * (Tp.T @ ops.laplacian @ Tp)).tocsr()  # SPD
    G = (m.mobility * (Tp.T @ ops.laplacian @ DPp)).toarray()
    top_u = (sp.csr_matrix((np.ones(pad.n_top), (np.arange(pad.n_top), ops.top_uy)), shape=(pad.n_top, n_u))
             @ Tu).tocsr()
    SB = (sel @ ops.coupling @ Tu).tocsr()
    SL = sel @ ops.laplacian
    # K_r is symmetric positive definite and, with its DOFs sorted by x then y (then z, in 3-D)
    # on the structured mesh, banded (width ~ 4 n_y + 2 in 2-D): a banded Cholesky with blocked
    # BLAS-3 sweeps does the products with K_r⁻¹ several times faster than SuperLU's solves
    rows, cols = Tu.nonzero()
    locs = ops.basis_u.doflocs
    xy = np.empty((locs.shape[0], Kr.shape[0]))
    xy[:, cols] = locs[:, rows]
    chol = BandedCholesky(Kr, np.lexsort((np.arange(Kr.shape[0]),) + tuple(xy[::-1])))
    # one symmetric product gives every product with K_r⁻¹ (the solution itself is never
    # stored): Sᵀ K_r⁻¹ S with S = [C, F, Eᵀ, S_Bᵀ]
    n_pf, n_top = C.shape[1], pad.n_top
    P = chol.congruence(sp.hstack([C, F_s, top_u.T, SB.T]))
    iC, iF, iE, iS = (slice(0, n_pf), slice(n_pf, n_pf + n_top), slice(n_pf + n_top, n_pf + 2 * n_top),
                      slice(n_pf + 2 * n_top, n_pf + 3 * n_top))
    M, CKF = P[iC, iC], P[iC, iF]
    EKC, disp0 = P[iE, iC], P[iE, iF]
    SKC, div0 = P[iS, iC], P[iS, iF]
    # Λ_n is banded in its own ordering (width ~ n_y + 2); its blocked solves take wider
    # blocks than the band (measured: 1896 right-hand sides in 0.06 against 0.19 s with dtbtrs)
    lam = BandedCholesky(Ln, block=64)
    cb = lam.cb
    A = lam.half_solve(np.ascontiguousarray(lam.half_solve(M).T))
    A = 0.5 * (A + A.T)
    basis = EigenBasis(A)
    # every product with Vᵀ = Wᵀ L⁻¹ in one pass through the reflectors: r₀ = Vᵀ Cᵀ K_r⁻¹ F,
    # r₁ = Vᵀ G and the transposed output rows (E, S_B, the top Laplacian rows) times V.  One
    # pass of 5 n_top columns took 0.17–0.26 s against 0.21–0.42 s for five passes of n_top
    # (dormqr on a narrow block gains nothing from a second thread; docs/performance.md)
    lap_rows = m.mobility * np.asarray((SL @ Tp).toarray())
    parts = np.hsplit(basis.wt(lam.half_solve(np.hstack([CKF, G, EKC.T, SKC.T, lap_rows.T]))), 5)
    r0, r1, disp1, div1, lap1 = parts[:2] + [np.ascontiguousarray(x.T) for x in parts[2:]]

    return ModalPieces(
        theta=basis.theta, basis=basis, cb=cb, r0=r0, r1=r1,
        disp0=np.ascontiguousarray(disp0), disp1=disp1,
        div0=np.ascontiguousarray(div0), div1=div1,
        lap0=m.mobility * np.asarray((SL @ DPp).toarray()), lap1=lap1,
        chol=chol, C=C.tocsr(), F=F, Tu=Tu, Tp=Tp, DPp=DPp, SB=SB, top_u=top_u, solves=n_pf + 3 * n_top,
    )


def modal_response(md: ModalPieces, beta: complex) -> np.ndarray:
    """Y = ∂y/∂P = (Θ + β)⁻¹ (r0 − β r1) (n_pf × n_top), the eigen-coordinates per unit P."""
    return (md.r0 - beta * md.r1) / (md.theta + beta)[:, None]


def modal_interface(md: ModalPieces, s: complex, phi: complex,
                    y: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(A_u(s), A_f(s)) from the modal pieces, per unit nodal film pressure (m/Pa, m²/(s·Pa)).

    In eigen-coordinates y = Vᵀ Λ_n z_p: y = (Θ + β)⁻¹ (r0 − β r1) P with β = φ/s
    (:func:`modal_response`, or ``y`` when already computed); then w = K_r⁻¹(F P − C z_p),
    z_u = w/φ and flux = −[s B u + (k/μ) Λ p]_top.
    """
    if y is None:
        y = modal_response(md, phi / s)
    n = y.shape[1]
    if np.iscomplexobj(y):
        # one real product of the stacked output rows with [Re y, Im y] (half the work of complex)
        out = md.stack @ np.hstack([y.real, y.imag])
        prod = out[:, :n] + 1j * out[:, n:]
    else:
        prod = md.stack @ y
    n_top = md.disp0.shape[0]
    disp = (md.disp0 - prod[:n_top]) / phi
    div_u = (md.div0 - prod[n_top:2 * n_top]) / phi
    flux = -(s * div_u + md.lap0 + prod[2 * n_top:])
    return disp, flux


class ModalStepper:
    """Steps of a drained, same-weight pad through its modal reduction, with full fields.

    Exactly the pad's own step (the same discrete equations; equal to round-off), with no
    sparse factorisation per step size: the interface matrix of a step costs a few dense
    products, the offset none, and the state update one solve with the fixed factor of K_r.
    A step's rule (:class:`porolube.pad.stepping.StepRule`: backward Euler, or a BDF step as a
    backward-Euler flow term of length Δ from the base state û) gives β = φ Δ.  The creep
    itself steps in projected coordinates (:class:`porolube.pad.stepping.ModalCreepStepper`);
    this full-field stepper serves ``PoroviscoelasticPad.step``.

    Parameters
    ----------
    pad : PoroviscoelasticPad — drained, saturated, g_i = k_i, no rigid plate
    md : ModalPieces — from :func:`modal_pieces` for the same pad
    """

    def __init__(self, pad, md: ModalPieces):
        self.pad, self.md = pad, md
        self._per_dt: dict[tuple[float, float], tuple[np.ndarray, np.ndarray, float]] = {}

    def phi(self, rule) -> float:
        """Algorithmic modulus fraction of a step's rule: K_step = φ K₀ (g_i = k_i)."""
        return self.pad.step_fraction(rule)

    def matrix(self, rule) -> tuple[np.ndarray, np.ndarray, float]:
        """(interface matrix (2 n_top, n_top), Y = ∂y/∂P (n_pf, n_top), φ) of a step's rule, cached."""
        hit = self._per_dt.get(rule.key)
        if hit is None:
            phi = self.phi(rule)
            Y = modal_response(self.md, phi * rule.flow_dt)
            disp, flux = modal_interface(self.md, 1.0 / rule.flow_dt, phi, Y)
            hit = (np.vstack([disp, flux]), Y, phi)
            self._per_dt[rule.key] = hit
        return hit

    def forget(self, dt_below: float | None = None) -> None:
        """Drop cached step matrices with Δt < ``dt_below`` (s), or all."""
        for key in [k for k in self._per_dt if dt_below is None or k[0] < dt_below]:
            del self._per_dt[key]

    def offset(self, state, rule, history_displacement: np.ndarray, base_u: np.ndarray) -> tuple[np.ndarray, tuple]:
        """The step's response to P = 0 ([u_y; flux], 2 n_top) and the pieces the state update reuses.

        ``history_displacement`` is v = Σ g_i (a_i H_i − b_i u) (full u-vector), so that the
        step's hereditary force is −K₀ v and K_r⁻¹ f = −v on the free DOFs (no solve);
        ``base_u`` is the rule's base displacement û (uₙ for backward Euler).
        """
        md = self.md
        _, _, phi = self.matrix(rule)
        a = -(md.Tu.T @ history_displacement)
        Bu = self.pad.ops.coupling @ base_u
        g = -(md.Tp.T @ Bu)
        beta = phi * rule.flow_dt
        y0 = md.to_modal(md.C.T @ a - phi * g) / (md.theta + beta)
        disp = (md.top_u @ a - md.disp1 @ y0) / phi
        div_u = (md.SB @ a - md.div1 @ y0) / phi
        flux = -((div_u - self.pad.top_select @ Bu) / rule.flow_dt + md.lap1 @ y0)
        return np.concatenate([disp, flux]), (a, y0)

    def advance(self, rule, P: np.ndarray, pieces: tuple) -> np.ndarray:
        """The full solution x = [u; p] at the end of the step for film pressure P (Pa)."""
        md = self.md
        _, Y, phi = self.matrix(rule)
        a, y0 = pieces
        zp = md.from_modal(y0 + Y @ P)
        w = a + md.chol.solve(md.F @ P - md.C @ zp)
        u = md.Tu @ (w / phi)
        p = md.Tp @ zp + md.DPp @ P
        return np.concatenate([u, p])


class FilmProjection:
    """R_h(s)·A_u(s) + R_L·A_f(s) on chosen interface columns, without forming A_u or A_f.

    The linearised film needs the pad's interface only through the products with its
    Jacobian rows, R_h(s) = R_h + s R_ḣ (on the displacement) and R_L (on the flux).
    Projecting the modal output rows onto them once leaves, per s, a real product of size
    3 n_rows × n_pf × 2 n_cols, without forming the n_top × n_top interface blocks; the
    products of :data:`BATCH` frequencies run as one (:meth:`couplings`; at 80 × 24 about
    4.5 ms per s, against 7.5 one s at a time and 9–10 through :func:`modal_interface`):

        C(s) = C₀(s) − Q(s) Y(s),  Q(s) = (q₁ + s q₂₃)/φ + q₄,  Y = (Θ + β)⁻¹ (r₀ − β r₁)

    with q₁ = R_h disp1, q₂₃ = R_ḣ disp1 − R_L div1, q₄ = R_L lap1, and C₀ likewise from the
    s-free blocks (disp0, div0, lap0).

    Parameters
    ----------
    md : ModalPieces
    R_h, R_hdot, R_L : ndarray (n_rows, n_top) — the film's Jacobian rows (m/s, m, 1)
    columns : slice or index array — the interface columns (film nodes) wanted
    """

    def __init__(self, md: ModalPieces, R_h: np.ndarray, R_hdot: np.ndarray, R_L: np.ndarray, columns):
        c = columns
        self.theta = md.theta
        # Y = (Θ + β)⁻¹ (r₀ − β r₁) = (Θ + β)⁻¹ r̃ − r₁ with r̃ = r₀ + Θ r₁: one weighted term
        # per s, and the s-free −Q r₁ added once.  r̃ is kept transposed (n_cols × n_pf), so
        # the per-mode weights run along its rows
        r0, r1 = md.r0[:, c], md.r1[:, c]
        self.rt = np.ascontiguousarray((r0 + md.theta[:, None] * r1).T)
        self.a1 = R_h @ md.disp0[:, c]
        self.a23 = R_hdot @ md.disp0[:, c] - R_L @ md.div0[:, c]
        self.a4 = R_L @ md.lap0[:, c]
        # [q₁; q₂₃; q₄] stacked for one product per batch of s, kept in Fortran order for dgemm
        self.q_stack = np.asfortranarray(np.vstack([R_h @ md.disp1, R_hdot @ md.disp1 - R_L @ md.div1,
                                                    R_L @ md.lap1]))
        n = self.a1.shape[0]
        self._q_r1 = (self.q_stack @ r1).reshape(3, n, -1)   # the s-free [q₁; q₂₃; q₄] r₁
        # each mode's weight in the products (:meth:`skeleton`'s column scaling)
        self._mode_weight = np.linalg.norm(self.q_stack, axis=0) * np.linalg.norm(self.rt, axis=0)

    #: frequencies per batched product in :meth:`couplings` (a [Re Y, Im Y] stack of
    #: 2 · BATCH · n_cols rows: 38 MB at 80 × 24)
    BATCH = 16
    #: :meth:`couplings` interpolates between skeleton frequencies (:meth:`skeleton`) from
    #: this many frequencies on, where the skeleton has at most half as many
    SKELETON_MIN = 48
    #: relative precision of the skeleton's pivoted QR (measured on the reference pad: 68
    #: skeleton frequencies of 201, C(s) within 4.6e-16 and K* within 8.5e-13 of the full product)
    SKELETON_TOL = 1e-14

    def couplings(self, s: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """C(s_k) for every s_k, with φ_k = φ(s_k): complex (len(s), n_rows, n_cols).

        The weight-linear part L(s) = [q₁; q₂₃; q₄] diag(w(s)) r̃ with w = 1/(Θ + β)
        (:meth:`weighted`), less the s-free [q₁; q₂₃; q₄] r₁ (computed once), then the complex
        scalars 1/φ, s/φ, 1 on the small n_rows × n_cols blocks (cheaper than forming Q(s) over
        n_pf columns).  From :data:`SKELETON_MIN` frequencies on, L is computed only at the
        skeleton frequencies and interpolated to the others (:meth:`skeleton`).
        """
        s = np.asarray(s, dtype=complex).ravel()
        phi = np.asarray(phi, dtype=complex).ravel()
        w = 1.0 / (self.theta[None, :] + (phi / s)[:, None])   # (len(s), n_pf)
        rows, interp = self.skeleton(w) if s.size >= self.SKELETON_MIN else (None, None)
        if rows is None:
            lin = self.weighted(w)
        else:
            # L(s_i) = Σ_r P_ir L(s_{rows_r}): (len(s), k) against (3, k, n_rows, n_cols)
            lin = np.tensordot(interp, self.weighted(w[rows]), axes=(1, 1)).transpose(1, 0, 2, 3)
        lin -= self._q_r1[:, None]
        inv_phi = (1.0 / phi)[:, None, None]
        QY = lin[0] * inv_phi + (s[:, None, None] * inv_phi) * lin[1] + lin[2]
        return (self.a1[None] + s[:, None, None] * self.a23[None]) * inv_phi - self.a4[None] - QY

    def weighted(self, w: np.ndarray) -> np.ndarray:
        """[q₁; q₂₃; q₄] diag(w_k) r̃ for each row w_k of the modal weights: complex (3, len(w), n_rows, n_cols).

        In real arithmetic, :data:`BATCH` rows at a time: r̃ᵀ diag(w) stacked as [Re; Im] for
        each row of the batch, then one real product of [q₁; q₂₃; q₄] with the whole stack
        (BLAS runs far nearer its peak on the wide product than on one row at a time).
        """
        from scipy.linalg.blas import dgemm

        n, m, n_pf = self.a1.shape[0], self.rt.shape[0], self.rt.shape[1]
        out = np.empty((3, w.shape[0], n, m), dtype=complex)
        stack = np.empty((min(self.BATCH, w.shape[0]), 2, m, n_pf))   # [Re; Im] per row, reused
        for k0 in range(0, w.shape[0], self.BATCH):
            wb = w[k0:k0 + self.BATCH]
            b = wb.shape[0]
            for part, wp in enumerate((np.ascontiguousarray(wb.real), np.ascontiguousarray(wb.imag))):
                np.multiply(self.rt[None], wp[:, None, :], out=stack[:b, part])
            # one wide real product; the stack's transpose is Fortran-ordered, so no copies
            prod = dgemm(1.0, self.q_stack, stack[:b].reshape(-1, n_pf).T).reshape(3, n, b, 2, m)
            out[:, k0:k0 + b] = (prod[:, :, :, 0, :] + 1j * prod[:, :, :, 1, :]).transpose(0, 2, 1, 3)
        return out

    def skeleton(self, w: np.ndarray) -> tuple[np.ndarray | None, np.ndarray | None]:
        """Skeleton rows of the modal weights and the interpolation to every row: (rows, P) or (None, None).

        L(s) is linear in the weights w(s), so w_k ≈ Σ_r P_kr w_{rows_r} gives L(s_k) ≈
        Σ_r P_kr L(s_{rows_r}).  The weights are scaled first so that the interpolation error
        bounds L's relative error: each mode's column by its weight ‖q_j‖ ‖r̃_j‖ in L, each
        row to unit ℓ1 norm.  The skeleton is a pivoted QR of the scaled weights' transpose,
        truncated where |R_kk| falls below :data:`SKELETON_TOL` of |R_00|.  (None, None) when
        that keeps more than half the rows (no gain) or the weights vanish.
        """
        import scipy.linalg as la

        B = w * self._mode_weight[None, :]
        total = np.abs(B).sum(axis=1)
        if not np.all(np.isfinite(total)) or np.any(total == 0):
            return None, None
        B /= total[:, None]
        R, piv = la.qr(B.T, mode="r", pivoting=True, check_finite=False)   # Q is not needed
        d = np.abs(np.diag(R))
        k = int(np.count_nonzero(d > self.SKELETON_TOL * d[0]))
        if k == 0 or 2 * k > w.shape[0]:
            return None, None
        # Bᵀ Π = Q R: Bᵀ ≈ Bᵀ[:, piv[:k]] T with T = [I, R₁₁⁻¹ R₁₂] Πᵀ, so B ≈ Tᵀ B[piv[:k]]
        T = np.empty((k, w.shape[0]), dtype=R.dtype)
        T[:, piv[:k]] = np.eye(k)
        T[:, piv[k:]] = la.solve_triangular(R[:k, :k], R[:k, k:], check_finite=False)
        rows = piv[:k]
        # undo the row scaling: w_i ρ / t_i ≈ Σ_r Tᵀ_ir w_{rows_r} ρ / t_{rows_r}, t the row sums
        return rows, T.T * total[:, None] / total[rows][None, :]


__all__ = ["EigenBasis", "FilmProjection", "ModalPieces", "ModalStepper", "modal_interface", "modal_pieces", "modal_response",
           "same_weights"]
