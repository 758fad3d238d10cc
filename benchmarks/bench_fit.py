"""Benchmark the creep fitter on four curves; prints in-process wall times and counts.

    PYTHONPATH=src .venv/bin/python benchmarks/bench_fit.py                 # every case, 5 repeats
    PYTHONPATH=src .venv/bin/python benchmarks/bench_fit.py --case flexible --repeats 7 --profile

Cases (targets of issues 11 and 14, on the project's 2-core machine):

``example``    ``fit_chain(t, C, "auto")`` on the bundled example (two elements, 300 points)
``flexible``   ``fit_chain(t, C, "auto")`` on the creep curve of cases/flexible_porous_k1e-15.toml
               (benchmarks/data/flexible_porous_k1e-15_creep.csv: 576 points, 4 elements);
               target 1 s (stretch 0.5 s), 3.3 s before
``instrument`` ``fit_model(t, C)`` (every form) on 3 600 points with an elastic jump and flow,
               1 % noise, linear in time over 0.1 … 3 600 s; target 3 s, 18 s before
``wide``       ``fit_model(t, C)`` on 2 000 points over ten decades with a jump and flow;
               the whole model family: target 5 s
``oscillation`` ``fit_material`` ``auto`` (every family and chain) on 200 frequencies of G′ and G″
               (a fractional Zener solid, 2 % noise): target 2 s
``history``    ``fit_material`` of the fractional Zener solid to a 2 000-point strain history
               (ramp, hold, release, hold; log-spaced times, 1 % noise): target 10 s
``history-auto`` the same history, ``auto`` over every family and chain
``relaxation`` ``fit_material`` ``auto`` on pyRheo's fish-muscle relaxation (566 points)

Run with one BLAS thread, as ``porolube`` itself does (``OPENBLAS_NUM_THREADS=1``): on a
shared two-core machine threaded BLAS makes the history's matrix products ten times slower.

After one warm-up fit (imports, caches) it prints the median, min and max wall time of
``--repeats`` fits, the residual evaluations and starts, and the Mittag-Leffler calls
to Garrappa's algorithm.  Run it against an older tree by putting that tree's src on
PYTHONPATH; trees without ``fit_model`` run only ``fit_chain`` (``instrument`` and
``wide`` then use ``fit_chain(t, C, "auto")``, the chain alone).
"""
from __future__ import annotations

import argparse
import importlib
import statistics
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def _instrument_curve(n: int, span: tuple[float, float], log: bool, seed: int):
    from porolube.rheology.models import Chain, FractionalKelvinVoigt

    truth = Chain([FractionalKelvinVoigt(2e5, 0.5, 0.7), FractionalKelvinVoigt(8e4, 60.0, 0.9)])
    t = np.logspace(np.log10(span[0]), np.log10(span[1]), n) if log else np.linspace(span[0], span[1], n)
    C = truth.compliance(t) + 2e-6 + t / 4e8  # a jump C0 = 2e-6 m/N and flow η = 4e8 N·s/m
    return t, C * (1.0 + 0.01 * np.random.default_rng(seed).standard_normal(n))


def _material(name: str):
    """(data sets, model) of a material-fit case."""
    from porolube.rheology.material_fit import Dataset
    from porolube.rheology.observations import Observation, history_fitted
    from porolube.rheology.springpots import build

    truth = build("fractional_zener_solid", dict(G_e=1e3, G=5e3, V=2e3, alpha=0.45))
    rng = np.random.default_rng(1)
    if name == "oscillation":
        w = np.logspace(-2, 3, 200)
        g = truth.impedance(w)
        y = np.concatenate([g.real, g.imag]) * (1 + 0.02 * rng.standard_normal(400))
        return [Dataset(Observation("oscillation", w, y))], "auto"
    if name == "relaxation":
        rows = [r.split(",") for r in (HERE.parent / "tests" / "validation" / "data" / "pyrheo" /
                                       "fish_muscle_relaxation.csv").read_text().splitlines()[4:]]
        t, G = np.array(rows, dtype=float).T
        return [Dataset(Observation("relaxation", t, G))], "auto"
    t = np.unique(np.concatenate([[0.0], np.logspace(-3, np.log10(60.0), 1999)]))
    strain = np.interp(t, [0, 1, 20, 21, 60], [0, 0.01, 0.01, 0.0, 0.0])
    stress = Observation("history", t, np.zeros(t.size), control="strain", input=strain).predict(truth)
    stress = stress + 0.01 * np.max(np.abs(stress)) * rng.standard_normal(t.size)
    obs = Observation("history", t, stress, control="strain", input=strain, fitted=history_fitted(t, strain))
    return [Dataset(obs)], ("auto" if name == "history-auto" else "fractional_zener_solid")


