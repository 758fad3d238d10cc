"""porolube — biomimetic poroviscoelastic thrust bearings.

A rigid, tilted slider runs over a flexible, porous, viscoelastic pad with a
hydrodynamic film between them.  porolube finds the steady state under load,
runs a creep test (a step in load), fits fractional Kelvin–Voigt chains to the
creep compliance and reports storage, loss and damping across frequency.

    import porolube
    case = porolube.reference_case("flexible_porous_k1e-15")
    result = porolube.run(case, analyses=("creep", "harmonic"))
    porolube.write_outputs(result, "run-out")

=====================  ====================================================
module                 its one job (where each equation lives)
=====================  ====================================================
``film``               modified Reynolds equation, closed forms (theory: "Film: modified Reynolds equation")
``pad``                pad meshes and finite-element pad models (theory: "Pad equations and boundary conditions")
``coupled``            solvers: steady, creep, K, B, K*(s), load histories (theory: "Steady state", "Creep test")
``rheology``           Mittag-Leffler, fractional chains, fits (theory: "Fractional Kelvin–Voigt models")
``analysis``           ``run()``, ``fit_creep()``: what a user asks for
``io``                 case files, creep CSV, names table, output folders
``report``             figures (matplotlib, imported lazily)
``errors``             the exceptions a user can see
``cli``                the ``porolube`` command line
=====================  ====================================================

The names below are imported on first use, so ``import porolube`` is cheap.

References
----------
P. A. Smyth and I. Green, ASME J. Tribology 140 (2018) 041703.
"""
from importlib import import_module

#: public name → the module that defines it
_EXPORTS = {
    "load_case": "porolube.io.case",
    "reference_case": "porolube.io.case",
    "Case": "porolube.io.case",
    "run": "porolube.analysis.run",
    "RunResult": "porolube.analysis.results",
    "StepFailure": "porolube.analysis.results",
    "HarmonicAnalysis": "porolube.analysis.harmonic",
    "write_outputs": "porolube.io.outputs",
    "fit_chain": "porolube.rheology.fitting",
    "ChainFit": "porolube.rheology.fitting",
    "Chain": "porolube.rheology.models",
    "FractionalKelvinVoigt": "porolube.rheology.models",
    "read_creep_csv": "porolube.io.creep_csv",
    "read_data_csv": "porolube.io.rheo_data",
    "fit_data": "porolube.analysis.fit_data",
    "CreepData": "porolube.io.creep_csv",
    "MODELS": "porolube.coupled.models",
    "BearingModel": "porolube.coupled.models",
    "SteadyResult": "porolube.coupled.records",
    "CreepResult": "porolube.coupled.records",
    "LoadCurve": "porolube.coupled.records",
    "LinearCoefficients": "porolube.coupled.linear",
    "PorolubeError": "porolube.errors",
    "UserInputError": "porolube.errors",
    "ConvergenceError": "porolube.errors",
    "NoSteadyStateError": "porolube.errors",
    "RunInterrupted": "porolube.errors",
}

__all__ = ["__version__", *_EXPORTS]


def _package_version() -> str:
    # looked up on first use: importlib.metadata scans the installed distributions, and the
    # ``porolube`` command imports this package before it can handle SIGINT (porolube.console)
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("porolube")
    except PackageNotFoundError:  # running from a source tree without install
        return "0.0.0+unknown"


def __getattr__(name: str):
    if name == "__version__":
        globals()["__version__"] = value = _package_version()
        return value
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'porolube' has no attribute {name!r}") from None
    value = getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS) | {"__version__"})
