"""Case files: unit parsing, validation messages, overrides, round trips, hashes.

Input-validation tests (no physics is solved): every check asserts the exact
SI number or the one-line message naming the offending key.
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path

import pytest
from pydantic import ValidationError

from porolube.errors import UserInputError
from porolube.io.case import (
    REFERENCE_PRONY,
    Case,
    apply_overrides,
    case_hash,
    load_case,
    parse_case,
    reference_case,
)
from porolube.io.units import parse_quantity

CASES = Path(__file__).resolve().parents[1] / "cases"
RIGID = {"pad": {"kind": "rigid", "permeability": 0.0}}


def with_key(key: str, value, base=RIGID) -> dict:
    """``base`` with the dotted ``key`` (sections only, no arrays) set to ``value``."""
    data = {s: dict(v) for s, v in base.items()}
    section, _, field = key.partition(".")
    if field:
        data.setdefault(section, {})[field] = value
    else:
        data[section] = value
    return data


def error_of(data) -> str:
    with pytest.raises(UserInputError) as info:
        parse_case(data)
    message = str(info.value)
    assert "\n" not in message
    assert not isinstance(info.value, ValidationError)
    assert info.value.__cause__ is None and info.value.__suppress_context__
    return message


# --------------------------------------------------------------------------- units


@pytest.mark.parametrize(
    "text, dimension, si",
    [
        ("25 mm", "length", 0.025),
        ("6.25 mm", "length", 0.00625),
        ("40 um", "length", 4e-5),
        ("40 µm", "length", 4e-5),
        ("40 micrometer", "length", 4e-5),
        ("0.1 Pa*s", "viscosity", 0.1),
        ("100 cP", "viscosity", 0.1),
        ("1e-14 m^2", "area", 1e-14),
        ("1e-16 m**2", "area", 1e-16),
        ("15 MPa", "pressure", 1.5e7),
        ("600 N/m", "load_per_depth", 600.0),
        ("0.6 kN/m", "load_per_depth", 600.0),
        ("0.02 m/s", "speed", 0.02),
        ("20 mm/s", "speed", 0.02),
        ("7.682 s", "time", 7.682),
        ("238 ms", "time", 0.238),
        ("2 %", "dimensionless", 0.02),
        ("1 inch", "length", 0.0254),
    ],
)
def test_unit_strings_convert_to_the_nearest_si_float(text, dimension, si):
    # Decimal arithmetic in the registry: exact, not 3.9999999999999996e-05 for "40 um".
    assert parse_quantity(text, dimension) == si


def test_numbers_are_taken_as_si():
    assert parse_quantity(0.025, "length") == 0.025
    value = parse_quantity(600, "load_per_depth")
    assert value == 600.0 and type(value) is float
    assert parse_quantity("1 darcy", "area") == pytest.approx(9.869233e-13, rel=1e-6)


@pytest.mark.parametrize(
    "key, value, message",
    [
        ("geometry.length", "3 s", 'geometry.length: expected a length (e.g. "25 mm"), got "3 s"'),
        ("geometry.inlet_film", "40 Pa", 'geometry.inlet_film: expected a length (e.g. "25 mm"), got "40 Pa"'),
        ("geometry.film_ratio", "2.2 m", 'geometry.film_ratio: expected a pure number (e.g. "2.2"), got "2.2 m"'),
        ("operation.load", "600 N", 'operation.load: expected a load per unit depth (e.g. "600 N/m"), got "600 N"'),
        ("operation.speed", "0.02 m", 'operation.speed: expected a speed (e.g. "0.02 m/s"), got "0.02 m"'),
        ("lubricant.viscosity", "0.1 Pa", 'lubricant.viscosity: expected a dynamic viscosity (e.g. "0.1 Pa*s"), got "0.1 Pa"'),
        ("pad.youngs_modulus", "15 MN", 'pad.youngs_modulus: expected a pressure or modulus (e.g. "15 MPa"), got "15 MN"'),
    ],
)
def test_wrong_dimension_is_rejected_naming_the_key(key, value, message):
    base = {"pad": {"kind": "rigid", "permeability": 0.0}}
    if key.startswith("pad."):
        base = {"pad": {**base["pad"], key.split(".")[1]: value}}
        assert error_of(base) == message
    else:
        assert error_of(with_key(key, value)) == message


def test_wrong_dimension_in_a_prony_term_names_its_index():
    data = {"pad": {"kind": "flexible", "permeability": 0.0, "prony": [{"g": 0.1, "k": 0.1, "tau": "1 m"}]}}
    assert error_of(data) == 'pad.prony[0].tau: expected a time (e.g. "7.682 s"), got "1 m"'
    data = {"pad": {"kind": "rigid", "permeability": "1e-14 m"}}
    assert error_of(data).startswith('pad.permeability: expected an area (e.g. "1e-16 m^2"), got "1e-14 m"')


@pytest.mark.parametrize("value", ["m^2", "1e-14 mm2", "", "lots", [1e-14], {"k": 1}, True, "nan m^2", float("inf")])
def test_unreadable_quantities_are_rejected_naming_the_key(value):
    message = error_of({"pad": {"kind": "rigid", "permeability": value}})
    assert message.startswith("pad.permeability: ")


# --------------------------------------------------------------------------- impossible values


def pad_with(**fields) -> dict:
    return {"pad": {"kind": "flexible", "permeability": 0.0, **fields}}


@pytest.mark.parametrize(
    "data, message",
    [
        (with_key("lubricant.viscosity", 0.0), "lubricant.viscosity: must be in [1e-06, 1e+06] Pa*s, got 0.0"),
        (with_key("lubricant.viscosity", "-0.1 Pa*s"), 'lubricant.viscosity: must be in [1e-06, 1e+06] Pa*s, got "-0.1 Pa*s"'),
        (with_key("lubricant.viscosity", "-100 cP"), 'lubricant.viscosity: must be in [1e-06, 1e+06] Pa*s, got "-100 cP" (= -0.1 Pa*s)'),
        (with_key("geometry.film_ratio", 1.0), "geometry.film_ratio: must be in (1, 1000], got 1.0"),
        (with_key("geometry.film_ratio", 0.5), "geometry.film_ratio: must be in (1, 1000], got 0.5"),
        (with_key("geometry.inlet_film", 0), "geometry.inlet_film: must be ≥ 1e-08 m, got 0"),
        (with_key("geometry.inlet_film", "-40 um"), 'geometry.inlet_film: must be ≥ 1e-08 m, got "-40 um" (= -4e-05 m)'),
        (with_key("geometry.length", -0.025), "geometry.length: must be in [1e-05, 100] m, got -0.025"),
        (with_key("geometry.pad_height", 0.0), "geometry.pad_height: must be > 0 m, got 0.0"),
        (with_key("operation.load", 0), "operation.load: must be > 0 N/m, got 0"),
        (with_key("operation.speed", -0.02), "operation.speed: must be in [1e-09, 1000] m/s, got -0.02"),
        (with_key("perturbation.load_fraction", 0.0), "perturbation.load_fraction: must be in (0, 0.5], got 0.0"),
        (with_key("perturbation.load_fraction", 0.51), "perturbation.load_fraction: must be in (0, 0.5], got 0.51"),
        (pad_with(permeability=-1e-16), "pad.permeability: must be ≥ 0 m^2, got -1e-16"),
        (pad_with(poisson_ratio=0.5), "pad.poisson_ratio: must be in [0, 0.49999], got 0.5"),
        (pad_with(poisson_ratio=-0.1), "pad.poisson_ratio: must be in [0, 0.49999], got -0.1"),
        (pad_with(youngs_modulus="0 MPa"), 'pad.youngs_modulus: must be in [1000, 1e+12] Pa, got "0 MPa" (= 0 Pa)'),
        (pad_with(slip_coefficient=0.0), "pad.slip_coefficient: must be in [0.01, 10], got 0.0"),
        (pad_with(prony=[{"g": 0.1, "k": 0.1, "tau": 0.0}]), "pad.prony[0].tau: must be ≥ 1e-12 s, got 0.0"),
        (pad_with(prony=[{"g": 0.1, "k": 0.1, "tau": "-2 s"}]), 'pad.prony[0].tau: must be ≥ 1e-12 s, got "-2 s"'),
        (pad_with(prony=[{"g": 1.0, "k": 0.1, "tau": 1.0}]), "pad.prony[0].g: must be in [0, 1), got 1.0"),
        (pad_with(prony=[{"g": 0.1, "k": -0.1, "tau": 1.0}]), "pad.prony[0].k: must be in [0, 1), got -0.1"),
        (
            pad_with(prony=[{"g": 0.5, "k": 0.1, "tau": 1.0}, {"g": 0.5, "k": 0.1, "tau": 2.0}]),
            "pad.prony: shear weights must sum to < 1 (Σg = 1); the long-time shear modulus would not be positive",
        ),
        (
            pad_with(prony=[{"g": 0.1, "k": 0.6, "tau": 1.0}, {"g": 0.1, "k": 0.7, "tau": 2.0}]),
            "pad.prony: bulk weights must sum to < 1 (Σk = 1.3); the long-time bulk modulus would not be positive",
        ),
        (
            pad_with(saturated=False, permeability=1e-15),
            "pad.permeability: must be 0 for a dry pad (saturated = false), got 1e-15 m^2",
        ),
        (
            with_key("geometry.inlet_film", 40),
            "geometry.inlet_film: must be < 0.1 × geometry.length = 0.0025 m (thin-film lubrication), got 40 m",
        ),
        (with_key("numerics.t_end", "10 ns"), "numerics.t_end: must be > t_start = 1e-07 s, got 1e-08 s"),
        (
            with_key("numerics.first_dx", "1 mm"),
            "numerics.first_dx: must be ≤ the uniform cell size 0.0003125 m, got 0.001 m",
        ),
        (with_key("numerics.nx", 1), "numerics.nx: must be ≥ 6 for a rigid pad (the h_o error reaches ~6 % there "
                                        "and grows fast below: docs/case-files.md), got 1"),
    ],
)
def test_impossible_values_are_rejected_naming_the_key(data, message):
    assert error_of(data) == message


def test_boundary_values_are_allowed():
    case = parse_case(
        {
            "pad": {"kind": "flexible", "permeability": 0, "poisson_ratio": 0.0, "prony": []},
            "perturbation": {"load_fraction": 0.5},
        }
    )
    assert case.pad.poisson_ratio == 0.0 and case.perturbation.load_fraction == 0.5
    assert case.pad.prony == () and case.pad.relaxed_shear_modulus == case.pad.shear_modulus
    dry = parse_case({"pad": {"kind": "flexible", "permeability": 0, "saturated": False}})
    assert dry.configuration == "flexible/dry"
    # Σg just below 1 is allowed: the long-time modulus is small but positive (and carries a
    # light load in small strain, see test_case_ranges.py)
    near = parse_case({**pad_with(prony=[{"g": 0.999, "k": 0.0, "tau": 1.0}]), "operation": {"load": 1.0}})
    assert near.pad.relaxed_shear_modulus == pytest.approx(1e-3 * near.pad.shear_modulus, rel=1e-9)


# --------------------------------------------------------------------------- structure and types


@pytest.mark.parametrize(
    "data, message",
    [
        (
            {**RIGID, "geomtry": {}},
            "geomtry: unknown section (valid: name, geometry, operation, lubricant, pad, perturbation, "
            "numerics, output, history); did you mean 'geometry'?",
        ),
        (
            {"pad": {"kind": "rigid", "permeability": 0, "permability": 1e-14}},
            "pad.permability: unknown key (valid: kind, permeability, saturated, slip_coefficient, "
            "youngs_modulus, poisson_ratio, prony); did you mean 'permeability'?",
        ),
        (
            pad_with(prony=[{"g": 0.1, "k": 0.1, "tu": 1.0}]),
            "pad.prony[0].tu: unknown key (valid: g, k, tau); did you mean 'tau'? (and 1 more problem)",
        ),
        (with_key("numerics.bogus", 1), "numerics.bogus: unknown key (valid: nx, ny, first_dx, first_dy, t_start, "
         "t_end, time_tol, newton_tol, max_newton, cavitation, mesh, corner_cell, accuracy, frequency_min, "
         "frequency_max)"),
        ({}, "pad: required section missing (it must set kind, permeability)"),
        ({"pad": {"kind": "rigid"}}, "pad.permeability: required key missing"),
        ({"pad": {"kind": "rigd", "permeability": 0}},
         "pad.kind: expected one of 'rigid' or 'flexible', got \"rigd\"; did you mean 'rigid'?"),
        (with_key("numerics.cavitation", "swift"),
         "numerics.cavitation: expected one of 'none' or 'swift_stieber', got \"swift\""),
        (with_key("geometry", 5), "geometry: expected a table, got 5"),
        (with_key("numerics.nx", 40.5), "numerics.nx: expected an integer, got 40.5"),
        (with_key("numerics.nx", "40"), 'numerics.nx: expected an integer, got "40"'),
        (with_key("output.plots", "yes"), 'output.plots: expected true or false, got "yes"'),
        (with_key("output.directory", 3), "output.directory: expected a string, got 3"),
        (pad_with(prony=5), "pad.prony: expected an array, got 5"),
        (pad_with(prony=[5]), "pad.prony[0]: expected a table, got 5"),
        ({**RIGID, "name": "a b"},
         'name: expected letters, digits and _ . + - (starting with a letter or digit), got "a b"'),
    ],
)
def test_structure_and_type_errors_are_one_line_naming_the_key(data, message):
    assert error_of(data) == message


def test_a_case_must_be_a_table():
    with pytest.raises(UserInputError, match=r"^a case must be a table of sections, got 5$"):
        parse_case(5)


def test_toml_syntax_error_names_file_and_line(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text('name = "x"\n\n[pad]\nkind = rigid\n')
    with pytest.raises(UserInputError) as info:
        load_case(path)
    message = str(info.value)
    assert message.startswith(f"{path}: TOML syntax error: ") and "line 4" in message and "\n" not in message


def test_missing_file_and_directory_are_user_errors(tmp_path):
    with pytest.raises(UserInputError, match=r"^case file not found: .*nope\.toml$"):
        load_case(tmp_path / "nope.toml")
    with pytest.raises(UserInputError, match=r"^case file is a directory: "):
        load_case(tmp_path)
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"name = '\xff'\n")
    with pytest.raises(UserInputError, match=r"binary\.toml: "):
        load_case(binary)


def test_file_errors_are_prefixed_with_the_file(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('[pad]\nkind = "rigid"\npermeability = "1e-14 m^2"\n[lubricant]\nviscosity = "-1 Pa*s"\n')
    with pytest.raises(UserInputError) as info:
        load_case(path)
    assert str(info.value) == f'{path}: lubricant.viscosity: must be in [1e-06, 1e+06] Pa*s, got "-1 Pa*s"'


def test_name_defaults_to_the_file_stem(tmp_path):
    path = tmp_path / "my run.toml"
    path.write_text('[pad]\nkind = "rigid"\npermeability = 0\n')
    assert load_case(path).name == "my_run"


# --------------------------------------------------------------------------- overrides


def test_overrides_set_numbers_unit_strings_bare_strings_and_booleans():
    base = reference_case("rigid_nonporous")
    case = apply_overrides(
        base,
        [
            "pad.permeability=1e-14 m^2",  # the shell removed the quotes: a bare string with units
            'lubricant.viscosity="50 mPa*s"',
            "operation.load=700",
            "numerics.cavitation=swift_stieber",
            "output.vtu=true",
            "geometry.inlet_film = 30 um",
        ],
    )
    assert isinstance(case, Case)
    assert case.pad.permeability == 1e-14
    assert case.lubricant.viscosity == 0.05
    assert case.operation.load == 700.0
    assert case.numerics.cavitation == "swift_stieber"
    assert case.output.vtu is True
    assert case.geometry.inlet_film == 3e-5
    assert base.pad.permeability == 0.0  # frozen input untouched


def test_overrides_reach_into_the_prony_series():
    case = apply_overrides(reference_case("flexible_nonporous"), ["pad.prony[1].tau=3 s", "pad.prony.2.g=0.3"])
    assert case.pad.prony[1].tau == 3.0 and case.pad.prony[1].g == 0.135
    assert case.pad.prony[2].g == 0.3 and case.pad.prony[2].k == 0.31
    assert case.pad.prony[0] == REFERENCE_PRONY[0]
    whole = apply_overrides(case, ['pad.prony=[{g = 0.2, k = 0.1, tau = "1 s"}]'])
    assert len(whole.pad.prony) == 1 and whole.pad.prony[0].g == 0.2 and whole.pad.prony[0].tau == 1.0


def test_overrides_on_raw_data_and_files(tmp_path):
    data = {"pad": {"kind": "rigid", "permeability": 0}}
    out = apply_overrides(data, ["pad.kind=flexible", "numerics.nx=40"])
    assert out == {"pad": {"kind": "flexible", "permeability": 0}, "numerics": {"nx": 40}}
    assert data == {"pad": {"kind": "rigid", "permeability": 0}}
    case = load_case(CASES / "rigid_nonporous.toml", ["pad.permeability=1e-13 m^2"])
    assert case.pad.permeability == 1e-13 and case.configuration == "rigid/porous"


@pytest.mark.parametrize(
    "setting, message",
    [
        ("nonsense", "--set 'nonsense': expected KEY=VALUE, e.g. pad.permeability=\"1e-14 m^2\""),
        ("pad.permeability=", "--set 'pad.permeability=': expected KEY=VALUE, e.g. pad.permeability=\"1e-14 m^2\""),
        ("pad.prony[7].tau=1", "--set pad.prony[7].tau: pad.prony has 4 items (indices 0 to 3)"),
        ("geometry.length.x=1", "--set geometry.length.x: geometry.length is not a table"),
        ("pad..x=1", "--set pad..x: bad key '' (write KEY=VALUE with a dotted ASCII key, e.g. pad.permeability=...)"),
        ("pad.permeability=-1", "pad.permeability: must be ≥ 0 m^2, got -1 (from --set)"),
        ("geometry.lenght=1 mm",
         "geometry.lenght: unknown key (valid: length, pad_height, inlet_film, film_ratio, width); "
         "did you mean 'length'? (from --set)"),
        ("numerics.nx=abc", 'numerics.nx: expected an integer, got "abc" (from --set)'),
    ],
)
def test_bad_overrides_are_one_line(setting, message):
    with pytest.raises(UserInputError) as info:
        apply_overrides(reference_case("rigid_nonporous"), [setting])
    assert str(info.value) == message


# --------------------------------------------------------------------------- round trip and hash


def all_options_case() -> Case:
    return parse_case(
        {
            "name": "everything",
            "geometry": {"length": 0.1 + 0.2, "inlet_film": 1 / 3 * 1e-4, "film_ratio": 3.0},
            "pad": {
                "kind": "flexible",
                "permeability": 0,
                "saturated": False,
                "prony": [{"g": 0.2, "k": 0.05, "tau": "13 ms"}],
                "youngs_modulus": "2.79 MPa",
            },
            "numerics": {"first_dx": "10 um", "first_dy": "5 um", "t_end": "300 s", "cavitation": "swift_stieber"},
            "output": {"directory": 'out "quoted" \\ dir', "plots": False, "vtu": True},
        }
    )


@pytest.mark.parametrize(
    "case",
    [reference_case(n) for n in ("rigid_nonporous", "rigid_porous", "flexible_nonporous")]
    + [reference_case("flexible_porous", 1e-13), all_options_case()],
    ids=lambda c: c.name,
)
def test_toml_round_trip_is_exact(case):
    text = case.to_toml_text()
    again = parse_case(tomllib.loads(text))
    assert again == case
    assert case_hash(again) == case_hash(case)
    assert parse_case(case.to_dict()) == case
    assert '"0.025 m"' in text or case.name == "everything"


def test_toml_text_writes_units():
    text = reference_case("flexible_porous").to_toml_text()
    for line in ('length = "0.025 m"', 'inlet_film = "4e-05 m"', 'load = "600 N/m"', 'viscosity = "0.1 Pa*s"',
                 'permeability = "1e-16 m^2"', 'youngs_modulus = "15000000 Pa"', 'tau = "7.682 s"',
                 't_start = "1e-07 s"'):
        assert line in text


def test_hash_ignores_how_values_are_written():
    written = parse_case({"geometry": {"inlet_film": "40 um", "length": "25 mm"},
                          "pad": {"permeability": "0 m^2", "kind": "rigid"}, "name": "rigid_nonporous"})
    assert case_hash(written) == case_hash(reference_case("rigid_nonporous"))
    assert len(case_hash(written)) == 64 and int(case_hash(written), 16) >= 0


@pytest.mark.parametrize(
    "setting",
    [
        "name=other",
        "geometry.length=25.000001 mm",
        "geometry.film_ratio=2.3",
        "operation.load=601",
        "lubricant.viscosity=0.1000001",
        "pad.kind=flexible",
        "pad.permeability=1e-30",
        "pad.prony[3].tau=5.6170001",
        "perturbation.load_fraction=0.03",
        "numerics.nx=81",
        "numerics.t_end=100",
        "output.plots=false",
    ],
)
@pytest.mark.filterwarnings("ignore::porolube.errors.InputWarning")  # a Prony time on a rigid pad is ignored
def test_hash_changes_when_any_value_changes(setting):
    base = reference_case("rigid_nonporous")
    changed = apply_overrides(base, [setting])
    assert changed != base
    assert case_hash(changed) != case_hash(base)


# --------------------------------------------------------------------------- shipped and reference cases

SHIPPED = sorted(CASES.glob("*.toml"))
PERMEABILITY = {"nonporous": 0.0, "porous_k1e-16": 1e-16, "porous_k1e-15": 1e-15,
                "porous_k1e-14": 1e-14, "porous_k1e-13": 1e-13}


def test_every_reference_case_is_shipped():
    expected = {f"{kind}_{p}.toml" for kind in ("rigid", "flexible") for p in PERMEABILITY}
    assert {p.name for p in SHIPPED} == expected


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_case_has_the_stated_values(path):
    case = load_case(path)
    kind, _, porosity = path.stem.partition("_")
    assert case.name == path.stem
    assert case == reference_case(path.stem)
    assert case.pad.kind == kind and case.pad.permeability == PERMEABILITY[porosity]
    g, o, p = case.geometry, case.operation, case.pad
    assert (g.length, g.pad_height, g.inlet_film, g.film_ratio) == (0.025, 0.00625, 4e-5, 2.2)
    assert (o.load, o.speed, case.lubricant.viscosity) == (600.0, 0.02, 0.1)
    assert (p.saturated, p.slip_coefficient, p.youngs_modulus, p.poisson_ratio) == (True, 0.1, 1.5e7, 0.3)
    assert [(t.g, t.k, t.tau) for t in p.prony] == [
        (0.152, 0.152, 7.682), (0.135, 0.135, 0.238), (0.310, 0.310, 2.229), (0.217, 0.217, 5.617)
    ]
    assert case.perturbation.load_fraction == 0.02
    assert case.load_step == pytest.approx(12.0, rel=1e-15)
    assert g.tilt == pytest.approx(40e-6 * 1.2 / 2.2, rel=1e-15)
    assert g.initial_outlet_film == pytest.approx(40e-6 / 2.2, rel=1e-15)
    assert p.slip_length == pytest.approx(math.sqrt(PERMEABILITY[porosity]) / 0.1, rel=1e-15)
    # docs/theory.md, "Pad equations and boundary conditions": long-time moduli are 0.186 × instantaneous, E∞ = 2.79 MPa, ν∞ = 0.3.
    g_inf, k_inf = p.relaxed_shear_modulus, p.relaxed_bulk_modulus
    assert g_inf / p.shear_modulus == pytest.approx(0.186, rel=1e-12)
    assert 9 * k_inf * g_inf / (3 * k_inf + g_inf) == pytest.approx(2.79e6, rel=1e-12)
    assert (3 * k_inf - 2 * g_inf) / (2 * (3 * k_inf + g_inf)) == pytest.approx(0.3, rel=1e-12)
    assert p.shear_modulus == pytest.approx(1.5e7 / 2.6, rel=1e-15)
    assert p.bulk_modulus == pytest.approx(1.5e7 / 1.2, rel=1e-15)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_case_writes_physics_out_in_full_and_leaves_numerics_to_code(path):
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    assert "numerics" not in data and "output" not in data
    for section in ("geometry", "operation", "lubricant", "pad", "perturbation"):
        assert set(data[section]) == set(type(getattr(reference_case("rigid_nonporous"), section)).model_fields)


def test_reference_case_names_and_permeability():
    assert reference_case("rigid_porous").pad.permeability == 1e-16
    assert reference_case("rigid_porous").name == "rigid_porous_k1e-16"
    chosen = reference_case("flexible_porous", "2.5e-15 m^2")
    assert chosen.pad.permeability == 2.5e-15 and chosen.name == "flexible_porous_k2.5e-15"
    assert reference_case("flexible_porous_k1e-14") == reference_case("flexible_porous", 1e-14)
    assert reference_case("flexible_nonporous").configuration == "flexible/nonporous"
    with pytest.raises(UserInputError, match=r"unknown reference case 'rigid_porus'.*did you mean 'rigid_porous'\?$"):
        reference_case("rigid_porus")
    with pytest.raises(UserInputError, match=r"is nonporous"):
        reference_case("rigid_nonporous", 1e-14)
    with pytest.raises(UserInputError, match=r"needs k > 0"):
        reference_case("rigid_porous", 0.0)
    with pytest.raises(UserInputError, match=r"^pad\.permeability: expected an area"):
        reference_case("rigid_porous", "1e-14 s")


def test_case_is_frozen():
    case = reference_case("rigid_nonporous")
    with pytest.raises(ValidationError):
        case.geometry.length = 1.0  # type: ignore[misc]
    assert hash(case) == hash(reference_case("rigid_nonporous"))


def test_the_case_file_reference_lists_every_key():
    # docs/case-files.md is the reference: every key of every section has a row
    text = (Path(__file__).resolve().parents[1] / "docs" / "case-files.md").read_text(encoding="utf-8")
    for section, info in Case.model_fields.items():
        if section == "name":
            assert "| `name` |" in text
            continue
        assert f"`[{section}]`" in text, section
        for key in info.annotation.model_fields:
            assert f"| `{key}`" in text, f"{section}.{key}"
