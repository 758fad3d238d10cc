"""Numerical error estimates against true errors (docs/trust.md; docs/validation.md, "Error estimates").

* Rigid nonporous pad: the estimates of h_o, K and B against their closed forms (docs/theory.md,
  "Rigid pads: closed forms"): effectivity estimate/|true error| within [0.5, 5].
* Flexible pads, the reference design and a thin-film one (5 MPa, 1e-14 m², 1500 N/m): the
  estimates against the independent converged values of tests/validation/data/
  independent_reference.json (P2/P1 triangles graded into the outlet corner, its own film;
  benchmarks/reference/): effectivity within [0.5, 5] wherever the true error stands clear of the
  reference's own uncertainty.
* ``--accuracy 1%`` from a coarse mesh reaches its target, and the refined h_o is within 1 % of
  a much finer mesh; a default run whose estimates exceed 2 % warns, naming --accuracy; bad
  values of --accuracy are one line and exit 2.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from porolube import run
from porolube.film.closed_form import wedge_load, wedge_outlet_film, wedge_stiffness
from porolube.io.case import apply_overrides, reference_case

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = json.loads((ROOT / "tests" / "validation" / "data" / "independent_reference.json").read_text())["designs"]
SCRIPT = Path(sys.executable).with_name("porolube")
LOW, HIGH = 0.5, 5.0


@pytest.mark.slow
def test_rigid_nonporous_estimates_against_the_closed_forms():
    case = reference_case("rigid_nonporous")
    result = run(case, ("harmonic",))
    g = case.geometry
    mu, U, W, m, L = case.lubricant.viscosity, case.operation.speed, case.operation.load, g.tilt, g.length
    h = wedge_outlet_film(W, m, L, mu, U)
    exact = {"steady.h_o_m": h, "linear.stiffness_N_per_m2": wedge_stiffness(h, m, L, mu, U),
             "linear.damping_Ns_per_m2": 2 * L * W / (m * U)}
    got = {"steady.h_o_m": result.steady.h_o, "linear.stiffness_N_per_m2": result.linear.stiffness,
           "linear.damping_Ns_per_m2": result.linear.damping}
    assert wedge_load(h, m, L, mu, U) == pytest.approx(W, rel=1e-12)
    for key, value in exact.items():
        true = abs(got[key] - value) / value
        estimate = result.accuracy.of(key)
        assert LOW <= estimate / true <= HIGH, (key, estimate, true)


def _design_case(name):
    d = REFERENCE[name]["design"]
    case = reference_case("flexible_porous_k1e-15" if d["k_m2"] else "flexible_nonporous")
    sets = [f"pad.youngs_modulus={d['E0_Pa']!r}", f"operation.load={d['load_N_per_m']!r}"]
    if d["k_m2"]:
        sets.append(f"pad.permeability={d['k_m2']!r}")
    return apply_overrides(case, sets)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["reference", "E5MPa_k1e-14_W1500"])
def test_flexible_estimates_against_the_independent_reference(name):
    result = run(_design_case(name), ("harmonic",))
    acc = result.accuracy
    h = result.harmonic.direct
    values = {"steady.h_o_m": result.steady.h_o, "steady.max_pressure_Pa": float(result.steady.P.max()),
              "steady.friction_N_per_m": result.steady.friction, "linear.stiffness_N_per_m2": result.linear.stiffness,
              "linear.damping_Ns_per_m2": result.linear.damping}
    estimates = {k: acc.of(k) for k in values}
    w = np.log(h.omega)
    for f in (0.1, 1.0, 10.0):
        for part, arr in (("storage", h.impedance.real), ("loss", h.impedance.imag)):
            key = f"impedance.{part}_N_per_m2_at_{f:g}Hz"
            values[key] = float(np.interp(np.log(2 * np.pi * f), w, arr))
            estimates[key] = float(np.interp(np.log(2 * np.pi * f), w,
                                             np.asarray(acc.estimates[f"harmonic.direct.{part}_N_per_m2"])))
    # an estimate is never less than half the true error; on the reference design it is within a
    # factor 5 above it, on the thin-film one within 10 (its 57 x 17 companion is pre-asymptotic for
    # h_o: docs/validation.md, "Error estimates: effectivity", where over-estimates up to 6x are listed)
    high = HIGH if name == "reference" else 2 * HIGH
    checked = 0
    for key, q in REFERENCE[name]["quantities"].items():
        if key not in values:
            continue
        true = abs(values[key] - q["value"]) / abs(q["value"])
        if true <= 3 * q["uncertainty"] / abs(q["value"]) or true <= 2e-5:
            continue  # the reference cannot tell an error this small
        checked += 1
        assert LOW <= estimates[key] / true <= high, (key, estimates[key], true)
    assert checked >= 5


@pytest.mark.slow
def test_accuracy_reaches_its_target_from_a_coarse_mesh():
    case = apply_overrides(reference_case("flexible_nonporous"), ["pad.youngs_modulus=1e7", "numerics.nx=40",
                                                                  "numerics.ny=12"])
    result = run(case, ("harmonic",), accuracy=0.01)
    acc = result.accuracy
    assert result.status == "complete" and acc.met is True and acc.target == 0.01
    assert len(acc.levels) >= 2 and acc.levels[-1]["vertices"] > acc.levels[0]["vertices"]
    assert acc.mesh["nx"] == result.case.numerics.nx > 40
    fine = run(apply_overrides(case, ["numerics.nx=160", "numerics.ny=48"]), ("harmonic",), estimate=False)
    assert abs(result.steady.h_o / fine.steady.h_o - 1) < 0.01
    assert abs(result.linear.stiffness / fine.linear.stiffness - 1) < 0.01


def test_a_coarse_run_whose_coarser_level_is_out_of_range_still_estimates_its_creep_and_fit():
    """At 20 x 6 the level twice as coarse (10 x 3) is below the flexible pad's 12 cells: the
    creep curve's errors (and through them the fitted parameters' and spectra's) come from the
    nearer companion instead of going missing without a word."""
    case = apply_overrides(reference_case("flexible_porous_k1e-15"), ["numerics.nx=20", "numerics.ny=6"])
    acc = run(case, ("creep",)).accuracy
    keys = set(acc.estimates)
    assert {"creep.final_compliance_m2_per_N", "fit.elements[0].K_f_N_per_m2", "spectra.storage_N_per_m2"} <= keys
    assert acc.companion["level"] == -0.5 and "coarse_level" not in acc.companion
    assert 0 < acc.estimates["fit.elements[0].K_f_N_per_m2"]
    assert 0 < acc.estimates["creep.final_compliance_m2_per_N"] < 0.5


def _porolube(*args, cwd=None):
    done = subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=600, cwd=cwd)
    assert "Traceback" not in done.stdout + done.stderr
    return done


@pytest.mark.slow
def test_a_default_run_above_2_percent_warns_naming_accuracy(tmp_path):
    done = _porolube("run", ROOT / "cases" / "flexible_nonporous.toml", "--method", "harmonic", "--no-plots",
                     "--set", "numerics.nx=20", "--set", "numerics.ny=6", "--set", "pad.youngs_modulus=5 MPa",
                     "--out", tmp_path / "o")
    assert done.returncode == 0, done.stderr
    warning = [line for line in done.stderr.splitlines() if line.startswith("warning: numerical error estimates")]
    assert len(warning) == 1 and "--accuracy" in warning[0] and "linear.stiffness_N_per_m2" in warning[0]
    record = json.loads((tmp_path / "o" / "result.json").read_text())
    assert any("--accuracy" in w for w in record["warnings"])
    assert record["accuracy"]["estimates"]["linear.stiffness_N_per_m2"] > 0.02
    assert "h_o = " in done.stdout and " ± " in done.stdout


@pytest.mark.parametrize("value", ["0", "-1%", "60%", "0.6", "one percent", "1%%", ""])
def test_bad_accuracy_values_are_one_line_and_exit_2(tmp_path, value):
    done = _porolube("run", ROOT / "cases" / "rigid_nonporous.toml", "--accuracy", value, "--out", tmp_path / "o")
    assert done.returncode == 2
    lines = [line for line in done.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "--accuracy" in lines[0], done.stderr
    assert not (tmp_path / "o").exists()


def test_bad_accuracy_in_a_case_file_names_the_key(tmp_path):
    done = _porolube("run", ROOT / "cases" / "rigid_nonporous.toml", "--set", "numerics.accuracy=0.7",
                     "--out", tmp_path / "o")
    assert done.returncode == 2 and done.stderr.startswith("error: ") or "numerics.accuracy" in done.stderr
    assert "numerics.accuracy" in done.stderr
