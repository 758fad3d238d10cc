"""Classes of bad input a case file or --set can carry, each refused with one line naming a key.

Input-validation tests (no physics is solved).  Each test covers a class of failure,
not one example: quantity strings that are not "number unit", files that are not small
regular UTF-8 TOML files, overrides that smuggle in a second '=' or a line break,
structures nested or sized to exhaust a parser, non-finite numbers.  Also: settings a
configuration ignores warn once each, overridden cases say so in their name, and the
inputs a case was made from can be recorded.
"""
from __future__ import annotations

import os
import time
import tomllib
import warnings
from pathlib import Path

import pytest

from porolube.errors import InputWarning, UserInputError
from porolube.io.case import (
    MAX_CASE_BYTES,
    CaseInputs,
    apply_overrides,
    case_hash,
    load_case,
    load_case_with_inputs,
    parse_case,
    reference_case,
)
from porolube.io.overrides import override_tag
from porolube.io.units import parse_quantity

CASES = Path(__file__).resolve().parents[1] / "cases"
RIGID = {"pad": {"kind": "rigid", "permeability": 0.0}}


def one_line_error(call, *args, **kwargs) -> str:
    with pytest.raises(UserInputError) as info:
        call(*args, **kwargs)
    message = str(info.value)
    assert message.splitlines() == [message], message  # no \n, \r, \u2028, \x85 ...
    assert info.value.__cause__ is None  # and no chained traceback:
    assert info.value.__context__ is None or info.value.__suppress_context__
    return message


