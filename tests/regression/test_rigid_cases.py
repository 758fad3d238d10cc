"""Regression guard for the five rigid reference cases and ``porolube run``.

A same-code guard, not a validation: the numbers in ``rigid_cases.json`` were
produced by this code at the default numerics (reference case files, ΔW/W = 2 %)
and are compared at the named tolerance ``SAME_CODE_REL``.  Regenerate them,
after a deliberate change, with

    .venv/bin/python tests/regression/test_rigid_cases.py --regen
"""
from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
PINNED = HERE / "rigid_cases.json"
#: same code, same machine class: only round-off and LAPACK ordering may differ
SAME_CODE_REL = 1e-6
#: fitted values pass through a least-squares optimiser: a looser same-code tolerance
FIT_REL = 1e-4
CASES = ["rigid_nonporous"] + [f"rigid_porous_k1e-{n}" for n in (16, 15, 14, 13)]


def _numbers(name: str) -> dict:
    from porolube import load_case, run as run_case

    run = run_case(load_case(ROOT / "cases" / f"{name}.toml"))
    e = run.fit_one.chain.elements[0]
    return {
        "h_o_m": run.steady.h_o,
        "load_centre_m": run.steady.load_centre,
        "leakage_m2_per_s": run.steady.leakage,
        "friction_N_per_m": run.steady.friction,
        "stiffness_N_per_m": run.linear.stiffness,
        "damping_Ns_per_m": run.linear.damping,
        "final_compliance_m2_per_N": float(run.creep.C[-1]),
        "fit_K_f_N_per_m": e.K_f,
        "fit_nu_s": e.nu,
        "fit_n_elements": run.fit.n_elements,
    }


@pytest.mark.parametrize("name", CASES)
def test_rigid_case_matches_pinned_numbers(name):
    pinned = json.loads(PINNED.read_text())["cases"][name]
    got = _numbers(name)
    for key, value in pinned.items():
        tol = FIT_REL if key.startswith("fit_") else SAME_CODE_REL
        if key == "fit_n_elements":
            assert got[key] == value == 1
        elif value == 0.0:
            assert got[key] == 0.0, key
        else:
            assert got[key] == pytest.approx(value, rel=tol), key


def test_cli_run_writes_complete_outputs(tmp_path):
    import csv

    from porolube.cli import main

    out = tmp_path / "out"
    rc = main(["run", str(ROOT / "cases" / "rigid_porous_k1e-14.toml"), "--out", str(out),
               "--set", "output.vtu=true"])
    assert rc == 0
    result = json.loads((out / "result.json").read_text())
    pinned = json.loads(PINNED.read_text())["cases"]["rigid_porous_k1e-14"]
    assert result["status"] == "complete"
    assert result["steady"]["h_o_m"] == pytest.approx(pinned["h_o_m"], rel=SAME_CODE_REL)
    assert result["steady"]["load_N_per_m"] == pytest.approx(600.0, rel=1e-12)
    assert result["steady"]["min_film_m"] == pytest.approx(pinned["h_o_m"], rel=SAME_CODE_REL)
    assert result["creep"]["delta_W_N_per_m"] == pytest.approx(12.0, rel=1e-12)
    assert result["linear"]["stiffness_N_per_m2"] == pytest.approx(pinned["stiffness_N_per_m"], rel=SAME_CODE_REL)
    assert result["linear"]["damping_Ns_per_m2"] == pytest.approx(pinned["damping_Ns_per_m"], rel=SAME_CODE_REL)
    assert result["fit"]["n_elements"] == len(result["fit"]["elements"]) == 1
    assert set(result["fit"]["elements"][0]) >= {"K_f_N_per_m2", "nu_s", "alpha"}
    assert len(result["provenance"]["input_sha256"]) == 64
    for name, header in (
        ("profiles.csv", ["x_m", "h_m", "P_Pa"]),
        ("creep.csv", ["time_s", "displacement_m", "compliance_m2_per_N"]),
        # the fitted chain's spectra, their error estimates and where the creep record supports them
        ("spectra.csv", ["omega_rad_s", "storage_N_per_m2", "loss_N_per_m2", "damping_Ns_per_m2", "loss_factor",
                         "storage_N_per_m2_rel_error", "loss_N_per_m2_rel_error", "supported_by_creep"]),
    ):
        rows = list(csv.reader((out / name).read_text().splitlines()))
        assert rows[0] == header  # the header is on line 1
        assert len(rows) > 10
    # the spectra are those of the fitted element: K'(ω → 0) = K_f
    assert float(rows[1][1]) == pytest.approx(result["fit"]["elements"][0]["K_f_N_per_m2"], rel=1e-6)
    import meshio

    vtu = meshio.read(out / "pore_pressure.vtu")
    assert vtu.point_data["pore_pressure"].max() == pytest.approx(result["steady"]["max_pressure_Pa"], rel=1e-12)
    for stem in ("profiles", "pore_pressure", "creep_fit", "storage_loss", "damping"):
        for ext in ("png", "pdf"):
            assert (out / f"{stem}.{ext}").stat().st_size > 1000


def test_cli_unsettled_creep_keeps_what_was_computed(tmp_path):
    """A creep test that does not settle is a solver failure (exit 3), but the steady state,
    the creep curve so far and the direct spectra are kept, marked partial (issue 10)."""
    from porolube.cli import main

    rc = main(["run", str(ROOT / "cases" / "rigid_nonporous.toml"), "--out", str(tmp_path),
               "--set", "numerics.t_end=0.01", "--set", "output.plots=false"])
    assert rc == 3
    record = json.loads((tmp_path / "result.json").read_text())
    assert record["status"] == "partial"
    assert record["failed_step"]["step"] == "creep" and "had not settled" in record["failed_step"]["message"]
    assert "numerics.t_end" in record["failed_step"]["message"]
    assert record["steady"]["h_o_m"] > 0 and (tmp_path / "creep.csv").exists()
    assert record["spectra_route"] == "direct impedance" and (tmp_path / "spectra.csv").exists()


def test_profile_plots_draw_the_steady_state():
    import numpy as np

    from porolube.coupled.rigid import rigid_bearing
    from porolube.coupled.steady import solve_steady
    from porolube.report.bearing_plots import plot_film, plot_pore_pressure, plot_pressure

    b = rigid_bearing(length=25e-3, pad_height=6.25e-3, tilt=40e-6 - 40e-6 / 2.2, viscosity=0.1, speed=0.02,
                      permeability=1e-14, nx=20, ny=6)
    s = solve_steady(b, 600.0)
    ax = plot_pressure(s)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), s.P * 1e-3)
    ax = plot_film(s)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), s.h * 1e6)
    ax = plot_pore_pressure(s, b.pad.pad_mesh)
    assert ax.collections and np.max(s.pore_pressure) == pytest.approx(np.max(s.P), rel=1e-12)


if __name__ == "__main__" and "--regen" in sys.argv:
    data = {
        "about": "same-code regression numbers of the rigid reference cases (default numerics, dW/W = 2 %)",
        "tolerances": {"SAME_CODE_REL": SAME_CODE_REL, "FIT_REL": FIT_REL},
        "cases": {name: _numbers(name) for name in CASES},
    }
    PINNED.write_text(json.dumps(data, indent=2) + "\n")
    print(f"wrote {PINNED}")
