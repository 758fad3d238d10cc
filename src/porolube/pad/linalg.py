"""Dense and banded linear-algebra helpers shared by the pad models.

References
----------
LAPACK Users' Guide §2.3 (band storage); docs/performance.md, "Pad".
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

from porolube.errors import ConvergenceError

#: Right-hand sides per SuperLU triangular solve.  Measured on the flexible reference pad
#: (80 × 24, 17 160 unknowns, nnz(L + U) = 2.6e6) on the 2-core machine, quiet: 13 ms per
#: column one at a time, 8.2 in pairs, 6.9 in blocks of 4, 7.2 in blocks of 8; an earlier
#: measurement on the instantaneous skeleton gave 3.5–13 ms per column for blocks of 6 up
#: to one 1 896-column call (SuperLU's dgstrs sweeps every right-hand side per supernode).
SOLVE_BLOCK = 4


#: SuperLU settings for the pad matrices, whose sparsity is symmetric: a minimum-degree
#: ordering of A + Aᵀ with the diagonal pivots preferred halves the fill of the default
#: COLAMD/partial-pivoting factors (2.6 M against 5.7 M nonzeros at 80 × 24), and with it
#: the cost of the factorisation and of every solve (docs/performance.md, "Pad").  A pivot
#: is taken off the diagonal only when the diagonal is below 1e-3 of its column's largest
#: entry, so the saddle-point (k = 0) matrices still factorise stably.
SYMMETRIC_LU = dict(permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=1e-3, options=dict(SymmetricMode=True))
#: largest forward error of the factorisation check (solution of all ones) before the
#: factorisation is redone with SuperLU's default ordering and partial pivoting
LU_CHECK_TOL = 1e-8


def symmetric_superlu(S_red: sp.csc_matrix) -> object:
    """SuperLU of a reduced pad matrix: symmetric ordering, checked; COLAMD as the fallback.

    The check solves S x = S·1 and compares x with 1 (one product and one solve, cheap next
    to the factorisation): a near-diagonal pivot sequence that lost accuracy is caught here
    and the matrix is factorised again with the default, more robust pivoting.
    """
    ones = np.ones(S_red.shape[0])
    try:
        lu = splu(S_red, **SYMMETRIC_LU)
        if np.max(np.abs(lu.solve(S_red @ ones) - ones)) <= LU_CHECK_TOL:
            return lu
    except RuntimeError:
        pass  # singular with diagonal pivoting: the default pivoting decides below
    return splu(S_red)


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
    perm : ndarray of int, optional — the banded ordering: row/column ``perm[i]`` of A is row i
        of the factor (default: A's own ordering)
    block : int, optional — block size of the blocked solves, at least the bandwidth (the default)

    Raises
    ------
    ConvergenceError — A is not positive definite (to working precision)
    """

    #: right-hand sides per blocked sweep (bounds the work arrays to ~n × 512 doubles)
    CHUNK = 512

    def __init__(self, A: sp.spmatrix, perm: np.ndarray | None = None, block: int | None = None):
        import scipy.linalg as la

        self.perm = np.arange(A.shape[0]) if perm is None else np.asarray(perm)
        Ap = sp.csr_matrix(A)[self.perm][:, self.perm]
        ab = banded_lower(Ap)
        try:
            self.cb = la.cholesky_banded(ab, lower=True, check_finite=False)
        except la.LinAlgError as exc:
            raise ConvergenceError("banded Cholesky: the matrix is not positive definite",
                                   diagnostics={"n": int(A.shape[0]), "error": str(exc)}) from exc
        self.n, self.bandwidth = A.shape[0], ab.shape[0] - 1
        # blocks of the band's own width make the sub-diagonal blocks upper triangular (half
        # the work in dtrmm); a narrow band takes wider blocks, to keep the BLAS calls big
        nb = max(self.bandwidth, block or 1, 1)
        self._triangular_sub = nb == self.bandwidth
        self._starts = list(range(0, self.n, nb))
        ends = [min(s + nb, self.n) for s in self._starts]
        # the diagonal blocks are kept inverted: a triangular multiply runs ≈ 4× faster than a
        # triangular solve at this size (0.67 against 2.71 ms for 197 × 197 by 512 here), and
        # the inverse of a Cholesky block is as accurate (checked against SuperLU to 5e-15)
        self._ends = ends
        self._diag_inv, self._sub = [], []
        for i, (s, e) in enumerate(zip(self._starts, ends)):
            below = ends[i + 1] - e if i + 1 < len(ends) else 0
            diag, sub = self._panel(s, e, below)
            self._diag_inv.append(self._inverse(diag))
            if below:
                self._sub.append(sub)

    @staticmethod
    def _inverse(L: np.ndarray) -> np.ndarray:
        from scipy.linalg.lapack import dtrtri

        inv, info = dtrtri(L, lower=1)
        if info != 0:
            raise ConvergenceError("banded Cholesky: a singular diagonal block", diagnostics={"dtrtri_info": int(info)})
        return np.asfortranarray(inv)

    def _panel(self, j0: int, j1: int, below: int) -> tuple[np.ndarray, np.ndarray]:
        """The dense blocks L[j0:j1, j0:j1] and L[j1:j1 + below, j0:j1] of the factor (Fortran order).

        Column j of the band storage is L[j:j + w + 1, j] (w the bandwidth): written through a
        strided view whose step runs one row down and one column right, it lands on the
        diagonals of the dense panel in one copy.
        """
        cols, w = j1 - j0, self.bandwidth
        rows = cols + max(below, w + 1)
        panel = np.zeros((rows, cols), order="F")
        step = panel.itemsize
        diag_view = np.lib.stride_tricks.as_strided(panel, shape=(w + 1, cols), strides=(step, step * (rows + 1)))
        diag_view[:] = self.cb[:, j0:j1]
        # band entries past the matrix's last row are padding: keep them out of the blocks
        panel[self.n - j0:] = 0.0
        return np.asfortranarray(panel[:cols]), np.asfortranarray(panel[cols:cols + below])

    @property
    def nbytes(self) -> int:
        """Memory held by the band and its dense blocks (bytes)."""
        return int(self.cb.nbytes + sum(a.nbytes for a in self._diag_inv) + sum(a.nbytes for a in self._sub))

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

        No row gathers (unlike :meth:`solve`); for a product Sᵀ A⁻¹ S with a sparse S,
        :meth:`congruence` is faster and never stores A⁻¹ S.
        """
        return self.half_solve(self.half_solve(Bp), transpose=True)

    def congruence(self, S: sp.spmatrix) -> np.ndarray:
        """Sᵀ A⁻¹ S (dense, symmetric, m × m) for a sparse S (n × m) in A's own ordering.

        A⁻¹ S is never stored whole.  The columns of S are sorted by their first non-zero row
        in the banded ordering and taken in chunks.  L⁻¹ S is zero above a chunk's first block
        f, so its forward sweep starts there; and since the result is symmetric, the chunk
        needs only the rows of columns at or after its own (their supports lie at or after f),
        so its backward sweep stops at f too.  Each block of the backward sweep is final once
        computed and is multiplied straight away by the dense pieces of Sᵀ that fall in it (on a
        mesh, a few columns of S per block).  The rest of the result is its transpose.
        Everything runs on dense BLAS kernels on Fortran-ordered blocks.
        """
        from scipy.linalg.blas import dgemm, dtrmm

        Sp = sp.csr_matrix(S)[self.perm].tocsc()
        m = Sp.shape[1]
        # first and last non-zero row of each column (empty columns sort last and stay zero)
        nnz = np.diff(Sp.indptr)
        has = nnz > 0
        first, lastrow = np.full(m, self.n), np.full(m, -1)
        first[has] = np.minimum.reduceat(Sp.indices, Sp.indptr[:-1][has])
        lastrow[has] = np.maximum.reduceat(Sp.indices, Sp.indptr[:-1][has])
        order = np.argsort(first, kind="stable")
        Ss = Sp[:, order].tocsr()
        first, lastrow = first[order], lastrow[order]
        starts, ends, last = self._starts, self._ends, len(self._starts) - 1
        nb = ends[0] - starts[0]
        # per block: the (sorted) columns of S with entries in it, and Sᵀ on them, as its
        # transpose in Fortran order (nb × k): a trailing column range is then contiguous
        pieces = []
        for s, e in zip(starts, ends):
            Si = Ss[s:e].tocsc()
            cols = np.flatnonzero(np.diff(Si.indptr))
            pieces.append((cols, Si[:, cols].toarray(order="F")))
        out = np.zeros((m, m))
        n_used = int(has.sum())
        for c0 in range(0, n_used, self.CHUNK):
            c1 = min(c0 + self.CHUNK, n_used)
            f = int(first[c0]) // nb
            g = min(int(lastrow[c0:c1].max()) // nb, last)  # the chunk's last block with entries
            Bc = Ss[:, c0:c1]
            Y: list = [None] * (last + 1)
            for i in range(f, last + 1):  # L Y = S from the chunk's first block
                if i > g:  # S is zero here: Y_i = −D_i⁻¹ U Y_{i−1}, no gather
                    Yi = self._neg_sub(i - 1, Y[i - 1], 0)
                else:
                    Yi = Bc[starts[i]:ends[i]].toarray(order="F")
                    if i > f:
                        Yi = self._minus_sub(i - 1, Y[i - 1], Yi, 0)
                Y[i] = dtrmm(1.0, self._diag_inv[i], Yi, lower=1, overwrite_b=1)
            oc = np.zeros((m - c0, c1 - c0))  # rows c0 … m of this chunk's columns
            for i in range(last, f - 1, -1):  # Lᵀ X = Y down to block f, and Sᵀ X block by block
                if i < last:
                    Y[i] = self._minus_sub(i, Y[i + 1], Y[i], 1)
                    Y[i + 1] = None
                Y[i] = dtrmm(1.0, self._diag_inv[i], Y[i], lower=1, trans_a=1, overwrite_b=1)
                cols, Dt = pieces[i]
                k = int(np.searchsorted(cols, c0))
                if k < cols.size:  # dgemm: numpy's @ on a C by Fortran pair ran 5–10× slower here
                    oc[cols[k:] - c0] += dgemm(1.0, Dt[:, k:], Y[i], trans_a=1)
            out[c0:, c0:c1] = oc
            out[c0:c1, c1:] = oc[c1 - c0:].T  # the symmetric half
        back = np.empty_like(out)
        back[np.ix_(order, order)] = out
        return back

    def _minus_sub(self, i: int, X: np.ndarray, target: np.ndarray, trans: int) -> np.ndarray:
        """target − U X (trans 0) or target − Uᵀ X (trans 1), U the i-th sub-diagonal block.

        A full-width sub-diagonal block is upper triangular (its band ends on the diagonal):
        dtrmm does half the work of dgemm; the short last block takes dgemm.
        """
        from scipy.linalg.blas import dgemm, dtrmm

        U = self._sub[i]
        if self._triangular_sub and U.shape[0] == U.shape[1]:
            target -= dtrmm(1.0, U, X, lower=0, trans_a=trans)
            return target
        return dgemm(-1.0, U, X, 1.0, target, trans_a=trans, overwrite_c=1)

    def _neg_sub(self, i: int, X: np.ndarray, trans: int) -> np.ndarray:
        """−U X (trans 0) or −Uᵀ X (trans 1), U the i-th sub-diagonal block, as a new array."""
        from scipy.linalg.blas import dgemm, dtrmm

        U = self._sub[i]
        if self._triangular_sub and U.shape[0] == U.shape[1]:
            return dtrmm(-1.0, U, X, lower=0, trans_a=trans)
        return dgemm(-1.0, U, X, trans_a=trans)

    def half_solve(self, Bp: np.ndarray, transpose: bool = False) -> np.ndarray:
        """L⁻¹ Bp (or L⁻ᵀ Bp) for the factor P A Pᵀ = L Lᵀ, right-hand sides in the banded ordering.

        Blockwise on BLAS-3 (the class docstring); a vector or a dense matrix.
        """
        from scipy.linalg.blas import dtrmm

        Bp = np.asarray(Bp, dtype=float)
        B2 = Bp.reshape(Bp.shape[0], -1)
        out = np.empty(B2.shape, order="F")
        last = len(self._starts) - 1
        for j in range(0, B2.shape[1], self.CHUNK):
            cols = slice(j, j + self.CHUNK)
            Y = [np.asfortranarray(B2[s:e, cols]) for s, e in zip(self._starts, self._ends)]
            steps = range(last, -1, -1) if transpose else range(last + 1)
            prev = None
            for i in steps:
                if prev is not None:
                    Y[i] = self._minus_sub(i if transpose else i - 1, Y[prev], Y[i], int(transpose))
                Y[i] = dtrmm(1.0, self._diag_inv[i], Y[i], lower=1, trans_a=int(transpose), overwrite_b=1)
                out[self._starts[i]:self._ends[i], cols] = Y[i]
                prev = i
        return out.reshape(Bp.shape)
