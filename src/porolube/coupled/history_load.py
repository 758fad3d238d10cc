"""Prescribed load and speed histories W(t), U(t) for a transient run.

A :class:`LoadHistory` is a pure record: the load per unit depth W(t) (N/m) and the slider
speed U(t) (m/s) as functions of time from t = 0, where the bearing starts from its steady
state at W(0⁻), U(0⁻).  Two representations cover every kind:

* piecewise linear on knots (``step``, ``ramp``, ``start_stop``, ``table``): a time that
  appears twice is a jump, with the value before it first and the value after it second;
* periodic and smooth (``sine``, ``gait``): W(t) from a function of the phase t/T, U constant.

The driver (:mod:`porolube.coupled.history`) evaluates the history at the end of each step
from the left (``side="left"``): a step that ends on a jump carries the value just before it,
the next one the value after it.  It lands on every :meth:`LoadHistory.breakpoints` time and
restarts its multistep formula after a jump (the slider is massless, so h_o is continuous
across a jump of W or U, while the film pressure and ḣ_o jump).

The gait shape is data (``porolube/data/gait_walking.json``, with its source), interpolated by
a periodic monotone cubic (PCHIP): no overshoot below the swing load.

References
----------
docs/transient.md (the kinds, their keys and the gait shape).
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import lru_cache
from importlib import resources
from typing import Callable

import numpy as np

from porolube.errors import UserInputError

__all__ = ["LoadHistory", "step_history", "ramp_history", "sine_history", "gait_history",
           "start_stop_history", "table_history", "gait_shape", "GAIT_DATA"]

#: The packaged gait shape (phase in [0, 1), load over its peak), with its source.
GAIT_DATA = "gait_walking.json"


@dataclass(frozen=True, eq=False)
class LoadHistory:
    """W(t) and U(t) from t = 0 (module docstring).

    Attributes
    ----------
    kind : str — "step", "ramp", "sine", "gait", "start_stop" or "table"
    parameters : dict — the kind's parameters (SI), as result.json reports them
    t_end : float or None — end of the history (s); None: run until the response settles
    knots : ndarray — times of the piecewise-linear pieces (s), non-decreasing; empty for a
        periodic history
    knot_loads, knot_speeds : ndarray — W (N/m) and U (m/s) at the knots
    periodic_load : callable or None — W of the phase t/T in [0, 1) (N/m), for sine and gait
    speed : float — U of a periodic history (m/s)
    period : float or None — T (s) of a periodic history
    cycles : int or None — cycles of a periodic history
    phase_kinks : tuple of float — phases in [0, 1) where a periodic W has a kink in a
        derivative (the gait shape's knots)
    """

    kind: str
    parameters: dict
    t_end: float | None
    knots: np.ndarray = field(default_factory=lambda: np.zeros(0))
    knot_loads: np.ndarray = field(default_factory=lambda: np.zeros(0))
    knot_speeds: np.ndarray = field(default_factory=lambda: np.zeros(0))
    periodic_load: Callable[[np.ndarray], np.ndarray] | None = None
    speed: float = 0.0
    period: float | None = None
    cycles: int | None = None
    phase_kinks: tuple[float, ...] = ()

    @property
    def periodic(self) -> bool:
        return self.periodic_load is not None

    def load(self, t: float, side: str = "left") -> float:
        """W(t) (N/m); at a jump, the value before it (``side="left"``) or after it ("right")."""
        if self.periodic:
            return float(self.periodic_load(np.asarray([t / self.period % 1.0]))[0])
        return _piecewise(t, self.knots, self.knot_loads, side)

    def speed_at(self, t: float, side: str = "left") -> float:
        """U(t) (m/s); at a jump, the value before it (``side="left"``) or after it ("right")."""
        if self.periodic:
            return float(self.speed)
        return _piecewise(t, self.knots, self.knot_speeds, side)

    def loads(self, t: np.ndarray) -> np.ndarray:
        """W at many times (N/m), from the left at jumps."""
        return np.array([self.load(float(x)) for x in np.asarray(t, dtype=float)])

    def speeds(self, t: np.ndarray) -> np.ndarray:
        """U at many times (m/s), from the left at jumps."""
        return np.array([self.speed_at(float(x)) for x in np.asarray(t, dtype=float)])

    @property
    def initial(self) -> tuple[float, float]:
        """(W, U) of the steady state the history starts from: their values just before t = 0."""
        return self.load(0.0, "left"), self.speed_at(0.0, "left")

    def breakpoints(self, t_stop: float) -> list[tuple[float, bool]]:
        """(time, is_jump) of every knot in (0, t_stop], in order: the steps land on them.

        A periodic history has its shape's kinks and the cycle ends; t = 0 itself is never
        listed (the run starts there).
        """
        out: dict[float, bool] = {}
        if self.periodic:
            n = int(np.ceil(t_stop / self.period - 1e-12))
            for c in range(n + 1):
                for ph in (0.0, *self.phase_kinks):
                    t = (c + ph) * self.period
                    if 0.0 < t <= t_stop * (1 + 1e-12):
                        out[float(t)] = False
            return sorted(out.items())
        for t in np.unique(self.knots):
            if 0.0 < t <= t_stop * (1 + 1e-12):
                out[float(t)] = self._jumps(float(t))
        return sorted(out.items())

    def _jumps(self, t: float) -> bool:
        return (self.load(t, "right") != self.load(t, "left")
                or self.speed_at(t, "right") != self.speed_at(t, "left"))

    def jump_at_start(self) -> bool:
        """Whether W or U jumps at t = 0 (a step applied at once)."""
        return not self.periodic and self._jumps(0.0)

    def extremes(self, t_stop: float) -> tuple[float, float, float, float]:
        """(min W, max W, min U, max U) over [0, t_stop] (N/m, m/s)."""
        if self.periodic:
            ph = np.linspace(0.0, 1.0, 2001)[:-1]
            w = self.periodic_load(ph)
            return float(w.min()), float(w.max()), float(self.speed), float(self.speed)
        t = np.concatenate([[0.0], self.knots[self.knots <= t_stop], [t_stop]])
        w = np.concatenate([[self.load(x, s) for x in t for s in ("left", "right")]])
        u = np.concatenate([[self.speed_at(x, s) for x in t for s in ("left", "right")]])
        return float(w.min()), float(w.max()), float(u.min()), float(u.max())


def _piecewise(t: float, knots: np.ndarray, values: np.ndarray, side: str) -> float:
    """A piecewise-linear function with jumps at repeated knots (module docstring)."""
    n = knots.size
    if n == 0:
        raise ValueError("a piecewise history needs knots")
    if side == "left":
        i = int(np.searchsorted(knots, t, "left"))
        if i < n and knots[i] == t:
            return float(values[i])
    else:
        i = int(np.searchsorted(knots, t, "right")) - 1
        if i >= 0 and knots[i] == t:
            return float(values[i])
    j = int(np.searchsorted(knots, t, "right"))
    if j == 0:
        return float(values[0])
    if j == n:
        return float(values[-1])
    t0, t1 = knots[j - 1], knots[j]
    f = (t - t0) / (t1 - t0)
    return float((1.0 - f) * values[j - 1] + f * values[j])


def _knots(rows: list[tuple[float, float, float]]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    a = np.asarray(rows, dtype=float)
    return a[:, 0].copy(), a[:, 1].copy(), a[:, 2].copy()


def step_history(W0: float, U0: float, W1: float, U1: float, start: float = 0.0,
                 duration: float | None = None) -> LoadHistory:
    """W and U jump from (W0, U0) to (W1, U1) at t = ``start`` (s) and are held.

    ``duration`` (s) is the time simulated after the step; None runs until the response settles.
    """
    t, w, u = _knots([(0.0, W0, U0), (start, W0, U0), (start, W1, U1)])
    end = None if duration is None else start + duration
    return LoadHistory("step", {"load_N_per_m": W1, "speed_m_per_s": U1, "start_s": start,
                                "duration_s": duration}, end, t, w, u)


def ramp_history(W0: float, U0: float, W1: float, U1: float, ramp_time: float, start: float = 0.0,
                 duration: float | None = None) -> LoadHistory:
    """W and U go linearly from (W0, U0) to (W1, U1) over ``ramp_time`` (s) from ``start`` (s), then held."""
    t, w, u = _knots([(0.0, W0, U0), (start, W0, U0), (start + ramp_time, W1, U1)])
    end = None if duration is None else start + ramp_time + duration
    return LoadHistory("ramp", {"load_N_per_m": W1, "speed_m_per_s": U1, "start_s": start,
                                "ramp_time_s": ramp_time, "duration_s": duration}, end, t, w, u)


def sine_history(mean: float, amplitude: float, frequency: float, cycles: int, speed: float,
                 phase: float = 0.0) -> LoadHistory:
    """W(t) = mean + amplitude·sin(2πft + phase) for ``cycles`` cycles at the constant speed (m/s).

    ``phase`` (rad) sets where the history starts, so W(0) = mean + amplitude·sin(phase).
    """
    two_pi = 2.0 * np.pi

    def w(ph: np.ndarray) -> np.ndarray:
        return mean + amplitude * np.sin(two_pi * ph + phase)

    period = 1.0 / frequency
    return LoadHistory("sine", {"mean_load_N_per_m": mean, "amplitude_N_per_m": amplitude,
                                "frequency_hz": frequency, "cycles": cycles, "phase_rad": phase,
                                "speed_m_per_s": speed}, cycles * period, periodic_load=w, speed=speed,
                       period=period, cycles=cycles)


@lru_cache(maxsize=1)
def gait_shape() -> dict:
    """The packaged walking-load shape: ``phase`` (fractions of the cycle), ``load`` (over its peak),
    ``source`` and ``note`` (module docstring; docs/transient.md)."""
    text = (resources.files("porolube") / "data" / GAIT_DATA).read_text(encoding="utf-8")
    data = json.loads(text)
    phase = np.asarray(data["phase"], dtype=float)
    load = np.asarray(data["load"], dtype=float)
    if not (phase[0] == 0.0 and np.all(np.diff(phase) > 0) and phase[-1] < 1.0 and load.max() == 1.0):
        raise ValueError(f"{GAIT_DATA}: phases must rise from 0 below 1 and the loads peak at 1")
    return {**data, "phase": phase, "load": load}


def gait_history(peak: float, period: float, cycles: int, speed: float) -> LoadHistory:
    """The walking load (:func:`gait_shape`) scaled to ``peak`` (N/m) and ``period`` (s), ``cycles``
    times, at the constant speed (m/s)."""
    from scipy.interpolate import PchipInterpolator

    shape = gait_shape()
    ph = np.concatenate([shape["phase"], [1.0]])
    ld = np.concatenate([shape["load"], [shape["load"][0]]])
    spline = PchipInterpolator(ph, ld)

    def w(x: np.ndarray) -> np.ndarray:
        return peak * spline(np.asarray(x) % 1.0)

    return LoadHistory("gait", {"peak_load_N_per_m": peak, "period_s": period, "cycles": cycles,
                                "speed_m_per_s": speed, "shape_source": shape["source"]},
                       cycles * period, periodic_load=w, speed=speed, period=period, cycles=cycles,
                       phase_kinks=tuple(float(p) for p in shape["phase"][1:]))


def start_stop_history(load: float, speed: float, ramp_time: float, dwell: float, start: float = 0.0,
                       restart: bool = False, hold: float | None = None) -> LoadHistory:
    """At constant ``load`` (N/m) the speed falls from ``speed`` (m/s) to 0 over ``ramp_time`` (s)
    from ``start`` (s), stays at 0 for ``dwell`` (s) and, with ``restart``, rises back over
    ``ramp_time`` and is held for ``hold`` (s; default the dwell)."""
    rows = [(0.0, load, speed), (start, load, speed), (start + ramp_time, load, 0.0),
            (start + ramp_time + dwell, load, 0.0)]
    end = start + ramp_time + dwell
    hold = dwell if hold is None else hold
    if restart:
        rows += [(end + ramp_time, load, speed)]
        end = end + ramp_time + hold
    t, w, u = _knots(rows)
    return LoadHistory("start_stop", {"load_N_per_m": load, "speed_m_per_s": speed, "start_s": start,
                                      "ramp_time_s": ramp_time, "dwell_s": dwell, "restart": restart,
                                      "hold_s": hold if restart else None}, end, t, w, u)


def table_history(t: np.ndarray, loads: np.ndarray, speeds: np.ndarray, source: str = "") -> LoadHistory:
    """W and U linearly interpolated between the rows of a table (s, N/m, m/s); a time given twice
    is a jump.  Before the first row the first row's values hold from t = 0; the history ends at
    the last row."""
    t = np.asarray(t, dtype=float)
    loads = np.asarray(loads, dtype=float)
    speeds = np.asarray(speeds, dtype=float)
    if t.size < 2 or t[0] < 0 or np.any(np.diff(t) < 0):
        raise UserInputError("history table: times must be ≥ 0 and non-decreasing, at least two rows")
    if t[0] > 0:
        t, loads, speeds = (np.concatenate([[0.0], t]), np.concatenate([[loads[0]], loads]),
                            np.concatenate([[speeds[0]], speeds]))
    return LoadHistory("table", {"file": source, "rows": int(t.size)}, float(t[-1]), t, loads, speeds)
