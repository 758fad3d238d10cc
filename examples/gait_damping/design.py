"""The gait-damping design example, end to end (docs/design-example.md).

    python examples/gait_damping/design.py --out gait-out [--workers N] [--min-film "10 um"]

Which permeability k and skeleton modulus E0 put the bearing's peak loss factor K″/K′ in the
0.5–2 Hz band of human gait, while the film stays above a chosen minimum?

1. ``porolube sweep gait_damping.toml --out OUT/map``: a 10 × 10 map of k × E0 (method
   harmonic, 20 × 6 pad mesh): h_o, minimum film, the loss-factor peak and its frequency,
   storage, loss and damping at 0.5, 1 and 2 Hz.
2. The choice (:func:`choose_design`): of the cases whose minimum film is at least the chosen
   minimum and whose loss-factor peak lies in the band, the one with the most damping at 1 Hz.
3. ``porolube sweep OUT/mesh.toml --out OUT/mesh``: the chosen design on 20 × 6, 40 × 12 and
   80 × 24 pad meshes (how far the coarse map can be trusted there).
4. ``porolube run OUT/design.toml --method both --out OUT/check``: the full check of the
   design at the default 80 × 24 mesh (steady state, creep test and fit, direct K*(ω)).
5. ``OUT/design.json``, ``OUT/design.md`` and ``OUT/design_map.png``/``.pdf``: the answer.

Re-running resumes: finished cases are not computed again.  ``--points N`` makes an N × N map
and ``--no-check`` skips steps 3 and 4 (the tests use both).
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from pathlib import Path

from porolube.io.names import at_frequency

HERE = Path(__file__).resolve().parent
SWEEP = HERE / "gait_damping.toml"
#: The band of human gait (Hz).
BAND_HZ = (0.5, 2.0)
#: The minimum film of this example (m): a few times the combined roughness of the surfaces.
MIN_FILM_M = 10e-6
MESHES = ((20, 6), (40, 12), (80, 24))


def choose_design(rows: list[dict], band_hz=BAND_HZ, min_film_m: float = MIN_FILM_M) -> tuple[dict | None, list[dict]]:
    """The design: of the complete cases with min film ≥ ``min_film_m`` and their loss-factor peak in
    ``band_hz``, the one with the most damping B at the band's geometric centre (1 Hz for 0.5–2 Hz);
    ties go to the thicker film.

    Parameters
    ----------
    rows : list of dict — sweep-table rows (``porolube.io.sweep_table.read_table``)
    band_hz : (float, float) — the band (Hz)
    min_film_m : float — the smallest allowed minimum film (m)

    Returns
    -------
    (the chosen row or None, every feasible row)
    """
    lo, hi = band_hz
    centre = at_frequency("damping_Ns_per_m2", math.sqrt(lo * hi))
    feasible = [r for r in rows if r["status"] == "complete" and r["min_film_m"] is not None
                and r["min_film_m"] >= min_film_m and r["peak_loss_factor_frequency_hz"] is not None
                and lo <= r["peak_loss_factor_frequency_hz"] <= hi and r.get(centre) is not None]
    if not feasible:
        return None, []
    best = max(feasible, key=lambda r: (r[centre], r["min_film_m"]))
    return best, feasible


def _porolube(*args: str) -> int:
    """Run one porolube command as a user would type it (``python -m porolube.cli`` is the script)."""
    command = [sys.executable, "-m", "porolube.cli", *args]
    print("$ porolube " + " ".join(args), flush=True)
    return subprocess.run(command).returncode


def _rows(folder: Path) -> list[dict]:
    from porolube.io.sweep_table import read_table

    table = read_table(folder)
    return [dict(zip(table, values)) for values in zip(*table.values())]


def _map_file(out: Path, points: int | None) -> Path:
    text = SWEEP.read_text(encoding="utf-8")
    if points is not None:
        text = text.replace("num = 10", f"num = {points}")
    path = out / "map.toml"
    path.write_text(text, encoding="utf-8")
    return path


def _design_case(row: dict, out: Path) -> Path:
    """The chosen design as a case file at the default mesh (the map's coarse mesh overrides dropped)."""
    from porolube.io.case import parse_case, reference_case

    data = reference_case("flexible_porous_k1e-15").to_dict()
    data["name"] = "gait_design"
    data["pad"]["permeability"] = row["pad.permeability_m2"]
    data["pad"]["youngs_modulus"] = row["pad.youngs_modulus_Pa"]
    path = out / "design.toml"
    path.write_text(parse_case(data).to_toml_text(), encoding="utf-8")
    return path


def _mesh_file(out: Path) -> Path:
    path = out / "mesh.toml"
    path.write_text(
        'base = "design.toml"\nmethod = "harmonic"\nfrequencies_hz = [0.5, 1, 2]\n[zip]\n'
        f'"numerics.nx" = {[m[0] for m in MESHES]}\n"numerics.ny" = {[m[1] for m in MESHES]}\n', encoding="utf-8")
    return path


def _figure(rows: list[dict], chosen: dict | None, feasible: list[dict], min_film_m: float, design: dict,
            out: Path) -> None:
    """Maps of the peak frequency, the peak, the damping at 1 Hz and the film; the band, the limit, the design."""
    import numpy as np
    from matplotlib.figure import Figure

    from porolube.io.folder import commit_files
    from porolube.report.figures import figure_files
    from porolube.report.sweep_plots import KeyAxis, plot_map

    table = {k: [r[k] for r in rows] for k in rows[0]}
    ok = np.array([s == "complete" for s in table["status"]])
    xa = KeyAxis.of(table, "pad.permeability_m2", "log")
    ya = KeyAxis.of(table, "pad.youngs_modulus_Pa", "log")
    lo, hi = BAND_HZ
    in_band = [r for r in rows if r["peak_loss_factor_frequency_hz"] is not None
               and lo <= r["peak_loss_factor_frequency_hz"] <= hi]
    H = np.full((len(ya.levels), len(xa.levels)), np.nan)
    for r in rows:
        if r["min_film_m"] is not None:
            H[ya.levels.index(r["pad.youngs_modulus_Pa"]), xa.levels.index(r["pad.permeability_m2"])] = r["min_film_m"]
    fig = Figure(figsize=(17, 4.6), layout="constrained")
    columns = ("peak_loss_factor_frequency_hz", "peak_loss_factor", at_frequency("damping_Ns_per_m2", 1.0),
               "min_film_m")
    for ax, column in zip(fig.subplots(1, 4), columns):
        z = np.array([np.nan if v is None else v for v in table[column]], dtype=float)
        plot_map(ax, xa, ya, z, ok, column, grid=True)
        ax.plot([r["pad.permeability_m2"] for r in in_band], [r["pad.youngs_modulus_Pa"] for r in in_band], "o",
                color="w", ms=3)
        if np.isfinite(H).sum() >= 4:  # the film is smooth over the map: its contour is meaningful
            ax.contour(np.array(xa.levels), np.array(ya.levels), np.ma.masked_invalid(H), levels=[min_film_m],
                       colors="C3", linewidths=1.5)
        if chosen is not None:
            ax.plot(chosen["pad.permeability_m2"], chosen["pad.youngs_modulus_Pa"], "*", color="C1", ms=16,
                    markeredgecolor="k")
    fig.suptitle(f"gait damping (20 × 6 pad mesh): dots = loss-factor peak in {lo:g}–{hi:g} Hz; red = minimum film "
                 f"{min_film_m * 1e6:g} µm; star = the design ({len(feasible)} feasible cases of {len(rows)})",
                 fontsize="small")
    commit_files(out / "figures", figure_files({"design_map": fig}, design.get("provenance")), kind="design figures")


def _summary(chosen, feasible, rows, mesh_rows, check, min_film_m, seconds) -> tuple[dict, str]:
    record = {
        "question": "k and E0 with the peak loss factor K''/K' in 0.5-2 Hz and min film >= the limit",
        "band_hz": list(BAND_HZ),
        "min_film_m": min_film_m,
        "map_cases": len(rows),
        "map_complete": sum(r["status"] == "complete" for r in rows),
        "feasible_cases": len(feasible),
        "design": None if chosen is None else {k: chosen[k] for k in (
            "pad.permeability_m2", "pad.youngs_modulus_Pa", "h_o_m", "min_film_m", "peak_loss_factor",
            "peak_loss_factor_frequency_hz", "loss_factor_at_1Hz", "damping_Ns_per_m2_at_1Hz",
            "storage_N_per_m2_at_1Hz", "case_hash")},
        "mesh_check": [{k: r[k] for k in ("numerics.nx", "numerics.ny", "h_o_m", "min_film_m", "peak_loss_factor",
                                          "peak_loss_factor_frequency_hz", "loss_factor_at_1Hz",
                                          "damping_Ns_per_m2_at_1Hz")} for r in mesh_rows],
        "full_check": check,
        "seconds": seconds,
    }
    lines = ["# Gait-damping design", ""]
    if chosen is None:
        lines.append(f"No case of the map has its loss-factor peak in {BAND_HZ[0]:g}–{BAND_HZ[1]:g} Hz with a "
                     f"minimum film of at least {min_film_m * 1e6:g} µm.")
    else:
        d = record["design"]
        lines += [f"Design: k = {d['pad.permeability_m2']:.3g} m², E0 = {d['pad.youngs_modulus_Pa'] / 1e6:.3g} MPa "
                  f"(of {len(feasible)} feasible cases in {len(rows)}).",
                  f"Map (20 × 6): peak loss factor {d['peak_loss_factor']:.3f} at "
                  f"{d['peak_loss_factor_frequency_hz']:.3f} Hz; minimum film {d['min_film_m'] * 1e6:.3f} µm."]
        if check:
            lines.append(f"Full check (80 × 24, --method both): {check['status']}; h_o {check['h_o_m'] * 1e6:.3f} µm;"
                         f" peak loss factor {check['peak_loss_factor']:.3f} at "
                         f"{check['peak_loss_factor_frequency_hz']:.3f} Hz; fit {check['fit_elements']} elements.")
    return record, "\n".join(lines) + "\n"


def _checked(out: Path) -> bool:
    """The full check of this design is there already (a re-run resumes rather than repeats it)."""
    from porolube.io.case import case_hash, load_case

    try:
        result = json.loads((out / "check" / "result.json").read_text())
    except (OSError, ValueError):
        return False
    return result.get("provenance", {}).get("input_sha256") == case_hash(load_case(out / "design.toml"))


def _check(out: Path, mesh_rows: list[dict]) -> dict:
    """The full check's numbers; its loss-factor peak is the mesh check's 80 × 24 row (the same case)."""
    result = json.loads((out / "check" / "result.json").read_text())
    fine = next(r for r in mesh_rows if r["numerics.nx"] == 80)
    fit = result.get("fit", {})
    return {"status": result["status"], "h_o_m": result["steady"]["h_o_m"],
            "min_film_m": result["steady"]["min_film_m"],
            "stiffness_N_per_m2": result.get("linear", {}).get("stiffness_N_per_m2"),
            "damping_Ns_per_m2": result.get("linear", {}).get("damping_Ns_per_m2"),
            "fit_elements": fit.get("n_elements"), "fit_success": fit.get("success"),
            "spectra_route": result.get("spectra_route"),
            "peak_loss_factor": fine["peak_loss_factor"],
            "peak_loss_factor_frequency_hz": fine["peak_loss_factor_frequency_hz"],
            "same_case_as_mesh_check": fine["case_hash"] == result["provenance"]["input_sha256"],
            "fit_error_per_decade": [
                [d["omega_low_rad_s"], d["max_relative_error"]] for d in result["harmonic"].get(
                    "fit_error_per_decade", [])]}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="gait-out", help="output folder (default gait-out)")
    parser.add_argument("--workers", default=None, help="Dask workers for the sweeps (default: one per core)")
    parser.add_argument("--min-film", default="10 um", help='smallest allowed minimum film (default "10 um")')
    parser.add_argument("--points", type=int, default=None, help="points per key (default 10: a 10 x 10 map)")
    parser.add_argument("--no-check", action="store_true", help="skip the mesh check and the full run")
    args = parser.parse_args(argv)
    from porolube.io.units import parse_quantity

    t0 = time.perf_counter()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    min_film = parse_quantity(args.min_film, "length", "--min-film")
    workers = [] if args.workers is None else ["--workers", str(args.workers)]
    status = _porolube("sweep", str(_map_file(out, args.points)), "--out", str(out / "map"), *workers)
    if status not in (0, 1):  # 1: some cases failed (recorded); the map is still complete
        return status
    rows = _rows(out / "map")
    chosen, feasible = choose_design(rows, BAND_HZ, min_film)
    mesh_rows, check = [], None
    if chosen is not None and not args.no_check:
        _design_case(chosen, out)
        if _porolube("sweep", str(_mesh_file(out)), "--out", str(out / "mesh"), *workers) not in (0, 1):
            return 3
        mesh_rows = _rows(out / "mesh")
        if not _checked(out) and _porolube("run", str(out / "design.toml"), "--method", "both", "--out",
                                           str(out / "check")) not in (0, 1):
            return 3
        check = _check(out, mesh_rows)
    design = json.loads((out / "map" / "sweep.json").read_text())
    record, text = _summary(chosen, feasible, rows, mesh_rows, check, min_film, time.perf_counter() - t0)
    (out / "design.json").write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    (out / "design.md").write_text(text, encoding="utf-8")
    _figure(rows, chosen, feasible, min_film, design, out)
    print(text, end="")
    return 0 if chosen is not None else 1


if __name__ == "__main__":
    sys.exit(main())
