"""The explorer's state: one design and the frequency band, as frozen records, and the controls.

A :class:`Design` holds the values the explorer's controls set, in SI, and nothing
else; everything the controls do not reach (the pad length, the Prony weights, α_BJ,
the perturbation, the numerics other than the mesh) comes from the *base case* the
explorer was started with.  :meth:`Design.case` joins the two into a validated
:class:`porolube.io.case.Case`, the same record ``porolube run`` reads from a case file,
so an exported design runs unchanged.

:data:`CONTROLS` is the one table of the sliders: for each design field its case key,
its range, whether it moves in log₁₀ steps, and how a slider position becomes a value.
A log slider's value is rounded to three significant digits (the digits it shows), a
linear slider's to its step, so the design, its label and its exported case file all
hold the number the page displays.  The permeability slider's lowest stop is "nonporous"
(k = 0).

References
----------
docs/theory.md, "Configurations", "Reference parameters", "Geometry and film thickness"; docs/explore.md.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import asdict, dataclass, fields, replace

import numpy as np

from porolube.errors import InputWarning, UserInputError

__all__ = [
    "MESH_LEVELS", "COARSE_MESH", "Design", "Band", "Control", "CONTROLS",
    "slider_value", "slider_position", "significant",
]

#: Mesh levels: "coarse" for live updates, "default" (the base case's own mesh) for a check.
MESH_LEVELS: tuple[str, ...] = ("coarse", "default")
#: Cells (nx, ny) of the coarse level (never finer than the base case's own mesh).
COARSE_MESH: tuple[int, int] = (40, 12)
#: Pad kinds the explorer offers.
PAD_KINDS: tuple[str, ...] = ("rigid", "flexible")


def significant(value: float, digits: int = 3) -> float:
    """``value`` rounded to ``digits`` significant digits (``15.14e6`` → ``15.1e6``)."""
    return float(f"{value:.{digits - 1}e}")


@dataclass(frozen=True)
class Design:
    """What the explorer's controls set (SI); the rest of the bearing is the base case's.

    Attributes
    ----------
    kind : {"rigid", "flexible"} — whether the pad deforms
    permeability_m2 : float — Darcy permeability k (m²), 0 = nonporous
    youngs_modulus_Pa : float — instantaneous Young's modulus E0 (Pa)
    poisson_ratio : float — instantaneous Poisson's ratio ν0 (dimensionless)
    load_N_per_m : float — load per unit depth W (N/m)
    speed_m_per_s : float — slider speed U (m/s)
    viscosity_Pa_s : float — lubricant (and pore fluid) viscosity μ (Pa·s)
    pad_height_m : float — pad height H (m)
    inlet_film_m : float — initial inlet film h_i (m)
    film_ratio : float — initial inlet/outlet film ratio a = h_i/h_o,init of the slider's geometry,
        which sets its tilt m = h_i − h_i/a (dimensionless); not the computed outlet film h_o
    prony_time_scale : float — factor on every Prony time τ_i of the base case (dimensionless)
    mesh : {"coarse", "default"} — mesh level (:data:`MESH_LEVELS`)

    References
    ----------
    docs/theory.md, "Reference parameters"; docs/explore.md.
    """

    kind: str
    permeability_m2: float
    youngs_modulus_Pa: float
    poisson_ratio: float
    load_N_per_m: float
    speed_m_per_s: float
    viscosity_Pa_s: float
    pad_height_m: float
    inlet_film_m: float
    film_ratio: float
    prony_time_scale: float = 1.0
    mesh: str = "coarse"

    def __post_init__(self) -> None:
        if self.kind not in PAD_KINDS:
            raise UserInputError(f"pad.kind must be one of {', '.join(PAD_KINDS)}, got {self.kind!r}")
        if self.mesh not in MESH_LEVELS:
            raise UserInputError(f"mesh level must be one of {', '.join(MESH_LEVELS)}, got {self.mesh!r}")
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name not in ("kind", "mesh") and not (isinstance(value, (int, float)) and math.isfinite(value)):
                raise UserInputError(f"{CONTROLS[f.name].key if f.name in CONTROLS else f.name}: expected a finite "
                                     f"number, got {value!r}")

    @classmethod
    def from_case(cls, case, mesh: str = "coarse") -> "Design":
        """The design that :meth:`case` turns back into ``case`` (at the default mesh level).

        The Prony time scale is 1: the base case's own times are the reference for it.
        """
        g, p = case.geometry, case.pad
        return cls(
            kind=p.kind, permeability_m2=p.permeability, youngs_modulus_Pa=p.youngs_modulus,
            poisson_ratio=p.poisson_ratio, load_N_per_m=case.operation.load, speed_m_per_s=case.operation.speed,
            viscosity_Pa_s=case.lubricant.viscosity, pad_height_m=g.pad_height, inlet_film_m=g.inlet_film,
            film_ratio=g.film_ratio, prony_time_scale=1.0, mesh=mesh,
        )

    def with_value(self, field: str, value) -> "Design":
        """A copy with one field changed (validated again)."""
        if field not in {f.name for f in fields(self)}:
            raise UserInputError(f"explorer: no control named {field!r}")
        return replace(self, **{field: value})

    def mesh_cells(self, base) -> tuple[int, int]:
        """(nx, ny) of this design's mesh level on ``base``'s numerics."""
        n = base.numerics
        if self.mesh == "default":
            return n.nx, n.ny
        return min(COARSE_MESH[0], n.nx), min(COARSE_MESH[1], n.ny)

    def case(self, base, name: str | None = None):
        """The validated case of this design: ``base`` with the controlled values replaced.

        Parameters
        ----------
        base : porolube.io.case.Case — supplies everything the controls do not set
        name : str, optional — the case name; default ``base.name``

        Returns
        -------
        porolube.io.case.Case

        Raises
        ------
        UserInputError — one line naming the case key (a dry pad given k > 0, say)
        """
        from porolube.io.case import parse_case

        data = base.to_dict()
        nx, ny = self.mesh_cells(base)
        data["name"] = base.name if name is None else name
        data["geometry"] |= {"pad_height": self.pad_height_m, "inlet_film": self.inlet_film_m,
                             "film_ratio": self.film_ratio}
        data["operation"] |= {"load": self.load_N_per_m, "speed": self.speed_m_per_s}
        data["lubricant"] |= {"viscosity": self.viscosity_Pa_s}
        prony = [dict(term, tau=term["tau"] * self.prony_time_scale) for term in data["pad"]["prony"]]
        data["pad"] |= {"kind": self.kind, "permeability": self.permeability_m2,
                        "youngs_modulus": self.youngs_modulus_Pa, "poisson_ratio": self.poisson_ratio,
                        "prony": prony}
        data["numerics"] |= {"nx": nx, "ny": ny}
        # parse_case takes None for an unset option as "not given"
        data = {s: ({k: v for k, v in body.items() if v is not None} if isinstance(body, dict) else body)
                for s, body in data.items()}
        with warnings.catch_warnings():
            # a design holds every control's value whatever the pad kind (the page greys out
            # those a rigid pad ignores), so the case reader's "does not apply" notes are expected
            warnings.simplefilter("ignore", InputWarning)
            return parse_case(data)

    def differences(self, other: "Design") -> dict[str, object]:
        """The fields in which this design differs from ``other``: field → this design's value."""
        a, b = asdict(self), asdict(other)
        return {k: a[k] for k in a if a[k] != b[k]}

    def label(self, reference: "Design | None" = None) -> str:
        """A short description: the kind and k, and what differs from ``reference``."""
        head = f"{self.kind}, " + (f"k = {self.permeability_m2:.3g} m²" if self.permeability_m2 > 0 else "nonporous")
        if reference is None:
            return head
        diff = [f"{CONTROLS[k].symbol} = {CONTROLS[k].show(v)}" for k, v in self.differences(reference).items()
                if k in CONTROLS and k != "permeability_m2"]
        if self.mesh != reference.mesh:
            diff.append(f"{self.mesh} mesh")
        return head + (f"; {', '.join(diff)}" if diff else "")


