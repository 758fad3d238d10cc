"""The Mittag-Leffler function E_{α,β}(z), on the maintained ``pymittagleffler``.

``pymittagleffler`` implements Garrappa's algorithm (SIAM J. Numer. Anal. 53
(2015) 1350, doi:10.1137/140971191): an optimal-parameter trapezoidal rule for the
inverse Laplace transform of s^(α−β)/(s^α − z).  This module adds the porolube
conventions: real arguments give real values, arrays of any shape are accepted,
and the arguments are checked.
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from pymittagleffler import mittag_leffler as _garrappa


def mittag_leffler(z: ArrayLike, alpha: float, beta: float = 1.0) -> np.ndarray:
    """Two-parameter Mittag-Leffler function E_{α,β}(z) = Σ_k z^k / Γ(αk + β).

    Parameters
    ----------
    z : array_like — real or complex argument (dimensionless)
    alpha : float — order α > 0
    beta : float — second parameter β (default 1)

    Returns
    -------
    ndarray — E_{α,β}(z), the shape of ``z``; real (float64) if ``z`` is real,
    complex otherwise.

    References
    ----------
    SPEC §8; R. Garrappa, SIAM J. Numer. Anal. 53 (2015) 1350.
    """
    if not np.isfinite(alpha) or alpha <= 0:
        raise ValueError(f"alpha must be a positive finite number, got {alpha!r}")
    if not np.isfinite(beta):
        raise ValueError(f"beta must be finite, got {beta!r}")
    z_arr = np.asarray(z)
    is_real = not np.iscomplexobj(z_arr)
    flat = np.ascontiguousarray(z_arr, dtype=np.complex128).ravel()
    if flat.size == 0:
        return np.zeros(z_arr.shape, dtype=np.float64 if is_real else np.complex128)
    values = np.asarray(_garrappa(flat, float(alpha), float(beta)), dtype=np.complex128)
    values = values.reshape(z_arr.shape)
    return values.real.copy() if is_real else values
