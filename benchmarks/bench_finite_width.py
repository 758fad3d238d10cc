"""Benchmark and tables of the finite-width rigid pad (docs/finite-width.md, docs/validation.md, docs/performance.md).

    .venv/bin/python benchmarks/bench_finite_width.py                 # timing of the square pad, 7 repeats
    .venv/bin/python benchmarks/bench_finite_width.py --command       # `porolube run` of it, whole process, 5 repeats
    .venv/bin/python benchmarks/bench_finite_width.py --tables        # the validation and B/L tables (~1 min)
    .venv/bin/python benchmarks/bench_finite_width.py --permeability "1e-14 m^2" --repeats 3   # a porous square pad

The timing runs :func:`porolube.run` on ``examples/finite_width/square_pad.toml`` (a 25 mm
square rigid nonporous pad at 15 N: the 2-D film on its default mesh, the load-controlled
steady state, K and B, the plane companion; no file output) after one warm-up run that pays
for imports.  The speed target is 3 s (the issue's); the script prints the median, min and
max and exits 1 when the median misses it.

``--tables`` prints (1) the finite element film against the sine series at B/L = 0.5 … 4 on
the default meshes, (2) the outlet films of the reference slider at 600 N per metre of width,
(3) the plane model's error against B/L up to 32 with the observed rate, (4) a mesh
convergence study with the observed order.
"""
from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SQUARE = ROOT / "examples" / "finite_width" / "square_pad.toml"
TARGET_S = 3.0
L, MU, U = 25e-3, 0.1, 0.02
TILT = 40e-6 * (1.0 - 1.0 / 2.2)


def bench(repeats: int, permeability: str | None = None) -> float:
    from porolube import run
    from porolube.io.case import load_case

    case = load_case(SQUARE, [] if permeability is None else [f"pad.permeability={permeability}"])
    run(case)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = run(case)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    print(f"porolube.run(square_pad{'' if permeability is None else ', k = ' + permeability}): median {med:.3f} s, min {min(times):.3f}, max {max(times):.3f} "
          f"({repeats} repeats); h_o = {r.steady.h_o * 1e6:.5f} µm, K = {r.linear.stiffness:.6e} N/m, "
          f"B = {r.linear.damping:.6e} N·s/m; target ≤ {TARGET_S:g} s")
    return med


def command(repeats: int) -> float:
    import tempfile

    exe = Path(sys.executable).with_name("porolube")
    times = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats):
            t0 = time.perf_counter()
            subprocess.run([str(exe), "run", str(SQUARE), "--out", f"{tmp}/o{i}"], check=True, capture_output=True)
            times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    print(f"porolube run square_pad.toml (whole process, figures included): median {med:.3f} s, min {min(times):.3f}, "
          f"max {max(times):.3f} ({repeats} repeats); target ≤ {TARGET_S:g} s")
    return med


def _finite(width, load, nx=None, nz=None):
    from porolube.coupled.rigid_width import (finite_rigid_bearing, solve_width_steady, width_cells_z, width_linear)

    nx = 20 if nx is None else nx
    nz = width_cells_z(nx, width / L) if nz is None else nz
    b = finite_rigid_bearing(length=L, width=width, tilt=TILT, viscosity=MU, speed=U, nx=nx, nz=nz)
    s = solve_width_steady(b, load)
    return b, s, width_linear(b, s)


