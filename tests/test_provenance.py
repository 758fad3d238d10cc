"""Provenance records and atomic writes (porolube.io.provenance)."""
import json
import os

import pytest

import porolube
from porolube.io import provenance as prov


def test_provenance_record_names_version_revision_hash_and_date():
    rec = prov.provenance(input_hash="ab" * 32, input_file="x.csv")
    assert rec["version"] == porolube.__version__
    assert rec["input_sha256"] == "ab" * 32
    assert rec["input_file"] == "x.csv"
    assert rec["git_revision"]  # a revision or "unknown", never empty
    assert rec["date_utc"].endswith("+00:00")


def test_sha256_is_the_standard_digest():
    assert prov.sha256_bytes(b"abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"


def test_atomic_write_replaces_whole_file_and_leaves_no_temporaries(tmp_path):
    target = tmp_path / "sub" / "result.json"
    prov.atomic_write_json(target, {"a": 1})
    prov.atomic_write_json(target, {"b": [1.5, 2.5]})
    assert json.loads(target.read_text()) == {"b": [1.5, 2.5]}
    assert os.listdir(target.parent) == ["result.json"]


def test_atomic_write_failure_keeps_old_file(tmp_path):
    target = tmp_path / "result.json"
    prov.atomic_write_json(target, {"ok": True})
    with pytest.raises(ValueError):
        prov.atomic_write_json(target, {"bad": float("nan")})  # NaN is not valid JSON
    assert json.loads(target.read_text()) == {"ok": True}
    assert os.listdir(tmp_path) == ["result.json"]


def test_csv_text_has_its_header_on_line_1_and_rows():
    """No provenance preamble: pandas.read_csv and numpy.genfromtxt(names=True) read it as is (issue 10)."""
    import io

    import numpy as np

    text = prov.csv_text(["a", "b"], [[1.0, 2.0], [3.0, 4.0]])
    lines = text.splitlines()
    assert lines[0] == "a,b"
    assert [float(v) for v in lines[1].split(",")] == [1.0, 3.0]
    assert len(lines) == 3
    table = np.genfromtxt(io.StringIO(text), delimiter=",", names=True)
    assert table.dtype.names == ("a", "b") and table["b"].tolist() == [3.0, 4.0]


def test_written_files_follow_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        path = prov.atomic_write_text(tmp_path / "x.txt", "hello")
    finally:
        os.umask(old)
    assert (path.stat().st_mode & 0o777) == 0o640
