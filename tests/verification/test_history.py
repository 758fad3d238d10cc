"""Transient operation (docs/transient.md) against closed forms and the package's independent solvers.

* a rigid impermeable slider stopped under load: h_o(t) from the squeeze-film closed form
  W = −12 μ ḣ_o G(h_o), G = (L/m)³ [ln(h_i/h_o) − 2m/(h_i + h_o)], integrated exactly:
  t(h) = (12 μ L³/(m³ W)) [F(h_0) − F(h)], F(h) = (h + m) ln(h + m) − h ln h − m ln(2h + m);
* a ramped stop and restart against the ODE W = (U/U₀) W_wedge(h_o) + B(h_o)(−ḣ_o) (the
  closed-form wedge load is linear in U; SciPy's solve_ivp at rtol 1e-10);
* a +2 % load step against the creep test's C(t);
* a 0.5 % sine against the direct impedance K*(iω), amplitude and phase;
* time-step convergence (observed order), a periodic response independent of its start, and
  a ±50 % sine's harmonics.
"""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

import porolube
from porolube.film.closed_form import wedge_load, wedge_squeeze_damping
from porolube.io.case import apply_overrides, reference_case

RIGID = reference_case("rigid_nonporous")
MU, L, M = RIGID.lubricant.viscosity, RIGID.geometry.length, RIGID.geometry.tilt


def _squeeze_time(h0: float, h: float, W: float) -> float:
    """Exact time for the stopped rigid slider to go from h0 to h (s)."""
    def F(x):
        return (x + M) * np.log(x + M) - x * np.log(x) - M * np.log(2 * x + M)
    return 12 * MU * L**3 / (M**3 * W) * (F(h0) - F(h))


def _squeeze_exact(h0: float, t: np.ndarray, W: float) -> np.ndarray:
    return np.array([h0 if x <= 0 else brentq(lambda h: _squeeze_time(h0, h, W) - x, 1e-12, h0) for x in t])


def _history(case, *settings):
    return porolube.run(apply_overrides(case, list(settings))).history


def test_the_closed_form_squeeze_time_is_the_integral_of_the_squeeze_damping():
    # t(h) = ∫ B(h')/W dh' with B = 12 μ G (docs/theory.md): checked by quadrature
    from scipy.integrate import quad

    h0, h = 18.27e-6, 0.5e-6
    num, _ = quad(lambda x: wedge_squeeze_damping(x, M, L, MU) / 600.0, h, h0, epsabs=0, epsrel=1e-12, limit=200)
    assert _squeeze_time(h0, h, 600.0) == pytest.approx(num, rel=1e-10)


def test_a_stopped_rigid_slider_follows_the_squeeze_film_closed_form_to_contact():
    h = _history(RIGID, "history.kind=start_stop", "history.contact_film=0.5 um", "history.dwell=100 s")
    r = h.result
    assert r.status == "contact" and r.success
    exact = _squeeze_exact(r.h_o[0], r.t, 600.0)
    err = np.abs(r.h_o / exact - 1)
    assert err.max() <= 5e-3, err.max()       # measured 8.0e-4 (docs/validation.md)
    assert r.min_film[-1] == pytest.approx(0.5e-6, rel=2e-3)
    assert r.contact_time == pytest.approx(_squeeze_time(r.h_o[0], 0.5e-6, 600.0), rel=5e-3)
    assert np.all(r.speed[1:] == 0.0) and np.allclose(r.load, 600.0, rtol=1e-12)


def test_a_ramped_stop_and_restart_follows_the_rigid_slider_ode():
    U0, W = RIGID.operation.speed, 600.0
    h = _history(RIGID, "history.kind=start_stop", "history.ramp_time=2 s", "history.dwell=3 s",
                 "history.restart=true", "history.hold=10 s", "history.start=1 s")
    r = h.result
    assert r.status == "complete" and r.t[-1] == pytest.approx(18.0)

    def U(t):
        return np.interp(t, [0, 1, 3, 6, 8, 18], [U0, U0, 0, 0, U0, U0])

    def rhs(t, y):
        return [(wedge_load(y[0], M, L, MU, U0) * U(t) / U0 - W) / wedge_squeeze_damping(y[0], M, L, MU)]

    ode = solve_ivp(rhs, (0, 18), [r.h_o[0]], rtol=1e-10, atol=1e-16, dense_output=True, max_step=0.05)
    exact = ode.sol(r.t)[0]
    assert np.max(np.abs(r.h_o / exact - 1)) <= 2e-3   # measured 1.9e-4 (the graded film's discretisation)
    assert r.h_o.min() < 0.75 * r.h_o[0] and r.h_o[-1] > 0.99 * r.h_o[0]  # it thinned and lifted again


def _creep_vs_step(case):
    creep = porolube.run(case, ("creep",)).creep
    W = case.operation.load
    r = _history(case, "history.kind=step", f"history.load={1.02 * W}").result
    assert r.status == "settled"
    C = np.abs(r.h_o - r.h_o[0]) / (0.02 * W)
    # both series at the history's times, the creep's interpolated as log C against log t
    # (monotone cubic): C ∝ t early on, so a linear interpolation in log t would err by ~1 %
    from scipy.interpolate import PchipInterpolator

    keep = (r.t >= 1e-6) & (r.t <= creep.t[-1])
    theirs = np.exp(PchipInterpolator(np.log(creep.t[1:]), np.log(creep.C[1:]))(np.log(r.t[keep])))
    return float(np.max(np.abs(C[keep] / theirs - 1)))


