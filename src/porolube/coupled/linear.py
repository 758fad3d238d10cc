"""Linearised film coefficients of a rigid-pad bearing at its steady state (docs/theory.md, "Closed-form checks").

Perturb the steady state by a slider displacement δh_o and a slider speed δḣ_o.
The film's mass balances, linearised with the exact Jacobian, give

    A δP = −(∂R/∂h_o) δh_o − (∂R/∂ḣ_o) δḣ_o,    δW = vᵀ δP,

with A = ∂R/∂P (film plus the porous pad's Dirichlet-to-Neumann matrix) and
v the load weights.  Hence the stiffness K = −∂W/∂h_o = vᵀA⁻¹(∂R/∂h_o) at zero
slider speed and the squeeze damping B = −∂W/∂ḣ_o = vᵀA⁻¹(∂R/∂ḣ_o).  A rigid pad
has no memory, so the bearing is exactly a spring K in parallel with a dashpot B
for small motions: a Kelvin–Voigt element with τ = B/K.

A flexible pad has memory, so one K and one B do not describe it; its
:func:`flexible_linear_coefficients` are the relaxed static stiffness along the steady
branch and the squeeze damping of the film on the deformed pad held still (the full
frequency response is :mod:`porolube.coupled.harmonic`).

References
----------
docs/theory.md, "Steady state", "Closed-form checks".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from porolube.coupled.bearing import bearing_scales
from porolube.coupled.flexible import FlexibleBearing, coupled_system
from porolube.coupled.records import SteadyResult
from porolube.coupled.rigid import RigidBearing, rigid_system
from porolube.film.reynolds import film_jacobian


@dataclass(frozen=True)
class LinearCoefficients:
    """Small-motion coefficients of the film about a steady state.

    Attributes
    ----------
    stiffness : float — K = −∂W/∂h_o (N/m per m of depth: N/m²)
    damping : float — B = −∂W/∂ḣ_o (N·s/m²)
    tau : float — B/K (s)
    """

    stiffness: float
    damping: float

    @property
    def tau(self) -> float:
        return self.damping / self.stiffness

    def to_dict(self) -> dict:
        """Keys with units, for result.json (per unit bearing depth)."""
        return {
            "stiffness_N_per_m2": self.stiffness,
            "damping_Ns_per_m2": self.damping,
            "tau_s": self.tau,
        }


def linear_coefficients(bearing: RigidBearing, steady: SteadyResult) -> LinearCoefficients:
    """Stiffness and squeeze damping of the film by linearising the exact Jacobian.

    Parameters
    ----------
    bearing : RigidBearing
    steady : SteadyResult — from :func:`porolube.coupled.steady.solve_steady`

    Returns
    -------
    LinearCoefficients

    References
    ----------
    docs/theory.md, "Closed-form checks".
    """
    scales = bearing_scales(bearing, steady.load, steady.h_o)
    s = rigid_system(
        bearing, steady.P[1:-1], steady.h_o, 0.0,
        pressure_scale=scales.pressure, flux_scale=scales.flux,
    )
    rhs = np.column_stack([s.dR_dh_o, s.dR_dhdot_o])
    if sp.issparse(s.dR_dP):
        sol = spla.splu(sp.csc_matrix(s.dR_dP)).solve(rhs)
    else:
        sol = np.linalg.solve(s.dR_dP, rhs)
    k, b = s.load_weights @ sol
    return LinearCoefficients(stiffness=float(k), damping=float(b))


def flexible_linear_coefficients(bearing: FlexibleBearing, steady) -> LinearCoefficients:
    """K = −dW/dh_o of the relaxed pad (exact Jacobian) and B of the film on the frozen pad.

    For a flexible pad ``stiffness`` is the relaxed static stiffness along the steady
    branch (N/m²) and ``damping`` the squeeze damping of the film on the deformed pad
    held still (N·s/m²).

    Parameters
    ----------
    bearing : FlexibleBearing
    steady : FlexibleSteadyResult — from :func:`porolube.coupled.flexible_steady.solve_flexible_steady`

    References
    ----------
    docs/theory.md, "Steady state", "Closed-form checks" (the rigid analogue).
    """
    op = bearing.pad.steady_operator()
    sc = bearing_scales(bearing, steady.load, steady.h_o)
    s = coupled_system(bearing, op, steady.P[1:-1], steady.h_o, steady.load, sc)
    n = s.J.shape[0] - 1
    # [J_PP, J_Ph] δz = 0 with δh_o fixed: δP = −J_PP⁻¹ J_Ph δh; δW = vᵀ δP
    v = bearing.grid.volume[1:-1]
    dP = -np.linalg.solve(s.J[:n, :n], s.J[:n, n]) * sc.pressure / sc.height
    stiffness = -float(v @ dP)
    jac = film_jacobian(steady.P, steady.h, bearing.grid, bearing.film)
    rhs = bearing.grid.volume[1:-1]  # ∂R/∂ḣ_o with the pad frozen
    film_dP = jac.dP.toarray()
    damping = float(v @ np.linalg.solve(film_dP, rhs))
    return LinearCoefficients(stiffness=stiffness, damping=damping)
