"""Benchmark the design explorer's update (issue 16: ≤ 1 s per update on the coarse mesh).

    .venv/bin/python benchmarks/bench_explore.py                         # coarse, 20 updates per control
    .venv/bin/python benchmarks/bench_explore.py --mesh default --updates 5
    .venv/bin/python benchmarks/bench_explore.py --blas-threads default   # the BLAS's own thread count

Starting from the reference pad (flexible_porous_k1e-15, SPEC §2) at the chosen mesh
level, it makes ``--updates`` successive changes of one control at a time, each to a
value not used before (so no update finds its own result cached), and times
:meth:`porolube.explore.update.Explorer.update` (steady state + direct K*(ω) at the
page's 81 frequencies, 1e-5 … 1e5 Hz):

* operating conditions, the pad and its modal basis reused: the load W, the speed U, the
  film ratio a (the tilt);
* material or permeability, a new pad on the same mesh: k and E0.

The first update (the starting design) is timed apart: it pays for imports and the first
pad.  It prints per control the median and the worst update, and the pads built and
reused (counts that do not depend on the machine's load).

By default the BLAS runs one thread, as ``porolube explore`` does
(:func:`porolube.explore.server.one_blas_thread`; none where OPENBLAS_NUM_THREADS or the
like is set); ``--blas-threads default`` leaves the BLAS its own choice, for comparison.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

CONTROLS = {
    "load W": ("load_N_per_m", lambda i: 500.0 + 10.0 * i),
    "speed U": ("speed_m_per_s", lambda i: 0.015 + 0.0005 * i),
    "film ratio a": ("film_ratio", lambda i: 2.0 + 0.02 * i),
    "permeability k": ("permeability_m2", lambda i: float(f"{10 ** (-15.5 + 0.05 * i):.3g}")),
    "modulus E0": ("youngs_modulus_Pa", lambda i: 10e6 + 0.5e6 * i),
}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mesh", choices=("coarse", "default"), default="coarse")
    parser.add_argument("--updates", type=int, default=20)
    parser.add_argument("--blas-threads", choices=("1", "default"), default="1",
                        help="'1' (as porolube explore) or 'default' (the BLAS's own choice)")
    parser.add_argument("--case", default="flexible_porous_k1e-15")
    args = parser.parse_args(argv)
    import contextlib

    from porolube.explore.server import one_blas_thread

    with one_blas_thread() if args.blas_threads == "1" else contextlib.nullcontext():
        return _bench(args)


def _bench(args) -> int:
    from threadpoolctl import threadpool_info

    from porolube.explore.state import Band
    from porolube.explore.update import Explorer
    from porolube.io.case import reference_case

    explorer = Explorer(reference_case(args.case), max_pads=4)
    start = explorer.base_design.with_value("mesh", args.mesh)
    band = Band()
    t0 = time.perf_counter()
    first = explorer.update(start, band)
    print(f"{args.case}, {args.mesh} mesh {start.mesh_cells(explorer.base)}, {band.n_points} frequencies, "
          f"BLAS threads: {sorted({i['num_threads'] for i in threadpool_info() if i['user_api'] == 'blas'})}, "
          f"load average {os.getloadavg()[0]:.1f}")
    print(f"first update (imports, first pad): {time.perf_counter() - t0:.2f} s, status {first.status}")
    print(f"{'control':16s} {'updates':>7s} {'median s':>9s} {'worst s':>8s} {'pad reused':>10s}  statuses")
    for label, (field, value) in CONTROLS.items():
        explorer.update(start, band)  # back to the start (its pad cached)
        seconds, reused, statuses = [], 0, set()
        for i in range(args.updates):
            u = explorer.update(start.with_value(field, value(i)), band)
            seconds.append(u.seconds)
            reused += u.reused_pad
            statuses.add(u.status)
        print(f"{label:16s} {len(seconds):7d} {statistics.median(seconds):9.3f} {max(seconds):8.3f} "
              f"{reused:7d}/{len(seconds):<3d} {','.join(sorted(statuses))}")
    print(f"counts: {explorer.counts}; load average now {os.getloadavg()[0]:.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
