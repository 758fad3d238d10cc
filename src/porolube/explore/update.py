"""The explorer's update: one design → its steady state and direct K*(ω), reusing what is unchanged.

:meth:`Explorer.update` is the function every change of a control calls.  It solves the
steady state and the direct impedance K*(ω) over the band (no creep test), in that order,
with the model API of :mod:`porolube.coupled.models` and
:func:`porolube.analysis.harmonic.harmonic_analysis`, and returns a frozen
:class:`DesignUpdate`.  It never raises for a design: a bad value comes back as status
``"invalid"`` with the one-line message of the case validation, a design without a steady
state as ``"no_steady_state"`` with the load capacity where the solver knows it.

What is reused
--------------
The costly part of an update is the pad: its assembled operators, its factorisations
and, for the direct impedance, its modal basis (seconds at the default mesh).  The pad
depends on the mesh (L, H, nx, ny, the wall cells) and the material (E0, ν0, the Prony
series, dry or saturated) and, only where pore fluid flows (k > 0, saturated), on the
mobility k/μ.  It does not depend on the load W, the speed U, the tilt (h_i, a) or,
for an impermeable pad, on μ.  So :class:`Explorer` keeps the bearings it has built in
a small cache keyed by those *values* (never by object identity), and a change of W, U,
h_i, a, or of μ at k = 0, builds the new bearing with :func:`dataclasses.replace` of the
film properties and the tilt around the same pad.  A change of material or k builds a
new pad on the same mesh's assembled operators (they do not depend on the material).

A rigid impermeable pad has no pad at all, and a rigid porous pad only a small condensed
Darcy operator; the same cache serves them.

References
----------
docs/theory.md, "Steady state", "Fractional Kelvin–Voigt models"; docs/explore.md (responsiveness, reuse).
"""
from __future__ import annotations

import math
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass, field, replace

import numpy as np

from porolube.analysis.harmonic import harmonic_analysis
from porolube.coupled.film_check import check_film_mesh
from porolube.coupled.models import MODELS
from porolube.errors import ConvergenceError, NoSteadyStateError, UserInputError
from porolube.explore.state import Band, Design

__all__ = ["Curves", "DesignUpdate", "Explorer", "pad_key", "mesh_key", "STATUSES"]

#: Statuses of an update: a solved design, a value the case refuses, no steady state, a solver failure.
STATUSES = ("ok", "invalid", "no_steady_state", "failed")

#: Route labels of curves.
ROUTE_DIRECT = "direct impedance"
ROUTE_PUBLISHED = "published chain"


@dataclass(frozen=True, eq=False)
class Curves:
    """Storage, loss, damping and loss factor of one bearing over a band (per unit depth).

    Attributes
    ----------
    label : str — what the curve is (a design, a pinned design, a published chain)
    frequency_hz : ndarray — f (Hz)
    impedance : ndarray — K*(2πf) (N/m², per unit depth), complex
    route : str — "direct impedance" or "published chain"

    References
    ----------
    docs/theory.md, "Fractional Kelvin–Voigt models": K′ = Re K*, K″ = Im K*, B = K″/ω, loss factor K″/K′.
    """

    label: str
    frequency_hz: np.ndarray = field(repr=False)
    impedance: np.ndarray = field(repr=False)
    route: str = ROUTE_DIRECT

    @property
    def omega(self) -> np.ndarray:
        """ω = 2πf (rad/s)."""
        return 2.0 * math.pi * self.frequency_hz

    @property
    def storage(self) -> np.ndarray:
        """K′(ω) (N/m²)."""
        return self.impedance.real

    @property
    def loss(self) -> np.ndarray:
        """K″(ω) (N/m²)."""
        return self.impedance.imag

    @property
    def damping(self) -> np.ndarray:
        """B(ω) = K″/ω (N·s/m²)."""
        return self.impedance.imag / self.omega

    @property
    def loss_factor(self) -> np.ndarray:
        """K″/K′ (dimensionless)."""
        return self.impedance.imag / self.impedance.real

    def table(self) -> dict[str, np.ndarray]:
        """The curves as columns named from :mod:`porolube.io.names`."""
        return {"frequency_hz": self.frequency_hz, "omega_rad_s": self.omega, "storage_N_per_m2": self.storage,
                "loss_N_per_m2": self.loss, "damping_Ns_per_m2": self.damping, "loss_factor": self.loss_factor}

    def relabelled(self, label: str) -> "Curves":
        return replace(self, label=label)


