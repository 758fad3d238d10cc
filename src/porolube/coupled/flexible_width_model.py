"""The bearing model of a finite-width flexible pad, for :func:`porolube.run` (docs/finite-width.md).

:func:`porolube.coupled.models.model_for` returns a :class:`FiniteFlexibleModel` for a flexible
case with ``geometry.width`` set.  It answers the relaxed steady state and the linear
coefficients (totals for the pad: N, N/m, N·s/m; :mod:`porolube.coupled.flexible_width`), the
creep test (:mod:`porolube.coupled.flexible_width_creep`, C(t) in m/N, which the run fits and
tabulates as for a plane pad), the direct impedance K*(ω) in N/m (:func:`linearise`) and owns one
companion, the plane flexible pad at the same mean load W/B (``"plane"``).  The load curve and
histories of a finite flexible pad are not available yet (:data:`porolube.coupled.width_model.NOT_YET`).

References
----------
docs/finite-width.md; docs/theory.md, "Steady state".
"""
from __future__ import annotations

from typing import ClassVar

from porolube.coupled.flexible_width import (FiniteFlexibleBearing, FlexibleWidthSteadyResult,
                                             finite_flexible_bearing_from_case, flexible_width_linear,
                                             flexible_width_linearise, solve_flexible_width_steady)
from porolube.coupled.flexible_width_creep import WidthCreepResult, flexible_width_creep
from porolube.coupled.rigid_width import WidthLinear
from porolube.coupled.width_model import NOT_YET
from porolube.errors import UserInputError

__all__ = ["FiniteFlexibleModel"]


class FiniteFlexibleModel:
    """A flexible pad of finite width, relaxed and steady (see the module docstring)."""

    kind: ClassVar[str] = "flexible"
    finite_width: ClassVar[bool] = True
    #: expected end of a creep test (s), for the progress bar only (the plane flexible pad's)
    PROGRESS_SPAN_S: ClassVar[float] = 1e3

    def __init__(self, case, bearing: FiniteFlexibleBearing):
        if case.pad.kind != "flexible" or case.geometry.width is None:
            raise UserInputError("geometry.width: a finite flexible pad needs pad.kind = \"flexible\"")
        self.case = case
        self.bearing = bearing

    @classmethod
    def from_case(cls, case, **options) -> "FiniteFlexibleModel":
        return cls(case, finite_flexible_bearing_from_case(case, **options))

    @property
    def numerics(self):
        return self.case.numerics

    def steady(self, load: float | None = None) -> FlexibleWidthSteadyResult:
        """The steady state at the case's load W (N), or ``load``."""
        n = self.numerics
        return solve_flexible_width_steady(self.bearing, self.case.operation.load if load is None else load,
                                           tol=n.newton_tol, max_iter=n.max_newton)

    def linear(self, steady: FlexibleWidthSteadyResult) -> WidthLinear:
        return flexible_width_linear(self.bearing, steady)

    def companions(self, steady: FlexibleWidthSteadyResult) -> dict:
        """The plane flexible pad at the same mean load W/B (N/m), on the case's plane mesh."""
        from porolube.coupled.flexible import flexible_bearing_from_case
        from porolube.coupled.flexible_steady import solve_flexible_steady

        n = self.numerics
        plane = flexible_bearing_from_case(self.case)
        return {"plane": solve_flexible_steady(plane, steady.load / self.bearing.width, tol=n.newton_tol,
                                               max_iter=n.max_newton)}

    def creep(self, steady: FlexibleWidthSteadyResult, progress=None, linear=None) -> WidthCreepResult:
        """The creep test after the load step ΔW (N) from the steady state (docs/finite-width.md, "Creep test")."""
        from porolube.io.ranges import FLEXIBLE_T_END

        n = self.numerics
        return flexible_width_creep(
            self.bearing, steady, self.case.load_step, t_start=n.t_start,
            t_end=n.t_end if n.t_end is not None else FLEXIBLE_T_END, time_tol=n.time_tolerance("flexible"),
            newton_tol=n.newton_tol, max_newton=n.max_newton,
            progress=None if progress is None else (lambda t: progress(t, self.PROGRESS_SPAN_S)))

    def linearise(self, steady: FlexibleWidthSteadyResult):
        """The linearised film over the pad in the s-domain, for the direct impedance K*(s) in N/m
        (:func:`porolube.coupled.flexible_width.flexible_width_linearise`)."""
        return flexible_width_linearise(self.bearing, steady)

    def modes(self, system, direct_poles):
        """The AAA modes of the sampled direct compliance (the pad has a continuum of them)."""
        return direct_poles.modes

    def _not_yet(self, *args, **kwargs):
        raise UserInputError(f"geometry.width: {NOT_YET}")

    load_curve = _not_yet

    def __repr__(self) -> str:
        return f"FiniteFlexibleModel({self.case.name!r}, B = {self.bearing.width:g} m)"