@dataclass(frozen=True)
class Band:
    """The frequency band the spectra are computed and drawn over.

    Attributes
    ----------
    f_min_hz, f_max_hz : float — band ends (Hz), 0 < f_min < f_max ≤ 1e9
    n_points : int — log-spaced samples (the cost of an update grows with it)
    """

    f_min_hz: float = 1e-5
    f_max_hz: float = 1e5
    n_points: int = 81

    def __post_init__(self) -> None:
        lo, hi = self.f_min_hz, self.f_max_hz
        if not (isinstance(lo, (int, float)) and isinstance(hi, (int, float)) and math.isfinite(lo)
                and math.isfinite(hi) and 0 < lo < hi <= 1e9):
            raise UserInputError(f"frequency band: need 0 < f_min < f_max ≤ 1e9 Hz, got {lo!r} to {hi!r} Hz")
        if not (isinstance(self.n_points, int) and 8 <= self.n_points <= 1000):
            raise UserInputError(f"frequency band: 8 to 1000 points, got {self.n_points!r}")

    def frequency_hz(self) -> np.ndarray:
        """The sampled frequencies f (Hz), log-spaced."""
        return np.logspace(math.log10(self.f_min_hz), math.log10(self.f_max_hz), self.n_points)

    def omega(self) -> np.ndarray:
        """The sampled angular frequencies ω = 2πf (rad/s)."""
        return 2.0 * math.pi * self.frequency_hz()


