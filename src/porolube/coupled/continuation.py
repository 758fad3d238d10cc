"""Pseudo-arclength continuation of the flexible bearing's steady branch h_o(W) (docs/theory.md, "Steady state").

The load curve runs from a light load, where Newton from the rigid pad converges, up to
the target, past folds in W, until the film closes or W has clearly passed its maximum:
the load capacity.  :func:`porolube.coupled.flexible_steady.solve_flexible_steady` falls back to
it, and ``porolube run CASE --load-curve`` writes it.

References
----------
docs/theory.md, "Steady state"; H. B. Keller, in Applications of Bifurcation Theory (1977) 359–384;
docs/theory.md, "Coupled flexible pad".
"""
from __future__ import annotations

import numpy as np

from porolube.coupled.bearing import bearing_scales
from porolube.coupled.flexible import FlexibleBearing, coupled_system, rigid_start
from porolube.coupled.newton import FLOOR_FACTOR, STAGNATION_STEP, newton_solve
from porolube.coupled.records import LoadCurve
from porolube.errors import UserInputError

#: largest arclength step (θ-weighted, scaled unknowns): keeps the traced curve smooth enough to plot
_MAX_ARCLENGTH_STEP = 0.2

def load_curve(
    bearing: FlexibleBearing,
    target_load: float,
    *,
    start_load: float | None = None,
    stop_at_load: bool = False,
    max_load: float | None = None,
    past_fold_fraction: float = 0.8,
    closure_fraction: float = 1e-3,
    max_points: int = 400,
    tol: float = 1e-10,
    max_iter: int = 25,
) -> LoadCurve:
    """Trace the steady branch h_o(W) by pseudo-arclength continuation (it can pass a fold).

    The unknowns y = [P/P_s, h_o/h_s, W/W_s] follow the branch F(y) = 0 with an arclength
    condition θ-weighted so that the pressure block, h_o and W count alike.  The tangent is
    the null vector of [∂F/∂z, ∂F/∂W], oriented by the previous one; a fold in W is where
    its W component changes sign, and the largest W on the branch is the capacity.

    Parameters
    ----------
    bearing : FlexibleBearing
    target_load : float — W of interest (N/m); also sets the scales
    start_load : float, optional — first point (N/m); default min(0.05 W, 20 N/m)
    stop_at_load : bool — stop when W reaches ``target_load`` (for the steady solve)
    max_load : float, optional — stop (success, no capacity found) once W exceeds this (N/m)
    past_fold_fraction : float — after a fold, stop once W < this × capacity (a soft pad's
        branch can wiggle through small folds and rise again, so one fold is not yet proof
        that W cannot be carried)
    closure_fraction : float — stop when min h < this × h_o at the start ("film closes")
    max_points : int — branch points before giving up
    tol : float — corrector tolerance on ‖F‖∞ (dimensionless)
    max_iter : int — corrector iterations

    Returns
    -------
    LoadCurve

    References
    ----------
    docs/theory.md, "Steady state"; H. B. Keller, in Applications of Bifurcation Theory (1977) 359–384.
    """
    if not (np.isfinite(target_load) and target_load > 0):
        raise UserInputError(f"operation.load must be positive (N/m), got {target_load!r}")
    op = bearing.pad.steady_operator()
    W0 = start_load if start_load is not None else min(0.05 * target_load, 20.0)
    P, h = rigid_start(bearing, W0)
    # at a light load the pad barely deflects, so Newton from the rigid state converges
    sc0 = bearing_scales(bearing, W0, h)
    ev0 = lambda P_, h_: coupled_system(bearing, op, P_, h_, W0, sc0)  # noqa: E731
    P, h, s, rep = newton_solve(ev0, P, h, sc0, tol=tol, max_iter=50)
    iters, lus = rep.iterations, rep.factorizations
    n_p = P.size
    scales = bearing_scales(bearing, target_load, h)
    theta = np.concatenate([np.full(n_p, 1.0 / n_p), [1.0, 1.0]])

    def pack(P_, h_, W_):
        return np.concatenate([P_ / scales.pressure, [h_ / scales.height, W_ / scales.load]])

    def unpack(y):
        return y[:n_p] * scales.pressure, float(y[n_p] * scales.height), float(y[n_p + 1] * scales.load)

    def system(y):
        P_, h_, W_ = unpack(y)
        return coupled_system(bearing, op, P_, h_, W_, scales)

    def tangent(J, t_prev):
        # [J, F_W; t_prevᵀθ] t = [0; 1]; F_W = ∂F/∂(W/W_s) is −1 in the load row only
        n = J.shape[0]
        M = np.zeros((n + 1, n + 1))
        M[:n, :n] = J
        M[n - 1, n] = -1.0
        M[n] = t_prev * theta
        rhs = np.zeros(n + 1)
        rhs[n] = 1.0
        t = np.linalg.solve(M, rhs)
        return t / np.sqrt(t @ (theta * t))

    if not rep.success:
        return LoadCurve(False, f"load curve: no solution even at the light load {W0:.3g} N/m ({rep.message})",
                         np.array([]), np.array([]), np.array([]), np.array([]), None, None, False, False,
                         None, None, iters, lus)
    y = pack(P, h, W0)
    t = tangent(s.J, np.concatenate([np.zeros(n_p + 1), [1.0]]))
    lus += 1
    Ws, hs_, mins, pmax, Ps = [W0], [h], [float(s.h.min())], [float(s.P.max())], [P]
    h_start = h
    ds = 0.05
    fold_seen, capacity, h_cap = False, None, None
    message, success, reached, closes = "", False, False, False
    P_at, h_at = None, None
    for _ in range(max_points):
        y_pred = y + ds * t
        yk = y_pred.copy()
        ok = False
        for _k in range(max_iter):
            try:
                sk = system(yk)
            except UserInputError:
                break
            if np.min(sk.h) <= 0:
                break
            G = np.concatenate([sk.F, [(theta * t) @ (yk - y_pred)]])
            if np.max(np.abs(G)) <= tol:
                ok = True
                break
            n = sk.J.shape[0]
            M = np.zeros((n + 1, n + 1))
            M[:n, :n] = sk.J
            M[n - 1, n] = -1.0
            M[n] = theta * t
            try:
                dy = -np.linalg.solve(M, G)
            except np.linalg.LinAlgError:
                break
            lus += 1
            iters += 1
            yk = yk + dy
            if np.max(np.abs(dy)) <= STAGNATION_STEP and np.max(np.abs(G)) <= FLOOR_FACTOR * tol:
                ok = True  # at the round-off floor of an ill-conditioned (near-fold) system
                break
        if not ok:
            ds *= 0.5
            if ds < 1e-6:
                message = "load curve: the continuation step collapsed (branch lost)"
                break
            continue
        t_new = tangent(sk.J, t)
        lus += 1
        P_new, h_new, W_new = unpack(yk)
        if t_new[-1] < 0 <= t[-1] and not fold_seen:
            fold_seen = True
            i_max = int(np.argmax(Ws + [W_new]))
            capacity = float((Ws + [W_new])[i_max])
            h_cap = float((hs_ + [h_new])[i_max])
        if stop_at_load and W_new >= target_load > Ws[-1]:
            f = (target_load - Ws[-1]) / (W_new - Ws[-1])
            P_at, h_at = (1 - f) * Ps[-1] + f * P_new, (1 - f) * hs_[-1] + f * h_new
            Ws.append(W_new), hs_.append(h_new), mins.append(float(sk.h.min())), pmax.append(float(sk.P.max()))
            reached, success = True, True
            message = f"reached W = {target_load:.4g} N/m"
            break
        y, t = yk, t_new
        Ws.append(W_new), hs_.append(h_new), mins.append(float(sk.h.min())), pmax.append(float(sk.P.max()))
        Ps.append(P_new)
        if fold_seen and W_new > capacity:
            capacity, h_cap = W_new, h_new  # the branch rose again past the first fold
        if mins[-1] < closure_fraction * h_start:
            closes, success = True, True
            if capacity is None or max(Ws) > capacity:
                # h_o → 0 at a finite load: the supremum of W on the branch is the capacity
                i_max = int(np.argmax(Ws))
                capacity, h_cap = float(Ws[i_max]), float(hs_[i_max])
            message = (f"the film closes: min h = {mins[-1]:.3e} m at W = {W_new:.4g} N/m "
                       f"(below {closure_fraction:g} of the light-load film)")
            break
        if max_load is not None and W_new > max_load and not fold_seen:
            success = True
            message = f"no load capacity below {max_load:.4g} N/m: h_o = {h_new:.4e} m there"
            break
        if fold_seen and W_new < past_fold_fraction * capacity:
            success = True
            message = f"load capacity {capacity:.4g} N/m at h_o = {h_cap:.4e} m (fold passed)"
            break
        ds = min(1.5 * ds if _k <= 4 else ds, _MAX_ARCLENGTH_STEP)
    else:
        message = f"load curve: stopped after {max_points} points at W = {Ws[-1]:.4g} N/m"
    if stop_at_load and not reached:
        if fold_seen and not closes:
            message = (f"no steady state: the load {target_load:.4g} N/m exceeds the bearing's load capacity "
                       f"{capacity:.4g} N/m (reached at h_o = {h_cap:.3e} m)")
        elif closes:
            message = (f"no steady state on the branch continued from light loads: {message} before the load "
                       f"{target_load:.4g} N/m is reached")
    return LoadCurve(success, message, np.asarray(Ws), np.asarray(hs_), np.asarray(mins), np.asarray(pmax),
                     capacity, h_cap, reached, closes, P_at, h_at, iters, lus)
