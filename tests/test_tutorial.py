"""docs/tutorial.md, run as written: every command and snippet, their printed output, its figures.

The page's fenced blocks, in order, in one scratch folder (``cases/`` linked to the
repository's):

* ```` ```bash ````: each line a ``porolube`` command (the installed script beside this
  Python), which must exit 0, or with the status a trailing ``# exit N`` gives; ``porolube
  explore`` is started, its page fetched from the address it prints, and stopped;
* ```` ```python ````: run in one namespace, so later snippets see earlier names;
* ```` ```toml ```` whose first line is ``# file: NAME``: written to NAME;
* ```` ```text ````: the output the block before it prints (stdout).  Compared word by word;
  a number matches to 1e-3 relative or half a unit of its last shown digit;
* an image ``![…](tutorial/NAME.png)``: some block must have written ``NAME.png``, and the
  page's copy must exist (``python tests/test_tutorial.py --refresh`` copies the figures a
  run drew into docs/tutorial/).

The runs use the coarse meshes the page says (``numerics.nx=20``, ``numerics.ny=6``), so
the whole page takes about two minutes of CPU: it is in the full tier.
"""
from __future__ import annotations

import contextlib
import io
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "tutorial.md"
FIGURES = ROOT / "docs" / "tutorial"
SCRIPT = Path(sys.executable).with_name("porolube")
FENCE = re.compile(r"^```(\w+)?[^\n]*\n(.*?)^```\s*$", re.S | re.M)
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def blocks(text: str) -> list[tuple[str, str]]:
    """(language, code) of every fenced block of the page, in order."""
    return [(m.group(1) or "", m.group(2)) for m in FENCE.finditer(text)]


def _close(a: str, b: str) -> bool:
    """Whether the shown number ``b`` matches the computed ``a``."""
    x, y = float(a), float(b)
    digits = b.lower().split("e")[0]
    last = 10.0 ** -(len(digits.split(".")[1]) if "." in digits else 0)
    if "e" in b.lower():
        last *= 10.0 ** int(b.lower().split("e")[1])
    return abs(x - y) <= max(1e-3 * abs(y), 0.5 * last * 1.0001)


def same_output(actual: str, shown: str) -> list[str]:
    """The lines of ``shown`` that ``actual`` does not reproduce (numbers within tolerance)."""
    bad = []
    got = [line.rstrip() for line in actual.strip().splitlines()]
    want = [line.rstrip() for line in shown.strip().splitlines()]
    if len(got) != len(want):
        return [f"{len(got)} lines printed, {len(want)} shown:\n" + actual]
    for g, w in zip(got, want):
        gn, wn = NUMBER.findall(g), NUMBER.findall(w)
        if NUMBER.sub("#", g) != NUMBER.sub("#", w) or len(gn) != len(wn) or not all(map(_close, gn, wn)):
            bad.append(f"printed: {g}\n  shown: {w}")
    return bad


