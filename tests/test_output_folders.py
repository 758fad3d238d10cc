"""Nothing lost, nothing misreported: output folders under faults and misuse (the installed command).

* a full disk or a file-size limit: one line naming the folder and the bytes needed, exit 5,
  the folder unchanged and the computed files kept in a folder the line names;
* a folder written by another command (a run's, for ``porolube fit``) is refused unless
  ``--force``; a non-empty folder porolube did not make is refused unless ``--force``;
  files porolube did not write beside its own are named in a warning;
* two commands never write one folder at once: the second gets a one-line refusal;
* each ``porolube demo`` variant writes its own folder;
* ``--out`` with a line break, and case values no mesh takes, are exit 2 naming the option or key;
* ``porolube sweep --scheduler`` with a bad or silent address is exit 2 naming ``--scheduler``,
  within the connect timeout (``--scheduler-timeout``).
"""
from __future__ import annotations

import fcntl
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = Path(sys.executable).with_name("porolube")
CASE = ROOT / "cases" / "rigid_nonporous.toml"
EXIT_NO_SPACE = 5


def porolube(*args, cwd=None, timeout=300, preexec_fn=None) -> subprocess.CompletedProcess:
    return subprocess.run([str(SCRIPT), *map(str, args)], capture_output=True, text=True, timeout=timeout, cwd=cwd,
                          preexec_fn=preexec_fn)


def one_line(text: str) -> str:
    lines = [line for line in text.strip().splitlines() if not line.startswith("warning:")]
    assert len(lines) == 1, text
    assert "Traceback" not in text
    return lines[0]


def snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


@pytest.fixture(scope="module")
def a_run(tmp_path_factory) -> Path:
    """A folder holding one complete ``porolube run`` (no figures)."""
    out = tmp_path_factory.mktemp("run") / "out"
    done = porolube("run", CASE, "--out", out, "--no-plots")
    assert done.returncode == 0, done.stderr
    return out


def copy_of(folder: Path, to: Path) -> Path:
    to.mkdir(parents=True)
    for p in folder.iterdir():
        (to / p.name).write_bytes(p.read_bytes())
    return to


# --------------------------------------------------------------------------- a full disk, a file-size limit

def _file_size_limit(limit: int):
    def apply():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, resource.RLIM_INFINITY))
    return apply


def test_a_file_size_limit_is_one_line_exit_5_and_the_results_are_kept(tmp_path, a_run):
    out = copy_of(a_run, tmp_path / "out")
    before = snapshot(out)
    done = porolube("run", CASE, "--out", out, preexec_fn=_file_size_limit(65536))  # figures exceed 64 KiB
    assert done.returncode == EXIT_NO_SPACE, done.stderr
    line = one_line(done.stderr)
    assert line.startswith(f"error: cannot write the results into {out}: a file-size limit of 65536 bytes"), line
    needed = int(line.split("they need ")[1].split(" bytes")[0])
    assert needed > 65536
    assert snapshot(out) == before  # the earlier complete set, untouched
    kept = Path(line.split("the computed results are kept in ")[1].split(" (")[0])
    try:
        record = json.loads((kept / "result.json").read_text())
        assert record["status"] == "complete" and (kept / "creep.csv").is_file()
        assert all(p.stat().st_size <= 65536 for p in kept.iterdir())
    finally:
        for p in kept.iterdir():
            p.unlink()
        kept.rmdir()


def test_fit_under_a_file_size_limit_is_exit_5(tmp_path):
    done = porolube("fit", "--example", "--out", tmp_path / "fit", preexec_fn=_file_size_limit(4096))
    assert done.returncode == EXIT_NO_SPACE, done.stderr
    line = one_line(done.stderr)
    assert f"cannot write the results into {tmp_path / 'fit'}" in line and "bytes in" in line
    kept = line.split("the computed results are kept in ")
    if len(kept) == 2:  # the files under 4 KiB
        folder = Path(kept[1].split(" (")[0])
        for p in folder.iterdir():
            p.unlink()
        folder.rmdir()
    assert not (tmp_path / "fit").exists()  # made by this command, and left empty: removed