# --------------------------------------------------------------------------- controls


@dataclass(frozen=True)
class Control:
    """One slider: its design field, case key, range and how a position becomes a value.

    Attributes
    ----------
    field : str — the :class:`Design` field
    key : str — the case key it sets (for messages)
    title : str — what the page shows
    symbol : str — short symbol for labels
    unit : str — display unit
    scale : float — SI value per display unit (1e-3 for mm)
    log : bool — the slider moves log₁₀ of the display value
    start, end, step : float — the slider's range and step (in log₁₀ units for a log slider)
    floor : float or None — positions below this are the value 0 ("nonporous"); log sliders only
    """

    field: str
    key: str
    title: str
    symbol: str
    unit: str
    scale: float
    log: bool
    start: float
    end: float
    step: float
    floor: float | None = None

    def value(self, position: float) -> float:
        """The SI value at slider ``position`` (rounded to what the page shows)."""
        position = float(position)
        if not math.isfinite(position):
            raise UserInputError(f"{self.key}: the slider sent {position!r}")
        position = min(max(position, self.start), self.end)
        if self.log:
            if self.floor is not None and position < self.floor:
                return 0.0
            return significant(10.0**position * self.scale)
        decimals = max(0, -math.floor(math.log10(self.step) + 1e-9))
        shown = round(self.start + round((position - self.start) / self.step) * self.step, decimals)
        return significant(shown * self.scale, 12)  # 12 digits: 40 µm is 4e-05, not 4.0000000000000003e-05

    def position(self, value: float) -> float:
        """The slider position that shows the SI ``value`` (clipped to the range)."""
        shown = value / self.scale
        if self.log:
            if shown <= 0:
                return self.start
            pos = math.log10(shown)
        else:
            pos = shown
        return min(max(pos, self.start), self.end)

    def show(self, value: float) -> str:
        """``value`` (SI) as the page shows it, e.g. ``"15.1 MPa"`` or ``"nonporous"``."""
        if self.floor is not None and value == 0:
            return "nonporous"
        shown = value / self.scale
        text = f"{shown:.3g}" if self.log else f"{shown:g}"
        return f"{text} {self.unit}".strip()


def _controls(*items: Control) -> dict[str, Control]:
    return {c.field: c for c in items}


#: The sliders, by :class:`Design` field (ranges chosen around the reference study, docs/theory.md, "Reference parameters").
CONTROLS: dict[str, Control] = _controls(
    Control("permeability_m2", "pad.permeability", "permeability k", "k", "m²", 1.0, True, -17.25, -12.0, 0.05,
            floor=-17.0),
    Control("youngs_modulus_Pa", "pad.youngs_modulus", "Young's modulus E0", "E0", "MPa", 1e6, True, -1.0, 3.0,
            0.01),
    Control("poisson_ratio", "pad.poisson_ratio", "Poisson's ratio ν0", "ν0", "", 1.0, False, 0.0, 0.49, 0.01),
    Control("load_N_per_m", "operation.load", "load W", "W", "N/m", 1.0, False, 50.0, 5000.0, 10.0),
    Control("speed_m_per_s", "operation.speed", "speed U", "U", "m/s", 1.0, True, -4.0, 0.0, 0.01),
    Control("viscosity_Pa_s", "lubricant.viscosity", "viscosity μ", "μ", "Pa·s", 1.0, True, -3.0, 0.5, 0.01),
    Control("pad_height_m", "geometry.pad_height", "pad height H", "H", "mm", 1e-3, False, 1.0, 20.0, 0.05),
    Control("inlet_film_m", "geometry.inlet_film", "inlet film h_i", "h_i", "µm", 1e-6, False, 10.0, 200.0, 1.0),
    Control("film_ratio", "geometry.film_ratio", "tilt: initial film ratio a = h_i/h_o,init", "a", "", 1.0, False,
            1.1, 5.0, 0.05),
    Control("prony_time_scale", "pad.prony[*].tau", "scale on the Prony times", "τ scale", "×", 1.0, True, -2.0, 2.0,
            0.05),
)


def slider_value(field: str, position: float) -> float:
    """The SI value of ``field`` at slider ``position`` (see :meth:`Control.value`)."""
    return CONTROLS[field].value(position)


def slider_position(field: str, value: float) -> float:
    """The slider position that shows the SI ``value`` of ``field``."""
    return CONTROLS[field].position(value)
