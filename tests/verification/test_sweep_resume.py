"""Kill a running ``porolube sweep`` (SIGTERM), resume it, and prove nothing was lost or done twice (issue 15).

The installed ``porolube`` script runs 12 rigid creep cases on a LocalCluster of 2 workers.
Once 3 cases are recorded it gets SIGTERM; it must stop cleanly (exit 130, its worker
processes gone, the table of what finished written).  The same command then resumes, and:

* every case was computed exactly once: each attempt log holds one ``finish`` line, and a
  case finished before the kill was never started again (one ``start`` line);
* no finished case's files changed (bytes and modification times);
* the final table is complete: 12 rows, all ``complete``.
"""
from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from porolube.io.folder import read_manifest
from porolube.io.sweep_table import read_json_lines, read_records, read_table

ROOT = Path(__file__).resolve().parents[2]
SWEEP = '''base = "rigid_nonporous"
method = "creep"
frequencies_hz = [1]
[grid]
"operation.load" = {start = "400 N/m", stop = "950 N/m", num = 12}
'''


def _script() -> str:
    script = Path(sys.executable).parent / "porolube"
    if not script.exists():  # pragma: no cover - an environment without the console script
        pytest.skip("the porolube script is not installed next to this Python")
    return str(script)


def _env() -> dict:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), *filter(None, [env.get("PYTHONPATH")])])
    return env


def _children(pid: int) -> list[int]:
    out = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            out.append(int(stat.parent.name))
    return out


def _snapshot(out: Path) -> dict[str, tuple[str, int]]:
    """Every file of every committed case folder: (SHA-256, mtime in ns)."""
    files = {}
    for folder in (out / "cases").iterdir():
        if read_manifest(folder).get("state") != "complete":
            continue
        for f in folder.iterdir():
            if f.is_file():
                files[str(f.relative_to(out))] = (hashlib.sha256(f.read_bytes()).hexdigest(), f.stat().st_mtime_ns)
    return files


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads the process table from /proc")
def test_sigterm_then_resume(tmp_path):
    sweep = tmp_path / "loads.toml"
    sweep.write_text(SWEEP)
    out = tmp_path / "out"
    command = [_script(), "sweep", str(sweep), "--out", str(out), "--workers", "2"]
    with open(tmp_path / "first.log", "w") as log:
        proc = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=_env(), cwd=tmp_path)
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and proc.poll() is None:
            lines, _ = read_json_lines(out / "records.jsonl")
            if len(lines) >= 3:
                break
            time.sleep(0.05)
        assert proc.poll() is None, (tmp_path / "first.log").read_text()
        workers = _children(proc.pid)
        assert len(workers) >= 2  # the worker processes (and multiprocessing's resource tracker)
        proc.send_signal(signal.SIGTERM)
        assert proc.wait(timeout=90) == 130
    first = (tmp_path / "first.log").read_text()
    assert "interrupted: " in first and "Traceback" not in first
    deadline = time.monotonic() + 15  # multiprocessing's resource tracker leaves a moment after its parent
    while time.monotonic() < deadline and any(Path(f"/proc/{p}").exists() for p in workers):
        time.sleep(0.1)
    assert [p for p in workers if Path(f"/proc/{p}").exists()] == []  # the cluster went with it

    finished = _snapshot(out)
    finished_cases = {Path(k).parts[1] for k in finished}
    table = read_table(out)
    assert len(table["status"]) == 12 and "pending" in table["status"]  # the kill left work to resume
    assert table["status"].count("complete") >= 3

    second = subprocess.run(command, capture_output=True, text=True, env=_env(), cwd=tmp_path, timeout=300)
    assert second.returncode == 0, second.stdout + second.stderr
    assert "Traceback" not in second.stdout + second.stderr

    attempts = {p.stem[:16]: [a["event"] for a in read_json_lines(p)[0]] for p in (out / "attempts").iterdir()}
    assert len(attempts) == 12
    for case, events in attempts.items():
        assert events.count("finish") == 1, (case, events)  # computed exactly once
        if case in finished_cases:
            assert events == ["start", "finish"], (case, events)  # never started again
    assert {k: v for k, v in _snapshot(out).items() if k in finished} == finished  # nothing finished changed
    table = read_table(out)
    assert table["status"] == ["complete"] * 12
    records, torn = read_records(out)
    assert torn == 0 and set(records) == set(table["case_hash"])
    assert [round(w) for w in table["operation.load_N_per_m"]] == [400 + 50 * i for i in range(12)]
