"""The design explorer's update function and page, without a browser (issue 16).

* the design of a case turns back into the same case (equal hash) at the default mesh
  level, and the coarse level is 40 × 12;
* the sliders: log sliders round to three significant digits, the permeability's lowest
  stop is k = 0, linear sliders round to their step, and position(value) inverts value;
* an update equals an independent route: h_o of a freshly built model (relative 1e-12) and
  its K*(ω) (relative 1e-10); the page's h_o that of ``porolube.run(case, ("harmonic",))``;
* a rigid impermeable pad with a *reused* bearing at a new W, U, h_i and a against the
  plane slider's closed forms (h_o, K = −dW/dh_o, B): within 1e-3, 5e-3, 5e-3 at 40 cells
  (measured 2.5e-4, 1.3e-3, 1.3e-3; the O(Δx²) error of the film);
* reuse: a change of W, U, h_i, a (and of μ at k = 0) keeps the pad and its modal basis,
  and gives the fresh model's h_o and K* (relative 1e-10); μ at k > 0, E0 and k do not;
* a design with no steady state reports it with the load capacity, a refused value
  names its case key, and neither raises;
* the published chains are the study's numbers and their K* is the closed form;
* the page (a Bokeh document, solved in-process): numbers, failure message with the
  last good curves greyed, pins, overlays, stale-request skipping, export round trip.
"""
from __future__ import annotations

import csv
import json
import math
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from porolube.analysis.harmonic import harmonic_analysis
from porolube.analysis.run import run
from porolube.coupled.models import model_for
from porolube.errors import UserInputError
from porolube.explore import server
from porolube.explore.export import CURVE_COLUMNS, check_export_folder, next_stem, write_export
from porolube.explore.overlays import PUBLISHED, chains_from_record, published_chains, published_curves
from porolube.explore.state import CONTROLS, Band, Design
from porolube.explore.update import Explorer, pad_key
from porolube.film.closed_form import fixed_tilt_slider
from porolube.io.case import case_hash, load_case, reference_case

SHARED_PUBLISHED = Path("/work/shared/published.json")
BAND = Band(1e-3, 1e3, 25)  # a short band: these tests check the wiring, not the spectra


@pytest.fixture(scope="module", autouse=True)
def one_blas_thread():
    """One BLAS thread, as the explorer's server runs: only speed changes (tenfold on busy cores)."""
    with server.one_blas_thread():
        yield


def _fresh(case, band=BAND):
    """An independent route: a model built from scratch, its steady state and K*(ω)."""
    model = model_for(case)
    steady = model.steady()
    return steady, harmonic_analysis(model, steady, omega=band.omega()).direct.impedance


def _rel(a, b) -> float:
    return float(np.max(np.abs(np.asarray(a) / np.asarray(b) - 1.0)))


# --------------------------------------------------------------------------- state


@pytest.mark.parametrize("name", ["rigid_nonporous", "rigid_porous_k1e-14", "flexible_nonporous",
                                  "flexible_porous_k1e-15"])
def test_design_turns_back_into_its_case(name):
    case = reference_case(name)
    assert case_hash(Design.from_case(case, mesh="default").case(case)) == case_hash(case)
    coarse = Design.from_case(case).case(case)
    assert (coarse.numerics.nx, coarse.numerics.ny) == (40, 12)
    assert coarse.model_copy(update={"numerics": case.numerics}) == case


def test_design_case_scales_the_prony_times_and_refuses_bad_values():
    base = reference_case("flexible_porous_k1e-15")
    case = Design.from_case(base).with_value("prony_time_scale", 10.0).case(base)
    assert [t.tau for t in case.pad.prony] == pytest.approx([10 * t.tau for t in base.pad.prony], rel=1e-15)
    assert [t.g for t in case.pad.prony] == [t.g for t in base.pad.prony]
    dry = base.model_copy(update={"pad": base.pad.model_copy(update={"saturated": False, "permeability": 0.0})})
    with pytest.raises(UserInputError, match=r"^pad\.permeability: must be 0 for a dry pad"):
        Design.from_case(dry).with_value("permeability_m2", 1e-15).case(dry)
    with pytest.raises(UserInputError, match="pad.kind must be one of"):
        Design.from_case(base).with_value("kind", "soft")
    with pytest.raises(UserInputError, match="operation.load: expected a finite number"):
        Design.from_case(base).with_value("load_N_per_m", math.nan)