def tables() -> None:
    from porolube.coupled.rigid_width import _mid_section, film_pressure
    from porolube.film.closed_form import fixed_tilt_slider, wedge_load, wedge_pressure
    from porolube.film.width_series import series_load, series_slider

    print("(1) finite elements (default mesh: 20 Q2 cells along x) against the sine series, 600 N per m of width")
    print("| B/L | cells across B/2 | h_o (µm) | Δh_o | ΔK | ΔB |")
    for aspect in (0.5, 1.0, 2.0, 4.0):
        width = aspect * L
        b, s, lin = _finite(width, 600.0 * width)
        ref = series_slider(600.0 * width, TILT, L, width, MU, U)
        print(f"| {aspect:g} | {np.unique(b.mesh.mesh.p[1]).size - 1} | {s.h_o * 1e6:.4f} | {s.h_o / ref.h_o - 1:+.1e} "
              f"| {lin.stiffness / ref.stiffness - 1:+.1e} | {lin.damping / ref.damping - 1:+.1e} |")
    plane = fixed_tilt_slider(600.0, TILT, L, MU, U)
    print(f"\n(3) the plane model against B/L at the same mean load 600 N/m (plane h_o = {plane.h_o * 1e6:.4f} µm, "
          f"K/B = {plane.stiffness:.4e} N/m², B/B = {plane.damping:.4e} N·s/m²)")
    print("| B/L | h_o finite (µm) | plane h_o error | plane K error | plane B error | load factor at the finite h_o "
          "| load factor at the plane h_o | mid-width P at the plane h_o, max |ΔP|/max P |")
    rows = []
    for aspect in (0.5, 1.0, 2.0, 4.0, 8.0, 16.0, 32.0):
        width = aspect * L
        b, s, lin = _finite(width, 600.0 * width)
        factor = series_load(plane.h_o, TILT, L, width, MU, U) / (wedge_load(plane.h_o, TILT, L, MU, U) * width)
        state = film_pressure(b, plane.h_o)
        x, p = _mid_section(b.mesh, b.full_pressure(state.P))
        p_plane = wedge_pressure(x, plane.h_o, TILT, L, MU, U)
        gap = np.max(np.abs(p - p_plane)) / np.max(p_plane)
        e_h = plane.h_o / s.h_o - 1
        rows.append((aspect, e_h, gap))
        at_finite = 600.0 / wedge_load(s.h_o, TILT, L, MU, U)
        print(f"| {aspect:g} | {s.h_o * 1e6:.4f} | {e_h:+.1%} | {plane.stiffness * width / lin.stiffness - 1:+.1%} | "
              f"{plane.damping * width / lin.damping - 1:+.1%} | {at_finite:.4f} | {factor:.4f} | {gap:.2e} |")
    a = np.array(rows)
    rate_h = np.polyfit(np.log(a[3:, 0]), np.log(np.abs(a[3:, 1])), 1)[0]
    rate_p = np.polyfit(a[1:4, 0], np.log(a[1:4, 2]), 1)[0]  # B/L = 1, 2, 4 (beyond, the mesh's own error)
    print(f"observed: plane h_o error ∝ (B/L)^{rate_h:.2f} over B/L = 4 … 32; mid-width pressure gap ∝ "
          f"exp({rate_p:.3f} B/L) over B/L = 1 … 4 (exp(−πB/2L) would be exp({-np.pi / 2:.3f} B/L)); the gap's floor "
          f"from B/L = 8 is the mesh's own error against the plane closed form")
    print("\n(4) mesh convergence, square pad at 15 N (cells along x; across the half width x/2), against the series")
    ref = series_slider(15.0, TILT, L, 0.025, MU, U)
    print("| cells along x | h_o error | K error | order (h_o) |")
    last = None
    for nx in (4, 8, 16, 32):
        _, s, lin = _finite(0.025, 15.0, nx=nx, nz=nx // 2)
        e = abs(s.h_o / ref.h_o - 1)
        order = "" if last is None else f"{np.log(last / e) / np.log(2):.2f}"
        print(f"| {nx} | {s.h_o / ref.h_o - 1:+.2e} | {lin.stiffness / ref.stiffness - 1:+.2e} | {order} |")
        last = e


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--command", action="store_true")
    p.add_argument("--tables", action="store_true")
    p.add_argument("--permeability", help="time a porous square pad instead, e.g. '1e-14 m^2' (no target)")
    args = p.parse_args()
    if args.tables:
        tables()
        return 0
    if args.permeability:
        bench(args.repeats, args.permeability)
        return 0
    med = command(min(args.repeats, 5)) if args.command else bench(args.repeats)
    return 0 if med <= TARGET_S else 1


if __name__ == "__main__":
    sys.exit(main())
