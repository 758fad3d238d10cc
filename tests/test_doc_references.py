"""Every cross-reference in the user-facing text resolves, and none cites a private document.

User-facing text is the docs, the README, the case files, the examples and the package's
docstrings and messages (the API reference is generated from the docstrings).  It cites the
physics by a section of docs/theory.md, never by the project's internal specification's
section numbers or by an issue number.  Checked here by reading the files:

* a Markdown link ``[..](theory.md#anchor)`` names a heading of that document (GitHub's
  anchors: lower case, punctuation dropped, spaces to hyphens);
* a plain reference ``docs/NAME.md, "Title"`` (or ``"Title", "Other"``) names headings
  of docs/NAME.md, or their beginnings, or a paragraph's bold lead (``**Title.**``);
* no "SPEC §" and no "issue 12" anywhere in that text.
"""
from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def user_facing_files() -> list[Path]:
    files = sorted(DOCS.glob("*.md")) + [ROOT / "README.md"]
    files += sorted((ROOT / "cases").glob("*.toml")) + sorted((ROOT / "examples").rglob("*.toml"))
    files += sorted((ROOT / "examples").rglob("*.py")) + sorted((ROOT / "src" / "porolube").rglob("*.py"))
    return files


def slug(title: str) -> str:
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"[`*_]", lambda m: "_" if m.group(0) == "_" else "", title.strip().lower())
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


def headings(doc: Path) -> set[str]:
    out, fenced = set(), False
    for line in doc.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fenced = not fenced
        elif not fenced and line.startswith("#"):
            out.add(line.lstrip("#").strip())
    return out


def leads(doc: Path) -> list[str]:
    """Headings and bold paragraph leads, the places a plain reference may name."""
    bold = re.findall(r"^\*\*(.+?)\*\*", doc.read_text(encoding="utf-8"), flags=re.M)
    return sorted(headings(doc)) + bold


#: Sections cited before they are written (the error estimates' validation record, being
#: written beside this check); each must go once docs/validation.md has it.
PENDING = {("validation.md", "Error estimates: time steps")}

LINK = re.compile(r"\]\(((?:[\w./-]*/)?)([\w-]+\.md)#([^)\s]+)\)")
PLAIN = re.compile(r'docs/([\w-]+\.md), ((?:"[^"\n]+"(?:, )?)+)')


@pytest.mark.parametrize("path", user_facing_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_private_citations(path):
    text = path.read_text(encoding="utf-8")
    assert "SPEC §" not in text, f"{path}: cites the internal specification; cite docs/theory.md"
    found = re.findall(r"\b[Ii]ssues? \d+", text)
    assert not found, f"{path}: issue numbers in user-facing text: {found}"


def test_links_and_section_references_resolve():
    bad = []
    for path in user_facing_files():
        text = path.read_text(encoding="utf-8")
        for prefix, name, anchor in LINK.findall(text):
            target = (path.parent / prefix / name) if path.suffix == ".md" else DOCS / name
            if not target.exists():
                bad.append(f"{path.name}: link to missing {prefix}{name}")
            elif anchor not in {slug(h) for h in headings(target)}:
                bad.append(f"{path.name}: {name}#{anchor} names no heading")
        for name, titles in PLAIN.findall(text):
            target = DOCS / name
            if not target.exists():
                bad.append(f"{path.name}: docs/{name} does not exist")
                continue
            known = leads(target)
            for title in re.findall(r'"([^"]+)"', titles):
                if not any(k.startswith(title) for k in known) and (name, title) not in PENDING:
                    bad.append(f'{path.name}: docs/{name}, "{title}" names no heading')
    assert not bad, "\n".join(sorted(set(bad)))


def test_slug_matches_github():
    assert slug("Fractional Kelvin–Voigt models") == "fractional-kelvinvoigt-models"
    assert slug("Film: modified Reynolds equation") == "film-modified-reynolds-equation"
    assert slug("Choosing the model (`model=\"auto\"`, `elements=\"auto\"`)") == "choosing-the-model-modelauto-elementsauto"


def _load(name: str, path: Path):
    import importlib.util

    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_case_files_quick_table_is_current_and_names_real_keys():
    """docs/case-files.md's table at the top is the projection of its detailed tables
    (``python3 dev.py docs`` rewrites it), and every key in it is a key of a case."""
    from porolube.io.case import Case

    case_keys = _load("case_keys", DOCS / "case_keys.py")
    page = (DOCS / "case-files.md").read_text(encoding="utf-8")
    assert case_keys.render(page) == page, "docs/case-files.md's quick table is stale: run python3 dev.py docs"
    keys = [re.match(r"`([^`]+)`", k).group(1) for k, *_ in case_keys.rows(page)]
    assert len(keys) > 50 and len(set(keys)) == len(keys)
    for key in keys:
        section, _, field = key.replace("[i]", "").partition(".")
        if not field:
            assert section in Case.model_fields, key
            continue
        fields = Case.model_fields[section].annotation.model_fields
        assert field.split(".")[0] in fields, key