def test_a_two_per_cent_step_reproduces_the_rigid_creep_test():
    assert _creep_vs_step(RIGID) <= 2e-3


@pytest.mark.slow
def test_a_two_per_cent_step_reproduces_the_flexible_creep_test():
    assert _creep_vs_step(reference_case("flexible_porous_k1e-15")) <= 2e-3   # measured 1.2e-3


def _small_sine(case, frequencies, cycles):
    W = case.operation.load
    out = []
    for f in frequencies:
        hm = _history(case, "history.kind=sine", f"history.amplitude={0.005 * W}", f"history.frequency={f}",
                      f"history.cycles={cycles}").harmonics
        out.append((hm["amplitude_ratio"] - 1, hm["phase_difference_rad"] / hm["linear_phase_rad"]))
    return np.array(out)


@pytest.mark.slow
def test_a_small_sine_on_a_rigid_pad_matches_the_direct_impedance():
    # ωτ = 0.33, 1 and 3.3 (τ = B/K = 1.05 s)
    dev = _small_sine(RIGID, (0.05, 0.15, 0.5), 4)
    assert np.all(np.abs(dev) <= 0.01), dev      # measured within 6e-4 (docs/validation.md)


@pytest.mark.slow
def test_a_small_sine_on_a_flexible_pad_matches_the_direct_impedance():
    dev = _small_sine(reference_case("flexible_porous_k1e-15"), (0.1, 1.0, 10.0), 4)
    assert np.all(np.abs(dev) <= 0.01), dev      # measured within 2.5e-4


def test_time_steps_converge_at_the_order_of_the_formula():
    # the stopped rigid slider on a fine film (its discretisation far below the time error),
    # h_o at t = 10 s against the closed form, at three tolerances
    fine = apply_overrides(RIGID, ["numerics.nx=640"])
    steps, errors = [], []
    for tol in (1e-3, 1e-4, 1e-5):
        r = _history(fine, "history.kind=start_stop", "history.dwell=10 s", f"history.time_tol={tol}").result
        exact = _squeeze_exact(r.h_o[0], np.array([10.0]), 600.0)[0]
        steps.append(r.steps)
        errors.append(abs(r.h_o[-1] / exact - 1))
    order = -np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert errors[0] > errors[1] > errors[2]
    assert 1.5 <= order <= 3.0, (steps, errors, order)   # BDF2: 2 (measured in docs/validation.md)


def test_the_periodic_response_does_not_depend_on_where_it_started():
    # the same 5 % sine started at W = mean (phase 0) and at W = mean + A (phase π/2): after the
    # transient (τ = 1.05 s) the cycles coincide at the same phase of the load
    T, n = 2.0, 8
    runs = [_history(RIGID, "history.kind=sine", "history.amplitude=30", "history.frequency=0.5",
                     f"history.cycles={n}", f"history.phase={ph}", "history.time_tol=1e-4")
            for ph in (0.0, np.pi / 2)]
    theta = np.linspace(0, 2 * np.pi, 200, endpoint=False)
    curves = []
    for h, ph in zip(runs, (0.0, np.pi / 2)):
        r = h.result
        t = ((n - 2) * 2 * np.pi + theta - ph) / (2 * np.pi / T)   # the same load phase, late in the run
        curves.append(np.interp(t, r.t, r.h_o))
        assert h.cycles_to_periodic is not None and h.cycles_to_periodic <= n
    swing = np.ptp(curves[0])
    assert np.max(np.abs(curves[0] - curves[1])) <= 1e-3 * swing


def test_a_fifty_per_cent_sine_reports_its_harmonics_and_its_distance_from_linear():
    h = _history(RIGID, "history.kind=sine", "history.amplitude=300", "history.frequency=0.5", "history.cycles=6",
                 "history.time_tol=1e-4")
    hm = h.harmonics
    a1, a2, a3 = hm["amplitude_m"]
    assert a1 > a2 > a3 > 0
    assert 0.01 < a2 / a1 < 0.1           # a real nonlinearity: measured 3.7 %
    assert hm["first_harmonic_error"] < hm["linear_distance"] < 0.1
    text = h.summary()
    assert "harmonics of h_o" in text and "from linear" in text


def test_the_series_as_arrays_and_as_a_data_frame():
    r = porolube.run(RIGID, history={"kind": "ramp", "load": "700 N/m", "ramp_time": "1 s", "duration": "2 s",
                                     "time_tol": 1e-4})
    h = r.history
    arrays = h.arrays()
    assert list(arrays)[:7] == ["t_s", "load_N_per_m", "speed_m_per_s", "h_o_m", "min_film_m", "max_pressure_Pa",
                                "friction_N_per_m"]
    assert arrays["t_s"][-1] == pytest.approx(3.0) and arrays["load_N_per_m"][-1] == pytest.approx(700.0)
    assert np.array_equal(arrays["h_o_m"], h.result.h_o)
    assert r.to_dict()["history"]["parameters"]["ramp_time_s"] == 1.0
    try:
        import pandas as pd
    except ImportError:  # pandas is optional: the error names it
        with pytest.raises(ImportError, match="pandas"):
            h.frame()
        return
    frame = h.frame()
    assert isinstance(frame, pd.DataFrame) and list(frame.columns) == list(arrays)
