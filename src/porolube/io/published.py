"""The reference study's data, read by the analyses and the report alike.

* the published values (Smyth & Green 2018, Tables 2 and 4), shipped as
  ``porolube/data/published.json`` with their citation: :func:`published`,
  :func:`published_entry`, :func:`published_elements`, :func:`published_chain`;
* the settings of ``porolube reproduce --quick`` (:data:`QUICK`) and the measured
  bounds of its differences from the default run (``porolube/data/quick_bounds.json``,
  written by ``benchmarks/reproduce_quick_vs_default.py``): :func:`quick_bounds`,
  :func:`stated_bound`, with the times and frequencies they are measured at.

Reading this module runs nothing: it is data and arithmetic (the study's job is
:mod:`porolube.analysis.reproduce_job`, its report :mod:`porolube.report.report`).

References
----------
P. A. Smyth and I. Green, ASME J. Tribol. 140 (2018) 041703; docs/reproduce.md.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

__all__ = [
    "published", "published_entry", "published_elements", "published_chain", "published_micrometres_in_m",
    "QuickSettings", "QUICK", "COMPARE_TIMES_S", "COMPARE_OMEGAS_RAD_S", "quick_bounds", "stated_bound",
]

# --------------------------------------------------------------------------- published values

@lru_cache(maxsize=1)
def _published_text() -> str:
    return resources.files("porolube").joinpath("data", "published.json").read_text(encoding="utf-8")


def published() -> dict:
    """The study's printed values (Tables 2 and 4) with their source, as shipped (a fresh copy)."""
    return json.loads(_published_text())


def published_entry(case_name: str) -> dict | None:
    """The published row of ``case_name`` (Table 2 or 4), or None where the study printed none."""
    data = published()
    for row in data["table_2_rigid"] + data["table_4_flexible"]:
        if row["case"] == case_name:
            return row
    return None


def published_elements(case_name: str) -> list[dict]:
    """The published chain's elements of ``case_name`` ({K_f_N_per_m, nu_s, alpha}), [] if none."""
    row = published_entry(case_name)
    if row is None:
        return []
    return list(row.get("elements", [row]))


def published_chain(case_name: str):
    """The study's fitted chain of ``case_name`` as a :class:`porolube.rheology.Chain`, or None.

    The published K_f are "N/m per unit depth of bearing", i.e. our N/m² per unit depth:
    the same numbers.
    """
    from porolube.rheology.models import Chain, FractionalKelvinVoigt

    elements = published_elements(case_name)
    if not elements:
        return None
    return Chain(FractionalKelvinVoigt(e["K_f_N_per_m"], e["nu_s"], e["alpha"]) for e in elements)


def published_micrometres_in_m(value_um: float) -> float:
    """A published length in µm as metres, exact to the printed decimal (6.01 → 6.01e-06, not 6.0099…e-06)."""
    return float(f"{value_um!r}e-6")


# --------------------------------------------------------------------------- the quick mode

@dataclass(frozen=True)
class QuickSettings:
    """The coarser numerics of ``--quick``.

    Attributes
    ----------
    nx, ny : int — cells along x and through the pad
    time_tol_factor : float — the time-step tolerance is this times the pad kind's default
        (1e-4 rigid, 1e-3 flexible)
    wall_cell_of_nx : int — a flexible pad keeps the wall cell of this nx
        (:func:`porolube.pad.mesh_defaults.default_first_dx`): the drained corners set the
        porous pads' h_o and early creep far more than nx does (docs/validation.md,
        "Wall cell at 80 × 24"); rigid pads keep their uniform grid
    """

    nx: int = 40
    ny: int = 12
    time_tol_factor: float = 10.0
    wall_cell_of_nx: int = 80

    def overrides(self, case) -> list[str]:
        """The ``--set`` settings that make ``case`` a quick case."""
        from porolube.pad.mesh_defaults import default_first_dx

        tol = self.time_tol_factor * case.numerics.time_tolerance(case.pad.kind)
        out = [f"numerics.nx={self.nx}", f"numerics.ny={self.ny}", f"numerics.time_tol={tol:g}"]
        if case.pad.kind == "flexible" and case.numerics.first_dx is None:
            out.append(f"numerics.first_dx={default_first_dx(case.geometry.length, self.wall_cell_of_nx):.6g}")
        return out

    def describe(self) -> str:
        """The settings in a few words, for captions and tables."""
        from porolube.io.case import DEFAULT_TIME_TOL
        from porolube.pad.mesh_defaults import default_first_dx

        tols = ", ".join(f"{self.time_tol_factor * t:g} {k}" for k, t in DEFAULT_TIME_TOL.items())
        wall = default_first_dx(0.025, self.wall_cell_of_nx) * 1e6
        return (f"{self.nx} × {self.ny} cells, time tolerance {self.time_tol_factor:g}× the default ({tols}), "
                f"flexible pads keep the {wall:.2g} µm wall cell of {self.wall_cell_of_nx} cells")


#: The settings of ``porolube reproduce --quick``.
QUICK = QuickSettings()


#: Times (s) and frequencies (rad/s) at which quick and default runs are compared.
COMPARE_TIMES_S = (1e-5, 1e-2, 1.0, 1e2)
COMPARE_OMEGAS_RAD_S = (1e-2, 1.0, 1e2, 1e4)


@lru_cache(maxsize=1)
def _bounds_text() -> str | None:
    path = resources.files("porolube").joinpath("data", "quick_bounds.json")
    return path.read_text(encoding="utf-8") if path.is_file() else None


def quick_bounds() -> dict | None:
    """The measured quick-against-default differences and the bounds stated from them, or None.

    Layout: ``{"about", "measured_with", "bounds": {case: {quantity: bound}}, "measured": …}``
    (``porolube/data/quick_bounds.json``, written by ``benchmarks/reproduce_quick_vs_default.py``).
    """
    text = _bounds_text()
    return None if text is None else json.loads(text)


def stated_bound(measured: float) -> float:
    """The bound stated for a measured difference: rounded up to two significant figures (≥ 1e-12)."""
    if not measured > 1e-12:
        return 1e-12
    exponent = math.floor(math.log10(measured)) - 1
    return math.ceil(measured / 10.0**exponent * (1 - 1e-12)) * 10.0**exponent
