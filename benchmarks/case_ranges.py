"""Study script: where the solvers break, which sets the case-file ranges (docs/case-files.md).

    .venv/bin/python benchmarks/case_ranges.py meshes      # h_o error of coarse meshes, per pad
    .venv/bin/python benchmarks/case_ranges.py load        # film error against the load, per film mesh
    .venv/bin/python benchmarks/case_ranges.py grading     # h_o against the growth ratio of graded cells
    .venv/bin/python benchmarks/case_ranges.py creep       # rigid creep fits at the edges of the numerics
    .venv/bin/python benchmarks/case_ranges.py relaxation  # flexible creep: slow Prony terms, small k
    .venv/bin/python benchmarks/case_ranges.py material    # steady states at extreme pad properties
    .venv/bin/python benchmarks/case_ranges.py cost 120 36 # time and peak memory of a flexible creep

The studies go around the case validation on purpose (they measure outside the ranges):
they call the solvers with plain numbers, or copy a valid case with ``model_copy`` (which
does not validate).  Reference values (h_o on fine meshes) are those of docs/validation.md.
"""
from __future__ import annotations

import argparse
import resource
import time
import warnings

import numpy as np

L, H, H_I, MU, U, W = 25e-3, 6.25e-3, 40e-6, 0.1, 0.02, 600.0
TILT = H_I - H_I / 2.2
#: Fine-mesh h_o (m): 160 × 48 nonporous, the wall-cell extrapolation for k = 1e-15, 640 × 160 rigid k = 1e-13
REFERENCE = {"flexible/0": 8.957e-6, "flexible/1e-15": 5.795e-6, "rigid/1e-13": 12.5368e-6}


def _case(kind: str, k: float, **numerics):
    from porolube.io.case import parse_case

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        base = parse_case({"pad": {"kind": kind, "permeability": k}})
    return base.model_copy(update={"numerics": base.numerics.model_copy(update=numerics)})


def _unchecked(case, section: str, **values):
    """``case`` with ``values`` in ``section``, not validated."""
    return case.model_copy(update={section: getattr(case, section).model_copy(update=values)})


def _steady(case) -> float:
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.coupled.rigid import rigid_bearing_from_case
    from porolube.coupled.steady import solve_steady

    num = case.numerics
    if case.pad.kind == "flexible":
        return solve_flexible_steady(flexible_bearing_from_case(case), case.operation.load, tol=num.newton_tol,
                                     max_iter=num.max_newton).h_o
    bearing = rigid_bearing_from_case(case)
    return solve_steady(bearing, case.operation.load, tol=num.newton_tol, max_iter=num.max_newton).h_o


def _try(call) -> str:
    try:
        return call()
    except Exception as exc:  # a study reports every failure, whatever it is
        return f"{type(exc).__name__}: {str(exc)[:110]}"


def _film_error(x: np.ndarray, load: float) -> float:
    from porolube.coupled.rigid import RigidBearing
    from porolube.coupled.steady import solve_steady
    from porolube.film.closed_form import wedge_outlet_film
    from porolube.film.reynolds import FilmProperties, film_grid

    bearing = RigidBearing(grid=film_grid(x), film=FilmProperties(MU, U, 0.0), tilt=TILT, length=L)
    return solve_steady(bearing, load).h_o / wedge_outlet_film(load, TILT, L, MU, U) - 1


def meshes() -> None:
    from porolube.film.closed_form import wedge_outlet_film

    exact = wedge_outlet_film(W, TILT, L, MU, U)
    print("rigid nonporous, uniform film, against the plane slider:")
    for nx in (2, 3, 4, 5, 6, 8, 10, 12, 16, 20):
        print(f"  nx = {nx:3d}: {_steady(_case('rigid', 0.0, nx=nx)) / exact - 1:+.2e}")
    for key in ("rigid/1e-13", "flexible/0", "flexible/1e-15"):
        kind, k = key.split("/")
        print(f"{kind} k = {k}, default grading, against {REFERENCE[key] * 1e6:.4f} µm:")
        for nx, ny in ((4, 1), (6, 1), (6, 2), (8, 2), (10, 3), (12, 4), (16, 5), (20, 6), (40, 2), (40, 3),
                       (40, 4), (40, 6)):
            value = _try(lambda: f"{_steady(_case(kind, float(k), nx=nx, ny=ny)) / REFERENCE[key] - 1:+.2e}")
            print(f"  {nx:3d} × {ny:2d}: {value}")


