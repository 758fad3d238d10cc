"""Every range edge of a case file: just inside solves, just outside is refused naming the key.

The ranges and the measurements behind them are in docs/case-files.md and
porolube.io.ranges.  "Solves" means the solver the edge protects runs to a result that
is checked against an independent number where one exists: the plane-slider closed form
(docs/theory.md, "Closed-form checks") for the rigid nonporous pad, the scale-free similarity of the film equations,
the measured mesh errors, the linear coefficients for a creep.  The rigid pads are used
wherever they exercise the edge; a coarse flexible mesh (16 × 5) where the edge is the
flexible pad's.
"""
from __future__ import annotations

import warnings

import numpy as np
import pytest

from porolube import run as run_case
from porolube.coupled.rigid import rigid_bearing_from_case
from porolube.coupled.film_check import check_film_mesh
from porolube.coupled.steady import solve_steady
from porolube.coupled.models import model_for
from porolube.errors import InputWarning, NoSteadyStateError, UserInputError
from porolube.film.closed_form import wedge_load, wedge_outlet_film, wedge_stiffness
from porolube.io.case import Case, parse_case

L, H, H_I, MU, U, W = 25e-3, 6.25e-3, 40e-6, 0.1, 0.02, 600.0
TILT = H_I - H_I / 2.2
#: h_o of the reference rigid nonporous pad on the default 80-cell film (docs/validation.md)
H_O_RIGID = 18.26922e-6
IN, OUT = 1 + 1e-9, 1 - 1e-9  # factors just inside / outside a lower edge (swap for an upper edge)
COARSE = {"nx": 16, "ny": 5}


def case_of(kind="rigid", k=0.0, **sections) -> Case:
    data = {"pad": {"kind": kind, "permeability": k}}
    for name, values in sections.items():
        data.setdefault(name, {}).update(values)
    with warnings.catch_warnings():
        warnings.simplefilter("error", InputWarning)  # an edge test sets only keys that apply
        return parse_case(data)


def refused(key: str, kind="rigid", k=0.0, **sections) -> str:
    with pytest.raises(UserInputError) as info:
        case_of(kind, k, **sections)
    message = str(info.value)
    assert message.startswith(f"{key}: "), message
    assert "\n" not in message
    return message


def film_refused(key: str, kind="rigid", k=0.0, **sections) -> str:
    """The one-line refusal of a case whose film mesh does not resolve its load: the case reads
    (reading runs no solver), and the check a run starts with names ``key``."""
    case = case_of(kind, k, **sections)
    with pytest.raises(UserInputError) as info:
        check_film_mesh(case)
    message = str(info.value)
    assert message.startswith(f"{key}: "), message
    assert "\n" not in message
    with pytest.raises(UserInputError, match=f"^{key}: the film mesh does not resolve"):
        run_case(case, ("harmonic",))  # porolube.run refuses it before solving
    return message


def steady(case: Case):
    result = model_for(case).steady()  # the case's load, Newton tolerance and iteration cap
    assert result.load == pytest.approx(case.operation.load, rel=1e-8)
    assert np.all(np.isfinite(result.h)) and result.min_film > 0
    return result


def plane_slider(case: Case) -> float:
    g = case.geometry
    return wedge_outlet_film(case.operation.load, g.tilt, g.length, case.lubricant.viscosity, case.operation.speed)


# --------------------------------------------------------------------------- geometry


def similar(length: float) -> dict:
    """The reference film geometry scaled to ``length`` (a rigid nonporous pad has no depth)."""
    return {"length": length, "inlet_film": H_I * length / L}


@pytest.mark.parametrize("length", [1e-5, 100.0])
def test_length_edges_solve_scale_free(length):
    # Reynolds' equation has no length scale of its own: h_o/L is the reference one
    case = case_of(geometry=similar(length))
    assert steady(case).h_o / length == pytest.approx(H_O_RIGID / L, rel=1e-6)


@pytest.mark.parametrize("length", [1e-5 * OUT, 100.0 / OUT])
def test_length_outside_is_refused(length):
    assert "must be in [1e-05, 100] m" in refused("geometry.length", geometry=similar(length))


