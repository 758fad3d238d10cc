"""Validation study: the non-monotone creep of saturated porous pads (issue 10, item 4).

    .venv/bin/python benchmarks/nonmonotone_creep.py study [a|b] [--meshes 20x6,40x12,80x24] [--tols 1e-3]
    .venv/bin/python benchmarks/nonmonotone_creep.py mechanism [a|b] [--mesh 40x12]
    .venv/bin/python benchmarks/nonmonotone_creep.py limits [--mesh 40x12]

The two operating points of the issue, on the reference case file with overrides:

* (a) E0 = 1 MPa, k = 1e-15 m², W = 100 N/m;
* (b) E0 = 15 MPa, k = 1e-16 m², W = 1200 N/m.

``study`` runs the creep test on each mesh (and time_tol) and prints the peak of C(t), the
minimum after it, the depth of the dip (C_peak − C_min)/C_peak, the final value and the
independent steady-state value ΔW⁻¹(h_o(W) − h_o(W + ΔW)) from two steady solves.

``mechanism`` replays the creep on one mesh with the step sequence the creep test chose,
keeping the film and pad at chosen times, and prints (docs/validation.md, "Non-monotone
creep of saturated porous pads"):

* the steady film and pad surface, and the increments of the surface displacement, film
  pressure and film thickness at 10 s, the peak, the minimum and the end;
* over time: C against the quasi-static C of the film alone on the frozen pad shape, the
  surface's volume change, the deflection at 0.25 L and 0.9 L, the centre of pressure and
  the share of the load near the outlet; the pore pressure inside the pad;
* the film's load at fixed h_o on the pad shapes at the peak and at the end, zone by zone,
  and the film's load sensitivity to its thickness per zone;
* the undrained-relaxed and drained-relaxed limits of the compliance;
* K*(iω) as ω → 0 against the steady-state slope, and the inverted compliance of the
  linearised bearing at the peak and at the minimum (the dip is linear response).

``limits`` prints the undrained-relaxed and drained-relaxed compliances for the issue's two
points and the reference cases: the creep can fall only where the first exceeds the second.

Long computations: run under ``nice -n 10`` on the shared machine.
"""
from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
BASE = ROOT / "cases" / "flexible_porous_k1e-15.toml"

#: the issue's two operating points, as --set overrides of the reference case
POINTS = {
    "a": ['pad.youngs_modulus="1 MPa"', 'pad.permeability="1e-15 m^2"', 'operation.load="100 N/m"'],
    "b": ['pad.youngs_modulus="15 MPa"', 'pad.permeability="1e-16 m^2"', 'operation.load="1200 N/m"'],
}
#: what the issue reports for them (its independent Taylor–Hood code)
ISSUE = {
    "a": "C peaks at 3.70e-8 m²/N near 59 s, falls 15.8 % to a minimum near 3e3 s, settles at 3.23e-8",
    "b": "falls 19.0 % after a peak near 90 s",
}


def point_case(point: str, nx: int, ny: int, extra=()):
    """The case of operating point ``point`` ("a", "b", or a reference-case file stem) on an nx × ny mesh."""
    from porolube.io.case import load_case

    path = BASE if point in POINTS else ROOT / "cases" / f"{point}.toml"
    return load_case(path, [*POINTS.get(point, []), f"numerics.nx={nx}", f"numerics.ny={ny}", *extra])


@dataclasses.dataclass(frozen=True)
class DipMetrics:
    """Peak, dip and end of a creep compliance C(t) (m²/N; times in s)."""

    peak: float
    t_peak: float
    peak_refined: float
    t_peak_refined: float
    minimum: float
    t_minimum: float
    final: float
    t_final: float

    @property
    def dip(self) -> float:
        """(C_peak − C_min)/C_peak, the fall after the maximum (dimensionless)."""
        return (self.peak - self.minimum) / self.peak