def cases() -> dict:
    from porolube.rheology.examples import example_creep

    ex = example_creep()
    flex = np.loadtxt(HERE / "data" / "flexible_porous_k1e-15_creep.csv", delimiter=",", skiprows=1)
    return {
        "example": ("chain", np.asarray(ex.time_s), np.asarray(ex.compliance_m_per_N)),
        "flexible": ("chain", flex[:, 0], flex[:, 1]),
        "instrument": ("model", *_instrument_curve(3600, (0.1, 3600.0), False, 1)),
        "wide": ("model", *_instrument_curve(2000, (1e-5, 1e5), True, 2)),
        **{name: ("material", name, None) for name in ("oscillation", "relaxation", "history", "history-auto")},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--case", choices=["example", "flexible", "instrument", "wide", "oscillation", "relaxation",
                                           "history", "history-auto", "all"], default="all")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--profile", action="store_true", help="print the top of a cProfile of one fit")
    args = parser.parse_args()

    fitting = importlib.import_module("porolube.rheology.fitting")
    ml_module = importlib.import_module("porolube.rheology.mittag_leffler")
    has_model = hasattr(fitting, "fit_model")
    calls = {"n": 0, "s": 0.0}
    garrappa = ml_module._garrappa

    def counted(*a):
        t0 = time.perf_counter()
        out = garrappa(*a)
        calls["n"] += 1
        calls["s"] += time.perf_counter() - t0
        return out

    todo = cases()
    names = list(todo) if args.case == "all" else [args.case]
    for name in names:
        kind, t, C = todo[name]
        if kind == "material":
            from porolube.rheology.material_fit import fit_material

            datasets, model = _material(name)

            def fit():
                return fit_material(datasets, model)

            fit()  # warm-up (the history's operator is built once per data set)
            times, cpu = [], []
            for _ in range(args.repeats):
                t0, c0 = time.perf_counter(), time.process_time()
                result = fit()
                times.append(time.perf_counter() - t0)
                cpu.append(time.process_time() - c0)
            n = sum(d.observation.n for d in datasets)
            print(f"{name}: {n} values fitted, fit_material {model!r}, {args.repeats} repeats: median "
                  f"{statistics.median(times):.3f} s  min {min(times):.3f}  max {max(times):.3f} "
                  f"(CPU median {statistics.median(cpu):.3f} s); "
                  f"{result.spec.label}, relative RMS {result.relative_rms[0]:.4g}, success = {result.success}, "
                  f"residual evaluations = {result.nfev}, starts = {result.starts}", flush=True)
            continue

        def fit():
            if kind == "model" and has_model:
                return fitting.fit_model(t, C)
            return fitting.fit_chain(t, C, "auto")

        fit()  # warm-up
        ml_module._garrappa = counted
        calls.update(n=0, s=0.0)
        times = []
        try:
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                result = fit()
                times.append(time.perf_counter() - t0)
        finally:
            ml_module._garrappa = garrappa
        form = getattr(result, "form", "chain")
        print(f"{name}: {t.size} points, {'fit_model' if kind == 'model' and has_model else 'fit_chain auto'}, "
              f"{args.repeats} repeats: median {statistics.median(times):.3f} s  min {min(times):.3f}  "
              f"max {max(times):.3f}; {form}, N = {result.n_elements}, success = {result.success}, "
              f"residual evaluations = {result.nfev}, starts = {result.starts}, "
              f"Garrappa calls per fit = {calls['n'] / args.repeats:.0f} "
              f"({100 * calls['s'] / max(sum(times), 1e-12):.0f} % of the time)", flush=True)
        if args.profile:
            import cProfile
            import pstats

            profiler = cProfile.Profile()
            profiler.runcall(fit)
            pstats.Stats(profiler).sort_stats("tottime").print_stats(10)


if __name__ == "__main__":
    main()
