"""Benchmark of the poroviscoelastic pad (docs/performance.md, "Pad").

    .venv/bin/python benchmarks/bench_pad.py [--nx 64 --ny 16 --repeat 5] [--direct]

For the reference pad (SPEC §2) on a mesh-converged grid (64 × 16 Q2/Q1 cells: mid-surface
deflection within 0.06 % of the 256 × 64 solution, docs/validation.md) it measures, per
configuration (porous k = 1e-14 m², nonporous k = 0, dry):

* assembly of the operators and the model set-up,
* the first time step (includes its LU factorisation),
* one time step after the first at the same dt (median of ``repeat`` × 20 steps),
* a whole 300-step creep under a fixed parabolic pressure from the state held forever
  under 0.98 of it, in 30 runs of 10 equal steps doubling from 1e-7 s (to ≈ 2e3 s),
* the dense interface operator for one dt (one n_top-column solve with the cached factorisation),
* one coupled-creep step after that: ``interface_operator`` (one solve for the offset) and
  ``step`` with the same state and dt, which reuses it (x = x0 + X·P, no solve);
* one step of the creep's stepper (``PoroviscoelasticPad.creep_stepper``: for the modal pad
  the projected coordinates, no sparse solve), BDF3, a new step size every step.

Every pad here pays for its own set-up (``setup_cache=None``).

Each configuration runs with the pad's automatic ``step_method`` ("modal" for the porous
pad, "scaled" for k = 0 and dry: no factorisation per step size); ``--direct`` adds the
direct path (a sparse LU per step size) in the same run for comparison.
"""
from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from porolube.pad.mesh import pad_mesh
from porolube.pad.poroviscoelastic import PadMaterial, PoroviscoelasticPad, assemble_operators, geometric_steps


def _parabolic(x, L, W=600.0):
    return 1.5 * W / L * 4.0 * x * (L - x) / L**2


def bench(material: PadMaterial, nx: int, ny: int, repeat: int, method: str = "auto") -> dict:
    t0 = time.perf_counter()
    mesh = pad_mesh(25e-3, 6.25e-3, nx, ny)
    ops = assemble_operators(mesh)
    # setup_cache=None: each pad pays for its own set-up, as the figures below describe
    pad = PoroviscoelasticPad(mesh, material, operators=ops, step_method=method, setup_cache=None)
    t_setup = time.perf_counter() - t0
    P = _parabolic(mesh.x_nodes, mesh.length)
    held, _ = pad.steady_state(0.98 * P)

    t0 = time.perf_counter()
    state, _ = pad.step(held, 1e-3, P)
    t_first = time.perf_counter() - t0
    per_step = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(20):
            state, _ = pad.step(state, 1e-3, P)
        per_step.append((time.perf_counter() - t0) / 20)

    dts = geometric_steps(1e-7, 1e-7 * 10 * (2**30 - 1), 10)[:300]
    fresh = PoroviscoelasticPad(mesh, material, operators=ops, step_method=method, setup_cache=None)
    held, _ = fresh.steady_state(0.98 * P)
    t0 = time.perf_counter()
    run = fresh.run(held, dts, P)
    t_creep = time.perf_counter() - t0

    t0 = time.perf_counter()
    fresh.interface_operator(run.final_state, 1e-3)
    t_iface = time.perf_counter() - t0
    coupled, state = [], run.final_state
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(20):
            fresh.interface_operator(state, 1e-3)
            state, _ = fresh.step(state, 1e-3, P)
        coupled.append((time.perf_counter() - t0) / 20)
    # the creep's stepper: for a modal pad the projected coordinates (no sparse solve per step)
    stepper = fresh.creep_stepper(run.final_state)
    projected = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for k in range(20):
            stepper.prepare(1e-3 * (1.0 + 1e-3 * k), 3)  # a new step size each time, as in the creep
            stepper.accept(P)
        projected.append((time.perf_counter() - t0) / 20)
    return dict(
        method=pad.step_method, stepper=type(stepper).__name__,
        creep_step_ms=1e3 * statistics.median(projected), n_dofs=pad.n_full, n_top=pad.n_top, setup_s=t_setup, first_step_s=t_first,
        step_ms=1e3 * statistics.median(per_step), creep_s=t_creep, creep_steps=run.n_steps,
        creep_end_s=float(run.times[-1]), creep_factorizations=run.factorizations, interface_s=t_iface,
        coupled_step_ms=1e3 * statistics.median(coupled),
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nx", type=int, default=64)
    ap.add_argument("--ny", type=int, default=16)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--direct", action="store_true",
                    help="also time the direct path (a sparse LU per step size) for comparison")
    args = ap.parse_args()
    cases = {
        "porous k=1e-14": PadMaterial.reference(permeability=1e-14),
        "nonporous k=0": PadMaterial.reference(permeability=0.0),
        "dry": PadMaterial.reference(saturated=False),
    }
    print(f"reference pad, {args.nx} x {args.ny} Q2/Q1 cells")
    for (name, mat), method in [(c, m) for c in cases.items() for m in (("auto", "direct") if args.direct else ("auto",))]:
        r = bench(mat, args.nx, args.ny, args.repeat, method)
        print(f"{name:15s} {r['method']:6s} dofs {r['n_dofs']:6d}  setup {r['setup_s']:.2f} s  first step {r['first_step_s']*1e3:.0f} ms  "
              f"step {r['step_ms']:.1f} ms  creep {r['creep_steps']} steps to {r['creep_end_s']:.0f} s: "
              f"{r['creep_s']:.2f} s ({r['creep_factorizations']} LU)  interface op {r['interface_s']:.2f} s  "
              f"coupled step {r['coupled_step_ms']:.1f} ms  creep stepper ({r['stepper']}) {r['creep_step_ms']:.2f} ms",
              flush=True)


if __name__ == "__main__":
    main()
