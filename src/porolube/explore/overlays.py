"""Overlays the explorer can draw beside a design: the reference cases and the published chains.

* The **reference cases** (docs/theory.md, "Reference parameters": rigid and flexible pads, nonporous and k = 1e-16 …
  1e-13 m²) are solved like any design, at the page's mesh level and band.
* The **published chains** are the reference study's own fractional Kelvin–Voigt fits of
  its creep curves (Smyth & Green 2018, Tables 2 and 4): one element for the rigid pads,
  two for the flexible ones, each 1/K* = Σ 1/(K_n (1 + (iων_n)^α_n)) (docs/theory.md, "Fractional Kelvin–Voigt models").  The
  study's K_f is per unit depth of bearing (N/m of load per m of h_o), our N/m².

The published numbers are read from the package data ``porolube/data/published.json``
where it exists; until it does, from :data:`PUBLISHED`, a copy of the few numbers used
here (transcribed from the study's tables, as restated in the project's shared
``published.json``).

References
----------
P. A. Smyth and I. Green, ASME J. Tribol. 140 (2018) 041703, Tables 2 and 4; docs/theory.md, "Reference parameters", "Fractional Kelvin–Voigt models".
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources

import numpy as np

from porolube.explore.state import Band
from porolube.explore.update import ROUTE_PUBLISHED, Curves

__all__ = ["PublishedChain", "PUBLISHED", "REFERENCE_OVERLAYS", "published_chains", "published_curves",
           "SOURCE"]

#: The study the published chains come from.
SOURCE = ("P. A. Smyth and I. Green, Storage and Loss Characteristics of Coupled Poroviscoelastic and "
          "Hydrodynamic Systems for Biomimetic Applications, ASME J. Tribol. 140 (2018) 041703")

#: Reference cases offered as overlays (the shipped case files' names).
REFERENCE_OVERLAYS: tuple[str, ...] = (
    "rigid_nonporous", "rigid_porous_k1e-16", "rigid_porous_k1e-15", "rigid_porous_k1e-14", "rigid_porous_k1e-13",
    "flexible_nonporous", "flexible_porous_k1e-16", "flexible_porous_k1e-15", "flexible_porous_k1e-14",
    "flexible_porous_k1e-13",
)


@dataclass(frozen=True)
class PublishedChain:
    """One published fit: a case and its elements (K_f N/m², ν s, α), as printed.

    Attributes
    ----------
    case : str — the reference case it belongs to
    h_o_um : float — the study's h_o (µm), as printed
    elements : tuple of (float, float, float) — (K_f (N/m², per unit depth), ν (s), α)
    table : str — where it is printed ("Table 2", "Table 4")
    """

    case: str
    h_o_um: float
    elements: tuple[tuple[float, float, float], ...]
    table: str

    def chain(self):
        """The :class:`porolube.rheology.models.Chain` of these elements."""
        from porolube.rheology.models import Chain, FractionalKelvinVoigt

        return Chain(FractionalKelvinVoigt(K_f=k, nu=nu, alpha=a) for k, nu, a in self.elements)

    @property
    def label(self) -> str:
        return f"published {self.case} ({self.table})"


#: The study's fits (Table 2: rigid pads, one element; Table 4: flexible pads, two), as printed.
PUBLISHED: tuple[PublishedChain, ...] = (
    PublishedChain("rigid_nonporous", 18.1, ((6.64e7, 1.363, 0.991),), "Table 2"),
    PublishedChain("rigid_porous_k1e-16", 18.0, ((6.67e7, 1.363, 0.993),), "Table 2"),
    PublishedChain("rigid_porous_k1e-15", 17.8, ((6.67e7, 1.363, 0.993),), "Table 2"),
    PublishedChain("rigid_porous_k1e-14", 16.9, ((6.49e7, 1.365, 0.993),), "Table 2"),
    PublishedChain("rigid_porous_k1e-13", 12.1, ((4.93e7, 1.888, 0.988),), "Table 2"),
    PublishedChain("flexible_nonporous", 9.06, ((1.59e8, 2.568, 0.968), (3.68e8, 23.764, 0.934)), "Table 4"),
    PublishedChain("flexible_porous_k1e-15", 6.01, ((1.86e8, 8.32e-6, 0.5367), (5.19e7, 176.93, 0.6278)),
                   "Table 4"),
    PublishedChain("flexible_porous_k1e-14", 5.08, ((1.46e8, 5.17e-6, 0.5125), (5.56e7, 29.60, 0.9779)),
                   "Table 4"),
)


def _from_package_data() -> tuple[PublishedChain, ...] | None:
    """The chains of ``porolube/data/published.json`` if the package ships it, else None."""
    try:
        text = resources.files("porolube.data").joinpath("published.json").read_text(encoding="utf-8")
    except (FileNotFoundError, ModuleNotFoundError, OSError):
        return None
    return chains_from_record(json.loads(text))


def chains_from_record(record: dict) -> tuple[PublishedChain, ...]:
    """Chains from a ``published.json`` record (tables ``table_2_rigid`` and ``table_4_flexible``)."""
    rows = [PublishedChain(r["case"], r["h_o_um"], ((r["K_f_N_per_m"], r["nu_s"], r["alpha"]),), "Table 2")
            for r in record.get("table_2_rigid", [])]
    rows += [PublishedChain(r["case"], r["h_o_um"],
                            tuple((e["K_f_N_per_m"], e["nu_s"], e["alpha"]) for e in r["elements"]), "Table 4")
             for r in record.get("table_4_flexible", [])]
    return tuple(rows)


def published_chains() -> dict[str, PublishedChain]:
    """The published chains by case name: the package data if shipped, else :data:`PUBLISHED`."""
    rows = _from_package_data() or PUBLISHED
    return {row.case: row for row in rows}


def published_curves(case: str, band: Band) -> Curves:
    """K*(ω) of the published chain of ``case`` over ``band`` (docs/theory.md, "Fractional Kelvin–Voigt models").

    Raises
    ------
    KeyError — no published chain for ``case``
    """
    row = published_chains()[case]
    f = band.frequency_hz()
    return Curves(label=row.label, frequency_hz=f, impedance=np.asarray(row.chain().impedance(2 * np.pi * f)),
                  route=ROUTE_PUBLISHED)