def test_sliders():
    k = CONTROLS["permeability_m2"]
    assert k.value(-15.0) == 1e-15 and k.value(-14.0) == 1e-14
    assert k.value(-14.5) == 3.16e-15  # three significant digits, as shown
    assert k.value(k.start) == 0.0 and k.show(0.0) == "nonporous" and k.position(0.0) == k.start
    assert k.value(-40.0) == 0.0 and k.value(3.0) == 1e-12  # clipped to the range
    e = CONTROLS["youngs_modulus_Pa"]
    assert e.value(math.log10(15.0)) == 15e6 and e.value(1.18) == 15.1e6
    assert CONTROLS["poisson_ratio"].value(0.30000000000000004) == 0.3
    assert CONTROLS["pad_height_m"].value(6.26) == 6.25e-3  # to the 0.05 mm step
    assert CONTROLS["inlet_film_m"].value(40.2) == 4e-05
    assert CONTROLS["load_N_per_m"].value(704.0) == 700.0
    base = Design.from_case(reference_case("flexible_porous_k1e-15"))
    for field, c in CONTROLS.items():
        assert c.value(c.position(getattr(base, field))) == pytest.approx(getattr(base, field), rel=1e-12), field
    with pytest.raises(UserInputError, match="pad.permeability: the slider sent"):
        k.value(math.inf)


def test_band():
    band = Band(0.5, 2.0, 9)
    assert band.frequency_hz()[[0, 4, -1]] == pytest.approx([0.5, 1.0, 2.0], rel=1e-14)
    assert band.omega() == pytest.approx(2 * np.pi * band.frequency_hz(), rel=1e-15)
    for lo, hi in ((0.0, 1.0), (2.0, 1.0), (1.0, math.inf)):
        with pytest.raises(UserInputError, match="frequency band"):
            Band(lo, hi)


# --------------------------------------------------------------------------- the update


@pytest.fixture(scope="module")
def flexible():
    return Explorer(reference_case("flexible_porous_k1e-15"))


def test_update_equals_a_fresh_model(flexible):
    design = flexible.base_design
    u = flexible.update(design, BAND)
    assert u.ok and not u.reused_pad and u.curves.impedance.shape == (BAND.n_points,)
    steady, k = _fresh(u.case)
    assert u.h_o_m == pytest.approx(steady.h_o, rel=1e-12)
    assert _rel(u.curves.impedance, k) < 1e-10
    assert u.min_film_m == pytest.approx(steady.min_film, rel=1e-12)
    assert u.stable is True and u.storage_positive is True
    assert set(u.timings) == {"case", "build", "steady", "harmonic", "estimates"}


@pytest.mark.parametrize("field, value", [("load_N_per_m", 700.0), ("speed_m_per_s", 0.05),
                                          ("inlet_film_m", 50e-6), ("film_ratio", 2.5)])
def test_operating_changes_reuse_the_pad(flexible, field, value):
    flexible.update(flexible.base_design, BAND)
    built = flexible.counts["pads_built"]
    u = flexible.update(flexible.base_design.with_value(field, value), BAND)
    assert u.ok and u.reused_pad and flexible.counts["pads_built"] == built
    steady, k = _fresh(u.case)
    assert u.h_o_m == pytest.approx(steady.h_o, rel=1e-10)
    assert _rel(u.curves.impedance, k) < 1e-10


