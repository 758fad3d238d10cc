"""``geometry.width`` through the installed ``porolube`` command, ``porolube.run`` and a sweep.

* ``porolube run ... --set geometry.width=25mm --set operation.load=15N`` writes the finite
  pad's totals (load in N, K in N/m, B in N·s/m, where the maximum pressure sits, the side
  flow), the film map and its figure; the numbers equal the in-process run and the sine
  series (docs/validation.md, "Finite-width rigid slider");
* a bad width, a per-depth load on a finite pad, a finite flexible pad, or an analysis a
  finite pad does not have yet is one line naming the key, exit 2;
* a porous finite pad runs, and what leaks into it balances the film's flows;
* a plane case is unchanged: same hash, no width in its written case.toml;
* a sweep over geometry.width runs and its rows equal single runs.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import porolube
from porolube.analysis.sweep import run_sweep
from porolube.io.case import case_hash, load_case, reference_case
from porolube.io.sweep_file import load_sweep
from porolube.io.sweep_table import read_table

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")
PLANE = ROOT / "cases" / "rigid_nonporous.toml"
SQUARE = ROOT / "examples" / "finite_width" / "square_pad.toml"
FINITE = ("--set", "geometry.width=25mm", "--set", "operation.load=15N")


def porolube_cli(*args, cwd=None):
    return subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=300, cwd=cwd)


def test_run_writes_the_finite_pad_totals_and_its_figure(tmp_path):
    out = tmp_path / "out"
    done = porolube_cli("run", PLANE, *FINITE, "--out", out)
    assert done.returncode == 0, done.stderr
    record = json.loads((out / "result.json").read_text())
    s, lin = record["steady"], record["linear"]
    assert s["load_N"] == pytest.approx(15.0, rel=1e-10)
    assert s["width_m"] == 0.025
    assert s["h_o_m"] == pytest.approx(11.9696e-6, rel=1e-4)  # the sine series: 11.96961 µm
    assert lin["stiffness_N_per_m"] == pytest.approx(2.290408e6, rel=1e-4)
    assert lin["damping_Ns_per_m"] == pytest.approx(2 * 0.025 * 15.0 / (40e-6 * (1 - 1 / 2.2) * 0.02), rel=1e-9)
    assert s["max_pressure_z_m"] == pytest.approx(0.0125, rel=1e-9)
    assert s["inlet_flow_m3_per_s"] == pytest.approx(s["outlet_flow_m3_per_s"] + s["side_flow_m3_per_s"], rel=1e-9)
    assert s["leakage_m3_per_s"] == 0.0
    assert record["companions"]["plane"]["load_N_per_m"] == pytest.approx(600.0, rel=1e-10)
    assert "stiffness_N_per_m2" not in lin and "creep" not in record
    assert (out / "width_pressure.png").stat().st_size > 10_000 and (out / "film_map.csv").exists()
    header = (out / "film_map.csv").read_text().splitlines()[0]
    assert header == "x_m,z_m,h_m,P_Pa"
    # the written case.toml runs again to the same numbers
    again = porolube.run(load_case(out / "case.toml"))
    assert again.steady.h_o == pytest.approx(s["h_o_m"], rel=1e-12)


def test_run_api_and_the_example_case_agree():
    via_overrides = porolube.run(load_case(PLANE, ["geometry.width=25mm", "operation.load=15 N"]))
    example = porolube.run(load_case(SQUARE))
    assert example.status == "complete" and example.steady.h_o == pytest.approx(via_overrides.steady.h_o, rel=1e-12)
    assert example.linear.stiffness == pytest.approx(via_overrides.linear.stiffness, rel=1e-12)
    assert example.timings.total < 3.0  # the benchmark holds the speed target; this is a sanity bound


@pytest.mark.parametrize("settings, start", [
    (["geometry.width=0mm", "operation.load=15N"], "geometry.width: must be > 0 m"),
    (["geometry.width=-25mm", "operation.load=15N"], "geometry.width: must be > 0 m"),
    (["geometry.width=25s", "operation.load=15N"], "geometry.width: expected a length"),
    (["geometry.width=0.1mm", "operation.load=15N"], "geometry.width: must be in [0.05, 100] × geometry.length"),
    (["geometry.width=10m", "operation.load=15N"], "geometry.width: must be in [0.05, 100] × geometry.length"),
    (["geometry.width=25mm"], "operation.load: a finite pad (geometry.width = \"25mm\") carries a force in N"),
    (["geometry.width=25mm", "operation.load=600N/m"], "operation.load: a finite pad"),
    (["geometry.width=25mm", "operation.load=15N", "pad.kind=flexible", "pad.saturated=false"],
     "geometry.width: a finite flexible pad is saturated in this version"),
])
def test_bad_widths_and_loads_are_one_line_exit_2(settings, start, tmp_path):
    args = [a for s in settings for a in ("--set", s)]
    done = porolube_cli("run", PLANE, *args, "--no-plots", "--out", tmp_path / "out")
    assert done.returncode == 2, done.stderr
    line = done.stderr.strip()
    assert "\n" not in line and start in line, line
    assert "Traceback" not in done.stderr


def test_an_analysis_a_finite_pad_does_not_have_is_refused(tmp_path):
    done = porolube_cli("run", SQUARE, "--method", "harmonic", "--no-plots", "--out", tmp_path / "out")
    assert done.returncode == 2 and "geometry.width:" in done.stderr and "not available yet" in done.stderr


def test_a_plane_case_is_unchanged():
    plane = reference_case("rigid_nonporous")
    assert plane.geometry.width is None and "width" not in plane.to_dict()["geometry"]
    assert load_case(PLANE) == plane and case_hash(load_case(PLANE)) == case_hash(plane)
    assert load_case(PLANE, ["geometry.width=inf"]).geometry.width is None
    assert "width" not in plane.to_toml_text()


def test_a_sweep_over_the_width(tmp_path):
    spec_path = tmp_path / "w.toml"
    spec_path.write_text(f'base = "{SQUARE}"\nmethod = "creep"\n[grid]\n"geometry.width" = ["12.5 mm", "50 mm"]\n')
    summary = run_sweep(load_sweep(spec_path), tmp_path / "out", workers=1)
    assert summary.failed == 0
    table = read_table(tmp_path / "out")
    rows = [dict(zip(table, values)) for values in zip(*table.values())]
    assert [r["status"] for r in rows] == ["complete", "complete"]
    for row in rows:
        single = porolube.run(load_case(SQUARE, [f"geometry.width={row['geometry.width_m']!r}"]))
        assert row["h_o_m"] == pytest.approx(single.steady.h_o, rel=1e-12)
        # the table's stiffness and damping are per unit depth: a finite pad's totals over its width
        assert row["stiffness_N_per_m2"] == pytest.approx(single.linear.stiffness / row["geometry.width_m"], rel=1e-12)


def test_a_porous_finite_pad_runs_and_leaks(tmp_path):
    out = tmp_path / "out"
    done = porolube_cli("run", SQUARE, "--set", "pad.permeability=1e-14 m^2", "--no-plots", "--out", out)
    assert done.returncode == 0, done.stderr
    s = json.loads((out / "result.json").read_text())["steady"]
    assert s["leakage_m3_per_s"] > 0 and s["h_o_m"] < 11.9696e-6
    assert s["inlet_flow_m3_per_s"] == pytest.approx(
        s["outlet_flow_m3_per_s"] + s["side_flow_m3_per_s"] + s["leakage_m3_per_s"], rel=1e-9)


def test_a_width_sweep_with_the_harmonic_method_is_refused_up_front(tmp_path):
    spec = tmp_path / "h.toml"
    spec.write_text(f'base = "{SQUARE}"\n[grid]\n"geometry.width" = ["12.5 mm", "50 mm"]\n')
    done = porolube_cli("sweep", spec, "--out", tmp_path / "out", "--workers", "1")
    assert done.returncode == 2 and done.stderr.count("\n") == 1, done.stderr
    assert 'method: a finite pad (geometry.width set)' in done.stderr and not (tmp_path / "out").exists()


def test_vtu_on_a_finite_pad_applies():
    # a finite pad writes film.vtu (and a porous one pad_steady.vtu): output.vtu is not "ignored"
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for extra in ([], ["pad.permeability=1e-14 m^2"]):
            load_case(SQUARE, extra + ["output.vtu=true"])
    assert not [w for w in caught if "output.vtu" in str(w.message)]
