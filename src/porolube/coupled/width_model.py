"""The bearing model of a finite-width rigid pad, for :func:`porolube.run` (docs/finite-width.md).

:func:`porolube.coupled.models.model_for` returns a :class:`FiniteRigidModel` for a case
with ``geometry.width`` set.  It answers the steady state and the linear coefficients (totals
for the pad: N, N/m, N·s/m) and owns one companion, the plane rigid pad at the same mean load
W/B (``"plane"``), which the figures and docs/finite-width.md compare with.  A rigid pad has
no memory, so its small-motion response is exactly K + iωB; the creep test, the fits and the
direct impedance are not run on a finite pad in this version (:func:`finite_analyses`).

References
----------
docs/finite-width.md; docs/theory.md, "Steady state", "Closed-form checks".
"""
from __future__ import annotations

from typing import ClassVar

from porolube.coupled.rigid import rigid_bearing_from_case
from porolube.coupled.rigid_width import (FiniteRigidBearing, WidthLinear, WidthSteadyResult,
                                          finite_rigid_bearing_from_case, solve_width_steady, width_linear)
from porolube.coupled.steady import solve_steady
from porolube.errors import UserInputError

__all__ = ["FiniteRigidModel", "finite_analyses", "NOT_YET"]

#: What a finite pad does not run yet, in one phrase for messages.
NOT_YET = ("a finite pad (geometry.width set) runs the steady state and K, B in this version, and a flexible one "
           "the creep test with its fits and spectra, the direct impedance and histories too; the load curve, and "
           "those on a finite rigid pad, are not available yet")


def finite_analyses(analyses: tuple[str, ...], flexible: bool = False) -> tuple[str, ...]:
    """The analyses a finite pad accepts, unchanged: "creep" (the default), which on a finite rigid
    pad runs the steady state with K and B only (the run skips the creep test), and on a flexible pad
    "harmonic" (the direct impedance) and "history" too; any other is refused.

    Raises
    ------
    UserInputError — naming geometry.width, for "load_curve" (and "harmonic", "history" on a rigid pad)
    """
    other = [a for a in analyses if a != "creep" and not (flexible and a in ("harmonic", "history"))]
    if other:
        raise UserInputError(f"geometry.width: {NOT_YET} (asked for: {', '.join(other)}); leave geometry.width out "
                             "for the plane model")
    return tuple(analyses)


class FiniteRigidModel:
    """A rigid nonporous pad of finite width (see the module docstring)."""

    kind: ClassVar[str] = "rigid"
    finite_width: ClassVar[bool] = True

    def __init__(self, case, bearing: FiniteRigidBearing):
        if case.pad.kind != "rigid" or case.geometry.width is None:
            raise UserInputError("geometry.width: finite widths are available for rigid pads only (pad.kind = \"rigid\")")
        self.case = case
        self.bearing = bearing

    @classmethod
    def from_case(cls, case, **options) -> "FiniteRigidModel":
        return cls(case, finite_rigid_bearing_from_case(case, **options))

    @property
    def numerics(self):
        return self.case.numerics

    def steady(self, load: float | None = None) -> WidthSteadyResult:
        """The steady state at the case's load W (N), or ``load``."""
        n = self.numerics
        return solve_width_steady(self.bearing, self.case.operation.load if load is None else load,
                                  tol=n.newton_tol, max_iter=n.max_newton)

    def linear(self, steady: WidthSteadyResult) -> WidthLinear:
        return width_linear(self.bearing, steady)

    def companions(self, steady: WidthSteadyResult) -> dict:
        """The plane rigid pad at the same mean load W/B (N/m), on the case's plane film mesh."""
        plane = rigid_bearing_from_case(self.case)
        return {"plane": solve_steady(plane, steady.load / self.bearing.width, tol=self.numerics.newton_tol,
                                      max_iter=self.numerics.max_newton)}

    def _not_yet(self, *args, **kwargs):
        raise UserInputError(f"geometry.width: {NOT_YET}")

    creep = linearise = modes = load_curve = _not_yet

    def __repr__(self) -> str:
        return f"FiniteRigidModel({self.case.name!r}, B = {self.bearing.width:g} m)"
