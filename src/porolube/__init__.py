"""porolube — biomimetic poroviscoelastic thrust bearings.

A rigid, tilted slider runs over a flexible, porous, viscoelastic pad with a
hydrodynamic film between them.  porolube finds the steady state under load,
runs a creep test (a step in load), fits fractional Kelvin–Voigt chains to the
creep compliance and reports storage, loss and damping across frequency.

=====================  ====================================================
module                 its one job
=====================  ====================================================
``film``               modified Reynolds equation for the film (SPEC §4)
``pad``                pad meshes and finite-element pad models (SPEC §5)
``coupled``            steady, creep and linearised solvers (SPEC §6–§7)
``rheology``           Mittag-Leffler, fractional models, fitting, spectra
``io``                 case files, creep CSV, results, provenance
``report``             plots (matplotlib, imported lazily)
``errors``             the exceptions a user can see
``cli``                the ``porolube`` command line
=====================  ====================================================

References
----------
P. A. Smyth and I. Green, ASME J. Tribology 140 (2018) 041703.
"""
from importlib.metadata import PackageNotFoundError, version as _version

try:
    __version__ = _version("porolube")
except PackageNotFoundError:  # running from a source tree without install
    __version__ = "0.0.0+unknown"

__all__ = ["__version__"]
