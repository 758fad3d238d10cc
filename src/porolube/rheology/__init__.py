"""Rheology: Mittag-Leffler, fractional Kelvin–Voigt chains, fitting and spectra (SPEC §8).

=====================  ====================================================
module                 its one job
=====================  ====================================================
``mittag_leffler``     E_{α,β}(z) on pymittagleffler (Garrappa's algorithm)
``models``             fractional Kelvin–Voigt element and series chain
=====================  ====================================================
"""
from porolube.rheology.mittag_leffler import mittag_leffler
from porolube.rheology.models import Chain, FractionalKelvinVoigt, KelvinVoigt

__all__ = ["mittag_leffler", "FractionalKelvinVoigt", "KelvinVoigt", "Chain"]
