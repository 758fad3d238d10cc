"""One least-squares problem of the creep fitter: data, model form, bounds and kernels.

The model (docs/theory.md, "Fractional Kelvin–Voigt models", "Fitting") is

    C(t; θ) = C₀ + Σ_n G(t/ν_n; α_n)/K_n + φ t,    G(y; α) = 1 − E_α(−y^α),  φ = 1/η,

and the weighted residual r_i = q_i (C(t_i; θ) − C_i), with the objective's
factors q_i (:mod:`porolube.rheology.objectives`).  Two parametrisations:

* full (the polish, the covariance): x = (ln K_n, ln ν_n, α_n, …, C₀/s, φ t_max/s)
  over the varied parameters, s = max C; positivity and bounds are box bounds;
* variable projection (the global search): only y = (ln ν_n, α_n) vary; the
  coefficients 1/K_n, C₀, φ enter linearly and are solved for at every y by
  non-negative least squares.  The Jacobian is Kaufman's, J = P⊥ (∂A/∂y) c.

Everything here is a pure function of arrays; :class:`Problem` holds no state
that changes.

References
----------
G. H. Golub and V. Pereyra, SIAM J. Numer. Anal. 10 (1973) 413; L. Kaufman,
BIT 15 (1975) 49 (variable projection).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.optimize import nnls

from porolube.rheology.mittag_leffler import creep_shape
from porolube.rheology.models import Chain, FractionalKelvinVoigt

#: The model forms: a chain, optionally with a series spring (C₀) and a series dashpot (η).
FORM_NAMES = ("chain", "chain+spring", "chain+dashpot", "chain+spring+dashpot")


@dataclass(frozen=True)
class Form:
    """Which series terms a model has besides its elements."""

    spring: bool = False
    dashpot: bool = False

    @property
    def name(self) -> str:
        return "chain" + ("+spring" if self.spring else "") + ("+dashpot" if self.dashpot else "")

    @staticmethod
    def parse(name: str) -> "Form":
        if name not in FORM_NAMES:
            raise ValueError(name)
        return Form("spring" in name, "dashpot" in name)


FORMS = tuple(Form.parse(n) for n in FORM_NAMES)


@dataclass(frozen=True, eq=False)
class Theta:
    """Parameters in natural units: elements (n, 3) = (K, ν, α), C₀ (m/N), φ = 1/η (m/(N·s))."""

    elements: np.ndarray
    C0: float = 0.0
    phi: float = 0.0

    def chain(self) -> Chain:
        eta = np.inf if self.phi <= 0 else 1.0 / self.phi
        return Chain((FractionalKelvinVoigt(*row) for row in self.elements), C0=max(self.C0, 0.0), eta=eta).sorted()


@dataclass(frozen=True, eq=False)
class Problem:
    """Data, form, bounds and held values of one fit (N elements, one form).

    Arrays of shape (n, 3) hold (K, ν, α) per element; ``term_*`` arrays of
    shape (2,) hold (C₀, φ).  ``vary`` flags are False for held parameters and
    for terms the form does not have (held at 0).
    """

    t: np.ndarray  # sample times > 0 (s)
    C: np.ndarray  # compliance (m/N)
    q: np.ndarray  # residual factors (1/(m/N))
    scale: float  # compliance scale s = max C (m/N)
    t_max: float  # (s)
    form: Form
    lower: np.ndarray
    upper: np.ndarray
    fixed: np.ndarray  # held values, NaN where varied
    vary: np.ndarray
    term_lower: np.ndarray
    term_upper: np.ndarray
    term_fixed: np.ndarray
    term_vary: np.ndarray

    @property
    def n(self) -> int:
        return int(self.vary.shape[0])

    @property
    def n_varied(self) -> int:
        return int(self.vary.sum() + self.term_vary.sum())

    def on(self, t: np.ndarray, C: np.ndarray, q: np.ndarray) -> "Problem":
        """The same problem on other samples (thinned or full data)."""
        from dataclasses import replace

        return replace(self, t=t, C=C, q=q)

    # ----------------------------------------------------------------- full x
    def _term_scales(self) -> np.ndarray:
        return np.array([self.scale, self.scale / self.t_max])

    def to_x(self, theta: Theta) -> np.ndarray:
        with np.errstate(divide="ignore"):
            el = np.column_stack([np.log(theta.elements[:, 0]), np.log(theta.elements[:, 1]), theta.elements[:, 2]])
        terms = np.array([theta.C0, theta.phi]) / self._term_scales()
        return np.concatenate([el[self.vary], terms[self.term_vary]])

    def to_theta(self, x: np.ndarray) -> Theta:
        k = int(self.vary.sum())
        z = np.zeros(self.vary.shape)
        z[self.vary] = x[:k]
        el = np.column_stack([np.exp(z[:, 0]), np.exp(z[:, 1]), z[:, 2]])
        el = np.where(self.vary, el, self.fixed)
        terms = np.where(self.term_vary, 0.0, self.term_fixed)
        terms[self.term_vary] = x[k:] * self._term_scales()[self.term_vary]
        return Theta(el, float(terms[0]), float(terms[1]))

    def x_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        def logs(a):
            with np.errstate(divide="ignore"):
                return np.column_stack([np.log(a[:, 0]), np.log(a[:, 1]), a[:, 2]])

        s = self._term_scales()
        lo = np.concatenate([logs(self.lower)[self.vary], (self.term_lower / s)[self.term_vary]])
        hi = np.concatenate([logs(self.upper)[self.vary], (self.term_upper / s)[self.term_vary]])
        return lo, hi

    def clip(self, theta: Theta) -> Theta:
        """``theta`` with varied values inside the bounds (held values as held)."""
        el = np.where(self.vary, np.clip(theta.elements, self.lower, self.upper), self.fixed)
        terms = np.clip([theta.C0, theta.phi], self.term_lower, self.term_upper)
        terms = np.where(self.term_vary, terms, np.nan_to_num(self.term_fixed))
        return Theta(el, float(terms[0]), float(terms[1]))

    def varied_names(self) -> list[str]:
        """Names of the varied parameters, in the order of x (elements numbered as held here)."""
        names = [f"{kind}_{i + 1}" for i in range(self.n) for j, kind in enumerate(("K", "nu", "alpha"))
                 if self.vary[i, j]]
        return names + [name for name, v in zip(("C0", "eta"), self.term_vary) if v]

    def to_natural(self, theta: Theta) -> np.ndarray:
        """Values of the varied parameters in natural units: K, ν, α, C₀, η = 1/φ."""
        with np.errstate(divide="ignore"):
            terms = np.array([theta.C0, 1.0 / theta.phi if theta.phi > 0 else np.inf])
        return np.concatenate([theta.elements[self.vary], terms[self.term_vary]])

    # ----------------------------------------------------------------- kernels
    def shapes(self, theta: Theta) -> list[np.ndarray]:
        """G(t/ν_n; α_n) of each element (-)."""
        return [creep_shape(self.t / nu, alpha)[0] for _, nu, alpha in theta.elements]

    def model(self, theta: Theta, G: list[np.ndarray] | None = None) -> np.ndarray:
        """C(t_i; θ) (m/N)."""
        G = self.shapes(theta) if G is None else G
        return theta.C0 + sum(g / K for g, K in zip(G, theta.elements[:, 0])) + theta.phi * self.t

    def residual(self, theta: Theta, G: list[np.ndarray] | None = None) -> np.ndarray:
        """r_i = q_i (C(t_i; θ) − C_i) (-)."""
        return self.q * (self.model(theta, G) - self.C)

    def jacobian(self, theta: Theta, G: list[np.ndarray] | None = None) -> np.ndarray:
        """∂r/∂x over the varied parameters of the full parametrisation."""
        cols = []
        for i, (K, nu, alpha) in enumerate(theta.elements):
            need = self.vary[i]
            g, dlny, dalpha = creep_shape(self.t / nu, alpha, derivatives=bool(need[1] or need[2]),
                                          G=None if G is None else G[i])
            # ∂C/∂ln K = −G/K, ∂C/∂ln ν = −(∂G/∂ln y)/K, ∂C/∂α = (∂G/∂α)/K
            for flag, col in zip(need, (-g, None if dlny is None else -dlny, dalpha)):
                if flag:
                    cols.append(col / K)
        s = self._term_scales()
        if self.term_vary[0]:
            cols.append(np.full(self.t.size, s[0]))
        if self.term_vary[1]:
            cols.append(self.t * s[1])
        if not cols:
            return np.zeros((self.t.size, 0))
        return self.q[:, None] * np.column_stack(cols)

    # ----------------------------------------------------------------- variable projection
    def y_vary(self) -> np.ndarray:
        """Which (ln ν, α) of each element vary in the projected problem, shape (n, 2)."""
        return self.vary[:, 1:]

    def y_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        m = self.y_vary()
        lo = np.column_stack([np.log(self.lower[:, 1]), self.lower[:, 2]])[m]
        hi = np.column_stack([np.log(self.upper[:, 1]), self.upper[:, 2]])[m]
        return lo, hi

    def to_y(self, theta: Theta) -> np.ndarray:
        return np.column_stack([np.log(theta.elements[:, 1]), theta.elements[:, 2]])[self.y_vary()]

    @cached_property
    def _held_y(self) -> np.ndarray:
        return np.column_stack([np.log(np.nan_to_num(self.fixed[:, 1], nan=1.0)), np.nan_to_num(self.fixed[:, 2], nan=1.0)])

    @cached_property
    def _projection_parts(self):
        """What every projection shares: which columns are solved, the held parts' scales."""
        s = self.scale
        kinds = [i for i in range(self.n) if self.vary[i, 0]] + [-1 - j for j in range(2) if self.term_vary[j]]
        term_cols = (np.ones_like(self.t), self.t / self.t_max)
        term_scale = (s, s / self.t_max)
        rhs = self.C / s
        for j in range(2):
            if not self.term_vary[j] and self.term_fixed[j] > 0:
                rhs = rhs - term_cols[j] * self.term_fixed[j] / term_scale[j]
        el = np.nan_to_num(self.fixed[:, 0], nan=1.0)
        terms = np.nan_to_num(self.term_fixed)
        return kinds, term_cols, term_scale, rhs, el, terms, self.q * s

    def nonlinear(self, y: np.ndarray) -> np.ndarray:
        """(ν, α) per element from y (held values where held), shape (n, 2)."""
        z = self._held_y.copy()
        z[self.y_vary()] = y
        return np.column_stack([np.exp(z[:, 0]), z[:, 1]])

    def projection(self, y: np.ndarray, derivatives: bool = False, G: list | None = None) -> "Projection":
        """Solve the linear coefficients at ``y`` (NNLS) and form the projected residual."""
        nu_alpha = self.nonlinear(y)
        shapes, dl, da = [], [], []
        for i, (nu, alpha) in enumerate(nu_alpha):
            g, dlny, dalpha = creep_shape(self.t / nu, alpha, derivatives=derivatives,
                                          G=None if G is None else G[i])
            shapes.append(g)
            dl.append(dlny)
            da.append(dalpha)
        s = self.scale
        kinds, term_cols, term_scale, rhs, K_held, terms, qs = self._projection_parts
        columns = []
        for i, g in enumerate(shapes):
            if self.vary[i, 0]:
                columns.append(g)
            else:
                rhs = rhs - g / (self.fixed[i, 0] * s)
        columns += [term_cols[j] for j in range(2) if self.term_vary[j]]
        A = qs[:, None] * np.column_stack(columns) if columns else np.zeros((self.t.size, 0))
        b = qs * rhs
        c = nnls(A, b, maxiter=50 * max(A.shape[1], 1))[0] if A.shape[1] else np.zeros(0)
        # coefficients into natural units, within the bounds
        el = np.column_stack([K_held, nu_alpha])
        terms = terms.copy()
        for coef, kind in zip(c, kinds):
            if kind >= 0:
                el[kind, 0] = min(max(1.0 / (coef * s) if coef > 0 else np.inf, self.lower[kind, 0]), self.upper[kind, 0])
            else:
                j = -1 - kind
                terms[j] = min(max(coef * term_scale[j], self.term_lower[j]), self.term_upper[j])
        theta = Theta(el, float(terms[0]), float(terms[1]))
        return Projection(self, theta, shapes, A, b, c, kinds, dl, da, nu_alpha)


