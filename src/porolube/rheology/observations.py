"""What a test measures, as a function of a model: the predictions a fit compares with data.

Every model record (:class:`porolube.rheology.springpots.Network`,
:class:`porolube.rheology.models.Chain`) answers ``creep_integral(t, k)``,
``relaxation_integral(t, k)`` and ``impedance(ω)``; an observation turns those into the
numbers its data hold:

==============  ======================================================================
kind            prediction
==============  ======================================================================
creep           J(t) after an ideal step; after a ramp of duration t_r to the held
                stress, (J⁽⁻¹⁾(t) − J⁽⁻¹⁾(t − t_r))/t_r (J⁽⁻¹⁾(t − t_r) = 0 for t < t_r)
relaxation      G(t), or (G⁽⁻¹⁾(t) − G⁽⁻¹⁾(t − t_r))/t_r after a strain ramp
oscillation     G′(ω) and G″(ω), stacked
history         the response to a sampled input by Boltzmann superposition: for the
                input u piecewise linear between samples (0 before the first, which may
                jump from 0), y(t_i) = u₀ K(t_i − t₀) + Σ_j s_j [K⁽⁻¹⁾(t_i − t_{j−1}) −
                K⁽⁻¹⁾(t_i − t_j)], s_j the input's slope on (t_{j−1}, t_j), K = G for a
                controlled strain (the response is stress), J for a controlled stress
==============  ======================================================================

A history evaluates K⁽⁻¹⁾ once per model on a grid of lags equally spaced in ln τ
(``LAG_POINTS_PER_DECADE``) and reaches every lag t_i − t_j through fixed four-point
(cubic) Lagrange weights in ln τ: the operator from the grid to the response depends on
the data alone, so it is built once (a dense matrix of n × grid), and each evaluation is
one matrix–vector product.  On a uniform time grid of up to ``EXACT_UNIFORM_MAX`` samples
the lags are the multiples of the step themselves (exact).

References
----------
L. Boltzmann, Ann. Phys. 7 (1876) 624 (superposition); RHEOS.jl (J. Kaplan et al.,
J. Open Source Softw. 4 (2019) 1700) fits histories the same way; docs/theory.md,
"Ramps and load histories".
"""
from __future__ import annotations

from dataclasses import dataclass, field
import numpy as np

from porolube.rheology.laplace import talbot_rule
from porolube.rheology.views import TALBOT_NODES

#: Lags per decade of the grid the history operator interpolates on.
LAG_POINTS_PER_DECADE = 40
#: Samples of a history whose steps are equal to this relative tolerance are a uniform grid;
#: up to ``EXACT_UNIFORM_MAX`` of them take the exact route (K⁽⁻¹⁾ at every multiple of the step).
UNIFORM_REL = 1e-9
EXACT_UNIFORM_MAX = 400

KINDS = ("creep", "relaxation", "oscillation", "history")


