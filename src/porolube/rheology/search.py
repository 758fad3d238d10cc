"""The global search and the polish of one model (N elements, one form).

1. Bounds and held values from the user's :class:`Parameters` and data-derived
   defaults (:func:`build_problem`).
2. Starts for (ν_n, α_n) from the model-free retardation spectrum
   (:func:`spectrum_seeds`) and from neighbouring fits (a split of the best
   N−1 fit, the chain fit of the same N).
3. A raced multi-start in the variable-projection problem (only ν and α vary;
   1/K_n, C₀, φ are solved exactly at every step): a short search from every
   start, then the best continues to convergence (:func:`search`).
4. A polish of all parameters together, with box bounds, to tolerance 1e-10
   (:func:`polish`), the covariance with parameters at a bound held fixed
   (:func:`assess`).

docs/theory.md ("Fitting") states the rules and budgets.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.optimize import least_squares

from porolube.errors import UserInputError
from porolube.rheology.parameters import KINDS, Parameters, parse_name
from porolube.rheology.problem import Form, Problem, Theta
from porolube.rheology.spectrum import RetardationSpectrum

#: Default lower bound of α (α → 0 is a spring-pot that never creeps).
ALPHA_MIN = 0.1
#: Default bounds: K in [0.01, 1e6]/max C, ν in [t_min/1e4, 1e4 t_max], C₀ in [0, max C],
#: φ = 1/η in [0, 10 max C / t_max].  ν reaches far past the data so that an element
#: can stand for a power law (ν ≫ t) or for a relaxed spring with an algebraic tail (ν ≪ t).
K_RANGE, NU_RANGE, PHI_MAX = (0.01, 1e6), 1e4, 10.0
# budgets (residual evaluations): a loose scout from every start, a tight finish of the best
_SCOUT_TOL, _SCOUT_NFEV = 1e-5, 6
_FINISH_TOL, _FINISH_NFEV = 1e-9, 80
_POLISH_TOL, _POLISH_NFEV = 1e-10, 200
#: A parameter within this fraction of its box (in x) of a bound is "at bound".
AT_BOUND = 1e-6


# --------------------------------------------------------------------------- problem
def build_problem(params: Parameters, n: int, form: Form, t: np.ndarray, C: np.ndarray, q: np.ndarray) -> tuple[Problem, Theta]:
    """The :class:`Problem` of ``n`` elements and ``form`` on samples (t > 0, C, q), and the
    given start values (NaN where none).

    Raises
    ------
    UserInputError — a parameter naming an element beyond ``n`` or a term the form
    lacks, bad bounds, a held parameter without a value, a value outside its bounds
    """
    scale, t_min, t_max = float(np.max(C)), float(t[0]), float(t[-1])
    lower = np.tile([K_RANGE[0] / scale, t_min / NU_RANGE, ALPHA_MIN], (n, 1))
    upper = np.tile([K_RANGE[1] / scale, t_max * NU_RANGE, 1.0], (n, 1))
    fixed, given = np.full((n, 3), np.nan), np.full((n, 3), np.nan)
    vary = np.ones((n, 3), dtype=bool)
    # terms: (C0, φ) — η bounds map to φ bounds
    t_lower, t_upper = np.array([0.0, 0.0]), np.array([scale, PHI_MAX * scale / t_max])
    t_vary = np.array([form.spring, form.dashpot])
    t_fixed, t_given = np.zeros(2), np.full(2, np.nan)
    for p in params:
        kind, i = parse_name(p.name)
        if kind in ("C0", "eta"):
            j = 0 if kind == "C0" else 1
            if not (form.spring if j == 0 else form.dashpot):
                raise UserInputError(f"parameter {p.name} needs a model with a series "
                                     f"{'spring' if j == 0 else 'dashpot'} (model {form.name!r})")
            lo, hi = _term_bounds(p, j, t_lower[j], t_upper[j])
            t_lower[j], t_upper[j] = lo, hi
            if p.value is None:
                if not p.vary:
                    raise UserInputError(f"fixed parameter {p.name} needs a value")
                continue
            v = _term_value(p, j)
            if p.vary and not lo <= v <= hi:
                raise UserInputError(f"value of {p.name} must lie within its bounds, got {p.value!r}")
            t_given[j] = v
            if not p.vary:
                t_vary[j], t_fixed[j] = False, v
            continue
        if i > n:
            raise UserInputError(f"parameter {p.name} names element {i} but the chain has {n}")
        i, j = i - 1, KINDS.index(kind)
        lo = float(lower[i, j] if p.min is None else p.min)
        hi = float(upper[i, j] if p.max is None else p.max)
        if not (np.isfinite(lo) and np.isfinite(hi)) or not (0 < lo < hi <= 1 if kind == "alpha" else 0 < lo < hi):
            allowed = "0 < min < max <= 1" if kind == "alpha" else "0 < min < max < inf"
            raise UserInputError(f"bounds of {p.name} must satisfy {allowed}, got min={lo!r}, max={hi!r}")
        lower[i, j], upper[i, j] = lo, hi
        if p.value is None:
            if not p.vary:
                raise UserInputError(f"fixed parameter {p.name} needs a value")
            continue
        v = float(p.value)
        if not (np.isfinite(v) and (0 < v <= 1 if kind == "alpha" else v > 0)) or (p.vary and not lo <= v <= hi):
            allowed = "(0, 1]" if kind == "alpha" else "(0, inf)"
            raise UserInputError(f"value of {p.name} must lie in {allowed} and within its bounds, got {v!r}")
        given[i, j] = v
        if not p.vary:
            vary[i, j], fixed[i, j] = False, v
    t_fixed = np.where(t_vary, np.nan, t_fixed)
    problem = Problem(t, C, q, scale, t_max, form, lower, upper, fixed, vary, t_lower, t_upper, t_fixed, t_vary)
    return problem, Theta(given, float(t_given[0]), float(t_given[1]))


def _term_bounds(p, j: int, lo: float, hi: float) -> tuple[float, float]:
    """Bounds of C₀ (m/N) or φ = 1/η (from η bounds in N·s/m)."""
    if p.min is None and p.max is None:
        return lo, hi
    if j == 0:
        lo = lo if p.min is None else float(p.min)
        hi = hi if p.max is None else float(p.max)
        if not (np.isfinite(lo) and np.isfinite(hi) and 0 <= lo < hi):
            raise UserInputError(f"bounds of C0 must satisfy 0 <= min < max < inf, got min={lo!r}, max={hi!r}")
        return lo, hi
    eta_lo = 1.0 / hi if p.min is None else float(p.min)
    eta_hi = np.inf if p.max is None else float(p.max)
    if not (np.isfinite(eta_lo) and 0 < eta_lo < eta_hi):
        raise UserInputError(f"bounds of eta must satisfy 0 < min < max, got min={eta_lo!r}, max={eta_hi!r}")
    return 1.0 / eta_hi, 1.0 / eta_lo


def _term_value(p, j: int) -> float:
    v = float(p.value)
    if j == 0:
        if not (np.isfinite(v) and v >= 0):
            raise UserInputError(f"value of C0 must be finite and >= 0, got {v!r}")
        return v
    if not v > 0:
        raise UserInputError(f"value of eta must be > 0 (inf: no flow), got {v!r}")
    return 1.0 / v


# --------------------------------------------------------------------------- seeds
def _least_variance(u: np.ndarray, m: np.ndarray, n: int) -> list[np.ndarray]:
    """Split sorted points u with masses m into n contiguous groups of least total
    mass-weighted variance (exact dynamic programme, O(n P²))."""
    P = u.size
    cm, cu, cu2 = (np.concatenate([[0.0], np.cumsum(a)]) for a in (m, m * u, m * u * u))
    best = np.full((n + 1, P + 1), np.inf)
    cut = np.zeros((n + 1, P + 1), dtype=int)
    best[0, 0] = 0.0
    for g in range(1, n + 1):
        for b in range(g, P + 1):
            a = np.arange(g - 1, b)  # group g holds points a … b−1
            mass = cm[b] - cm[a]
            with np.errstate(invalid="ignore", divide="ignore"):
                spread = np.where(mass > 0, (cu2[b] - cu2[a]) - (cu[b] - cu[a]) ** 2 / mass, 0.0)
            c = best[g - 1, a] + spread
            cut[g, b] = a[np.argmin(c)]
            best[g, b] = c.min()
    groups, b = [], P
    for g in range(n, 0, -1):
        groups.append(np.arange(cut[g, b], b))
        b = cut[g, b]
    return groups[::-1]


def _equal_mass(u: np.ndarray, m: np.ndarray, n: int) -> list[np.ndarray]:
    """Split sorted points u with masses m into n contiguous groups of about equal mass."""
    label = np.minimum(((np.cumsum(m) - 0.5 * m) / m.sum() * n).astype(int), n - 1)
    return [np.flatnonzero(label == g) for g in range(n) if np.any(label == g)]


def spectrum_seeds(spectrum: RetardationSpectrum, n: int, method: str = "variance") -> np.ndarray:
    """Deterministic (K, ν, α) seeds of an n-element chain from a retardation spectrum.

    The compliance of the spectrum's lines is grouped into n contiguous clusters
    along ln τ, of least within-cluster variance (``"variance"``) or of equal
    compliance (``"mass"``).  A cluster of compliance J gives K = 1/J,
    ν = exp(mean ln τ) and α from the spread of ln τ, inverting
    var(ln τ) = π²(1/α² − 1)/3, the variance of the Cole–Cole retardation
    spectrum of one fractional element (clipped to 0.3 ≤ α ≤ 1).  If the
    spectrum has fewer lines than n, the heaviest cluster is split.

    Parameters
    ----------
    spectrum : RetardationSpectrum — τ_j (s), J_j (m/N)
    n : int — number of elements
    method : ``"variance"`` or ``"mass"``

    Returns
    -------
    ndarray — shape (n, 3): K (N/m), ν (s), α; sorted by ν.

    References
    ----------
    K. S. Cole and R. H. Cole, J. Chem. Phys. 9 (1941) 341; docs/theory.md, "Fitting".
    """
    active = spectrum.J > 0
    if not np.any(active):  # all compliance in J₀ or flow: spread lines over the grid
        active = np.ones_like(spectrum.J, dtype=bool)
        weights = np.full(spectrum.J.size, 1.0 / spectrum.J.size)
    else:
        weights = spectrum.J
    u, m = np.log(spectrum.tau[active]), weights[active]
    split = _least_variance if method == "variance" else _equal_mass
    clusters = []
    for g in split(u, m, min(n, u.size)):
        mass = m[g].sum()
        mean = (m[g] * u[g]).sum() / mass
        clusters.append((mass, mean, (m[g] * (u[g] - mean) ** 2).sum() / mass))
    while len(clusters) < n:
        k = int(np.argmax([c[0] for c in clusters]))
        mass, mean, var = clusters.pop(k)
        clusters[k:k] = [(mass / 2, mean - 1.15, var), (mass / 2, mean + 1.15, var)]  # ν ÷× √10
    seeds = np.array([(1 / mass, np.exp(mean), 1 / np.sqrt(1 + 3 * var / np.pi**2)) for mass, mean, var in clusters])
    seeds[:, 2] = np.clip(seeds[:, 2], 0.3, 1.0)
    return seeds[np.argsort(seeds[:, 1])]


def split_seed(previous: np.ndarray) -> np.ndarray:
    """An (n+1)-element start from an n-element fit (rows K, ν, α): its most compliant
    element splits in two, ν ÷× 3, each with half its compliance."""
    i = int(np.argmin(previous[:, 0]))
    K, nu, alpha = previous[i]
    rows = np.vstack([np.delete(previous, i, axis=0), [2 * K, nu / 3, alpha], [2 * K, 3 * nu, alpha]])
    return rows[np.argsort(rows[:, 1])]


def spectrum_starts(spectrum: RetardationSpectrum, n: int) -> list[np.ndarray]:
    """Both clusterings with α from the spread and, for n ≤ 2, the variance clustering
    with α = 1 (rows K, ν, α)."""
    variance, mass = spectrum_seeds(spectrum, n, "variance"), spectrum_seeds(spectrum, n, "mass")
    starts = [variance, mass]
    if n <= 2:
        starts.append(np.column_stack([variance[:, :2], np.ones(n)]))
    return starts


def distinct(starts: list[np.ndarray], given: np.ndarray) -> list[np.ndarray]:
    """Starts with given values put in, near-duplicates (5 % in ν, 0.01 in α) dropped."""
    kept: list[np.ndarray] = []
    for s in starts:
        s = np.where(np.isfinite(given), given, s)
        if not any(np.all(np.abs(np.log(s[:, 1] / k[:, 1])) < 0.05) and np.all(np.abs(s[:, 2] - k[:, 2]) < 0.01)
                   for k in kept):
            kept.append(s)
    return kept


# --------------------------------------------------------------------------- local solves
class _Projected:
    """fun/jac of the variable-projection problem; least_squares asks for J(y) right
    after f(y) at the same y, so the shapes are reused."""

    def __init__(self, problem: Problem):
        self.problem, self._y, self._proj, self.nfev = problem, None, None, 0

    def _at(self, y):
        if self._y is None or not np.array_equal(y, self._y):
            self._proj = self.problem.projection(y)
            self._y = np.array(y, copy=True)
        return self._proj

    def fun(self, y):
        self.nfev += 1
        return self._at(y).residual

    def jac(self, y):
        return self._at(y).jacobian()  # the derivatives are computed here, once, from the shapes


@dataclass(frozen=True, eq=False)
class Local:
    """A local optimum (or where a budget ended)."""

    theta: Theta
    cost: float  # ½ Σ r² on the samples searched
    status: int  # least_squares status; 0 = budget spent
    nfev: int
    starts: int


def _projected_solve(problem: Problem, y0: np.ndarray, tol: float, max_nfev: int) -> tuple[np.ndarray, float, int, int]:
    f = _Projected(problem)
    if y0.size == 0:
        return y0, 0.5 * float(np.sum(f.fun(y0) ** 2)), 1, 1
    lo, hi = problem.y_bounds()
    res = least_squares(f.fun, np.clip(y0, lo, hi), jac=f.jac, bounds=(lo, hi), method="trf", x_scale="jac",
                        ftol=tol, xtol=tol, gtol=tol, max_nfev=max_nfev)
    return res.x, float(res.cost), int(res.status), f.nfev


def search(problem: Problem, starts: list[np.ndarray], tick: Callable[[], None] | None = None) -> Local:
    """Raced multi-start over (ν, α) in the projected problem; ``starts`` are (n, 3) rows.

    Every start gets ``_SCOUT_NFEV`` evaluations at tolerance 1e-5; the best continues
    to convergence, and so does the runner-up when its cost is within 5 % of the best's
    but it lies elsewhere (ν differing by more than 10 %, or α by 0.02): a second valley.
    """
    runs, nfev = [], 0
    for theta0 in starts:
        y0 = problem.to_y(Theta(np.asarray(theta0, dtype=float)))
        y, cost, status, used = _projected_solve(problem, y0, _SCOUT_TOL, _SCOUT_NFEV)
        runs.append((cost, y, status))
        nfev += used
    runs.sort(key=lambda r: r[0])
    finished = []
    for rank, (cost, y, status) in enumerate(runs[:2]):
        if rank == 1 and not (cost <= 1.05 * runs[0][0] and _elsewhere(problem, y, runs[0][1])):
            break
        y, cost, status, used = _projected_solve(problem, y, _FINISH_TOL, _FINISH_NFEV)
        nfev += used
        finished.append((cost, y, status))
    cost, y, status = min(finished, key=lambda r: r[0])
    if tick is not None:
        tick()
    proj = problem.projection(y)
    return Local(problem.clip(proj.theta), proj.cost, status, nfev, len(starts))


def refine(problem: Problem, local: Local, max_nfev: int = 400) -> Local:
    """Continue a search whose finish ran out of budget (a long, flat valley: noise-free data)."""
    y, cost, status, used = _projected_solve(problem, problem.to_y(local.theta), _FINISH_TOL, max_nfev)
    proj = problem.projection(y)
    return Local(problem.clip(proj.theta), proj.cost, status, local.nfev + used, local.starts)


def _elsewhere(problem: Problem, a: np.ndarray, b: np.ndarray) -> bool:
    """Two projected points in different places: some ln ν apart by 0.1, or α by 0.02."""
    mask = problem.y_vary()
    kinds = np.broadcast_to(np.array([0, 1]), mask.shape)[mask]  # 0: ln ν, 1: α
    d = np.abs(a - b)
    return bool(np.any(d[kinds == 0] > 0.1) or np.any(d[kinds == 1] > 0.02))


def polish(problem: Problem, start: Theta, tol: float = _POLISH_TOL, max_nfev: int = _POLISH_NFEV) -> tuple[Local, np.ndarray]:
    """All parameters together from ``start``, with box bounds; returns the optimum and
    the active-bound flags (−1 lower, 0 free, 1 upper) of the varied parameters."""
    lo, hi = problem.x_bounds()
    x0 = np.clip(problem.to_x(problem.clip(start)), lo, hi)
    cache: dict = {}

    def shapes(x):
        if cache.get("x") is None or not np.array_equal(cache["x"], x):
            th = problem.to_theta(x)
            cache.update(x=np.array(x, copy=True), theta=th, G=problem.shapes(th))
        return cache["theta"], cache["G"]

    count = [0]

    def fun(x):
        count[0] += 1
        th, G = shapes(x)
        return problem.residual(th, G)

    def jac(x):
        th, G = shapes(x)
        return problem.jacobian(th, G)

    if x0.size == 0:
        r = fun(x0)
        return Local(problem.to_theta(x0), 0.5 * float(r @ r), 1, 1, 0), np.zeros(0, dtype=int)
    res = least_squares(fun, x0, jac=jac, bounds=(lo, hi), method="trf", x_scale="jac",
                        ftol=tol, xtol=tol, gtol=tol, max_nfev=max_nfev)
    width = np.where(np.isfinite(hi - lo), hi - lo, np.maximum(np.abs(res.x), 1.0))
    active = np.where(res.x - lo <= AT_BOUND * width, -1, np.where(hi - res.x <= AT_BOUND * width, 1, 0))
    active = np.where(res.active_mask != 0, res.active_mask, active)
    # a parameter at a bound is put on it (φ = 0 is no flow, not a vast η)
    x = np.where(active < 0, lo, np.where(active > 0, hi, res.x))
    r = fun(x)
    return Local(problem.to_theta(x), 0.5 * float(r @ r), int(res.status), count[0], 0), active


# --------------------------------------------------------------------------- covariance
@dataclass(frozen=True, eq=False)
class Assessment:
    """Covariance and standard errors of an optimum in natural units.

    ``free`` marks the varied parameters not at a bound (they alone enter the
    covariance); ``cov`` is over them, in the order of ``free``'s True entries.
    ``identifiable`` is False when JᵀJ over them is singular.
    """

    free: np.ndarray
    cov: np.ndarray
    stderr: np.ndarray  # over all varied parameters; NaN where not free
    identifiable: bool


def assess(problem: Problem, local: Local, active: np.ndarray, m: int) -> Assessment:
    """s²(JᵀJ)⁻¹ over the free parameters (natural units), s² = 2·cost/(m − k).

    K, ν and η are reported in natural units: ∂r/∂K = (∂r/∂ln K)/K, likewise ν;
    ∂r/∂C₀ = (∂r/∂(C₀/s))/s; ∂r/∂η = −φ² ∂r/∂φ.
    """
    theta = local.theta
    J = problem.jacobian(theta)
    k_all = J.shape[1]
    natural = np.concatenate([np.column_stack([theta.elements[:, 0], theta.elements[:, 1],
                                               np.ones(problem.n)])[problem.vary],
                              _term_natural(problem, theta)])
    J = J / natural
    free = active == 0
    stderr = np.full(k_all, np.nan)
    k = int(free.sum())
    if k == 0:
        return Assessment(free, np.zeros((0, 0)), stderr, True)
    Jf = J[:, free]
    norms = np.linalg.norm(Jf, axis=0)
    if m <= k or np.any(norms == 0) or not np.all(np.isfinite(Jf)):
        return Assessment(free, np.full((k, k), np.inf), stderr, False)
    # scale the columns first: K ~ 1e7 N/m and α ~ 1 are many decades apart; the SVD of
    # the small triangular factor gives that of the tall Jacobian
    _, s, Vt = np.linalg.svd(np.linalg.qr(Jf / norms, mode="r"))
    if s[-1] <= s[0] * 1e-12:
        return Assessment(free, np.full((k, k), np.inf), stderr, False)
    cov = (2.0 * local.cost / (m - k)) * ((Vt.T / s**2) @ Vt) / np.outer(norms, norms)
    stderr[free] = np.sqrt(np.diag(cov))
    return Assessment(free, cov, stderr, True)


def _term_natural(problem: Problem, theta: Theta) -> np.ndarray:
    """Divisors turning ∂r/∂(C₀/s), ∂r/∂(φ t_max/s) into ∂r/∂C₀, ∂r/∂η."""
    s = problem.scale
    out = []
    if problem.term_vary[0]:
        out.append(s)
    if problem.term_vary[1]:
        # ∂r/∂η = ∂r/∂φ · (−φ²), ∂r/∂φ = ∂r/∂(φ t_max/s) · t_max/s
        out.append(-(s / problem.t_max) / theta.phi**2 if theta.phi > 0 else np.inf)
    return np.asarray(out, dtype=float)
