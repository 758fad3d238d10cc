"""The history analysis: a case's ``[history]`` run, and what a designer reads from it.

``history_analysis(model, case)`` builds the load and speed history from the case
(:func:`load_history`), starts from the steady state at W(0⁻), U(0⁻), runs it
(:func:`porolube.coupled.history.run_history`) and reduces the series:

* the smallest minimum film and when it happened, the contact time (None if never), the
  peak pressure;
* for periodic loads, the number of cycles until the response repeats (h_o over a cycle
  within ``periodic_tol`` × its swing of the cycle before) and the last cycle's extremes;
* for a sine, the first three harmonics of h_o over the last cycle (a linear drift removed
  with them) beside the linear prediction −ΔW/K*(iω) of the direct impedance at the mean
  load, and the distance between the two.

It writes no file (:mod:`porolube.io.outputs` does).  ``HistoryAnalysis.arrays()`` and
``.frame()`` (pandas, optional) give the series.

References
----------
docs/transient.md; docs/theory.md ("Frequency domain").
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Callable

import numpy as np

from porolube.coupled.bearing import Scales
from porolube.coupled.history import HistoryInterrupted, HistoryOptions, HistoryResult, run_history
from porolube.coupled import history_load as hl
from porolube.coupled.history_steppers import FlexibleHistoryStepper, RigidHistoryStepper, StepState
from porolube.errors import UserInputError
from porolube.io.names import total_key, total_keys
from porolube.pad.stepping import StepRule

__all__ = ["HistoryAnalysis", "history_analysis", "load_history", "DEFAULT_HISTORY_TIME_TOL", "series_columns"]

#: history.time_tol when unset, per pad kind (docs/validation.md, "Transient operation")
DEFAULT_HISTORY_TIME_TOL = {"rigid": 1e-5, "flexible": 1e-4}
#: harmonics of a sine's response reported
HARMONICS = 3
#: phase samples per cycle for the periodicity test and the harmonics
PHASE_SAMPLES = 256


def load_history(case, case_dir: str | Path | None = None) -> hl.LoadHistory:
    """The :class:`porolube.coupled.history_load.LoadHistory` of ``case.history``.

    Parameters
    ----------
    case : Case — with ``history.kind`` other than "none"
    case_dir : path, optional — the case file's folder: a relative ``history.file`` is looked
        for in the working folder, then there

    Raises
    ------
    UserInputError — no history, or a bad table file (the message names the file and line)
    """
    h, op = case.history, case.operation
    W, U = op.load, op.speed
    speed = U if h.speed is None else h.speed
    if h.kind == "none":
        raise UserInputError("history.kind is \"none\": set history.kind to run a history")
    if h.kind == "step":
        return hl.step_history(W, U, W if h.load is None else h.load, speed, h.start, h.duration)
    if h.kind == "ramp":
        return hl.ramp_history(W, U, W if h.load is None else h.load, speed, h.ramp_time, h.start, h.duration)
    if h.kind == "sine":
        mean = W if h.mean_load is None else h.mean_load
        return hl.sine_history(mean, h.amplitude, h.frequency, h.cycles, speed, h.phase)
    if h.kind == "gait":
        return hl.gait_history(W if h.peak_load is None else h.peak_load, h.period, h.cycles, speed)
    if h.kind == "start_stop":
        return hl.start_stop_history(W if h.load is None else h.load, speed, h.ramp_time or 0.0, h.dwell, h.start,
                                     h.restart, h.hold)
    from porolube.io.history_case import read_history_table

    path = Path(h.file)
    if not path.is_absolute() and not path.exists() and case_dir is not None and (Path(case_dir) / path).exists():
        path = Path(case_dir) / path
    t, loads, speeds, shown = read_history_table(path)
    if t.size > h.max_steps:
        raise UserInputError(f"history.max_steps: the table {h.file} has {t.size} rows, each a step at least, above "
                             f"history.max_steps = {h.max_steps} (raise it), got {h.max_steps}")
    if not (loads[0] > 0 and speeds[0] > 0):
        raise UserInputError(f"history.file {h.file}: the first row must have a load > 0 and a speed > 0 (the "
                             f"steady state the history starts from), got {loads[0]:g} N/m, {speeds[0]:g} m/s")
    return hl.table_history(t, loads, speeds, source=h.file)


def series_columns(r: HistoryResult, finite: bool = False) -> dict[str, np.ndarray]:
    """history.csv's columns (names from :mod:`porolube.io.names`) of a history run; ``finite``: a finite
    pad's, whose load and friction are forces (N) and whose flows are m³/s."""
    cols = {"t_s": r.t, "load_N_per_m": r.load, "speed_m_per_s": r.speed, "h_o_m": r.h_o, "min_film_m": r.min_film,
            "max_pressure_Pa": r.max_pressure, "friction_N_per_m": r.friction}
    if r.porous:
        cols["leakage_m2_per_s"] = r.leakage
        if r.pore_load_share is not None:
            cols["pore_load_share"] = r.pore_load_share
    cols |= {"inlet_flow_m2_per_s": r.inlet_flow, "outlet_flow_m2_per_s": r.outlet_flow}
    return {total_key(k): v for k, v in cols.items()} if finite else cols