@dataclass(frozen=True, eq=False)
class DesignUpdate:
    """What one update computed for one design.

    Attributes
    ----------
    design : Design
    band : Band
    status : str — one of :data:`STATUSES`
    message : str — one line: what was solved, or why not
    case : Case or None — the design's case (None when the case refuses a value)
    steady : SteadyResult or None
    harmonic : HarmonicAnalysis or None — direct K*(ω) over the band and its modes
    curves : Curves or None
    capacity_N_per_m : float or None — the load capacity, where a failed steady solve found it (N/m)
    diagnostics : dict — the failed solver's scalar diagnostics
    reused_pad : bool — the pad (and its modal basis) came from the cache
    estimates : dict — relative error estimates: "steady.h_o_m", "steady.min_film_m" (floats) and
        "storage", "loss" (arrays over the band, relative to |K*|), from one mesh level coarser
    seconds : float — wall-clock time of the update (s)
    timings : dict — seconds per part: "case", "build", "steady", "harmonic"
    """

    design: Design
    band: Band
    status: str
    message: str
    case: object = field(default=None, repr=False)
    steady: object = field(default=None, repr=False)
    harmonic: object = field(default=None, repr=False)
    curves: Curves | None = field(default=None, repr=False)
    capacity_N_per_m: float | None = None
    diagnostics: dict = field(default_factory=dict, repr=False)
    reused_pad: bool = False
    estimates: dict = field(default_factory=dict)
    seconds: float = 0.0
    timings: dict = field(default_factory=dict, repr=False)

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def h_o_m(self) -> float | None:
        """Outlet film h_o (m), where a steady state was found."""
        return None if self.steady is None else float(self.steady.h_o)

    @property
    def min_film_m(self) -> float | None:
        """Minimum film thickness (m), where a steady state was found."""
        return None if self.steady is None else float(self.steady.min_film)

    @property
    def modes(self) -> np.ndarray:
        """Load-controlled modes (1/s) found from the band's samples (empty without spectra)."""
        return np.zeros(0, dtype=complex) if self.harmonic is None else np.asarray(self.harmonic.modes)

    @property
    def stable(self) -> bool | None:
        """Every mode found decays (Re s < 0); None without spectra."""
        return None if self.harmonic is None else bool(self.harmonic.stable)

    @property
    def storage_positive(self) -> bool | None:
        """K′ > 0 at every sampled frequency; None without spectra."""
        return None if self.harmonic is None else bool(self.harmonic.direct.storage_positive)


# --------------------------------------------------------------------------- cache keys


def mesh_key(case) -> tuple:
    """What a pad mesh (and its assembled operators) depends on: L, H, nx, ny, the wall cells (m)."""
    g, n = case.geometry, case.numerics
    return (g.length, g.pad_height, n.nx, n.ny, n.first_dx, n.first_dy, n.mesh, n.corner_cell)


def pad_key(case) -> tuple:
    """What a bearing's pad depends on, as values: the mesh, the material and, where fluid flows, k/μ.

    μ enters only through the pore fluid's mobility k/μ, so it is part of the key only
    for a pad with pore flow (k > 0, and for a flexible pad, saturated).  The slip
    coefficient α_BJ sets the film's slip length √k/α_BJ, which the reused bearing keeps.
    """
    p = case.pad
    flows = p.permeability > 0 and (p.kind == "rigid" or p.saturated)
    key = (p.kind, *mesh_key(case), p.permeability, p.slip_coefficient, case.lubricant.viscosity if flows else None)
    if p.kind == "flexible":
        key += (p.youngs_modulus, p.poisson_ratio, p.saturated, tuple((t.g, t.k, t.tau) for t in p.prony))
    return key


