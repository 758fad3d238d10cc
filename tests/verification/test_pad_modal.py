"""The pad's modal path (porolube.pad.modal) against its direct sparse-LU path.

For a drained pad with equal shear and bulk Prony weights the modal reduction solves the
same discrete equations as the direct path, so the two must agree to round-off for every
step size — this is the check that the elimination, the eigendecomposition and the
hereditary-force shortcut (K_r⁻¹ f = −v, no solve) are exact.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from porolube.errors import ConvergenceError, UserInputError
from porolube.pad.linalg import BandedCholesky
from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import PadMaterial, PoroviscoelasticPad
from porolube.pad.prony import PronySeries

L, H = 25e-3, 6.25e-3


@pytest.fixture(scope="module")
def mesh():
    return pad_mesh(L, H, 16, 5, first_dx=0.3e-3, first_dy=0.3e-3)


def _pressure(x):
    return 4.0e5 * (x / L) * (1.0 - x / L) * (1.0 + 0.3 * np.sin(7.0 * x / L))


def test_modal_steps_equal_direct_steps(mesh):
    """A log-time sequence of steps, 1e-7 s to 1e3 s, with the pressure changing each step:
    the interface matrix, its offset, and the new u, p agree to ≤ 1e-11 of their size."""
    mat = PadMaterial.reference(1e-15)
    modal = PoroviscoelasticPad(mesh, mat, step_method="modal")
    direct = PoroviscoelasticPad(mesh, mat, operators=modal.ops, step_method="direct")
    P = _pressure(modal.x_top)
    s_m, _ = direct.steady_state(0.97 * P)
    s_d = s_m
    n = modal.n_top
    for k, dt in enumerate(np.geomspace(1e-7, 1e3, 11)):
        Pk = P * (1.0 + 0.01 * k)
        om, od = modal.interface_operator(s_m, dt), direct.interface_operator(s_d, dt)
        for rows in (slice(0, n), slice(n, 2 * n)):
            assert np.max(np.abs(om.matrix[rows] - od.matrix[rows])) <= 1e-11 * np.max(np.abs(od.matrix[rows]))
            assert np.max(np.abs(om.offset[rows] - od.offset[rows])) <= 1e-11 * np.max(np.abs(od.offset[rows]))
        s_m, r_m = modal.step(s_m, dt, Pk)
        s_d, r_d = direct.step(s_d, dt, Pk)
        assert np.max(np.abs(s_m.u - s_d.u)) <= 1e-11 * np.max(np.abs(s_d.u))
        assert np.max(np.abs(s_m.p - s_d.p)) <= 1e-11 * np.max(np.abs(s_d.p))
        assert np.max(np.abs(s_m.history - s_d.history)) <= 1e-11 * np.max(np.abs(s_d.history))
        # the modal step is the affine map it announced
        assert np.max(np.abs(om.displacement(Pk) - r_m.displacement)) <= 1e-12 * np.max(np.abs(r_m.displacement))


def test_dof_map_rebuilds_the_full_solution(mesh):
    """The public DOF map gives back a step's full solution: x = T z + D P with z = Tᵀ-selected
    free values (pressures divided by their scale), and D P the film pressure on the top."""
    pad = PoroviscoelasticPad(mesh, PadMaterial.reference(1e-15))
    dofs = pad.dof_map
    assert dofs.T.shape == (pad.n_u + pad.n_p, dofs.Tt.shape[0]) and dofs.n_u == pad.n_u
    P = _pressure(pad.x_top)
    state, _ = pad.steady_state(P)
    x = np.concatenate([state.u, state.p])
    scale = np.asarray(dofs.T.sum(axis=0)).ravel()  # 1 on u columns, the pressure scale on p ones
    z = (dofs.Tt @ x) / scale**2
    assert np.max(np.abs(dofs.T @ z + dofs.dirichlet_P @ P - x)) <= 1e-12 * np.max(np.abs(x))


def test_modal_steps_make_no_factorisation_per_step_size(mesh):
    pad = PoroviscoelasticPad(mesh, PadMaterial.reference(1e-14), setup_cache=None)  # count its own set-up
    assert pad.step_method == "modal"
    state, _ = pad.steady_state(_pressure(pad.x_top))
    f0 = pad.counters.factorizations
    for dt in np.geomspace(1e-6, 1e2, 9):
        state, _ = pad.step(state, dt, _pressure(pad.x_top))
    assert pad.counters.factorizations == f0 + 1  # the modal set-up only


def test_step_method_choice_and_errors(mesh):
    assert PoroviscoelasticPad(mesh, PadMaterial.reference(0.0)).step_method == "scaled"          # k = 0
    assert PoroviscoelasticPad(mesh, PadMaterial.reference(saturated=False)).step_method == "scaled"  # dry
    mat = PadMaterial.reference(1e-15)
    pr = mat.prony
    unequal = dataclasses.replace(mat, prony=PronySeries(g=pr.g, k=tuple(0.5 * np.asarray(pr.k)), tau=pr.tau))
    assert PoroviscoelasticPad(mesh, unequal).step_method == "direct"
    for bad in (PadMaterial.reference(0.0), unequal):
        with pytest.raises(UserInputError, match="modal"):
            PoroviscoelasticPad(mesh, bad, step_method="modal")
    with pytest.raises(UserInputError, match="step_method"):
        PoroviscoelasticPad(mesh, mat, step_method="fast")
    dry_unequal = dataclasses.replace(unequal, saturated=False)
    assert PoroviscoelasticPad(mesh, dry_unequal).step_method == "direct"
    for bad in (mat, dry_unequal):
        with pytest.raises(UserInputError, match="scaled"):
            PoroviscoelasticPad(mesh, bad, step_method="scaled")


@pytest.mark.parametrize("material", [PadMaterial.reference(0.0), PadMaterial.reference(saturated=False)],
                         ids=["nonporous", "dry"])
def test_scaled_steps_equal_direct_steps(mesh, material):
    """k = 0 and the dry pad: one instantaneous LU, scaled by φ(Δt), gives the direct steps."""
    scaled = PoroviscoelasticPad(mesh, material, setup_cache=None)  # counts its own instantaneous LU
    direct = PoroviscoelasticPad(mesh, material, operators=scaled.ops, step_method="direct")
    assert scaled.step_method == "scaled"
    P = _pressure(scaled.x_top)
    s_s, _ = direct.steady_state(0.97 * P)
    s_d = s_s
    f0 = scaled.counters.factorizations
    for k, dt in enumerate(np.geomspace(1e-7, 1e3, 11)):
        Pk = P * (1.0 + 0.01 * k)
        os_, od = scaled.interface_operator(s_s, dt), direct.interface_operator(s_d, dt)
        assert np.max(np.abs(os_.matrix - od.matrix)) <= 1e-11 * np.max(np.abs(od.matrix))
        assert np.max(np.abs(os_.offset - od.offset)) <= 1e-11 * np.max(np.abs(od.offset))
        s_s, r_s = scaled.step(s_s, dt, Pk)
        s_d, _ = direct.step(s_d, dt, Pk)
        assert np.max(np.abs(s_s.u - s_d.u)) <= 1e-11 * np.max(np.abs(s_d.u))
        assert np.max(np.abs(s_s.p - s_d.p)) <= 1e-11 * np.max(np.abs(s_d.p))
        assert np.max(np.abs(os_.displacement(Pk) - r_s.displacement)) <= 1e-12 * np.max(np.abs(r_s.displacement))
    assert scaled.counters.factorizations == f0 + 1  # the instantaneous LU only


def test_banded_cholesky_solves_like_a_sparse_solver():
    rng = np.random.default_rng(3)
    n = 300
    A = sp.diags([-1.0, -1.0, 4.0, -1.0, -1.0], [-7, -1, 0, 1, 7], shape=(n, n)).tocsr()
    A = A + sp.diags(rng.uniform(0.1, 1.0, n))
    perm = rng.permutation(n)
    B = A[perm][:, perm]          # the banded ordering of B is argsort(perm)
    chol = BandedCholesky(B, np.argsort(perm))
    assert chol.bandwidth == 7
    b = rng.standard_normal(n)
    assert np.max(np.abs(chol.solve(b) - spsolve(B.tocsc(), b))) < 1e-12 * np.max(np.abs(spsolve(B.tocsc(), b)))
    R = rng.standard_normal((n, 1100))  # more than one chunk of right-hand sides
    X = chol.solve(R)
    assert np.max(np.abs(B @ X - R)) < 1e-12 * np.max(np.abs(R))
    with pytest.raises(ConvergenceError, match="positive definite"):
        BandedCholesky(-A, np.arange(n))


@pytest.mark.parametrize("block", [None, 20])
def test_banded_cholesky_congruence_and_half_solves(block):
    """Sᵀ A⁻¹ S from the chunked, symmetric sweeps equals a sparse solver's, for local columns
    (the mesh case), scattered ones and an empty one, over several chunks; L⁻¹ and L⁻ᵀ
    equal LAPACK's banded triangular solves, with blocks of the band's width or wider."""
    from porolube.pad.linalg import band_solve

    rng = np.random.default_rng(5)
    n = 1500
    A = sp.diags([-1.0, -1.0, 4.0, -1.0, -1.0], [-9, -1, 0, 1, 9], shape=(n, n)).tocsr()
    A = A + sp.diags(rng.uniform(0.1, 1.0, n))
    perm = rng.permutation(n)
    B = A[perm][:, perm]
    chol = BandedCholesky(B, np.argsort(perm), block=block)
    starts = rng.integers(0, n - 30, 1100)
    rows = perm[np.concatenate([np.arange(j, j + 30) for j in starts])]  # local in the banded ordering
    local = sp.csc_matrix((rng.standard_normal(rows.size), (rows, np.repeat(np.arange(starts.size), 30))),
                          shape=(n, starts.size))
    S = sp.hstack([local, sp.random(n, 40, density=0.01, random_state=2), sp.csc_matrix((n, 1))]).tocsc()
    ref = (S.T @ spsolve(B.tocsc(), S)).toarray()
    got = chol.congruence(S)
    assert np.max(np.abs(got - ref)) < 1e-12 * np.max(np.abs(ref))
    assert np.all(got[:, -1] == 0.0)
    X = rng.standard_normal((n, 700))
    for transpose in (False, True):
        want = band_solve(chol.cb, X, transpose=transpose)
        assert np.max(np.abs(chol.half_solve(X, transpose) - want)) < 1e-12 * np.max(np.abs(want))
        v = X[:, 0]
        assert np.max(np.abs(chol.half_solve(v, transpose) - want[:, 0])) < 1e-12 * np.max(np.abs(want[:, 0]))


@pytest.mark.parametrize("driver", ["stemr", "stevd"])
def test_eigen_basis_factored_and_formed_agree(driver, monkeypatch):
    """The factored eigenbasis (dsytrd + the tridiagonal's eigenvectors by divide and conquer
    (dstevd, the default) or MRRR (dstemr)) diagonalises A: Wᵀ W = I, A W = W Θ to round-off;
    Wᵀ X without W equals the formed W's, and Θ equals LAPACK's dsyevd's.  MRRR's vectors are
    orthogonal to O(n ε) (measured 2.3e-13 here, 1.1e-12 at the reference pad's n = 1 896),
    divide and conquer's to O(ε)."""
    from porolube.pad.modal import EigenBasis

    monkeypatch.setattr(EigenBasis, "DRIVER", driver)
    rng = np.random.default_rng(7)
    n = 300
    B = rng.standard_normal((n, n))
    A = B @ B.T / n
    basis = EigenBasis(A)
    X = rng.standard_normal((n, 7))
    lazy = basis.wt(X)  # before W is formed
    W = basis.W
    orthogonality = 10 * n * np.finfo(float).eps if driver == "stemr" else 1e-13
    assert np.max(np.abs(W.T @ W - np.eye(n))) < orthogonality
    assert np.max(np.abs(A @ W - W * basis.theta)) < 1e-12 * np.max(np.abs(basis.theta))
    assert np.max(np.abs(lazy - W.T @ X)) < 1e-13 * np.max(np.abs(X)) * n ** 0.5
    assert np.max(np.abs(basis.theta - np.linalg.eigvalsh(A))) < 1e-13 * np.max(basis.theta)