def no_warnings(call, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("error", InputWarning)
        return call(*args, **kwargs)


# --------------------------------------------------------------------------- quantity strings


@pytest.mark.parametrize("text, reason", [
    ("25 mm + 1 m", "no arithmetic"),
    ("25 mm - 1 mm", "no arithmetic"),
    ("2*3 mm", "no arithmetic"),
    ("2 * mm", "no arithmetic"),
    ("25 /mm", "no arithmetic"),
    ("3 pi mm", "'pi' is a number"),
    ("1,5 mm", "decimal comma"),
    ("1,500 mm", "decimal comma"),
    ("1.5; 2 mm", "decimal comma or list"),
    ("600 N/m=700", "'=' is not part of a quantity"),
    ("25 mm extra", "not defined"),
    ("25 mm 3", "no arithmetic or trailing text"),
    ("25 mm²", "character '²' is not allowed"),
    ("٣ mm", "character '٣' is not allowed"),
    ("１ mm", "character '１' is not allowed"),
    ("25\u00a0mm", "is not allowed"),
    ("25 mm\n", "control character"),
    ("1_000 mm", "no digit separators"),
    ("1e9999 mm", "exponent"),
    ("0x10 mm", "no arithmetic or trailing text"),
    ("mm", "starts with its number"),
    ("e3 mm", "starts with its number"),
    ("nan mm", "starts with its number"),
    ("inf mm", "starts with its number"),
    ("", "starts with its number"),
    ("   ", "starts with its number"),
    ("5 mm)", "unbalanced parentheses"),
    ("5 (mm", "incomplete"),
    ("5 mm^", "no arithmetic"),
    ("5 ^2", "must follow a unit name"),
    ("5 mm*", "incomplete"),
    ("1" * 101 + " mm", "longer than 100 characters"),
])
def test_quantity_strings_are_one_number_and_one_unit(text, reason):
    message = one_line_error(parse_quantity, text, "length", "geometry.length")
    assert message.startswith('geometry.length: expected a length (e.g. "25 mm"), got ')
    assert reason in message


@pytest.mark.parametrize("text, si", [
    ("25mm", 0.025), (" 25 mm ", 0.025), ("2.5e1 mm", 0.025), (".025 m", 0.025), ("25. mm", 0.025),
    ("+25 mm", 0.025), ("2.5E+1 mm", 0.025), ("25 (mm)", 0.025),
])
def test_quantity_spellings_that_are_one_number_and_one_unit(text, si):
    assert parse_quantity(text, "length") == si


@pytest.mark.parametrize("text, dimension, si", [
    ("0.1 Pa s", "viscosity", 0.1), ("0.1 Pa*s", "viscosity", 0.1), ("0.1 kg/(m*s)", "viscosity", 0.1),
    ("1e-14 m**2", "area", 1e-14), ("1e-14 m^2", "area", 1e-14), ("600 N m^-1", "load_per_depth", 600.0),
    ("2 %", "dimensionless", 0.02), ("2 percent", "dimensionless", 0.02), ("2.2", "dimensionless", 2.2),
])
def test_compound_units(text, dimension, si):
    assert parse_quantity(text, dimension) == pytest.approx(si, rel=1e-15)


def test_a_100000_digit_number_is_refused_quickly():
    start = time.perf_counter()
    for text in ("1" * 100_000 + " mm", "1" * 100_000, "1." + "0" * 100_000 + " mm"):
        message = one_line_error(parse_quantity, text, "length", "geometry.length")
        assert "longer than 100 characters" in message
    assert time.perf_counter() - start < 2.0


@pytest.mark.parametrize("value", [float("nan"), float("inf"), -float("inf"), 10**400, -(10**5000), "1e999 m"],
                         ids=["nan", "inf", "-inf", "1e400", "-1e5000", "1e999 m"])
def test_non_finite_numbers_are_refused_naming_the_key(value):
    message = one_line_error(parse_case, {"pad": {"kind": "rigid", "permeability": 0}, "geometry": {"length": value}})
    assert message.startswith("geometry.length: must be finite, got ")


@pytest.mark.parametrize("toml_value", ["nan", "inf", "-inf", "+nan"])
def test_non_finite_toml_numbers_are_refused_naming_the_key(tmp_path, toml_value):
    path = tmp_path / "case.toml"
    path.write_text(f'[pad]\nkind = "flexible"\npermeability = 0\nyoungs_modulus = {toml_value}\n')
    assert one_line_error(load_case, path).startswith(f"{path}: pad.youngs_modulus: must be finite")


def test_integers_beyond_any_float_are_refused_naming_the_key(tmp_path):
    path = tmp_path / "case.toml"
    path.write_text('[pad]\nkind = "rigid"\npermeability = 0\n[numerics]\nnx = ' + "9" * 4000 + "\n")
    message = one_line_error(load_case, path)
    assert message == f"{path}: numerics.nx: must be ≤ 20000, got an integer of 4000 digits"
    path.write_text('[pad]\nkind = "rigid"\npermeability = 0\n[numerics]\nnx = ' + "9" * 5000 + "\n")
    assert one_line_error(load_case, path) == f"{path}: TOML value error: an integer of more than 4300 digits"


# --------------------------------------------------------------------------- files


def write(tmp_path, content: bytes | str, name="case.toml") -> Path:
    path = tmp_path / name
    path.write_bytes(content.encode() if isinstance(content, str) else content)
    return path


VALID = b'[pad]\nkind = "rigid"\npermeability = 0\n'


def test_a_byte_order_mark_is_accepted(tmp_path):
    with_bom = load_case(write(tmp_path, b"\xef\xbb\xbf" + VALID, "bom.toml"))
    assert with_bom.pad.kind == "rigid" and with_bom.name == "bom"
    assert case_hash(with_bom) == case_hash(load_case(write(tmp_path, VALID, "bom.toml")))


@pytest.mark.parametrize("content, reason", [
    (b"\xff\xfe" + VALID.decode().encode("utf-16-le"), "UTF-16"),
    (b"name = '\xff'\n", "not UTF-8 text (byte 8)"),
    (b"\xef\xbb\xbf\xef\xbb\xbf" + VALID, "TOML syntax error"),
    (b"name = 'a\x00b'\n", "TOML syntax error"),
    (b"x = " + b"[" * 100_000 + b"]" * 100_000, "nested too deeply"),
    (VALID + b"[numerics]\nnx = [[[[[[[1]]]]]]]\n", "nested more than 6 deep"),
])
def test_unreadable_files_are_one_line(tmp_path, content, reason):
    path = write(tmp_path, content)
    message = one_line_error(load_case, path)
    assert message.startswith(f"{path}: ") and reason in message


def test_huge_files_are_refused_before_reading(tmp_path):
    path = tmp_path / "big.toml"
    with path.open("wb") as fh:
        fh.truncate(50 * MAX_CASE_BYTES)  # sparse: no disk used
    start = time.perf_counter()
    assert "larger than a case file can be" in one_line_error(load_case, path)
    assert time.perf_counter() - start < 2.0
    padded = write(tmp_path, VALID + b"#" * MAX_CASE_BYTES, "padded.toml")
    assert "larger than a case file can be" in one_line_error(load_case, padded)
    just = write(tmp_path, VALID + b"#" * (MAX_CASE_BYTES - len(VALID)), "just.toml")
    assert load_case(just).pad.kind == "rigid"


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="needs /dev/zero")
def test_devices_pipes_and_folders_are_not_case_files(tmp_path):
    start = time.perf_counter()
    assert "not a regular file" in one_line_error(load_case, "/dev/zero")
    link = tmp_path / "zero.toml"
    link.symlink_to("/dev/zero")
    assert "not a regular file" in one_line_error(load_case, link)
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    assert "not a regular file" in one_line_error(load_case, fifo)  # and it does not block
    assert time.perf_counter() - start < 2.0
    assert one_line_error(load_case, tmp_path).startswith("case file is a directory: ")
    loop = tmp_path / "loop.toml"
    loop.symlink_to(loop)
    assert "cannot read" in one_line_error(load_case, loop)


