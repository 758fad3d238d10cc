"""The creep test of a finite flexible pad (docs/finite-width.md, "Creep test"; docs/validation.md, "Finite-width flexible pad").

* the 3-D pad's modal step is its direct step: the interface operator of a step, and the state after
  it, from the modal reduction equal the sparse step's to round-off (drained pad, BDF2);
* the creep settles on the steady branch: C(∞) equals the secant (h_o(W + ΔW) − h_o(W))/ΔW of the
  relaxed steady states, to the settle tolerance, porous and nonporous;
* every step carries the load W + ΔW to round-off, and h_o moves monotonically;
* a tenfold tighter time tolerance moves C(t) by a small fraction of itself (the step control works);
* the direct impedance K*(s) of the linearised film over the pad in the s-domain starts at the
  static stiffness K (s → 0), porous and nonporous, and the creep at a small step is the inverse
  Laplace transform of 1/(s K*(s)) (two independent routes: time steps against the frequency domain).
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.coupled.flexible_width import (finite_flexible_bearing, flexible_width_linear, flexible_width_linearise,
                                             solve_flexible_width_steady)
from porolube.coupled.harmonic import inverted_compliance
from porolube.coupled.flexible_width_creep import flexible_width_creep
from porolube.pad.poroviscoelastic3d import PoroviscoelasticPad3D
from porolube.pad.records import PadMaterial

L, H, U = 0.025, 6.25e-3, 0.02
TILT = 40e-6 * (1 - 1 / 2.2)
W, DW = 15.0, 0.3


def bearing(k=1e-15, nx=8, nz=4, ny=2):
    return finite_flexible_bearing(length=L, width=L, tilt=TILT, speed=U, material=PadMaterial.reference(k),
                                   pad_height=H, nx=nx, nz=nz, ny=ny)


@pytest.fixture(scope="module")
def porous():
    b = bearing()
    s = solve_flexible_width_steady(b, W)
    return b, s, flexible_width_creep(b, s, DW, t_start=1e-6, t_end=1e6, time_tol=1e-3)


def test_the_modal_step_is_the_direct_step():
    b = bearing(nx=6, nz=3, ny=2)
    material = PadMaterial.reference(1e-15)
    pads = {m: PoroviscoelasticPad3D(b.mesh, H, material, ny=2, step_method=m) for m in ("modal", "direct")}
    P = np.linspace(1.0, 2.0, pads["modal"].n_top) * 1e5
    ops, states = {}, {}
    for m, pad in pads.items():
        s0 = pad.steady_state(P)[0]
        s1 = pad.step(s0, 1e-3, 1.1 * P)[0]
        ops[m] = pad.interface_operator(s1, 2e-3, previous=s0)  # a BDF2 step
        states[m] = pad.step(s1, 2e-3, 1.2 * P, previous=s0)[0]
    A, B = ops["modal"], ops["direct"]
    assert np.max(np.abs(A.matrix - B.matrix)) < 1e-9 * np.max(np.abs(B.matrix))
    assert np.max(np.abs(A.offset - B.offset)) < 1e-9 * np.max(np.abs(B.offset))
    assert np.max(np.abs(states["modal"].u - states["direct"].u)) < 1e-9 * np.max(np.abs(states["direct"].u))


def test_the_creep_settles_on_the_steady_branch(porous):
    b, s, c = porous
    assert c.success and c.settled
    secant = abs(solve_flexible_width_steady(b, W + DW).h_o - s.h_o) / DW
    assert c.C[-1] == pytest.approx(secant, rel=1e-5)
    assert np.max(np.abs(c.load_imbalance)) < 1e-12
    # a heavier load: h_o falls, never back up beyond the scatter of time_tol = 1e-3 (4e-6 of D measured)
    assert np.all(np.diff(c.h_o) <= 2e-5 * c.D[-1])
    assert c.to_dict()["final_compliance_m_per_N"] == c.C[-1] and c.to_dict()["delta_W_N"] == DW


def test_a_nonporous_pad_creeps_with_its_skeleton_alone():
    b = bearing(k=0.0)
    assert b.pad.step_method == "scaled"
    s = solve_flexible_width_steady(b, W)
    c = flexible_width_creep(b, s, DW, t_start=1e-6, t_end=1e6, time_tol=1e-3)
    assert c.success
    secant = abs(solve_flexible_width_steady(b, W + DW).h_o - s.h_o) / DW
    assert c.C[-1] == pytest.approx(secant, rel=1e-5)
    # the massless slider on its squeeze film starts from rest; the compliance overshoots its settled
    # value a little (0.6 % here) before it settles, as the plane pads' do
    assert c.C[1] < 1e-3 * c.C[-1] and np.max(c.C) < 1.02 * c.C[-1]


def test_a_tighter_time_tolerance_moves_the_curve_little(porous):
    b, s, c = porous
    fine = flexible_width_creep(b, s, DW, t_start=1e-6, t_end=1e6, time_tol=1e-4)
    t = np.logspace(-4, 3, 15)
    ours, theirs = np.interp(t, c.t, c.C), np.interp(t, fine.t, fine.C)
    assert np.max(np.abs(ours / theirs - 1.0)) < 5e-3
    assert fine.steps > c.steps


@pytest.mark.parametrize("k", [1e-15, 0.0])
def test_the_direct_impedance_starts_at_the_static_stiffness(k):
    b = bearing(k)
    s = solve_flexible_width_steady(b, W)
    system = flexible_width_linearise(b, s)
    K = system.impedance(np.array([1e-9j, 1e-3j, 1.0j, 1e3j]))
    assert K[0].real == pytest.approx(flexible_width_linear(b, s).stiffness, rel=1e-10)
    # it dissipates at every frequency, and the unrelaxed skeleton is stiffer (the storage may dip by a
    # few 1e-6 first: the squeeze film over the compliant pad, measured at k = 0)
    assert np.all(K.imag > 0) and K[-1].real > K[-2].real > K[0].real


@pytest.mark.slow
def test_the_creep_is_the_inverse_laplace_transform_of_the_impedance():
    b = bearing()
    s = solve_flexible_width_steady(b, W)
    small = DW / 10  # 0.2 % of W: the film's nonlinearity ~1e-3 of C (it is ~1 % at the default 2 %)
    c = flexible_width_creep(b, s, small, t_start=1e-6, t_end=1e6, time_tol=1e-6)
    late = np.flatnonzero(c.t > 1e-5)
    late = late[np.linspace(0, late.size - 1, 12).round().astype(int)]
    inverted = inverted_compliance(flexible_width_linearise(b, s).impedance, c.t[late])
    # measured 1.3e-3 at most over 1e-5 ... 6e3 s (the first steps of the BDF start are less accurate)
    assert np.max(np.abs(c.C[late] / inverted - 1.0)) < 3e-3
