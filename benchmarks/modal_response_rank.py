"""Study: how many dimensions the flexible pad's harmonic response spans over the band.

    .venv/bin/python benchmarks/modal_response_rank.py                          # the reference pad
    .venv/bin/python benchmarks/modal_response_rank.py --case flexible_porous_k1e-14

A reduced pad model (a rational Krylov space, say) replaces the full modal basis of order
n_pf only if the pad's responses to the film's pressures live in a much smaller space.
This builds the modal reduction of the case's pad (``porolube.pad.modal``) and stacks its
responses Y(s_k) = (Θ + β_k)⁻¹ (r₀ − β_k r₁), β_k = φ(s_k)/s_k, to every film node at the
200 frequencies of ``bench_harmonic.py`` and the 201st of ``porolube run --method harmonic``
(real and imaginary parts), then prints how many singular values of that n_pf × 2·201·n_top
stack exceed each tolerance relative to the largest.  Any subspace that reproduces every
response to a relative accuracy ε needs at least that many dimensions.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from bench_harmonic import OMEGA

ROOT = Path(__file__).resolve().parents[1]
TOLERANCES = (1e-6, 1e-9, 1e-11, 1e-13)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="flexible_porous_k1e-15", help="a flexible reference case")
    args = ap.parse_args()

    from porolube.coupled.flexible import flexible_bearing_from_case
    from porolube.io.case import load_case
    from porolube.pad.harmonic import complex_moduli

    case = load_case(ROOT / "cases" / f"{args.case}.toml")
    pad = flexible_bearing_from_case(case).pad
    md = pad.modal_pieces()
    s = 1j * np.r_[OMEGA, OMEGA[-1] * 1.01]
    beta = complex_moduli(pad.material, s)[0] / pad.material.shear_modulus / s
    Y = np.hstack([(md.r0 - b * md.r1) / (md.theta + b)[:, None] for b in beta])
    Y = np.hstack([Y.real, Y.imag])
    t0 = time.perf_counter()
    sv = np.linalg.svd(Y, compute_uv=False)
    print(f"{args.case}: n_pf = {Y.shape[0]}, {s.size} frequencies × {md.r0.shape[1]} film nodes "
          f"(SVD of {Y.shape[0]} × {Y.shape[1]} in {time.perf_counter() - t0:.1f} s)")
    for tol in TOLERANCES:
        rank = int((sv > tol * sv[0]).sum())
        print(f"  singular values above {tol:.0e} of the largest: {rank} of {Y.shape[0]} ({rank / Y.shape[0]:.0%})")


if __name__ == "__main__":
    main()
