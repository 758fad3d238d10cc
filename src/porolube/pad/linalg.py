"""Dense and banded linear-algebra helpers shared by the pad models.

References
----------
LAPACK Users' Guide §2.3 (band storage); docs/performance.md, "Pad".
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from porolube.errors import ConvergenceError

#: Right-hand sides per SuperLU triangular solve.  Measured on the flexible reference pad
#: (80 × 24, 17 160 unknowns, nnz(L + U) = 2.6e6) on the 2-core machine, quiet: 13 ms per
#: column one at a time, 8.2 in pairs, 6.9 in blocks of 4, 7.2 in blocks of 8; an earlier
#: measurement on the instantaneous skeleton gave 3.5–13 ms per column for blocks of 6 up
#: to one 1 896-column call (SuperLU's dgstrs sweeps every right-hand side per supernode).
SOLVE_BLOCK = 4


def solve_columns(lu, B: np.ndarray) -> np.ndarray:
    """lu⁻¹ B for a dense B, in blocks of :data:`SOLVE_BLOCK` columns (see its note)."""
    B = np.asarray(B)
    blocks = [lu.solve(np.asfortranarray(B[:, j:j + SOLVE_BLOCK])) for j in range(0, B.shape[1], SOLVE_BLOCK)]
    return np.hstack(blocks) if blocks else np.empty(B.shape)


def banded_lower(A: sp.spmatrix) -> np.ndarray:
    """The lower band of a symmetric sparse matrix in LAPACK's lower band storage."""
    A = sp.coo_matrix(A)
    low = A.row >= A.col
    r, c, v = A.row[low], A.col[low], A.data[low]
    ab = np.zeros((int((r - c).max()) + 1, A.shape[0]))
    ab[r - c, c] = v
    return ab


def band_solve(cb: np.ndarray, B: np.ndarray, transpose: bool = False) -> np.ndarray:
    """L⁻¹ B (or L⁻ᵀ B) for the banded lower Cholesky factor ``cb`` (LAPACK dtbtrs).

    ``B`` may be a vector or a matrix; the result has its shape.
    """
    from scipy.linalg.lapack import dtbtrs

    B = np.asarray(B, dtype=float)
    x, info = dtbtrs(cb, np.asfortranarray(B.reshape(B.shape[0], -1)), uplo="L", trans="T" if transpose else "N")
    if info != 0:
        raise ConvergenceError("singular banded Cholesky factor", diagnostics={"dtbtrs_info": int(info)})
    return x.reshape(B.shape)


