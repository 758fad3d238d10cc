"""A run's figures drawn on two cores (report/parallel.py, issue 14): the same files as drawn in
one process, and nothing left behind when the forked process fails, dies or is interrupted,
or when the command is interrupted or killed while it draws."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from porolube import load_case, run
from porolube.report import parallel
from porolube.report.figures import figure_stems, run_figure_files

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")
COARSE_RIGID = ["numerics.nx=16", "numerics.ny=4", "numerics.time_tol=1e-3"]

needs_fork = pytest.mark.skipif(not parallel.can_fork(), reason="forks only on Linux, single-threaded, 2 cores")


def _gone(pid: int, kill=os.kill) -> bool:
    """No process ``pid`` (with ``kill=os.killpg``: no process in the group ``pid``)."""
    try:
        kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def test_split_balances_the_costs():
    costs = {"a": 3.0, "b": 1.0, "c": 2.0, "d": 2.0, "e": 0.5, "f": 0.5}  # 4.5 + 4.5 is the best split
    mine, theirs = parallel.split(costs)
    assert sorted(mine + theirs) == sorted(costs)
    assert sum(costs[k] for k in mine) == sum(costs[k] for k in theirs) == 4.5
    assert mine == [k for k in costs if k in mine]  # in the given order
    assert parallel.split({"a": 1.0}) == (["a"], [])
    assert parallel.split({"a": 3.0, "b": 2.5, "c": 1.0}) == (["b", "c"], ["a"])  # the costlier part first


@needs_fork
def test_the_forked_process_draws_its_part():
    parent = os.getpid()

    def render(part):
        return {name: str(os.getpid()).encode() for name in part}

    files = parallel.drawn_on_two_cores(render, {"a": 1.0, "b": 1.0, "c": 1.0, "d": 1.0})
    assert sorted(files) == ["a", "b", "c", "d"]
    pids = {int(v) for v in files.values()}
    assert parent in pids and len(pids) == 2
    assert all(_gone(p) for p in pids - {parent})


@needs_fork
@pytest.mark.parametrize("how", ["raises", "dies", "writes garbage"])
def test_a_failed_forked_process_costs_only_time(how):
    parent = os.getpid()

    def render(part):
        if os.getpid() != parent:
            if how == "raises":
                raise RuntimeError("no figure")
            if how == "dies":
                os.kill(os.getpid(), signal.SIGKILL)
            return "not a dict of files"
        return {name: b"here" for name in part}

    files = parallel.drawn_on_two_cores(render, {"a": 1.0, "b": 1.0, "c": 1.0})
    assert files == {"a": b"here", "b": b"here", "c": b"here"}


@needs_fork
def test_an_interrupt_while_drawing_takes_the_forked_process_down(tmp_path):
    parent = os.getpid()
    pid_file = tmp_path / "child.pid"

    def render(part):
        if os.getpid() != parent:
            pid_file.write_text(str(os.getpid()))
            time.sleep(60)
            return {}
        for _ in range(500):
            if pid_file.exists() and pid_file.read_text():
                break
            time.sleep(0.01)
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        parallel.drawn_on_two_cores(render, {"a": 1.0, "b": 1.0})
    assert _gone(int(pid_file.read_text()))


@pytest.mark.parametrize("workers", [None, 1])
def test_run_figure_files_are_those_drawn_in_one_process(workers):
    result = run(load_case(ROOT / "cases" / "rigid_porous_k1e-14.toml", COARSE_RIGID))
    prov = {"version": "test", "date_utc": "2000-01-01T00:00:00Z"}
    files = run_figure_files(result, prov, workers=workers)
    serial = run_figure_files(result, prov, workers=1)
    assert list(files) == [f"{s}.{f}" for s in figure_stems(result) for f in ("png", "pdf")]
    assert list(files) == list(serial)
    for name, data in files.items():
        if name.endswith(".png"):
            assert data == serial[name], name  # the same drawing, byte for byte
        else:
            assert data.startswith(b"%PDF") and abs(len(data) - len(serial[name])) < 64, name  # its date aside


def _forks(pid: int) -> list[int]:
    """The children of ``pid`` that are forks of it (the same command line; not, say, git)."""
    try:
        children = [int(p) for p in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
        own = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return []
    forks = []
    for child in children:
        try:
            if Path(f"/proc/{child}/cmdline").read_bytes() == own:
                forks.append(child)
        except OSError:
            pass
    return forks


@needs_fork
@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs /proc to see the forked process")
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
def test_a_command_stopped_while_it_draws_leaves_no_process(sig, tmp_path):
    """The signal comes once the figure process has been forked; afterwards no process of
    the command's group is left, and (SIGINT, SIGTERM) the folder holds the data, marked."""
    out = tmp_path / "out"
    proc = subprocess.Popen([str(SCRIPT), "run", str(ROOT / "cases" / "rigid_porous_k1e-14.toml"), "--out", str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    forked = []
    deadline = time.monotonic() + 120
    while not forked and proc.poll() is None and time.monotonic() < deadline:
        forked = _forks(proc.pid)
        time.sleep(0.005)
    assert forked, "the command never forked a figure process"
    if sig == signal.SIGINT:
        os.killpg(proc.pid, sig)  # as a terminal's Ctrl-C: the whole group
    else:
        proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=120)
    for _ in range(200):
        if _gone(proc.pid, os.killpg):
            break
        time.sleep(0.01)
    assert _gone(proc.pid, os.killpg), "a process of the command is still running"
    if sig == signal.SIGKILL:
        return
    assert "Traceback" not in stdout + stderr, stderr
    assert proc.returncode == 130, (proc.returncode, stderr)  # drawing takes far longer than the polling
    record = json.loads((out / "result.json").read_text())
    assert record["status"] == "partial" and record["failed_step"]["kind"] == "interrupted"
    assert not list(out.glob("*.png")) and (out / "creep.csv").exists()
