"""Bundled example data of the other kinds ``porolube fit`` reads, made from stated models.

================  ============================  ==============================================
name              file                          what it is
================  ============================  ==============================================
``relaxation``    ``example_relaxation.csv``    a hydrogel's stress relaxation G(t): a fractional
                                                Zener solid, 120 samples 0.01 … 1000 s, 1 % noise
``oscillation``   ``example_oscillation.csv``   a polymer melt's G′ and G″: a fractional Maxwell
                                                model, 41 frequencies 0.01 … 100 rad/s, 2 % noise
``history``       ``example_history.csv``       a strain ramped to 2 % in 2 s, held, released in
                                                2 s, held: the stress of the fractional Zener
                                                solid of ``relaxation``, 600 samples over 60 s,
                                                noise 1 % of the peak stress
``ramp``          ``example_ramp_creep.csv``    creep J(t) of that solid under a stress ramped
                                                over 1 s, 100 samples 0.05 … 500 s, 0.5 % noise
================  ============================  ==============================================

Noise is seeded and Gaussian.  Each shipped file is :func:`material_csv_text` written out;
a test checks that they agree.  docs/fitting.md walks through each.
"""
from __future__ import annotations

from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from porolube.io.provenance import csv_text
from porolube.rheology.observations import Observation
from porolube.rheology.springpots import build

SOLID = ("fractional_zener_solid", {"G_e": 2.0e3, "G": 8.0e3, "V": 3.0e3, "alpha": 0.4})
MELT = ("fractional_maxwell", {"V": 5.0e4, "alpha": 0.9, "G": 2.0e3, "beta": 0.2})
#: the example history's strain: ramp to 2 % over 2 s, hold to 30 s, back to 0 over 2 s, hold
HISTORY_KNOTS = ((0.0, 2.0, 30.0, 32.0, 60.0), (0.0, 0.02, 0.02, 0.0, 0.0))
RAMP_S = 1.0


@dataclass(frozen=True)
class MaterialExample:
    """A stated model, what is measured, and how it is sampled."""

    model: tuple[str, dict]
    kind: str
    noise: float
    seed: int
    file: str


MATERIAL_EXAMPLES: dict[str, MaterialExample] = {
    "relaxation": MaterialExample(SOLID, "relaxation", 0.01, 31, "example_relaxation.csv"),
    "oscillation": MaterialExample(MELT, "oscillation", 0.02, 32, "example_oscillation.csv"),
    "history": MaterialExample(SOLID, "history", 0.01, 33, "example_history.csv"),
    "ramp": MaterialExample(SOLID, "ramp", 0.005, 34, "example_ramp_creep.csv"),
}


def material_samples(name: str) -> tuple[list[str], list[np.ndarray]]:
    """(header, columns) of example ``name``."""
    ex = MATERIAL_EXAMPLES[name]
    model = build(*ex.model)
    rng = np.random.default_rng(ex.seed)
    if ex.kind == "relaxation":
        t = np.logspace(-2, 3, 120)
        return ["time_s", "modulus_Pa"], [t, model.relaxation(t) * (1 + ex.noise * rng.standard_normal(t.size))]
    if ex.kind == "oscillation":
        w = np.logspace(-2, 2, 41)
        g = model.impedance(w)
        noisy = [v * (1 + ex.noise * rng.standard_normal(w.size)) for v in (g.real, g.imag)]
        return ["omega_rad_s", "storage_Pa", "loss_Pa"], [w, *noisy]
    if ex.kind == "history":
        t = np.linspace(0.0, 59.9, 600)
        strain = np.interp(t, *HISTORY_KNOTS)
        stress = Observation("history", t, np.zeros(t.size), control="strain", input=strain).predict(model)
        stress = stress + ex.noise * np.max(np.abs(stress)) * rng.standard_normal(t.size)
        return ["time_s", "stress_Pa", "strain"], [t, stress, strain]
    t = np.logspace(np.log10(0.05), np.log10(500.0), 100)
    J = Observation("creep", t, np.zeros(t.size), ramp_s=RAMP_S).predict(model)
    return ["time_s", "compliance_1_per_Pa"], [t, J * (1 + ex.noise * rng.standard_normal(t.size))]


def material_csv_text(name: str) -> str:
    """Example ``name`` as CSV text, with the model that made it in '#' comments."""
    ex = MATERIAL_EXAMPLES[name]
    header, columns = material_samples(name)
    family, values = ex.model
    what = {"history": f"strain through {list(zip(*HISTORY_KNOTS))}; stress response",
            "ramp": f"creep under a stress ramped over {RAMP_S:g} s, then held"}.get(ex.kind, ex.kind)
    comment = {
        "porolube example data": f"made by porolube.rheology.material_examples.material_csv_text({name!r})",
        "model": f"{family}: " + ", ".join(f"{k} = {v:g}" for k, v in values.items()) + " (Pa, s)",
        "measured": what,
        "noise": f"Gaussian, relative sd {ex.noise:g}" + (" of the peak stress" if ex.kind == "history" else "")
                 + f", numpy default_rng({ex.seed})",
    }
    return "".join(f"# {k}: {v}\n" for k, v in comment.items()) + csv_text(header, columns)


def material_csv_path(name: str) -> Path:
    """Path of the shipped file of example ``name`` in ``porolube/data``."""
    return Path(str(resources.files("porolube") / "data" / MATERIAL_EXAMPLES[name].file))
