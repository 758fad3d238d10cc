"""Every column and key that ``write_outputs`` writes is in the names table and in docs/outputs.md.

A key that carries a unit has it as a suffix that the table records; a key without one is a
word, a flag or a counter, also in the table.  So a JSON key, a CSV column and a plot label
can never drift apart.  The blocks that hold the user's inputs verbatim (``inputs``) and the
provenance are the exception: their keys are the case file's and the package's own.

docs/outputs.md and the JSON Schema of result.json are rendered from the table
(``porolube.io.output_reference``): they must equal what it renders, every key and column
written must be documented there, every CSV must be listed with its columns, every
result.json must validate against the schema, and every CSV must read with pandas'
defaults into the numbers it holds.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from porolube import load_case, run, write_outputs
from porolube.io import output_reference
from porolube.io.names import name

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "cases"
VERBATIM = ("inputs", "provenance")
FINITE_FLEXIBLE = ["geometry.width=25 mm", "operation.load=15 N", "numerics.nx=40", "numerics.ny=12"]


def _keys(record, path=""):
    if isinstance(record, dict):
        for key, value in record.items():
            if path == "" and key in VERBATIM:
                continue
            if isinstance(value, (dict, list)):
                yield from _keys(value, f"{path}.{key}" if path else key)
            else:
                yield key, f"{path}.{key}" if path else key
    elif isinstance(record, list):
        for item in record:
            yield from _keys(item, path)


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    out = []
    for case, analyses, settings in (
        ("rigid_porous_k1e-14", ("creep", "harmonic", "load_curve"), ["output.vtu=true"]),
        ("flexible_porous_k1e-15", ("creep", "harmonic", "load_curve"), ["numerics.nx=12", "numerics.ny=4"]),
        ("flexible_porous_k1e-13", ("creep",), ["numerics.nx=12", "numerics.ny=4"]),  # no steady state
        ("rigid_porous_k1e-14", ("history",), ["history.kind=step", "history.load=650 N/m", "history.duration=1 s",
                                               "history.time_tol=1e-4"]),
        ("rigid_nonporous", ("creep",), ["geometry.width=25 mm", "operation.load=15 N"]),  # a finite pad
        # a finite flexible pad, on 8 x 4 x 3 cells: its totals' units in the creep test, the fit, the spectra,
        # the direct impedance (a narrow band) and a short history (forces in N, flows in m³/s)
        ("flexible_porous_k1e-15", ("creep",), FINITE_FLEXIBLE + ["output.vtu=true", "numerics.time_tol=1e-3"]),
        ("flexible_porous_k1e-15", ("harmonic",), FINITE_FLEXIBLE + ["numerics.frequency_min=0.01 Hz",
                                                                    "numerics.frequency_max=10 Hz"]),
        ("flexible_porous_k1e-15", ("history",), FINITE_FLEXIBLE + ["history.kind=step", "history.load=15.3 N",
                                                                   "history.duration=0.01 s", "history.time_tol=1e-3"]),
    ):
        folder = tmp_path_factory.mktemp(case)
        write_outputs(run(load_case(CASES / f"{case}.toml", settings), analyses), folder, plots=False)
        out.append(folder)
    return out


def test_every_result_json_key_is_in_the_names_table(folders):
    missing = set()
    for folder in folders:
        record = json.loads((folder / "result.json").read_text())
        for key, where in _keys(record):
            try:
                name(key)
            except KeyError:
                missing.add(where)
    assert not missing, sorted(missing)


def test_every_csv_column_is_in_the_names_table(folders):
    seen = 0
    for folder in folders:
        for path in folder.glob("*.csv"):
            header = next(csv.reader(path.open()))
            for column in header:
                assert name(column).key == column, (path.name, column)
                seen += 1
    assert seen > 30


def test_units_per_unit_depth_are_labelled_so():
    assert name("storage_N_per_m2").label == "storage K′ (N/m², per unit depth)"
    assert name("direct_loss_N_per_m2").label == "direct loss K″ (N/m², per unit depth)"
    assert name("h_o_m").label == "outlet film h_o (m)"


def test_docs_outputs_md_and_the_schema_are_rendered_from_the_table():
    """docs/outputs.md and porolube/data/result.schema.json equal what the table renders
    (``python3 dev.py docs`` writes both)."""
    page = (ROOT / "docs" / "outputs.md").read_text(encoding="utf-8")
    assert page == output_reference.markdown(), "docs/outputs.md is stale: run python3 dev.py docs"
    shipped = json.loads(output_reference.schema_path().read_text(encoding="utf-8"))
    assert shipped == output_reference.result_schema(), "result.schema.json is stale: run python3 dev.py docs"


def test_every_key_and_column_written_is_documented(folders):
    page = (ROOT / "docs" / "outputs.md").read_text(encoding="utf-8")
    listed = {f.name: f for f in output_reference.FILES if "run" in f.command.split(", ")}
    missing, seen = set(), 0
    for folder in folders:
        record = json.loads((folder / "result.json").read_text())
        assert set(record) <= set(output_reference.RESULT_BLOCKS), set(record) - set(output_reference.RESULT_BLOCKS)
        for key, where in _keys(record):
            seen += 1
            if not output_reference.documented(key, page):
                missing.add(where)
        for path in folder.glob("*.csv"):
            header = next(csv.reader(path.open()))
            assert path.name in listed, f"{path.name} is not in docs/outputs.md's files"
            assert set(header) <= set(listed[path.name].columns), (path.name, set(header) - set(listed[path.name].columns))
            missing |= {f"{path.name}:{c}" for c in header if not output_reference.documented(c, page)}
    assert seen > 300 and not missing, sorted(missing)
    assert not output_reference.documented("no_such_key_m", page)


def test_every_result_json_validates_against_the_shipped_schema(folders):
    jsonschema = pytest.importorskip("jsonschema")
    schema = json.loads(output_reference.schema_path().read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    statuses = set()
    for folder in folders:
        record = json.loads((folder / "result.json").read_text())
        errors = sorted(validator.iter_errors(record), key=lambda e: e.path)
        assert not errors, [f"{list(e.path)}: {e.message}" for e in errors[:5]]
        statuses.add(record["status"])
    assert statuses >= {"complete", "failed"}, statuses
    # the schema is not vacuous: a renamed block, a wrong status word, a string for h_o fail it
    record = json.loads((folders[0] / "result.json").read_text())
    for broken in ({**record, "stedy": record["steady"]}, {**record, "status": "done"},
                   {**record, "steady": {**record["steady"], "h_o_m": "17 um"}},
                   {k: v for k, v in record.items() if k != "status"}):
        assert not validator.is_valid(broken)


def test_every_csv_reads_with_pandas_defaults(folders):
    """The README's promise: ``pandas.read_csv(path)`` with no options gives the header as
    columns, one row per data line, and numeric columns as numbers equal to the file's."""
    pd = pytest.importorskip("pandas")
    import numpy as np

    read = 0
    for folder in folders:
        for path in sorted(folder.glob("*.csv")):
            frame = pd.read_csv(path)
            header = next(csv.reader(path.open()))
            lines = path.read_text().splitlines()
            assert list(frame.columns) == header and len(frame) == len(lines) - 1, path.name
            table = np.genfromtxt(path, delimiter=",", names=True)
            for column in header:
                assert pd.api.types.is_numeric_dtype(frame[column]), (path.name, column, frame[column].dtype)
                np.testing.assert_array_equal(frame[column].to_numpy(float), np.atleast_1d(table[column]))
            read += 1
    assert read >= 15, read
