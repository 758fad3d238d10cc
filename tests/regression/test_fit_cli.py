"""``porolube fit`` through the installed script: the bundled example, the files, every option.

Checks on the bundled example (porolube/data/example_creep.csv):

* recovery: the fit finds the chain the example was made from (stated in
  porolube.rheology.examples) to the issue's tolerances ``RECOVERY``;
* same-code guard: the fitted numbers equal those pinned in ``fit_cli.json`` to
  ``FIT_REL`` (they pass through an optimiser; round-off and BLAS ordering only),
  for the default (relative) objective and for the original one (``scaled``, the
  numbers pinned before issue 11).

The CLI tests run the ``porolube`` script next to the Python running the tests, in
a subprocess, with this environment (PYTHONPATH included), and assert the exit code
and that no traceback is printed.  Regenerate the pinned numbers, after a deliberate
change, with

    PYTHONPATH=src .venv/bin/python tests/regression/test_fit_cli.py --regen
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
PINNED = HERE / "fit_cli.json"
FIT_REL = 1e-4
RECOVERY = {"K_rel": 0.03, "nu_rel": 0.10, "alpha_abs": 0.02}
SCRIPT = Path(sys.executable).with_name("porolube")
FIGURES = ("creep_fit", "spectra")


def porolube(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """Run the installed script; no traceback may reach the terminal."""
    proc = subprocess.run([str(SCRIPT), *args], capture_output=True, text=True, timeout=timeout, env=dict(os.environ))
    assert "Traceback" not in proc.stdout + proc.stderr, proc.stdout + proc.stderr
    return proc


def _numbers(record: dict) -> dict:
    return {
        "n_elements": record["n_elements"],
        "elements": [{k: e[k] for k in ("K_f_N_per_m", "nu_s", "alpha")} for e in record["elements"]],
        "static_stiffness_N_per_m": record["static_stiffness_N_per_m"],
        "rms_residual": record["rms_residual"],
        "bic": [c["bic"] for c in record["criteria"]],
    }


def _assert_pinned(got: dict, want: dict) -> None:
    assert got["n_elements"] == want["n_elements"]
    for g, w in zip(got["elements"], want["elements"]):
        for key in w:
            assert g[key] == pytest.approx(w[key], rel=FIT_REL), key
    for key in ("static_stiffness_N_per_m", "rms_residual"):
        assert got[key] == pytest.approx(want[key], rel=FIT_REL), key


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    proc = porolube("fit", "--example", "--out", str(out))
    return proc, out, json.loads((out / "fit.json").read_text())


def test_shipped_examples_are_what_the_package_makes():
    from porolube.rheology.examples import EXAMPLES, example_csv_path, example_csv_text

    for name in EXAMPLES:
        assert example_csv_path(name).read_text() == example_csv_text(name), name


def test_demo_recovers_the_stated_chain(demo):
    from porolube.rheology.examples import EXAMPLE_CHAIN

    proc, _, record = demo
    assert proc.returncode == 0 and record["success"] and record["n_elements"] == 2
    assert record["form"] == "chain" and record["objective"]["name"] == "relative"
    for got, want in zip(record["elements"], EXAMPLE_CHAIN.sorted()):
        assert got["K_f_N_per_m"] == pytest.approx(want.K_f, rel=RECOVERY["K_rel"])
        assert got["nu_s"] == pytest.approx(want.nu, rel=RECOVERY["nu_rel"])
        assert abs(got["alpha"] - want.alpha) <= RECOVERY["alpha_abs"]


def test_demo_matches_pinned_numbers(demo):
    pinned = json.loads(PINNED.read_text())
    assert pinned["tolerances"]["FIT_REL"] == FIT_REL
    got = _numbers(demo[2])
    _assert_pinned(got, pinned["numbers"])
    # BIC = m ln(rss/m) + k ln m: a relative change FIT_REL in rss moves it by m·FIT_REL
    assert np.allclose(got["bic"], pinned["numbers"]["bic"], rtol=0, atol=300 * FIT_REL)


def test_the_original_objective_reproduces_the_numbers_pinned_before_issue_11(tmp_path):
    pinned = json.loads(PINNED.read_text())["scaled_objective"]
    proc = porolube("fit", "--example", "--objective", "scaled", "--model", "chain", "--no-plots",
                    "--out", str(tmp_path))
    record = json.loads((tmp_path / "fit.json").read_text())
    assert proc.returncode == 0 and record["objective"]["name"] == "scaled"
    _assert_pinned(_numbers(record), pinned)


def test_demo_writes_the_files_with_provenance(demo):
    proc, out, record = demo
    names = {p.name for p in out.iterdir()}
    expected = {"fit.json", "spectra.csv", "spectra_model_free.csv", "fit_curve.csv"} | {
        f"{n}.{s}" for n in FIGURES for s in ("png", "pdf")}
    assert expected <= names and not any(n.startswith(".") and n != ".porolube-manifest.json" for n in names)
    prov = record["provenance"]
    assert len(prov["input_sha256"]) == 64 and prov["version"] and prov["git_revision"]
    for e in record["elements"]:
        assert e["K_f_stderr_N_per_m"] > 0 and e["nu_stderr_s"] > 0 and e["alpha_stderr"] > 0
    assert record["correlations"]["names"] and len(record["correlations"]["matrix"]) == len(record["correlations"]["names"])
    assert {c["form"] for c in record["criteria"]} >= {"chain", "chain+spring"}
    # every CSV opens with numpy's defaults: the header is line 1
    for name, header in (("spectra.csv", ("omega_rad_s", "storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m",
                                          "loss_factor")),
                         ("spectra_model_free.csv", None),
                         ("fit_curve.csv", ("time_s", "compliance_m_per_N", "model_compliance_m_per_N"))):
        table = np.genfromtxt(out / name, delimiter=",", names=True)
        if header:
            assert table.dtype.names == header
    table = np.genfromtxt(out / "spectra.csv", delimiter=",", names=True)
    assert np.allclose(table["damping_Ns_per_m"], table["loss_N_per_m"] / table["omega_rad_s"], rtol=1e-9)
    from porolube.rheology.models import Chain, FractionalKelvinVoigt

    chain = Chain(FractionalKelvinVoigt(e["K_f_N_per_m"], e["nu_s"], e["alpha"]) for e in record["elements"])
    assert np.allclose(table["storage_N_per_m"], chain.storage(table["omega_rad_s"]), rtol=1e-9)
    curve = np.genfromtxt(out / "fit_curve.csv", delimiter=",", names=True)
    assert np.allclose(curve["model_compliance_m_per_N"], chain.compliance(curve["time_s"]), rtol=1e-9)
    # the model-free spectrum agrees with the fit in storage a decade inside the data band (measured 0.9 %)
    assert record["model_free"]["storage_max_rel_diff_in_band"] < 0.05
    assert "objective        = relative" in proc.stdout and "model-free spectrum" in proc.stdout


def _csv(path: Path, header: str, columns) -> Path:
    rows = "\n".join(",".join(repr(float(v)) for v in row) for row in zip(*columns))
    path.write_text(header + "\n" + rows + "\n")
    return path


def test_displacement_with_a_load_step_per_depth_or_a_force(tmp_path):
    from porolube.rheology.examples import example_creep

    data = example_creep()
    path = _csv(tmp_path / "d.csv", "time_s,displacement_m", (data.time_s, data.compliance * 12.0))
    pinned = json.loads(PINNED.read_text())["numbers"]["elements"]
    for step, suffix in (("0.012 kN/m", "N_per_m2"), ("12 N", "N_per_m")):
        out = tmp_path / suffix
        proc = porolube("fit", str(path), "--load-step", step, "--model", "chain", "--no-plots", "--out", str(out))
        record = json.loads((out / "fit.json").read_text())
        step = record["data"]["load_step_N_per_m" if suffix == "N_per_m2" else "load_step_N"]
        assert proc.returncode == 0 and record["n_elements"] == 2 and step == pytest.approx(12.0)
        assert record["data"]["column"] == ("compliance_m2_per_N" if suffix == "N_per_m2" else "compliance_m_per_N")
        for got, want in zip(record["elements"], pinned):
            assert got[f"K_f_{suffix}"] == pytest.approx(want["K_f_N_per_m"], rel=1e-3)
        assert f"static_stiffness_{suffix}" in record


def test_old_run_creep_csv_columns_are_per_depth(tmp_path):
    from porolube.rheology.examples import example_creep

    data = example_creep()
    path = _csv(tmp_path / "creep.csv", "t_s,D_m,C_m_per_N", (data.time_s, 12 * data.compliance, data.compliance))
    proc = porolube("fit", str(path), "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 0 and "K_f_N_per_m2" in record["elements"][0]
    header = (tmp_path / "o" / "fit_curve.csv").read_text().splitlines()[0]
    assert header == "time_s,compliance_m2_per_N,model_compliance_m2_per_N"


def test_flow_and_jump_sigma_window_fix_and_bounds(tmp_path):
    """A curve with an elastic jump and flow, σ in a column, a time window, a held α and a
    bound: every option reaches the fit and fit.json records it."""
    from porolube.rheology.models import Chain, FractionalKelvinVoigt as FKV

    truth = Chain([FKV(2e5, 1e-3, 0.8), FKV(1e5, 10.0, 1.0)], C0=2e-6, eta=1e8)
    t = np.logspace(-4, 3, 200)
    rng = np.random.default_rng(4)
    C = truth.compliance(t) * (1 + 0.005 * rng.standard_normal(t.size))
    path = _csv(tmp_path / "flow.csv", "time_s,compliance_m_per_N,sd", (t, C, 0.005 * C))
    out = tmp_path / "o"
    proc = porolube("fit", str(path), "--sigma-column", "sd", "--time-window", "1e-4:", "--fix", "alpha_2=1",
                    "--bounds", "nu_1=1e-4:1e-2", "--no-plots", "--out", str(out))
    record = json.loads((out / "fit.json").read_text())
    assert proc.returncode == 0, proc.stderr
    assert record["form"] == "chain+spring+dashpot" and record["objective"]["name"] == "sigma"
    assert record["data"]["sigma_column"] == "sd" and record["data"]["n_fitted"] == 200
    assert record["elements"][1]["fixed"] == ["alpha"] and record["elements"][1]["alpha"] == 1.0
    assert record["terms"]["eta_Ns_per_m"] == pytest.approx(1e8, rel=0.05)
    assert record["terms"]["C0_m_per_N"] == pytest.approx(2e-6, rel=0.05)
    assert "static_stiffness_N_per_m" not in record  # it flows
    assert not any(p.suffix in (".png", ".pdf") for p in out.iterdir())
    window = porolube("fit", str(path), "--time-window", "1e-2:1e2", "--model", "chain+spring+dashpot",
                      "--no-plots", "--out", str(tmp_path / "w"))
    record = json.loads((tmp_path / "w" / "fit.json").read_text())
    assert window.returncode == 0 and record["data"]["n_rows"] == 200 and record["data"]["n_fitted"] < 120
    assert record["data"]["time_window_s"] == [1e-2, 1e2]


def test_a_fit_that_fails_its_checks_writes_everything_and_exits_1(tmp_path):
    t = np.logspace(-6, 3, 120)
    C = 1e-8 * -np.expm1(-t / 0.1) * (1 + 0.2 * np.exp(-np.log(t / 0.3) ** 2))  # an overshoot
    path = _csv(tmp_path / "over.csv", "time_s,compliance_m_per_N", (t, C))
    proc = porolube("fit", str(path), "--no-plots", "--out", str(tmp_path / "o"))
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert proc.returncode == 1 and record["success"] is False and record["monotone"]["monotone"] is False
    assert "check failed: fit: fit refused" in proc.stderr and "not monotone" in proc.stderr
    assert (tmp_path / "o" / "fit_curve.csv").exists() and (tmp_path / "o" / "spectra.csv").exists()


BAD_CSV = [
    ("non-monotonic", "time_s,compliance_m_per_N\n1,1\n3,2\n2,3\n" + "".join(f"{i},{i}\n" for i in range(4, 14)),
     "line 4"),
    ("nan", "time_s,compliance_m_per_N\n" + "".join(f"{i},{i}\n" for i in range(1, 12)) + "nan,2\n", "line 13"),
    ("negative", "time_s,compliance_m_per_N\n" + "".join(f"{i},{i}\n" for i in range(1, 12)) + "12,-1\n", "line 13"),
    ("too few", "time_s,compliance_m_per_N\n" + "".join(f"{i},{i}\n" for i in range(1, 6)), "line 1"),
    ("missing column", "time_s,x\n1,1\n", "line 1"),
    ("empty", "", "line 1"),
    ("displacement without load step", "time_s,displacement_m\n1,1\n", "line 1"),
]


@pytest.mark.parametrize("name, content, line", BAD_CSV, ids=[b[0] for b in BAD_CSV])
def test_bad_csv_exits_2_with_one_line_naming_the_line(tmp_path, capsys, name, content, line):
    from porolube.cli import main

    path = tmp_path / "bad.csv"
    path.write_text(content)
    status = main(["fit", str(path), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert status == 2 and err.startswith("error: ") and "\n" not in err and f"{line}:" in err
    assert not (tmp_path / "o").exists()


def test_bad_csv_through_the_installed_script(tmp_path):
    for name, content, line in (BAD_CSV[0], BAD_CSV[5]):
        path = tmp_path / f"{name}.csv"
        path.write_text(content)
        proc = porolube("fit", str(path), "--out", str(tmp_path / "o"))
        err = proc.stderr.strip()
        assert proc.returncode == 2 and err.startswith("error: ") and "\n" not in err and f"{line}:" in err, name
        assert not (tmp_path / "o").exists()


BAD_OPTIONS = [
    (["--elements", "²"], "--elements"), (["--elements", "٣"], "--elements"), (["--elements", "7"], "--elements"),
    (["--max-elements", "0"], "--max-elements"), (["--max-elements", "x"], "--max-elements"),
    (["--model", "burgers"], "--model"), (["--objective", "log"], "--objective"),
    (["--fix", "alpha_1"], "--fix"), (["--fix", "beta_1=1"], "--fix"), (["--fix", "alpha_1=one"], "--fix"),
    (["--fix", "alpha_1=1,5"], "--fix"), (["--fix", "nu_1=inf"], "--fix"),
    (["--bounds", "nu_1=1"], "--bounds"), (["--bounds", "nu_1=2:1"], "--bounds"), (["--bounds", "nu_1=:"], "--bounds"),
    (["--time-window", "5"], "--time-window"), (["--time-window", "a:b"], "--time-window"),
    (["--time-window", "3:1"], "--time-window"), (["--time-window", "-1:3"], "--time-window"),
    (["--load-step", "-1"], "--load-step"), (["--load-step", "12 Pa"], "--load-step"),
    (["--sigma-column", "sd"], "--sigma-column"), (["--objective", "sigma"], "--objective sigma needs --sigma-column"),
]


@pytest.mark.parametrize("argv, words", BAD_OPTIONS, ids=[" ".join(a) for a, _ in BAD_OPTIONS])
def test_bad_options_exit_2_with_one_line_naming_the_option(tmp_path, capsys, argv, words):
    """In process (the same main() the script runs; the script itself is run below)."""
    from porolube.cli import main
    from porolube.rheology.examples import example_csv_path

    status = main(["fit", str(example_csv_path()), "--no-plots", "--out", str(tmp_path / "o"), *argv])
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert status == 2 and "\n" not in err and words in err and "Traceback" not in captured.out + err, err
    assert not (tmp_path / "o").exists()


def test_bad_options_through_the_installed_script(tmp_path):
    from porolube.rheology.examples import example_csv_path

    for argv, words in (BAD_OPTIONS[0], BAD_OPTIONS[1], BAD_OPTIONS[9], BAD_OPTIONS[15]):
        proc = porolube("fit", str(example_csv_path()), "--no-plots", "--out", str(tmp_path / "o"), *argv)
        err = proc.stderr.strip()
        assert proc.returncode == 2 and "\n" not in err and words in err, err


def test_usage_without_data_and_example_with_data(tmp_path):
    from porolube.rheology.examples import example_csv_path

    assert porolube("fit", "--out", str(tmp_path / "a")).returncode == 2
    proc = porolube("fit", str(example_csv_path()), "--example", "--out", str(tmp_path / "b"))
    assert proc.returncode == 2 and "--example takes no DATA.csv" in proc.stderr


def test_long_files_finish_quickly(tmp_path):
    """1e4 and 1e5 rows (the spectrum and the search run on log-time cells): each well
    within the time issue 10 allows (whole-process figures in docs/performance.md)."""
    from porolube.rheology.models import Chain, FractionalKelvinVoigt as FKV

    truth = Chain([FKV(2e5, 1e-2, 0.7), FKV(1e5, 30.0, 0.9)], C0=1e-6)
    for n in (10_000, 100_000):
        t = np.linspace(1e-3, 1e4, n)
        C = truth.compliance(t) * (1 + 0.01 * np.random.default_rng(n).standard_normal(n))
        path = tmp_path / f"long{n}.csv"
        path.write_text("time_s,compliance_m_per_N\n" + "\n".join(f"{a:.9e},{b:.9e}" for a, b in zip(t, C)) + "\n")
        start = time.perf_counter()
        proc = porolube("fit", str(path), "--no-plots", "--out", str(tmp_path / f"o{n}"), timeout=60)
        elapsed = time.perf_counter() - start
        record = json.loads((tmp_path / f"o{n}" / "fit.json").read_text())
        assert proc.returncode == 0 and record["model_free"]["n_cells"] <= 1000 and elapsed < 30.0, elapsed


if __name__ == "__main__" and "--regen" in sys.argv:
    # regenerates the default objective's numbers; the scaled ones stay those pinned before issue 11
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([str(SCRIPT), "fit", "--example", "--no-plots", "--out", tmp], check=True)
        numbers = _numbers(json.loads((Path(tmp) / "fit.json").read_text()))
    pinned = json.loads(PINNED.read_text())
    pinned["numbers"] = numbers
    PINNED.write_text(json.dumps(pinned, indent=2) + "\n")
    print(f"wrote {PINNED}")
