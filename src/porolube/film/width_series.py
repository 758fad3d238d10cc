"""An independent reference for the finite-width rigid slider: a sine series across the width (docs/validation.md, "Finite-width rigid slider").

For a film thickness that depends on x only (a rigid, impermeable pad under a rigid
slider of fixed tilt, no slip), the 2-D Reynolds equation

    ∂/∂x(h³ ∂P/∂x) + ∂/∂z(h³ ∂P/∂z) = 6μU h′(x) + 12μ ḣ,   P = 0 on all four edges,

separates exactly in z ∈ [0, B]: with 1 = Σ_{n odd} (4/nπ) sin(nπz/B),

    P = Σ_{n odd} p_n(x) sin(λ_n z),   λ_n = nπ/B,
    (h³ p_n′)′ − λ_n² h³ p_n = (4/nπ)(6μU h′ + 12μ ḣ),   p_n(0) = p_n(L) = 0,

and the load is W = Σ_{n odd} (2B/nπ) ∫ p_n dx.  Each ODE is solved here by
conservative second-order finite differences on a fine uniform grid (h³ at the cell
midpoints, the load by the trapezoidal rule), with a Richardson extrapolation over two
grids.  Nothing here shares code with the finite-element film
(:mod:`porolube.film.reynolds2d`): it is the check the tests hold that one to.

References
----------
docs/validation.md, "Finite-width rigid slider"; the separation of variables for the
finite slider is the classical one (e.g. Hamrock, Schmid and Jacobson, *Fundamentals of
Fluid Film Lubrication*, 2nd ed., 2004, ch. 10 on finite-width slider bearings).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
from scipy.optimize import brentq

__all__ = ["SeriesSlider", "series_load", "series_slider"]


def _modal_loads(h_o: float, tilt: float, length: float, width: float, viscosity: float, speed: float,
                 hdot: float, n_cells: int, n_terms: int) -> float:
    """W (N) of the finite slider at (h_o, ḣ_o) from ``n_terms`` odd sine terms on ``n_cells`` cells."""
    x = np.linspace(0.0, length, n_cells + 1)
    dx = length / n_cells
    xm = 0.5 * (x[:-1] + x[1:])
    hm3 = (h_o + tilt * (1.0 - xm / length)) ** 3
    hn3 = (h_o + tilt * (1.0 - x / length)) ** 3
    dh = -tilt / length
    # interior rows 1 … n−1: (c_{i+½}(p_{i+1} − p_i) − c_{i−½}(p_i − p_{i−1}))/dx² − λ² h_i³ p_i = f
    upper = hm3[1:-1] / dx**2
    lower = hm3[1:-1] / dx**2
    base_diag = -(hm3[:-1] + hm3[1:]) / dx**2
    weights = np.full(n_cells - 1, dx)  # trapezoidal rule; the ends carry P = 0
    total = 0.0
    for n in range(1, 2 * n_terms, 2):
        lam = n * np.pi / width
        coeff = 4.0 / (n * np.pi)
        rhs = np.full(n_cells - 1, coeff * (6.0 * viscosity * speed * dh + 12.0 * viscosity * hdot))
        diag = base_diag - lam**2 * hn3[1:-1]
        ab = np.zeros((3, n_cells - 1))
        ab[0, 1:] = upper
        ab[1] = diag
        ab[2, :-1] = lower
        p = la.solve_banded((1, 1), ab, rhs)
        total += (2.0 * width / (n * np.pi)) * float(weights @ p)
    return total


def series_load(h_o: float, tilt: float, length: float, width: float, viscosity: float, speed: float,
                hdot: float = 0.0, *, n_cells: int = 4000, n_terms: int = 200) -> float:
    """Load W (N) the finite rigid slider carries at outlet film ``h_o`` (m) and slider speed ``hdot`` (m/s).

    Richardson-extrapolated over ``n_cells`` and ``n_cells/2`` (the scheme is second order).
    """
    fine = _modal_loads(h_o, tilt, length, width, viscosity, speed, hdot, n_cells, n_terms)
    coarse = _modal_loads(h_o, tilt, length, width, viscosity, speed, hdot, n_cells // 2, n_terms)
    return (4.0 * fine - coarse) / 3.0


@dataclass(frozen=True)
class SeriesSlider:
    """The finite rigid slider at a given load, from the sine series.

    Attributes
    ----------
    load : float — W (N)
    h_o : float — outlet film (m)
    stiffness : float — K = −dW/dh_o (N/m), central difference in h_o
    damping : float — B = −∂W/∂ḣ_o (N·s/m), exact (W is linear in ḣ_o)
    """

    load: float
    h_o: float
    stiffness: float
    damping: float


def series_slider(load: float, tilt: float, length: float, width: float, viscosity: float, speed: float,
                  *, n_cells: int = 4000, n_terms: int = 200) -> SeriesSlider:
    """h_o, K and B of the finite rigid slider carrying ``load`` (N), by the sine series.

    Parameters
    ----------
    load : float — W (N)
    tilt, length, width : float — m, L, B (m)
    viscosity : float — μ (Pa·s)
    speed : float — U (m/s)
    n_cells, n_terms : int — finite-difference cells along x, odd sine terms across z
    """
    kw = dict(n_cells=n_cells, n_terms=n_terms)

    def excess(log_h: float) -> float:
        return np.log(series_load(np.exp(log_h), tilt, length, width, viscosity, speed, **kw) / load)

    lo, hi = np.log(tilt) - 10.0, np.log(tilt) + 6.0
    h_o = float(np.exp(brentq(excess, lo, hi, xtol=1e-13, rtol=1e-13)))
    step = 1e-4 * h_o
    w_plus = series_load(h_o + step, tilt, length, width, viscosity, speed, **kw)
    w_minus = series_load(h_o - step, tilt, length, width, viscosity, speed, **kw)
    # W is linear in ḣ_o: the squeeze part alone (U = 0) at unit ḣ_o is −B
    w_squeeze = series_load(h_o, tilt, length, width, viscosity, 0.0, hdot=1.0, **kw)
    return SeriesSlider(load=load, h_o=h_o, stiffness=-(w_plus - w_minus) / (2.0 * step), damping=-w_squeeze)
