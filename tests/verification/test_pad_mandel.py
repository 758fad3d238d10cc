"""Mandel's problem and the Mandel–Cryer effect (docs/validation.md, "Pad").

A quarter of a 2a × 2b poroelastic specimen squeezed by frictionless rigid plates with total
force 2F: x = 0 and y = −b are symmetry planes (roller, sealed), x = a is free and drained,
y = 0 carries the rigid plate (one vertical displacement, force F on the quarter) and is
sealed.  Incompressible constituents (Skempton B = 1, ν_u = 1/2).  Reference: Y. Abousleiman
et al., Géotechnique 46 (1996) 187, and A. H.-D. Cheng, E. Detournay, Int. J. Numer. Anal.
Meth. Geomech. 12 (1988) 551:

    p(x, t) = (F/a) Σ sin α_n /(α_n − sin α_n cos α_n) (cos(α_n x/a) − cos α_n) e^(−α_n² c t/a²)
    u_y(b, t) = b [−F(1−ν)/(2Ga) + F(1−ν_u)/(Ga) Σ sin α_n cos α_n /(α_n − sin α_n cos α_n) e^(−α_n² c t/a²)]

with tan α_n = α_n (1 − ν)/(ν_u − ν) and c = (k/μ)·2G(1 − ν)/(1 − 2ν).
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import (
    PadBoundaryConditions,
    PadMaterial,
    PoroviscoelasticPad,
    geometric_steps,
)

A = B = 1.0
NU, NU_U = 0.2, 0.5
F = 1.0e4  # N/m on the quarter's plate
MATERIAL = PadMaterial(1.0e6, NU, permeability=1e-12, viscosity=1.0)
BCS = PadBoundaryConditions(left="roller", right="free", bottom="roller", top="rigid_plate",
                            left_drained=False, right_drained=True, top_pore_pressure="sealed")


def _alphas(n=200):
    ratio = (1 - NU) / (NU_U - NU)
    f = lambda x: np.tan(x) - ratio * x
    return np.array([brentq(f, max(k * np.pi, 1e-3), k * np.pi + np.pi / 2 - 1e-12) for k in range(n)])


ALPHA = _alphas()


def _mandel(T, x, G):
    decay = np.exp(-ALPHA**2 * T)
    sc = np.sin(ALPHA) * np.cos(ALPHA)
    den = ALPHA - sc
    p = F / A * np.sum((np.sin(ALPHA) / den * decay)[:, None]
                       * (np.cos(np.outer(ALPHA, x) / A) - np.cos(ALPHA)[:, None]), axis=0)
    uy = B * (-F * (1 - NU) / (2 * G * A) + F * (1 - NU_U) / (G * A) * np.sum(sc / den * decay))
    return p, uy


def test_reference_series_limits():
    """The series starts undrained (p = F/(2a), u_y = −F b (1−ν_u)/(2Ga)) and ends drained."""
    G = MATERIAL.shear_modulus
    p0, u0 = _mandel(0.0, np.array([0.0, 0.5]), G)
    assert np.allclose(p0, F / (2 * A), rtol=2e-3)  # 200 terms of a series discontinuous at x = a
    assert u0 == pytest.approx(-F * B * (1 - NU_U) / (2 * G * A), rel=1e-3)
    assert _mandel(100.0, np.array([0.0]), G)[1] == pytest.approx(-F * B * (1 - NU) / (2 * G * A), rel=1e-12)


def test_mandel_and_cryer_effect():
    """Pore pressure along y = −b within 2 % of F/(2a) and plate displacement within 2 %,
    at every step with 1e-4 ≤ c t/a² ≤ 3; the centre pressure overshoots p0 (Mandel–Cryer)
    and its peak matches the series within 2 %."""
    pad = PoroviscoelasticPad(pad_mesh(A, B, 24, 4, first_dx=1e-3 * A, x_ends="stop"), MATERIAL, BCS)
    G = MATERIAL.shear_modulus
    c = MATERIAL.mobility * 2 * G * (1 - NU) / (1 - 2 * NU)
    tc = A**2 / c
    p0 = F / (2 * A)
    load = np.full(pad.n_top, F / A)  # uniform nodal pressure integrates to the plate force F
    state, jump = pad.instantaneous_jump(pad.initial_state(), load)
    assert np.ptp(jump.displacement) < 1e-15  # one rigid plate
    assert jump.displacement[0] == pytest.approx(_mandel(0.0, np.array([0.0]), G)[1], rel=2e-3)
    locs = pad.ops.basis_p.doflocs
    line = np.flatnonzero(np.abs(locs[1] + B) < 1e-12)
    line = line[np.argsort(locs[0, line])]
    err_p = err_u = 0.0
    centre_fe, centre_ref = [], []
    for dt in geometric_steps(1e-7 * tc, 3.0 * tc, 20):
        state, resp = pad.step(state, dt, load)
        T = state.t / tc
        p_ref, u_ref = _mandel(T, locs[0, line], G)
        centre_fe.append(state.p[line[0]] / p0)
        centre_ref.append(p_ref[0] / p0)
        if T >= 1e-4 * (1 - 1e-9):
            err_p = max(err_p, np.max(np.abs(state.p[line] - p_ref)) / p0)
            err_u = max(err_u, abs(resp.displacement[0] - u_ref) / abs(u_ref))
    assert err_p < 0.02
    assert err_u < 0.02
    peak_fe, peak_ref = max(centre_fe), max(centre_ref)
    assert peak_ref > 1.10  # the effect is there in the reference (ν = 0.2) …
    assert peak_fe > 1.05   # … and in the finite elements
    assert peak_fe == pytest.approx(peak_ref, rel=0.02)
