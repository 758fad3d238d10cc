"""Benchmark and tables of the finite flexible pad (docs/finite-width.md, docs/validation.md, docs/performance.md).

    .venv/bin/python benchmarks/bench_finite_width_flexible.py              # `porolube run` of the square pad, 3 repeats
    .venv/bin/python benchmarks/bench_finite_width_flexible.py --mesh       # mesh convergence of h_o, K, B (~3 min)
    .venv/bin/python benchmarks/bench_finite_width_flexible.py --aspect     # B/L = 1, 2, 4, 8 against the plane pad (~4 min)

The timing runs the whole ``porolube run cases/flexible_porous_k1e-15.toml --set geometry.width=25mm
--set operation.load=15N --no-plots`` in a fresh process (the reference flexible pad, k = 1e-15 m², as a
25 mm square pad at 15 N: the steady state, K and B, the plane flexible companion, the creep test,
its fit and spectra, and the error estimates from the coarser companion, which runs the creep and
the fit too) and reads its wall time and peak memory (the child's maximum resident set): targets
120 s and 8 GB.  Then the steady state with K, B and its error estimate alone, in process (a fresh
process per repeat, from the case to the accuracy report, without the creep test): target 20 s.
The script prints the median, min and max and exits 1 when a median misses its target.
"""
from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASE = ROOT / "cases" / "flexible_porous_k1e-15.toml"
SCRIPT = Path(sys.executable).with_name("porolube")
TARGET_S, TARGET_GB, STEADY_TARGET_S = 120.0, 8.0, 20.0
#: the steady state, K, B and their estimate in a fresh process, timed from inside it
STEADY = """
import time
t0 = time.perf_counter()
import porolube
from porolube.analysis.width_accuracy import width_estimate
from porolube.coupled.models import model_for
case = porolube.load_case({case!r}, ["geometry.width=25mm", "operation.load=15N"])
model = model_for(case)
steady = model.steady()
linear = model.linear(steady)
model.companions(steady)
class Result: pass
r = Result(); r.model, r.steady, r.linear, r.creep, r.spectra, r.fit = model, steady, linear, None, None, None
width_estimate(r)
print(time.perf_counter() - t0)
"""


def bench(repeats: int) -> tuple[float, float]:
    times, peak = [], 0.0
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            done = subprocess.run([str(SCRIPT), "run", str(CASE), "--set", "geometry.width=25mm", "--set",
                                   "operation.load=15N", "--no-plots", "--out", f"{tmp}/out"],
                                  capture_output=True, text=True)
            times.append(time.perf_counter() - t0)
            if done.returncode != 0:
                print(done.stderr)
                raise SystemExit(2)
        peak = max(peak, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024**2)  # kB → GB
    print(done.stdout.strip().splitlines()[0])
    med = statistics.median(times)
    print(f"porolube run, square flexible pad k = 1e-15 at 15 N (steady, K, B, creep, fit, spectra, estimates): "
          f"median {med:.2f} s, min {min(times):.2f}, max {max(times):.2f} ({repeats} repeats), peak memory "
          f"{peak:.2f} GB; targets ≤ {TARGET_S:g} s, ≤ {TARGET_GB:g} GB")
    steady = [float(subprocess.run([sys.executable, "-c", STEADY.format(case=str(CASE))], capture_output=True,
                                   text=True, check=True).stdout.split()[-1]) for _ in range(repeats)]
    print(f"steady state, K, B and their estimate (in process, imports included): median "
          f"{statistics.median(steady):.2f} s, min {min(steady):.2f}, max {max(steady):.2f}; target ≤ "
          f"{STEADY_TARGET_S:g} s")
    return max(med, statistics.median(steady) * TARGET_S / STEADY_TARGET_S), peak


def _solve(case, **cells):
    from porolube.coupled.flexible_width import (finite_flexible_bearing_from_case, flexible_width_linear,
                                                 solve_flexible_width_steady)

    b = finite_flexible_bearing_from_case(case, **cells)
    r = solve_flexible_width_steady(b, case.operation.load)
    return r, flexible_width_linear(b, r)


def mesh_table() -> None:
    from porolube.io.case import load_case

    case = load_case(CASE, ["geometry.width=25mm", "operation.load=15N"])
    print("nx nz ny   h_o (um)   K (N/m)      B (N s/m)")
    for nx, nz, ny in ((6, 4, 2), (12, 8, 4), (12, 8, 6), (16, 12, 6)):
        r, lin = _solve(case, nx=nx, nz=nz, ny=ny)
        print(f"{nx:2d} {nz:2d} {ny:2d}   {r.h_o * 1e6:.4f}   {lin.stiffness:.4e}   {lin.damping:.4e}", flush=True)


def aspect_table() -> None:
    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.linear import flexible_linear_coefficients
    from porolube.io.case import load_case

    plane_case = load_case(CASE)
    pb = flexible_bearing_from_case(plane_case)
    plane = solve_flexible_steady(pb, 600.0)
    pl = flexible_linear_coefficients(pb, plane)
    print(f"plane: h_o {plane.h_o * 1e6:.4f} um, K {pl.stiffness:.4e} N/m2, B {pl.damping:.4e} N s/m2 (600 N/m)")
    print("B/L   h_o (um)   plane error in h_o   K/B (N/m2)   B/B (N s/m2)")
    for ratio in (1, 2, 4, 8):
        width = 0.025 * ratio
        case = load_case(CASE, [f"geometry.width={width}m", f"operation.load={600 * width}N"])
        r, lin = _solve(case)
        print(f"{ratio:3d}   {r.h_o * 1e6:.4f}   {plane.h_o / r.h_o - 1:+.1%}   {lin.stiffness / width:.4e}   "
              f"{lin.damping / width:.4e}", flush=True)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--mesh", action="store_true", help="the mesh convergence table")
    p.add_argument("--aspect", action="store_true", help="B/L = 1 … 8 against the plane flexible pad")
    a = p.parse_args()
    if a.mesh:
        mesh_table()
        return 0
    if a.aspect:
        aspect_table()
        return 0
    med, peak = bench(a.repeats)
    return 0 if med <= TARGET_S and peak <= TARGET_GB else 1


if __name__ == "__main__":
    sys.exit(main())
