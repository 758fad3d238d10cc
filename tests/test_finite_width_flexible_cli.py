"""A finite flexible pad through the installed ``porolube`` command (docs/finite-width.md, "Flexible pads").

* ``porolube run cases/flexible_porous_k1e-15.toml --set geometry.width=25mm --set operation.load=15N``
  (on a coarser mesh here) writes h_o, K (N/m) and B (N·s/m) with the outputs of a finite rigid pad,
  the plane flexible companion, the creep test (C in m/N), its fit and spectra (N/m) and the error
  estimates of them all; the numbers equal the in-process solve;
* ``--method harmonic`` writes the direct impedance K*(ω) in N/m, starting at the static stiffness,
  with its estimates;
* the load curve, a table history and --accuracy on a finite flexible pad are one line naming the
  option or key, exit 2.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from porolube.coupled.flexible_width import (finite_flexible_bearing_from_case, flexible_width_linear,
                                             solve_flexible_width_steady)
from porolube.io.case import load_case

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")
CASE = ROOT / "cases" / "flexible_porous_k1e-15.toml"
FINITE = ("--set", "geometry.width=25mm", "--set", "operation.load=15N")
COARSE = ("--set", "numerics.nx=40", "--set", "numerics.ny=12")  # 8 x 4 x 3 cells: the CLI path, quickly


def porolube_cli(*args):
    return subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=600)


def test_run_writes_the_finite_flexible_pad(tmp_path):
    out = tmp_path / "out"
    done = porolube_cli("run", CASE, *FINITE, *COARSE, "--no-plots", "--out", out)
    assert done.returncode == 0, done.stderr
    record = json.loads((out / "result.json").read_text())
    s, lin = record["steady"], record["linear"]
    case = load_case(CASE, [FINITE[1], FINITE[3], COARSE[1], COARSE[3]])
    b = finite_flexible_bearing_from_case(case)
    r = solve_flexible_width_steady(b, 15.0)
    ln = flexible_width_linear(b, r)
    assert s["load_N"] == pytest.approx(15.0, rel=1e-9) and s["width_m"] == 0.025
    assert s["h_o_m"] == pytest.approx(r.h_o, rel=1e-9)
    assert lin["stiffness_N_per_m"] == pytest.approx(ln.stiffness, rel=1e-7)
    assert lin["damping_Ns_per_m"] == pytest.approx(ln.damping, rel=1e-7)
    assert s["max_deflection_m"] > s["h_o_m"] > 0
    assert s["inlet_flow_m3_per_s"] == pytest.approx(s["outlet_flow_m3_per_s"] + s["side_flow_m3_per_s"]
                                                     + s["leakage_m3_per_s"], rel=1e-8)
    assert record["companions"]["plane"]["load_N_per_m"] == pytest.approx(600.0, rel=1e-10)
    assert "stiffness_N_per_m2" not in lin
    creep = record["creep"]
    assert creep["success"] and creep["delta_W_N"] == pytest.approx(0.3) and creep["final_compliance_m_per_N"] > 0
    assert record["fit"]["success"] and record["fit"]["static_stiffness_N_per_m"] > 0
    for key in ("steady.h_o_m", "linear.stiffness_N_per_m", "linear.damping_Ns_per_m",
                "creep.final_compliance_m_per_N"):
        assert 0 < record["accuracy"]["estimates"][key] < 0.5
    assert len(record["accuracy"]["estimates"]["spectra.storage_N_per_m"]) == 201
    assert (out / "creep.csv").read_text().splitlines()[0] == "time_s,displacement_m,compliance_m_per_N"
    header = (out / "spectra.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["omega_rad_s", "storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m"]
    assert "storage_N_per_m_rel_error" in header
    assert (out / "film_map.csv").read_text().splitlines()[0] == "x_m,z_m,h_m,P_Pa"
    # its estimates above 2 % advise a finer mesh, not the --accuracy it refuses
    warning = [line for line in done.stderr.splitlines() if "error estimates above" in line]
    assert warning and "numerics.nx" in warning[0] and "--accuracy 1%" not in warning[0]


def test_numerics_nx_and_ny_refine_the_3d_pad_in_proportion():
    from porolube.coupled.flexible_width import FLEXIBLE_CELLS_X, FLEXIBLE_CELLS_Y, flexible_cells

    assert flexible_cells(load_case(CASE, [FINITE[1], FINITE[3]]))[::2] == (FLEXIBLE_CELLS_X, FLEXIBLE_CELLS_Y)
    fine = flexible_cells(load_case(CASE, [FINITE[1], FINITE[3], "numerics.nx=160", "numerics.ny=48"]))
    assert fine[0] == 2 * FLEXIBLE_CELLS_X and fine[2] == 2 * FLEXIBLE_CELLS_Y


def test_the_direct_impedance_of_a_finite_flexible_pad(tmp_path):
    out = tmp_path / "out"
    done = porolube_cli("run", CASE, *FINITE, *COARSE, "--method", "harmonic", "--no-plots", "--out", out)
    assert done.returncode == 0, done.stderr
    record = json.loads((out / "result.json").read_text())
    direct = record["harmonic"]["direct"]
    # K*(ω → 0) is the static stiffness, in N/m (a finite pad's totals)
    assert direct["static_storage_N_per_m"] == pytest.approx(record["linear"]["stiffness_N_per_m"], rel=1e-3)
    assert "static_storage_N_per_m2" not in direct and record["spectra_route"] == "direct impedance"
    estimates = record["accuracy"]["estimates"]
    assert len(estimates["harmonic.direct.storage_N_per_m"]) == 201 == len(estimates["spectra.loss_N_per_m"])
    header = (out / "spectra_direct.csv").read_text().splitlines()[0].split(",")
    assert header[:4] == ["omega_rad_s", "storage_N_per_m", "loss_N_per_m", "damping_Ns_per_m"]


@pytest.mark.parametrize("args, start", [
    (("--set", "history.kind=table", "--set", "history.file=h.csv"), "history.kind"),
    (("--load-curve",), "geometry.width:"),
    (("--accuracy", "1%"), "numerics.accuracy:"),
])
def test_what_a_finite_flexible_pad_does_not_have_is_refused(args, start, tmp_path):
    done = porolube_cli("run", CASE, *FINITE, *args, "--no-plots", "--out", tmp_path / "out")
    assert done.returncode == 2, done.stderr
    line = done.stderr.strip()
    assert "\n" not in line and start in line, line
    assert ("not available yet" in line or "in this version" in line) and "Traceback" not in done.stderr
