"""Property tests over case files, --set values and quantity strings (hypothesis).

Every generated input ends, within a time bound, in a valid Case or in a
UserInputError whose message is one line that names a key; every warning is one
line naming a key; and a valid case, handed to the steady solver, gives a steady
state or a NoSteadyStateError, never anything else.  The example counts are small
so the whole file runs in well under 20 s.
"""
from __future__ import annotations

import math
import re
import string
import time
import tomllib
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from porolube.coupled.film_check import check_film_mesh
from porolube.coupled.models import model_for
from porolube.errors import InputWarning, NoSteadyStateError, UserInputError
from porolube.film.closed_form import wedge_load
from porolube.io.case import Case, load_case, parse_case, reference_case
from porolube.io.units import parse_quantity

CASES = Path(__file__).resolve().parents[1] / "cases"
SECTIONS = {name: list(Case.model_fields[name].annotation.model_fields) for name in Case.model_fields if name != "name"}
#: How long one input may take to be accepted or refused (s): the typical is a few ms, the
#: slowest valid case (a 20 000-cell film checked at two loads) 0.9 s; the margin is for a loaded
#: machine.  An unbounded parse (a 100 000-digit number in pint) took minutes.
TIME_BOUND = 5.0
#: A message names a key: a dotted key (escaped characters allowed) then ": ", or a --set setting.
NAMES_A_KEY = re.compile(r'^(?:--set \S|(?:[^\s:"]|"(?:[^"\\]|\\.)*")+: )')

reference_case("flexible_porous")  # import and warm up the mesh and film modules outside the timings

# --------------------------------------------------------------------------- strategies

UNITS = ["", "m", "mm", "um", "µm", "nm", "Pa", "MPa", "kPa", "N/m", "kN/m", "Pa*s", "mPa*s", "cP", "s", "ms",
         "m^2", "m**2", "darcy", "%", "m/s", "mm/s", "kg/(m*s)", "Pa s", "N", "m²", "pi", "mm + 1 m", "mm extra",
         "mm)", "(m", "*m", "=1", ",5 mm", "e", "1 mm"]
NUMBERS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-(10**40), 10**40).map(str),
    st.sampled_from(["1,5", "1_000", "٣", "１", "²", ".5", "5.", "-0", "+2e-3", "1e999", "1e-999", "0x10", "", " "]),
)
QUANTITY_TEXT = st.one_of(
    st.builds(lambda n, sep, u: f"{n}{sep}{u}", NUMBERS, st.sampled_from(["", " ", "  ", "\t"]), st.sampled_from(UNITS)),
    st.text(max_size=30),
    st.text(alphabet=string.digits + "eE.+-*/^ ()%mMPa", max_size=25),
)
SCALARS = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-(10**30), 10**30),
    st.booleans(),
    QUANTITY_TEXT,
    st.sampled_from(["rigid", "flexible", "none", "swift_stieber", "porolube-out"]),
)
VALUES = st.recursive(SCALARS, lambda inner: st.one_of(st.lists(inner, max_size=3),
                                                       st.dictionaries(st.sampled_from(["g", "k", "tau", "x"]), inner,
                                                                       max_size=3)), max_leaves=6)
ODD_KEYS = st.one_of(st.text(min_size=1, max_size=12), st.sampled_from(["", "a.b", "a\nb", "x\u2028", "é", "0"]))


@st.composite
def case_data(draw):
    """A case-like mapping: mostly known sections and keys, with arbitrary values and some odd keys."""
    data: dict = {}
    if draw(st.booleans()):
        data["name"] = draw(st.one_of(st.text(max_size=20), st.sampled_from(["ok", "a b", "x" * 120])))
    pad = {"kind": draw(st.sampled_from(["rigid", "flexible", "rigd", 3])),
           "permeability": draw(st.one_of(st.sampled_from([0, 0.0, 1e-15, "1e-14 m^2", -1e-16]), VALUES))}
    data["pad"] = pad
    for section in draw(st.lists(st.sampled_from(list(SECTIONS)), max_size=4, unique=True)):
        table = data.setdefault(section, {})
        for key in draw(st.lists(st.sampled_from(SECTIONS[section]), max_size=3, unique=True)):
            table[key] = draw(VALUES)
        if draw(st.integers(0, 9)) == 0:
            table[draw(ODD_KEYS)] = draw(SCALARS)
    if draw(st.integers(0, 9)) == 0:
        data[draw(ODD_KEYS)] = draw(VALUES)
    return data


def log_uniform(low: float, high: float):
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: 10.0**e)


