"""The value-keyed set-up cache (porolube.pad.cache): reuse across cases sharing the pad.

* a hit gives bit-identical results (the same set-up object) and does no set-up work; another
  load or speed on the same pad (a sweep over W, U) hits the operators, the steady
  factorisation and the modal set-up;
* a changed mesh, modulus or boundary condition misses;
* a changed mobility k/μ (a sweep over μ or k) keeps the eigenbasis: the rescaled pieces and a
  step's interface operator equal a fresh set-up's at that mobility to 1e-10, and so does the
  creep on the same steps (to 1e-8);
* the memory bound evicts the least recently used entry; ``clear`` empties it.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from porolube.coupled.flexible import flexible_bearing
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.coupled.flexible_creep import flexible_creep
from porolube.pad.cache import SETUP_CACHE, SetupCache, clear_setup_cache, mesh_key
from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import PadBoundaryConditions, PadMaterial, PoroviscoelasticPad

L, H, TILT, U, W = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.02, 600.0


def _bearing(cache, k=1e-15, mu=0.1, youngs=15e6, nx=16, ny=5, speed=U):
    material = dataclasses.replace(PadMaterial.reference(k), youngs_modulus=youngs, viscosity=mu)
    return flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=mu, speed=speed, material=material,
                            nx=nx, ny=ny, setup_cache=cache)


def _creep(b, load=W):
    s = solve_flexible_steady(b, load)
    return flexible_creep(b, s, 0.02 * load, t_end=1.0, time_tol=1e-2)


def test_a_hit_is_bit_identical_and_does_no_set_up_work():
    cache = SetupCache()
    first = _bearing(cache)
    c1 = _creep(first)
    # operators, the steady factorisation and the modal set-up
    assert c1.pad_factorizations == 1 and cache.info().misses == 3
    second = _bearing(cache)                                         # same pad, new bearing
    c2 = _creep(second)
    assert second.pad.ops is first.pad.ops
    assert second.pad.modal_pieces() is first.pad.modal_pieces()
    assert c2.pad_factorizations == 0 and c2.pad_solves == 0
    assert cache.info().hits == 3 and cache.info().entries == 3
    for name in ("t", "C", "h_o", "mass_imbalance"):
        assert np.array_equal(getattr(c1, name), getattr(c2, name))
    # another load and speed on the same pad (a sweep over W, U): still hits
    _creep(_bearing(cache, speed=0.03), load=500.0)
    assert cache.info().misses == 3


@pytest.mark.parametrize("change", [dict(youngs=16e6), dict(nx=18), dict(ny=6)], ids=["E0", "nx", "ny"])
def test_a_changed_input_misses(change):
    cache = SetupCache()
    base = _bearing(cache)
    base.pad.modal_pieces()
    other = _bearing(cache, **change)
    other.pad.modal_pieces()
    info = cache.info()
    assert info.hits == (1 if "youngs" in change else 0)   # E0 keeps the mesh's operators
    assert other.pad.modal_pieces() is not base.pad.modal_pieces()
    assert other.pad.counters.factorizations == 1


def test_a_changed_boundary_condition_misses():
    cache = SetupCache()
    mesh = pad_mesh(L, H, 12, 4)
    mat = PadMaterial.reference(1e-14)
    a = PoroviscoelasticPad(mesh, mat, setup_cache=cache)
    b = PoroviscoelasticPad(mesh, mat, PadBoundaryConditions(right_drained=False), setup_cache=cache)
    assert a.ops is b.ops                                   # the operators do not depend on them
    assert a.modal_pieces() is not b.modal_pieces()
    assert mesh_key(mesh) == mesh_key(pad_mesh(L, H, 12, 4))  # values, not identity


@pytest.mark.parametrize("k, mu", [(1e-15, 0.05), (4e-15, 0.1), (1e-14, 0.3)])
def test_a_changed_mobility_reuses_the_eigenbasis(k, mu):
    """k or μ change the mobility k/μ only: the cached pieces, rescaled, equal a fresh set-up."""
    cache = SetupCache()
    _bearing(cache).pad.modal_pieces()                      # k = 1e-15, μ = 0.1 first
    hit = _bearing(cache, k=k, mu=mu)
    fresh = _bearing(None, k=k, mu=mu)
    a, b = hit.pad.modal_pieces(), fresh.pad.modal_pieces()
    assert hit.pad.counters.factorizations == 0 and a.basis is _bearing(cache).pad.modal_pieces().basis
    assert np.max(np.abs(a.theta / b.theta - 1)) < 1e-10
    # eigenvectors are defined up to sign: compare sign-free products of the pieces
    for x, y in ((a.r0 * a.r0, b.r0 * b.r0), (a.r1 * a.r0, b.r1 * b.r0), (a.disp1 @ a.r0, b.disp1 @ b.r0),
                 (a.lap1 @ a.r1, b.lap1 @ b.r1), (a.lap0, b.lap0)):
        assert np.max(np.abs(x - y)) <= 1e-10 * np.max(np.abs(y))
    # a step's interface operator from the steady state, through the projected stepper
    sa, sb = solve_flexible_steady(hit, W), solve_flexible_steady(fresh, W)
    oa, _ = hit.pad.creep_stepper(sa.pad_state).prepare(1e-3)
    ob, _ = fresh.pad.creep_stepper(sb.pad_state).prepare(1e-3)
    assert np.max(np.abs(oa.matrix - ob.matrix)) <= 1e-10 * np.max(np.abs(ob.matrix))
    # the creep on the same steps (the adaptive sizes follow a divided difference of tiny early
    # displacements, which round-off moves by ~1e-7), at a Newton tolerance below what it moves
    cb = flexible_creep(fresh, sb, 0.02 * W, t_end=1.0, time_tol=1e-2, newton_tol=1e-13)
    ca = flexible_creep(hit, sa, 0.02 * W, step_sizes=np.diff(cb.t), newton_tol=1e-13)
    assert np.array_equal(ca.t, cb.t)
    assert np.max(np.abs(ca.C[1:] / cb.C[1:] - 1)) < 1e-8  # measured ≤ 1.04e-9


def test_memory_bound_and_clear():
    probe = SetupCache()
    b = _bearing(probe)
    one = b.pad.modal_pieces().nbytes
    assert one > 0 and probe.info().nbytes > one
    operators = probe.info().nbytes - one
    small = SetupCache(max_bytes=operators + int(1.5 * one))
    _bearing(small).pad.modal_pieces()
    _bearing(small, youngs=20e6).pad.modal_pieces()         # a second modal entry: the first goes
    assert small.info().nbytes <= small.max_bytes
    assert small.info().entries == 2                        # operators of the mesh + the newest modal set-up
    _bearing(small).pad.modal_pieces()
    assert small.info().misses == 4                         # the evicted set-up is computed again
    small.clear()
    assert small.info() == dataclasses.replace(small.info(), hits=0, misses=0, entries=0, nbytes=0)
    off = SetupCache(max_bytes=0)
    _bearing(off).pad.modal_pieces()
    assert off.info().entries == 0


def test_the_package_cache_is_the_default_and_can_be_cleared():
    clear_setup_cache()
    b = _bearing(SETUP_CACHE, nx=10, ny=3)
    assert PoroviscoelasticPad(b.pad_mesh, b.pad.material).ops is b.pad.ops
    clear_setup_cache()
    assert SETUP_CACHE.info().entries == 0