def load() -> None:
    from porolube.pad.mesh_defaults import default_first_dx
    from porolube.film.closed_form import wedge_load
    from porolube.pad.mesh import graded_nodes

    films = {f"uniform nx = {n}": np.linspace(0, L, n + 1) for n in (20, 80, 320)}
    films |= {f"nx = 80, first_dx = {f * 1e6:g} µm": graded_nodes(0, L, 80, f, "both") for f in (2.5e-6, 1e-6, 2.5e-7)}
    films["flexible default, nx = 12"] = graded_nodes(0, L, 12, default_first_dx(L, 12), "both")
    etas = (1, 0.3, 0.1, 0.03, 0.01, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5)
    print("h_o error of the plane slider on each film against h_o/m (W = W(h_o)):")
    print("  h_o/m:  " + " ".join(f"{e:>9g}" for e in etas))
    for name, x in films.items():
        cells = [_try(lambda: f"{_film_error(x, wedge_load(e * TILT, TILT, L, MU, U)):+.2e}")[:9] for e in etas]
        print(f"  {name}: " + " ".join(f"{c:>9}" for c in cells))


def grading() -> None:
    from porolube.pad.mesh import graded_nodes

    print("x: plane slider at 612 N/m on films graded from the walls (cells grow by r):")
    for r in (1.5, 2.0, 2.5, 3.0):
        row = []
        for nx in (6, 12, 20, 80):
            first = max((L / 2) * (r - 1) / (r ** (nx // 2) - 1), 1e-8 * L)
            row.append(f"nx {nx}: {_film_error(graded_nodes(0, L, nx, first, 'both'), 612.0):+.2e}")
        print(f"  r = {r}: " + ", ".join(row))
    print("x: flexible porous k = 1e-15, 20 × 6, against 5.795 µm:")
    for first in (4e-5, 2.5e-7, 2.5e-8, 2.5e-9, 2.5e-11, 2.5e-14):
        value = _try(lambda: f"{_steady(_case('flexible', 1e-15, nx=20, ny=6, first_dx=first)) / 5.795e-6 - 1:+.2e}")
        print(f"  first_dx = {first:g} m: {value}")
    print("y: graded toward the surface, ny = 6 (r = 1 is uniform):")
    for r in (1.0, 2.0, 3.0):
        first = None if r == 1.0 else H * (r - 1) / (r**6 - 1)
        row = [f"{kind} k={k} {nx}×6: {_steady(_case(kind, k, nx=nx, ny=6, first_dy=first)) * 1e6:.4f} µm"
               for kind, k, nx in (("rigid", 1e-13, 80), ("flexible", 1e-15, 20), ("flexible", 0.0, 20))]
        print(f"  r = {r}: " + ", ".join(row))


def creep() -> None:
    from porolube import run as run_case

    def fit(case) -> str:
        run = run_case(case)
        element = run.fit_one.chain.elements[0]
        return (f"steps {run.creep.steps}, K_f/K − 1 = {element.K_f / run.linear.stiffness - 1:+.2e}, "
                f"ν/τ − 1 = {element.nu / run.linear.tau - 1:+.2e}")

    base = _case("rigid", 0.0)
    rows = [("perturbation", {"load_fraction": f}) for f in (1e-4, 1e-5, 1e-6, 1e-7)]
    rows += [("numerics", {"newton_tol": t}) for t in (1e-14, 1e-15, 2e-7, 4e-7, 1e-6, 1e-4)]
    rows += [("numerics", {"t_start": t}) for t in (1e-12, 1e-30, 1e-2, 1.0, 100.0)]
    rows += [("numerics", {"time_tol": t}) for t in (1e-8, 1e-6, 1e-2, 0.1, 0.5)]
    rows += [("numerics", {"max_newton": n}) for n in (1, 2, 3, 4)]
    for section, values in rows:
        case = _unchecked(base, section, **values)
        if "max_newton" in values:
            case = _unchecked(_case("rigid", 1e-13), section, **values)
        print(f"{section} {values}: {_try(lambda: fit(case))}")
    small = _unchecked(_unchecked(base, "perturbation", load_fraction=1e-6), "numerics", newton_tol=1e-11)
    print(f"ΔW/W = 1e-6 with newton_tol = 1e-11: {_try(lambda: fit(small))}")


def relaxation() -> None:
    from porolube import run as run_case
    from porolube.io.case import PronyTerm

    def settle(case) -> str:
        run = run_case(case)
        return f"settled at {run.creep.t[-1]:.3g} s, C(end) = {run.creep.C[-1]:.4e} m²/N"

    for tau in (1e-12, 5e3, 1e5, 1e9):
        case = _unchecked(_case("flexible", 0.0, nx=16, ny=5), "pad", prony=(PronyTerm(g=0.5, k=0.5, tau=tau),))
        print(f"nonporous, one term g = 0.5, τ = {tau:g} s: {_try(lambda: settle(case))}")
    for k in (1e-15, 5.3e-17, 1e-18, 1e-20, 1e-22, 1e-25):
        case = _unchecked(_case("flexible", 1e-15, nx=16, ny=5), "pad", permeability=k)
        print(f"porous k = {k:g} m²: {_try(lambda: settle(case))}")


def material() -> None:
    coarse = {"nx": 16, "ny": 5}
    def microns(case) -> str:
        return _try(lambda: f"{_steady(case) * 1e6:.5f} µm")

    for k in (1e-30, 1e-20, 1e-13, 3e-13, 1e-12, 1e-8):
        print(f"rigid k = {k:g}: {microns(_unchecked(_case('rigid', 1e-15), 'pad', permeability=k))}")
    for a in (1e-300, 1e-3, 0.01, 0.1, 1.0, 10.0, 100.0):
        case = _unchecked(_case("rigid", 1e-14), "pad", slip_coefficient=a)
        print(f"rigid k = 1e-14, α_BJ = {a:g}: {microns(case)}")
    for E in (1e3, 1e5, 3e5, 1e6, 1e9, 1e12, 1e14):
        case = _unchecked(_case("flexible", 1e-15, **coarse), "pad", youngs_modulus=E)
        print(f"flexible k = 1e-15, E0 = {E:g} Pa: {microns(case)}")
    for nu in (0.49, 0.49999, 0.5 - 1e-10, 0.5 - 1e-13):
        row = []
        for k, saturated in ((1e-15, True), (0.0, False), (0.0, True)):
            case = _unchecked(_case("flexible", k, **coarse), "pad", poisson_ratio=nu, saturated=saturated)
            row.append(f"k={k:g} saturated={saturated}: {microns(case)}")
        print(f"ν0 = {nu!r}: " + ", ".join(row))
    for ratio in (1e-14, 1e-4, 1e-2, 0.25, 1.0, 4.0, 10.0):
        case = _unchecked(_case("flexible", 1e-15, **coarse), "geometry", pad_height=ratio * L)
        print(f"flexible k = 1e-15, H/L = {ratio:g}: {microns(case)}")


def cost(nx: int, ny: int) -> None:
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.flexible_creep import flexible_creep
    from porolube.coupled.flexible import flexible_bearing_from_case

    case = _case("flexible", 1e-15, nx=nx, ny=ny)
    t0 = time.perf_counter()
    bearing = flexible_bearing_from_case(case)
    t1 = time.perf_counter()
    steady = solve_flexible_steady(bearing, W)
    t2 = time.perf_counter()
    run = flexible_creep(bearing, steady, 0.02 * W, t_start=1e-7, t_end=1e-5)
    t3 = time.perf_counter()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    print(f"{nx} × {ny} ({(nx + 1) * (ny + 1)} vertices): build {t1 - t0:.1f} s, steady {t2 - t1:.1f} s, "
          f"creep set-up and first steps {t3 - t2:.1f} s ({run.steps} steps), peak memory {peak:.2f} GB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("study", choices=["meshes", "load", "grading", "creep", "relaxation", "material", "cost"])
    parser.add_argument("size", nargs="*", type=int, help="nx ny for the cost study")
    args = parser.parse_args()
    if args.study == "cost":
        cost(*(args.size or [80, 24]))
    else:
        globals()[args.study]()


if __name__ == "__main__":
    main()