@dataclass(frozen=True, eq=False)
class HistoryAnalysis:
    """A history run and what it comes to (module docstring).

    Attributes
    ----------
    result : HistoryResult — the series
    history : LoadHistory
    cycles_to_periodic : int or None — cycles until h_o repeats within ``periodic_tol`` (periodic loads)
    last_cycle : dict or None — extremes of the last complete cycle (unit-suffixed keys)
    harmonics : dict or None — a sine's response harmonics and the linear prediction
    snapshots : tuple of int — indices of the states drawn and written as snapshots
    time_tol : float — the tolerance used
    """

    result: HistoryResult
    history: Any
    cycles_to_periodic: int | None = None
    last_cycle: dict | None = None
    harmonics: dict | None = None
    snapshots: tuple[int, ...] = ()
    time_tol: float = 0.0
    start_state: Any = field(default=None, repr=False)
    #: a finite pad's run: loads and friction in N, flows in m³/s, the profiles along the mid-width section
    finite: bool = False

    @property
    def status(self) -> str:
        return self.result.status

    def arrays(self) -> dict[str, np.ndarray]:
        """The series as arrays, keyed by history.csv's column names."""
        return series_columns(self.result, self.finite)

    def frame(self):
        """The series as a pandas DataFrame (pandas is optional: ImportError names it)."""
        try:
            import pandas as pd
        except ImportError:  # pragma: no cover - pandas is installed with the package's extras
            raise ImportError("HistoryAnalysis.frame() needs pandas (pip install pandas); arrays() needs nothing")
        return pd.DataFrame(self.arrays())

    def summary(self) -> str:
        """One line: kind, status, smallest film and when, contact time, harmonics against linear."""
        r = self.result
        low, at = r.minimum
        parts = [f"history {self.history.kind}: {r.status}", f"min film {low * 1e6:.4g} µm at t = {at:.4g} s"]
        if r.contact_time is not None:
            parts.append(f"contact at t = {r.contact_time:.5g} s")
        if self.cycles_to_periodic is not None:
            parts.append(f"periodic after {self.cycles_to_periodic} cycles")
        hm = self.harmonics
        if hm is not None:
            amp = hm["amplitude_m"]
            parts.append("harmonics of h_o " + ", ".join(f"{a * 1e9:.4g}" for a in amp) + " nm")
            if hm.get("linear_distance") is not None:
                parts.append(f"first harmonic {100 * hm['first_harmonic_error']:.3g} % from linear, "
                             f"response {100 * hm['linear_distance']:.3g} % from linear")
        return "; ".join(parts)

    def to_dict(self) -> dict:
        """result.json["history"]: the run's scalars, the kind's parameters and the analysis."""
        d = self.result.to_dict()
        d["parameters"] = self.history.parameters
        d["time_tol"] = self.time_tol
        d["cycles_to_periodic"] = self.cycles_to_periodic
        if self.last_cycle is not None:
            d["last_cycle"] = self.last_cycle
        if self.harmonics is not None:
            d["harmonics"] = self.harmonics
        return total_keys(d) if self.finite else d