def test_viscosity_reuses_only_an_impermeable_pad():
    base = reference_case("flexible_porous_k1e-15")
    porous = Design.from_case(base)
    assert pad_key(porous.case(base)) != pad_key(porous.with_value("viscosity_Pa_s", 0.2).case(base))
    tight = porous.with_value("permeability_m2", 0.0)
    assert pad_key(tight.case(base)) == pad_key(tight.with_value("viscosity_Pa_s", 0.2).case(base))
    for field, value in (("youngs_modulus_Pa", 20e6), ("poisson_ratio", 0.2), ("prony_time_scale", 2.0),
                         ("pad_height_m", 5e-3), ("mesh", "default"), ("permeability_m2", 1e-14)):
        assert pad_key(porous.case(base)) != pad_key(porous.with_value(field, value).case(base)), field
    ex = Explorer(base)
    ex.update(tight, BAND)
    u = ex.update(tight.with_value("viscosity_Pa_s", 0.2), BAND)
    assert u.ok and u.reused_pad
    steady, k = _fresh(u.case)
    assert u.h_o_m == pytest.approx(steady.h_o, rel=1e-10) and _rel(u.curves.impedance, k) < 1e-10
    ex.update(porous, BAND)
    assert not ex.update(porous.with_value("viscosity_Pa_s", 0.2), BAND).reused_pad


def test_rigid_reused_bearing_against_the_plane_slider():
    ex = Explorer(reference_case("rigid_nonporous"))
    ex.update(ex.base_design, BAND)
    d = ex.base_design
    for field, value in (("load_N_per_m", 900.0), ("speed_m_per_s", 0.05), ("inlet_film_m", 60e-6),
                         ("film_ratio", 3.0)):
        d = d.with_value(field, value)
    u = ex.update(d, BAND)
    assert u.ok and u.reused_pad
    g = u.case.geometry
    ref = fixed_tilt_slider(900.0, g.tilt, g.length, 0.1, 0.05)
    assert u.h_o_m == pytest.approx(ref.h_o, rel=1e-3)
    assert _rel(u.curves.storage, ref.stiffness) < 5e-3
    assert _rel(u.curves.damping, ref.damping) < 5e-3
    assert u.modes.size == 1 and u.modes[0].real == pytest.approx(-ref.stiffness / ref.damping, rel=1e-2)


def test_no_steady_state_and_refused_values_do_not_raise(flexible):
    u = flexible.update(flexible.base_design.with_value("load_N_per_m", 5000.0), BAND)
    assert u.status == "no_steady_state" and u.curves is None and u.steady is None
    assert "film closes" in u.message
    assert 3000.0 < u.capacity_N_per_m < 3500.0  # 3223 N/m at 40 × 12 (3230 at 80 × 24, docs/validation.md)
    base = reference_case("flexible_porous_k1e-15")
    dry = Explorer(base.model_copy(update={"pad": base.pad.model_copy(update={"saturated": False,
                                                                                "permeability": 0.0})}))
    u = dry.update(dry.base_design.with_value("permeability_m2", 1e-15), BAND)
    assert u.status == "invalid" and u.message.startswith("pad.permeability:") and u.case is None


# --------------------------------------------------------------------------- overlays and export


def test_published_chains():
    chains = published_chains()
    assert len(chains) == 8 and chains["flexible_porous_k1e-15"].elements[1] == (5.19e7, 176.93, 0.6278)
    if SHARED_PUBLISHED.exists():  # the copy here is the project's shared record of the study's tables
        assert chains_from_record(json.loads(SHARED_PUBLISHED.read_text())) == PUBLISHED
    band = Band(1e-3, 1e3, 13)
    c = published_curves("rigid_nonporous", band)
    K, nu, alpha = 6.64e7, 1.363, 0.991
    w = band.omega()
    assert _rel(c.impedance, K * (1 + (1j * w * nu) ** alpha)) < 1e-12
    two = published_curves("flexible_porous_k1e-14", band)
    ref = 1 / sum(1 / (k * (1 + (1j * w * n) ** a)) for k, n, a in chains["flexible_porous_k1e-14"].elements)
    assert _rel(two.impedance, ref) < 1e-12