def dip_metrics(t: np.ndarray, C: np.ndarray) -> DipMetrics:
    """The sampled maximum, the smallest value after it and the last value of C(t).

    The peak is also refined by a parabola in ln t through the sample at the maximum and
    its neighbours (the steps there are several seconds long).
    """
    i = int(np.argmax(C))
    j = i + int(np.argmin(C[i:]))
    pk, tp = float(C[i]), float(t[i])
    if 0 < i < C.size - 1:
        x = np.log(t[i - 1:i + 2])
        a, b, c = np.polyfit(x, C[i - 1:i + 2], 2)
        if a < 0:
            xm = -b / (2 * a)
            pk, tp = float(c - b * b / (4 * a)), float(np.exp(xm))
    return DipMetrics(float(C[i]), float(t[i]), pk, tp, float(C[j]), float(t[j]), float(C[-1]), float(t[-1]))


def secant_compliance(model, steady) -> float:
    """ΔW⁻¹ (h_o(W) − h_o(W + ΔW)) from two independent steady solves (m²/N)."""
    dW = model.case.load_step
    after = model.steady(steady.load + dW)
    return float((steady.h_o - after.h_o) / dW)


# ----------------------------------------------------------------------------- study


def study(points, meshes, tols) -> None:
    from porolube.coupled.models import model_for

    for point in points:
        print(f"\n== point ({point}): {' '.join(POINTS[point])}\n   issue: {ISSUE[point]}")
        print(f"{'mesh':>8} {'time_tol':>8} {'h_o um':>9} {'C_peak':>10} {'t_peak':>7} {'C_pk(ref)':>10} "
              f"{'t_pk(ref)':>9} {'C_min':>10} {'t_min':>8} {'dip %':>7} {'C_end':>10} {'t_end':>8} "
              f"{'C_steady':>10} {'steps':>5} {'wall s':>6}", flush=True)
        for nx, ny in meshes:
            for tol in tols:
                t0 = time.perf_counter()
                case = point_case(point, nx, ny, [f"numerics.time_tol={tol}"])
                model = model_for(case)
                steady = model.steady()
                creep = model.creep(steady)
                m = dip_metrics(creep.t, creep.C)
                c_ss = secant_compliance(model, steady)
                print(f"{nx:>3}x{ny:<4} {tol:>8.0e} {steady.h_o * 1e6:9.5f} {m.peak:10.4e} {m.t_peak:7.1f} "
                      f"{m.peak_refined:10.4e} {m.t_peak_refined:9.1f} {m.minimum:10.4e} {m.t_minimum:8.3g} "
                      f"{100 * m.dip:7.2f} {m.final:10.4e} {m.t_final:8.2g} {c_ss:10.4e} {creep.steps:5d} "
                      f"{time.perf_counter() - t0:6.0f}" + ("" if creep.success else f"  ({creep.message})"),
                      flush=True)


# ----------------------------------------------------------------------------- mechanism


@dataclasses.dataclass(frozen=True)
class Snapshot:
    """The film and the pad surface at one accepted creep step.

    t (s), h_o (m); x, u_y, P, h, hdot, leak nodal (m, m, Pa, m, m/s, m²/s); p the pore
    pressure on the pad mesh vertices (Pa).
    """

    t: float
    h_o: float
    u_y: np.ndarray
    P: np.ndarray
    h: np.ndarray
    hdot: np.ndarray
    leak: np.ndarray
    p: np.ndarray


