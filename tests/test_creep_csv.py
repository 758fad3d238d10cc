"""The creep-CSV reader (porolube.io.creep_csv): parsing, units and every rejected defect."""
from __future__ import annotations

import numpy as np
import pytest

from porolube.errors import UserInputError
from porolube.io.creep_csv import parse_creep_csv, parse_load_step, read_creep_csv
from porolube.io.provenance import sha256_bytes

T = np.logspace(-6, 2, 12).tolist()  # Python floats: repr() round-trips exactly
C = (1e-8 * -np.expm1(-np.array(T) / 0.1)).tolist()


def text(header="time_s,compliance_m_per_N", rows=None, comments=("# made by a test",)) -> str:
    rows = rows if rows is not None else [f"{t!r},{c!r}" for t, c in zip(T, C)]
    return "\n".join([*comments, header, *rows]) + "\n"


def test_reads_compliance_exactly_and_hashes_the_bytes(tmp_path):
    path = tmp_path / "c.csv"
    data = text().encode()
    path.write_bytes(data)
    creep = read_creep_csv(path)
    assert np.array_equal(creep.time_s, T) and np.array_equal(creep.compliance, C)
    assert creep.column == "compliance_m_per_N" and creep.sigma is None
    assert creep.source_sha256 == sha256_bytes(data) and creep.source == str(path)
    assert creep.load_step is None and len(creep) == 12
    with pytest.raises(ValueError):
        creep.time_s[0] = 1.0  # frozen arrays


def test_displacement_with_load_step_gives_compliance():
    rows = [f"{t!r},{c * 12.0!r},7" for t, c in zip(T, C)]
    creep = parse_creep_csv(text("time_s,displacement_m,extra", rows).encode(), load_step=12.0)
    assert np.allclose(creep.compliance, C, rtol=1e-15)
    assert creep.load_step == 12.0 and creep.column == "compliance_m2_per_N"  # N/m per depth: m²/N


@pytest.mark.parametrize("given, expected, column", [
    ("12", 12.0, "compliance_m2_per_N"), ("12 N/m", 12.0, "compliance_m2_per_N"),
    ("0.012 kN/m", 12.0, "compliance_m2_per_N"), ("1.2e-2 N/mm", 12.0, "compliance_m2_per_N"),
    ("12 N", 12.0, "compliance_m_per_N"), ("0.5 kN", 500.0, "compliance_m_per_N")])
def test_load_step_units(given, expected, column):
    value, col = parse_load_step(given)
    assert value == pytest.approx(expected, rel=1e-12) and col == column


@pytest.mark.parametrize("given", ["-3", "0", "12 m", "twelve", "nan", "12 Pa"])
def test_bad_load_step(given):
    with pytest.raises(UserInputError, match="--load-step"):
        parse_load_step(given)


def rows_with(index: int, row: str) -> list[str]:
    rows = [f"{t!r},{c!r}" for t, c in zip(T, C)]
    rows[index] = row
    return rows


