"""Flexible reference pads against the reference study's qualitative findings (docs/theory.md, "Findings of the reference study").

Source: Smyth & Green, ASME J. Tribol. 140 (2018) 041703, as restated in docs/theory.md, "Findings of the reference study".
"""
from __future__ import annotations

import pytest

from porolube.coupled.creep import creep
from porolube.coupled.flexible import flexible_bearing, rigid_counterpart
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.coupled.flexible_creep import flexible_creep
from porolube.coupled.steady import solve_steady
from porolube.pad.poroviscoelastic import PadMaterial
from porolube.rheology.fitting import fit_chain

L, H, TILT, MU, U, W = 25e-3, 6.25e-3, 40e-6 - 40e-6 / 2.2, 0.1, 0.02, 600.0


def bearing(k):
    return flexible_bearing(length=L, pad_height=H, tilt=TILT, viscosity=MU, speed=U,
                            material=PadMaterial.reference(k), nx=20, ny=6)


@pytest.fixture(scope="module")
def nonporous():
    b = bearing(0.0)
    s = solve_flexible_steady(b, W)
    return b, s, flexible_creep(b, s, 0.02 * W, time_tol=1e-3)


def test_nonporous_film_is_about_half_the_rigid_film(nonporous):
    b, s, _ = nonporous
    rigid = solve_steady(rigid_counterpart(b), W)
    assert s.h_o / rigid.h_o == pytest.approx(0.5, abs=0.05)


def test_flexible_pad_is_much_more_compliant_than_the_rigid_pad(nonporous):
    b, s, c = nonporous
    rb = rigid_counterpart(b)
    rc = creep(rb, solve_steady(rb, W), 0.02 * W)
    assert c.success and rc.success
    assert c.C[-1] > 2.0 * rc.C[-1]  # 2.5 × on this mesh


def test_nonporous_fit_has_time_constants_of_the_prony_times(nonporous):
    _, _, c = nonporous
    fit = fit_chain(c.t, c.C, "auto")
    assert fit.success and fit.n_elements >= 2
    assert min(e.alpha for e in fit.chain) < 1.0
    # the element carrying the most compliance relaxes on the Prony time scale (0.24–7.7 s)
    main = max(fit.chain, key=lambda e: 1.0 / e.K_f)
    assert 0.1 < main.nu < 100.0, main.nu


def test_more_permeability_lowers_the_flexible_film():
    h = [solve_flexible_steady(bearing(k), W).h_o for k in (1e-16, 1e-15, 1e-14)]
    assert h[0] > h[1] > h[2]
