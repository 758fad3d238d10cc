"""The package's shape (issue 12), checked by walking its source with ``ast``.

* no module imports a private (underscore) name from another module;
* the import graph of ``porolube`` has no cycles, counting imports inside functions too
  (a cycle hidden in a function body is still a cycle);
* no module is longer than 800 lines;
* the library never chooses a matplotlib backend (``matplotlib.use``), which would switch a
  notebook user's backend;
* the layers hold (docs/architecture.md): io imports no solver, orchestration or report (its
  two writers, which draw a run's and a fit's figures, excepted); report imports no solver or
  orchestration; the solvers and physics kernels import no orchestration, report or writer;
* every Python snippet in the README runs.
"""
from __future__ import annotations

import ast
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "porolube"


def _modules() -> dict[str, Path]:
    out = {}
    for path in SRC.rglob("*.py"):
        rel = path.relative_to(SRC.parent).with_suffix("")
        parts = list(rel.parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


MODULES = _modules()


def _resolve(module: str, node: ast.ImportFrom) -> str:
    if node.level == 0:
        return node.module or ""
    base = module.split(".")
    if MODULES[module].name != "__init__.py":
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _imports(module: str):
    """(imported module, names, line) for every import in ``module``, at any depth."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, [], node.lineno
        elif isinstance(node, ast.ImportFrom):
            yield _resolve(module, node), [a.name for a in node.names], node.lineno


def test_no_module_imports_a_private_name_from_another():
    offences = []
    for module in MODULES:
        for target, names, line in _imports(module):
            if not target.startswith("porolube"):
                continue
            for name in names:
                if name.startswith("_") and not name.startswith("__"):
                    offences.append(f"{module}:{line} imports {name} from {target}")
    assert not offences, "\n".join(offences)


def _edges() -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {m: set() for m in MODULES}
    for module in MODULES:
        for target, names, _ in _imports(module):
            if not target.startswith("porolube"):
                continue
            # ``from porolube.io import case`` imports the module porolube.io.case
            for name in names or [None]:
                candidate = f"{target}.{name}" if name else target
                dest = candidate if candidate in MODULES else target
                if dest in MODULES and dest != module:
                    graph[module].add(dest)
    return graph


def test_the_import_graph_has_no_cycles():
    graph = _edges()
    # the package __init__ only re-exports, lazily (PEP 562), and nothing imports it
    importers_of_root = [m for m, deps in graph.items() if "porolube" in deps]
    assert not importers_of_root, importers_of_root
    state: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(graph[node]):
            if state.get(nxt) == 1:
                cycles.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(graph):
        if node not in state:
            visit(node)
    assert not cycles, "\n".join(" -> ".join(c) for c in cycles)


# --------------------------------------------------------------------------- the layers

#: Modules that solve equations: the solver layer and the film, pad and fitting solvers.
SOLVERS = ("porolube.coupled", "porolube.film.reynolds", "porolube.pad.poroviscoelastic", "porolube.pad.darcy",
           "porolube.pad.stepping", "porolube.pad.modal", "porolube.pad.harmonic", "porolube.rheology.fitting",
           "porolube.rheology.search", "porolube.rheology.selection")
#: What strings the solvers together: the analyses, the explorer and the command line.
ORCHESTRATION = ("porolube.analysis", "porolube.explore", "porolube.cli", "porolube.console")
REPORT = ("porolube.report",)
#: Modules that write a run's or a fit's files into an output folder.
WRITERS = ("porolube.io.outputs", "porolube.io.fit_files", "porolube.io.folder", "porolube.io.sweep_table")
#: The io writers that draw the figures of what they write (through report), as docs/architecture.md says.
DRAWING_WRITERS = ("porolube.io.outputs", "porolube.io.fit_files", "porolube.io.data_fit_files")


def _under(module: str, prefixes) -> bool:
    return any(module == p or module.startswith(p + ".") for p in prefixes)


def _layer_offences(importers, forbidden, exempt=()) -> list[str]:
    graph = _edges()
    return [f"{m} imports {d}" for m in sorted(graph) if _under(m, importers) and not _under(m, exempt)
            for d in sorted(graph[m]) if _under(d, forbidden)]


def test_io_imports_no_solver_orchestration_or_report():
    # reading a case runs nothing: the film-mesh check that needs a solve is porolube.coupled.film_check
    assert not _layer_offences(("porolube.io",), SOLVERS + ORCHESTRATION)
    assert not _layer_offences(("porolube.io",), REPORT, exempt=DRAWING_WRITERS)


def test_report_imports_no_solver_or_orchestration():
    # the published data are porolube.io.published; the study's job is porolube.analysis.reproduce_job
    assert not _layer_offences(("porolube.report",), SOLVERS + ORCHESTRATION)


def test_solvers_import_no_orchestration_report_or_writer():
    kernels = ("porolube.coupled", "porolube.film", "porolube.pad", "porolube.rheology")
    assert not _layer_offences(kernels, ORCHESTRATION + REPORT + WRITERS)


def test_the_layer_rules_see_the_modules_they_name():
    # a renamed package would make the rules above pass vacuously
    for prefix in SOLVERS + ORCHESTRATION + REPORT + WRITERS:
        assert any(_under(m, (prefix,)) for m in MODULES), prefix


def test_no_module_is_longer_than_800_lines():
    long = {m: n for m, p in MODULES.items() if (n := len(p.read_text(encoding="utf-8").splitlines())) > 800}
    assert not long, long


def test_the_library_never_sets_a_matplotlib_backend():
    offences = [f"{m}:{i + 1}" for m, p in MODULES.items()
                for i, line in enumerate(p.read_text(encoding="utf-8").splitlines())
                if re.search(r"matplotlib\.use\(|\bmpl\.use\(|pyplot\.switch_backend", line)]
    assert not offences, offences


def _readme_snippets() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


def test_the_readme_has_python_snippets():
    assert _readme_snippets(), "the README shows how to use porolube from Python"


@pytest.mark.parametrize("index", range(len(_readme_snippets())))
def test_every_readme_python_snippet_runs(index, tmp_path):
    """Each snippet runs as a fresh script in an empty folder (as scikit-fem tests its examples)."""
    code = _readme_snippets()[index]
    (tmp_path / "snippet.py").write_text(code, encoding="utf-8")
    done = subprocess.run([sys.executable, "snippet.py"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=600, env={**__import__("os").environ, "MPLBACKEND": "Agg"})
    assert done.returncode == 0, f"README snippet {index} failed:\n{code}\n{done.stderr[-3000:]}"
