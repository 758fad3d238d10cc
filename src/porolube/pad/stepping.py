"""Time discretisation of one step, and steppers that carry the pad through a creep test.

The pore flow of the pad (Biot: B u̇ + (k/μ) L p = 0) and the film's squeeze term are
discretised by backward Euler or by the variable-step backward differentiation formula of
order 2 or 3 (BDF2, BDF3).  All write the rate at the end of the step as

    ẋ_{n+1} ≈ (x_{n+1} − x̂) / Δ,    x̂ = Σ_j c_j x_{n+1−j},

with (Δ, c) = (Δt, 1) for backward Euler and, for BDF2 with the step ratio ω = Δt/Δt_prev,

    Δ = (1 + ω) Δt / (1 + 2ω),   c = ((1 + ω)² / (1 + 2ω), −ω² / (1 + 2ω))

(the BDF weights a₀ = 1/Δ, a_j = −c_j/Δ; Σ c_j = 1; BDF3 likewise from the Lagrange
polynomial through four points, :class:`StepRule`).  A BDF step of the pad is therefore a
backward-Euler step of length Δ in its flow term from the base state x̂, which is how the pad
models take it: the step matrix depends on (Δt, Δ) only — and, at order 3, on the previous
step, through which the Prony update interpolates the strain quadratically
(:func:`porolube.pad.prony.hereditary_weights`).

:class:`FieldStepper` carries the pad's full fields (any step method);
:class:`ModalCreepStepper` carries only the projections of the state that the modal step
needs, so a step costs a few dense products of the modal size and no sparse solve
(docs/theory.md, "Steps in modal coordinates"); :class:`ScaledCreepStepper` does the same for
a k = 0 or dry pad in the n_top coordinates of its instantaneous response.  :func:`geometric_steps` makes the runs of
equal steps the pad's own tests and benchmarks use.

References
----------
E. Hairer and G. Wanner, Solving ODEs II (1996), §III.5 (variable-step BDF); Z. Li and
H.-L. Liao, "Stability of variable-step BDF2 and BDF3 methods", arXiv:2201.00527;
docs/theory.md, "Coupled flexible pad".
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from porolube.errors import UserInputError
from porolube.pad.records import InterfaceOperator, PadState, SurfaceResponse


#: highest order of the variable-step BDF rules (BDF3 is stable when almost all adjacent step
#: ratios are below 2.553: Z. Li and H.-L. Liao, arXiv:2201.00527)
MAX_ORDER = 3


@dataclass(frozen=True)
class StepRule:
    """The rate ẋ_{n+1} ≈ (x_{n+1} − x̂)/Δ of one step, x̂ = Σ_j c_j x_{n+1−j} (module docstring).

    Variable-step BDF of order k = 1 + len(past_dts): the weights come from differentiating the
    polynomial through the k + 1 points t_{n+1}, t_n, …, t_{n+1−k} at t_{n+1}, a_j = ℓ_j′(t_{n+1}),
    so Δ = 1/a₀ and c_j = −a_j/a₀ (Σ c_j = 1).  k = 1 is backward Euler; k = 2 gives the
    BDF2 weights of the module docstring.

    Attributes
    ----------
    dt : float — step length Δt (s); the Prony update uses it
    flow_dt : float — Δ, the step of the rate formula (s): Δt for backward Euler
    weights : tuple of float — c_1 … c_k for x_n, x_{n−1}, … (dimensionless)
    past_dts : tuple of float — the k − 1 steps before this one, most recent first (s)
    """

    dt: float
    flow_dt: float
    weights: tuple[float, ...] = (1.0,)
    past_dts: tuple[float, ...] = ()

    @classmethod
    def euler(cls, dt: float) -> "StepRule":
        """Backward Euler over Δt (s)."""
        dt = _positive(dt)
        return cls(dt, dt)

    @classmethod
    def bdf(cls, dt: float, past_dts=()) -> "StepRule":
        """Variable-step BDF over Δt (s) after the steps ``past_dts`` (s, most recent first);
        its order is 1 + len(past_dts), at most :data:`MAX_ORDER`."""
        dt = _positive(dt)
        past = tuple(_positive(d) for d in past_dts)
        if len(past) + 1 > MAX_ORDER:
            raise UserInputError(f"step rule: order at most {MAX_ORDER}, got {len(past) + 1}")
        if not past:
            return cls(dt, dt)
        a = _bdf_derivative_weights(_nodes(dt, past))
        return cls(dt, 1.0 / a[0], tuple(-a[1:] / a[0]), past)

    @classmethod
    def bdf2(cls, dt: float, dt_prev: float) -> "StepRule":
        """Variable-step BDF2 over Δt (s) after a step of Δt_prev (s)."""
        return cls.bdf(dt, (dt_prev,))

    @property
    def order(self) -> int:
        return len(self.weights)

    @property
    def w_now(self) -> float:
        """c_1, the weight of x_n."""
        return self.weights[0]

    @property
    def weight_sum_abs(self) -> float:
        """Σ |c_j|: how much larger than x the base x̂ can be (for round-off bounds)."""
        return float(sum(abs(c) for c in self.weights))

    def base(self, *states):
        """x̂ = Σ_j c_j x_{n+1−j} of x_n, x_{n−1}, … (as many as the order)."""
        if len(states) < self.order:
            raise ValueError(f"step rule of order {self.order} needs {self.order} states, got {len(states)}")
        out = self.weights[0] * states[0]
        for c, x in zip(self.weights[1:], states[1:self.order]):
            out = out + c * x
        return out

    @property
    def prony_dt_prev(self) -> float | None:
        """The step before this one where the Prony update interpolates the strain quadratically
        (order 3: its local error must match the BDF3's), else None."""
        return self.past_dts[0] if self.order >= 3 else None

    @property
    def key(self) -> tuple:
        """What a step matrix depends on: (Δt, Δ, the quadratic Prony update's previous step)."""
        return (float(self.dt), float(self.flow_dt), self.prony_dt_prev)

    def error_factor(self) -> float:
        """E with LTE ≈ E·y^{(k+1)}/(k+1)!: the local error of the step for a smooth solution.

        The formula's defect on y is y^{(k+1)}/(k+1)! Σ_j a_j τ_j^{k+1} (τ_j = t_{n+1−j} − t_{n+1}),
        and the step's error is the defect over a₀.  Constant steps of BDF2: E = −4Δt³/3,
        i.e. LTE = −(2/9) Δt³ y‴.
        """
        tau = _nodes(self.dt, self.past_dts)
        a = _bdf_derivative_weights(tau)
        return float(np.sum(a * tau ** (self.order + 1)) / a[0])


def _nodes(dt: float, past: tuple) -> np.ndarray:
    """τ_j = t_{n+1−j} − t_{n+1}: 0, −Δt, −Δt − Δt_{n−1}, … (s)."""
    return -np.concatenate([[0.0], np.cumsum((dt,) + tuple(past))])


def _bdf_derivative_weights(tau: np.ndarray) -> np.ndarray:
    """a_j = ℓ_j′(0) of the Lagrange basis on the nodes τ (τ_0 = 0)."""
    k = tau.size
    a = np.empty(k)
    a[0] = np.sum(1.0 / (0.0 - tau[1:]))
    for j in range(1, k):
        others = [m for m in range(k) if m != j]
        num = np.prod([0.0 - tau[m] for m in others if m != 0])
        den = np.prod([tau[j] - tau[m] for m in others])
        a[j] = num / den
    return a


def _positive(dt: float) -> float:
    dt = float(dt)
    if not (np.isfinite(dt) and dt > 0):
        raise UserInputError(f"time step must be positive and finite (s), got {dt!r}")
    return dt


class FieldStepper:
    """Steps a :class:`PoroviscoelasticPad` through a creep test with its full fields.

    ``prepare(dt, order)`` gives the step's affine surface map (backward Euler, or the BDF of
    that order from the last states) and its rule; ``accept(P)`` takes the step with the
    end-of-step film pressure P (Pa), reusing what ``prepare`` solved.

    Parameters
    ----------
    pad : PoroviscoelasticPad
    state : PadState — the state at the start (for a creep test, the steady state)
    forget_below : float, optional — after each accepted step, drop the pad's cached step
        factorisations with Δt below this fraction of the step (a log-time schedule does not
        come back to them; each holds tens of MB).  None keeps them.
    """

    def __init__(self, pad, state: PadState, forget_below: float | None = None):
        self.pad = pad
        self.state, self.previous = state, ()
        self._forget = forget_below
        self._pending: tuple[StepRule, tuple] | None = None

    @property
    def t(self) -> float:
        """Time of the current state (s)."""
        return float(self.state.t)

    def prepare(self, dt: float, order: int = 1) -> tuple[InterfaceOperator, StepRule]:
        """The affine map P → [u_y; flux] of a step Δt (s) of the given order (lower while too
        few states are known), and its rule."""
        previous = self.previous[: max(order, 1) - 1]
        rule = self.pad.step_rule(self.state, dt, previous)
        op = self.pad.interface_operator(self.state, dt, previous=previous)
        self._pending = (rule, previous)
        return op, rule

    def accept(self, P: np.ndarray) -> SurfaceResponse:
        """Take the prepared step with film pressure P (Pa) at its end; the new state becomes current."""
        if self._pending is None:
            raise RuntimeError("FieldStepper.accept needs a prepared step")
        rule, previous = self._pending
        new, resp = self.pad.step(self.state, rule.dt, P, previous=previous)
        self.previous = ((self.state,) + self.previous)[: MAX_ORDER - 1]
        self.state, self._pending = new, None
        if self._forget is not None:
            self.pad.forget(self._forget * rule.dt)
        return resp


class ModalCreepStepper:
    """Modal steps of a drained, same-weight pad carried in projected coordinates.

    The modal step (:class:`porolube.pad.modal.ModalStepper`) reads the state only through
    the projections ξ(x) = [Vᵀ Cᵀ x; E x; S_B x] of its reduced displacement u and Prony
    fields H_i (n_pf + 2 n_top numbers each: the modal coordinates of the divergence, the
    top displacements and the top rows of B x).  The step maps them linearly, with the
    blocks of the modal set-up, and with Vᵀ M V = Θ the new displacement's projections are

        ξ(w) = ξ(a) + [r₀; E K⁻¹F; S_B K⁻¹F] P − [Θ; E K⁻¹C V; S_B K⁻¹C V] y,   u = w/φ,

    so the step needs no sparse solve and never forms a full field: the same discrete
    equations as the full-field step, equal to round-off (tests/verification/test_pad_modal.py).

    Parameters
    ----------
    pad : PoroviscoelasticPad — drained, saturated, g_i = k_i (``step_method == "modal"``)
    state : PadState — the state at the start (any u and history)
    """

    def __init__(self, pad, state: PadState):
        if pad.step_method != "modal":
            raise UserInputError("ModalCreepStepper needs a pad with step_method 'modal'")
        self.pad = pad
        self.md = pad.modal_pieces()
        pr = pad.material.prony
        self._g, self._tau = np.asarray(pr.g, dtype=float), np.asarray(pr.tau, dtype=float)
        fields = np.vstack([state.u[None, :], state.history])    # u, H_1 … H_m (full u-vectors)
        # ξ of the current state's fields, then of the displacements before it (most recent first)
        self._xi = self.md.project(fields)                       # (1 + m, n_pf + 2 n_top)
        self._u_prev: tuple[np.ndarray, ...] = ()
        self._times = (float(state.t),)
        self._cache: dict[tuple, tuple[np.ndarray, np.ndarray, float]] = {}
        self._pending = None

    @property
    def t(self) -> float:
        """Time of the current state (s)."""
        return self._times[0]

    def _matrix(self, rule: StepRule) -> tuple[np.ndarray, np.ndarray, float]:
        """(interface matrix (2 n_top, n_top), Y = ∂y/∂P, φ) of a step, kept for the last few rules."""
        hit = self._cache.get(rule.key)
        if hit is None:
            from porolube.pad.modal import modal_interface, modal_response

            phi = self.pad.step_fraction(rule)
            Y = modal_response(self.md, phi * rule.flow_dt)
            disp, flux = modal_interface(self.md, 1.0 / rule.flow_dt, phi, Y)
            hit = (np.vstack([disp, flux]), Y, phi)
            if len(self._cache) >= 4:  # a rejected step comes back with a smaller Δt: keep a few
                self._cache.pop(next(iter(self._cache)))
            self._cache[rule.key] = hit
        return hit

    def prepare(self, dt: float, order: int = 1) -> tuple[InterfaceOperator, StepRule]:
        """The affine map P → [u_y; flux] of a step Δt (s) of the given order (lower while too
        few states are known), and its rule."""
        from porolube.pad.prony import hereditary_weights

        md = self.md
        k = min(max(order, 1), len(self._times))
        times = self._times[:k]
        rule = StepRule.bdf(dt, tuple(t0 - t1 for t0, t1 in zip(times[:-1], times[1:])))
        A, _, phi = self._matrix(rule)
        a_i, b_new, b_now, b_prev = hereditary_weights(self._tau, rule.dt, rule.prony_dt_prev)
        u_now = self._xi[0]
        past = a_i[:, None] * self._xi[1:] + b_now[:, None] * u_now[None, :]
        if rule.prony_dt_prev is not None:
            past += b_prev[:, None] * self._u_prev[0][None, :]
        # a = −v, v = Σ g_i past_i: the step's hereditary force is −K₀ v
        xi_a = -(self._g @ past)
        xi_base = rule.base(u_now, *self._u_prev[: rule.order - 1])
        n_pf, n_top = md.theta.size, md.disp0.shape[0]
        eta_a, top_a, div_a = xi_a[:n_pf], xi_a[n_pf:n_pf + n_top], xi_a[n_pf + n_top:]
        y0 = (eta_a - phi * xi_base[:n_pf]) / (md.theta + phi * rule.flow_dt)
        disp = (top_a - md.disp1 @ y0) / phi
        div_u = (div_a - md.div1 @ y0) / phi
        flux = -((div_u - xi_base[n_pf + n_top:]) / rule.flow_dt + md.lap1 @ y0)
        self._pending = (rule, xi_a, xi_base, y0, past, b_new)
        return InterfaceOperator(A, np.concatenate([disp, flux]), rule.dt, "step"), rule

    def accept(self, P: np.ndarray) -> SurfaceResponse:
        """Take the prepared step with film pressure P (Pa) at its end; the new state becomes current."""
        if self._pending is None:
            raise RuntimeError("ModalCreepStepper.accept needs a prepared step")
        rule, xi_a, xi_base, y0, past, b_new = self._pending
        md = self.md
        P = np.asarray(P, dtype=float)
        _, Y, phi = self._matrix(rule)
        y = y0 + Y @ P
        n_pf, n_top = md.theta.size, md.disp0.shape[0]
        w = xi_a + np.concatenate([md.r0 @ P - md.theta * y, md.disp0 @ P - md.disp1 @ y,
                                   md.div0 @ P - md.div1 @ y])
        u_new = w / phi
        hist = past + b_new[:, None] * u_new[None, :]
        flux = -((u_new[n_pf + n_top:] - xi_base[n_pf + n_top:]) / rule.flow_dt + md.lap0 @ P + md.lap1 @ y)
        self._u_prev = ((self._xi[0],) + self._u_prev)[: MAX_ORDER - 1]
        self._xi = np.vstack([u_new[None, :], hist])
        self._times = ((self._times[0] + rule.dt,) + self._times)[:MAX_ORDER]
        self._pending = None
        return SurfaceResponse(self.pad.x_top.copy(), u_new[n_pf:n_pf + n_top].copy(), flux, self._times[0])


class ScaledCreepStepper:
    """Steps of a k = 0 or dry pad with g_i = k_i ("scaled") in the coordinates of its
    instantaneous response.

    Such a pad has one modulus fraction φ for the whole step and no flow, and its instantaneous
    response X (per unit nodal P) is divergence-free (k = 0) or carries the Herrmann pressure
    (dry).  If every displacement-like field is X_u c for some c ∈ R^{n_top}, the step

        φ G0 D u − Bᵀ p = F P − G0 D v,   v = X_u c_v   ⇒   u = X_u (P − c_v)/φ

    (G0 D v = F c_v + Bᵀ X_p c_v by the instantaneous equations; likewise for the dry pad's
    second row), so the fields stay in that span and a step needs no solve: the surface
    displacement is A_∞ (P − c_v)/φ with A_∞ the instantaneous interface (the flux is zero).
    The steady state is in the span (u = X_u P/g∞); the state given is projected on it and
    ValueError is raised if it is not in it to 1e-9 (use :class:`FieldStepper`).

    Parameters
    ----------
    pad : PoroviscoelasticPad — ``step_method == "scaled"``
    state : PadState — the state at the start
    """

    def __init__(self, pad, state: PadState):
        if pad.step_method != "scaled":
            raise UserInputError("ScaledCreepStepper needs a pad with step_method 'scaled'")
        self.pad = pad
        A = pad.instantaneous_operator().matrix
        self._A = A[: pad.n_top]                                # u_y per unit P (m/Pa)
        Xu = pad.instantaneous_columns()[:, : pad.n_u].T        # (n_u, n_top)
        gram = Xu.T @ Xu
        fields = np.vstack([state.u[None, :], state.history])
        coef = np.linalg.solve(gram, Xu.T @ fields.T).T          # (1 + m, n_top)
        scale = max(float(np.max(np.abs(fields))), 1e-300)
        if np.max(np.abs(fields - coef @ Xu.T)) > 1e-9 * scale:
            raise ValueError("the state is not in the span of the instantaneous response")
        pr = pad.material.prony
        self._g, self._tau = np.asarray(pr.g, dtype=float), np.asarray(pr.tau, dtype=float)
        self._c = coef
        self._u_prev: tuple[np.ndarray, ...] = ()
        self._times = (float(state.t),)
        self._pending = None

    @property
    def t(self) -> float:
        """Time of the current state (s)."""
        return self._times[0]

    def prepare(self, dt: float, order: int = 1) -> tuple[InterfaceOperator, StepRule]:
        """The affine map P → [u_y; flux] of a step Δt (s) of the given order, and its rule."""
        from porolube.pad.prony import hereditary_weights

        k = min(max(order, 1), len(self._times))
        times = self._times[:k]
        rule = StepRule.bdf(dt, tuple(t0 - t1 for t0, t1 in zip(times[:-1], times[1:])))
        phi = self.pad.step_fraction(rule)
        a_i, b_new, b_now, b_prev = hereditary_weights(self._tau, rule.dt, rule.prony_dt_prev)
        past = a_i[:, None] * self._c[1:] + b_now[:, None] * self._c[0][None, :]
        if rule.prony_dt_prev is not None:
            past += b_prev[:, None] * self._u_prev[0][None, :]
        c_v = self._g @ past
        n = self._A.shape[0]
        matrix = np.vstack([self._A / phi, np.zeros((n, n))])
        offset = np.concatenate([-(self._A @ c_v) / phi, np.zeros(n)])
        self._pending = (rule, phi, past, b_new, c_v)
        return InterfaceOperator(matrix, offset, rule.dt, "step"), rule

    def accept(self, P: np.ndarray) -> SurfaceResponse:
        """Take the prepared step with film pressure P (Pa) at its end; the new state becomes current."""
        if self._pending is None:
            raise RuntimeError("ScaledCreepStepper.accept needs a prepared step")
        rule, phi, past, b_new, c_v = self._pending
        c_u = (np.asarray(P, dtype=float) - c_v) / phi
        self._u_prev = ((self._c[0],) + self._u_prev)[: MAX_ORDER - 1]
        self._c = np.vstack([c_u[None, :], past + b_new[:, None] * c_u[None, :]])
        self._times = ((self._times[0] + rule.dt,) + self._times)[:MAX_ORDER]
        self._pending = None
        return SurfaceResponse(self.pad.x_top.copy(), self._A @ c_u, np.zeros(self._A.shape[0]), self._times[0])


def geometric_steps(first: float, total: float, per_block: int, ratio: float = 2.0) -> np.ndarray:
    """Runs of ``per_block`` equal steps, each run ``ratio`` × longer, from ``first`` (s) until ``total`` (s).

    The last run is cut so the steps sum to ``total`` exactly (it adds one extra step size).
    """
    if first <= 0 or total <= first or per_block < 1 or ratio <= 1:
        raise UserInputError("geometric_steps needs 0 < first < total, per_block >= 1 and ratio > 1")
    steps, t, dt = [], 0.0, first
    while t < total * (1 - 1e-12):
        for _ in range(per_block):
            if t + dt > total:
                steps.append(total - t)
                t = total
                break
            steps.append(dt)
            t += dt
        dt *= ratio
    return np.asarray(steps)


__all__ = ["MAX_ORDER", "FieldStepper", "ModalCreepStepper", "ScaledCreepStepper", "StepRule", "geometric_steps"]