def _as_start(bearing, steady, load, speed) -> StepState:
    """The steady state as the run's first record (dt = 0)."""
    from porolube.film.reynolds import face_flux, shear_force

    b = replace(bearing, film=replace(bearing.film, speed=speed))
    q = face_flux(steady.P, steady.h, b.grid, b.film)
    u_y = getattr(steady, "u_y", np.zeros_like(steady.h))
    leak = getattr(steady, "leak", None)
    if leak is None:
        leak = b.leakage(steady.P) if hasattr(b, "leakage") else np.zeros_like(steady.h)
    return StepState(dt=0.0, rule=StepRule.euler(1.0), load=load, speed=speed, h_o=float(steady.h_o), x=b.grid.x,
                     P=steady.P, h=steady.h, u_y=np.asarray(u_y), leak=np.asarray(leak),
                     friction=shear_force(steady.P, steady.h, b.grid, b.film), inlet_flow=float(q[0]),
                     outlet_flow=float(q[-1]), iterations=0, factorizations=0)


def history_analysis(model, case, *, steady=None, case_dir=None,
                     progress: Callable[[float], None] | None = None) -> HistoryAnalysis:
    """Run ``case.history`` on ``model`` and analyse it (module docstring).

    Parameters
    ----------
    model : RigidModel or FlexibleModel — the case's bearing model
    case : Case
    steady : SteadyResult, optional — the model's steady state at the case's load and speed
        (reused when the history starts there)
    case_dir : path, optional — where a relative table file is looked for besides the working folder
    progress : callable, optional — called with each accepted time (s)

    Returns
    -------
    HistoryAnalysis

    Raises
    ------
    UserInputError — a bad history (a table file, a load the bearing cannot start from)
    ConvergenceError — no steady state at the history's start
    HistoryInterrupted — SIGINT or SIGTERM; ``.partial`` holds the series so far
    """
    from porolube.coupled.flexible_steady import solve_flexible_steady
    from porolube.coupled.steady import solve_steady

    history = load_history(case, case_dir)
    num, hc = case.numerics, case.history
    kind = case.pad.kind
    W0, U0 = history.initial
    t_stop = history.t_end if history.t_end is not None else 1e300
    _, W_max, _, U_max = history.extremes(min(t_stop, 1e12))
    tol = hc.time_tol if hc.time_tol is not None else DEFAULT_HISTORY_TIME_TOL[kind]
    bearing = model.bearing
    b0 = replace(bearing, film=replace(bearing.film, speed=U0))
    finite = getattr(model, "finite_width", False)
    if finite:  # a finite flexible pad (docs/finite-width.md, "Histories")
        from porolube.coupled.flexible_width_history import finite_start

        system, start = finite_start(model, case, W0, U0, W_max, U_max, steady)
        max_order = 3
    elif kind == "rigid":
        # the starting steady state on the history's own film nodes (graded to the outlet)
        h_guess = solve_steady(b0, W0, tol=num.newton_tol, max_iter=num.max_newton).h_o
        W_ref = max(W_max, W0)
        scales = Scales(pressure=W_ref / bearing.length, height=h_guess, flux=max(U_max, U0) * h_guess, load=W_ref)
        system = RigidHistoryStepper(b0, h_guess, num.nx, permeability=case.pad.permeability,
                                     pad_height=case.geometry.pad_height, ny=num.ny, first_dy=num.first_dy,
                                     scales=scales, newton_tol=num.newton_tol, max_newton=num.max_newton)
        st = system.start_steady(W0)
        start = replace(_as_start(system.bearing, st, W0, U0), pore_load_share=system.pore_load_share(st.P, W0))
        max_order = 2
    else:
        if steady is not None and W0 == case.operation.load and U0 == case.operation.speed:
            st = steady
        else:
            st = solve_flexible_steady(b0, W0, tol=num.newton_tol, max_iter=num.max_newton)
        W_ref = max(W_max, W0)
        scales = Scales(pressure=W_ref / bearing.length, height=st.h_o, flux=max(U_max, U0) * st.h_o, load=W_ref)
        system = FlexibleHistoryStepper(b0, st, scales=scales, newton_tol=num.newton_tol, max_newton=num.max_newton)
        start = _as_start(b0, st, W0, U0)
        max_order = 1 if bearing.pad.step_method == "direct" else 3
    from porolube.io.ranges import creep_end, plane_slider_time

    end = creep_end(case)
    t_max = end if end is not None else 1e4 * plane_slider_time(case)
    options = HistoryOptions(
        t_start=num.t_start, time_tol=tol, newton_tol=num.newton_tol, max_newton=num.max_newton,
        max_steps=hc.max_steps, max_step=history.period / hc.steps_per_cycle if history.periodic else np.inf,
        contact_film=hc.contact_film, settle_tol=1e-4, t_max=t_max, max_order=max_order)
    result = run_history(system, start, history, options, porous=bool(case.pad.porous), progress=progress)
    return replace(_analyse(model, case, history, result, tol, start), finite=finite)


