"""Closed forms of the rigid, impermeable, fixed-tilt (plane inclined) slider.

The film is the linear wedge h(x) = h_o + m (1 − x/L) between a rigid pad and a
rigid slider of fixed tilt m, infinitely long, with P(0) = P(L) = 0.  With
h_i = h_o + m the inlet film:

    P(x)  = 6μUL (h_i − h)(h − h_o) / (m h² (h_i + h_o))
    W     = (6μUL²/m²) [ln(h_i/h_o) − 2m/(h_i + h_o)]
    K     = −dW/dh_o = 6μUL² m / (h_i h_o (h_i + h_o)²)
    B     = −∂W/∂ḣ_o = 12μ (J₂ − J₁²/J₀),   J_n = ∫₀ᴸ xⁿ/h³ dx
          = 2 L W / (m U)   (a squeeze ḣ_o acts like sliding at U' = −2Lḣ_o/m)
    q     = U h_i h_o / (h_i + h_o)
    F     = ∫₀ᴸ τ_xy(h) dx = (μUL/m) ln(h_i/h_o) + m W/(2L)

These are derived in ``docs/theory.md`` ("Rigid pads: closed forms") and are the
references the finite-volume film solver is verified against.

References
----------
docs/theory.md, "Film: modified Reynolds equation", "Closed-form checks"; O. Reynolds, Phil. Trans. R. Soc. 177 (1886); B. J. Hamrock,
Fundamentals of Fluid Film Lubrication (1994), ch. 8.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from porolube.errors import NoSteadyStateError, UserInputError


def _check_positive(**values: float) -> None:
    for name, value in values.items():
        if not (np.isfinite(value) and value > 0):
            raise UserInputError(f"{name} must be positive and finite, got {value!r}")


def wedge_load(h_o: float, tilt: float, length: float, viscosity: float, speed: float) -> float:
    """Load per unit depth W(h_o) carried by the plane inclined slider.

    Parameters
    ----------
    h_o : float — outlet film thickness (m)
    tilt : float — m = h_i − h_o, the fixed tilt (m)
    length : float — pad length L (m)
    viscosity : float — lubricant viscosity μ (Pa·s)
    speed : float — slider speed U (m/s)

    Returns
    -------
    float — W (N/m)

    References
    ----------
    docs/theory.md, "Closed-form checks".
    """
    h_i = h_o + tilt
    # log1p keeps the bracket accurate when the tilt is small against h_o
    bracket = np.log1p(tilt / h_o) - 2.0 * tilt / (h_i + h_o)
    return float(6.0 * viscosity * speed * length**2 / tilt**2 * bracket)


def wedge_stiffness(h_o: float, tilt: float, length: float, viscosity: float, speed: float) -> float:
    """Film stiffness K = −dW/dh_o of the plane inclined slider (N/m²: load per unit depth per m of h_o).

    Parameters are those of :func:`wedge_load`.  The unit of K is (N/m)/m = N/m²,
    the stiffness per unit depth of bearing.

    References
    ----------
    docs/theory.md, "Closed-form checks".
    """
    h_i = h_o + tilt
    return float(6.0 * viscosity * speed * length**2 * tilt / (h_i * h_o * (h_i + h_o) ** 2))


def _moments(h_o: float, tilt: float, length: float) -> tuple[float, float, float]:
    """J_n = ∫₀ᴸ xⁿ/h³ dx, n = 0, 1, 2, for h = h_o + m(1 − x/L) (units m^(n+1)/m³)."""
    h_i = h_o + tilt
    s = length / tilt
    inv2 = 0.5 * (1.0 / h_o**2 - 1.0 / h_i**2)
    inv1 = 1.0 / h_o - 1.0 / h_i
    log = np.log1p(tilt / h_o)
    j0 = s * inv2
    j1 = s**2 * (h_i * inv2 - inv1)
    j2 = s**3 * (h_i**2 * inv2 - 2.0 * h_i * inv1 + log)
    return j0, j1, j2


def wedge_squeeze_damping(h_o: float, tilt: float, length: float, viscosity: float) -> float:
    """Squeeze-film damping B = −∂W/∂ḣ_o of the linear-wedge film (N·s/m²).

    Parameters
    ----------
    h_o : float — outlet film thickness (m)
    tilt : float — fixed tilt m (m)
    length : float — pad length L (m)
    viscosity : float — lubricant viscosity μ (Pa·s)

    Returns
    -------
    float — B, the load per unit depth per unit approach speed (N/m per m/s)

    References
    ----------
    docs/theory.md, "Closed-form checks"; derivation in docs/theory.md.
    """
    j0, j1, j2 = _moments(h_o, tilt, length)
    return float(12.0 * viscosity * (j2 - j1**2 / j0))


def wedge_pressure(
    x: np.ndarray, h_o: float, tilt: float, length: float, viscosity: float, speed: float
) -> np.ndarray:
    """Film pressure P(x) of the plane inclined slider (Pa).

    Parameters
    ----------
    x : ndarray — positions along the pad, 0 ≤ x ≤ L (m)
    h_o, tilt, length, viscosity, speed — as in :func:`wedge_load`

    References
    ----------
    docs/theory.md, "Film: modified Reynolds equation".
    """
    x = np.asarray(x, dtype=float)
    h_i = h_o + tilt
    h = h_o + tilt * (1.0 - x / length)
    return 6.0 * viscosity * speed * length * (h_i - h) * (h - h_o) / (tilt * h**2 * (h_i + h_o))


def wedge_flow(h_o: float, tilt: float, speed: float) -> float:
    """Volume flow per unit depth q = U h_i h_o/(h_i + h_o) (m²/s)."""
    h_i = h_o + tilt
    return float(speed * h_i * h_o / (h_i + h_o))


def wedge_friction(h_o: float, tilt: float, length: float, viscosity: float, speed: float) -> float:
    """Shear force per unit depth on the slider, F = ∫ (μU/h + (h/2) dP/dx) dx (N/m).

    Positive F opposes the slider's motion.  It is the shear only: the horizontal
    component of the pressure on the tilted slider, (m/L)·W, is not included.

    References
    ----------
    Derivation in docs/theory.md ("Film: modified Reynolds equation", friction).
    """
    couette = viscosity * speed * length / tilt * np.log1p(tilt / h_o)
    return float(couette + tilt * wedge_load(h_o, tilt, length, viscosity, speed) / (2.0 * length))


def wedge_outlet_film(load: float, tilt: float, length: float, viscosity: float, speed: float) -> float:
    """Outlet film h_o (m) at which the plane inclined slider carries ``load`` (N/m).

    Parameters are those of :func:`fixed_tilt_slider`.

    References
    ----------
    docs/theory.md, "Closed-form checks".
    """
    _check_positive(load=load, tilt=tilt, length=length, viscosity=viscosity, speed=speed)

    # W(h_o) falls monotonically from +∞ (h_o → 0) to 0 (h_o → ∞); bracket in log h_o
    def excess(log_h: float) -> float:
        return np.log(wedge_load(np.exp(log_h), tilt, length, viscosity, speed) / load)

    for width in (12.0, 24.0, 36.0):
        lo, hi = np.log(tilt) - width, np.log(tilt) + width
        with np.errstate(all="ignore"):
            f_lo, f_hi = excess(lo), excess(hi)
        if np.isfinite(f_lo) and np.isfinite(f_hi) and f_lo > 0 > f_hi:
            break
    else:
        raise NoSteadyStateError(
            f"no steady state: the plane inclined slider carries W = {load:.4g} N/m at no outlet film between "
            f"{tilt * np.exp(-12.0):.3g} m and {tilt * np.exp(12.0):.3g} m (operation.load is outside what a "
            "thin film can carry)",
            diagnostics={"load_N_per_m": load},
        )
    return float(np.exp(brentq(excess, lo, hi, xtol=1e-15, rtol=1e-15, maxiter=500)))


_GAUSS_64 = np.polynomial.legendre.leggauss(64)


@dataclass(frozen=True)
class WedgeSolution:
    """The plane inclined slider at a given load.

    Attributes
    ----------
    load : float — W (N/m)
    h_o : float — outlet film thickness (m)
    h_i : float — inlet film thickness (m)
    stiffness : float — K = −dW/dh_o (N/m²)
    damping : float — B = −∂W/∂ḣ_o (N·s/m²)
    tau : float — B/K (s)
    flow : float — q (m²/s)
    friction : float — shear force on the slider (N/m)
    load_centre : float — x̄ = ∫xP dx / W (m)
    """

    load: float
    h_o: float
    h_i: float
    stiffness: float
    damping: float
    tau: float
    flow: float
    friction: float
    load_centre: float


def fixed_tilt_slider(load: float, tilt: float, length: float, viscosity: float, speed: float) -> WedgeSolution:
    """Solve W(h_o) = load for the plane inclined slider and return every closed form.

    Parameters
    ----------
    load : float — load per unit depth W (N/m), > 0
    tilt : float — fixed tilt m = h_i − h_o (m), > 0
    length : float — pad length L (m)
    viscosity : float — μ (Pa·s)
    speed : float — U (m/s), > 0 (a converging wedge)

    Returns
    -------
    WedgeSolution

    References
    ----------
    docs/theory.md, "Closed-form checks".
    """
    h_o = wedge_outlet_film(load, tilt, length, viscosity, speed)
    k = wedge_stiffness(h_o, tilt, length, viscosity, speed)
    b = wedge_squeeze_damping(h_o, tilt, length, viscosity)
    # load centre from ∫ x P dx by 64-point Gauss–Legendre (P is smooth and rational)
    xg, wg = _GAUSS_64
    xs = 0.5 * length * (xg + 1.0)
    ps = wedge_pressure(xs, h_o, tilt, length, viscosity, speed)
    w_num = 0.5 * length * np.sum(wg * ps)
    centre = float(0.5 * length * np.sum(wg * xs * ps) / w_num)
    return WedgeSolution(
        load=float(load),
        h_o=h_o,
        h_i=h_o + tilt,
        stiffness=k,
        damping=b,
        tau=b / k,
        flow=wedge_flow(h_o, tilt, speed),
        friction=wedge_friction(h_o, tilt, length, viscosity, speed),
        load_centre=centre,
    )
