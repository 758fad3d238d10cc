"""Independent converged reference values for the flexible pad (thin films included).

    .venv/bin/python benchmarks/reference/independent_thin_film.py --design NAME --levels N
        [--json tests/validation/data/independent_reference.json] [--mesh key=value ...]
        [--frequencies]

Solves the steady bearing (docs/theory.md, "Coupled flexible pad") on N nested levels of a
triangular mesh graded into the outlet corner (thin_film_fe.MeshSpec; every level halves
every element), prints a convergence table and, with --json, stores per quantity the
Richardson-extrapolated value, its uncertainty, the finest value, the observed order and
every level's value.  Nothing here imports porolube: the discretisation is independent
of the package's (P2 triangles for the pad, a Galerkin P2 film on the pad's top nodes,
one monolithic Newton system; see thin_film_fe.py and thin_film_solve.py).

Quantities (the package's names):
  steady.h_o_m, steady.min_film_m, steady.max_pressure_Pa, steady.friction_N_per_m at W;
  linear.stiffness_N_per_m2  K = −dW/dh_o along the steady (relaxed, drained) branch;
  linear.damping_Ns_per_m2   B = −∂W/∂ḣ_o of the film on the deformed pad held still;
  creep.final_compliance_m2_per_N  C(∞) = (h_o(W) − h_o(W + ΔW))/ΔW, ΔW = 0.02 W;
  with --frequencies, impedance.storage/loss_N_per_m2_at_{0.1,1,10}Hz of the linearised
  film + dynamic pad (docs/theory.md, "Frequency domain").

Extrapolation (per quantity, from the three finest levels f1, f2, f3 with refinement
ratio 2): p = log2(|f2 − f1| / |f3 − f2|), f∞ = f3 + (f3 − f2)/(2^p − 1).  The stated
uncertainty is max(|f∞ − f3|, |f∞ − f∞′|), with f∞′ the same extrapolation from the
three coarsest of four or more levels (so it includes how well the order holds); where
the differences change sign, or p falls outside [0.5, 8], the value is the finest level's
and the uncertainty 3|f3 − f2| (status "not asymptotic").  Quantities whose last change
is below 1e-9 relative (round-off) get "converged" and the uncertainty 1e-9 |f3|.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parent))
import thin_film_fe as fe  # noqa: E402
import thin_film_solve as ts  # noqa: E402


@dataclass(frozen=True)
class Design:
    E0: float   # instantaneous Young's modulus (Pa)
    k: float    # permeability (m²)
    W: float    # load (N/m)


DESIGNS = {
    "reference": Design(15e6, 1e-15, 600.0),
    "E5MPa_k1e-14_W1500": Design(5e6, 1e-14, 1500.0),
    "E1MPa_k1e-16_W600": Design(1e6, 1e-16, 600.0),
    "E15MPa_k1e-14_W1500": Design(15e6, 1e-14, 1500.0),
    "soft_permeable": Design(1e6, 1e-14, 600.0),
    "stiff": Design(50e6, 1e-16, 600.0),
    "permeable": Design(15e6, 1e-13, 300.0),
    "nonporous": Design(15e6, 0.0, 600.0),
    "nonporous_E5MPa_W1500": Design(5e6, 0.0, 1500.0),
}

#: the base (level-0) mesh: coarse, so that level 3 is the finest that fits a few minutes
BASE_MESH = fe.MeshSpec(s0=0.04e-6, c_near=0.4, r_t=100e-6, c_far=0.6, s_in=200e-6,
                        s_top=0.8e-3, s_max=4e-3)

STEADY_KEYS = ["steady.h_o_m", "steady.min_film_m", "steady.max_pressure_Pa",
               "steady.friction_N_per_m", "linear.stiffness_N_per_m2",
               "linear.damping_Ns_per_m2", "creep.final_compliance_m2_per_N"]
FREQUENCIES_HZ = (0.1, 1.0, 10.0)
PERTURBATION = 0.02


def level_values(bearing: ts.Bearing, st: ts.State, st2: ts.State, K: float) -> dict:
    """The headline numbers of one level from its steady states at W and W + ΔW."""
    film = fe.film_integrals(bearing.pad.grid, st.P, st.h, bearing.phi)
    return {
        "steady.h_o_m": st.h_o,
        "steady.min_film_m": film["min_film"],
        "steady.max_pressure_Pa": film["max_pressure"],
        "steady.friction_N_per_m": film["friction"],
        "linear.stiffness_N_per_m2": K,
        "linear.damping_Ns_per_m2": bearing.damping(st),
        "creep.final_compliance_m2_per_N": (st.h_o - st2.h_o) / (st2.load - st.load),
    }


def mesh_facts(bearing: ts.Bearing, st: ts.State) -> dict:
    """Resolution actually used: elements, unknowns, film nodes and their spacing where the
    pressure falls from 90 % of its maximum to zero at the outlet."""
    g = bearing.pad.grid
    P = st.P
    near = np.nonzero(P >= 0.9 * P.max())[0]
    i90 = near.max()
    return {
        "triangles": int(bearing.pad.mesh.t.shape[1]),
        "unknowns": int(bearing.size),
        "film_nodes": int(g.n),
        "min_film_spacing_m": float(np.diff(g.x).min()),
        "outlet_drop_width_m": float(fe.L - g.x[i90]),
        "film_nodes_across_outlet_drop": int(g.n - 1 - i90),
    }


def run_design(name: str, levels: int, mesh: fe.MeshSpec, frequencies: bool,
               log=print) -> dict:
    d = DESIGNS[name]
    per_level, facts, times = [], [], []
    prev = None
    for level in range(levels):
        t0 = time.perf_counter()
        pad = fe.pad_matrices(fe.graded_mesh(mesh, level), d.E0, d.k)
        b = ts.Bearing(pad)
        W2 = (1 + PERTURBATION) * d.W
        if prev is None:
            st = b.continuation(d.W)
            K, _ = b.tangent(st)
            st2 = b.follow(st, W2)
        else:
            pb, pst, pst2 = prev
            st = b.newton(ts.prolong(pb, pst, b), d.W)
            K, _ = b.tangent(st)
            try:
                st2 = b.newton(ts.prolong(pb, pst2, b), W2)
            except ts.NoSolution:
                st2 = b.follow(st, W2)
        values = level_values(b, st, st2, K)
        if frequencies:
            from thin_film_harmonic import impedance   # noqa: PLC0415
            for f, Kstar in zip(FREQUENCIES_HZ, impedance(b, st, FREQUENCIES_HZ)):
                values[f"impedance.storage_N_per_m2_at_{f:g}Hz"] = float(Kstar.real)
                values[f"impedance.loss_N_per_m2_at_{f:g}Hz"] = float(Kstar.imag)
        per_level.append(values)
        facts.append(mesh_facts(b, st) | {"factorisations": b.factorisations,
                                          "newton_iterations": [st.iterations, st2.iterations]})
        times.append(time.perf_counter() - t0)
        log(f"  level {level}: {facts[-1]['triangles']} triangles, {facts[-1]['unknowns']} "
            f"unknowns, {facts[-1]['film_nodes']} film nodes "
            f"({facts[-1]['film_nodes_across_outlet_drop']} across the "
            f"{facts[-1]['outlet_drop_width_m'] * 1e6:.1f} um outlet drop), "
            f"h_o = {st.h_o * 1e6:.7f} um, {times[-1]:.1f} s")
        prev = (b, st, st2)
    keys = list(per_level[0])
    quantities = {k: extrapolate([v[k] for v in per_level]) for k in keys}
    return {"design": {"E0_Pa": d.E0, "k_m2": d.k, "load_N_per_m": d.W},
            "quantities": quantities, "levels": facts, "level_seconds": times,
            "seconds": float(sum(times))}


def _richardson(f1: float, f2: float, f3: float):
    d1, d2 = f2 - f1, f3 - f2
    if d1 == 0 or d2 == 0 or np.sign(d1) != np.sign(d2):
        return None
    p = float(np.log2(abs(d1) / abs(d2)))
    if not 0.5 <= p <= 8:
        return None
    return f3 + d2 / (2**p - 1), p


def extrapolate(values: list[float]) -> dict:
    """Richardson value, uncertainty, order and status from a list of level values."""
    out = {"levels": [float(v) for v in values], "finest": float(values[-1])}
    f3 = values[-1]
    if len(values) < 3:
        return out | {"value": float(f3), "uncertainty": None, "observed_order": None,
                      "status": "too few levels"}
    if abs(values[-1] - values[-2]) <= 1e-9 * abs(f3):
        return out | {"value": float(f3), "uncertainty": float(1e-9 * abs(f3)),
                      "observed_order": None, "status": "converged"}
    r = _richardson(*values[-3:])
    if r is None:
        return out | {"value": float(f3), "uncertainty": float(3 * abs(values[-1] - values[-2])),
                      "observed_order": None, "status": "not asymptotic"}
    f_inf, p = r
    u = abs(f_inf - f3)
    status = "asymptotic (one order)"
    if len(values) >= 4:
        r0 = _richardson(*values[-4:-1])
        if r0 is not None:
            u = max(u, abs(f_inf - r0[0]))
            out["observed_order_coarser"] = r0[1]
            status = "asymptotic"
        else:
            u = max(u, abs(values[-1] - values[-2]))
            status = "asymptotic on the finest three only"
    return out | {"value": float(f_inf), "uncertainty": float(u), "observed_order": p,
                  "status": status}


def table(name: str, result: dict) -> str:
    q = result["quantities"]
    lines = [f"design {name}: E0 = {result['design']['E0_Pa']:.3g} Pa, "
             f"k = {result['design']['k_m2']:.3g} m², W = {result['design']['load_N_per_m']:.4g} N/m"]
    n = len(next(iter(q.values()))["levels"])
    head = f"{'quantity':36s}" + "".join(f"{'level ' + str(i):>16s}" for i in range(n))
    lines.append(head + f"{'order':>8s}{'extrapolated':>16s}{'± (rel)':>10s}  status")
    for k, v in q.items():
        order = f"{v['observed_order']:.2f}" if v.get("observed_order") else "-"
        rel = (f"{v['uncertainty'] / abs(v['value']):.1e}" if v.get("uncertainty") is not None
               and v["value"] != 0 else "-")
        lines.append(f"{k:36s}" + "".join(f"{x:16.9g}" for x in v["levels"])
                     + f"{order:>8s}{v['value']:16.9g}{rel:>10s}  {v['status']}")
    lines.append(f"time: {result['seconds']:.1f} s ("
                 + ", ".join(f"{t:.1f}" for t in result["level_seconds"]) + " per level)")
    return "\n".join(lines)


METHOD = ("independent P2 triangle pad (Taylor–Hood P2/P1 for k = 0, P2 drained pore "
          "pressure for k > 0) graded into the outlet corner by conforming refinement, "
          "Galerkin P2 film on the pad's top nodes, monolithic Newton; nested uniform "
          "refinement, Richardson extrapolation from the three finest levels "
          "(benchmarks/reference/independent_thin_film.py)")


SHORT = {"steady.h_o_m": ("h_o", 1e6, "µm"), "steady.min_film_m": ("min h", 1e6, "µm"),
         "steady.max_pressure_Pa": ("max P", 1e-3, "kPa"),
         "steady.friction_N_per_m": ("friction", 1.0, "N/m"),
         "linear.stiffness_N_per_m2": ("K", 1e-6, "MN/m²"),
         "linear.damping_Ns_per_m2": ("B", 1e-6, "MN·s/m²"),
         "creep.final_compliance_m2_per_N": ("C(∞)", 1e9, "1e-9 m²/N")}


def markdown(data: dict) -> str:
    """One row per design: extrapolated value ± uncertainty (relative) per quantity."""
    keys = [k for k in SHORT]
    head = "| design (E0, k, W) | " + " | ".join(f"{SHORT[k][0]} ({SHORT[k][2]})" for k in keys)
    lines = [head + " | time |", "|---" * (len(keys) + 2) + "|"]
    for name, d in data["designs"].items():
        g = d["design"]
        cells = []
        for k in keys:
            q = d["quantities"][k]
            _, f, _ = SHORT[k]
            rel = q["uncertainty"] / abs(q["value"])
            cells.append(f"{q['value'] * f:.6g} ± {rel:.0e}")
        lines.append(f"| {name} ({g['E0_Pa'] / 1e6:g} MPa, {g['k_m2']:g} m², "
                     f"{g['load_N_per_m']:g} N/m) | " + " | ".join(cells)
                     + f" | {d['seconds']:.0f} s |")
    imp = [(name, d) for name, d in data["designs"].items()
           if any(k.startswith("impedance.") for k in d["quantities"])]
    if imp:
        lines += ["", "| design | " + " | ".join(
            f"{w} {f:g} Hz (MN/m²)" for f in FREQUENCIES_HZ for w in ("K′", "K″")) + " |",
            "|---" * (2 * len(FREQUENCIES_HZ) + 1) + "|"]
        for name, d in imp:
            cells = []
            for f in FREQUENCIES_HZ:
                for w in ("storage", "loss"):
                    q = d["quantities"][f"impedance.{w}_N_per_m2_at_{f:g}Hz"]
                    rel = q["uncertainty"] / abs(q["value"])
                    cells.append(f"{q['value'] / 1e6:.6g} ± {rel:.0e}")
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--design", default="all", choices=sorted(DESIGNS) + ["all"])
    ap.add_argument("--levels", type=int, default=4)
    ap.add_argument("--json", type=Path, default=None,
                    help="merge the result into this JSON file")
    ap.add_argument("--mesh", nargs="*", default=[], metavar="KEY=VALUE",
                    help="override the base mesh (thin_film_fe.MeshSpec fields, metres)")
    ap.add_argument("--frequencies", action="store_true",
                    help="also the direct impedance at 0.1, 1 and 10 Hz")
    ap.add_argument("--markdown", action="store_true",
                    help="print the --json file's designs as a markdown table and exit")
    args = ap.parse_args(argv)
    if args.markdown:
        if args.json is None or not args.json.exists():
            print("independent_thin_film: --markdown needs --json FILE (an existing file)",
                  file=sys.stderr)
            return 2
        print(markdown(json.loads(args.json.read_text())))
        return 0
    if args.levels < 1:
        print("independent_thin_film: --levels must be at least 1", file=sys.stderr)
        return 2
    try:
        mesh = replace(BASE_MESH, **{k: float(v) for k, v in
                                     (item.split("=", 1) for item in args.mesh)})
    except (TypeError, ValueError) as exc:
        print(f"independent_thin_film: bad --mesh ({exc})", file=sys.stderr)
        return 2
    names = sorted(DESIGNS) if args.design == "all" else [args.design]
    threadpool_limits(1)
    failed = []
    for name in names:
        print(f"{name}:", flush=True)
        try:
            res = run_design(name, args.levels, mesh, args.frequencies,
                             log=lambda s: print(s, flush=True))
        except ts.NoSolution as exc:
            print(f"independent_thin_film: {name}: no solution: {exc}", file=sys.stderr)
            failed.append(name)
            continue
        res["method"] = METHOD
        res["mesh"] = {k: getattr(mesh, k) for k in mesh.__dataclass_fields__}
        res["command"] = ("python benchmarks/reference/independent_thin_film.py "
                          + " ".join(argv if argv is not None else sys.argv[1:]))
        print(table(name, res), flush=True)
        if args.json:
            data = json.loads(args.json.read_text()) if args.json.exists() else {
                "about": ("Independent converged reference values (not the package's "
                          "discretisation); see docs/validation.md"),
                "designs": {}}
            data["designs"][name] = res
            tmp = args.json.with_suffix(".json.tmp")
            tmp.write_text(json.dumps(data, indent=1, sort_keys=False) + "\n")
            os.replace(tmp, args.json)
    return 3 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
