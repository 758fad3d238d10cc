"""Error estimates against converged values computed independently: effectivity across a design grid.

    .venv/bin/python benchmarks/accuracy_effectivity.py                       # every design, default mesh
    .venv/bin/python benchmarks/accuracy_effectivity.py --designs reference E5MPa_k1e-14_W1500
    .venv/bin/python benchmarks/accuracy_effectivity.py --accuracy 0.01       # and the --accuracy 1 % runs
    .venv/bin/python benchmarks/accuracy_effectivity.py --mesh walls          # the mesh before the corner patch

For every design of ``tests/validation/data/independent_reference.json`` (an independent
discretisation: P2/P1 triangles graded into the outlet corner, its own Galerkin film,
extrapolated over four levels; benchmarks/reference/) it runs porolube on the default mesh
(steady state, K, B, the creep test and K*(ω) with their estimates) and prints, per headline
number, the package's value, the true error against the reference, the estimate and the
effectivity estimate / |true error|.  An effectivity is only meaningful where the true error
is well above the reference's own uncertainty; those rows are marked.  With ``--accuracy``
it also runs each design refined to that accuracy (steady, K, B and K*(ω): ``--method
harmonic``), timing it and its peak memory, and compares the refined values with the reference.
The JSON it writes (``--out``) is what docs/validation.md, "Error estimates: effectivity",
quotes.
"""
from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "validation" / "data" / "independent_reference.json"
#: designs whose creep test settles within the default end need no t_end; the others get this
T_END = {"E1MPa_k1e-16_W600": 1e7}
FREQUENCIES_HZ = (0.1, 1.0, 10.0)


def case_of(design: dict, name: str, extra=()):
    from porolube.io.case import load_case

    k = design["k_m2"]
    base = ROOT / "cases" / ("flexible_nonporous.toml" if k == 0 else "flexible_porous_k1e-15.toml")
    sets = [f"pad.youngs_modulus={design['E0_Pa']!r}", f"operation.load={design['load_N_per_m']!r}"]
    if k:
        sets.append(f"pad.permeability={k!r}")
    if name in T_END:
        sets.append(f"numerics.t_end={T_END[name]!r}")
    return load_case(base, [*sets, *extra])


def values_and_estimates(result) -> tuple[dict, dict]:
    """The package's headline numbers and their estimates, keyed as the reference file keys them."""
    from porolube.analysis.accuracy import headline_values

    values = headline_values(result.steady, result.linear, result.creep)
    acc = result.accuracy
    est = {k: acc.of(k) for k in values}
    h = result.harmonic
    if h is not None:
        w = np.log(h.direct.omega)
        for f in FREQUENCIES_HZ:
            x = np.log(2 * np.pi * f)
            for part, arr in (("storage", h.direct.impedance.real), ("loss", h.direct.impedance.imag)):
                key = f"impedance.{part}_N_per_m2_at_{f:g}Hz"
                values[key] = float(np.interp(x, w, arr))
                e = acc.estimates.get(f"harmonic.direct.{part}_N_per_m2")
                est[key] = None if e is None else float(np.interp(x, w, np.asarray(e, dtype=float)))
    return values, est


def effectivity_rows(name: str, ref: dict, values: dict, est: dict) -> list[dict]:
    rows = []
    for key, q in ref["quantities"].items():
        if key not in values or q.get("value") is None:
            continue
        r, v, e = q["value"], values[key], est.get(key)
        true = abs(v - r) / abs(r)
        unc = (q.get("uncertainty") or 0.0) / abs(r)
        meaningful = true > 3.0 * unc and true > 2e-5
        rows.append({"design": name, "key": key, "value": v, "reference": r, "reference_uncertainty": unc,
                     "true_error": true, "estimate": e,
                     "effectivity": (e / true) if (e is not None and true > 0) else None,
                     "meaningful": bool(meaningful)})
    return rows


def _pct(v) -> str:
    return "—" if v is None else f"{100 * v:.3g} %"