@dataclass(frozen=True, eq=False)
class Projection:
    """The variable-projection state at one y: the solved coefficients and residual."""

    problem: Problem
    theta: Theta
    shapes: list
    A: np.ndarray
    b: np.ndarray
    c: np.ndarray
    kinds: list
    dlny: list
    dalpha: list
    nu_alpha: np.ndarray | None = None

    @property
    def residual(self) -> np.ndarray:
        return self.A @ self.c - self.b

    @property
    def cost(self) -> float:
        r = self.residual
        return 0.5 * float(r @ r)

    def _derivatives(self) -> None:
        """∂G/∂ln y and ∂G/∂α of the varied elements, computed once, the shapes reused."""
        p = self.problem
        for i, (nu, alpha) in enumerate(self.nu_alpha):
            if self.dlny[i] is None and p.y_vary()[i].any():
                _, self.dlny[i], self.dalpha[i] = creep_shape(p.t / nu, alpha, derivatives=True, G=self.shapes[i])

    def jacobian(self) -> np.ndarray:
        """Kaufman's approximation J = P⊥ (∂A/∂y) c over the varied y."""
        self._derivatives()
        p = self.problem
        active = self.c > 0
        Q = np.linalg.qr(self.A[:, active])[0] if np.any(active) else np.zeros((self.A.shape[0], 0))
        col_of = {kind: j for j, kind in enumerate(self.kinds)}
        cols = []
        for i in range(p.n):
            # the element's coefficient 1/(K s), held or solved
            coef = self.c[col_of[i]] if i in col_of else 1.0 / (p.fixed[i, 0] * p.scale)
            for flag, d in zip(p.y_vary()[i], (-self.dlny[i], self.dalpha[i])):
                if flag:
                    v = p.q * p.scale * d * coef  # ∂(A c)/∂y_j, with ∂G/∂ln ν = −∂G/∂ln y
                    cols.append(v - Q @ (Q.T @ v))
        return np.column_stack(cols) if cols else np.zeros((self.A.shape[0], 0))
