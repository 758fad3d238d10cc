"""Build the API reference from the docstrings with pdoc: ``python docs/build_api.py OUT MODULE...``.

Run by ``python3 dev.py docs`` (with the project's virtual environment).  The docstrings are
NumPy style; their tables are reStructuredText *simple tables* (rows between ``=====``
borders), which pdoc's converter leaves as text, so each is turned into a Markdown table
before pdoc converts the rest.  Prints pdoc's warnings; exits 1 if there were any.
"""
from __future__ import annotations

import re
import sys
import warnings

BORDER = re.compile(r"^(\s*)(=+)((?: +=+)+)\s*$")


def _spans(border: str) -> list[tuple[int, int]]:
    return [(m.start(), m.end()) for m in re.finditer(r"=+", border)]


def _cells(line: str, spans: list[tuple[int, int]]) -> list[str]:
    cells = []
    for i, (a, _) in enumerate(spans):
        b = spans[i + 1][0] if i + 1 < len(spans) else len(line)
        cells.append(line[a:b].strip())
    return cells


def simple_tables_to_markdown(text: str) -> str:
    """reST simple tables (a border, a header, a border, rows, a border) as Markdown tables.

    A row whose first cell is empty continues the row above.
    """
    lines = text.splitlines()
    out, i = [], 0
    while i < len(lines):
        m = BORDER.match(lines[i])
        ends = [j for j in range(i + 1, len(lines)) if BORDER.match(lines[j])] if m else []
        if not m or len(ends) < 2:
            out.append(lines[i])
            i += 1
            continue
        indent, spans = m.group(1), _spans(lines[i])
        header = [_cells(line, spans) for line in lines[i + 1:ends[0]]]
        rows: list[list[str]] = []
        for line in lines[ends[0] + 1:ends[1]]:
            if not line.strip():
                continue
            cells = _cells(line, spans)
            if rows and not cells[0]:
                rows[-1] = [f"{a} {b}".strip() for a, b in zip(rows[-1], cells)]
            else:
                rows.append(cells)
        head = [" ".join(c).strip() for c in zip(*header)] if header else [""] * len(spans)
        out += [indent + "| " + " | ".join(head) + " |", indent + "|" + "---|" * len(spans)]
        out += [indent + "| " + " | ".join(c.replace("|", "\\|") for c in row) + " |" for row in rows]
        i = ends[1] + 1
    return "\n".join(out) + ("\n" if text.endswith("\n") else "")


def main(argv: list[str]) -> int:
    import pdoc
    import pdoc.docstrings

    rst = pdoc.docstrings.rst
    pdoc.docstrings.rst = lambda docstring, source_file: rst(simple_tables_to_markdown(docstring), source_file)
    pdoc.render.configure(docformat="numpy", footer_text="porolube", show_source=True)
    out, modules = argv[0], argv[1:]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pdoc.pdoc(*modules, output_directory=__import__("pathlib").Path(out))
    found = [w for w in caught if "pdoc" in str(w.filename)]
    for w in found:
        print(f"Warn: {w.message}", file=sys.stderr)
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
