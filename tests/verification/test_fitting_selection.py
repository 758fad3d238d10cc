"""Model selection over noise draws (issues 10 and 11): ``auto`` picks the true family.

For each model form (a chain of two fractional elements, alone, with a series
spring, with a series dashpot, with both), 40 seeded draws of multiplicative
Gaussian noise at 0.5 % and at 1 % on 120 log-spaced samples over 1e-5 … 1e4 s (the
curves without flow reach a plateau: C(1e4 s) is within 2e-4 of C(∞)); ``fit_model``
with every default must pick the true form and N = 2 in at least 95 % of the draws
(38 of 40).  And a curve with a long, densely sampled plateau at 1 % noise, which the
old monotonicity check refused in 15 of 15 draws, must fit with the right parameters
in at least 95 % of 40 draws.  Measured counts are in docs/validation.md.
"""
from __future__ import annotations

import numpy as np
import pytest

from porolube.rheology import fit_model
from porolube.rheology.models import Chain, FractionalKelvinVoigt as FKV

ELEMENTS = [FKV(2e5, 1e-3, 0.7), FKV(1e5, 10.0, 0.9)]
TRUTHS = {
    "chain": Chain(ELEMENTS),
    "chain+spring": Chain(ELEMENTS, C0=2e-6),
    "chain+dashpot": Chain(ELEMENTS, eta=1e8),
    "chain+spring+dashpot": Chain(ELEMENTS, C0=2e-6, eta=1e8),
}
T = np.logspace(-5, 4, 120)
DRAWS, PASS = 40, 38


@pytest.mark.slow
@pytest.mark.parametrize("noise", [0.005, 0.01])
@pytest.mark.parametrize("form", list(TRUTHS))
def test_auto_picks_the_true_family(form, noise):
    clean = TRUTHS[form].compliance(T)
    wrong = []
    for seed in range(DRAWS):
        rng = np.random.default_rng(10_000 + seed)
        fit = fit_model(T, clean * (1 + noise * rng.standard_normal(T.size)))
        if not (fit.success and fit.form == form and fit.n_elements == 2):
            wrong.append((seed, fit.form, fit.n_elements, fit.message))
    assert DRAWS - len(wrong) >= PASS, wrong


@pytest.mark.slow
def test_noisy_dense_plateau_fits_with_the_right_parameters():
    """600 samples, half of them on the plateau (1e3 … 1e6 s), 1 % noise: the fit is not
    refused as non-monotone and recovers K within 3 %, ν within 10 %, α within 0.02."""
    truth = Chain(ELEMENTS)
    t = np.concatenate([np.logspace(-5, 3, 300, endpoint=False), np.logspace(3, 6, 300)])
    clean = truth.compliance(t)
    good = 0
    for seed in range(DRAWS):
        rng = np.random.default_rng(20_000 + seed)
        fit = fit_model(t, clean * (1 + 0.01 * rng.standard_normal(t.size)))
        ok = fit.success and fit.monotone.monotone and fit.form == "chain" and fit.n_elements == 2
        for got, want in zip(fit.chain, truth.sorted()):
            ok &= abs(got.K_f / want.K_f - 1) <= 0.03 and abs(got.nu / want.nu - 1) <= 0.10
            ok &= abs(got.alpha - want.alpha) <= 0.02
        good += bool(ok)
    assert good >= PASS, good
