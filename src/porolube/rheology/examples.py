"""The bundled example creep curve, made by the package from a stated chain.

The example is a two-element fractional Kelvin–Voigt chain of the kind the
reference study found for a flexible, porous pad (SPEC §9: one element well
below 1e-4 s, one of tens of seconds, α between 0.5 and 1), sampled at 300
log-spaced times from 1e-7 s to 1e6 s (where C is within 0.03 % of its final value)
with seeded multiplicative Gaussian noise of 0.5 %.  The shipped file
``porolube/data/example_creep.csv`` is :func:`example_csv_text` written out;
a test checks that the two agree.
"""
from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np

from porolube.io.creep_csv import CreepData, parse_creep_csv
from porolube.io.provenance import csv_text
from porolube.rheology.models import Chain, FractionalKelvinVoigt

#: The chain the example is made from (K in N/m, ν in s).
EXAMPLE_CHAIN = Chain(
    [
        FractionalKelvinVoigt(K_f=5.0e7, nu=2.0e-5, alpha=0.8),
        FractionalKelvinVoigt(K_f=2.0e7, nu=50.0, alpha=0.7),
    ]
)
EXAMPLE_SEED = 2018
EXAMPLE_NOISE = 0.005
EXAMPLE_SAMPLES = 300
EXAMPLE_SPAN_S = (1e-7, 1e6)
EXAMPLE_FILE = "example_creep.csv"


def example_samples(
    n_samples: int = EXAMPLE_SAMPLES, noise: float = EXAMPLE_NOISE, seed: int = EXAMPLE_SEED
) -> tuple[np.ndarray, np.ndarray]:
    """Times (s) and noisy compliance (m/N) of the example.

    Parameters
    ----------
    n_samples : int — number of log-spaced samples over ``EXAMPLE_SPAN_S``
    noise : float — relative standard deviation of the multiplicative noise (-)
    seed : int — seed of ``numpy.random.default_rng``

    Returns
    -------
    (t, C) — ndarray of times (s) and compliance C(t)(1 + noise·ε) (m/N).
    """
    t = np.logspace(np.log10(EXAMPLE_SPAN_S[0]), np.log10(EXAMPLE_SPAN_S[1]), n_samples)
    rng = np.random.default_rng(seed)
    return t, EXAMPLE_CHAIN.compliance(t) * (1.0 + noise * rng.standard_normal(n_samples))


def example_csv_text() -> str:
    """The example as creep-CSV text, with the chain that made it in the comments."""
    t, C = example_samples()
    described = "; ".join(
        f"K_f = {e.K_f:g} N/m, nu = {e.nu:g} s, alpha = {e.alpha:g}" for e in EXAMPLE_CHAIN
    )
    comment = {
        "porolube example creep curve": "made by porolube.rheology.examples.example_csv_text()",
        "chain": described,
        "noise": f"multiplicative Gaussian, relative sd {EXAMPLE_NOISE:g}, numpy default_rng({EXAMPLE_SEED})",
    }
    # an input file for `porolube fit`, which reads '#' comment lines (outputs have none)
    return "".join(f"# {k}: {v}\n" for k, v in comment.items()) + csv_text(["time_s", "compliance_m_per_N"], [t, C])


def example_csv_path() -> Path:
    """Path of the shipped example file ``porolube/data/example_creep.csv``."""
    return Path(str(resources.files("porolube") / "data" / EXAMPLE_FILE))


def example_creep() -> CreepData:
    """The shipped example, read through the creep-CSV reader."""
    path = example_csv_path()
    return parse_creep_csv(path.read_bytes(), source=str(path))