@dataclass(frozen=True, eq=False)
class Observation:
    """One data set as the fitter sees it: abscissae, values, and how a model predicts them.

    Attributes
    ----------
    kind : str — one of :data:`KINDS`
    x : ndarray — times (s) or angular frequencies (rad/s), as in the data
    y : ndarray — the values fitted, stacked (oscillation: G′ then G″; the stiffness or
        compliance unit, strain or stress for a history)
    ramp_s : float or None — the ramp's duration (creep, relaxation)
    control : str or None — ``"strain"`` or ``"stress"`` (history)
    input : ndarray or None — the controlled signal at ``x`` (history)
    fitted : ndarray — which entries of ``y`` are fitted (a history's first sample after a
        jump, and t = 0 samples, are not)
    """

    kind: str
    x: np.ndarray
    y: np.ndarray
    ramp_s: float | None = None
    control: str | None = None
    input: np.ndarray | None = None
    fitted: np.ndarray | None = None
    _cache: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(self.kind)
        if self.fitted is None:
            keep = np.ones(self.y.shape, dtype=bool)
            if self.kind in ("creep", "relaxation"):
                keep = self.x > 0
            object.__setattr__(self, "fitted", keep)

    @property
    def n(self) -> int:
        """Values fitted."""
        return int(np.count_nonzero(self.fitted))

    def fitting_only(self, fitted: np.ndarray) -> "Observation":
        """The same observation fitting only the entries ``fitted`` (a history's operator and
        Talbot nodes are shared, not built again)."""
        return Observation(self.kind, self.x, self.y, self.ramp_s, self.control, self.input, fitted, self._cache)

    def predict(self, model) -> np.ndarray:
        """The model's values at every entry of ``y`` (their unit)."""
        if self.kind == "oscillation":
            g = model.impedance(self.x)
            return np.concatenate([g.real, g.imag])
        if self.kind == "history":
            return self._history(model)
        integral = model.creep_integral if self.kind == "creep" else model.relaxation_integral
        t = self.x
        if not self.ramp_s:
            return integral(t, 0)
        r = self.ramp_s
        late = t > r
        out = integral(t, 1)
        out[late] = out[late] - integral(t[late] - r, 1)
        return out / r

    # ----------------------------------------------------------------- derivatives
    def _rule(self, key: str, t: np.ndarray):
        """The Talbot rule at times ``t`` (cached under ``key``: the data's times do not change)."""
        if key not in self._cache:
            self._cache[key] = talbot_rule(t, TALBOT_NODES)
        return self._cache[key]

    def _kernel_derivatives(self, model, kind: str, k: int, key: str, t: np.ndarray) -> list[np.ndarray]:
        """∂K⁽⁻ᵏ⁾(t)/∂p for every derivative of ``model.response_s``: the Talbot inverse of
        ∂G*/∂p / s^(1+k) (relaxation) or −∂G*/∂p / (s^(1+k) G*²) (creep)."""
        out = []
        positive = t > 0
        if not np.any(positive):
            return None
        rule = self._rule(key, t[positive])
        G, derivs = model.response_s(rule.s, derivatives=True)
        derivs = [d for pair in derivs for d in pair] if derivs and isinstance(derivs[0], tuple) else derivs
        scale = 1.0 / rule.s ** (1 + k) if kind == "relaxation" else -1.0 / (rule.s ** (1 + k) * G * G)
        for d in derivs:
            col = np.zeros(t.shape)
            if d is not None:
                col[positive] = rule.apply(d * scale)
            out.append(col)
        return out

    def jacobian_columns(self, model) -> list[np.ndarray]:
        """∂(prediction)/∂p for every derivative of the model's ``response_s`` (every entry of y):
        exact for oscillations, through the Talbot rule for the time views (module docstring)."""
        if self.kind == "oscillation":
            _, derivs = model.frequency_response(self.x, derivatives=True)
            derivs = [d for pair in derivs for d in pair] if derivs and isinstance(derivs[0], tuple) else derivs
            return [np.concatenate([d.real, d.imag]) for d in derivs]
        if self.kind == "history":
            grid, A, jump_lags = self._operator
            kind = "relaxation" if self.control == "strain" else "creep"
            kernels = self._kernel_derivatives(model, kind, 1, "grid", grid)
            cols = list((A @ np.column_stack(kernels)).T) if kernels else []
            u0 = float(self.input[0])
            if u0 != 0.0:
                jump = self._kernel_derivatives(model, kind, 0, "jump", jump_lags)
                cols = [c + u0 * j for c, j in zip(cols, jump)]
            return cols
        t = self.x
        if not self.ramp_s:
            return self._kernel_derivatives(model, self.kind, 0, "t", t)
        r = self.ramp_s
        late = np.where(t > r, t - r, 0.0)
        first = self._kernel_derivatives(model, self.kind, 1, "t", t)
        second = self._kernel_derivatives(model, self.kind, 1, "late", late)
        return [(a - b) / r for a, b in zip(first, second)]

    # ----------------------------------------------------------------- histories
    def kernel(self, model, k: int, lags: np.ndarray) -> np.ndarray:
        """K⁽⁻ᵏ⁾ at ``lags``: G for a controlled strain, J for a controlled stress."""
        f = model.relaxation_integral if self.control == "strain" else model.creep_integral
        return f(lags, k)

    @property
    def _operator(self):
        """(lag grid, matrix from K⁽⁻¹⁾ on the grid to the response, lags of the jump term), built
        once and shared by the copies that fit fewer of the responses (same ``_cache``)."""
        if "operator" not in self._cache:
            self._cache["operator"] = self._build_operator()
        return self._cache["operator"]

    def _build_operator(self):
        t, u = self.x, self.input
        t0 = t[0]
        slopes = np.diff(u) / np.diff(t)  # s_j on (t_{j-1}, t_j), j = 1 … n-1
        n = t.size
        steps = np.diff(t)
        uniform = bool(np.all(np.abs(steps - steps[0]) <= UNIFORM_REL * steps[0]))
        if uniform and n <= EXACT_UNIFORM_MAX:
            # lags are multiples of the step: K⁽⁻¹⁾ at k·Δt, k = 1 … n-1, exactly
            grid = steps[0] * np.arange(1, n)
            A = np.zeros((n, grid.size))
            # y_i = Σ_{j=1}^{i} s_j [K1((i−j+1)Δ) − K1((i−j)Δ)], K1(0) = 0
            for i in range(1, n):
                j = np.arange(1, i + 1)
                A[i, i - j] += slopes[j - 1]           # K1 at (i − j + 1)Δ: grid index i − j
                inner = i - j - 1                      # K1 at (i − j)Δ: grid index i − j − 1
                ok = inner >= 0
                A[i, inner[ok]] -= slopes[j[ok] - 1]
            return grid, A, t - t0
        lags_min = float(np.min(steps))
        lags_max = float(t[-1] - t[0])
        points = max(8, int(np.ceil(np.log10(lags_max / lags_min) * LAG_POINTS_PER_DECADE)) + 1)
        grid = np.exp(np.linspace(np.log(lags_min) - 0.05, np.log(lags_max) + 0.05, points + 2))
        ln_grid = np.log(grid)
        h = ln_grid[1] - ln_grid[0]
        g = grid.size
        flat = np.zeros(n * g)
        active = np.flatnonzero(slopes != 0.0) + 1  # segments j = 1 … n-1 where the input moves
        for chunk in np.array_split(active, max(1, active.size // 64)):
            rows, lags, coef = [], [], []
            for j in chunk:
                r = np.arange(j, n)
                for lag, sign in ((t[r] - t[j - 1], 1.0), (t[r] - t[j], -1.0)):
                    positive = lag > 0
                    rows.append(r[positive])
                    lags.append(lag[positive])
                    coef.append(np.full(int(positive.sum()), sign * slopes[j - 1]))
            if not rows:
                continue
            r, lg, c = np.concatenate(rows), np.log(np.concatenate(lags)), np.concatenate(coef)
            base = np.clip(np.floor((lg - ln_grid[0]) / h).astype(int) - 1, 0, g - 4)
            weights = _lagrange4((lg - ln_grid[base]) / h)  # position within the four nodes base … base+3
            for m in range(4):
                flat += np.bincount(r * g + base + m, c * weights[:, m], minlength=n * g)
        A = flat.reshape(n, g)
        return grid, A, t - t0

    def _history(self, model) -> np.ndarray:
        grid, A, jump_lags = self._operator
        y = A @ self.kernel(model, 1, grid)
        u0 = float(self.input[0])
        if u0 != 0.0:
            later = jump_lags > 0
            y[later] = y[later] + u0 * self.kernel(model, 0, jump_lags[later])
        return y


def _lagrange4(xi: np.ndarray) -> np.ndarray:
    """Weights of the cubic through nodes 0, 1, 2, 3 at positions ``xi`` (in node spacings)."""
    x = xi[:, None]
    nodes = np.arange(4.0)
    w = np.ones((xi.size, 4))
    for m in range(4):
        for k in range(4):
            if k != m:
                w[:, m] *= (x[:, 0] - nodes[k]) / (nodes[m] - nodes[k])
    return w


def history_fitted(t: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Which samples of a history are fitted: all but the first when the input jumps there
    from 0 (its response is the instantaneous one, infinite for a spring-pot)."""
    keep = np.ones(t.size, dtype=bool)
    if u[0] != 0.0:
        keep[0] = False
    return keep