def test_a_full_disk_is_the_same_status(tmp_path, monkeypatch):
    """ENOSPC (no room on the device) takes the path of the file-size limit (in-process: a disk
    cannot be filled here)."""
    import errno

    from porolube.cli import main
    from porolube.io import folder

    def full(path, data):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(folder, "atomic_write_bytes", full)
    status = main(["fit", "--example", "--no-plots", "--out", str(tmp_path / "f")])
    assert status == EXIT_NO_SPACE


# --------------------------------------------------------------------------- whose folder is it

def test_fit_into_a_runs_folder_is_refused_unless_forced(tmp_path, a_run):
    out = copy_of(a_run, tmp_path / "out")
    before = snapshot(out)
    done = porolube("fit", out / "creep.csv", "--out", out, "--no-plots")
    assert done.returncode == 2
    line = one_line(done.stderr)
    assert line.startswith(f"error: --out {out}: holds the files of porolube run") and "--force" in line, line
    assert snapshot(out) == before
    forced = porolube("fit", out / "creep.csv", "--out", out, "--no-plots", "--force")
    assert forced.returncode in (0, 1), forced.stderr
    assert (out / "fit.json").is_file() and not (out / "result.json").exists()


def test_a_non_empty_folder_porolube_did_not_make_is_refused_unless_forced(tmp_path):
    out = tmp_path / "mine"
    out.mkdir()
    (out / "thesis.tex").write_text("the user's own")
    done = porolube("run", CASE, "--out", out, "--no-plots")
    assert done.returncode == 2
    line = one_line(done.stderr)
    assert "porolube did not make it" in line and "thesis.tex" in line and "--force" in line, line
    assert sorted(p.name for p in out.iterdir()) == ["thesis.tex"]
    forced = porolube("run", CASE, "--out", out, "--no-plots", "--force")
    assert forced.returncode == 0, forced.stderr
    warning = [w for w in forced.stderr.splitlines() if w.startswith("warning:")]
    assert len(warning) == 1 and "thesis.tex" in warning[0] and "left as they are" in warning[0]
    assert (out / "thesis.tex").read_text() == "the user's own" and (out / "result.json").is_file()


def test_a_foreign_file_beside_a_run_is_named(tmp_path, a_run):
    out = copy_of(a_run, tmp_path / "out")
    (out / "notes.txt").write_text("mine")
    done = porolube("run", CASE, "--out", out, "--no-plots")
    assert done.returncode == 0, done.stderr
    assert any(w.startswith("warning:") and "notes.txt" in w for w in done.stderr.splitlines()), done.stderr


# --------------------------------------------------------------------------- one command per folder

def test_a_second_command_into_a_held_folder_is_refused(tmp_path, a_run):
    out = copy_of(a_run, tmp_path / "out")
    before = snapshot(out)
    fd = os.open(out, os.O_RDONLY)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # as a running porolube run holds it
        for args in (("run", CASE, "--no-plots"), ("fit", out / "creep.csv", "--no-plots", "--force")):
            done = porolube(*args, "--out", out)
            assert done.returncode == 2
            assert "another porolube command is writing there" in one_line(done.stderr)
    finally:
        os.close(fd)
    assert snapshot(out) == before