@pytest.mark.parametrize("name", ["a\x00b.toml", "x" * 5000 + ".toml", "line\nbreak.toml"])
def test_odd_paths_are_one_line(tmp_path, name):
    message = one_line_error(load_case, str(tmp_path) + "/" + name)
    assert "cannot read" in message or "not found" in message


def test_unreadable_file_is_one_line(tmp_path):
    path = write(tmp_path, VALID)
    path.chmod(0)
    try:
        if os.access(path, os.R_OK):
            pytest.skip("running as a user who can read anything")
        assert "cannot read: Permission denied" in one_line_error(load_case, path)
    finally:
        path.chmod(0o600)


def test_keys_and_values_with_line_breaks_stay_one_line(tmp_path):
    path = write(tmp_path, b'"a\\nb" = 1\n' + VALID)
    assert one_line_error(load_case, path).startswith(f'{path}: "a\\nb": unknown section')
    path = write(tmp_path, VALID + b'[output]\ndirectory = "x\\u2028y"\n')
    message = one_line_error(load_case, path)
    assert message.startswith(f"{path}: output.directory: a folder name cannot hold a line break")
    assert "\\u2028" in message


# --------------------------------------------------------------------------- overrides


@pytest.mark.parametrize("setting, message", [
    ("operation.load=600 N/m=700",
     "--set operation.load: the value '600 N/m=700' contains '=' (one setting is KEY=VALUE; quote a string "
     "that holds '=')"),
    ("operation.load=1\nnumerics.nx=2", "--set 'operation.load=1\\nnumerics.nx=2': contains a line break"),
    ("pad.prony.٣.tau=1 s", "--set pad.prony.٣.tau: bad key '٣'"),
    ("pad.prony[٣].tau=1 s", "--set pad.prony[٣].tau: bad key 'prony[٣]'"),
    ("pad.prony[-1].tau=1 s", "--set pad.prony[-1].tau: bad key 'prony[-1]'"),
    ("géometry.length=1", "--set géometry.length: bad key 'géometry'"),
    ("pad.prony[99999999999999999999].tau=1", "--set pad.prony[99999999999999999999].tau: pad.prony has 4 items"),
    ("pad.prony=" + "[" * 50 + "]" * 50, "--set pad.prony: the value is nested too deeply"),
    ("pad.prony=" + "[" * 5000 + "]" * 5000, "longer than 4000 characters"),
    ("numerics.nx=" + "9" * 3999, "longer than 4000 characters"),
    ("=1", "expected KEY=VALUE"),
    ("  =  ", "expected KEY=VALUE"),
])
def test_malformed_settings_are_one_line(setting, message):
    assert message in one_line_error(apply_overrides, reference_case("flexible_nonporous"), [setting])


def test_a_quoted_value_may_hold_an_equals_sign():
    case = apply_overrides(reference_case("rigid_nonporous"), ['output.directory="runs/a=b"'])
    assert case.output.directory == "runs/a=b"


def test_a_value_with_a_huge_integer_is_one_line():
    message = one_line_error(apply_overrides, reference_case("rigid_nonporous"), ["numerics.nx=" + "9" * 3000])
    assert message.startswith("numerics.nx: must be ≤ 20000, got an integer of 3000 digits")


# --------------------------------------------------------------------------- names of overridden cases


def test_an_overridden_case_says_so_in_its_name():
    base = load_case(CASES / "flexible_porous_k1e-15.toml")
    case = load_case(CASES / "flexible_porous_k1e-15.toml", ['pad.permeability="1e-14 m^2"'])
    tag = override_tag(['pad.permeability="1e-14 m^2"'])
    assert len(tag) == 6 and int(tag, 16) >= 0
    assert case.name == f"flexible_porous_k1e-15+set.{tag}"
    assert base.name == "flexible_porous_k1e-15" and case_hash(case) != case_hash(base)


