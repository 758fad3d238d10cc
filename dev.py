#!/usr/bin/env python3
"""Set up porolube and run it, using only Python and pip.

    python3 dev.py demo          # create .venv, install, run the main job on the built-in default
    python3 dev.py test          # create .venv, install with test extras, run the whole test suite
    python3 dev.py test --fast   # the quick tier: every module, without the long suites
    python3 dev.py docs          # docs/outputs.md and the result.json schema from the names table,
                                 # and the API reference from the docstrings into docs/_build/api/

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


#: The modules the API reference starts from (pdoc walks each package's submodules).
API_MODULES = ("porolube", "porolube.analysis", "porolube.coupled", "porolube.explore", "porolube.film",
               "porolube.io", "porolube.pad", "porolube.report", "porolube.rheology", "porolube.errors",
               "porolube.cli", "porolube.console")

#: Renders docs/outputs.md and porolube/data/result.schema.json from the names table (run by PY).
_RENDER = """
import json, sys
from pathlib import Path
from porolube.io import output_reference as ref
root = Path(sys.argv[1])
for path, text in ((root / "docs" / "outputs.md", ref.markdown()),
                   (ref.schema_path(), json.dumps(ref.result_schema(), indent=1, ensure_ascii=False) + "\\n")):
    if not path.exists() or path.read_text(encoding="utf-8") != text:
        path.write_text(text, encoding="utf-8")
        print("wrote", path)
"""


def build_docs(python: str | Path = PY, out: Path = ROOT / "docs" / "_build",
               render: bool = True) -> tuple[int, list[str]]:
    """Render the output reference and case-files.md's quick table (``render``), and build the
    API reference into ``out/api``.

    pdoc (docs/build_api.py; the lightest of the three generators that read NumPy docstrings:
    one package, no configuration, no MkDocs or Sphinx project) renders every module's
    docstrings as HTML.
    Returns pdoc's exit status and its warning lines (a warning is a defect: an annotation
    that does not resolve, an ``__all__`` entry that does not exist).
    """
    if render:
        subprocess.run([str(python), "-c", _RENDER, str(ROOT)], check=True, cwd=ROOT)
        subprocess.run([str(python), str(ROOT / "docs" / "case_keys.py")], check=True, cwd=ROOT)
    api = Path(out) / "api"
    done = subprocess.run([str(python), str(ROOT / "docs" / "build_api.py"), str(api), *API_MODULES], cwd=ROOT,
                          capture_output=True, text=True)
    lines = (done.stdout + done.stderr).splitlines()
    return done.returncode, [line for line in lines if line.startswith("Warn") or "Error" in line]


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in {"demo", "test", "docs"}:
        print(__doc__.strip())
        return 2
    verb, rest = argv[0], argv[1:]
    ensure_env()
    if verb == "docs":
        status, warnings = build_docs()
        for line in warnings:
            print(line)
        print(f"API reference: {ROOT / 'docs' / '_build' / 'api' / 'index.html'}" if status == 0 and not warnings
              else f"pdoc: exit {status}, {len(warnings)} warning(s)")
        return status or int(bool(warnings))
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
