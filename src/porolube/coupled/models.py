"""One interface over every kind of bearing: the :class:`BearingModel` protocol and its registry.

A bearing model is built from a case and answers the questions every analysis asks
of a bearing, whatever its pad: the steady state under load, the linear stiffness and
damping, the creep test, the linearisation for K*(s) and its modes, and the companion
results it owns.  SciPy's ``solve_ivp`` is the pattern: the registry :data:`MODELS`
maps ``pad.kind`` to a class, :class:`_BearingModelBase` does the bookkeeping (the case,
the numerics) and each kind writes only what differs.

=========================  ================================================
method                     returns
=========================  ================================================
``from_case(case)``        the model, with its discretised bearing
``steady()``               SteadyResult at the case's load (docs/theory.md, "Steady state")
``linear(steady)``         LinearCoefficients K, B (docs/theory.md, "Closed-form checks")
``creep(steady)``          CreepResult after the step W → W + ΔW (docs/theory.md, "Creep test")
``linearise(steady)``      a linear system with ``impedance(s)`` = K*(s)
``modes(system, poles)``   the load-controlled modes (1/s)
``companions(steady)``     the results a kind owns besides (a dict)
``load_curve()``           LoadCurve h_o(W) up to the load capacity
=========================  ================================================

References
----------
docs/theory.md, "Configurations", "Steady state", "Creep test", "Fractional Kelvin–Voigt models", "Closed-form checks".
"""
from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Callable, ClassVar, Protocol, runtime_checkable

import numpy as np

from porolube.coupled.bearing import SliderBearing
from porolube.coupled.continuation import load_curve as flexible_load_curve
from porolube.coupled.creep import creep as rigid_creep
from porolube.coupled.flexible import FlexibleBearing, flexible_bearing_from_case, rigid_counterpart
from porolube.coupled.flexible_creep import flexible_creep
from porolube.coupled.flexible_steady import solve_flexible_steady
from porolube.coupled.harmonic import linearise_flexible, linearise_rigid, rigid_modes
from porolube.coupled.linear import LinearCoefficients, flexible_linear_coefficients, linear_coefficients
from porolube.coupled.records import CreepResult, LoadCurve, SteadyResult
from porolube.coupled.rigid import RigidBearing, rigid_bearing_from_case
from porolube.coupled.steady import rigid_load_curve, solve_steady
from porolube.errors import UserInputError
from porolube.io.ranges import FLEXIBLE_T_END, MAX_CREEP_VERTICES

__all__ = ["BearingModel", "RigidModel", "FlexibleModel", "MODELS", "model_for"]

#: ``progress(t, t_expected)`` after each accepted creep step (s, s).
CreepProgress = Callable[[float, float], None]


@runtime_checkable
class BearingModel(Protocol):
    """What every bearing model provides (see the module docstring)."""

    kind: ClassVar[str]
    case: object
    bearing: SliderBearing

    def steady(self, load: float | None = None) -> SteadyResult: ...

    def linear(self, steady: SteadyResult) -> LinearCoefficients: ...

    def creep(self, steady: SteadyResult, progress: CreepProgress | None = None,
              linear: LinearCoefficients | None = None) -> CreepResult: ...

    def linearise(self, steady: SteadyResult): ...

    def modes(self, system, direct_poles) -> np.ndarray: ...

    def companions(self, steady: SteadyResult) -> dict: ...

    def load_curve(self, max_factor: float = 10.0) -> LoadCurve: ...


class _BearingModelBase(ABC):
    """The bookkeeping every model shares: the case, its numerics, the expected creep span.

    A subclass sets :attr:`kind`, builds :attr:`bearing` in :meth:`build` and writes the
    kind-specific methods.
    """

    kind: ClassVar[str] = ""

    def __init__(self, case, bearing: SliderBearing):
        if case.pad.kind != self.kind:
            raise UserInputError(f"pad.kind = {case.pad.kind!r} needs the {case.pad.kind!r} model, not {self.kind!r}")
        self.case = case
        self.bearing = bearing

    @classmethod
    def from_case(cls, case, **options) -> "_BearingModelBase":
        """The model of ``case`` (a :class:`porolube.io.case.Case`), its bearing discretised."""
        return cls(case, cls.build(case, **options))

    @classmethod
    @abstractmethod
    def build(cls, case, **options) -> SliderBearing:
        """The discretised bearing of ``case``; each model defines it."""

    @property
    def numerics(self):
        return self.case.numerics

    def _time_tolerance(self) -> float:
        return self.numerics.time_tolerance(self.kind)

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.case.name!r}, {self.case.configuration})"


