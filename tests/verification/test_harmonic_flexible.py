"""Verification of the frequency-domain pad and the flexible-pad impedance (issue 6).

Pad (pad/harmonic.py), coarse mesh 16 × 5:

* complex Prony moduli at s = iω equal ``PronySeries.complex_shear_fraction`` (1e-14);
* limits: s → 0 gives the time-domain pad's steady operator, s → ∞ its instantaneous
  operator (the flux over s is the exchanged volume), within 1e-6 at s = 1e-9 and 1e9 1/s,
  with the error falling ∝ s and
  ∝ 1/s (a decade of s gives a factor 10 ± 1.5);
* the fast exact paths (modal, scaled) equal one complex sparse LU per s (1e-12).

Coupled (coupled/harmonic.py), on the same coarse mesh:

* K*(s → 0) equals the static stiffness from two steady solves at W(1 ± 1e-4)
  (central difference, relative 1e-6);
* the inverted compliance L⁻¹[1/(sK*(s))] matches the time-stepped flexible creep
  at ΔW/W = 2e-4 within 1 % at every compared time after 1e-6 s (40 of the creep's own
  times, evenly by index), for k = 0 and k = 1e-14 m²; measured 0.2 %.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from porolube.coupled.flexible import flexible_bearing
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.coupled.flexible_creep import flexible_creep
from porolube.coupled.harmonic import harmonic_impedance, inverted_compliance, linearise_flexible
from porolube.pad.harmonic import FrequencyPad, complex_moduli
from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import PadMaterial, PoroviscoelasticPad
from porolube.pad.prony import PronySeries

L, H, TILT, MU, U, W = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02, 600.0
PADS = [(1e-14, True), (1e-16, True), (0.0, True), (0.0, False)]
PAD_IDS = ["porous_k1e-14", "porous_k1e-16", "nonporous", "dry"]


def _pad(k, saturated, material=None):
    material = material or PadMaterial.reference(k, saturated=saturated)
    return PoroviscoelasticPad(pad_mesh(L, H, 16, 5), material)


def _rel(a, b):
    scale = np.max(np.abs(b))
    return float(np.max(np.abs(a - b)) / scale) if scale > 0 else float(np.max(np.abs(a)))


def test_complex_moduli_match_the_prony_record():
    m = PadMaterial.reference(0.0)
    w = np.logspace(-4, 6, 41)
    shear, bulk = complex_moduli(m, 1j * w)
    assert _rel(shear / m.shear_modulus, m.prony.complex_shear_fraction(w)) <= 1e-14
    assert _rel(bulk / m.bulk_modulus, m.prony.complex_bulk_fraction(w)) <= 1e-14


@pytest.mark.parametrize("k, saturated", PADS, ids=PAD_IDS)
def test_limits_are_the_steady_and_instantaneous_pad(k, saturated):
    pad = _pad(k, saturated)
    fp = FrequencyPad(pad)
    n = pad.n_top
    steady, inst = pad.steady_operator().matrix, pad.instantaneous_operator().matrix
    errs_lo, errs_hi = [], []
    for s_lo, s_hi in ((1e-8j, 1e8j), (1e-9j, 1e9j)):
        lo, hi = fp.interface_direct(s_lo), fp.interface_direct(s_hi)
        errs_lo.append(_rel(lo.displacement, steady[:n]))
        errs_hi.append(_rel(hi.displacement, inst[:n]))
        if pad.drained:
            errs_lo[-1] = max(errs_lo[-1], _rel(lo.flux, steady[n:]))
            errs_hi[-1] = max(errs_hi[-1], _rel(hi.flux / s_hi, inst[n:]))
    assert errs_lo[1] <= 1e-6 and errs_hi[1] <= 1e-6  # k = 1e-16 drains over ~1e3 s: error ≈ 2e-7
    assert 8.5 <= errs_lo[0] / errs_lo[1] <= 11.5 and 8.5 <= errs_hi[0] / errs_hi[1] <= 11.5


@pytest.mark.parametrize("k, saturated", PADS, ids=PAD_IDS)
def test_fast_path_equals_direct_solve(k, saturated):
    fp = FrequencyPad(_pad(k, saturated))
    assert fp.method == ("modal" if k > 0 else "scaled")
    for s in (1e-4j, 1j, 1e3j, 1e6j, -3.0 + 5.0j):
        a, b = fp.interface(s), fp.interface_direct(s)
        assert _rel(a.displacement, b.displacement) <= 1e-12
        assert _rel(a.flux, b.flux) <= 1e-12


def test_unequal_prony_weights_take_the_direct_path():
    ref = PadMaterial.reference(1e-14)
    pr = PronySeries(g=ref.prony.g, k=(0.1, 0.1, 0.1, 0.1), tau=ref.prony.tau)
    fp = FrequencyPad(_pad(1e-14, True, dataclasses.replace(ref, prony=pr)))
    assert fp.method == "direct"
    a = fp.interface(1j)
    assert np.all(np.isfinite(a.displacement)) and fp.factorizations == 1


def _bearing(k):
    return flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U,
                            material=PadMaterial.reference(k), nx=16, ny=5)


@pytest.fixture(scope="module", params=[0.0, 1e-14], ids=["nonporous", "porous_k1e-14"])
def linearised(request):
    b = _bearing(request.param)
    steady = solve_flexible_steady(b, W)
    return b, steady, linearise_flexible(b, steady)


def test_static_limit_is_the_steady_branch_stiffness(linearised):
    b, steady, system = linearised
    e = 1e-4
    up, down = solve_flexible_steady(b, W * (1 + e)), solve_flexible_steady(b, W * (1 - e))
    k_fd = 2 * e * W / (down.h_o - up.h_o)
    k0 = system.impedance(np.array([1e-10j]))[0]
    assert k0.real == pytest.approx(k_fd, rel=1e-6)
    result = harmonic_impedance(system, np.logspace(-4, 6, 21))
    assert result.storage_positive and np.all(result.loss > 0)


def test_inverted_compliance_matches_flexible_creep(linearised):
    b, steady, system = linearised
    response = flexible_creep(b, steady, 2e-4 * W, t_end=1e4)
    assert response.success
    late = np.flatnonzero(response.t > 1e-6)
    pick = late[np.unique(np.linspace(0, late.size - 1, 40).round().astype(int))]
    C = inverted_compliance(system.impedance, response.t[pick])
    err = np.max(np.abs(response.C[pick] / C - 1.0))
    assert err <= 1e-2
    assert err <= 4e-3  # measured 2.2e-3 (k = 0), 1.8e-3 (k = 1e-14) over all sampled times


def test_film_projection_equals_the_interface_route(linearised):
    """The modal pad projected on the film's Jacobian rows once gives the same K*(s) as
    forming A_u(s), A_f(s) at each s (porous pads; the nonporous pad has no projection)."""
    _, _, system = linearised
    if system.pad.method != "modal":
        assert system._projection is None
        return
    s = np.concatenate([1j * np.logspace(-4, 6, 25), 0.3 + 2j * np.logspace(-2, 3, 4)])
    fast = system.impedance(s)
    plain = dataclasses.replace(system)  # a fresh record: no cached projection
    plain.__dict__["_projection"] = None  # force the interface route
    assert np.max(np.abs(fast - plain.impedance(s)) / np.abs(plain.impedance(s))) < 1e-11


def test_skeleton_frequencies_equal_the_full_product(monkeypatch):
    """From FilmProjection.SKELETON_MIN frequencies on, the modal couplings are interpolated
    from skeleton frequencies (a pivoted QR of the scaled modal weights).  On a 40 × 12 porous
    pad over 201 frequencies: fewer than half are skeleton ones, C(s) is within 1e-13 of
    the full product at every frequency (relative to that frequency's largest entry), and K*
    within 1e-10 of both the full product and the interface route (measured on the 80 × 24
    reference pad: 68 of 201, 4.6e-16 and 8.5e-13)."""
    from porolube.pad.modal import FilmProjection

    b = flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U,
                         material=PadMaterial.reference(1e-14), nx=40, ny=12)
    system = linearise_flexible(b, solve_flexible_steady(b, W))
    projection = system._projection
    s = 1j * np.logspace(-4, 6, 201)
    phi = system.pad.phi(s)
    rows, _ = projection.skeleton(1.0 / (projection.theta[None, :] + (phi / s)[:, None]))
    assert rows is not None and rows.size < s.size // 2
    fast_C, fast_K = projection.couplings(s, phi), system.impedance(s)
    monkeypatch.setattr(FilmProjection, "SKELETON_MIN", 10**9)
    full_C, full_K = projection.couplings(s, phi), system.impedance(s)
    scale = np.abs(full_C).reshape(s.size, -1).max(axis=1)
    assert np.max(np.abs(fast_C - full_C).reshape(s.size, -1).max(axis=1) / scale) < 1e-13
    assert np.max(np.abs(fast_K - full_K) / np.abs(full_K)) < 1e-10
    plain = dataclasses.replace(system)
    plain.__dict__["_projection"] = None  # the interface route: A_u(s), A_f(s) formed at each s
    route = plain.impedance(s)
    assert np.max(np.abs(fast_K - route) / np.abs(route)) < 1e-10


def test_few_frequencies_skip_the_skeleton(linearised):
    """Below SKELETON_MIN frequencies the couplings are the full product itself, bit for bit."""
    _, _, system = linearised
    if system._projection is None:
        return
    projection = system._projection
    s = 1j * np.logspace(-4, 6, projection.SKELETON_MIN - 1)
    phi = system.pad.phi(s)
    lin = projection.weighted(1.0 / (projection.theta[None, :] + (phi / s)[:, None])) - projection._q_r1[:, None]
    inv_phi = (1.0 / phi)[:, None, None]
    expected = ((projection.a1[None] + s[:, None, None] * projection.a23[None]) * inv_phi - projection.a4[None]
                - (lin[0] * inv_phi + (s[:, None, None] * inv_phi) * lin[1] + lin[2]))
    assert np.array_equal(projection.couplings(s, phi), expected)