# --------------------------------------------------------------------------- the engine


class Explorer:
    """The explorer's computations for one base case, with the pads it has built kept for reuse.

    Parameters
    ----------
    base : porolube.io.case.Case — supplies everything the controls do not set
    max_pads : int — bearings (pads) kept, least recently used dropped first
    max_meshes : int — assembled operator sets kept (one per mesh)

    Notes
    -----
    One update runs at a time (a lock serialises them), so a page's solver thread and an
    overlay computed for it never share a pad's factorisation caches concurrently.

    References
    ----------
    docs/explore.md; module docstring.
    """

    def __init__(self, base, max_pads: int = 6, max_meshes: int = 3):
        self.base = base
        self.max_pads = max_pads
        self.max_meshes = max_meshes
        self._bearings: OrderedDict[tuple, object] = OrderedDict()
        self._operators: OrderedDict[tuple, object] = OrderedDict()
        self._lock = threading.Lock()
        #: counters: pads built, bearings reused, operator sets assembled, updates
        self.counts = {"pads_built": 0, "pads_reused": 0, "operators_assembled": 0, "updates": 0, "dropped": 0}

    @property
    def base_design(self) -> Design:
        """The base case as a design at the coarse level."""
        return Design.from_case(self.base, mesh="coarse")

    # ------------------------------------------------------------------ models
    def model(self, case):
        """The bearing model of ``case``, around a cached pad where one with the same :func:`pad_key` exists.

        Returns
        -------
        (model, reused) — a :data:`porolube.coupled.models.MODELS` instance; whether its pad was reused
        """
        key = pad_key(case)
        cls = MODELS[case.pad.kind]
        cached = self._bearings.get(key)
        if cached is not None:
            self._bearings.move_to_end(key)
            self.counts["pads_reused"] += 1
            bearing = replace(
                cached,
                film=replace(cached.film, viscosity=case.lubricant.viscosity, speed=case.operation.speed),
                tilt=case.geometry.tilt,
                cavitation=case.numerics.cavitation,
            )
            return cls(case, bearing), True
        options = {}
        if case.pad.kind == "flexible":
            options["operators"] = self._mesh_operators(case)
        model = cls.from_case(case, **options)
        self.counts["pads_built"] += 1
        self._bearings[key] = model.bearing
        while len(self._bearings) > self.max_pads:
            self._bearings.popitem(last=False)
        return model, False

    def _mesh_operators(self, case):
        """Assembled pad operators for ``case``'s mesh (they do not depend on the material)."""
        from porolube.coupled.flexible import flexible_pad_mesh
        from porolube.pad.poroviscoelastic import assemble_operators

        key = mesh_key(case)
        ops = self._operators.get(key)
        if ops is None:
            g, n = case.geometry, case.numerics
            mesh = flexible_pad_mesh(g.length, g.pad_height, n.nx, n.ny, mesh=n.mesh, first_dx=n.first_dx,
                                     first_dy=n.first_dy, corner_cell=n.corner_cell)
            ops = assemble_operators(mesh)
            self.counts["operators_assembled"] += 1
            self._operators[key] = ops
            while len(self._operators) > self.max_meshes:
                self._operators.popitem(last=False)
        else:
            self._operators.move_to_end(key)
        return ops

    # ------------------------------------------------------------------ the update
    def update(self, design: Design, band: Band | None = None, base=None, cancelled=None) -> DesignUpdate | None:
        """Steady state and direct K*(ω) of ``design`` over ``band`` (no creep test).

        Parameters
        ----------
        design : Design
        band : Band, optional — default :class:`Band` ()
        base : Case, optional — the case that supplies what the design does not set; default
            the explorer's base case (a reference overlay passes its own)
        cancelled : callable, optional — asked once the update's turn has come (one update runs
            at a time); True drops it (the tab that asked was closed)

        Returns
        -------
        DesignUpdate — status "ok", or "invalid" / "no_steady_state" / "failed" with a one-line
        message (never raises for a design); None if ``cancelled()`` said so

        References
        ----------
        docs/theory.md, "Steady state", "Fractional Kelvin–Voigt models"; docs/explore.md.
        """
        band = Band() if band is None else band
        with self._lock:
            if cancelled is not None and cancelled():
                self.counts["dropped"] += 1
                return None
            self.counts["updates"] += 1
            return self._update(design, band, self.base if base is None else base)

    def _update(self, design: Design, band: Band, base) -> DesignUpdate:
        clock = time.perf_counter()
        times: dict[str, float] = {}

        def done(status, message, **kw) -> DesignUpdate:
            return DesignUpdate(design=design, band=band, status=status, message=message,
                                seconds=time.perf_counter() - clock, timings=times, **kw)

        try:
            case = design.case(base)
            check_film_mesh(case)
        except UserInputError as exc:
            times["case"] = time.perf_counter() - clock
            return done("invalid", str(exc))
        times["case"] = time.perf_counter() - clock
        t = time.perf_counter()
        try:
            model, reused = self.model(case)
        except UserInputError as exc:
            return done("invalid", str(exc), case=case)
        times["build"] = time.perf_counter() - t
        t = time.perf_counter()
        try:
            steady = model.steady()
        except NoSteadyStateError as exc:
            times["steady"] = time.perf_counter() - t
            return done("no_steady_state", str(exc), case=case, reused_pad=reused,
                        capacity_N_per_m=_capacity(exc.diagnostics), diagnostics=_scalars(exc.diagnostics))
        except ConvergenceError as exc:
            times["steady"] = time.perf_counter() - t
            return done("failed", f"steady state: {exc}", case=case, reused_pad=reused,
                        diagnostics=_scalars(exc.diagnostics))
        times["steady"] = time.perf_counter() - t
        t = time.perf_counter()
        try:
            h = harmonic_analysis(model, steady, omega=band.omega())
        except (ConvergenceError, UserInputError) as exc:
            times["harmonic"] = time.perf_counter() - t
            return done("failed", f"direct impedance: {exc}", case=case, steady=steady, reused_pad=reused,
                        diagnostics=_scalars(getattr(exc, "diagnostics", {})))
        times["harmonic"] = time.perf_counter() - t
        t = time.perf_counter()
        estimates = self._estimates(case, steady, h, band)
        times["estimates"] = time.perf_counter() - t
        curves = Curves(label=design.label(), frequency_hz=band.frequency_hz(), impedance=h.direct.impedance)
        verb = "pad reused" if reused else "new pad"
        return done("ok", f"steady state and K*(ω) at {band.n_points} frequencies ({verb})", case=case,
                    steady=steady, harmonic=h, curves=curves, reused_pad=reused, estimates=estimates)

    def _estimates(self, case, steady, harmonic, band) -> dict:
        """Relative error estimates of h_o, the minimum film and K*(ω) over the band, from the same
        solves one mesh level coarser (docs/trust.md); {} where that level cannot be solved."""
        from porolube.analysis.accuracy import companion_estimates

        return companion_estimates(case, steady, harmonic.direct.impedance, band.omega())


def _capacity(diagnostics: dict) -> float | None:
    value = diagnostics.get("capacity_N_per_m")
    return float(value) if isinstance(value, (int, float)) and math.isfinite(value) else None


def _scalars(diagnostics: dict) -> dict:
    """The scalar diagnostics (the lists, residual histories say, are left out)."""
    return {k: v for k, v in diagnostics.items() if isinstance(v, (int, float, str, bool)) or v is None}