SETTING_KEYS = st.one_of(
    st.sampled_from([f"{s}.{k}" for s, keys in SECTIONS.items() for k in keys]),
    st.sampled_from(["pad.prony[1].tau", "pad.prony.2.g", "pad.prony[9].k", "name", "pad..x", "géometry.length",
                     "pad.prony.٣.tau", "numerics", ""]),
    st.text(max_size=15),
)
SETTING_VALUES = st.one_of(QUANTITY_TEXT, st.sampled_from(['"25 mm"', "true", "[1, 2]", "[[[[[[1]]]]]]", "{a = 1}",
                                                           '"a=b"', "600 N/m=700", "1\n2", "9" * 5000]),
                           st.text(max_size=20))
ODD_SETTINGS = st.builds(lambda k, eq, v: f"{k}{eq}{v}", SETTING_KEYS, st.sampled_from(["=", " = ", "==", ""]),
                         SETTING_VALUES)
#: Plausible settings: a numeric key and a number with a unit of its kind, a decade or two either side.
PLAUSIBLE = {
    "geometry.length": ("mm", 25), "geometry.pad_height": ("mm", 6.25), "geometry.inlet_film": ("um", 40),
    "geometry.film_ratio": ("", 2.2), "operation.load": ("N/m", 600), "operation.speed": ("mm/s", 20),
    "lubricant.viscosity": ("Pa*s", 0.1), "pad.permeability": ("m^2", 1e-15), "pad.slip_coefficient": ("", 0.1),
    "pad.youngs_modulus": ("MPa", 15), "pad.poisson_ratio": ("", 0.3), "pad.prony[1].tau": ("s", 0.238),
    "perturbation.load_fraction": ("", 0.02), "numerics.first_dx": ("um", 2.5), "numerics.t_start": ("s", 1e-7),
    "numerics.t_end": ("s", 1e4), "numerics.time_tol": ("", 1e-3), "numerics.newton_tol": ("", 1e-10),
}
PLAUSIBLE_SETTINGS = st.builds(
    lambda key, factor, quoted: (lambda unit, ref: f"{key}=" + (f'"{ref * factor!r} {unit}"' if quoted and unit else
                                                                  f"{ref * factor!r} {unit}".strip()))(*PLAUSIBLE[key]),
    st.sampled_from(sorted(PLAUSIBLE)), log_uniform(1e-2, 1e2), st.booleans())
SETTINGS = st.one_of(ODD_SETTINGS, PLAUSIBLE_SETTINGS, PLAUSIBLE_SETTINGS)


def outcome(call):
    """Run ``call``; check it gives a Case (warnings one line each, naming a key) or a one-line
    UserInputError naming a key, within TIME_BOUND.  Returns the Case or None."""
    start = time.perf_counter()
    case = None
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            case = call()
        except UserInputError as exc:
            message = str(exc)
            assert message.splitlines() == [message], message
            assert NAMES_A_KEY.match(message), message
            assert exc.__cause__ is None and (exc.__context__ is None or exc.__suppress_context__)
    elapsed = time.perf_counter() - start
    assert elapsed < TIME_BOUND, elapsed
    if case is not None:
        assert isinstance(case, Case)
    for w in caught:
        assert issubclass(w.category, InputWarning), w
        text = str(w.message)
        assert text.splitlines() == [text] and NAMES_A_KEY.match(text), text
    return case


# --------------------------------------------------------------------------- properties

PROPERTY = settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow],
                    derandomize=True)


@PROPERTY
@given(case_data())
def test_any_case_data_is_a_case_or_one_line_naming_a_key(data):
    outcome(lambda: parse_case(data))


@PROPERTY
@given(st.lists(SETTINGS, min_size=1, max_size=3), st.sampled_from(sorted(CASES.glob("*.toml"))))
def test_any_set_value_is_a_case_or_one_line_naming_a_key(overrides, path):
    case = outcome(lambda: load_case(path, overrides))
    if case is not None and not any(re.match(r"\s*name\s*=", o) for o in overrides):
        assert re.fullmatch(re.escape(path.stem) + r"\+set\.[0-9a-f]{6}", case.name), case.name


@settings(max_examples=80, deadline=None, derandomize=True)
@given(st.one_of(st.binary(max_size=200), st.text(max_size=200).map(str.encode),
                 st.builds(lambda d: _toml(d).encode(), case_data())))
def test_any_file_is_a_case_or_one_line(tmp_path_factory, content):
    path = tmp_path_factory.mktemp("prop") / "case.toml"
    path.write_bytes(content)
    start = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", InputWarning)
            load_case(path)
    except UserInputError as exc:
        message = str(exc)
        assert message.splitlines() == [message] and message.startswith(f"{path}: "), message
    assert time.perf_counter() - start < TIME_BOUND


