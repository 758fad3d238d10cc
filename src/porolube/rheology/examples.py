"""Bundled example creep curves, made by the package from stated models.

=========  ==========================  =====================================================
name       file                        what it is
=========  ==========================  =====================================================
``chain``  ``example_creep.csv``       a two-element chain of the kind the reference study
                                       found for a flexible, porous pad (docs/theory.md, "Findings of the reference study": one element
                                       well below 1e-4 s, one of tens of seconds), 300
                                       log-spaced samples 1e-7 … 1e6 s, 0.5 % noise
``jump``   ``example_jump_creep.csv``  a cartilage-like material creep compliance J(t) (1/Pa):
                                       an elastic jump J₀ and two fractional elements, 400
                                       samples 0.01 … 1e5 s reaching a plateau, 1 % noise
``flow``   ``example_flow_creep.csv``  a polymer melt's shear creep compliance J(t) (1/Pa):
                                       a jump, two elements and flow t/η, 500 samples
                                       1e-3 … 1e3 s, 1 % noise
=========  ==========================  =====================================================

Noise is seeded multiplicative Gaussian.  Each shipped file is
:func:`example_csv_text` written out; a test checks that they agree.
``porolube fit --example`` fits ``chain``; docs/fitting.md walks through the other two.
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from porolube.io.creep_csv import CreepData, parse_creep_csv
from porolube.io.provenance import csv_text
from porolube.rheology.models import Chain, FractionalKelvinVoigt


@dataclass(frozen=True)
class Example:
    """A stated model and how it is sampled.

    Attributes
    ----------
    model : Chain — K in 1/U, ν in s, C₀ in U, η in s/U (U the column's unit)
    column : str — the compliance column (its unit U)
    span_s : tuple — first and last sample time (s), log-spaced
    samples : int;  noise : float — relative sd of the multiplicative noise;  seed : int
    file : str — the shipped file's name
    """

    model: Chain
    column: str
    span_s: tuple[float, float]
    samples: int
    noise: float
    seed: int
    file: str


EXAMPLES: dict[str, Example] = {
    "chain": Example(Chain([FractionalKelvinVoigt(K_f=5.0e7, nu=2.0e-5, alpha=0.8),
                            FractionalKelvinVoigt(K_f=2.0e7, nu=50.0, alpha=0.7)]),
                     "compliance_m_per_N", (1e-7, 1e6), 300, 0.005, 2018, "example_creep.csv"),
    "jump": Example(Chain([FractionalKelvinVoigt(K_f=2.0e6, nu=3.0, alpha=0.6),
                           FractionalKelvinVoigt(K_f=1.0e6, nu=200.0, alpha=0.8)], C0=1.0e-6),
                    "compliance_1_per_Pa", (1e-2, 1e5), 400, 0.01, 11, "example_jump_creep.csv"),
    "flow": Example(Chain([FractionalKelvinVoigt(K_f=2.0e4, nu=0.5, alpha=0.7),
                           FractionalKelvinVoigt(K_f=5.0e3, nu=20.0, alpha=0.9)], C0=1.0e-5, eta=1.0e5),
                    "compliance_1_per_Pa", (1e-3, 1e3), 500, 0.01, 12, "example_flow_creep.csv"),
}

#: The chain ``porolube fit --example`` is made from (K in N/m, ν in s), and its sampling.
EXAMPLE_CHAIN = EXAMPLES["chain"].model
EXAMPLE_SEED = EXAMPLES["chain"].seed
EXAMPLE_NOISE = EXAMPLES["chain"].noise
EXAMPLE_SAMPLES = EXAMPLES["chain"].samples
EXAMPLE_SPAN_S = EXAMPLES["chain"].span_s
EXAMPLE_FILE = EXAMPLES["chain"].file


def example_samples(name: str = "chain") -> tuple[np.ndarray, np.ndarray]:
    """Times (s) and noisy compliance (the column's unit) of example ``name``."""
    ex = EXAMPLES[name]
    t = np.logspace(np.log10(ex.span_s[0]), np.log10(ex.span_s[1]), ex.samples)
    rng = np.random.default_rng(ex.seed)
    return t, ex.model.compliance(t) * (1.0 + ex.noise * rng.standard_normal(ex.samples))


def _described(model: Chain, unit: str) -> str:
    parts = [f"K_f = {e.K_f:g} {unit}, nu = {e.nu:g} s, alpha = {e.alpha:g}" for e in model]
    if model.has_spring:
        parts.append(f"C0 = {model.C0:g}")
    if model.has_flow:
        parts.append(f"eta = {model.eta:g}")
    return "; ".join(parts)


def example_csv_text(name: str = "chain") -> str:
    """Example ``name`` as creep-CSV text, with the model that made it in '#' comments."""
    ex = EXAMPLES[name]
    t, C = example_samples(name)
    unit = {"compliance_m_per_N": "N/m", "compliance_1_per_Pa": "Pa", "compliance_m2_per_N": "N/m^2"}[ex.column]
    comment = {
        "porolube example creep curve": f"made by porolube.rheology.examples.example_csv_text({name!r})",
        "model": _described(ex.model, unit),
        "noise": f"multiplicative Gaussian, relative sd {ex.noise:g}, numpy default_rng({ex.seed})",
    }
    # an input file for `porolube fit`, which reads '#' comment lines (outputs have none)
    return "".join(f"# {k}: {v}\n" for k, v in comment.items()) + csv_text(["time_s", ex.column], [t, C])


def example_csv_path(name: str = "chain") -> Path:
    """Path of the shipped file of example ``name`` in ``porolube/data``."""
    return Path(str(resources.files("porolube") / "data" / EXAMPLES[name].file))


def example_creep(name: str = "chain") -> CreepData:
    """The shipped example ``name``, read through the creep-CSV reader."""
    path = example_csv_path(name)
    return parse_creep_csv(path.read_bytes(), source=str(path))