def replay(model, steady, creep, keep: set[int]) -> dict[int, Snapshot]:
    """Redo the creep test's accepted steps (the same Δt sequence) and keep the steps in ``keep``.

    Each step is the creep test's: the pad's one-step affine map and one Newton solve of
    the condensed film–pad system, then the pad advanced with the converged pressure.  The
    replayed h_o is compared with the creep's by the caller.
    """
    from porolube.coupled.bearing import bearing_scales
    from porolube.coupled.flexible import ROUNDOFF_SAFETY, coupled_system
    from porolube.coupled.newton import newton_solve

    bearing = model.bearing
    pad = bearing.pad
    load = steady.load + creep.delta_W
    scales = bearing_scales(bearing, load, steady.h_o)
    V_max = float(np.max(bearing.grid.volume[1:-1]))
    state, P_int, h_o, h_film = steady.pad_state, steady.P[1:-1].copy(), steady.h_o, steady.h.copy()
    out = {}
    for j in range(1, creep.t.size):
        dt = float(creep.t[j] - creep.t[j - 1])
        op = pad.interface_operator(state, dt)

        def ev(P_, h_, op=op, dt=dt, h_start=h_film):
            return coupled_system(bearing, op, P_, h_, load, scales, dt=dt, h_prev=h_start)

        # the creep test's tolerance: its newton_tol, floored by the squeeze term's round-off
        tol = max(model.numerics.newton_tol, ROUNDOFF_SAFETY * np.finfo(float).eps * float(np.max(h_film)) * V_max
                  / (dt * scales.flux))
        P_int, h_o, s, rep = newton_solve(ev, P_int, h_o, scales, tol=tol, max_iter=50)
        if not rep.success:
            raise RuntimeError(f"replay: step {j} at t = {creep.t[j]:.3g} s did not converge ({rep.message})")
        state, _ = pad.step(state, dt, s.P)
        if j in keep:
            out[j] = Snapshot(float(creep.t[j]), float(h_o), s.u_y.copy(), s.P.copy(), s.h.copy(),
                              (s.h - h_film) / dt, s.leak.copy(), np.asarray(state.p).copy())
        h_film = s.h
    return out


def film_sensitivities(bearing, P, h):
    """dW/dh_j, dW/dḣ_j, dW/dL_j of the film at fixed P boundary values (N/m per unit of each).

    W = vᵀP with R(P, h, ḣ, L) = 0, so dW = −vᵀ R_P⁻¹ (R_h δh + R_ḣ δḣ + R_L δL).
    """
    from porolube.film.reynolds import film_jacobian

    jac = film_jacobian(P, h, bearing.grid, bearing.film)
    v = bearing.grid.volume[1:-1]
    y = np.linalg.solve(jac.dP.toarray().T, v)  # adjoint: R_Pᵀ y = v
    return -(jac.dh.T @ y), -(jac.dhdot.T @ y), -(jac.dleak.T @ y)


def film_load_on(bearing, h, hdot, leak) -> tuple[float, np.ndarray]:
    """∫P dx (N/m) and P (Pa) of the film on a prescribed h, ḣ and leakage: R is affine in P."""
    from porolube.film.reynolds import film_jacobian, film_load, film_residual

    n = bearing.grid.n_nodes
    zero = np.zeros(n)
    R0 = film_residual(zero, h, hdot, leak, bearing.grid, bearing.film)
    A = film_jacobian(zero, h, bearing.grid, bearing.film).dP.toarray()
    P = np.zeros(n)
    P[1:-1] = np.linalg.solve(A, -R0)
    return film_load(P, bearing.grid), P


def overshoot_integral(t: np.ndarray, C: np.ndarray) -> float:
    """∫₀^∞ (C(∞) − C(t)) dt (m²·s/N) by the trapezoidal rule on the samples, C(∞) = the last sample.

    In the Laplace domain C(∞)/s − C(s) = (1/K*(0) − 1/K*(s))/s → B_0/K² as s → 0, where
    K*(iω) = K + iωB_0 + O(ω²): the integral is the low-frequency damping over K², and it is
    negative when the creep spends more of its time above its final value than below.
    """
    return float(np.trapezoid(C[-1] - C, t))


def harmonic_band_loss(system) -> tuple[float, float, float]:
    """(min K′ (N/m²), smallest and largest ω (rad/s) with K″ < 0, or 0, 0) on the band of ``porolube run``."""
    from porolube.rheology.spectrum import default_omega

    om = default_omega()
    k = system.impedance(1j * om)
    neg = om[k.imag < 0]
    return float(k.real.min()), float(neg.min()) if neg.size else 0.0, float(neg.max()) if neg.size else 0.0