def test_the_tag_is_stable_and_ignores_spelling():
    assert override_tag(["pad.prony[1].tau=3 s"]) == override_tag(['pad.prony.1.tau = "3 s"'])
    assert override_tag(["operation.load=700"]) == "8b432d"  # pinned: the tag must not drift
    assert override_tag(["operation.load=700"]) != override_tag(["operation.load=701"])
    assert override_tag(["a.b=1", "c.d=2"]) != override_tag(["c.d=2", "a.b=1"])


def test_setting_the_name_leaves_it_as_given():
    case = load_case(CASES / "rigid_nonporous.toml", ["operation.load=700", "name=heavier"])
    assert case.name == "heavier"


def test_the_tagged_name_fits_the_name_limit(tmp_path):
    path = write(tmp_path, b'name = "' + b"n" * 100 + b'"\n' + VALID)
    case = load_case(path, ["operation.load=700"])
    assert len(case.name) == 100 and case.name.endswith("+set." + override_tag(["operation.load=700"]))


def test_inputs_are_recorded_as_given(tmp_path):
    settings = ['pad.permeability="1e-14 m^2"', "numerics.nx=40"]
    case, inputs = load_case_with_inputs(CASES / "rigid_porous_k1e-15.toml", settings)
    assert isinstance(inputs, CaseInputs)
    assert inputs.overrides == tuple(settings) and inputs.overrides_tag == override_tag(settings)
    assert inputs.source == str(CASES / "rigid_porous_k1e-15.toml")
    assert len(inputs.source_sha256) == 64 and inputs.warnings == ()
    assert inputs.to_dict()["overrides"] == settings
    assert case == load_case(CASES / "rigid_porous_k1e-15.toml", settings)
    # the written case reproduces the run: same case, same hash, no overrides needed
    again = tmp_path / "case.toml"
    again.write_text(case.to_toml_text())
    assert no_warnings(load_case, again) == case


# --------------------------------------------------------------------------- settings that do not apply


@pytest.mark.parametrize("data, keys", [
    ({"pad": {"kind": "rigid", "permeability": 1e-15, "youngs_modulus": "1 MPa", "poisson_ratio": 0.4,
              "prony": []}},
     ["pad.youngs_modulus", "pad.poisson_ratio", "pad.prony"]),
    ({"pad": {"kind": "rigid", "permeability": 0, "saturated": False}}, ["pad.saturated"]),
    ({"pad": {"kind": "flexible", "permeability": 0, "slip_coefficient": 0.5}}, ["pad.slip_coefficient"]),
    ({"pad": {"kind": "flexible", "permeability": 0, "saturated": False, "slip_coefficient": 0.5}},
     ["pad.slip_coefficient"]),
    ({"pad": {"kind": "rigid", "permeability": 0}, "geometry": {"pad_height": "1 mm"},
      "numerics": {"ny": 4, "first_dy": "10 um"}, "output": {"vtu": True}},
     ["geometry.pad_height", "numerics.ny", "numerics.first_dy", "output.vtu"]),
])
def test_each_ignored_setting_warns_once_naming_its_key(data, keys):
    with pytest.warns(InputWarning) as record:
        parse_case(data)
    messages = [str(w.message) for w in record]
    assert [m.split(":")[0] for m in messages] == keys
    assert all("does not apply" in m and "\n" not in m for m in messages)


def test_ignored_settings_from_set_say_so(tmp_path):
    with pytest.warns(InputWarning, match=r"^.*rigid_nonporous\.toml: pad\.youngs_modulus: does not apply "
                                          r"\(a rigid pad does not deform\); it is ignored \(from --set\)$"):
        _, inputs = load_case_with_inputs(CASES / "rigid_nonporous.toml", ["pad.youngs_modulus=2 MPa"])
    assert len(inputs.warnings) == 1


@pytest.mark.parametrize("path", sorted(CASES.glob("*.toml")), ids=lambda p: p.stem)
def test_shipped_cases_and_their_written_form_give_no_warning(path, tmp_path):
    case = no_warnings(load_case, path)
    written = tmp_path / "case.toml"
    written.write_text(case.to_toml_text())
    assert no_warnings(load_case, written) == case


def test_defaults_spelled_out_give_no_warning():
    # a rigid nonporous pad that writes the reference pad's moduli and Prony series (as the
    # shipped file does) ignores nothing that differs from what it would use anyway
    data = tomllib.loads((CASES / "rigid_nonporous.toml").read_text())
    no_warnings(parse_case, data)
    for name in ("rigid_nonporous", "rigid_porous", "flexible_nonporous", "flexible_porous"):
        no_warnings(parse_case, tomllib.loads(reference_case(name).to_toml_text()))