@pytest.mark.parametrize("height", [1e-4 * L * IN, L])
def test_pad_height_edges_solve(height):
    # the rigid porous pad: h_o between the impermeable film and the k = 1e-14 reference pad
    result = steady(case_of("rigid", 1e-14, geometry={"pad_height": height}))
    assert 16.5e-6 < result.h_o < H_O_RIGID


@pytest.mark.parametrize("height", [1e-4 * L * OUT, L / OUT])
def test_pad_height_outside_is_refused(height):
    refused("geometry.pad_height", "rigid", 1e-14, geometry={"pad_height": height})


def test_inlet_film_lower_edge_solves():
    # 10 nm on a 1 mm pad, at the load that keeps the reference h_o/m
    g = {"length": 1e-3, "inlet_film": 1e-8 * IN}
    tilt = 1e-8 * IN * 1.2 / 2.2
    load = wedge_load(0.837 * tilt, tilt, 1e-3, MU, U)
    case = case_of(geometry=g, operation={"load": load})
    assert steady(case).h_o == pytest.approx(plane_slider(case), rel=2e-3)
    refused("geometry.inlet_film", geometry={**g, "inlet_film": 1e-8 * OUT}, operation={"load": load})


def test_inlet_film_upper_edge_solves():
    h_i = 0.1 * L * OUT
    tilt = h_i * 1.2 / 2.2
    case = case_of(geometry={"inlet_film": h_i}, operation={"load": wedge_load(0.5 * tilt, tilt, L, MU, U)})
    assert steady(case).h_o == pytest.approx(plane_slider(case), rel=2e-3)
    assert "thin-film" in refused("geometry.inlet_film", geometry={"inlet_film": 0.1 * L})


def test_film_ratio_upper_edge_solves():
    case = case_of(geometry={"film_ratio": 1000.0})
    assert steady(case).h_o == pytest.approx(plane_slider(case), rel=2e-3)
    refused("geometry.film_ratio", geometry={"film_ratio": 1000.0 / OUT})


def test_tilt_lower_edge_solves():
    # m = 1e-6 L: a nearly parallel film; W ≈ μUL²m/(2h_o³) gives h_o ≈ 3 µm ≈ 118 m
    a_edge = 1.0 / (1.0 - 1e-6 * L / H_I)
    case = case_of(geometry={"film_ratio": a_edge * IN})
    assert case.geometry.tilt == pytest.approx(1e-6 * L, rel=1e-6)
    result = steady(case)
    assert result.h_o == pytest.approx(plane_slider(case), rel=2e-3)
    assert result.h_o == pytest.approx((MU * U * L**2 * case.geometry.tilt / (2 * W)) ** (1 / 3), rel=0.02)
    assert "parallel film" in refused("geometry.film_ratio", geometry={"film_ratio": a_edge * OUT})


# --------------------------------------------------------------------------- operation and lubricant


@pytest.mark.parametrize("section, key, edge", [
    ("operation", "speed", 1e-9), ("operation", "speed", 1e3),
    ("lubricant", "viscosity", 1e-6), ("lubricant", "viscosity", 1e6),
])
def test_speed_and_viscosity_edges_solve_at_the_similar_load(section, key, edge):
    # h_o depends on W/(μU) only: scale the load with the edge value and get the reference h_o
    load = W * edge / (U if key == "speed" else MU)
    sections = {"operation": {"load": load}}
    sections.setdefault(section, {})[key] = edge
    if key == "speed":  # the creep's time scale B/K ∝ 1/U: start it within 1e-3 of it
        sections["numerics"] = {"t_start": 1e-7 * min(1.0, U / edge)}
    case = case_of(**sections)
    assert steady(case).h_o == pytest.approx(H_O_RIGID, rel=1e-6)


@pytest.mark.parametrize("section, key, value, allowed", [
    ("operation", "speed", 1e-9 * OUT, "[1e-09, 1000] m/s"), ("operation", "speed", 1e3 / OUT, "[1e-09, 1000] m/s"),
    ("lubricant", "viscosity", 1e-6 * OUT, "[1e-06, 1e+06] Pa*s"),
    ("lubricant", "viscosity", 1e6 / OUT, "[1e-06, 1e+06] Pa*s"),
])
def test_speed_and_viscosity_outside_are_refused(section, key, value, allowed):
    assert allowed in refused(f"{section}.{key}", **{section: {key: value}})


