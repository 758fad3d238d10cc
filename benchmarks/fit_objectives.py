"""Compare the fit objectives on the bundled example curves, whose models are stated.

    PYTHONPATH=src .venv/bin/python benchmarks/fit_objectives.py

For each curve (porolube.rheology.examples: ``chain``, ``jump``, ``flow``, and the
``chain`` model with additive noise of 0.5 % of max C) and each objective that applies
(``relative`` needs C > 0 everywhere), ``fit_model`` with every other default; prints
the model found, the relative RMS over the samples, the worst error of the fitted model
against the stated one over the first decade of samples, and the worst K, ν and α
errors.  docs/theory.md ("Objectives") records the table.
"""
from __future__ import annotations

import numpy as np

from porolube.rheology import fit_model
from porolube.rheology.examples import EXAMPLES, example_samples


def _errors(fit, truth) -> tuple[float, float, float]:
    if len(fit.chain) != len(truth):
        return (float("nan"),) * 3
    e = np.array([(abs(g.K_f / w.K_f - 1), abs(g.nu / w.nu - 1), abs(g.alpha - w.alpha))
                  for g, w in zip(fit.chain, truth.sorted())])
    return tuple(e.max(axis=0))


def main() -> None:
    for name in ("chain", "jump", "flow"):
        ex = EXAMPLES[name]
        t, C = example_samples(name)
        clean = ex.model.compliance(t)
        curves = [("multiplicative", C)]
        if name == "chain":
            rng = np.random.default_rng(5)
            curves.append(("additive 0.5 % of max C", clean + 0.005 * clean.max() * rng.standard_normal(t.size)))
        for label, data in curves:
            for objective in ("scaled", "relative"):
                if objective == "relative" and np.any(data <= 0):
                    continue
                fit = fit_model(t, data, objective=objective)
                first = t < 10 * t[0]
                early = np.max(np.abs(fit.chain.compliance(t[first]) / clean[first] - 1))
                k, nu, a = _errors(fit, ex.model)
                print(f"{name:6s} {label:24s} {objective:8s} {fit.form:21s} N = {fit.n_elements}  relative RMS "
                      f"{100 * fit.relative_rms:.3f} %  first decade {100 * early:.3f} %  K {100 * k:.2f} %  "
                      f"nu {100 * nu:.2f} %  alpha {a:.4f}", flush=True)


if __name__ == "__main__":
    main()
