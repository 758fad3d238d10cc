"""Counts behind the model-selection tests (tests/verification/test_fitting_selection.py).

    PYTHONPATH=src .venv/bin/python benchmarks/fit_selection_study.py [--draws 40]

For each form and noise level of the test: how many of the draws ``fit_model`` (every
default) gets right (form and N = 2, success), the wrong answers, and the mean time per
fit; then the dense noisy plateau: how many draws fit with the right parameters, and
how many the check before issue 10 (a 5-point running median against max(1 %, 3 × RMS))
would have refused.  docs/validation.md records the output.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "verification"))
from test_fitting_selection import ELEMENTS, T, TRUTHS  # noqa: E402

from porolube.rheology import fit_model  # noqa: E402
from porolube.rheology.models import Chain  # noqa: E402


def old_check_refuses(C: np.ndarray, rms: float) -> bool:
    """The monotonicity check before issue 10: 5-point running median below its running maximum."""
    scale = float(np.max(C))
    pad = np.concatenate([[C[0], C[0]], C, [C[-1], C[-1]]])
    med = np.median(np.lib.stride_tricks.sliding_window_view(pad, 5), axis=1)
    fall = float(np.max(np.maximum.accumulate(med) - med)) / scale
    return fall > max(0.01, 3.0 * rms)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=40)
    args = parser.parse_args()
    for form, truth in TRUTHS.items():
        clean = truth.compliance(T)
        for noise in (0.005, 0.01):
            right, wrong, start = 0, [], time.perf_counter()
            for seed in range(args.draws):
                rng = np.random.default_rng(10_000 + seed)
                fit = fit_model(T, clean * (1 + noise * rng.standard_normal(T.size)))
                if fit.success and fit.form == form and fit.n_elements == 2:
                    right += 1
                else:
                    wrong.append(f"{fit.form} N={fit.n_elements} {'ok' if fit.success else 'failed'}")
            print(f"{form:22s} noise {100 * noise:.1f} %: {right}/{args.draws} right, "
                  f"{(time.perf_counter() - start) / args.draws:.2f} s per fit; wrong: {wrong}", flush=True)
    truth = Chain(ELEMENTS)
    t = np.concatenate([np.logspace(-5, 3, 300, endpoint=False), np.logspace(3, 6, 300)])
    clean = truth.compliance(t)
    good, refused_before, errors = 0, 0, []
    for seed in range(args.draws):
        rng = np.random.default_rng(20_000 + seed)
        data = clean * (1 + 0.01 * rng.standard_normal(t.size))
        fit = fit_model(t, data)
        e = [(abs(g.K_f / w.K_f - 1), abs(g.nu / w.nu - 1), abs(g.alpha - w.alpha))
             for g, w in zip(fit.chain, truth.sorted())] if fit.n_elements == 2 else [(np.inf,) * 3]
        worst = np.max(np.array(e), axis=0)
        errors.append(worst)
        ok = fit.success and fit.form == "chain" and fit.n_elements == 2 and worst[0] <= 0.03 and worst[1] <= 0.10 \
            and worst[2] <= 0.02
        good += ok
        refused_before += old_check_refuses(data, fit.rms_fraction_of_max)
    errors = np.array(errors)
    print(f"dense noisy plateau (600 samples, 1 % noise): {good}/{args.draws} fit with the right parameters; "
          f"worst errors over the draws K {100 * errors[:, 0].max():.2f} %, nu {100 * errors[:, 1].max():.2f} %, "
          f"alpha {errors[:, 2].max():.4f}; the check before issue 10 would refuse {refused_before}/{args.draws}")


if __name__ == "__main__":
    main()