def _toml(data) -> str:
    """A best-effort TOML rendering of generated data (strings quoted, tables as sections)."""
    def scalar(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, float):
            return "nan" if math.isnan(v) else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
        if isinstance(v, int):
            return str(v)
        if isinstance(v, list):
            return "[" + ", ".join(scalar(x) for x in v) + "]"
        if isinstance(v, dict):
            return "{" + ", ".join(f"{_key(k)} = {scalar(x)}" for k, x in v.items()) + "}"
        return '"' + str(v).replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'

    lines = [f"{_key(k)} = {scalar(v)}" for k, v in data.items() if not isinstance(v, dict)]
    for section, table in data.items():
        if isinstance(table, dict):
            lines.append(f"[{_key(section)}]")
            lines += [f"{_key(k)} = {scalar(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def _key(k) -> str:
    return k if re.fullmatch(r"[A-Za-z0-9_-]+", str(k)) else '"' + str(k).replace("\\", "\\\\").replace(
        '"', '\\"').replace("\n", "\\n") + '"'


@settings(max_examples=200, deadline=None, derandomize=True)
@given(QUANTITY_TEXT, st.sampled_from(["length", "area", "pressure", "viscosity", "load_per_depth", "speed",
                                       "time", "dimensionless"]))
def test_any_quantity_text_is_a_finite_float_or_one_line(text, dimension):
    start = time.perf_counter()
    try:
        value = parse_quantity(text, dimension, "k")
        assert math.isfinite(value)
    except UserInputError as exc:
        message = str(exc)
        assert message.splitlines() == [message] and message.startswith("k: "), message
    assert time.perf_counter() - start < TIME_BOUND / 5


@settings(max_examples=60, deadline=None, derandomize=True)
@given(st.floats(-1e6, 1e6, allow_nan=False).filter(lambda x: abs(x) > 1e-6),
       st.sampled_from([("mm", 1e-3), ("um", 1e-6), ("m", 1.0), ("km", 1e3)]), st.sampled_from(["", " "]))
def test_number_and_unit_is_the_number_times_the_unit(number, unit, sep):
    name, factor = unit
    assert parse_quantity(f"{number!r}{sep}{name}", "length") == pytest.approx(number * factor, rel=1e-14)


@st.composite
def physical_cases(draw):
    """Dimensionless groups spread log-uniformly over and beyond the documented ranges (thin film
    h_i/L, tilt, the plane slider's h_o/m for the load, pad depth, strain), on cheap meshes."""
    kind = draw(st.sampled_from(["rigid", "rigid", "flexible"]))
    length = draw(log_uniform(1e-6, 1e3))
    inlet = length * draw(log_uniform(1e-7, 0.3))
    ratio = draw(st.floats(1.0, 20.0))
    tilt = inlet - inlet / ratio
    mu, speed = draw(log_uniform(1e-7, 1e7)), draw(log_uniform(1e-10, 1e4))
    eta = draw(log_uniform(1e-6, 1e6))  # the plane slider's h_o/m at the drawn load
    load = wedge_load(eta * tilt, tilt, length, mu, speed) if tilt > 0 else 1.0
    data = {
        "pad": {"kind": kind, "permeability": draw(st.one_of(st.just(0.0), log_uniform(1e-32, 1e-2) .map(
            lambda r: r * inlet**2)))},
        "geometry": {"length": length, "inlet_film": inlet, "film_ratio": ratio},
        "operation": {"load": load, "speed": speed},
        "lubricant": {"viscosity": mu},
        "numerics": {"nx": draw(st.integers(4, 40)), "t_start": 1e-7 * min(1.0, 0.02 / speed)},
    }
    if data["pad"]["permeability"] > 0 or kind == "flexible":
        data["geometry"]["pad_height"] = length * draw(log_uniform(1e-5, 2.0))
        data["numerics"]["ny"] = draw(st.integers(1, 8))
    if kind == "flexible":
        data["numerics"]["nx"] = draw(st.integers(10, 20))
        strain = draw(log_uniform(1e-6, 1.0))  # (W + ΔW)/(L E0), about 5 × that of E∞
        data["pad"]["youngs_modulus"] = min(max(load / (length * strain), 1.0), 1e14)
    return data


@settings(max_examples=100, deadline=None, derandomize=True)
@given(physical_cases())
def test_a_valid_case_solves_or_says_there_is_no_steady_state(data):
    case = outcome(lambda: parse_case(data))
    if case is None or outcome(lambda: check_film_mesh(case) or case) is None:
        return  # refused on reading, or by the film-mesh check a run starts with
    try:
        result = model_for(case).steady()  # the case's load, Newton tolerance and iteration cap
    except NoSteadyStateError as exc:
        assert str(exc).splitlines() == [str(exc)]
        return
    assert math.isfinite(result.h_o) and result.h_o > 0 and result.min_film > 0
    assert result.load == pytest.approx(case.operation.load, rel=1e-8)
    assert result.h_o + case.geometry.tilt < 0.2 * case.geometry.length  # still a thin film


def test_generated_toml_reads_back():
    # the renderer used above writes valid TOML for ordinary data
    assert tomllib.loads(_toml({"pad": {"kind": "rigid", "permeability": 0.0}, "name": "a b"})) == {
        "name": "a b", "pad": {"kind": "rigid", "permeability": 0.0}}
