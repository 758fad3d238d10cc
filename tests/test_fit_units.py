"""A fit names the units of the data it was given, and ``run`` and ``fit`` say which objective
they used and why the other may choose another model (docs/fitting.md, "Fitting a run's creep
curve").

* ``fit_chain(t, C, units=...)``: the report writes the stiffness in N/m, N/m² or Pa, and the
  record's keys carry that suffix; without units it writes 1/[C], never a guessed N/m.
* ``porolube run``: its summary names the fit's form and objective; result.json gives the
  objective's reason.  ``porolube fit`` on the run's creep.csv notes that the run fits with
  the scaled objective and chains alone (stdout and fit.json), and with ``--objective scaled
  --model chain`` finds the run's own elements (relative 1e-9).
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from porolube.errors import UserInputError
from porolube.rheology.fitting import fit_chain, fit_units

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")


def _curve(K=2.0e6, tau=3.0):
    t = np.concatenate([[0.0], np.logspace(-3, 2.5, 60)])
    return t, (1 - np.exp(-t / tau)) / K


def test_fit_chain_names_the_units_it_was_given():
    t, C = _curve()
    material = fit_chain(t, C, 1, units="1/Pa")
    assert material.units is fit_units("compliance_1_per_Pa")
    report = material.report()
    assert "data unit        = C in 1/Pa, so K in Pa" in report and " N/m" not in report
    assert "K_f_Pa" in material.to_dict()["elements"][0] and material.to_dict()["elements"][0]["K_f_Pa"] == pytest.approx(2e6, rel=1e-6)
    assert "K in N/m²" in fit_chain(t, C, 1, units="m²/N").report()
    unnamed = fit_chain(t, C, 1).report()
    assert "not given: K in 1/[C]" in unnamed and "N/m" not in unnamed and "1/[C]" in unnamed.split("[[Variables]]")[1]
    with pytest.raises(UserInputError, match="units: the data's compliance unit must be one of m/N, m2/N, 1/Pa"):
        fit_chain(t, C, 1, units="ft/lbf")


def test_fit_chain_records_why_its_objective():
    t, C = _curve()
    fit = fit_chain(t, C, 1)
    assert fit.objective.name == "scaled" and "bearing runs' objective" in fit.objective.reason
    assert "porolube fit" in fit.objective.reason
    assert fit_chain(t, C, 1, objective="relative").objective.reason.startswith("given")


def _porolube(*args):
    return subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=300, cwd=ROOT)


@pytest.mark.slow
def test_run_and_fit_each_say_which_objective_they_used(tmp_path):
    run = _porolube("run", ROOT / "cases" / "rigid_nonporous.toml", "--out", tmp_path / "run", "--no-plots")
    assert run.returncode == 0, run.stderr
    assert "fit: 1 element(s) (chain, scaled objective)" in run.stdout
    record = json.loads((tmp_path / "run" / "result.json").read_text())
    assert record["fit"]["objective"]["name"] == "scaled" and "porolube fit" in record["fit"]["objective"]["reason"]
    done = _porolube("fit", tmp_path / "run" / "creep.csv", "--out", tmp_path / "fit", "--no-plots",
                     "--objective", "scaled", "--model", "chain")
    assert done.returncode == 0, done.stderr
    assert "note: a bearing's creep curve (per unit depth): porolube run fits it with the scaled objective" in done.stdout
    assert "this fit did the same" in done.stdout
    fit = json.loads((tmp_path / "fit" / "fit.json").read_text())
    assert any("porolube run fits it with the scaled objective" in n for n in fit["notes"])
    ours, theirs = fit["elements"], record["fit"]["elements"]
    assert len(ours) == len(theirs) == 1
    for key in ("K_f_N_per_m2", "nu_s", "alpha"):
        assert ours[0][key] == pytest.approx(theirs[0][key], rel=1e-9), key
    default = _porolube("fit", tmp_path / "run" / "creep.csv", "--out", tmp_path / "fit2", "--no-plots")
    assert default.returncode == 0, default.stderr
    assert "this fit used the relative objective and every model form" in default.stdout
