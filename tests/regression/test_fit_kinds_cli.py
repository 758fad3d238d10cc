"""``porolube fit`` on relaxation, oscillation, history and joint data, through the installed script.

* the kind is found from the header; a header that fits none, or two, is refused in one
  line; bad input (ω ≤ 0, negative moduli, loss without storage, unsorted or duplicate
  history times, a history with neither signal controlled, options that do not apply)
  exits 2 with one line naming the column and line;
* the files: ``fit_curve.csv`` with the data's own columns and a ``model_`` column beside
  each (``time_s, modulus_Pa, model_modulus_Pa``; ``omega_rad_s, storage_Pa, loss_Pa,
  model_storage_Pa, model_loss_Pa``), ``spectra.csv``, figures, and a ``fit.json`` with
  standard errors and correlations whose every key is in the names table;
* a bearing run's own ``spectra_direct.csv`` is fitted as it is: the rigid porous pad is a
  Kelvin–Voigt element, K and B as the run reports them;
* a load history, a creep ramp (``--ramp``), a master curve with repeated times, a joint
  fit with weights.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from porolube.rheology.observations import Observation
from porolube.rheology.springpots import build

SCRIPT = Path(sys.executable).with_name("porolube")
CASES = Path(__file__).resolve().parents[2] / "cases"
TRUTH = dict(G_e=5e2, G=1e3, V=1e3, alpha=0.5)


def porolube(*args: str, timeout: float = 300.0) -> subprocess.CompletedProcess:
    proc = subprocess.run([str(SCRIPT), *args], capture_output=True, text=True, timeout=timeout, env=dict(os.environ))
    assert "Traceback" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr
    return proc


def write(path: Path, header: str, columns) -> Path:
    rows = [",".join(repr(float(v)) for v in row) for row in zip(*columns)]
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def model():
    return build("fractional_zener_solid", TRUTH)


def relaxation_file(tmp_path, name="relax.csv", noise=0.005, seed=1):
    t = np.logspace(-2, 2, 60)
    G = model().relaxation(t) * (1 + noise * np.random.default_rng(seed).standard_normal(t.size))
    return write(tmp_path / name, "time_s,modulus_Pa", (t, G))


def oscillation_file(tmp_path, name="osc.csv", frequency="omega_rad_s", seed=2):
    w = np.logspace(-2, 2, 30)
    g = model().impedance(w) * (1 + 0.005 * np.random.default_rng(seed).standard_normal(w.size))
    x = w if frequency == "omega_rad_s" else w / (2 * np.pi)
    return write(tmp_path / name, f"{frequency},storage_Pa,loss_Pa", (x, g.real, g.imag))


def _keys(record, path=""):
    if isinstance(record, dict):
        for key, value in record.items():
            if path == "" and key == "provenance":
                continue
            if isinstance(value, (dict, list)):
                yield from _keys(value, key)
            else:
                yield key
    elif isinstance(record, list):
        for item in record:
            yield from _keys(item, path)


# --------------------------------------------------------------------------- files
def test_relaxation_files_columns_and_keys(tmp_path):
    from porolube.io.names import name

    out = tmp_path / "o"
    proc = porolube("fit", str(relaxation_file(tmp_path)), "--model", "fractional_zener_solid", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    record = json.loads((out / "fit.json").read_text())
    assert record["model"] == "fractional_zener_solid" and record["success"]
    header = (out / "fit_curve.csv").read_text().splitlines()[0]
    assert header == "time_s,modulus_Pa,model_modulus_Pa"
    assert (out / "spectra.csv").read_text().splitlines()[0] == "omega_rad_s,storage_Pa,loss_Pa,damping_Pa_s,loss_factor"
    assert {"fit_relaxation.png", "fit_relaxation.pdf", "spectra.png", "spectra.pdf"} <= {p.name for p in out.iterdir()}
    params = {p["name"]: p for p in record["parameters"]}
    for key, want in TRUTH.items():
        assert params[key]["stderr"] > 0 and abs(params[key]["value"] - want) <= 4 * params[key]["stderr"]
    assert params["V"]["unit"] == f"Pa·s^{params['alpha']['value']:.3g}" and params["G_e"]["unit"] == "Pa"
    assert record["correlations"]["names"] and len(record["correlations"]["matrix"]) == 4
    assert record["static_stiffness_Pa"] == pytest.approx(params["G_e"]["value"], rel=1e-12)
    missing = set()
    for key in _keys(record):
        try:
            name(key)
        except KeyError:
            missing.add(key)
    assert not missing, missing
    curve = np.genfromtxt(out / "fit_curve.csv", delimiter=",", names=True)
    fitted = build("fractional_zener_solid", {k: p["value"] for k, p in params.items()})
    np.testing.assert_allclose(curve["model_modulus_Pa"], fitted.relaxation(curve["time_s"]), rtol=1e-9)


def test_oscillation_columns_in_hz_and_the_auto_fit(tmp_path):
    out = tmp_path / "o"
    proc = porolube("fit", str(oscillation_file(tmp_path, frequency="frequency_Hz")), "--no-plots", "--out", str(out))
    record = json.loads((out / "fit.json").read_text())
    assert proc.returncode == 0 and record["success"] and record["relative_rms"][0] < 0.0065
    header = (out / "fit_curve.csv").read_text().splitlines()[0]
    assert header == "omega_rad_s,frequency_Hz,storage_Pa,loss_Pa,model_storage_Pa,model_loss_Pa"
    curve = np.genfromtxt(out / "fit_curve.csv", delimiter=",", names=True)
    np.testing.assert_allclose(curve["omega_rad_s"], 2 * np.pi * curve["frequency_Hz"], rtol=1e-10)
    assert "criteria" in record and len(record["criteria"]) >= 10


@pytest.mark.slow
def test_a_bearing_runs_spectra_direct_csv_is_fitted_as_it_is(tmp_path):
    run = tmp_path / "run"
    proc = porolube("run", str(CASES / "rigid_porous_k1e-14.toml"), "--method", "harmonic", "--no-plots", "--out",
                    str(run))
    assert proc.returncode == 0, proc.stderr
    linear = json.loads((run / "result.json").read_text())["linear"]
    out = tmp_path / "fit"
    proc = porolube("fit", str(run / "spectra_direct.csv"), "--no-plots", "--out", str(out))
    record = json.loads((out / "fit.json").read_text())
    assert proc.returncode == 0 and record["model"] == "kelvin_voigt" and record["stiffness_unit"] == "N/m²"
    params = {p["name"]: p["value"] for p in record["parameters"]}
    assert params["G"] == pytest.approx(linear["stiffness_N_per_m2"], rel=1e-6)
    assert params["eta"] == pytest.approx(linear["damping_Ns_per_m2"], rel=1e-6)
    header = (out / "fit_curve.csv").read_text().splitlines()[0]
    assert header == "omega_rad_s,storage_N_per_m2,loss_N_per_m2,model_storage_N_per_m2,model_loss_N_per_m2"


def test_a_strain_history_and_a_creep_ramp(tmp_path):
    m = model()
    t = np.linspace(0, 40, 400)
    strain = np.interp(t, [0, 0.5, 20, 20.5, 40], [0, 0.01, 0.01, 0, 0])
    stress = Observation("history", t, np.zeros(t.size), control="strain", input=strain).predict(m)
    stress = stress + 0.005 * np.max(stress) * np.random.default_rng(4).standard_normal(t.size)
    path = write(tmp_path / "hist.csv", "time_s,stress_Pa,strain", (t, stress, strain))
    out = tmp_path / "h"
    proc = porolube("fit", str(path), "--model", "fractional_zener_solid", "--no-plots", "--out", str(out))
    record = json.loads((out / "fit.json").read_text())
    assert proc.returncode == 0 and "strain is piecewise linear in time" in proc.stdout
    assert record["data"][0]["control"] == "strain"
    assert (out / "fit_curve.csv").read_text().splitlines()[0] == "time_s,stress_Pa,strain,model_stress_Pa"
    for p in record["parameters"]:
        assert abs(p["value"] - TRUTH[p["name"]]) / TRUTH[p["name"]] < 0.03, p
    # a creep curve whose stress rose over 0.5 s, told so
    tc = np.logspace(-2, 2, 80)
    C = Observation("creep", tc, np.zeros(tc.size), ramp_s=0.5).predict(m)
    path = write(tmp_path / "ramp.csv", "time_s,compliance_1_per_Pa", (tc, C))
    out = tmp_path / "r"
    proc = porolube("fit", str(path), "--ramp", "500 ms", "--model", "fractional_zener_solid", "--no-plots", "--out",
                    str(out))
    record = json.loads((out / "fit.json").read_text())
    assert proc.returncode == 0 and record["data"][0]["ramp_s"] == pytest.approx(0.5)
    for p in record["parameters"]:
        assert p["value"] == pytest.approx(TRUTH[p["name"]], rel=1e-6)


@pytest.mark.slow
def test_a_master_curve_with_repeated_times_and_a_joint_fit(tmp_path):
    t = np.repeat(np.logspace(-2, 2, 30), 2)  # two temperatures shifted onto one axis
    G = model().relaxation(t) * (1 + 0.01 * np.random.default_rng(9).standard_normal(t.size))
    master = write(tmp_path / "master.csv", "time_s,modulus_Pa", (t, G))
    out = tmp_path / "m"
    proc = porolube("fit", str(master), "--model", "fractional_zener_solid", "--no-plots", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "j"
    proc = porolube("fit", str(relaxation_file(tmp_path)), str(oscillation_file(tmp_path)), "--weight", "1",
                    "--weight", "0.5", "--model", "fractional_zener_solid", "--no-plots", "--out", str(out))
    record = json.loads((out / "fit.json").read_text())
    assert proc.returncode == 0 and [d["weight"] for d in record["data"]] == [1.0, 0.5]
    assert record["files"] == ["fit_curve.csv", "fit_curve_2.csv"]
    assert (out / "fit_curve_2.csv").read_text().splitlines()[0].startswith("omega_rad_s,storage_Pa,loss_Pa")


# --------------------------------------------------------------------------- bad input
def _bad(tmp_path, capsys, text: str, *options: str) -> str:
    from porolube.cli import main

    path = tmp_path / "bad.csv"
    path.write_text(text)
    status = main(["fit", str(path), "--no-plots", "--out", str(tmp_path / "o"), *options])
    err = capsys.readouterr().err.strip()
    assert status == 2 and err.startswith("error: ") and "\n" not in err, (status, err)
    assert not (tmp_path / "o").exists()
    return err


def rows(n=8, f=lambda i: f"{10.0 ** (i - 3)!r},{100.0 + i!r},{10.0 + i!r}"):
    return "".join(f(i) + "\n" for i in range(n))


BAD = [
    ("no kind", "time_s,foo\n" + rows(), (), ("fits no data kind", "line 1")),
    ("two kinds", "time_s,compliance_1_per_Pa,modulus_Pa\n" + rows(), (), ("fits 2 data kinds", "--kind")),
    ("omega zero", "omega_rad_s,storage_Pa,loss_Pa\n" + rows(3) + "0,1,1\n" + rows(4), (), ("line 5", "omega_rad_s")),
    ("negative storage", "omega_rad_s,storage_Pa,loss_Pa\n" + rows(2) + "5,-1,1\n" + rows(4), (),
     ("line 4", "storage_Pa", "negative")),
    ("loss without storage", "omega_rad_s,loss_Pa\n1,1\n2,2\n3,3\n4,4\n5,5\n", (), ("loss_Pa", "storage_Pa")),
    ("unsorted history", "time_s,stress_Pa,strain\n" + "".join(f"{t},{t},{0.01 * t}\n" for t in (0, 1, 3, 2, 4, 5, 6)),
     (), ("line 5", "time_s", "increase")),
    ("duplicate history", "time_s,stress_Pa,strain\n" + "".join(f"{t},{t * t},{0.01 * t}\n" for t in (0, 1, 2, 2, 4, 5)),
     (), ("line 5", "duplicates")),
    ("neither controlled", "time_s,stress_Pa,strain\n" + "".join(
        f"{t!r},{float(np.sin(t))!r},{float(np.cos(1.3 * t))!r}\n" for t in np.linspace(0, 9, 30).tolist()), (),
     ("neither stress_Pa nor strain", "--control")),
    ("ramp on oscillation", "omega_rad_s,storage_Pa,loss_Pa\n" + rows(), ("--ramp", "1 s"), ("--ramp",)),
    ("bad kind", "time_s,modulus_Pa\n" + rows(), ("--kind", "dma"), ("--kind",)),
    ("bad ramp", "time_s,modulus_Pa\n" + rows(), ("--ramp", "1 m"), ("--ramp",)),
    ("negative modulus", "time_s,modulus_Pa\n1,1\n2,1\n3,-1\n4,1\n5,1\n6,1\n", (), ("line 4", "modulus_Pa")),
    ("weights", "time_s,modulus_Pa\n" + rows(), ("--weight", "1", "--weight", "2"), ("--weight",)),
]


@pytest.mark.parametrize("name, text, options, words", BAD, ids=[b[0] for b in BAD])
def test_bad_input_exits_2_with_one_line_naming_column_and_line(tmp_path, capsys, name, text, options, words):
    err = _bad(tmp_path, capsys, text, *options)
    for w in words:
        assert w in err, (w, err)


def test_bad_input_through_the_installed_script(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("omega_rad_s,storage_Pa,loss_Pa\n1,1,1\n2,-2,1\n3,3,1\n4,4,1\n5,5,1\n")
    proc = porolube("fit", str(path), "--out", str(tmp_path / "o"))
    err = proc.stderr.strip()
    assert proc.returncode == 2 and "\n" not in err and "line 3" in err and "storage_Pa" in err
    both = porolube("fit", str(relaxation_file(tmp_path)), str(tmp_path / "cr.csv"), "--out", str(tmp_path / "o"))
    assert both.returncode == 2 and "cannot read" in both.stderr


def test_a_joint_fit_refuses_two_units(tmp_path):
    from porolube.cli import main

    other = tmp_path / "k.csv"
    t = np.logspace(-2, 2, 20)
    write(other, "time_s,stiffness_N_per_m2", (t, model().relaxation(t)))
    status = main(["fit", str(relaxation_file(tmp_path)), str(other), "--no-plots", "--out", str(tmp_path / "o")])
    assert status == 2 and not (tmp_path / "o").exists()


# --------------------------------------------------------------------------- the shipped examples
def test_shipped_material_examples_are_what_the_package_makes():
    from porolube.rheology.material_examples import MATERIAL_EXAMPLES, material_csv_path, material_csv_text

    for name in MATERIAL_EXAMPLES:
        assert material_csv_path(name).read_text() == material_csv_text(name), name


@pytest.mark.slow
@pytest.mark.parametrize("name, options, chosen", [
    ("relaxation", (), "fractional_zener_solid"), ("oscillation", (), "fractional_maxwell"),
    ("history", (), "fractional_zener_solid"), ("ramp", ("--ramp", "1 s", "--model", "fractional_zener_solid"),
                                                "fractional_zener_solid")])
def test_the_worked_examples_of_docs_fitting_recover_their_models(tmp_path, name, options, chosen):
    """docs/fitting.md's worked examples: the model each was made from, every parameter within 4
    standard errors (the report there shows the numbers)."""
    from porolube.rheology.material_examples import MATERIAL_EXAMPLES, material_csv_path

    out = tmp_path / "o"
    proc = porolube("fit", str(material_csv_path(name)), *options, "--no-plots", "--out", str(out))
    record = json.loads((out / "fit.json").read_text())
    assert proc.returncode == 0 and record["success"] and record["model"] == chosen, proc.stdout[-2000:]
    truth = MATERIAL_EXAMPLES[name].model[1]
    for p in record["parameters"]:
        assert abs(p["value"] - truth[p["name"]]) <= 4 * p["stderr"], p
    if name == "ramp":  # the same curve treated as an ideal step does not represent the data
        step = porolube("fit", str(material_csv_path(name)), "--model", "fractional_zener_solid", "--no-plots",
                        "--out", str(tmp_path / "step"))
        assert step.returncode == 1 and "exceeds the limit" in step.stderr