def frozen_film_height(bearing, u_y, leak, load, h_guess) -> float:
    """h_o (m) at which the film alone, on the frozen surface ``u_y`` and leakage, carries ``load`` (N/m)."""
    from scipy.optimize import brentq

    zero = np.zeros_like(u_y)

    def excess(h_o):
        return film_load_on(bearing, bearing.slider_gap(h_o) - u_y, zero, leak)[0] - load

    lo, hi = 0.98 * h_guess, 1.02 * h_guess
    while excess(lo) < 0:
        lo = h_guess - 2 * (h_guess - lo)
    while excess(hi) > 0:
        hi = h_guess + 2 * (hi - h_guess)
    return float(brentq(excess, lo, hi, xtol=1e-9 * h_guess, rtol=1e-14))


def film_stiffness(bearing, h, leak) -> float:
    """−dW/dh_o of the film alone on a frozen film shape ``h`` (m) and leakage (N/m²), by a central difference."""
    zero = np.zeros_like(h)
    d = 1e-4 * float(h[-1])
    return -(film_load_on(bearing, h + d, zero, leak)[0] - film_load_on(bearing, h - d, zero, leak)[0]) / (2 * d)


def undrained_relaxed_compliance(model, steady) -> float:
    """1/K of the bearing about its drained steady state with the pad's increment undrained.

    The increment's pad response is that of the same pad with k = 0 (the mixture cannot
    change volume; fully relaxed skeleton G∞): the limit of the creep at times after the
    Prony relaxation (≫ 7.7 s) and before any drainage.  The film keeps the porous pad's
    slip length; the base state (film, deflection, leakage) is the drained steady state.
    """
    from porolube.coupled.bearing import bearing_scales
    from porolube.coupled.flexible import coupled_system
    from porolube.pad.poroviscoelastic import PoroviscoelasticPad
    from porolube.pad.records import InterfaceOperator

    bearing = model.bearing
    pad = bearing.pad
    sealed = PoroviscoelasticPad(pad.pad_mesh, dataclasses.replace(pad.material, permeability=0.0),
                                 operators=pad.ops)
    A = sealed.steady_operator().matrix
    base = np.concatenate([steady.u_y, -steady.leak])
    op = InterfaceOperator(A, base - A @ steady.P, float("inf"), "steady")
    # −dW/dh_o of the condensed steady system with that operator, as flexible_linear_coefficients
    sc = bearing_scales(bearing, steady.load, steady.h_o)
    s = coupled_system(bearing, op, steady.P[1:-1], steady.h_o, steady.load, sc)
    n = s.J.shape[0] - 1
    dP = -np.linalg.solve(s.J[:n, :n], s.J[:n, n]) * sc.pressure / sc.height
    return -1.0 / float(bearing.grid.volume[1:-1] @ dP)