class RigidModel(_BearingModelBase):
    """A rigid pad, impermeable or porous (Darcy flow in a rigid matrix): docs/theory.md, "Configurations", "Pad equations and boundary conditions".

    The pad has no memory: the bearing is exactly a Kelvin–Voigt element for small
    motions, K*(s) = K + sB (docs/theory.md, "Closed-form checks").
    """

    kind = "rigid"
    bearing: RigidBearing

    #: the creep test runs until settled; its progress bar spans this many τ = B/K
    PROGRESS_SPAN_TAU = 100.0

    @classmethod
    def build(cls, case, **options) -> RigidBearing:
        return rigid_bearing_from_case(case)

    def steady(self, load: float | None = None) -> SteadyResult:
        n = self.numerics
        return solve_steady(self.bearing, self.case.operation.load if load is None else load,
                            tol=n.newton_tol, max_iter=n.max_newton)

    def linear(self, steady: SteadyResult) -> LinearCoefficients:
        return linear_coefficients(self.bearing, steady)

    def creep(self, steady, progress=None, linear=None) -> CreepResult:
        n = self.numerics
        lin = self.linear(steady) if linear is None else linear
        expected = self.PROGRESS_SPAN_TAU * lin.tau
        return rigid_creep(
            self.bearing, steady, self.case.load_step,
            t_start=n.t_start,
            t_end=n.t_end if n.t_end is not None else max(1e4 * lin.tau, 10.0 * n.t_start),
            time_tol=self._time_tolerance(),
            newton_tol=n.newton_tol,
            max_newton=n.max_newton,
            progress=None if progress is None else (lambda t: progress(t, expected)),
        )

    def linearise(self, steady):
        return linearise_rigid(self.bearing, steady)

    def modes(self, system, direct_poles) -> np.ndarray:
        """The one finite mode −K/B of the bordered pencil (exact for a rigid pad)."""
        return rigid_modes(system)

    def companions(self, steady) -> dict:
        return {}

    def load_curve(self, max_factor: float = 10.0) -> LoadCurve:
        """W(h_o) traced down in h_o (no continuation in W is needed for a rigid pad)."""
        return rigid_load_curve(self.bearing, self.case.operation.load)


class FlexibleModel(_BearingModelBase):
    """A flexible pad: saturated poroviscoelastic (k > 0), incompressible (k = 0) or dry: docs/theory.md, "Configurations", "Pad equations and boundary conditions".

    Companions: the rigid pad with the same k on the same grid (``"rigid_pad"``), which
    the film-against-rigid outputs compare with.
    """

    kind = "flexible"
    bearing: FlexibleBearing

    #: expected end of a flexible creep test (s), for the progress bar only
    PROGRESS_SPAN_S = 1e3

    @classmethod
    def build(cls, case, **options) -> FlexibleBearing:
        return flexible_bearing_from_case(case, **options)

    def steady(self, load: float | None = None) -> SteadyResult:
        n = self.numerics
        return solve_flexible_steady(self.bearing, self.case.operation.load if load is None else load,
                                     tol=n.newton_tol, max_iter=n.max_newton)

    def linear(self, steady) -> LinearCoefficients:
        return flexible_linear_coefficients(self.bearing, steady)

    def creep(self, steady, progress=None, linear=None) -> CreepResult:
        n = self.numerics
        vertices = int(self.bearing.pad_mesh.mesh.nvertices)
        if vertices > MAX_CREEP_VERTICES and self.bearing.pad.step_method == "modal":
            raise UserInputError(
                f"numerics.nx: a flexible pad's creep test steps in a dense modal basis, so its mesh may have at "
                f"most {MAX_CREEP_VERTICES} vertices; this one has {vertices} (nx = {n.nx}, ny = {n.ny}). The "
                f"steady state, K, B and K*(ω) take finer meshes: --method harmonic")
        return flexible_creep(
            self.bearing, steady, self.case.load_step,
            t_start=n.t_start,
            t_end=n.t_end if n.t_end is not None else FLEXIBLE_T_END,
            time_tol=self._time_tolerance(),
            newton_tol=n.newton_tol,
            max_newton=n.max_newton,
            progress=None if progress is None else (lambda t: progress(t, self.PROGRESS_SPAN_S)),
        )

    def linearise(self, steady):
        return linearise_flexible(self.bearing, steady)

    def modes(self, system, direct_poles) -> np.ndarray:
        """The AAA modes of the sampled direct compliance (the pad has a continuum of them)."""
        return direct_poles.modes

    def companions(self, steady) -> dict:
        return {"rigid_pad": solve_steady(rigid_counterpart(self.bearing), steady.load)}

    def load_curve(self, max_factor: float = 10.0) -> LoadCurve:
        """Pseudo-arclength continuation from a light load past folds (:mod:`porolube.coupled.continuation`)."""
        load = self.case.operation.load
        return flexible_load_curve(self.bearing, load, max_load=max_factor * load, max_points=2000)


#: The registry: ``pad.kind`` → model class.
MODELS: dict[str, type[_BearingModelBase]] = {m.kind: m for m in (RigidModel, FlexibleModel)}


def model_for(case, **options) -> _BearingModelBase:
    """The :data:`MODELS` entry for ``case.pad.kind``, built from the case (a finite-width pad:
    :class:`porolube.coupled.width_model.FiniteRigidModel`)."""
    if getattr(case.geometry, "width", None) is not None:
        if case.pad.kind == "flexible":  # docs/finite-width.md, "Flexible pads"
            from porolube.coupled.flexible_width_model import FiniteFlexibleModel

            return FiniteFlexibleModel.from_case(case, **options)
        from porolube.coupled.width_model import FiniteRigidModel

        return FiniteRigidModel.from_case(case, **options)
    try:
        cls = MODELS[case.pad.kind]
    except KeyError:
        raise UserInputError(f"pad.kind must be one of {', '.join(MODELS)}, got {case.pad.kind!r}") from None
    return cls.from_case(case, **options)
