"""Sweep files (issue 15): the smallest file as written, the design's expansion, and one-line errors.

Input-validation tests (nothing is solved): each asserts the exact cases a file expands to
(their SI values and case hashes against cases built by hand) or the exact one-line message
naming the sweep file and the key.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from porolube.errors import UserInputError
from porolube.io.case import apply_overrides, case_hash, load_case, reference_case
from porolube.io.names import at_frequency, case_key_column, label, name
from porolube.io.sweep_file import key_unit, latin_hypercube, load_sweep, parse_sweep

ROOT = Path(__file__).resolve().parents[2]

SMALLEST = '''base = "rigid_nonporous"            # a reference name or a case-file path
method = "harmonic"
frequencies_hz = [0.5, 1, 2]
[grid]                              # the product of these lists
"pad.permeability" = ["0 m^2", "1e-15 m^2", "1e-14 m^2"]
"operation.load" = ["400 N/m", "600 N/m", "800 N/m"]
'''


def _error(data, source="s.toml") -> str:
    with pytest.raises(UserInputError) as info:
        parse_sweep(data, source=source)
    message = str(info.value)
    assert "\n" not in message
    return message


def test_smallest_file_exactly_as_written(tmp_path):
    path = tmp_path / "smallest.toml"
    path.write_text(SMALLEST)
    spec = load_sweep(path)
    assert spec.method == "harmonic" and spec.analyses == ("harmonic",)
    assert spec.frequencies_hz == (0.5, 1.0, 2.0)
    assert spec.shape == (3, 3) and len(spec.points) == 9 and len(spec.unique_cases()) == 9
    assert spec.columns() == {"pad.permeability": "pad.permeability_m2", "operation.load": "operation.load_N_per_m"}
    # the product, first key slowest; each case equals the base with --set of the two values
    expect = [(k, w) for k in (0.0, 1e-15, 1e-14) for w in (400.0, 600.0, 800.0)]
    for point, (k, w) in zip(spec.points, expect):
        assert point.values == {"pad.permeability": k, "operation.load": w}
        by_hand = apply_overrides(reference_case("rigid_nonporous").to_dict(),
                                  [f"pad.permeability={k!r}", f"operation.load={w!r}"])
        from porolube.io.case import parse_case

        assert point.key == case_hash(parse_case(by_hand))
        assert point.case.name == "rigid_nonporous"
    assert spec.points[0].case.configuration == "rigid/nonporous"
    assert spec.points[3].case.configuration == "rigid/porous"


def test_ranges_zip_overrides_and_case_file_base(tmp_path):
    (tmp_path / "cases").mkdir()
    (tmp_path / "cases" / "mine.toml").write_text((ROOT / "cases" / "rigid_porous_k1e-14.toml").read_text())
    spec = parse_sweep({
        "base": "cases/mine.toml",
        "overrides": {"numerics": {"nx": 40}, "lubricant.viscosity": "50 mPa*s"},
        "grid": {"pad.permeability": {"start": "1e-16 m^2", "stop": "1e-13 m^2", "num": 4, "scale": "log"}},
        "zip": {"operation.load": {"start": 400, "stop": 800, "num": 3}, "operation.speed": ["1 cm/s", 0.02, 0.03]},
    }, source="x.toml", base_dir=tmp_path)
    assert spec.shape == (4, 3)
    # log ranges round to 12 digits, so the values are the decades exactly
    assert [p.values["pad.permeability"] for p in spec.points[::3]] == [1e-16, 1e-15, 1e-14, 1e-13]
    assert [(p.values["operation.load"], p.values["operation.speed"]) for p in spec.points[:3]] == [
        (400.0, 0.01), (600.0, 0.02), (800.0, 0.03)]
    base = load_case(tmp_path / "cases" / "mine.toml")
    assert all(p.case.numerics.nx == 40 and p.case.lubricant.viscosity == 0.05 for p in spec.points)
    assert all(p.case.name == base.name for p in spec.points)
    assert spec.overrides == ("numerics.nx=40", 'lubricant.viscosity="50 mPa*s"')
    assert [a.kind for a in spec.axes] == ["grid", "zip"] and spec.axes[1].scales == ("linear", "list")


def test_integer_range_and_prony_key():
    spec = parse_sweep({"base": "rigid_nonporous", "grid": {"numerics.nx": {"start": 20, "stop": 80, "num": 4},
                                                            "pad.prony[2].tau": ["1 s", "3 s"]}})
    assert [p.values["numerics.nx"] for p in spec.points[::2]] == [20, 40, 60, 80]
    assert [p.case.pad.prony[2].tau for p in spec.points[:2]] == [1.0, 3.0]
    assert spec.columns()["pad.prony[2].tau"] == "pad.prony[2].tau_s"


def test_repeated_values_are_one_case():
    spec = parse_sweep({"base": "rigid_nonporous", "grid": {"operation.load": [600, "600 N/m", 700]}})
    assert len(spec.points) == 3 and len(spec.unique_cases()) == 2


def test_latin_hypercube_strata_and_seed():
    u = latin_hypercube(50, 3, seed=7)
    assert u.shape == (50, 3) and np.all((u >= 0) & (u < 1))
    for j in range(3):  # every stratum [i/n, (i+1)/n) holds exactly one point, in every dimension
        assert sorted(np.floor(u[:, j] * 50).astype(int)) == list(range(50))
    assert np.array_equal(u, latin_hypercube(50, 3, seed=7))
    assert not np.array_equal(u, latin_hypercube(50, 3, seed=8))
    spec = parse_sweep({"base": "rigid_nonporous", "sample": {
        "n": 8, "seed": 3, "pad.permeability": {"low": "1e-16 m^2", "high": "1e-13 m^2", "scale": "log"},
        "operation.load": {"low": 400, "high": 800}}})
    k = np.array([p.values["pad.permeability"] for p in spec.points])
    w = np.array([p.values["operation.load"] for p in spec.points])
    assert sorted(np.floor((np.log10(k) + 16) / 3 * 8).astype(int)) == list(range(8))
    assert sorted(np.floor((w - 400) / 400 * 8).astype(int)) == list(range(8))
    again = parse_sweep({"base": "rigid_nonporous", "sample": {
        "n": 8, "seed": 3, "pad.permeability": {"low": "1e-16 m^2", "high": "1e-13 m^2", "scale": "log"},
        "operation.load": {"low": 400, "high": 800}}})
    assert [p.key for p in again.points] == [p.key for p in spec.points]  # same seed: same cases, same hashes


def test_names_of_sweep_columns():
    assert at_frequency("storage_N_per_m2", 1) == "storage_N_per_m2_at_1Hz"
    assert at_frequency("loss_factor", 0.5) == "loss_factor_at_0.5Hz"
    assert at_frequency("fitted_damping_Ns_per_m2", 2e-3) == "fitted_damping_Ns_per_m2_at_0.002Hz"
    assert label("storage_N_per_m2_at_1Hz") == "storage K′ at 1 Hz (N/m², per unit depth)"
    assert label("pad.permeability_m2") == "pad.permeability (m²)"
    assert name("operation.load_N_per_m").per_depth
    assert case_key_column("lubricant.viscosity", key_unit("lubricant.viscosity")) == "lubricant.viscosity_Pa_s"
    assert key_unit("pad.kind") == "" and key_unit("pad.prony[0].tau") == "s"


BASE = {"base": "rigid_nonporous"}


@pytest.mark.parametrize("data, message", [
    ({**BASE, "grid": {"pad.permeabilty": ["0 m^2"]}},
     's.toml: grid."pad.permeabilty"[0] = "0 m^2": unknown key (valid: kind, permeability, saturated, '
     "slip_coefficient, youngs_modulus, poisson_ratio, prony); did you mean 'permeability'?"),
    ({**BASE, "grid": {"pad.permeability": []}}, 's.toml: grid."pad.permeability": empty list (give at least one '
                                                 'value)'),
    ({**BASE, "grid": {"pad.permeability": {"start": 0, "stop": "1e-14 m^2", "num": 3, "scale": "log"}}},
     's.toml: grid."pad.permeability".start = 0: a log range needs both ends > 0 (it cannot include 0); use '
     'scale = "linear" or list the values'),
    ({**BASE, "zip": {"pad.permeability": [0, 1e-15], "operation.load": [400, 500, 600]}},
     's.toml: zip: conflicting lengths ("pad.permeability" has 2, "operation.load" has 3); zipped keys need '
     'equally many values'),
    ({**BASE, "grid": {"pad.permeability": ["-1 m^2"]}},
     's.toml: grid."pad.permeability"[0] = "-1 m^2": must be ≥ 0 m^2, got "-1 m^2"'),
    ({**BASE, "grid": {"operation.load": ["3 s"]}},
     's.toml: grid."operation.load"[0] = "3 s": expected a load per unit depth (e.g. "600 N/m"), got "3 s"'),
    ({**BASE, "grid": {"geometry.length": ["0.1 mm"]}},
     's.toml: grid."geometry.length"[0] = "0.1 mm": the case rejects it: geometry.inlet_film: must be < 0.1 × '
     "geometry.length = 1e-05 m (thin-film lubrication), got 4e-05 m"),
    ({**BASE, "grid": {"pad.prony[7].tau": ["1 s"]}},
     's.toml: grid."pad.prony[7].tau"[0]: pad.prony has 4 items (indices 0 to 3)'),
    ({**BASE, "grid": {"pad..x": [1]}},
     "s.toml: grid.\"pad..x\": bad key part '' (a case key is dotted, e.g. pad.permeability or pad.prony[2].tau)"),
    ({**BASE, "grid": {"pad.kind": ["rigid", "flexble"]}},
     's.toml: grid."pad.kind"[1] = "flexble": expected one of \'rigid\' or \'flexible\', got "flexble"; '
     "did you mean 'flexible'?"),
    ({**BASE, "grid": {"pad.kind": {"start": 1, "stop": 2, "num": 2}}},
     's.toml: grid."pad.kind".start = 1: expected one of \'rigid\' or \'flexible\', got 1'),
    ({**BASE, "grid": {"numerics.nx": {"start": 20, "stop": 80, "num": 0}}},
     's.toml: grid."numerics.nx".num: expected an integer from 1 to 100000, got 0'),
    ({**BASE, "grid": {"operation.load": {"start": 400, "stop": 800, "num": 3, "step": 1}}},
     's.toml: grid."operation.load".step: unknown key (valid: num, scale, start, stop); did you mean \'stop\'?'),
    ({**BASE, "grid": {"operation.load": {"start": 400, "num": 3}}},
     's.toml: grid."operation.load": a range needs start, stop, num (and optionally scale = "linear" or "log"); '
     "stop is missing"),
    ({**BASE, "grid": {"operation.load": 600}},
     's.toml: grid."operation.load": expected a list of values or a range {start, stop, num, scale}, got 600'),
    ({**BASE, "grid": {"operation.load": [600]}, "zip": {"operation.load": [700]}},
     's.toml: zip."operation.load": operation.load is swept twice ([grid] and [zip])'),
    ({**BASE, "overrides": {"operation.load": 500}, "grid": {"operation.load": [600]}},
     's.toml: overrides."operation.load": the key is also swept; set it in one place'),
    ({**BASE, "overrides": {"pad.youngs_modulus": "3 s"}, "grid": {"operation.load": [600]}},
     's.toml: overrides: the base case rejects them: pad.youngs_modulus: expected a pressure or modulus '
     '(e.g. "15 MPa"), got "3 s"'),
    ({**BASE, "methd": "harmonic", "grid": {"operation.load": [600]}},
     "s.toml: methd: unknown key (valid: base, method, frequencies_hz, load_curve, plots, name, overrides, grid, "
     "zip, sample); did you mean 'method'?"),
    ({**BASE, "method": "harmonc", "grid": {"operation.load": [600]}},
     "s.toml: method: expected one of 'harmonic', 'creep', 'both' or 'history', got \"harmonc\""),
    ({**BASE, "frequencies_hz": [1, 0], "grid": {"operation.load": [600]}},
     "s.toml: frequencies_hz: item 1: expected a frequency in Hz (a number > 0), got 0"),
    ({**BASE, "frequencies_hz": [1, 1.0], "grid": {"operation.load": [600]}},
     "s.toml: frequencies_hz: item 1: 1 Hz is listed twice"),
    ({**BASE, "frequencies_hz": [], "grid": {"operation.load": [600]}},
     "s.toml: frequencies_hz: empty list (give at least one frequency in Hz, or leave the key out)"),
    (BASE, "s.toml: nothing is swept: give [grid], [zip] or [sample] with at least one key"),
    ({"grid": {"operation.load": [600]}},
     "s.toml: base: required key missing (a reference-case name or a case-file path)"),
    ({"base": "rigid_nonporus", "grid": {"operation.load": [600]}},
     "s.toml: base: unknown reference case 'rigid_nonporus' (valid: rigid_nonporous, rigid_porous, "
     "flexible_nonporous, flexible_porous, or <kind>_porous_k<k>); did you mean 'rigid_nonporous'? (or give a "
     "case-file path ending in .toml)"),
    ({"base": "cases/nothere.toml", "grid": {"operation.load": [600]}},
     "s.toml: base: case file not found: cases/nothere.toml"),
    ({**BASE, "sample": {"n": 4, "pad.permeability": {"low": 0, "high": 1e-14}}},
     "s.toml: sample.seed: expected an integer ≥ 0 (the samples repeat with the seed), got nothing"),
    ({**BASE, "sample": {"n": 4, "seed": 1}},
     's.toml: sample: no keys to sample (add e.g. "pad.permeability" = {low = "1e-16 m^2", high = "1e-13 m^2", '
     'scale = "log"})'),
])
def test_bad_sweep_files_one_line(data, message):
    assert _error(data) == message


def test_cross_key_rejection_names_the_case():
    # each value alone is fine; together the shear weights sum to 1.112 ≥ 1
    message = _error({"base": "flexible_porous_k1e-15",
                      "grid": {"pad.prony[0].g": [0.152, 0.3], "pad.prony[2].g": [0.31, 0.45]}})
    assert message.startswith("s.toml: case 3 (pad.prony[0].g = 0.3, pad.prony[2].g = 0.45): the case rejects it: "
                              "pad.prony: shear weights must sum to < 1")


def test_toml_errors_name_the_file(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('base = "rigid_nonporous"\n[grid\n')
    with pytest.raises(UserInputError, match=r"bad\.toml: TOML syntax error: .*line 2"):
        load_sweep(bad)
    with pytest.raises(UserInputError, match="sweep file not found"):
        load_sweep(tmp_path / "none.toml")


def test_range_values_are_the_rounded_grid():
    spec = parse_sweep({**BASE, "grid": {"operation.speed": {"start": "1 cm/s", "stop": "3 cm/s", "num": 7}}})
    got = [p.values["operation.speed"] for p in spec.points]
    assert got == [float(f"{v:.12g}") for v in np.linspace(0.01, 0.03, 7)]
    assert math.isclose(got[3], 0.02, rel_tol=0, abs_tol=0)
