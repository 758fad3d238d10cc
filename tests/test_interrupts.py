"""SIGINT and SIGTERM at random moments of ``porolube run`` (issue 10, "nothing lost").

After an interrupt the output folder holds exactly one consistent set of porolube's files:
either the earlier complete run untouched, or this run's files (complete, or partial and
marked so when the signal came after the steady state), listed by the folder's manifest,
with no staging folder or temporary file left.  An interrupted run never replaces a complete
earlier set: its partial set goes to ``<out>-interrupted`` beside it.  The user's own files
are never touched.
"""
from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")
CASE = ROOT / "cases" / "rigid_nonporous.toml"


def _start(out: Path) -> subprocess.Popen:
    return subprocess.Popen([str(SCRIPT), "run", str(CASE), "--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _consistent(out: Path) -> dict:
    """The folder's manifest, after checking that it lists exactly porolube's files there."""
    names = {p.name for p in out.iterdir()}
    assert not [n for n in names if n.startswith(".porolube-staging") or n.endswith(".tmp")], names
    manifest = json.loads((out / ".porolube-manifest.json").read_text())
    assert manifest["state"] == "complete"
    assert set(manifest["files"]) == names - {".porolube-manifest.json", "user-notes.txt"}
    record = json.loads((out / "result.json").read_text())
    assert record["status"] in ("complete", "partial")
    if record["status"] == "partial":
        assert record["failed_step"]["kind"] == "interrupted"
        assert "steady" in record and (out / "profiles.csv").exists()
    return manifest


OUTCOMES: list[int] = []


@pytest.fixture(scope="module")
def earlier(tmp_path_factory) -> tuple[Path, dict]:
    """A folder holding one complete run, and its files' bytes."""
    out = tmp_path_factory.mktemp("earlier") / "out"
    done = subprocess.run([str(SCRIPT), "run", str(CASE), "--out", str(out)], capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr
    (out / "user-notes.txt").write_text("the user's own file")
    return out, {p.name: p.read_bytes() for p in out.iterdir()}


def _copy(src: Path, dst: Path) -> None:
    dst.mkdir(parents=True)
    for p in src.iterdir():
        (dst / p.name).write_bytes(p.read_bytes())


@pytest.mark.slow
@pytest.mark.parametrize("trial", range(8))
def test_an_interrupted_run_leaves_one_consistent_set(trial, tmp_path, earlier):
    rng = random.Random(trial)
    sig = (signal.SIGINT, signal.SIGTERM)[trial % 2]
    into_earlier = trial % 4 >= 2
    out = tmp_path / "out"
    if into_earlier:
        _copy(earlier[0], out)
    proc = _start(out)
    time.sleep(rng.uniform(0.5, 5.0))  # imports, steady state, creep, fits, figures, the commit
    proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=120)
    OUTCOMES.append(proc.returncode)
    assert "Traceback" not in stdout + stderr, stderr
    assert proc.returncode in (0, 130), (proc.returncode, stderr)
    if not out.exists() or not (out / ".porolube-manifest.json").exists():
        # interrupted before anything was computed, in a fresh folder: nothing of ours is there
        assert not into_earlier and proc.returncode == 130
        assert not out.exists() or not [p for p in out.iterdir() if p.name != "user-notes.txt"]
        return
    _consistent(out)
    if into_earlier:
        assert (out / "user-notes.txt").read_text() == "the user's own file"
        now = {p.name: p.read_bytes() for p in out.iterdir()}
        if proc.returncode == 130:
            # a run that did not complete never replaces a complete set: its partial set goes beside
            assert now == earlier[1], sorted(now)
            beside = out.with_name(out.name + "-interrupted")
            if beside.exists():
                _consistent(beside)
                assert json.loads((beside / "result.json").read_text())["status"] == "partial"
                assert f"this run's partial results are in {beside}" in stderr
            return
        if now == earlier[1]:
            return  # the earlier set, untouched
        assert now["result.json"] != earlier[1]["result.json"]  # else: this run's set, whole


@pytest.mark.slow
def test_the_trials_did_interrupt_runs():
    """The signals above came while runs were going (the trials would prove nothing otherwise)."""
    if len(OUTCOMES) < 8:
        pytest.skip("runs only after the trials")
    assert OUTCOMES.count(130) >= 4, OUTCOMES


def test_a_signal_after_the_command_returned_cannot_take_its_status():
    """Once cli.main has returned, SIGINT and SIGTERM are ignored through the interpreter's
    shutdown (which would otherwise reset them to the default action: status -2, no message;
    seen as a flaky trial above when the signal came just as the run ended)."""
    code = ("import signal, sys; sys.argv = ['porolube', '--version']; from porolube.console import main; "
            "status = main(); print(status, signal.getsignal(signal.SIGINT) is signal.SIG_IGN, "
            "signal.getsignal(signal.SIGTERM) is signal.SIG_IGN)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split()[-3:] == ["0", "True", "True"], done.stdout
