"""Measure how far ``porolube reproduce --quick`` is from the default run, and state the bounds.

    .venv/bin/python benchmarks/reproduce_quick_vs_default.py                  # run both studies (minutes)
    .venv/bin/python benchmarks/reproduce_quick_vs_default.py --default D --quick Q   # or read two earlier runs

For every configuration it compares the numbers the study reports (h_o; linear K, B; the
fitted elements; C(t) at 1e-5, 1e-2, 1, 100 s; the direct K′, K″ at 1e-2 … 1e4 rad/s; the
load capacity: :func:`porolube.analysis.reproduce.case_quantities`), prints them, and writes
``src/porolube/data/quick_bounds.json``: the measured differences and the bounds stated from
them (rounded up to two significant figures), which the quick report prints and
``tests/verification/test_reproduce_quick.py`` checks.  Re-run it whenever the numerics change.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "src" / "porolube" / "data" / "quick_bounds.json"


def main(argv: list[str]) -> int:
    from porolube.analysis.reproduce import (
        case_quantities,
        quantity_differences,
        read_study,
        run_study,
        stated_bound,
    )
    from porolube.io.provenance import git_revision

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--default", help="an earlier default run's output folder (else run one)")
    ap.add_argument("--quick", help="an earlier quick run's output folder (else run one)")
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("--write", default=str(TARGET), help="where to write the bounds JSON")
    args = ap.parse_args(argv)
    studies = {}
    with tempfile.TemporaryDirectory() as tmp:
        for mode in ("default", "quick"):
            given = getattr(args, mode)
            t0 = time.perf_counter()
            studies[mode] = (read_study(given) if given else
                             run_study(Path(tmp) / mode, quick=mode == "quick", workers=args.workers, plots=False))
            print(f"{mode}: {time.perf_counter() - t0:.1f} s", flush=True)
    measured, bounds, same = {}, {}, {}
    for d in studies["default"].cases:
        q = studies["quick"].case(d.name)
        qd, qq = case_quantities(d), case_quantities(q)
        diff = quantity_differences(qq, qd)
        measured[d.name] = diff
        bounds[d.name] = {k: stated_bound(v) for k, v in diff.items()}
        if "n_elements (auto)" in qd:
            same[d.name] = qq.get("n_elements (auto)") == qd["n_elements (auto)"]
        print(d.name)
        for k, v in diff.items():
            print(f"    {k:<24} default {qd[k]:<14.6g} quick {qq[k]:<14.6g} diff {v:.3g}")
    record = {
        "about": "how far porolube reproduce --quick is from the default run, per configuration and quantity: "
                 "|quick - default| / |default| (alpha and element counts: absolute); bounds = measured rounded "
                 "up to two significant figures",
        "measured_with": "benchmarks/reproduce_quick_vs_default.py",
        # the code that computed the numbers (the studies' own provenance), and the code that compared them
        "git_revision": studies["quick"].cases[0].record["provenance"]["git_revision"],
        "compared_at_git_revision": git_revision(),
        "date_utc": studies["quick"].date_utc,
        "default_settings": studies["default"].settings,
        "quick_settings": studies["quick"].settings,
        "same_elements": same,
        "bounds": bounds,
        "measured": measured,
    }
    Path(args.write).write_text(json.dumps(record, indent=1, ensure_ascii=False) + "\n", encoding="utf-8")
    print(f"wrote {args.write}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