def film_error(numerics: dict, load: float) -> float:
    """h_o error of the rigid impermeable pad on the film mesh ``numerics`` at ``load``, solved
    here with the solver and compared with the closed form (independently of the case check)."""
    case = case_of(numerics=numerics)
    bearing = rigid_bearing_from_case(case)
    try:
        return solve_steady(bearing, load).h_o / wedge_outlet_film(load, TILT, L, MU, U) - 1
    except NoSteadyStateError:
        return np.inf


def heaviest(numerics: dict) -> float:
    """The load W whose W + ΔW puts the film error at 3 %, by bisection in log W (it grows with W)."""
    low, high = np.log(W), np.log(wedge_load(1e-5 * TILT, TILT, L, MU, U) / 1.02)
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if abs(film_error(numerics, 1.02 * np.exp(mid))) <= 0.03 else (low, mid)
    return float(np.exp(low))


@pytest.mark.parametrize("numerics", [{}, {"first_dx": 3e-5}], ids=["uniform", "graded"])
def test_heaviest_load_solves_within_the_film_error(numerics):
    # the edge: the film mesh resolves the outlet pressure peak to 3 % at W + ΔW (on these two
    # meshes the error grows monotonically with W; on strongly graded ones it need not, and the
    # check, which solves at the case's own W and W + ΔW, does not assume it)
    edge = heaviest(numerics)
    assert 1e4 < edge < 1.4e5  # 17 to 230 × the reference load
    case = case_of(operation={"load": edge * (1 - 1e-6)}, numerics=numerics)
    assert steady(case).h_o == pytest.approx(plane_slider(case), rel=0.03)
    message = film_refused("operation.load", operation={"load": edge * (1 + 1e-6)}, numerics=numerics)
    assert "the film mesh does not resolve the load" in message


def test_a_coarse_film_at_the_default_load_names_the_mesh():
    # strongly graded, coarse: 3.1 % film error at the reference load, so the mesh is named
    message = film_refused("numerics.first_dx", numerics={"nx": 6, "first_dx": growth_edge(L / 2, 3, 2.5) * IN})
    assert "errs by 3.1 %" in message


def test_no_load_beyond_the_closed_form_start():
    heaviest_start = wedge_load(1e-5 * TILT, TILT, L, MU, U) / 1.02
    assert "below 1e-05 × the tilt" in refused("operation.load", operation={"load": heaviest_start * 1.001})


@pytest.mark.parametrize("kind, k", [("rigid", 0.0), ("flexible", 1e-15)])
def test_lightest_load_solves_with_a_film_of_a_tenth_of_the_length(kind, k):
    lightest = wedge_load(0.1 * L - TILT, TILT, L, MU, U)
    case = case_of(kind, k, operation={"load": lightest * IN}, numerics=COARSE if kind == "flexible" else {})
    result = steady(case)
    assert result.h_o + TILT == pytest.approx(0.1 * L, rel=0.015)  # the flexible pad barely deflects
    assert "not a thin film" in refused("operation.load", kind, k, operation={"load": lightest * OUT},
                                        numerics=COARSE if kind == "flexible" else {})


# --------------------------------------------------------------------------- pad


def test_smallest_permeability_solves_as_the_impermeable_pad():
    result = steady(case_of("rigid", 1e-30 * IN))
    assert result.h_o == pytest.approx(steady(case_of("rigid", 0.0)).h_o, rel=1e-9)
    assert "write 0" in refused("pad.permeability", "rigid", 1e-30 * OUT)


def test_largest_permeability_solves_at_a_light_load():
    # k = 0.01 h_i², at a load the porous pad can carry (600 N/m exceeds its capacity)
    k = 0.01 * H_I**2
    result = steady(case_of("rigid", k * OUT, operation={"load": 10.0}))
    assert 0.3 * plane_slider(case_of(operation={"load": 10.0})) < result.h_o < plane_slider(
        case_of(operation={"load": 10.0}))
    assert "Darcy flow along the pad" in refused("pad.permeability", "rigid", k / OUT, operation={"load": 10.0})