def _cycles(result: HistoryResult, history, tol: float) -> tuple[int | None, dict | None]:
    """Cycles until h_o repeats, and the last complete cycle's extremes."""
    T = history.period
    n_done = int(np.floor(result.t[-1] / T + 1e-9))
    if n_done < 1:
        return None, None
    ph = (np.arange(PHASE_SAMPLES) + 0.5) / PHASE_SAMPLES
    per = [np.interp((c + ph) * T, result.t, result.h_o) for c in range(n_done)]
    repeat = None
    for c in range(1, n_done):
        swing = float(np.ptp(per[c]))
        if swing > 0 and np.max(np.abs(per[c] - per[c - 1])) <= tol * swing:
            repeat = c + 1
            break
    c = n_done - 1
    sel = (result.t >= c * T * (1 - 1e-12)) & (result.t <= (c + 1) * T * (1 + 1e-12))
    last = {"cycle": n_done, "min_film_m": float(result.min_film[sel].min()),
            "min_film_time_s": float(result.t[sel][np.argmin(result.min_film[sel])]),
            "min_h_o_m": float(result.h_o[sel].min()), "max_h_o_m": float(result.h_o[sel].max()),
            "max_pressure_Pa": float(result.max_pressure[sel].max()),
            "max_friction_N_per_m": float(result.friction[sel].max())}
    return repeat, last


