"""Terzaghi's 1-D consolidation in the 2-D pad code (docs/theory.md, "Closed-form checks"; docs/validation.md, "Pad").

A 1 × 40 column (roller walls, sealed walls and bottom, glued bottom, free-draining
loaded top, p = 0 there) under a step load P0.  Reference: the classical series

    p(z, t) = P0 Σ (2/M_m) sin(M_m z/H) e^(−M_m² T),   M_m = π(2m + 1)/2,
    s(t)    = (P0 H / M) [1 − Σ (2/M_m²) e^(−M_m² T)],   T = c_v t / H²,  c_v = (k/μ) M,

with M = K + 4G/3 the drained constrained modulus and z the depth below the top.
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import (
    PadBoundaryConditions,
    PadMaterial,
    PoroviscoelasticPad,
    geometric_steps,
)

H, P0 = 1.0, 1.0e3
MATERIAL = PadMaterial(1.0e6, 0.3, permeability=1e-12, viscosity=1.0)
COLUMN = PadBoundaryConditions(left="roller", right="roller", bottom="glued",
                               left_drained=False, right_drained=False, top_pore_pressure="zero")
MODES = np.pi * (2 * np.arange(600) + 1) / 2


def _terzaghi(T, depth, M):
    decay = np.exp(-MODES**2 * T)
    p = P0 * np.sum((2 / MODES * decay)[:, None] * np.sin(np.outer(MODES, depth) / H), axis=0)
    s = P0 * H / M * (1 - np.sum(2 / MODES**2 * decay))
    return p, s


@pytest.fixture(scope="module")
def column():
    return PoroviscoelasticPad(pad_mesh(1e-3, H, 1, 40, first_dy=1e-3 * H), MATERIAL, COLUMN)


def _run(pad, per_block):
    G, K = MATERIAL.shear_modulus, MATERIAL.bulk_modulus
    M = K + 4 * G / 3
    tc = H**2 / (MATERIAL.mobility * M)
    depth = -pad.ops.basis_p.doflocs[1]
    # log-time runs of equal steps from T = 1e-7 (first-order backward Euler forgets its start)
    dts = geometric_steps(1e-7 * tc, 10.0 * tc, per_block)
    state = pad.initial_state()
    load = np.full(pad.n_top, P0)
    err_u, err_p = [], []
    for dt in dts:
        state, resp = pad.step(state, dt, load)
        T = state.t / tc
        if T >= 1e-4 * (1 - 1e-9):
            p_ref, s_ref = _terzaghi(T, depth, M)
            err_u.append(np.max(np.abs(resp.displacement + s_ref)) / s_ref)
            err_p.append(np.max(np.abs(state.p - p_ref)) / P0)
    return np.max(err_u), np.max(err_p), state, M


def test_terzaghi_within_one_percent(column):
    """Settlement (relative to the exact one at that time) and pore pressure (relative to P0)
    within 1 % at every step with 1e-4 ≤ T ≤ 10."""
    f0 = column.counters.factorizations
    err_u, err_p, state, M = _run(column, per_block=20)
    assert err_u < 0.01
    assert err_p < 0.01
    # drained at the end: p → 0, settlement → P0 H / M
    assert np.max(np.abs(state.p)) < 1e-6 * P0
    assert abs(-state.u[column.ops.top_uy].mean() * M / (P0 * H) - 1) < 1e-6
    # one factorisation per run of equal steps, not per step
    assert column.counters.factorizations - f0 <= 30


def test_terzaghi_first_order_in_time(column):
    """Backward Euler: halving every step halves the worst error (slope 1 ± 0.25)."""
    coarse = _run(column, per_block=10)
    fine = _run(column, per_block=20)
    order_u = np.log2(coarse[0] / fine[0])
    order_p = np.log2(coarse[1] / fine[1])
    assert 0.75 < order_u < 1.25
    assert 0.75 < order_p < 1.25


@pytest.fixture(scope="module")
def fine_column():
    # 1 × 160 cells: the spatial error is below the BDF time error for T ≥ 1e-2
    return PoroviscoelasticPad(pad_mesh(1e-3, H, 1, 160, first_dy=1e-3 * H), MATERIAL, COLUMN)


def _settlement_error(pad, per_block, order, T_min=1e-2):
    G, K = MATERIAL.shear_modulus, MATERIAL.bulk_modulus
    M = K + 4 * G / 3
    tc = H**2 / (MATERIAL.mobility * M)
    depth = -pad.ops.basis_p.doflocs[1]
    res = pad.run(pad.initial_state(), geometric_steps(1e-7 * tc, 10.0 * tc, per_block), np.full(pad.n_top, P0),
                  order=order)
    err = []
    for t, d in zip(res.times[1:], res.displacement[1:]):
        if t / tc >= T_min * (1 - 1e-9):
            s_ref = _terzaghi(t / tc, depth, M)[1]
            err.append(np.max(np.abs(d + s_ref)) / s_ref)
    return np.max(err)


@pytest.mark.parametrize("order", [2, 3])
def test_terzaghi_bdf_orders(fine_column, order):
    """Variable-step BDF2 and BDF3 for the pore flow (runs of equal steps doubling per run, so
    each run starts with a step ratio of 2): halving every step divides the worst settlement
    error for T ≥ 1e-2 by 2^order (measured slopes 1.91, 1.92 and 2.89, 3.15; asserted ± 0.35)."""
    e = [_settlement_error(fine_column, per_block, order) for per_block in (5, 10, 20)]
    slopes = np.log2(np.array(e[:-1]) / np.array(e[1:]))
    assert np.all(np.abs(slopes - order) < 0.35), (e, slopes)
    assert e[-1] < (3e-4 if order == 2 else 3e-5)  # measured 1.85e-4, 1.25e-5