@pytest.mark.parametrize("alpha", [0.01, 10.0])
def test_slip_coefficient_edges_solve(alpha):
    h_o = steady(case_of("rigid", 1e-14, pad={"slip_coefficient": alpha})).h_o
    assert 13.0e-6 < h_o < H_O_RIGID  # more slip (small α) lowers h_o
    refused("pad.slip_coefficient", "rigid", 1e-14, pad={"slip_coefficient": alpha * (OUT if alpha < 1 else 1 / OUT)})


def test_stiffest_pad_solves_as_the_rigid_pad():
    flexible = steady(case_of("flexible", 0.0, pad={"youngs_modulus": 1e12}, numerics=COARSE))
    rigid = steady(case_of("rigid", 0.0, numerics={"nx": COARSE["nx"]}))
    assert flexible.h_o == pytest.approx(rigid.h_o, rel=0.02)  # the glued corners differ at O(1/nx)
    refused("pad.youngs_modulus", "flexible", 0.0, pad={"youngs_modulus": 1e12 / OUT}, numerics=COARSE)


def test_softest_pad_solves_at_a_light_load():
    # E0 = 1 kPa carries 0.9 N/m within the small-strain limit (W + ΔW)/L ≤ 0.2 E∞ (E∞ = 3 G∞ here)
    case = case_of("flexible", 0.0, pad={"youngs_modulus": 1e3 * IN}, operation={"load": 0.9}, numerics=COARSE)
    result = steady(case)
    assert 0.1 * plane_slider(case) < result.h_o < plane_slider(case)
    refused("pad.youngs_modulus", "flexible", 0.0, pad={"youngs_modulus": 1e3 * OUT}, operation={"load": 0.9},
            numerics=COARSE)


def test_small_strain_edge_solves():
    # a thin pad deflects little even at strain 0.2, so the film survives at the edge
    e_inf = W * 1.02 / (0.2 * L)
    e0 = e_inf * 2.6 / (3 * 0.186)  # E∞ = 3 G∞ of the incompressible pad, G∞ = 0.186 G0
    geometry = {"pad_height": 2.5e-5}
    # a 25 µm layer on 16 × 5 cells is too thin for a corner patch (refused, naming nx): the walls mesh
    coarse = {**COARSE, "mesh": "walls"}
    result = steady(case_of("flexible", 0.0, pad={"youngs_modulus": e0 * IN}, geometry=geometry, numerics=coarse))
    assert result.h_o == pytest.approx(H_O_RIGID, rel=0.03)
    message = refused("pad.youngs_modulus", "flexible", 0.0, pad={"youngs_modulus": e0 * OUT}, geometry=geometry,
                      numerics=coarse)
    assert "small strain" in message


def test_poisson_ratio_edge_solves():
    # ν0 → 1/2: the dry pad tends to the incompressible saturated one (docs/case-files.md)
    dry = steady(case_of("flexible", 0.0, pad={"poisson_ratio": 0.49999, "saturated": False}, numerics=COARSE))
    incompressible = steady(case_of("flexible", 0.0, pad={"poisson_ratio": 0.49999}, numerics=COARSE))
    assert dry.h_o == pytest.approx(incompressible.h_o, rel=2e-3)
    assert "[0, 0.49999]" in refused("pad.poisson_ratio", "flexible", 0.0, pad={"poisson_ratio": 0.499991})


def test_most_prony_terms_solve():
    terms = [{"g": 0.04, "k": 0.04, "tau": 0.1 * (i + 1)} for i in range(20)]
    steady(case_of("flexible", 1e-15, pad={"prony": terms}, numerics=COARSE))
    assert "at most 20 Prony terms" in refused("pad.prony", "flexible", 1e-15, pad={"prony": terms + terms[:1]})


@pytest.mark.slow
def test_prony_time_edges_creep_and_settle():
    # one pad with both edges: the shortest time relaxes within the first step; the longest
    # retards over τ/(1 − Σg) = 1e4 s, and 100 × that is the default end 1e6 s of a flexible
    # creep: it settles just inside
    terms = [{"g": 0.25, "k": 0.25, "tau": 1e-12 * IN}, {"g": 0.25, "k": 0.25, "tau": 5e3 * OUT}]
    run = run_case(case_of("flexible", 0.0, pad={"prony": terms}, numerics=COARSE))
    assert run.creep.settled and run.fit.success
    assert max(e.nu for e in run.fit.chain.elements) > 1e3  # the slow term is in the record
    refused("pad.prony[0].tau", "flexible", 0.0, pad={"prony": [{**terms[0], "tau": 1e-12 * OUT}, terms[1]]})
    message = refused("pad.prony[1].tau", "flexible", 0.0, pad={"prony": [terms[0], {**terms[1], "tau": 5e3 / OUT}]})
    assert "set numerics.t_end" in message