def _harmonics(model, case, history, result: HistoryResult) -> dict | None:
    """The last cycle's harmonics of h_o against −ΔW/K*(iω) at the mean load (module docstring)."""
    p = history.parameters
    T, w = history.period, 2 * np.pi * p["frequency_hz"]
    n_done = int(np.floor(result.t[-1] / T + 1e-9))
    if n_done < 1:
        return None
    c = n_done - 1
    ts = (c + (np.arange(PHASE_SAMPLES) + 0.5) / PHASE_SAMPLES) * T
    from scipy.interpolate import CubicSpline

    keep = np.concatenate([[True], np.diff(result.t) > 0])
    h = CubicSpline(result.t[keep], result.h_o[keep])(ts)
    tm = ts - ts.mean()
    cols = [np.ones_like(ts), tm / T] + [f(n * w * ts) for n in range(1, 9) for f in (np.cos, np.sin)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), h, rcond=None)
    H = np.array([coef[2 + 2 * (n - 1)] - 1j * coef[3 + 2 * (n - 1)] for n in range(1, HARMONICS + 1)])
    # phases relative to the load's first harmonic: W − W̄ = Re(−i A e^{iφ} e^{iωt})
    load_phasor = -1j * p["amplitude_N_per_m"] * np.exp(1j * p["phase_rad"])
    out = {"frequency_hz": p["frequency_hz"], "cycle": n_done, "mean_h_o_m": float(coef[0]),
           "drift_m_per_cycle": float(coef[1]),
           "amplitude_m": [float(abs(z)) for z in H],
           "phase_rad": [float(np.angle(z / (load_phasor / abs(load_phasor)) ** (n + 1)))
                         for n, z in enumerate(H)]}
    try:
        K = _impedance_at_mean(model, case, history, w)
    except Exception as exc:  # noqa: BLE001 - the harmonics stand without the prediction
        out["linear_prediction_error"] = str(exc)[:200]
        return out
    H_lin = -load_phasor / K
    out |= {"impedance_storage_N_per_m2": float(K.real), "impedance_loss_N_per_m2": float(K.imag),
            "linear_amplitude_m": float(abs(H_lin)),
            "linear_phase_rad": float(np.angle(H_lin / (load_phasor / abs(load_phasor)))),
            "first_harmonic_error": float(abs(H[0] - H_lin) / abs(H_lin)),
            "amplitude_ratio": float(abs(H[0]) / abs(H_lin)),
            "phase_difference_rad": float(np.angle(H[0] / H_lin))}
    lin = coef[0] + np.real(H_lin * np.exp(1j * w * ts))
    out["linear_distance"] = float(np.sqrt(np.mean((h - lin) ** 2)) / abs(H_lin))
    return out


def _impedance_at_mean(model, case, history, omega: float) -> complex:
    """K*(iω) (N/m²) of the bearing linearised at the sine's mean load and speed."""
    from porolube.coupled.harmonic import linearise_flexible, linearise_rigid

    p = history.parameters
    b = replace(model.bearing, film=replace(model.bearing.film, speed=p["speed_m_per_s"]))
    num = case.numerics
    if getattr(model, "finite_width", False):  # N/m, the pad's total
        from porolube.coupled.flexible_width import flexible_width_linearise, solve_flexible_width_steady

        st = solve_flexible_width_steady(b, p["mean_load_N_per_m"], tol=num.newton_tol, max_iter=num.max_newton)
        system = flexible_width_linearise(b, st)
    elif case.pad.kind == "rigid":
        from porolube.coupled.steady import solve_steady

        st = solve_steady(b, p["mean_load_N_per_m"], tol=num.newton_tol, max_iter=num.max_newton)
        system = linearise_rigid(b, st)
    else:
        from porolube.coupled.flexible_steady import solve_flexible_steady

        st = solve_flexible_steady(b, p["mean_load_N_per_m"], tol=num.newton_tol, max_iter=num.max_newton)
        system = linearise_flexible(b, st)
    return complex(np.asarray(system.impedance(np.array([1j * omega])))[0])


def _snapshots(result: HistoryResult) -> tuple[int, ...]:
    """States to draw: the smallest film, the highest pressure, the end (distinct, in time order)."""
    picks = {int(np.argmin(result.min_film)), int(np.argmax(result.max_pressure)), result.t.size - 1}
    return tuple(sorted(picks))


def _analyse(model, case, history, result: HistoryResult, tol: float, start) -> HistoryAnalysis:
    repeat = last = harm = None
    if history.periodic:
        repeat, last = _cycles(result, history, case.history.periodic_tol)
        if history.kind == "sine":
            harm = _harmonics(model, case, history, result)
    return HistoryAnalysis(result=result, history=history, cycles_to_periodic=repeat, last_cycle=last,
                           harmonics=harm, snapshots=_snapshots(result), time_tol=tol, start_state=start)


def interrupted_analysis(exc: HistoryInterrupted, case, tol: float = 0.0) -> HistoryAnalysis:
    """The analysis of an interrupted run: its series as computed, marked interrupted."""
    r = exc.partial
    return HistoryAnalysis(result=r, history=r.history, snapshots=_snapshots(r), time_tol=tol)