def test_two_runs_at_once_one_is_refused(tmp_path):
    out = tmp_path / "out"
    procs = [subprocess.Popen([str(SCRIPT), "run", str(CASE), "--out", str(out)], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    results = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
    codes = sorted(code for code, _ in results)
    # both may finish in turn on a machine that runs them one after the other; never both at once
    assert codes in ([0, 0], [0, 2]), results
    if codes == [0, 2]:
        assert "another porolube command is writing there" in one_line([e for c, e in results if c == 2][0])
    manifest = json.loads((out / ".porolube-manifest.json").read_text())
    assert manifest["state"] == "complete" and set(manifest["files"]) <= {p.name for p in out.iterdir()}


# --------------------------------------------------------------------------- demo folders, names, keys

def test_each_demo_has_its_own_folder(tmp_path):
    study = tmp_path / "porolube-out"
    study.mkdir()
    (study / ".porolube-manifest.json").write_text(json.dumps({"state": "complete", "kind": "reproduce",
                                                               "files": ["report.html"]}))
    (study / "report.html").write_text("the study's report")
    done = porolube("demo", "--case", "rigid_nonporous", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (study / "report.html").read_text() == "the study's report"
    assert (tmp_path / "porolube-out-rigid_nonporous" / "result.json").is_file()


def test_out_with_a_line_break_is_refused_like_output_directory(tmp_path):
    from porolube.errors import UserInputError
    from porolube.io.folder import check_output_folder

    done = porolube("run", CASE, "--out", tmp_path / "a\nb")
    assert done.returncode == 2
    assert "--out: a folder name cannot hold a line break or control character" in one_line(done.stderr)
    for name in ("tab\there", "bell\a", "nul\x00"):  # every control character, as output.directory
        with pytest.raises(UserInputError, match="^--out: a folder name cannot hold a line break"):
            check_output_folder(tmp_path / name)
    assert list(tmp_path.iterdir()) == []


def test_a_first_cell_no_mesh_takes_is_exit_2_naming_the_key(tmp_path):
    # a rigid nonporous pad ignores first_dy (a warning), but its mesh is still built from it
    from porolube.errors import UserInputError
    from porolube.io.case import load_case

    done = porolube("run", CASE, "--out", tmp_path / "o", "--set", 'numerics.first_dy="1e-300 m"')
    assert done.returncode == 2, done.stderr
    assert ": numerics.first_dy: must be ≥ 1e-08 × geometry.pad_height" in one_line(done.stderr)
    with pytest.raises(UserInputError, match="numerics.first_dy: must be ≥ 1e-08"):
        load_case(CASE, ['numerics.first_dy="5e-324 m"'])  # the smallest subnormal too
    assert not (tmp_path / "o").exists()


# --------------------------------------------------------------------------- a scheduler that is not there

SWEEP = """base = "rigid_nonporous"
method = "harmonic"
frequencies_hz = [1]
[grid]
"operation.load" = ["600 N/m"]
"""


@pytest.mark.parametrize("address, words, within", [
    ("tcp://256.1.1.1:1", "256.1.1.1 is not an IPv4 address", 20.0),
    ("tcp://127.0.0.1:9", "no Dask scheduler answered within 1 s", 25.0),
    ("not-an-address", "expected tcp://HOST:PORT", 20.0),
])
def test_a_scheduler_that_does_not_answer_is_exit_2_within_the_timeout(tmp_path, address, words, within):
    sweep = tmp_path / "s.toml"
    sweep.write_text(SWEEP)
    t0 = time.monotonic()
    done = porolube("sweep", sweep, "--out", tmp_path / "o", "--scheduler", address, "--scheduler-timeout", "1")
    assert done.returncode == 2, done.stderr
    line = one_line(done.stderr)
    assert line.startswith(f"error: --scheduler {address}: ") and words in line, line
    assert time.monotonic() - t0 < within  # the start-up (imports) and the 1 s timeout, not Dask's 30 s
    assert not (tmp_path / "o").exists()


def test_a_sweep_under_a_file_size_limit_is_exit_5_and_resumes_later(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text(SWEEP)
    out = tmp_path / "o"
    done = porolube("sweep", sweep, "--out", out, "--workers", "0", preexec_fn=_file_size_limit(4096))
    assert done.returncode == EXIT_NO_SPACE, done.stderr
    line = one_line(done.stderr)
    assert line.startswith(f"error: cannot write the results into {out}: a file-size limit of 4096 bytes"), line
    for kept in line.split("the computed results are kept in ")[1:]:
        folder = Path(kept.split(" (")[0])
        for p in folder.iterdir():
            p.unlink()
        folder.rmdir()
    again = porolube("sweep", sweep, "--out", out, "--workers", "0")  # room again: the case is computed
    assert again.returncode == 0, again.stderr
    assert (out / "sweep.csv").is_file()
