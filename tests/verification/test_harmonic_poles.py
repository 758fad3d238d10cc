"""Verification of the pole reports and the fitted-vs-direct error table (issue 6 §2–3).

* a classical (α = 1) two-element chain: modes −1/ν_n and the impedance pole
  −(K₁ + K₂)/(K₁ν₁ + K₂ν₂) (closed form), both found by the chain search
  (relative 1e-10) and by AAA on sC(iω) sampled over 1e-4 … 1e6 rad/s (1e-8);
* fractional chains: no singularity on the principal sheet, and Re sC(s) > 0 on
  a grid of the closed right half plane (the passivity argument of poles.py);
* the error table: zero for the model itself, exactly 1 % for K* scaled by 1.01,
  one row per decade.
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.analysis.harmonic import fit_error_table
from porolube.coupled.harmonic import HarmonicResult
from porolube.rheology import Chain, FractionalKelvinVoigt, default_omega
from porolube.rheology.poles import chain_singularities, rational_poles

K1, K2, NU1, NU2 = 2e7, 5e6, 1.0, 30.0
CLASSICAL = Chain([FractionalKelvinVoigt(K1, NU1, 1.0), FractionalKelvinVoigt(K2, NU2, 1.0)])
POLE = -(K1 + K2) / (K1 * NU1 + K2 * NU2)
FRACTIONAL = [
    FractionalKelvinVoigt(2e7, 1e-4, 0.9),
    Chain([FractionalKelvinVoigt(2e7, 1e-4, 0.9), FractionalKelvinVoigt(5e6, 30.0, 0.6)]),
    Chain([FractionalKelvinVoigt(2e7, 1e-4, 0.95), FractionalKelvinVoigt(1e7, 0.1, 0.99),
           FractionalKelvinVoigt(5e6, 30.0, 0.97)]),
]


def test_classical_chain_exact():
    r = chain_singularities(CLASSICAL)
    assert np.allclose(r.modes, [-1.0 / NU2, -1.0 / NU1], rtol=1e-12, atol=0)
    assert r.impedance_poles.size == 1
    assert r.impedance_poles[0] == pytest.approx(POLE, rel=1e-10)
    assert not r.branch_point and r.unstable.size == 0


def test_classical_chain_by_aaa():
    w = default_omega()
    r = rational_poles(w, CLASSICAL.impedance(w))
    assert r.modes.size == 2 and r.impedance_poles.size == 1
    assert np.allclose(np.sort(r.modes.real), [-1.0 / NU1, -1.0 / NU2], rtol=1e-8, atol=0)
    assert np.max(np.abs(r.modes.imag)) <= 1e-8
    assert r.nearest_impedance_pole.real == pytest.approx(POLE, rel=1e-8)
    assert r.approximation_error <= 1e-10 and r.unstable.size == 0


@pytest.mark.parametrize("model", FRACTIONAL)
def test_fractional_chain_has_no_principal_sheet_singularity(model):
    r = chain_singularities(model)
    assert r.branch_point and r.modes.size == 0 and r.impedance_poles.size == 0
    radius = np.logspace(-8, 8, 161)
    angle = np.linspace(-0.5, 0.5, 41) * np.pi
    s = radius[:, None] * np.exp(1j * angle[None, :])
    assert np.all(model.s_compliance(s).real > 0)
    assert np.all(model.storage(default_omega()) > 0)


def _direct(model) -> HarmonicResult:
    w = default_omega()
    return HarmonicResult(True, "", w, model.impedance(w), w.size)


def test_error_table():
    direct = _direct(CLASSICAL)
    rows = fit_error_table(CLASSICAL, direct)
    assert len(rows) == 10 and rows[0].omega_low == pytest.approx(1e-4) and rows[-1].omega_high == pytest.approx(1e6)
    assert max(r.max_relative_error for r in rows) == 0.0

    class Scaled:
        def impedance(self, omega):
            return 1.01 * CLASSICAL.impedance(omega)

    rows = fit_error_table(Scaled(), direct)
    assert np.allclose([r.max_relative_error for r in rows], 0.01, rtol=1e-10)


def _same_approximant(a, b) -> None:
    assert np.array_equal(a.support_points, b.support_points)
    assert np.array_equal(a.weights, b.weights)
    assert np.array_equal(np.sort_complex(a.poles()), np.sort_complex(b.poles()))


@pytest.mark.parametrize("kind", ["chain", "fractional", "doublets"])
def test_gated_clean_up_is_scipys_clean_up(kind):
    """poles.aaa equals SciPy's AAA with its default clean-up, bit for bit, with and without doublets.

    The doublet case is SciPy's own example (rtol = 0, 50 terms on exp-type data), where
    the clean-up removes poles; the other two have none to remove.
    """
    import warnings

    from scipy.interpolate import AAA

    from porolube.rheology.poles import CLEANUP_TOL, aaa

    if kind == "doublets":
        z = np.exp(1j * 2 * np.pi * np.linspace(0, 1, num=1000))
        f = np.exp(z)
        rtol, terms = 0.0, 50
    else:
        omega = default_omega()
        model = CLASSICAL if kind == "chain" else FRACTIONAL[1]
        z = 1j * omega / np.sqrt(omega[0] * omega[-1])
        f = 1.0 / np.asarray(model.impedance(omega))
        rtol, terms = 1e-11, 60
    with warnings.catch_warnings(record=True) as ours:
        warnings.simplefilter("always")
        mine = aaa(z, f, rtol=rtol, max_terms=terms)
    with warnings.catch_warnings(record=True) as theirs:
        warnings.simplefilter("always")
        reference = AAA(z, f, rtol=rtol, max_terms=terms, clean_up=True, clean_up_tol=CLEANUP_TOL)
    _same_approximant(mine, reference)
    assert [str(w.message) for w in ours] == [str(w.message) for w in theirs]
    if kind == "doublets":
        assert any("Froissart" in str(w.message) for w in theirs)  # the clean-up did remove poles


def test_rational_poles_does_not_import_scipy_stats():
    """The pole report of a chain's K* leaves scipy.stats unimported (0.6 s of a harmonic run)."""
    import subprocess
    import sys

    code = (
        "import sys\n"
        "from porolube.rheology import Chain, FractionalKelvinVoigt, default_omega\n"
        "from porolube.rheology.poles import rational_poles\n"
        "c = Chain([FractionalKelvinVoigt(2e7, 1.0, 1.0), FractionalKelvinVoigt(5e6, 30.0, 1.0)])\n"
        "w = default_omega()\n"
        "r = rational_poles(w, c.impedance(w))\n"
        "assert r.modes.size == 2, r\n"
        "print('scipy.stats' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
