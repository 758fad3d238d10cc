"""Isolated outliers of a sampled curve, found from the data alone (no model).

A glitch (one sample at 1e-10 where its neighbours are 3e-8) pulls any least-squares fit
towards it, and the model-free spectrum with it, so neither residual can reveal it.
Each sample is instead compared with what its neighbours predict:

1. the curve in the coordinates where it is smooth: ln y against ln x when every y > 0
   (a power law is a line), else y / max |y| against ln x;
2. for sample i, a line through its ``NEIGHBOURS`` nearest samples (i excluded; one-sided
   at the ends) by Theil–Sen (the median of the pairwise slopes: one bad neighbour
   of six does not move it), evaluated at x_i; trusted only where x_i lies no further
   from its nearest neighbour than the neighbours span (no long extrapolation);
3. the deviations d_i of every sample from its prediction; their noise σ = 1.4826 ×
   median |d| (the median absolute deviation);
4. sample i is an outlier when |d_i| > ``SIGMAS`` σ and |d_i| > ``MIN_DEVIATION`` (20 % in
   ln y, or a fifth of max |y|: noise-free curves, whose σ is round-off, flag nothing
   smooth), and no neighbour within two samples is one too (a run of them is a feature of
   the curve, not a glitch); at most ``MAX_SHARE`` of the samples, else none are named.

References
----------
P. K. Sen, J. Am. Stat. Assoc. 63 (1968) 1379 (the median of pairwise slopes);
docs/fitting.md, "Outliers and robust losses".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Samples on each side (six in all) whose line predicts a sample.
NEIGHBOURS = 6
#: A deviation must exceed this many of the curve's noise σ …
SIGMAS = 8.0
#: … and this much (in ln y, or as a fraction of max |y|).
MIN_DEVIATION = 0.2
#: If more than this share of the samples would be flagged, the curve is rough, not glitched.
MAX_SHARE = 0.02
#: Longer curves are searched at a stride that leaves about this many samples.
MAX_SAMPLES = 20_000


@dataclass(frozen=True)
class Outlier:
    """One isolated outlier.

    Attributes
    ----------
    index : int — its position in the samples given
    x : float — its abscissa (time in s, or ω in rad/s)
    value : float — its value (the data's unit)
    expected : float — what its neighbours predict there (the data's unit)
    sigmas : float — its deviation in units of the curve's noise
    """

    index: int
    x: float
    value: float
    expected: float
    sigmas: float

    def describe(self, x_name: str = "t", x_unit: str = "s", what: str = "C", unit: str = "") -> str:
        """One phrase: ``"t = 3.16e3 s: C = 1e-10 m/N where its neighbours give 3.05e-08"``."""
        u = f" {unit}" if unit else ""
        return (f"{x_name} = {self.x:.4g} {x_unit}: {what} = {self.value:.4g}{u} where its neighbours give "
                f"{self.expected:.4g}{u}")


def _predictions(u: np.ndarray, v: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Theil–Sen prediction of v_i from the k samples nearest to i in index (i excluded), and
    whether it is trusted: x_i no further from its nearest neighbour than the neighbours span."""
    n = u.size
    offsets = np.concatenate([np.arange(-k // 2, 0), np.arange(1, k // 2 + 1)])
    start = np.clip(np.arange(n) + offsets[0], 0, n - 1 - k)  # window of k+1 samples holding i
    window = start[:, None] + np.arange(k + 1)[None, :]
    keep = window != np.arange(n)[:, None]
    idx = window[keep].reshape(n, k)
    uu, vv = u[idx], v[idx]
    a, b = np.triu_indices(k, 1)
    du = uu[:, b] - uu[:, a]
    with np.errstate(invalid="ignore", divide="ignore"):
        slopes = np.where(du != 0, (vv[:, b] - vv[:, a]) / du, np.nan)
    slope = np.nanmedian(np.where(np.all(np.isnan(slopes), axis=1, keepdims=True), 0.0, slopes), axis=1)
    intercept = np.median(vv - slope[:, None] * uu, axis=1)
    span = uu.max(axis=1) - uu.min(axis=1)
    reach = np.min(np.abs(uu - u[:, None]), axis=1)
    return intercept + slope * u, reach <= span


def find_outliers(x: np.ndarray, y: np.ndarray) -> tuple[Outlier, ...]:
    """Isolated outliers of y(x) (module docstring); ``x`` > 0 increasing (repeats allowed).

    Parameters
    ----------
    x : ndarray — abscissae (s or rad/s), > 0, non-decreasing
    y : ndarray — values (any unit), finite

    Returns
    -------
    tuple of Outlier — in order of x; empty for curves of fewer than 2·NEIGHBOURS samples.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    n = y.size
    if n < 2 * NEIGHBOURS or not np.all(x > 0):
        return ()
    stride = max(1, -(-n // MAX_SAMPLES))
    index = np.arange(0, n, stride)
    u, w = np.log(x[index]), y[index]
    positive = bool(np.all(w > 0))
    top = float(np.max(np.abs(w)))
    if top == 0.0:
        return ()
    v = np.log(w) if positive else w / top
    predicted, trusted = _predictions(u, v, NEIGHBOURS)
    d = v - predicted
    sigma = 1.4826 * float(np.median(np.abs(d[trusted]))) if np.any(trusted) else 0.0
    flagged = np.flatnonzero((np.abs(d) > SIGMAS * sigma) & (np.abs(d) > MIN_DEVIATION) & trusted)
    isolated = [i for i in flagged if not np.any((np.abs(flagged - i) <= 2) & (flagged != i))]
    if not isolated or len(isolated) > max(1, MAX_SHARE * index.size):
        return ()
    out = []
    for i in isolated:
        expected = v[i] - d[i]
        out.append(Outlier(int(index[i]), float(x[index[i]]), float(w[i]),
                           float(np.exp(expected) if positive else expected * top),
                           float(abs(d[i]) / sigma) if sigma > 0 else float("inf")))
    return tuple(out)
