"""The API reference (``python3 dev.py docs``: pdoc over the docstrings) builds without a warning.

Its pages hold the public API a user needs beyond the README (``RunResult``'s fields,
``apply_overrides``), and the docstrings' reStructuredText tables become tables.
"""
from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _load(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_simple_tables_become_markdown_tables():
    build_api = _load("build_api", ROOT / "docs" / "build_api.py")
    text = """Intro.

    ====  ==========
    name  what
    ====  ==========
    a     first row
          continued
    bb    second | row
    ====  ==========

    After."""
    out = build_api.simple_tables_to_markdown(text)
    assert "    | name | what |" in out and "    |---|---|" in out
    assert "    | a | first row continued |" in out and "    | bb | second \\| row |" in out
    assert out.startswith("Intro.") and out.endswith("    After.") and "====" not in out


@pytest.mark.slow
def test_the_api_reference_builds_without_warnings(tmp_path):
    pytest.importorskip("pdoc")
    dev = _load("dev", ROOT / "dev.py")
    status, warnings = dev.build_docs(sys.executable, tmp_path, render=False)
    assert status == 0 and not warnings, warnings
    api = tmp_path / "api"
    results = (api / "porolube" / "analysis" / "results.html").read_text(encoding="utf-8")
    assert "RunResult" in results and "fit_one" in results and "spectra_route" in results
    assert "apply_overrides" in (api / "porolube" / "io" / "case.html").read_text(encoding="utf-8")
    package = (api / "porolube.html").read_text(encoding="utf-8")
    assert "<table>" in package and "=====" not in package.split("View Source")[0]
    pages = list(api.rglob("*.html"))
    assert len(pages) > 90
    assert not [p.name for p in pages if "SPEC §" in p.read_text(encoding="utf-8")]
