"""Benchmark a whole rigid/porous case, and the rigid-pad mesh study.

    .venv/bin/python benchmarks/bench_rigid.py                 # timing, 7 repeats
    .venv/bin/python benchmarks/bench_rigid.py --repeats 11 --case rigid_porous_k1e-13
    .venv/bin/python benchmarks/bench_rigid.py --mesh-study    # h_o vs mesh (minutes)
    .venv/bin/python benchmarks/bench_rigid.py --command       # `porolube run`: phases, 5 repeats

The timing runs :func:`porolube.run` (pad assembly and
condensation, steady state, linearisation, creep test, one-element and automatic
fits, spectra; no file output) at the case's default mesh, which is within 0.1 %
of the finest mesh in h_o (see ``--mesh-study`` and docs/validation.md), after
one warm-up run that pays for imports.  It prints the median, min and max of the
total and of each part.

``--command`` times what ``porolube run CASE.toml`` does, files included, each repeat in a
fresh process (imports are a third of it): the whole process with and without figures,
and, in process, its phases in the order the command runs them (imports, computation,
data files, matplotlib's imports, the figure files on two cores where
:func:`porolube.report.parallel.can_fork`, the commit), then each figure's cost drawn
alone (build, PNG, PDF; warm: a second drawing in the same process).
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def bench(case_name: str, repeats: int) -> None:
    from porolube import run as run_rigid
    from porolube.io.case import load_case

    case = load_case(ROOT / "cases" / f"{case_name}.toml")
    run_rigid(case)  # warm-up: imports, first-call costs
    runs = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        run = run_rigid(case)
        runs.append((time.perf_counter() - t0, run.timings))
    totals = [r[0] for r in runs]
    print(f"case {case_name}: nx = {case.numerics.nx}, ny = {case.numerics.ny}, {repeats} repeats")
    print(f"  h_o = {run.steady.h_o * 1e6:.5f} µm, creep steps = {run.creep.steps}, "
          f"Newton iterations = {run.creep.newton_iterations}, LU = {run.creep.lu_factorizations}, "
          f"fit elements = {run.fit.n_elements}")
    print(f"  {'part':<10} {'median':>9} {'min':>9} {'max':>9}  (s)")
    print(f"  {'total':<10} {statistics.median(totals):9.3f} {min(totals):9.3f} {max(totals):9.3f}")
    for part in ("build", "steady", "linear", "creep", "fit", "spectra"):
        values = [getattr(r[1], part) for r in runs]
        print(f"  {part:<10} {statistics.median(values):9.3f} {min(values):9.3f} {max(values):9.3f}")


def mesh_study(permeability: float, finest: tuple[int, int]) -> None:
    from porolube.coupled.rigid import rigid_bearing
    from porolube.coupled.steady import solve_steady
    from porolube.io.case import reference_case

    case = reference_case("rigid_porous", permeability)
    g = case.geometry

    def h_o(nx: int, ny: int) -> float:
        b = rigid_bearing(length=g.length, pad_height=g.pad_height, tilt=g.tilt,
                          viscosity=case.lubricant.viscosity, speed=case.operation.speed,
                          permeability=permeability, slip_coefficient=case.pad.slip_coefficient, nx=nx, ny=ny)
        return solve_steady(b, case.operation.load).h_o

    nx_f, ny_f = finest
    ref = h_o(nx_f, ny_f)
    print(f"k = {permeability:g} m^2: finest nx = {nx_f}, ny = {ny_f}: h_o = {ref * 1e6:.6f} µm")
    print("| refined | nx | ny | h_o (µm) | h_o / h_o(finest) − 1 |")
    print("|---|---|---|---|---|")
    for nx in (20, 40, 80, 160, 320):
        v = h_o(nx, ny_f)
        print(f"| x | {nx} | {ny_f} | {v * 1e6:.6f} | {v / ref - 1:+.2e} |")
    for ny in (6, 12, 24, 48, 96):
        v = h_o(nx_f, ny)
        print(f"| y | {nx_f} | {ny} | {v * 1e6:.6f} | {v / ref - 1:+.2e} |")
    v = h_o(case.numerics.nx, case.numerics.ny)
    print(f"| default | {case.numerics.nx} | {case.numerics.ny} | {v * 1e6:.6f} | {v / ref - 1:+.2e} |")


_PHASES = """
import json, sys, tempfile, time
marks = [time.perf_counter()]
def mark():
    marks.append(time.perf_counter())
