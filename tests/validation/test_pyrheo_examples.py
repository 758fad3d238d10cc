"""Real relaxation and oscillation data from pyRheo's examples: porolube's automatic fit against
pyRheo's published fit (tests/validation/data/pyrheo/SOURCE.md names the data, their licence,
and where pyRheo published each fit).

* porolube's models reproduce pyRheo's published RSS from pyRheo's published parameters
  (the same model definitions; fish muscle differs by 0.14 %, pyRheo's Padé approximant
  of the Mittag-Leffler function against porolube's exact one);
* ``porolube fit FILE`` (``--model auto``) reaches a relative RMS residual — over G′ and G″
  together for an oscillation — at most pyRheo's published fit's, on every dataset.
  Measured: chia 3.66 % (pyRheo 8.12 %), metal-coordinating network 5.19242755 %
  (5.19242757 %: the same fractional Maxwell optimum), fish muscle 0.413 % (0.436 %),
  polypropylene 0.258 % (1.11 %).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from porolube.io.rheo_data import read_data_csv
from porolube.analysis.fit_data import observation_of
from porolube.rheology.springpots import build

DATA = Path(__file__).resolve().parent / "data" / "pyrheo"
SCRIPT = Path(sys.executable).with_name("porolube")

#: file → (pyRheo's model as porolube names it, pyRheo's published parameters, published RSS)
PUBLISHED = {
    "chia_pudding_oscillation.csv": ("fractional_kelvin_voigt", dict(
        G=65.25716756871952, V=5.058804241414604, alpha=0.7952219412109002, beta=0.1278221383939005),
        0.32976417668768987),
    "metal_coordinating_network_oscillation.csv": ("fractional_maxwell", dict(
        G=1251.164628150201, V=233.63452702300728, alpha=0.8476073158280852, beta=0.2851735344039053),
        0.10245295559785982),
    "fish_muscle_relaxation.csv": ("fractional_maxwell", dict(
        G=22074.487016914965, V=869957.8100803907, alpha=0.6743835722938449, beta=0.1100620057209222),
        0.01075590006240943),
    "polypropylene_relaxation.csv": ("fractional_zener_solid", dict(
        G_e=120229846.13354541, G=264441429.71430817, V=1554715956.1989663, alpha=0.37702250724772923),
        0.009366468081967859),
}


def published_relative_rms(name: str) -> float:
    obs = observation_of(read_data_csv(DATA / name))
    return float(np.sqrt(PUBLISHED[name][2] / obs.y.size))


@pytest.mark.parametrize("name", list(PUBLISHED))
def test_porolube_reproduces_the_published_rss_from_the_published_parameters(name):
    family, params, rss = PUBLISHED[name]
    obs = observation_of(read_data_csv(DATA / name))
    r = (obs.predict(build(family, params)) - obs.y) / obs.y
    assert float(r @ r) == pytest.approx(rss, rel=2e-3)


@pytest.mark.slow
@pytest.mark.parametrize("name", list(PUBLISHED))
def test_the_automatic_fit_is_at_least_as_close_as_the_published_one(name, tmp_path):
    proc = subprocess.run([str(SCRIPT), "fit", str(DATA / name), "--no-plots", "--out", str(tmp_path / "o")],
                          capture_output=True, text=True, timeout=300, env=dict(os.environ))
    assert "Traceback" not in proc.stdout + proc.stderr
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 0 and record["success"], proc.stderr
    ours, theirs = record["relative_rms"][0], published_relative_rms(name)
    assert ours <= theirs, (record["model"], ours, theirs)
