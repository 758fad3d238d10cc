"""``porolube run`` with a ``[history]``: files, the summary, contact as a result, bad input, SIGTERM.

Every test runs the installed script in a subprocess (as tests/test_cli.py does): a usage
error is one line and exit 2, contact ends a run with exit 0 and status "contact", and SIGTERM
part-way keeps the series computed so far, marked partial, with exit 130.
"""
from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"
SCRIPT = Path(sys.executable).with_name("porolube")
RIGID = CASES / "rigid_nonporous.toml"
COLUMNS = ["t_s", "load_N_per_m", "speed_m_per_s", "h_o_m", "min_film_m", "max_pressure_Pa", "friction_N_per_m"]


def porolube(*args, cwd=None, timeout=300) -> subprocess.CompletedProcess:
    done = subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=timeout, cwd=cwd)
    assert "Traceback" not in done.stdout + done.stderr, done.stdout + done.stderr
    return done


def test_a_stop_to_contact_is_a_result_with_exit_0(tmp_path):
    out = tmp_path / "out"
    done = porolube("run", RIGID, "--out", out, "--no-plots", "--set", "history.kind=start_stop",
                    "--set", "history.contact_film=1 um")
    assert done.returncode == 0, done.stderr
    assert "history start_stop: contact" in done.stdout and "contact at t = " in done.stdout
    record = json.loads((out / "result.json").read_text())
    h = record["history"]
    assert record["status"] == "complete" and h["status"] == "contact"
    assert h["contact_time_s"] > 0 and h["min_film_m"] == pytest.approx(1e-6, rel=2e-3)
    assert h["parameters"]["dwell_s"] == 600.0 and record["analyses"] == ["history"]
    with (out / "history.csv").open() as f:
        rows = list(csv.reader(f))
    assert rows[0][:7] == COLUMNS
    assert float(rows[-1][0]) == pytest.approx(h["contact_time_s"])
    assert (out / "history_snapshots.csv").exists()


def test_a_porous_pad_reports_its_leakage_and_the_pore_fluid_share(tmp_path):
    out = tmp_path / "out"
    done = porolube("run", CASES / "rigid_porous_k1e-14.toml", "--out", out, "--no-plots", "--set",
                    "history.kind=step", "--set", "history.load=650 N/m", "--set", "history.duration=1 s",
                    "--set", "history.time_tol=1e-4")
    assert done.returncode == 0, done.stderr
    with (out / "history.csv").open() as f:
        header = next(csv.reader(f))
    assert "leakage_m2_per_s" in header and "pore_load_share" in header


def _table(tmp_path, text):
    path = tmp_path / "h.csv"
    path.write_text(text)
    return path


@pytest.mark.parametrize("table, words", [
    ("t_s,load_N_per_m,speed_m_per_s\n0,600,0.02\n2,600,0.02\n1,600,0.02\n", "line 4: times must be sorted"),
    ("t_s,load_N_per_m,speed_m_per_s\n0,600,0.02\n1,600,0.02\n1,600,0.02\n", "line 4: duplicate time"),
    ("t_s,load_N_per_m\n0,600\n1,600\n", "line 1: missing column speed_m_per_s"),
    ("t_s,load_N_per_m,speed_m_per_s\n0,600,0.02\n1,-5,0.02\n", "line 3: the load must be ≥ 0"),
    ("t_s,load_N_per_m,speed_m_per_s\n0,600,0.02\n1,600,-0.02\n", "reversing slider"),
    ("t_s,load_N_per_m,speed_m_per_s\n0,600,0.02\n1,abc,0.02\n", "line 3: expected a number"),
])
def test_a_bad_history_table_is_one_line_naming_the_line_and_exit_2(tmp_path, table, words):
    path = _table(tmp_path, table)
    done = porolube("run", RIGID, "--out", tmp_path / "out", "--set", "history.kind=table",
                    "--set", f"history.file={path}")
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and "history.file" in lines[0], done.stderr


@pytest.mark.parametrize("settings, words", [
    (["history.kind=gait", "history.period=0 s"], "history.period: must be in (0"),
    (["history.kind=sine", "history.amplitude=700", "history.frequency=1"], "history.amplitude: must be ≤"),
    (["history.kind=gait", "history.cycles=10000", "history.max_steps=1000"], "history.cycles:"),
    (["history.kind=step", "history.speed=-0.01"], "history.speed: a reversing slider (U < 0) is not supported"),
    (["history.kind=step"], "history.load: kind = \"step\" needs"),
    (["history.kind=table"], "history.file: must name a CSV"),
    (["history.kind=ramp", "history.load=700"], "history.ramp_time: must be set"),
])
def test_bad_history_keys_are_one_line_naming_the_key_and_exit_2(tmp_path, settings, words):
    args = [x for s in settings for x in ("--set", s)]
    done = porolube("run", RIGID, "--out", tmp_path / "out", *args)
    assert done.returncode == 2, done.stdout + done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], done.stderr


def test_a_table_history_runs_with_other_units(tmp_path):
    path = _table(tmp_path, "# a stop and a restart\nt_ms,load_kN_per_m,speed_mm_per_s\n0,0.6,20\n1000,0.6,20\n"
                            "1000,0.6,0\n3000,0.6,0\n4000,0.6,20\n")
    out = tmp_path / "out"
    done = porolube("run", RIGID, "--out", out, "--no-plots", "--set", "history.kind=table",
                    "--set", f"history.file={path.name}", "--set", "history.time_tol=1e-4", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    h = json.loads((out / "result.json").read_text())["history"]
    assert h["status"] == "complete" and h["t_end_s"] == pytest.approx(4.0)
    assert h["parameters"]["rows"] == 5


def test_sigterm_keeps_the_series_marked_partial_and_exits_130(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.Popen([str(SCRIPT), "run", str(RIGID), "--out", str(out), "--no-plots",
                             "--set", "history.kind=sine", "--set", "history.amplitude=30", "--set",
                             "history.frequency=0.5", "--set", "history.cycles=2000", "--set", "history.time_tol=1e-7",
                             "--set", "history.max_steps=5000000"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(6.0)
    proc.send_signal(signal.SIGTERM)
    stdout, stderr = proc.communicate(timeout=120)
    assert "Traceback" not in stdout + stderr
    assert proc.returncode == 130, stdout + stderr
    record = json.loads((out / "result.json").read_text())
    assert record["status"] == "partial" and record["failed_step"]["kind"] == "interrupted"
    assert record["history"]["status"] == "interrupted"
    with (out / "history.csv").open() as f:
        rows = list(csv.reader(f))
    assert len(rows) > 3 and rows[0][:7] == COLUMNS


@pytest.mark.slow
def test_a_sweep_over_history_keys_tabulates_the_film_and_the_contact_time(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text('base = "rigid_nonporous"\nmethod = "history"\n[overrides]\n"history.kind" = "start_stop"\n'
                     '"history.contact_film" = "2 um"\n"history.time_tol" = 1e-4\n'
                     '[grid]\n"history.load" = ["600 N/m", "1200 N/m"]\n')
    done = porolube("sweep", sweep, "--out", tmp_path / "out", "--workers", "0")
    assert done.returncode == 0, done.stdout + done.stderr
    with (tmp_path / "out" / "sweep.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["complete", "complete"]
    t = [float(r["contact_time_s"]) for r in rows]
    assert t[1] < t[0]  # twice the load closes the film sooner
    assert all(float(r["history_min_film_m"]) == pytest.approx(2e-6, rel=2e-3) for r in rows)