def _explore(args: list[str]) -> str:
    """Start ``porolube explore``, fetch its page from the address it prints, stop it."""
    proc = subprocess.Popen([str(SCRIPT), *args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    try:
        deadline, url, seen = time.monotonic() + 120, None, []
        while url is None and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                break
            seen.append(line)
            found = re.search(r"http://[\w.:\[\]]+/", line)
            url = found.group(0) if found else None
        assert url, "".join(seen)
        with urllib.request.urlopen(url, timeout=60) as page:
            html = page.read().decode("utf-8", "replace")
        assert page.status == 200 and "porolube explore" in html
        return f"serving {url}"
    finally:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:  # pragma: no cover - a server that does not stop
            proc.kill()


def _bash(code: str, cwd: Path) -> str:
    out = []
    for line in code.splitlines():
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        command, _, note = line.partition("#")
        expected = int(re.search(r"exit (\d+)", note).group(1)) if "exit" in note else 0
        args = shlex.split(command)
        assert args[0] == "porolube", f"not a porolube command: {line}"
        if args[1] == "explore":
            out.append(_explore(args[1:]))
            continue
        done = subprocess.run([str(SCRIPT), *args[1:]], cwd=cwd, capture_output=True, text=True, timeout=900)
        assert done.returncode == expected, f"{line}: exit {done.returncode}\n{done.stdout}\n{done.stderr}"
        out.append(done.stdout)
    return "".join(out)


def run_page(folder: Path, report=None) -> tuple[list[str], set[str]]:
    """Run the page in ``folder``; returns the mismatches and the PNG files written."""
    (folder / "cases").symlink_to(ROOT / "cases", target_is_directory=True)
    namespace: dict = {"__name__": "tutorial"}
    printed, problems = "", []
    here = os.getcwd()
    os.chdir(folder)
    try:
        for i, (lang, code) in enumerate(blocks(PAGE.read_text(encoding="utf-8"))):
            if lang == "bash":
                printed = _bash(code, folder)
            elif lang == "python":
                buffer = io.StringIO()
                with contextlib.redirect_stdout(buffer):
                    exec(compile(code, f"tutorial block {i}", "exec"), namespace)
                printed = buffer.getvalue()
            elif lang == "toml":
                first = code.splitlines()[0]
                assert first.startswith("# file: "), f"block {i}: a toml block names its file"
                path = folder / first.removeprefix("# file: ").strip()
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(code, encoding="utf-8")
            elif lang == "text":
                problems += [f"block {i}: {p}" for p in same_output(printed, code)]
            if report is not None and lang in ("bash", "python"):
                report(i, printed)
    finally:
        os.chdir(here)
    return problems, {p.name for p in folder.rglob("*.png")}


@pytest.mark.slow
def test_the_tutorial_runs_as_written(tmp_path):
    problems, drawn = run_page(tmp_path)
    assert not problems, "\n".join(problems)
    shown = re.findall(r"!\[[^\]]*\]\(tutorial/([\w.-]+\.png)\)", PAGE.read_text(encoding="utf-8"))
    assert shown, "the tutorial shows its figures"
    for name in shown:
        assert name in drawn, f"{name}: shown on the page but drawn by none of its blocks"
        assert (FIGURES / name).exists(), f"docs/tutorial/{name} is missing: python tests/test_tutorial.py --refresh"


def test_the_explorer_starts_from_a_case_file(tmp_path, monkeypatch):
    """``porolube explore --case FILE.toml`` serves its page (it failed on every page load once:
    the case file was read into a (Case, inputs) pair)."""
    monkeypatch.chdir(tmp_path)
    assert _explore(["explore", "--case", str(ROOT / "cases" / "flexible_porous_k1e-15.toml"), "--port", "0"])


def test_the_output_comparison_is_not_vacuous():
    assert same_output("h_o = 5.9104 µm ± 2 %", "h_o = 5.910 µm ± 2 %") == []
    assert same_output("h_o = 5.9104 µm", "h_o = 5.94 µm")
    assert same_output("K = 6.0023e+07 N/m²", "K = 6.00e+07 N/m²") == []
    assert same_output("K = 6.1e+07", "K = 6.00e+07")
    assert same_output("one\ntwo", "one")
    assert same_output("storage", "loss")
    text = PAGE.read_text(encoding="utf-8")
    langs = [lang for lang, _ in blocks(text)]
    assert langs.count("text") >= 5 and "bash" in langs and "python" in langs and "toml" in langs
    assert "--accuracy 1%" in text and "porolube explore" in text and "porolube sweep" in text


if __name__ == "__main__":  # python tests/test_tutorial.py [--refresh]: run the page, show what it prints
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        found, _ = run_page(Path(tmp), report=lambda i, out: print(f"--- block {i}\n{out}", flush=True))
        print("\n".join(found) or "every output as shown")
        if "--refresh" in sys.argv:
            FIGURES.mkdir(exist_ok=True)
            for name in re.findall(r"\(tutorial/([\w.-]+\.png)\)", PAGE.read_text(encoding="utf-8")):
                source = next(Path(tmp).rglob(name))
                shutil.copyfile(source, FIGURES / name)
                print("copied", source.name)
