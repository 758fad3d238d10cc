"""Rheology: Mittag-Leffler, fractional Kelvin–Voigt chains, fitting and spectra (SPEC §8).

=====================  ====================================================
module                 its one job
=====================  ====================================================
``mittag_leffler``     E_{α,β}(z) on pymittagleffler (Garrappa's algorithm)
``models``             fractional Kelvin–Voigt element and series chain
``spectrum``           model-free NNLS retardation spectrum; K', K'', B tables
``laplace``            inverse Laplace transform (fixed Talbot contour)
``poles``              poles/zeros: AAA of sampled impedances; fitted chains
``parameters``         lmfit-style bounded, fixable fit parameters
``fitting``            bounded least-squares chain fits; N chosen by BIC
``examples``           the bundled example creep curve, from a stated chain
=====================  ====================================================
"""
from porolube.rheology.mittag_leffler import mittag_leffler
from porolube.rheology.models import Chain, FractionalKelvinVoigt, KelvinVoigt
from porolube.rheology.fitting import ChainFit, Criterion, fit_chain
from porolube.rheology.parameters import Parameter, Parameters, chain_params
from porolube.rheology.spectrum import (
    RetardationSpectrum,
    Spectra,
    default_omega,
    model_free_impedance,
    retardation_spectrum,
    spectra,
)

__all__ = ["mittag_leffler", "FractionalKelvinVoigt", "KelvinVoigt", "Chain"]
__all__ += [
    "RetardationSpectrum",
    "Spectra",
    "default_omega",
    "model_free_impedance",
    "retardation_spectrum",
    "spectra",
]
__all__ += ["fit_chain", "chain_params", "ChainFit", "Criterion", "Parameter", "Parameters"]