import porolube.cli  # noqa: F401 - what the command imports before it runs
from porolube.analysis.run import run
from porolube.io.case import load_case
from porolube.io.folder import commit_files
from porolube.io.outputs import run_files
mark()
result = run(load_case(sys.argv[1]))
mark()
files = run_files(result, plots=False)
mark()
from porolube.report import figures
figures._import_backends()
mark()
files |= figures.run_figure_files(result, result.to_dict()["provenance"])
mark()
with tempfile.TemporaryDirectory() as out:
    commit_files(out, files)
mark()
phases = dict(zip(("imports", "computation", "data files", "matplotlib imports", "figure files", "commit"),
                  (b - a for a, b in zip(marks, marks[1:]))))
alone = {}
for stem in figures.figure_stems(result):
    for _ in range(2):  # the second is warm
        t0 = time.perf_counter()
        fig = figures.run_figures(result, [stem])[stem]
        t1 = time.perf_counter()
        figures.figure_bytes(fig, "png")
        t2 = time.perf_counter()
        fig.set_layout_engine("none")
        figures.figure_bytes(fig, "pdf")
        t3 = time.perf_counter()
    alone[stem] = (t1 - t0, t2 - t1, t3 - t2)
print(json.dumps({"phases": phases, "alone": alone, "n_files": len(files)}))
"""


def _stats(values) -> str:
    return f"{statistics.median(values):7.3f} {min(values):7.3f} {max(values):7.3f}"


def bench_command(case_name: str, repeats: int) -> None:
    """Whole-process and in-process timings of ``porolube run`` (see the module docstring)."""
    import json
    import os
    import subprocess
    import sys
    import tempfile

    case = ROOT / "cases" / f"{case_name}.toml"
    script = Path(sys.executable).with_name("porolube")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    whole = {"with figures": [], "--no-plots": []}
    runs = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats + 1):  # the first is a warm-up (file caches)
            for key, extra in (("with figures", []), ("--no-plots", ["--no-plots"])):
                t0 = time.perf_counter()
                subprocess.run([str(script), "run", str(case), "--out", f"{tmp}/{i}{len(extra)}", *extra], env=env,
                               check=True, capture_output=True)
                if i:
                    whole[key].append(time.perf_counter() - t0)
            done = subprocess.run([sys.executable, "-c", _PHASES, str(case)], env=env, check=True,
                                  capture_output=True, text=True)
            if i:
                runs.append(json.loads(done.stdout))
    print(f"porolube run {case.relative_to(ROOT)}: {repeats} repeats, load average {os.getloadavg()[0]:.2f}")
    print(f"  {'whole process':<26} {'median':>7} {'min':>7} {'max':>7}  (s)")
    for key, values in whole.items():
        print(f"  {key:<26} {_stats(values)}")
    print(f"  {'in process':<26} {'median':>7} {'min':>7} {'max':>7}  (s; {runs[0]['n_files']} files)")
    for part in runs[0]["phases"]:
        print(f"  {part:<26} {_stats([r['phases'][part] for r in runs])}")
    print(f"  {'total':<26} {_stats([sum(r['phases'].values()) for r in runs])}")
    print(f"  {'each figure, warm':<26} {'build':>7} {'PNG':>7} {'PDF':>7}  (s, median)")
    for stem in runs[0]["alone"]:
        parts = [statistics.median(r["alone"][stem][k] for r in runs) for k in range(3)]
        print(f"  {stem:<26} {parts[0]:7.3f} {parts[1]:7.3f} {parts[2]:7.3f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--case", default="rigid_porous_k1e-14")
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--mesh-study", action="store_true")
    parser.add_argument("--command", action="store_true", help="time `porolube run` as a whole and by phase")
    args = parser.parse_args()
    if args.command:
        bench_command(args.case, args.repeats if args.repeats != 7 else 5)
    elif args.mesh_study:
        for k in (1e-13, 1e-16):
            mesh_study(k, (640, 160))
    else:
        bench(args.case, args.repeats)


if __name__ == "__main__":
    main()
