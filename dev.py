#!/usr/bin/env python3
"""Set up porolube and run it, using only Python and pip.

    python3 dev.py demo          # create .venv, install, run the main job on the built-in default
    python3 dev.py test          # create .venv, install with test extras, run the whole test suite
    python3 dev.py test --fast   # the quick tier: every module, without the long suites

Extra arguments after the verb are passed on (to ``porolube`` or to ``pytest``).  The tests
run in parallel over the cores (pytest-xdist, ``-n auto --dist loadgroup``; see
tests/conftest.py); give ``-n 0`` to run them in one process.
"""
from __future__ import annotations

import hashlib
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent
VENV = ROOT / ".venv"
BIN = VENV / ("Scripts" if os.name == "nt" else "bin")
PY = BIN / ("python.exe" if os.name == "nt" else "python")
STAMP = VENV / ".porolube-install-stamp"


def _install_key() -> str:
    return hashlib.sha256((ROOT / "pyproject.toml").read_bytes()).hexdigest()


def ensure_env() -> None:
    """Create the virtual environment and install the package once per pyproject change."""
    if not PY.exists():
        print(f"creating virtual environment in {VENV}", flush=True)
        venv.EnvBuilder(with_pip=True).create(VENV)
    if STAMP.exists() and STAMP.read_text() == _install_key():
        return
    print("installing porolube and its dependencies (first run only)", flush=True)
    subprocess.run([str(PY), "-m", "pip", "install", "--quiet", "--upgrade", "pip"], check=True)
    subprocess.run([str(PY), "-m", "pip", "install", "--quiet", "-e", f"{ROOT}[test]"], check=True)
    STAMP.write_text(_install_key())


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in {"demo", "test"}:
        print(__doc__.strip())
        return 2
    verb, rest = argv[0], argv[1:]
    ensure_env()
    if verb == "demo":
        cmd = [str(BIN / "porolube"), "demo", *rest]
    else:
        cmd = [str(PY), "-m", "pytest", "-q", *pytest_args(rest)]
    return subprocess.call(cmd, cwd=ROOT)


def pytest_args(rest: list[str]) -> list[str]:
    """pytest's arguments for ``dev.py test [--fast] ...``: parallel over the cores unless told otherwise."""
    fast = "--fast" in rest
    rest = [a for a in rest if a != "--fast"]
    out = []
    if not any(a == "-n" or a.startswith(("-n", "--numprocesses")) for a in rest) and "no:xdist" not in rest:
        out += ["-n", "auto", "--dist", "loadgroup"]
    if fast:
        out += ["-m", "not full"]
    return out + rest


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
