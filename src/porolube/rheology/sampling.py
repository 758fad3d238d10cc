"""Sample weights and log-time thinning of long creep curves.

:func:`log_time_weights` makes every decade of time count equally in a fit.
:func:`thin` merges the samples of a long curve into at most ``n_max`` cells
equally spaced in ln t, so that work stays bounded: a weighted
least-squares problem Σ_i q_i² (m(t_i) − C_i)² becomes Σ_b Q_b (m(t_b) − C̄_b)²
with Q_b = Σ_{i∈b} q_i², C̄_b = Σ q_i² C_i / Q_b and ln t_b = Σ q_i² ln t_i / Q_b.
The two differ by Σ_i q_i² (C_i − C̄_b)², which does not depend on the model,
plus the model's variation inside a cell (second order in the cell width).

References
----------
docs/theory.md, "Objectives" and "Bounded work".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike


def log_time_weights(t: ArrayLike) -> np.ndarray:
    """Weights w_i (-) ∝ the cell of ln t each sample at ``t`` (s, increasing) represents.

    A sample owns the log-time cell between the midpoints to its neighbours; an
    end sample a cell as wide as its one gap, so log-spaced samples get equal
    weights.  t = 0 gets 0.  Σ w_i = the number of samples with t > 0.

    References
    ----------
    docs/theory.md, "Objectives".
    """
    t = np.asarray(t, dtype=float)
    w = np.zeros_like(t)
    positive = t > 0
    u = np.log(t[positive])
    if u.size < 2:
        w[positive] = 1.0
        return w
    gaps = np.diff(u)
    cell = np.concatenate([[gaps[0]], 0.5 * (gaps[:-1] + gaps[1:]), [gaps[-1]]])
    w[positive] = cell * (u.size / cell.sum())
    return w


@dataclass(frozen=True, eq=False)
class Thinned:
    """Samples merged into log-time cells.

    Attributes
    ----------
    t : ndarray — cell times (s), > 0, increasing
    C : ndarray — q²-weighted mean compliance of each cell (m/N)
    q : ndarray — √(Σ q_i²) of each cell (the residual factor's unit)
    counts : ndarray — samples merged into each cell
    n_samples : int — samples before thinning
    """

    t: np.ndarray
    C: np.ndarray
    q: np.ndarray
    counts: np.ndarray
    n_samples: int

    @property
    def thinned(self) -> bool:
        return bool(self.t.size < self.n_samples)


def thin(t: ArrayLike, C: ArrayLike, q: ArrayLike, n_max: int) -> Thinned:
    """Merge samples with t > 0 into at most ``n_max`` cells equally spaced in ln t.

    Parameters
    ----------
    t : array_like — sample times (s), > 0, increasing
    C : array_like — compliance (m/N)
    q : array_like — residual factors q_i ≥ 0 (r_i = q_i (m_i − C_i))
    n_max : int — most cells; curves with no more samples are returned as they are

    Returns
    -------
    Thinned — cells with at least one sample of positive q.
    """
    t, C, q = (np.asarray(a, dtype=float) for a in (t, C, q))
    if t.size <= n_max:
        return Thinned(t, C, q, np.ones(t.size, dtype=int), int(t.size))
    u = np.log(t)
    edges = np.linspace(u[0], u[-1], int(n_max) + 1)
    cell = np.clip(np.searchsorted(edges, u, side="right") - 1, 0, int(n_max) - 1)
    q2 = q * q
    Q = np.bincount(cell, q2, minlength=n_max)
    counts = np.bincount(cell, minlength=n_max)
    keep = Q > 0
    with np.errstate(invalid="ignore", divide="ignore"):
        C_mean = np.bincount(cell, q2 * C, minlength=n_max) / Q
        u_mean = np.bincount(cell, q2 * u, minlength=n_max) / Q
    return Thinned(np.exp(u_mean[keep]), C_mean[keep], np.sqrt(Q[keep]), counts[keep], int(t.size))