class BandedCholesky:
    """Cholesky factor of a sparse symmetric positive-definite matrix in a banded ordering.

    LAPACK's banded Cholesky (dpbtrf) after a symmetric permutation that makes the matrix
    banded (for a structured mesh: the DOFs sorted by x, then y).  Solves with many
    right-hand sides run blockwise on dense BLAS-3 kernels: with the band split into
    blocks of its own width the factor is block bidiagonal (its sub-diagonal blocks upper
    triangular), so each block row costs two triangular multiplies, one with the
    precomputed inverse of the diagonal block.  That is 3–4× faster than SuperLU's column sweeps on the pad's
    skeleton (docs/performance.md, "Harmonic impedance").

    Parameters
    ----------
    A : sparse (n, n) — symmetric positive definite
    perm : ndarray of int — the banded ordering: row/column ``perm[i]`` of A is row i of the factor

    Raises
    ------
    ConvergenceError — A is not positive definite (to working precision)
    """

    #: right-hand sides per blocked sweep (bounds the work arrays to ~n × 512 doubles)
    CHUNK = 512

    def __init__(self, A: sp.spmatrix, perm: np.ndarray):
        import scipy.linalg as la

        self.perm = np.asarray(perm)
        Ap = sp.csr_matrix(A)[self.perm][:, self.perm]
        ab = banded_lower(Ap)
        try:
            self.cb = la.cholesky_banded(ab, lower=True, check_finite=False)
        except la.LinAlgError as exc:
            raise ConvergenceError("banded Cholesky: the matrix is not positive definite",
                                   diagnostics={"n": int(A.shape[0]), "error": str(exc)}) from exc
        self.n, self.bandwidth = A.shape[0], ab.shape[0] - 1
        nb = max(self.bandwidth, 1)
        self._starts = list(range(0, self.n, nb))
        ends = [min(s + nb, self.n) for s in self._starts]
        # the diagonal blocks are kept inverted: a triangular multiply runs ≈ 4× faster than a
        # triangular solve at this size (0.67 against 2.71 ms for 197 × 197 by 512 here), and
        # the inverse of a Cholesky block is as accurate (checked against SuperLU to 5e-15)
        self._diag_inv = [self._inverse(self._block(s, e, s, e)) for s, e in zip(self._starts, ends)]
        self._sub = [self._block(self._starts[i], ends[i], self._starts[i - 1], ends[i - 1])
                     for i in range(1, len(self._starts))]
        self._ends = ends

    @staticmethod
    def _inverse(L: np.ndarray) -> np.ndarray:
        from scipy.linalg.lapack import dtrtri

        inv, info = dtrtri(L, lower=1)
        if info != 0:
            raise ConvergenceError("banded Cholesky: a singular diagonal block", diagnostics={"dtrtri_info": int(info)})
        return np.asfortranarray(inv)

    def _block(self, i0: int, i1: int, j0: int, j1: int) -> np.ndarray:
        """Dense block L[i0:i1, j0:j1] of the factor (Fortran order)."""
        d = np.arange(i0, i1)[:, None] - np.arange(j0, j1)[None, :]
        cols = np.broadcast_to(np.arange(j0, j1)[None, :], d.shape)
        inside = (d >= 0) & (d <= self.bandwidth)
        out = np.zeros(d.shape, order="F")
        out[inside] = self.cb[d[inside], cols[inside]]
        return out

    def solve(self, B: np.ndarray) -> np.ndarray:
        """A⁻¹ B for a vector or a dense matrix B."""
        import scipy.linalg as la

        B = np.asarray(B, dtype=float)
        if B.ndim == 1:
            x = la.cho_solve_banded((self.cb, True), B[self.perm], check_finite=False)
            out = np.empty_like(x)
            out[self.perm] = x
            return out
        out = np.empty(B.shape)
        out[self.perm] = self.permuted_solve(B[self.perm])
        return out

    def permuted_solve(self, Bp: np.ndarray) -> np.ndarray:
        """(P A Pᵀ)⁻¹ Bp for right-hand sides already in the banded ordering (rows ``perm``).

        Products like Cᵀ A⁻¹ C equal (C[perm])ᵀ · permuted_solve(C[perm]), without the two
        row gathers of :meth:`solve`.
        """
        Bp = np.asarray(Bp, dtype=float)
        out = np.empty(Bp.shape, order="F")
        for j in range(0, Bp.shape[1], self.CHUNK):
            cols = slice(j, j + self.CHUNK)
            self._solve_blocked(Bp[:, cols], out[:, cols])
        return out

    def _solve_blocked(self, B: np.ndarray, out: np.ndarray) -> None:
        """out = (P A Pᵀ)⁻¹ B, written block by block (B and out: n × m)."""
        from scipy.linalg.blas import dgemm, dtrmm

        Y = [np.asfortranarray(B[s:e]) for s, e in zip(self._starts, self._ends)]
        last = len(Y) - 1

        def minus_sub(i: int, X: np.ndarray, target: np.ndarray, trans: int) -> np.ndarray:
            # a full-width sub-diagonal block is upper triangular (its band ends on the
            # diagonal): dtrmm does half the work of dgemm; the short last block takes dgemm
            U = self._sub[i]
            if U.shape[0] == U.shape[1]:
                target -= dtrmm(1.0, U, X, lower=0, trans_a=trans)
                return target
            return dgemm(-1.0, U, X, 1.0, target, trans_a=trans, overwrite_c=1)

        for i in range(last + 1):  # L Y = B
            if i:
                Y[i] = minus_sub(i - 1, Y[i - 1], Y[i], 0)
            Y[i] = dtrmm(1.0, self._diag_inv[i], Y[i], lower=1, overwrite_b=1)
        for i in range(last, -1, -1):  # Lᵀ X = Y
            if i < last:
                Y[i] = minus_sub(i, Y[i + 1], Y[i], 1)
            Y[i] = dtrmm(1.0, self._diag_inv[i], Y[i], lower=1, trans_a=1, overwrite_b=1)
            out[self._starts[i]:self._ends[i]] = Y[i]