def main(argv: list[str]) -> int:
    import porolube

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", nargs="*", help="design names (default: all in the reference file)")
    ap.add_argument("--accuracy", type=float, default=None, help="also run each design refined to this accuracy")
    ap.add_argument("--accuracy-designs", nargs="*", default=["E5MPa_k1e-14_W1500", "E1MPa_k1e-16_W600",
                                                              "E15MPa_k1e-14_W1500"])
    ap.add_argument("--mesh", default="corner", choices=("corner", "walls"))
    ap.add_argument("--no-creep", action="store_true", help="steady, K, B and K*(ω) only")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "data" / "accuracy_effectivity.json"))
    args = ap.parse_args(argv)
    reference = json.loads(REFERENCE.read_text())["designs"]
    names = args.designs or list(reference)
    analyses = ("harmonic",) if args.no_creep else ("creep", "harmonic")
    out = {"reference_file": str(REFERENCE.relative_to(ROOT)), "mesh": args.mesh, "analyses": list(analyses),
           "rows": [], "runs": {}, "accuracy_runs": {}}
    for name in names:
        ref = reference[name]
        case = case_of(ref["design"], name, [f"numerics.mesh={args.mesh}"])
        t0 = time.perf_counter()
        result = porolube.run(case, analyses)
        seconds = time.perf_counter() - t0
        if result.steady is None:
            print(f"{name}: no steady state ({result.failure.message})", flush=True)
            continue
        values, est = values_and_estimates(result)
        rows = effectivity_rows(name, ref, values, est)
        out["rows"].extend(rows)
        out["runs"][name] = {"seconds": seconds, "status": result.status, "timings": result.timings.to_dict(),
                             "mesh": result.accuracy.mesh}
        print(f"\n{name}  (E0 {ref['design']['E0_Pa']:.3g} Pa, k {ref['design']['k_m2']:g} m², "
              f"W {ref['design']['load_N_per_m']:g} N/m; {seconds:.1f} s)", flush=True)
        for r in rows:
            eff = "—" if r["effectivity"] is None else f"{r['effectivity']:.2f}"
            flag = "" if r["meaningful"] else "  (below the reference's resolution)"
            print(f"  {r['key']:42s} {r['value']:.6g}  ref {r['reference']:.6g}  true {100 * r['true_error']:.3g} %  "
                  f"est {_pct(r['estimate'])}  eff {eff}{flag}", flush=True)
    if args.accuracy is not None:
        for name in args.accuracy_designs:
            if name not in reference:
                continue
            ref = reference[name]
            case = case_of(ref["design"], name)
            t0 = time.perf_counter()
            result = porolube.run(case, ("harmonic",), accuracy=args.accuracy)
            seconds = time.perf_counter() - t0
            peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # MiB (Linux: kB)
            values, est = values_and_estimates(result)
            rows = effectivity_rows(name, ref, values, est)
            acc = result.accuracy
            out["accuracy_runs"][name] = {"target": args.accuracy, "met": acc.met, "seconds": seconds,
                                          "peak_rss_MiB_process": peak, "levels": list(acc.levels), "rows": rows,
                                          "worst": acc.worst()}
            print(f"\n--accuracy {args.accuracy:g}: {name}: met {acc.met}, {seconds:.1f} s, peak RSS {peak:.0f} MiB, "
                  f"levels {[(lv['nx'], lv['ny'], lv['vertices']) for lv in acc.levels]}", flush=True)
            for r in rows:
                print(f"  {r['key']:42s} {r['value']:.6g}  ref {r['reference']:.6g}  true {100 * r['true_error']:.3g} %"
                      f"  est {_pct(r['estimate'])}", flush=True)
    meaningful = [r["effectivity"] for r in out["rows"] if r["meaningful"] and r["effectivity"] is not None]
    if meaningful:
        print(f"\neffectivity over {len(meaningful)} meaningful rows: min {min(meaningful):.2f}, "
              f"median {float(np.median(meaningful)):.2f}, max {max(meaningful):.2f}; outside [0.5, 5]: "
              f"{sum(1 for e in meaningful if not 0.5 <= e <= 5)}", flush=True)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps(out, indent=1, default=float) + "\n")
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
