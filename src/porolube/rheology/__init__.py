"""Rheology: Mittag-Leffler, fractional models, fitting and spectra (docs/theory.md, "Fractional Kelvin–Voigt models").

=====================  ====================================================
module                 its one job
=====================  ====================================================
``mittag_leffler``     E_{α,β}(z): series branches on the negative axis, Garrappa between
``models``             fractional Kelvin–Voigt element; chain with series spring, dashpot
``views``              G(t), J(t) and their integrals from G*(s): closed forms or Talbot
``springpots``         spring-pot networks: the Maxwell, Kelvin–Voigt, Zener families
``spectrum``           model-free NNLS retardation spectrum; K', K'', B tables
``laplace``            inverse Laplace transform (fixed Talbot contour)
``poles``              poles/zeros: AAA of sampled impedances; fitted chains
``parameters``         lmfit-style bounded, fixable fit parameters
``sampling``           log-time weights; thinning of long curves into log-time cells
``objectives``         what a residual is measured against: scaled, relative, sigma
``problem``            one fit's model, residual and Jacobians (full and projected)
``search``             bounds, seeds, the raced multi-start, polish, covariance
``selection``          candidates (N × form), criteria and the choice by BIC
``monotone``           a noise-aware test that a creep curve does not fall
``fitting``            fit_model / fit_chain and the ModelFit record
``fit_units``          the data's compliance unit → the fitted parameters' units
``outliers``           isolated outliers of a sampled curve, from the data alone
``observations``       what a test measures: creep, relaxation, oscillation, histories
``candidates``         the models a material fit tries, their bounds and starts
``material_fit``       fit_material: families and chains to any data, by BIC
``material_result``    the MaterialFit record and its report
``examples``           the bundled example creep curve, from a stated chain
``material_examples``  bundled relaxation, oscillation, history and ramp examples
=====================  ====================================================
"""
from porolube.rheology.mittag_leffler import mittag_leffler
from porolube.rheology.models import Chain, FractionalKelvinVoigt, KelvinVoigt
from porolube.rheology.fitting import ChainFit, Criterion, ModelFit, fit_chain, fit_model
from porolube.rheology.parameters import Parameter, Parameters, chain_params, model_params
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
from porolube.rheology.springpots import FAMILIES, Network, Springpot, build

__all__ += ["FAMILIES", "Network", "Springpot", "build"]
__all__ += ["fit_chain", "fit_model", "chain_params", "model_params", "ChainFit", "ModelFit", "Criterion",
            "Parameter", "Parameters"]
