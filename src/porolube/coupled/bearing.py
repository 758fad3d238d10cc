"""What every bearing shares: the slider over the film grid, and the Newton scales (docs/theory.md, "Geometry and film thickness").

A rigid slider of fixed tilt m runs over the pad; its gap above the undeformed pad
surface is h_s(x) = h_o + m(1 − x/L) (docs/theory.md, "Geometry and film thickness").  :class:`SliderBearing` holds the film
grid, the film's properties and that geometry; the rigid-pad and flexible-pad bearings
extend it with their pads.  :class:`Scales` makes the load-controlled Newton systems of
both kinds O(1).

References
----------
docs/theory.md, "Geometry and film thickness", "Film: modified Reynolds equation", "Steady state".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from porolube.errors import UserInputError
from porolube.film.reynolds import FilmGrid, FilmProperties, film_thickness

#: Film cavitation models (docs/theory.md, "Film: modified Reynolds equation"): none (the study's), or Swift–Stieber P ≥ 0.
CAVITATION_MODELS = ("none", "swift_stieber")


@dataclass(frozen=True, eq=False)
class SliderBearing:
    """A rigid slider of fixed tilt over a pad, discretised on the film nodes.

    Attributes
    ----------
    grid : FilmGrid — film nodes (the pad mesh's top vertices)
    film : FilmProperties — μ (Pa·s), U (m/s), slip length φ (m)
    tilt : float — m = h_i − h_i/a (m)
    length : float — L (m)
    cavitation : str — "none" or "swift_stieber" (P ≥ 0 by complementarity)
    """

    grid: FilmGrid
    film: FilmProperties
    tilt: float
    length: float
    cavitation: str = "none"

    def __post_init__(self) -> None:
        if self.cavitation not in CAVITATION_MODELS:
            raise UserInputError(f"numerics.cavitation must be one of {CAVITATION_MODELS}, got {self.cavitation!r}")
        if not (self.tilt > 0 and self.length > 0):
            raise UserInputError("geometry: the tilt and the length must be positive (m)")

    def slider_gap(self, h_o: float) -> np.ndarray:
        """h_s = h_o + m(1 − x/L) at the film nodes (m); the film itself on a rigid pad."""
        return film_thickness(self.grid.x, h_o, self.tilt, self.length)

    def full_pressure(self, P_interior: np.ndarray) -> np.ndarray:
        """Nodal pressure with the two ambient end nodes added (Pa)."""
        P = np.zeros(self.grid.n_nodes)
        P[1:-1] = P_interior
        return P


@dataclass(frozen=True)
class Scales:
    """Scales that make the Newton unknowns and equations O(1).

    Attributes
    ----------
    pressure : float — W/L (Pa)
    height : float — h_o guess (m)
    flux : float — U·h_o guess (m²/s)
    load : float — W (N/m)
    """

    pressure: float
    height: float
    flux: float
    load: float


def bearing_scales(bearing: SliderBearing, load: float, h_guess: float) -> Scales:
    """Unknown and equation scales for a bearing at ``load`` (N/m) near ``h_guess`` (m)."""
    return Scales(
        pressure=load / bearing.length,
        height=h_guess,
        flux=abs(bearing.film.speed) * h_guess,
        load=load,
    )
