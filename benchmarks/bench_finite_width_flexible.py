"""Benchmark and tables of the finite flexible pad (docs/finite-width.md, docs/validation.md, docs/performance.md).

    .venv/bin/python benchmarks/bench_finite_width_flexible.py              # `porolube run` of the square pad, 3 repeats
    .venv/bin/python benchmarks/bench_finite_width_flexible.py --mesh       # mesh convergence of h_o, K, B (~3 min)
    .venv/bin/python benchmarks/bench_finite_width_flexible.py --aspect     # B/L = 1, 2, 4, 8 against the plane pad (~4 min)

The timing runs the whole ``porolube run cases/flexible_porous_k1e-15.toml --set geometry.width=25mm
--set operation.load=15N --no-plots`` in a fresh process (the reference flexible pad, k = 1e-15 m², as a
25 mm square pad at 15 N: the steady state, K and B, the plane flexible companion and the error
estimate from the coarser companion) and reads its wall time and peak memory (the child's
maximum resident set).  The targets are 20 s and 8 GB; the script prints the median, min and
max and exits 1 when the median misses either.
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
TARGET_S, TARGET_GB = 20.0, 8.0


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
    print(f"porolube run, square flexible pad k = 1e-15 at 15 N: median {med:.2f} s, min {min(times):.2f}, "
          f"max {max(times):.2f} ({repeats} repeats), peak memory {peak:.2f} GB; targets ≤ {TARGET_S:g} s, "
          f"≤ {TARGET_GB:g} GB")
    return med, peak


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