# line numbers: one comment line, the header on line 2, data rows from line 3
BAD = {
    "non-monotonic": (text(rows=rows_with(5, f"{T[3]!r},{C[5]!r}")), "line 8: time .* is before the time on line 7"),
    "duplicate": (text(rows=rows_with(5, f"{T[4]!r},{C[5]!r}")), "line 8: time .* duplicates the time on line 7"),
    "nan": (text(rows=rows_with(2, "nan,1e-9")), "line 5: time_s is nan, not a finite number"),
    "inf": (text(rows=rows_with(3, "1e-5,inf")), "line 6: compliance_m_per_N is inf, not a finite number"),
    "negative compliance": (text(rows=rows_with(4, f"{T[4]!r},-1e-12")), "line 7: compliance_m_per_N = .* is negative"),
    "too few": (text(rows=[f"{t!r},{c!r}" for t, c in zip(T[:7], C[:7])]), "line 2: 7 data rows \\(last on line 9\\)"),
    "missing column": (text(header="time_s,C"), "line 2: header has no column 'compliance_m_per_N'"),
    "two compliance columns": (text(header="time_s,compliance_m_per_N,compliance_1_per_Pa",
                                    rows=[f"{t!r},{c!r},{c!r}" for t, c in zip(T, C)]), "more than one compliance"),
    "unicode digit": (text(rows=rows_with(2, "1e-5,\u0663")), "line 5: cannot read"),
    "underscore": (text(rows=rows_with(2, "1e-5,1_0")), "line 5: cannot read '1_0'"),
    "decimal comma": (text(rows=rows_with(2, "1e-5,1,5")), "line 5: 3 fields, the header has 2"),
    "no time column": (text(header="t,compliance_m_per_N"), "line 2: header has no column 'time_s'"),
    "empty": ("", "line 1: empty file"),
    "only comments": ("# nothing\n# here\n", "line 3: empty file"),
    "unparsable": (text(rows=rows_with(0, "1e-6,abc")), "line 3: cannot read 'abc' in column 'compliance_m_per_N'"),
    "short row": (text(rows=rows_with(1, "1e-6")), "line 4: 1 fields, the header has 2"),
    "displacement without load step": (
        text(header="time_s,displacement_m"), "line 2: column 'displacement_m' needs --load-step"
    ),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_files_name_the_line(case):
    content, message = BAD[case]
    with pytest.raises(UserInputError, match=message) as info:
        parse_creep_csv(content.encode(), source="data.csv")
    assert "\n" not in str(info.value) and str(info.value).startswith("data.csv: line ")


def test_load_step_needs_displacement_and_unreadable_files(tmp_path):
    with pytest.raises(UserInputError, match="--load-step needs a column 'displacement_m'"):
        parse_creep_csv(text().encode(), load_step=12.0)
    with pytest.raises(UserInputError, match="cannot read"):
        read_creep_csv(tmp_path / "missing.csv")
    with pytest.raises(UserInputError, match="not a UTF-8"):
        parse_creep_csv(b"\xff\xfe\x00bad")


# ----------------------------------------------------------------- columns of issue 11
def test_columns_and_the_old_run_names():
    """time_s with each compliance unit; the old creep.csv columns t_s, D_m, C_m_per_N
    (which held m²/N per depth)."""
    for column in ("compliance_m2_per_N", "compliance_m_per_N", "compliance_1_per_Pa"):
        creep = parse_creep_csv(text(f"time_s,{column}").encode())
        assert creep.column == column and np.array_equal(creep.compliance, C)
    rows = [f"{t!r},{c * 12.0!r},{c!r}" for t, c in zip(T, C)]
    old = parse_creep_csv(text("t_s,D_m,C_m_per_N", rows).encode())
    assert old.column == "compliance_m2_per_N" and np.array_equal(old.compliance, C)
    new = parse_creep_csv(text("time_s,displacement_m,compliance_m2_per_N", rows).encode())
    assert new.column == "compliance_m2_per_N" and np.array_equal(new.compliance, C)
    by_step = parse_creep_csv(text("t_s,D_m,C_m_per_N", rows).encode(), load_step="12 N/m")
    np.testing.assert_allclose(by_step.compliance, C, rtol=1e-15)


def test_sigma_column_and_comments_anywhere():
    rows = [f"{t!r},{c!r},{0.01 * c + 1e-15!r}" for t, c in zip(T, C)]
    rows.insert(4, "# a note between rows")
    creep = parse_creep_csv(text("time_s,compliance_m_per_N,sd", rows).encode(), sigma_column="sd")
    assert creep.sigma_column == "sd" and np.allclose(creep.sigma, 0.01 * np.array(C) + 1e-15, rtol=1e-15)
    with pytest.raises(UserInputError, match="--sigma-column: the header .* has no column 'sigma'"):
        parse_creep_csv(text("time_s,compliance_m_per_N,sd", rows).encode(), sigma_column="sigma")
    bad = [f"{t!r},{c!r},0" for t, c in zip(T, C)]
    with pytest.raises(UserInputError, match="line 3: sd = 0.0 must be > 0"):
        parse_creep_csv(text("time_s,compliance_m_per_N,sd", bad).encode(), sigma_column="sd")


def test_window_keeps_the_samples_inside():
    creep = parse_creep_csv(text().encode()).window(1e-4, 1.0)
    assert np.all((creep.time_s >= 1e-4) & (creep.time_s <= 1.0)) and len(creep) == 6


def test_size_caps_refuse_in_one_line(monkeypatch, tmp_path):
    from porolube.io import creep_csv, table_csv

    monkeypatch.setattr(table_csv, "MAX_ROWS", 5)  # the table reader parses every data file
    with pytest.raises(UserInputError, match="more than 5 data rows"):
        parse_creep_csv(text().encode())
    monkeypatch.setattr(creep_csv, "MAX_BYTES", 100)
    path = tmp_path / "big.csv"
    path.write_text(text())
    with pytest.raises(UserInputError, match="exceeds the 0 MiB limit"):
        read_creep_csv(path)


def test_a_long_file_parses_quickly():
    """1e5 rows in well under the 30 s issue 10 allows for 1e6 (measured ≈ 0.3 s)."""
    import time

    t = np.logspace(-6, 4, 100_000)
    body = "time_s,compliance_m_per_N\n" + "\n".join(f"{a:.10e},{1e-8 * np.log1p(a):.10e}" for a in t)
    start = time.perf_counter()
    creep = parse_creep_csv(body.encode())
    assert len(creep) == 100_000 and time.perf_counter() - start < 10.0


# ----------------------------------------------------------------- property test (issue 10)
from hypothesis import HealthCheck, given, settings, strategies as st  # noqa: E402

_TOKEN = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True, width=64).map(repr),
    st.floats(min_value=1e-9, max_value=1e4).map(lambda x: f"{x:.6g}"),
    st.sampled_from(["", "abc", "1_0", "\u0663", "1,5", " ", "-0", "1e400", "0x10", "nan", "+inf"]),
)
_HEADER = st.sampled_from(["time_s,compliance_m_per_N", "time_s,compliance_m2_per_N", "t_s,D_m,C_m_per_N",
                           "time_s,displacement_m", "time_s,x", "", "time_s,compliance_1_per_Pa,sd"])