@pytest.mark.slow
def test_consolidation_edge_creeps_and_settles():
    # μH²/(k M∞) = 0.02 × 1e6 s at k ≈ 5.2e-17 m²: the drained state is reached before the end
    pad = case_of("flexible", 1e-15).pad
    modulus = pad.relaxed_bulk_modulus + 4 * pad.relaxed_shear_modulus / 3
    k_edge = MU * H**2 / (0.02 * 1e6 * modulus)
    run = run_case(case_of("flexible", k_edge / OUT, numerics=COARSE))
    assert run.creep.settled and run.fit.success
    assert "consolidation time" in refused("pad.permeability", "flexible", k_edge * OUT)
    # a longer test admits it, naming numerics.t_end when that is what is short
    case_of("flexible", k_edge * OUT, numerics={"t_end": 2e6})
    assert "must be ≥ 50 ×" in refused("numerics.t_end", "flexible", k_edge * OUT, numerics={"t_end": 9e5})


# --------------------------------------------------------------------------- perturbation and tolerances


def creep_fit(case: Case):
    run = run_case(case)
    element = run.fit_one.chain.elements[0]
    return run, element.K_f / run.linear.stiffness - 1.0


def test_smallest_load_step_creeps_to_the_linear_stiffness():
    # ΔW/W = 1e5 × newton_tol: the fit's K_f is the linear K (no nonlinearity left), measured −6e-6
    run, dK = creep_fit(case_of(perturbation={"load_fraction": 1e-5 * IN}))
    assert run.creep.settled and abs(dK) < 1e-3
    message = refused("perturbation.load_fraction", perturbation={"load_fraction": 1e-5 * OUT})
    assert "above the Newton tolerance" in message
    # a tighter Newton tolerance admits a smaller step, and the message then names the tolerance
    case_of(perturbation={"load_fraction": 1e-7}, numerics={"newton_tol": 1e-12})
    refused("numerics.newton_tol", perturbation={"load_fraction": 1e-7}, numerics={"newton_tol": 1.01e-12})


def test_largest_load_step_creeps():
    run, dK = creep_fit(case_of(perturbation={"load_fraction": 0.5}))
    assert run.creep.settled and 0.2 < dK < 0.5  # the secant stiffness of a convex W(h_o)
    refused("perturbation.load_fraction", perturbation={"load_fraction": 0.5 / OUT})


@pytest.mark.parametrize("tol", [1e-14, 2e-7 * OUT])
def test_newton_tolerance_edges_creep(tol):
    run, dK = creep_fit(case_of("rigid", 1e-13, numerics={"newton_tol": tol}))
    assert run.creep.settled and dK == pytest.approx(9.5e-3, abs=1e-3)  # docs/validation.md, k = 1e-13


def test_newton_tolerance_outside_is_refused():
    refused("numerics.newton_tol", numerics={"newton_tol": 1e-14 * OUT})
    refused("numerics.newton_tol", numerics={"newton_tol": 2e-7 / OUT})


@pytest.mark.parametrize("iterations", [10, 1000])
def test_newton_iteration_edges_creep(iterations):
    run, _ = creep_fit(case_of("rigid", 1e-13, numerics={"max_newton": iterations}))
    assert run.creep.settled and run.creep.newton_iterations <= 4 * run.creep.steps


@pytest.mark.parametrize("iterations", [9, 1001])
def test_newton_iterations_outside_are_refused(iterations):
    refused("numerics.max_newton", numerics={"max_newton": iterations})


@pytest.mark.parametrize("tol, steps", [(0.1, (20, 60)), pytest.param(1e-8, (1000, 1600), marks=pytest.mark.slow)])
def test_time_tolerance_edges_creep(tol, steps):
    run, dK = creep_fit(case_of(numerics={"time_tol": tol}))
    assert run.creep.settled and steps[0] <= run.creep.steps <= steps[1] and abs(dK - 0.0135) < 0.01