def test_export_round_trip(tmp_path, flexible):
    u = flexible.update(flexible.base_design.with_value("permeability_m2", 3.16e-15), BAND)
    paths = write_export(tmp_path / "ex", u.case, [u.curves.relabelled("a, with a comma")], u.steady)
    assert [p.name for p in paths] == ["explore-001.toml", "explore-001_curves.csv", "explore-001_profiles.csv"]
    assert next_stem(tmp_path / "ex") == "explore-002"
    back = load_case(paths[0])
    assert back.name == "explore-001" and case_hash(back.model_copy(update={"name": u.case.name})) == case_hash(u.case)
    rows = list(csv.reader(paths[1].read_text().splitlines()))
    assert tuple(rows[0]) == CURVE_COLUMNS and len(rows) == 1 + BAND.n_points and rows[1][0] == "a, with a comma"
    assert np.array([float(r[3]) for r in rows[1:]]) == pytest.approx(u.curves.storage, rel=1e-10)
    profile = np.loadtxt(paths[2], delimiter=",", skiprows=1)
    assert profile[:, 1] == pytest.approx(u.steady.h, rel=1e-10)
    (tmp_path / "file").write_text("x")
    with pytest.raises(UserInputError, match="is a file, not a folder"):
        check_export_folder(tmp_path / "file")
    with pytest.raises(UserInputError, match="lies under the file"):
        write_export(tmp_path / "file" / "sub", u.case, [])


# --------------------------------------------------------------------------- the page, in-process


@pytest.fixture()
def page(tmp_path):
    from bokeh.document import Document

    from porolube.explore.app import ExplorerPage

    p = ExplorerPage(Explorer(reference_case("rigid_porous_k1e-14")), tmp_path / "exports", threaded=False)
    p.attach(Document())
    return p


def test_page_shows_the_base_case_and_follows_a_slider(page):
    base = reference_case("rigid_porous_k1e-14")
    expected = run(Design.from_case(base).case(base), ("harmonic",)).steady.h_o
    assert page.current.ok and page.current.h_o_m == pytest.approx(expected, rel=1e-12)
    assert f'data-h-o="{expected!r}"' in page.status.text and 'data-state="idle"' in page.status.text
    assert page.sliders["youngs_modulus_Pa"].disabled and not page.sliders["load_N_per_m"].disabled  # rigid pad
    loss = list(page.spectra.data["loss"])
    page.sliders["permeability_m2"].value = -13.0
    assert page.current.design.permeability_m2 == 1e-13 and page.seq == 2
    assert page.current.h_o_m < expected and page.spectra.data["loss"] != loss
    assert page.message.text == "" and page.current_lines[0].glyph.line_color == "#1f4e9c"


def test_page_failure_keeps_the_last_good_curves_grey(page):
    good = list(page.spectra.data["storage"])
    page.sliders["permeability_m2"].value = -12.0
    assert page.current.status == "no_steady_state"
    assert "No steady state" in page.message.text and "Traceback" not in page.message.text
    assert "Load capacity ≈ 257 N/m" in page.message.text  # the rigid W(h_o) maximum (issue 10)
    assert list(page.spectra.data["storage"]) == good and page.last_good.ok
    assert all(r.glyph.line_color == "#b5b5b5" for r in page.current_lines)
    page.sliders["permeability_m2"].value = -14.0
    assert page.current.ok and page.message.text == "" and page.current_lines[0].glyph.line_color == "#1f4e9c"


