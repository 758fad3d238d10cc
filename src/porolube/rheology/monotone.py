"""Is a sampled creep curve monotone, given the noise it shows?

Every model the fitter knows only rises, so a curve that falls back by more than
its noise (the dry pad's creep overshoots by tens of %) cannot be represented
and its fit is refused.  A noisy plateau must not count as a fall:

1. smooth: a running median over w samples (w = 5 … 51, about n/50), the window
   shortened at the ends (curves of more than ``MAX_SAMPLES`` are first taken at a
   stride);
2. noise: the local standard deviation of a sample, from second differences
   e_i = (C_{i+1} − 2C_i + C_{i−1})/√6 (var e = σ² for white noise), as a running
   median absolute value × 1.4826 over 8w samples (held constant past the ends);
3. the fall at sample i is max_{j≤i} s_j − s_i; it is significant when it
   exceeds max(``MIN_DROP`` · max C, ``KAPPA`` · 1.2533 σ_i/√w_i), w_i the samples
   in the window at i, the second
   term being ``KAPPA`` standard deviations of a running median (extremes of
   the running maximum and of a later minimum both count; docs/theory.md,
   "Checks: when the model cannot represent the data").

References
----------
docs/theory.md, "Checks: when the model cannot represent the data"; docs/validation.md, "Noisy plateaus".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: A fall below this fraction of max C is never significant (simulated, noise-free curves).
MIN_DROP = 0.01
#: A fall must exceed this many standard deviations of the smoothed curve.
KAPPA = 12.0
#: Longer curves are tested at a stride that leaves about this many samples.
MAX_SAMPLES = 20_000


@dataclass(frozen=True)
class Monotonicity:
    """The largest fall of a creep curve below its earlier maximum.

    Attributes
    ----------
    monotone : bool — no significant fall
    drop : float — the largest fall, a fraction of max C (-)
    time_s : float — where it is largest (s)
    threshold : float — the fall the noise allows there, a fraction of max C (-)
    noise : float — the local noise σ there, a fraction of max C (-)
    window : int — samples in the running median
    """

    monotone: bool
    drop: float
    time_s: float
    threshold: float
    noise: float
    window: int

    def to_dict(self) -> dict:
        return {"monotone": self.monotone, "largest_drop_fraction_of_max": self.drop,
                "at_time_s": self.time_s, "allowed_drop_fraction_of_max": self.threshold,
                "noise_fraction_of_max": self.noise, "window_samples": self.window}


def monotonicity(t: np.ndarray, C: np.ndarray) -> Monotonicity:
    """Test a creep curve (times ``t`` in s, increasing; compliance ``C``) for a significant fall."""
    t, C = np.asarray(t, dtype=float), np.asarray(C, dtype=float)
    n = C.size
    scale = float(np.max(np.abs(C))) or 1.0
    w = int(np.clip(2 * (n // 100) + 5, 5, 51))
    if n < 3:
        return Monotonicity(True, 0.0, float(t[0]) if n else 0.0, MIN_DROP, 0.0, w)
    if n > MAX_SAMPLES:
        stride = -(-n // MAX_SAMPLES)
        t, C, n = t[::stride], C[::stride], C[::stride].size
        w = int(np.clip(2 * (n // 100) + 5, 5, 51))
    half = w // 2
    padded = np.concatenate([np.full(half, np.nan), C, np.full(half, np.nan)])
    windows = np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1)
    smooth = np.nanmedian(windows, axis=1)
    counts = np.count_nonzero(~np.isnan(windows), axis=1)
    e = np.abs(C[2:] - 2.0 * C[1:-1] + C[:-2]) / np.sqrt(6.0)  # at samples 1 … n−2
    wn = max(1, min(8 * w + 1, e.size - (1 - e.size % 2)))
    local = 1.4826 * np.median(np.lib.stride_tricks.sliding_window_view(e, wn), axis=1)  # at 1 + wn//2 …
    sigma = np.interp(np.arange(n), np.arange(local.size) + 1 + wn // 2, local)
    fall = np.maximum.accumulate(smooth) - smooth
    allowed = np.maximum(MIN_DROP * scale, KAPPA * 1.2533 * sigma / np.sqrt(counts))
    excess = fall - allowed
    i = int(np.argmax(excess)) if np.any(excess > 0) else int(np.argmax(fall))
    return Monotonicity(bool(np.all(excess <= 0)), float(fall[i] / scale), float(t[i]),
                        float(allowed[i] / scale), float(sigma[i] / scale), w)