@pytest.mark.parametrize("tol", [1e-8 * OUT, 0.1 / OUT])
def test_time_tolerance_outside_is_refused(tol):
    refused("numerics.time_tol", numerics={"time_tol": tol})


def test_earliest_start_creeps():
    run, dK = creep_fit(case_of(numerics={"t_start": 1e-12}))
    assert run.creep.settled and dK == pytest.approx(0.0135, abs=1e-3)
    refused("numerics.t_start", numerics={"t_start": 1e-12 * OUT})


def test_latest_start_creeps():
    # 1e-3 × the plane slider's B/K (B = 2LW/(mU)); the fitted ν stays within 1.2 % of τ
    h = plane_slider(case_of())
    tau = 2 * L * W / (TILT * U) / wedge_stiffness(h, TILT, L, MU, U)
    run = run_case(case_of(numerics={"t_start": 1e-3 * tau * OUT}))
    assert run.creep.settled
    assert run.fit_one.chain.elements[0].nu == pytest.approx(run.linear.tau, rel=0.015)
    assert "misses the start" in refused("numerics.t_start", numerics={"t_start": 1e-3 * tau / OUT})


def test_latest_end_creeps():
    run, _ = creep_fit(case_of(numerics={"t_end": 1e12}))
    assert run.creep.settled and run.creep.t[-1] < 1e5
    refused("numerics.t_end", numerics={"t_end": 1e12 / OUT})


# --------------------------------------------------------------------------- meshes


@pytest.mark.parametrize("kind, k, nx, ny, reference, error", [
    ("rigid", 0.0, 6, 24, None, 0.021),  # against the plane slider (docs: −1.97 %)
    ("rigid", 1e-13, 6, 1, 12.5368e-6, 0.05),  # against the 640 × 160 mesh (−4.7 %)
    ("flexible", 0.0, 12, 4, 8.957e-6, 0.065),  # against 160 × 48 (+5.9 %)
    ("flexible", 1e-15, 12, 4, 5.795e-6, 0.065),  # against the wall-cell extrapolation (+5.9 %)
])
def test_coarsest_meshes_solve_within_the_measured_error(kind, k, nx, ny, reference, error):
    case = case_of(kind, k, numerics={"nx": nx, "ny": ny})
    result = steady(case)
    assert result.h_o == pytest.approx(reference or plane_slider(case), rel=error)
    refused("numerics.nx", kind, k, numerics={"nx": nx - 1, "ny": ny})
    if not (kind == "rigid" and k == 0):
        refused("numerics.ny", kind, k, numerics={"nx": nx, "ny": ny - 1})


def test_ny_does_not_apply_to_a_rigid_nonporous_pad():
    with pytest.warns(InputWarning, match=r"^numerics\.ny: does not apply"):
        parse_case({"pad": {"kind": "rigid", "permeability": 0}, "numerics": {"ny": 1}})


def test_finest_films_solve():
    case = case_of(numerics={"nx": 20_000})
    assert steady(case).h_o == pytest.approx(plane_slider(case), rel=1e-8)
    refused("numerics.nx", numerics={"nx": 20_001})
    porous = case_of("rigid", 1e-14, numerics={"nx": 2000, "ny": 1})
    assert steady(porous).h_o == pytest.approx(17.0471e-6, rel=0.01)
    assert "dense" in refused("numerics.nx", "rigid", 1e-14, numerics={"nx": 2001, "ny": 1})


@pytest.mark.slow
@pytest.mark.parametrize("kind, k, nx, ny_edge", [("rigid", 1e-14, 6, 15_713), ("flexible", 1e-15, 12, 3_075)])
def test_largest_pad_meshes_solve(kind, k, nx, ny_edge):
    # the vertex caps (110 000 and 40 000) on a narrow mesh, which is cheap to solve; the
    # memory and time that set them were measured on square ones (docs/case-files.md).  A
    # narrow flexible mesh takes the walls grading (a corner patch needs cells of its size)
    mesh = {"mesh": "walls"} if kind == "flexible" else {}
    result = steady(case_of(kind, k, numerics={"nx": nx, "ny": ny_edge, **mesh}))
    assert 0.3 * H_O_RIGID < result.h_o < H_O_RIGID
    assert "vertices" in refused("numerics.ny", kind, k, numerics={"nx": nx, "ny": ny_edge + 1, **mesh})


