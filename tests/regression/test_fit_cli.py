"""``porolube fit`` (and ``--example``): the bundled example, the output files and bad input.

Two checks on the bundled example (porolube/data/example_creep.csv):

* recovery: the fit finds the chain the example was made from (stated in
  porolube.rheology.examples) to the issue's tolerances ``RECOVERY`` — a
  verification that the example is a fair one;
* same-code guard: the fitted numbers equal those pinned in ``fit_cli.json`` to
  ``FIT_REL`` (they pass through an optimiser; round-off and BLAS ordering only).

Regenerate the pinned numbers, after a deliberate change, with

    .venv/bin/python tests/regression/test_fit_cli.py --regen
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pytest

from porolube.cli import main

HERE = Path(__file__).resolve().parent
PINNED = HERE / "fit_cli.json"
FIT_REL = 1e-4
RECOVERY = {"K_rel": 0.03, "nu_rel": 0.10, "alpha_abs": 0.02}
SPECTRA_COLUMNS = "omega_rad_s,storage_N_per_m,loss_N_per_m,damping_Ns_per_m"


def _numbers(record: dict) -> dict:
    return {
        "n_elements": record["n_elements"],
        "elements": [{k: e[k] for k in ("K_f_N_per_m", "nu_s", "alpha")} for e in record["elements"]],
        "static_stiffness_N_per_m": record["static_stiffness_N_per_m"],
        "rms_residual": record["rms_residual"],
        "bic": [c["bic"] for c in record["criteria"]],
    }


@pytest.fixture(scope="module")
def demo(tmp_path_factory):
    out = tmp_path_factory.mktemp("demo")
    status = main(["fit", "--example", "--out", str(out)])
    return status, out, json.loads((out / "fit.json").read_text())


def test_shipped_example_is_what_the_package_makes():
    from porolube.rheology.examples import example_csv_path, example_csv_text

    assert example_csv_path().read_text() == example_csv_text()


def test_demo_recovers_the_stated_chain(demo):
    from porolube.rheology.examples import EXAMPLE_CHAIN

    status, _, record = demo
    assert status == 0 and record["success"] and record["n_elements"] == 2
    for got, want in zip(record["elements"], EXAMPLE_CHAIN.sorted()):
        assert got["K_f_N_per_m"] == pytest.approx(want.K_f, rel=RECOVERY["K_rel"])
        assert got["nu_s"] == pytest.approx(want.nu, rel=RECOVERY["nu_rel"])
        assert abs(got["alpha"] - want.alpha) <= RECOVERY["alpha_abs"]


def test_demo_matches_pinned_numbers(demo):
    pinned = json.loads(PINNED.read_text())
    assert pinned["tolerances"]["FIT_REL"] == FIT_REL
    got, want = _numbers(demo[2]), pinned["numbers"]
    assert got["n_elements"] == want["n_elements"]
    for g, w in zip(got["elements"], want["elements"]):
        for key in w:
            assert g[key] == pytest.approx(w[key], rel=FIT_REL), key
    for key in ("static_stiffness_N_per_m", "rms_residual"):
        assert got[key] == pytest.approx(want[key], rel=FIT_REL), key
    # BIC = m ln(rss/m) + k ln m: a relative change FIT_REL in rss moves it by m·FIT_REL
    assert np.allclose(got["bic"], want["bic"], rtol=0, atol=300 * FIT_REL)


def test_demo_writes_the_files_with_provenance(demo):
    _, out, record = demo
    names = {p.name for p in out.iterdir()}
    expected = {"fit.json", "spectra.csv", "spectra_model_free.csv"} | {
        f"{n}.{s}" for n in ("creep_fit", "storage_loss", "damping") for s in ("png", "pdf")
    }
    # no temporary file is left behind; the folder's manifest is the one hidden file
    assert expected <= names and not any(n.startswith(".") and n != ".porolube-manifest.json" for n in names)
    prov = record["provenance"]
    assert len(prov["input_sha256"]) == 64 and prov["version"] and prov["git_revision"]
    for e in record["elements"]:
        assert e["K_f_stderr_N_per_m"] > 0 and e["nu_stderr_s"] > 0 and e["alpha_stderr"] > 0
    for name in ("spectra.csv", "spectra_model_free.csv"):
        lines = [ln for ln in (out / name).read_text().splitlines() if not ln.startswith("#")]
        assert lines[0] == SPECTRA_COLUMNS
        table = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
        assert table[0, 0] == pytest.approx(1e-4) and table[-1, 0] == pytest.approx(1e6)
        assert np.allclose(table[:, 3], table[:, 2] / table[:, 0], rtol=1e-9)  # B = K''/ω
    # the fitted chain's table is the chain's own view
    from porolube.rheology.models import Chain, FractionalKelvinVoigt

    chain = Chain(FractionalKelvinVoigt(e["K_f_N_per_m"], e["nu_s"], e["alpha"]) for e in record["elements"])
    lines = [ln for ln in (out / "spectra.csv").read_text().splitlines() if not ln.startswith("#")]
    table = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    assert np.allclose(table[:, 1], chain.storage(table[:, 0]), rtol=1e-9)
    # the model-free spectrum agrees with the fit in storage within the data band (measured 2.1 %)
    assert record["model_free"]["storage_max_rel_diff_in_band"] < 0.05


def test_plots_draw_the_fit_and_the_model_free_spectrum():
    from porolube.report import rheology_plots as rp
    from porolube.rheology.examples import example_creep
    from porolube.rheology.fitting import fit_chain, log_time_weights
    from porolube.rheology.spectrum import retardation_spectrum

    data = example_creep()
    fit = fit_chain(data.time_s, data.compliance_m_per_N, 2)
    free = retardation_spectrum(data.time_s, data.compliance_m_per_N, weights=np.sqrt(log_time_weights(data.time_s)))
    omega = np.logspace(-3, 5, 50)
    ax = rp.plot_storage_loss(fit, free, omega)
    ys = [line.get_ydata() for line in ax.get_lines()]
    assert np.allclose(ys[0], fit.chain.storage(omega)) and np.allclose(ys[1], fit.chain.loss(omega))
    assert np.allclose(ys[2], free.storage(omega)) and np.allclose(ys[3], free.loss(omega))
    ax = rp.plot_damping(fit, omega=omega)
    assert np.allclose(ax.get_lines()[0].get_ydata(), fit.chain.damping(omega))
    ax = rp.plot_residuals(fit)
    assert np.allclose(ax.get_lines()[0].get_ydata(), 100 * fit.residuals / data.compliance_m_per_N.max())
    import matplotlib.pyplot as plt

    plt.close("all")


def test_fit_of_displacement_data_with_load_step(tmp_path, capsys):
    from porolube.rheology.examples import example_creep

    data = example_creep()
    rows = "\n".join(f"{t!r},{c * 12.0!r}" for t, c in zip(data.time_s.tolist(), data.compliance_m_per_N.tolist()))
    path = tmp_path / "d.csv"
    path.write_text("time_s,displacement_m\n" + rows + "\n")
    status = main(["fit", str(path), "--elements", "2", "--load-step", "0.012 kN/m", "--out", str(tmp_path / "o")])
    record = json.loads((tmp_path / "o" / "fit.json").read_text())
    assert status == 0 and record["n_elements"] == 2
    assert record["provenance"]["load_step_N_per_m"] == pytest.approx(12.0)
    pinned = json.loads(PINNED.read_text())["numbers"]["elements"]
    for got, want in zip(record["elements"], pinned):
        assert got["K_f_N_per_m"] == pytest.approx(want["K_f_N_per_m"], rel=1e-3)
    assert "[[Variables]]" in capsys.readouterr().out


def test_fit_that_cannot_represent_the_data_exits_1(tmp_path, capsys):
    t = np.logspace(-6, 3, 120)
    C = 1e-8 * -np.expm1(-t / 0.1) * (1 + 0.2 * np.exp(-np.log(t / 0.3) ** 2))  # overshoot
    path = tmp_path / "over.csv"
    path.write_text("time_s,compliance_m_per_N\n" + "\n".join(f"{a!r},{b!r}" for a, b in zip(t.tolist(), C.tolist())))
    status = main(["fit", str(path), "--out", str(tmp_path / "o")])
    assert status == 1
    assert json.loads((tmp_path / "o" / "fit.json").read_text())["success"] is False
    assert "not monotone" in capsys.readouterr().err


BAD = [
    ("non-monotonic", "time_s,compliance_m_per_N\n1,1\n3,2\n2,3\n", "line 4"),
    ("duplicate", "time_s,compliance_m_per_N\n1,1\n1,2\n", "line 3"),
    ("nan", "time_s,compliance_m_per_N\n1,1\nnan,2\n", "line 3"),
    ("inf", "# c\ntime_s,compliance_m_per_N\n1,inf\n", "line 3"),
    ("negative", "time_s,compliance_m_per_N\n1,-1\n", "line 2"),
    ("too few", "time_s,compliance_m_per_N\n" + "".join(f"{i},{i}\n" for i in range(1, 6)), "line 1"),
    ("missing column", "time_s,x\n1,1\n", "line 1"),
    ("empty", "", "line 1"),
    ("unparsable", "time_s,compliance_m_per_N\n1,one\n", "line 2"),
    ("displacement without load step", "time_s,displacement_m\n1,1\n", "line 1"),
]


@pytest.mark.parametrize("name, content, line", BAD, ids=[b[0] for b in BAD])
def test_bad_csv_exits_2_with_one_line_naming_the_line(tmp_path, capsys, name, content, line):
    path = tmp_path / "bad.csv"
    path.write_text(content)
    status = main(["fit", str(path), "--out", str(tmp_path / "o")])
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert err.startswith("error: ") and "\n" not in err and f"{line}:" in err
    assert "Traceback" not in err and not (tmp_path / "o").exists()


@pytest.mark.parametrize("argv, words", [(["--elements", "7"], "--elements"), (["--load-step", "-1"], "--load-step")])
def test_bad_options_exit_2(tmp_path, capsys, argv, words):
    from porolube.rheology.examples import example_csv_path

    status = main(["fit", str(example_csv_path()), "--out", str(tmp_path / "o"), *argv])
    assert status == 2 and words in capsys.readouterr().err


if __name__ == "__main__" and "--regen" in sys.argv:
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        assert main(["demo", "--out", tmp]) == 0
        record = json.loads((Path(tmp) / "fit.json").read_text())
    PINNED.write_text(json.dumps({
        "about": "same-code regression numbers of `porolube demo` (the bundled example creep curve)",
        "tolerances": {"FIT_REL": FIT_REL},
        "numbers": _numbers(record),
    }, indent=2) + "\n")
    print(f"wrote {PINNED}")
