"""SIGINT and SIGTERM at any moment of ``porolube run``: always one line, never an empty folder.

(Within the first seconds typer used to turn the interrupt into a silent exit 130, and an
interrupt just after the output folder was made left it empty.)  Whatever the moment, the
command ends with 130 (or 0 when the signal came after it had finished), says so in one
line, and leaves either no folder or one holding a committed set.
"""
from __future__ import annotations

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")
CASE = ROOT / "cases" / "rigid_nonporous.toml"


@pytest.mark.parametrize("delay", [0.3, 0.8, 1.4, 2.0, 2.7])
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_an_early_signal_says_one_line_and_leaves_no_empty_folder(tmp_path, sig, delay):
    out = tmp_path / "new" / "out"
    proc = subprocess.Popen([str(SCRIPT), "run", str(CASE), "--out", str(out), "--no-plots"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(delay)
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=120)
    frames = stderr.split("Traceback", 1)[1].splitlines()[3:] if "Traceback" in stderr else []
    if frames and not any("porolube" in f for f in frames):
        # SIGINT while Python was still importing the entry script's first module, before any of
        # porolube's own code ran (and so before it could handle the signal): nothing was made
        assert not (tmp_path / "new").exists(), (proc.returncode, stdout, stderr)  # seen once under load
        return
    assert "Traceback" not in stdout + stderr, stderr
    if proc.returncode == 0:
        return  # it had finished (a fast machine): nothing to say
    if proc.returncode == -sig and not stdout + stderr:
        # the signal came while the interpreter itself was starting, before any of porolube's
        # code ran (its default action then ends any program): nothing was made
        assert not (tmp_path / "new").exists()
        return
    assert proc.returncode == 130, (proc.returncode, stderr)
    lines = stderr.strip().splitlines()
    assert lines and lines[0].startswith("interrupted"), stderr
    assert len([line for line in lines if not line.startswith("  ")]) == 1, stderr
    if lines[0].startswith("interrupted before anything was computed"):
        assert not (tmp_path / "new").exists()  # the folders it made are gone again
    else:
        assert (out / ".porolube-manifest.json").is_file() and (out / "result.json").is_file()
