"""The units of a fit: the data's compliance unit names the fitted stiffnesses' (io/names.py).

A creep curve in m/N (a specimen) gives stiffnesses in N/m, one per unit depth in m²/N (a
bearing run) N/m², a material compliance in 1/Pa moduli in Pa.  :class:`FitUnits` holds the
key suffixes of each kind of parameter; :func:`fit_units` reads a unit as a user gives it.

References
----------
docs/theory.md, "The model family"; docs/outputs.md.
"""
from __future__ import annotations

from dataclasses import dataclass

from porolube.errors import UserInputError

__all__ = ["FitUnits", "COMPLIANCE_UNITS", "UNKNOWN_UNITS", "fit_units"]

_UNIT_TEXT = {"N_per_m": "N/m", "N_per_m2": "N/m²", "Pa": "Pa", "m_per_N": "m/N", "m2_per_N": "m²/N",
              "1_per_Pa": "1/Pa", "Ns_per_m": "N·s/m", "Ns_per_m2": "N·s/m²", "Pa_s": "Pa·s"}


@dataclass(frozen=True)
class FitUnits:
    """Key suffixes of a fit's record: the data's compliance unit decides them (io/names.py)."""

    stiffness: str = "N_per_m"
    compliance: str = "m_per_N"
    viscosity: str = "Ns_per_m"

    def text(self) -> dict[str, str]:
        """Units of each parameter kind as a report prints them."""
        return {"K": _UNIT_TEXT[self.stiffness], "nu": "s", "alpha": "", "C0": _UNIT_TEXT[self.compliance],
                "eta": _UNIT_TEXT[self.viscosity]}


#: The compliance units a fit may be told its data are in, and the units that follow.
COMPLIANCE_UNITS: dict[str, FitUnits] = {
    "m/N": FitUnits("N_per_m", "m_per_N", "Ns_per_m"),  # a specimen or a lumped element
    "m2/N": FitUnits("N_per_m2", "m2_per_N", "Ns_per_m2"),  # per unit depth (a bearing run)
    "1/Pa": FitUnits("Pa", "1_per_Pa", "Pa_s"),  # a material
}
#: A report's units when the data's were not given: those of 1/C, C and s/C.
UNKNOWN_UNITS = {"K": "1/[C]", "nu": "s", "alpha": "", "C0": "[C]", "eta": "s/[C]"}


def fit_units(unit: "str | FitUnits | None") -> FitUnits | None:
    """The :class:`FitUnits` of data whose compliance is in ``unit``.

    ``unit`` is ``"m/N"``, ``"m2/N"`` (or ``"m²/N"``), ``"1/Pa"``, a creep CSV's compliance
    column (``"compliance_1_per_Pa"``), a :class:`FitUnits`, or None (not given).

    >>> fit_units("1/Pa").stiffness, fit_units("compliance_m2_per_N").stiffness
    ('Pa', 'N_per_m2')
    """
    if unit is None or isinstance(unit, FitUnits):
        return unit
    text = str(unit).strip().replace("²", "2").replace(" ", "")
    column = {"compliance_m_per_N": "m/N", "compliance_m2_per_N": "m2/N", "compliance_1_per_Pa": "1/Pa"}
    text = column.get(text, text)
    if text not in COMPLIANCE_UNITS:
        raise UserInputError(f"units: the data's compliance unit must be one of {', '.join(COMPLIANCE_UNITS)} "
                             f"(or a creep CSV's compliance column), got {unit!r}")
    return COMPLIANCE_UNITS[text]