def mechanism(point: str, nx: int, ny: int) -> None:
    from porolube.coupled.harmonic import inverted_compliance, linearise_flexible
    from porolube.coupled.models import model_for
    from porolube.film.reynolds import load_centre

    t0 = time.perf_counter()
    case = point_case(point, nx, ny)
    model = model_for(case)
    bearing = model.bearing
    steady = model.steady()
    creep = model.creep(steady)
    m = dip_metrics(creep.t, creep.C)
    dW, W = creep.delta_W, steady.load
    print(f"point ({point}) on {nx} x {ny}: h_o = {steady.h_o * 1e6:.5f} um, creep {creep.message}; "
          f"{time.perf_counter() - t0:.0f} s")
    print(f"  C peak {m.peak:.4e} at {m.t_peak:.1f} s, minimum {m.minimum:.4e} at {m.t_minimum:.3g} s, "
          f"dip {100 * m.dip:.2f} %, final {m.final:.4e}")

    t = creep.t
    wanted = [1e-4, 1e-2, 1.0, 10.0, m.t_peak, 300.0, m.t_minimum, 1e4, 1e5, t[-1]]
    keep = sorted({int(np.argmin(np.abs(np.log(t[1:] / w)))) + 1 for w in wanted})
    j_peak = int(np.argmax(creep.C))
    j_min = j_peak + int(np.argmin(creep.C[j_peak:]))
    keep = sorted(set(keep) | {j_peak, j_min, t.size - 1})
    snaps = replay(model, steady, creep, set(keep))
    worst = max(abs(snaps[j].h_o - creep.h_o[j]) / creep.D[j] for j in keep)
    print(f"  replay: h_o equals the creep's to {worst:.1e} of D at the kept steps")

    x, Lx = bearing.grid.x, bearing.length
    v = bearing.grid.volume
    sp, se = snaps[j_peak], snaps[t.size - 1]
    j10 = min(keep, key=lambda j: abs(np.log(t[j] / 10.0)))
    cols = [("10 s", snaps[j10]), ("peak", sp), ("minimum", snaps[j_min]), ("end", se)]
    at = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 0.98, 0.99, 1.0]
    idx = [int(np.argmin(np.abs(x - f * Lx))) for f in at]
    print("\n  steady state at W and the increments after the step (du = u_y(t) - u_y(steady), nm, "
          "negative = the surface sinks; dP in Pa)")
    print(f"  {'x/L':>5} {'u_y um':>9} {'h um':>8} {'P kPa':>8} " + " ".join(f"{'du ' + n:>11}" for n, _ in cols)
          + f" {'dP peak':>9} {'dP end':>9} {'dh peak':>9} {'dh end':>9}")
    for f, i in zip(at, idx):
        print(f"  {x[i] / Lx:5.3f} {steady.u_y[i] * 1e6:9.3f} {steady.h[i] * 1e6:8.4f} {steady.P[i] / 1e3:8.3f} "
              + " ".join(f"{(s.u_y[i] - steady.u_y[i]) * 1e9:11.2f}" for _, s in cols)
              + f" {sp.P[i] - steady.P[i]:9.2f} {se.P[i] - steady.P[i]:9.2f}"
              + f" {(sp.h[i] - steady.h[i]) * 1e9:9.2f} {(se.h[i] - steady.h[i]) * 1e9:9.2f}")

    print("\n  over time: C, the quasi-static C of the film alone on the frozen pad shape and leakage "
          "(dh/dt = 0), the surface's volume change, the centre of pressure")
    print(f"  {'t s':>9} {'C':>10} {'C frozen':>10} {'vol du m2':>10} {'|du| m2':>10} {'du .25L':>9} "
          f"{'du .9L':>9} {'xc/L':>7} {'load x>.9L':>10}")
    for j in keep:
        s = snaps[j]
        du = s.u_y - steady.u_y
        h_qs = frozen_film_height(bearing, s.u_y, s.leak, steady.load + dW, s.h_o)
        out = x > 0.9 * Lx
        print(f"  {s.t:9.3g} {creep.C[j]:10.4e} {(steady.h_o - h_qs) / dW:10.4e} {float(v @ du):10.3e} "
              f"{float(v @ np.abs(du)):10.3e} {np.interp(0.25 * Lx, x, du) * 1e9:9.2f} "
              f"{np.interp(0.9 * Lx, x, du) * 1e9:9.2f} {load_centre(s.P, bearing.grid) / Lx:7.4f} "
              f"{float(v[out] @ s.P[out]) / float(v @ s.P):10.4f}")

    pad = bearing.pad
    verts = pad.pad_mesh.mesh.p
    dof = pad.ops.basis_p.nodal_dofs[0]
    H = pad.pad_mesh.height
    probes = [(0.25, -0.1), (0.25, -0.5), (0.5, -0.1), (0.85, -0.1), (0.85, -0.5)]
    near = [int(np.argmin((verts[0] - a * Lx) ** 2 + (verts[1] - b * H) ** 2)) for a, b in probes]
    print("\n  pore-pressure increment p(t) - p(steady) (Pa) inside the pad, at the nearest vertex to (x/L, y/H):")
    print(f"  {'t s':>9} " + " ".join(f"{f'({a:.2f},{b:.1f})':>12}" for a, b in probes)
          + f" {'film dP .25L':>12} {'film dP .85L':>12}")
    p0 = np.asarray(steady.pad_state.p)
    for j in keep:
        sn = snaps[j]
        dp = sn.p - p0
        print(f"  {sn.t:9.3g} " + " ".join(f"{dp[dof[v]]:12.2f}" for v in near)
              + f" {np.interp(0.25 * Lx, x, sn.P - steady.P):12.2f} {np.interp(0.85 * Lx, x, sn.P - steady.P):12.2f}")

    gap = bearing.slider_gap(sp.h_o)
    zero = np.zeros_like(gap)
    W_pk, _ = film_load_on(bearing, gap - sp.u_y, zero, sp.leak)
    W_end, _ = film_load_on(bearing, gap - se.u_y, zero, se.leak)
    print(f"\n  film load at the peak's h_o = {sp.h_o * 1e6:.6f} um (dh/dt = 0): on the peak's pad shape "
          f"{W_pk:.4f} N/m, on the final shape (and leakage) {W_end:.4f} N/m; W + dW = {W + dW:.4f} N/m")
    K_film = film_stiffness(bearing, gap - sp.u_y, sp.leak)
    print(f"  the final shape carries {W_end - W_pk:+.4f} N/m = {(W_end - W_pk) / dW:+.3f} dW more; the film's own "
          f"stiffness there is {K_film:.4e} N/m^2, so h_o must rise by {(W_end - W_pk) / K_film * 1e9:+.3f} nm "
          f"(creep: h_o(end) - h_o(peak) = {(se.h_o - sp.h_o) * 1e9:+.3f} nm)")
    zones = [(0.0, 0.5), (0.5, 0.8), (0.8, 0.95), (0.95, 1.0)]
    for a, b in zones:
        mix = sp.u_y.copy()
        sel = (x >= a * Lx) & (x <= b * Lx)
        mix[sel] = se.u_y[sel]
        W_mix, _ = film_load_on(bearing, gap - mix, zero, sp.leak)
        print(f"    only x/L in [{a:.2f}, {b:.2f}] given the final shape: {W_mix - W_pk:+.4f} N/m")
    mixl = film_load_on(bearing, gap - sp.u_y, zero, se.leak)[0]
    print(f"    only the leakage of the end: {mixl - W_pk:+.4f} N/m")
    g_h = film_sensitivities(bearing, sp.P, sp.h)[0]
    print("  the film's load sensitivity at the peak (dW per 1 nm thicker film over the zone alone, N/m): "
          + ", ".join(f"[{a:.2f},{b:.2f}] {1e-9 * float(g_h[(x >= a * Lx) & (x <= b * Lx)].sum()):+.4f}"
                      for a, b in zones)
          + f"; over the whole film (= -K_film * 1 nm) {1e-9 * float(g_h.sum()):+.4f}")

    C_u = undrained_relaxed_compliance(model, steady)
    K_d = model.linear(steady).stiffness
    print(f"\n  limits: undrained relaxed 1/K_u = {C_u:.4e} m^2/N, drained relaxed 1/K_d = {1 / K_d:.4e} "
          f"(C peak {m.peak:.4e}, final {m.final:.4e}, secant {secant_compliance(model, steady):.4e})")

    sys_ = linearise_flexible(bearing, steady)
    omegas = np.array([1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4])
    k = sys_.impedance(1j * omegas)
    eps = 1e-4
    h_plus, h_minus = model.steady(W * (1 + eps)).h_o, model.steady(W * (1 - eps)).h_o
    K_fd = -2 * eps * W / (h_plus - h_minus)
    print(f"\n  steady slope: K = -dW/dh_o = {K_d:.6e} N/m^2 (exact Jacobian); central difference of two steady "
          f"solves at W(1 +- 1e-4): {K_fd:.6e} ({K_fd / K_d - 1:+.1e})")
    for om, kk in zip(omegas, k):
        print(f"  omega {om:7.0e} rad/s: K' = {kk.real:.6e}, K'' = {kk.imag:.4e} N/m^2, K*/K - 1 = "
              f"{abs(kk / K_d - 1):.2e}")
    B0 = float(k[0].imag / omegas[0])
    excess = overshoot_integral(t, creep.C)
    print(f"  low-frequency damping B_0 = lim K''/omega = {B0:.4e} N s/m^2; from the creep, "
          f"K^2 int (C(end) - C(t)) dt = {K_d ** 2 * excess:.4e} with K = 1/C_d, "
          f"{excess / creep.C[-1] ** 2:.4e} with K = 1/C(end)")
    band = harmonic_band_loss(sys_)
    where = f"K'' < 0 at the sampled omega in [{band[1]:.3g}, {band[2]:.3g}] rad/s" if band[2] else "K'' > 0 there"
    print(f"  on the default band 1e-4 ... 1e6 rad/s: min K' = {band[0]:.4e} N/m^2, {where}")
    t_inv = np.array([1.0, 10.0, m.t_peak, 300.0, m.t_minimum, 3e4, 3e5])
    C_inv = inverted_compliance(sys_.impedance, t_inv)
    print("\n  linear response C(t) = L^-1[1/(s K*(s))] (Talbot) against the creep at the 2 % step:")
    for ti, ci in zip(t_inv, C_inv.real):
        print(f"    t = {ti:9.3g} s: inverted {ci:.4e}, creep {np.interp(np.log(ti), np.log(t[1:]), creep.C[1:]):.4e}")
    mi = dip_metrics(t_inv, C_inv.real)
    print(f"  inverted: dip from t = {m.t_peak:.3g} s to {m.t_minimum:.3g} s: "
          f"{100 * (C_inv.real[2] - C_inv.real[4]) / C_inv.real[2]:.2f} % (max {mi.peak:.4e})")
    print(f"\n  total {time.perf_counter() - t0:.0f} s")


