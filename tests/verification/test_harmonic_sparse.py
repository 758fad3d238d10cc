"""The monolithic sparse route to K*(s) (large meshes) against the modal and the direct routes.

On a small corner mesh all three are available: the sparse route (one LU of the reduced pad
bordered by the film's rows per s, rows and columns equilibrated) must equal the modal route
and the direct n_top-solve route to round-off, from 1e-3 to 1e5 rad/s (docs/theory.md,
"Error estimates", sparse direct impedance).
"""
from __future__ import annotations

import numpy as np
import pytest

import porolube.coupled.harmonic as harmonic
from porolube.coupled.models import model_for
from porolube.io.case import apply_overrides, reference_case


@pytest.fixture(scope="module")
def systems():
    case = apply_overrides(reference_case("flexible_porous_k1e-15"), ["numerics.nx=20", "numerics.ny=6"])
    model = model_for(case)
    steady = model.steady()
    modal = model.linearise(steady)
    assert not modal.sparse
    return model, steady, modal


def test_sparse_route_equals_the_modal_and_direct_routes(systems, monkeypatch):
    model, steady, modal = systems
    omega = np.array([1e-3, 1e-1, 1.0, 10.0, 1e3, 1e5])
    k_modal = modal.impedance(1j * omega)
    monkeypatch.setattr(harmonic, "SPARSE_ABOVE_VERTICES", 0)
    sparse = model.linearise(steady)
    assert sparse.sparse
    k_sparse = sparse.impedance(1j * omega)
    assert np.max(np.abs(k_sparse / k_modal - 1)) < 1e-9
    # the direct route: the pad's n_top interface solves, then the dense film system
    pad = sparse.pad
    ones = np.ones(sparse.R_h.shape[1])
    for w, k in zip(omega, k_sparse):
        s = 1j * w
        iface = pad.interface_direct(s)
        A = (sparse.R_P - (sparse.R_h + s * sparse.R_hdot) @ iface.displacement[:, 1:-1]
             - sparse.R_L @ iface.flux[:, 1:-1])
        direct = sparse.v @ np.linalg.solve(A, sparse.R_h @ ones + s * (sparse.R_hdot @ ones))
        assert abs(k / direct - 1) < 1e-9