def test_a_flexible_creep_needs_at_most_8000_vertices():
    from porolube.io.ranges import MAX_CREEP_VERTICES

    case = case_of("flexible", 1e-15, numerics={"nx": 160, "ny": 48})  # 8 204 vertices
    model = model_for(case)
    assert model.bearing.pad_mesh.mesh.nvertices > MAX_CREEP_VERTICES
    with pytest.raises(UserInputError, match=r"^numerics\.nx: .*at most 8000 vertices"):
        model.creep(None)


def test_corner_mesh_edges():
    # the wall cell: at most L/nx; at least where the outer cells grow by 2.5× (20 × 6 here)
    message = refused("numerics.first_dx", "flexible", 1e-15, numerics={"nx": 20, "ny": 6, "first_dx": 1e-7})
    assert "grow by more than 2.5" in message
    refused("numerics.first_dx", "flexible", 1e-15, numerics={"nx": 20, "ny": 6, "first_dx": L / 20 * 1.01})
    # the corner cell: [1e-9 L, half the wall cell]
    case_of("flexible", 1e-15, numerics={"corner_cell": 1e-9 * L * IN})
    refused("numerics.corner_cell", "flexible", 1e-15, numerics={"corner_cell": 1e-9 * L * OUT})
    refused("numerics.corner_cell", "flexible", 1e-15, numerics={"corner_cell": 2.5e-6})
    # too few cells for a patch on a thin pad
    assert "numerics.mesh" in refused("numerics.nx", "flexible", 0.0, geometry={"pad_height": 2.5e-5},
                                      numerics=COARSE)


def growth_edge(span: float, n: int, ratio: float = 3.0) -> float:
    return span * (ratio - 1) / (ratio**n - 1)


@pytest.mark.parametrize("kind, k, limit", [("rigid", 0.0, 0.025), ("flexible", 1e-15, 0.03)])
def test_strongest_grading_solves_within_the_measured_error(kind, k, limit):
    # cells growing by 2.5× from the walls (nx = 20): h_o within 2.4 % (rigid, against the closed form)
    first = growth_edge(L / 2, 10, 2.5)
    numerics = {"nx": 20, "ny": 6, "mesh": "walls"} if kind == "flexible" else {"nx": 20}
    case = case_of(kind, k, numerics={**numerics, "first_dx": first * IN})
    reference = plane_slider(case) if kind == "rigid" else 5.795e-6
    assert steady(case).h_o == pytest.approx(reference, rel=limit)
    assert "grow by more than 2.5" in refused("numerics.first_dx", kind, k,
                                            numerics={**numerics, "first_dx": first * OUT})


def test_smallest_first_cells_solve():
    # 1e-8 of the span: at nx = 400 (ny = 200) the cells grow by < 1.1, the floor binds
    walls = {"mesh": "walls"}  # the walls grading's first cells (a corner mesh's are tested below)
    fine_x = case_of("flexible", 1e-15, numerics={"nx": 400, "ny": 4, "first_dx": 1e-8 * L * IN, **walls})
    assert steady(fine_x).h_o == pytest.approx(5.795e-6, rel=0.07)
    refused("numerics.first_dx", "flexible", 1e-15, numerics={"nx": 400, "ny": 4, "first_dx": 1e-8 * L * OUT, **walls})
    fine_y = case_of("flexible", 1e-15, numerics={"nx": 12, "ny": 200, "first_dy": 1e-8 * H * IN, **walls})
    assert steady(fine_y).h_o == pytest.approx(5.795e-6, rel=0.07)
    refused("numerics.first_dy", "flexible", 1e-15, numerics={"nx": 12, "ny": 200, "first_dy": 1e-8 * H * OUT,
                                                             **walls})
    growth_y = growth_edge(H, 6)
    steady(case_of("rigid", 1e-14, numerics={"ny": 6, "first_dy": growth_y * IN}))
    refused("numerics.first_dy", "rigid", 1e-14, numerics={"ny": 6, "first_dy": growth_y * OUT})