# ----------------------------------------------------------------------------- limits


def limits(points, nx, ny) -> None:
    from porolube.coupled.models import model_for
    from porolube.errors import ConvergenceError

    print(f"{'case':>26} {'h_o um':>9} {'max defl um':>11} {'1/K_u undrained':>16} {'1/K_d drained':>14} "
          f"{'ratio':>6}")
    for point in points:
        try:
            model = model_for(point_case(point, nx, ny))
            steady = model.steady()
        except ConvergenceError as exc:
            print(f"{point:>26} no steady state ({exc})")
            continue
        C_u = undrained_relaxed_compliance(model, steady)
        C_d = 1.0 / model.linear(steady).stiffness
        print(f"{point:>26} {steady.h_o * 1e6:9.4f} {-steady.u_y.min() * 1e6:11.3f} {C_u:16.4e} {C_d:14.4e} "
              f"{C_u / C_d:6.3f}", flush=True)


def _mesh(text: str) -> tuple[int, int]:
    nx, ny = text.lower().split("x")
    return int(nx), int(ny)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=("study", "mechanism", "limits"))
    parser.add_argument("points", nargs="*", help="a, b (default both); for limits also reference case names")
    parser.add_argument("--meshes", default="20x6,40x12,80x24", help="study: comma-separated nx x ny")
    parser.add_argument("--tols", default="1e-3", help="study: comma-separated time_tol values")
    parser.add_argument("--mesh", default="40x12", help="mechanism, limits: nx x ny")
    args = parser.parse_args()
    points = args.points or ["a", "b"]
    if args.what == "study":
        study(points, [_mesh(m) for m in args.meshes.split(",")], [float(v) for v in args.tols.split(",")])
    elif args.what == "mechanism":
        for p in points:
            mechanism(p, *_mesh(args.mesh))
    else:
        limits(args.points or ["a", "b", "flexible_nonporous", "flexible_porous_k1e-16", "flexible_porous_k1e-15",
                               "flexible_porous_k1e-14"], *_mesh(args.mesh))


if __name__ == "__main__":
    main()