@st.composite
def creep_files(draw):
    header = draw(_HEADER)
    width = max(1, header.count(",") + 1)
    if draw(st.booleans()):  # a plausible curve: increasing times, rising compliance with noise
        n = draw(st.integers(0, 40))
        t = np.cumsum(draw(st.lists(st.floats(1e-3, 10.0), min_size=n, max_size=n)) or [0.0])[:n]
        c = 1e-8 * np.log1p(t) * (1 + 0.01 * np.array(draw(st.lists(st.floats(-1, 1), min_size=n, max_size=n))))
        rows = [",".join([repr(float(a)), repr(float(b))] + ["1e-10"] * (width - 2)) for a, b in zip(t, c)]
    else:
        rows = [",".join(draw(st.lists(_TOKEN, min_size=1, max_size=width + 1)))
                for _ in range(draw(st.integers(0, 15)))]
    comments = draw(st.lists(st.sampled_from(["# note", "#", "# µm ünïcode"]), max_size=2))
    bom = "\ufeff" if draw(st.booleans()) else ""
    return bom + "\n".join([*comments, header, *rows]) + "\n"


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(content=creep_files())
def test_any_creep_csv_ends_in_a_documented_exit_within_a_time_bound(tmp_path, capsys, content):
    """Every generated file: exit 0 (fitted), 1 (fitted, a check failed) or 2 (bad input,
    one line), never a traceback, within 30 s (main() is what the script runs)."""
    import time

    from porolube.cli import main

    path = tmp_path / "gen.csv"
    path.write_text(content, encoding="utf-8")
    start = time.perf_counter()
    status = main(["fit", str(path), "--no-plots", "--max-elements", "2", "--out", str(tmp_path / "o")])
    out = capsys.readouterr()
    assert status in (0, 1, 2), (status, out.err)
    assert "Traceback" not in out.out + out.err
    if status == 2:
        assert out.err.startswith("error: ") and out.err.count("\n") == 1, out.err
    assert time.perf_counter() - start < 30.0