def test_page_pins_overlays_band_marker_and_export(page, tmp_path):
    page.pin_current()
    page.sliders["load_N_per_m"].value = 800.0
    page.pin_current()
    assert [c.label for c in page.pins] == ["pin 1: rigid, k = 1e-14 m²", "pin 2: rigid, k = 1e-14 m²; W = 800 N/m"]
    assert sum(line.visible for line in page.pin_lines) == 2 * 4
    page.ref_choice.value = ["rigid_nonporous"]
    page.pub_choice.value = ["rigid_nonporous"]
    assert "rigid_nonporous" in page.references and all(line.visible for line in page.ref_lines["rigid_nonporous"])
    assert "published rigid_nonporous (Table 2)" in page.legend.text
    page.f_min.value, page.f_max.value = 0.01, 100.0
    assert page.current.curves.frequency_hz[[0, -1]] == pytest.approx([0.01, 100.0])
    # the spectra are drawn against ω (rad/s), the band's f (Hz) on the top axis
    assert page.x_range.start == pytest.approx(2 * np.pi * 0.01) and page.hz_range.start == 0.01
    assert page.references["rigid_nonporous"].frequency_hz[0] == pytest.approx(0.01)
    assert page.spectra.data["omega"][0] == pytest.approx(2 * np.pi * 0.01)
    page.m_lo.value, page.m_hi.value = 1.0, 3.0
    assert page.boxes[0].left == pytest.approx(2 * np.pi) and page.boxes[0].right == pytest.approx(6 * np.pi)
    assert "1–3 Hz" in page.marker_note.text
    page.m_lo.value = 5.0
    assert "marker band: need 0 &lt; from &lt; to" in page.message.text
    page.export()
    written = sorted(p.name for p in (tmp_path / "exports").iterdir())
    assert written == ["explore-001.toml", "explore-001_curves.csv", "explore-001_profiles.csv"]
    labels = {r[0] for r in list(csv.reader((tmp_path / "exports" / "explore-001_curves.csv").open()))[1:]}
    assert labels == {"current: rigid, k = 1e-14 m²; W = 800 N/m", "pin 1: rigid, k = 1e-14 m²",
                      "pin 2: rigid, k = 1e-14 m²; W = 800 N/m", "reference rigid_nonporous",
                      "published rigid_nonporous (Table 2)"}
    page.clear_pins()
    assert page.pins == [] and not any(line.visible for line in page.pin_lines)
    page.reset()
    assert page.design == page.base_design.with_value("mesh", "coarse")
    assert page.sliders["load_N_per_m"].value == 600.0


def test_solver_skips_stale_requests():
    """Requests arriving during a solve replace each other: only the newest is solved."""
    from porolube.explore.app import Solver

    class SlowExplorer:
        def __init__(self):
            self.seen = []
            self.gate = threading.Event()

        def update(self, design, band, base=None, cancelled=None):
            self.seen.append(design.load_N_per_m)
            self.gate.wait(10)
            from porolube.explore.update import DesignUpdate
            return DesignUpdate(design=design, band=band, status="invalid", message="test")

    slow = SlowExplorer()
    delivered = []
    solver = Solver(slow, lambda kind, tag, u: delivered.append(tag))
    d = Design.from_case(reference_case("rigid_nonporous"))
    solver.submit(1, d, BAND)
    deadline = time.monotonic() + 10
    while not slow.seen and time.monotonic() < deadline:
        time.sleep(0.01)
    for i in range(2, 30):  # a slider dragged during the first solve
        solver.submit(i, d.with_value("load_N_per_m", 100.0 + i), BAND)
    slow.gate.set()
    while len(delivered) < 2 and time.monotonic() < deadline:
        time.sleep(0.01)
    solver.stop()
    solver.join(10)
    assert delivered == [1, 29] and slow.seen == [600.0, 129.0] and solver.skipped == 27


# --------------------------------------------------------------------------- the command


def test_explore_command_refuses_bad_input_in_one_line(tmp_path, capsys):
    from porolube.cli import main

    (tmp_path / "file").write_text("x")
    for args, text in ((["--case", "flexible_porus"], "unknown reference case 'flexible_porus'"),
                       (["--port", "70000"], "--port must be 0-65535, got 70000"),
                       (["--export-dir", str(tmp_path / "file")], "is a file, not a folder"),
                       (["--case", str(tmp_path / "missing.toml")], "case file not found")):
        assert main(["explore", *args]) == 2
        err = capsys.readouterr().err
        assert text in err and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "porolube-explore").exists()


def test_a_host_other_than_loopback_is_warned_about(capsys):
    from porolube.cli import main

    assert server.host_warning("127.0.0.1") is None and server.host_warning("localhost") is None
    assert server.is_loopback("::1") and server.is_loopback("127.0.0.2") and not server.is_loopback("0.0.0.0")
    # 192.0.2.1 (TEST-NET-1) is no address of this machine: binding fails here, nothing is sent
    assert main(["explore", "--host", "192.0.2.1", "--port", "0"]) == 2
    out = capsys.readouterr()
    lines = out.err.splitlines()
    assert lines[0].startswith("warning: --host 192.0.2.1 is not a loopback address")
    assert lines[1].startswith("error: --host 192.0.2.1: cannot bind") and len(lines) == 2 and out.out == ""
