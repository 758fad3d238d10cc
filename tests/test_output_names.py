"""Every column and key that ``write_outputs`` writes is in the names table (issue 12).

A key that carries a unit has it as a suffix that the table records; a key without one is a
word, a flag or a counter, also in the table.  So a JSON key, a CSV column and a plot label
can never drift apart.  The blocks that hold the user's inputs verbatim (``inputs``) and the
provenance are the exception: their keys are the case file's and the package's own.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest

from porolube import load_case, run, write_outputs
from porolube.io.names import name

CASES = Path(__file__).resolve().parents[1] / "cases"
VERBATIM = ("inputs", "provenance")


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
