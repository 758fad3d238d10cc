"""Model selection: every candidate (N elements × form) searched, assessed and ranked.

Rules (docs/theory.md, "Choosing the model"):

* information criteria on all samples: AIC = m ln(S/m) + 2k, AICc, BIC = m ln(S/m) + k ln m;
* a candidate is rejected only when its search did not converge, when one of two
  or more elements carries less than ``MIN_COMPLIANCE_SHARE`` of Σ 1/K_n, or when a
  free parameter (varied and not at a bound) is not identifiable: JᵀJ singular, or
  a standard error larger than the value.  An element whose ν lies outside the
  data is *not* a reason: it may stand for C₀ or for flow, and the report says so;
* among the candidates left, the lowest BIC sets the bar; of those within ΔBIC of
  it the one with the fewest varied parameters wins (then the lower BIC): a model
  with an explicit spring or dashpot has two parameters fewer than one that lets
  an element stand in for it, so the explicit term is preferred;
* candidates are tried in order of their parameter count k; a form stops growing
  after two successive N fail to lower its best BIC by more than ΔBIC, and once an
  accepted candidate has white residuals (:func:`is_white`: nothing systematic is
  left) no candidate with as many parameters or more is tried.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from porolube.rheology.models import Chain
from porolube.rheology.problem import Form, Problem, Theta
from porolube.rheology.search import Assessment, Local, assess, polish, refine

#: An element (of two or more) with less than this share of the elements' compliance Σ 1/K_n
#: is degenerate (not of C₀ or of the flow, which may dwarf it).
MIN_COMPLIANCE_SHARE = 0.01
#: Lags of the whiteness test (Σ of the first L autocorrelations, L = min(10, m/10)).
WHITE_LAGS = 10
#: Residuals are white when that sum is below this many of its standard deviations √(L/m).
WHITE_SIGMAS = 3.0
#: …and their RMS within this factor of the model-free spectrum's (which fits the noise a little).
WHITE_FLOOR_FACTOR = 2.0


@dataclass(frozen=True, eq=False)
class Candidate:
    """One searched model and its criteria on all m samples."""

    form: Form
    n: int
    problem: Problem  # on all samples
    local: Local
    active: np.ndarray  # −1/0/1 per varied parameter
    assessment: Assessment
    rss: float
    m: int
    polished: bool
    rejected: str | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def k(self) -> int:
        return self.problem.n_varied

    @property
    def aic(self) -> float:
        return self.m * np.log(self.rss / self.m) + 2 * self.k

    @property
    def aicc(self) -> float:
        d = self.m - self.k - 1
        return self.aic + (2 * self.k * (self.k + 1) / d if d > 0 else np.inf)

    @property
    def bic(self) -> float:
        return self.m * np.log(self.rss / self.m) + self.k * np.log(self.m)

    @property
    def rms(self) -> float:
        return float(np.sqrt(self.rss / self.m))

    @property
    def chain(self) -> Chain:
        return self.local.theta.chain()

    @property
    def label(self) -> str:
        return f"{self.form.name}, N = {self.n}"


def bound_flags(problem: Problem, theta: Theta, tol: float = 1e-4) -> np.ndarray:
    """−1/0/1 for each varied parameter of ``theta``: at its lower bound, free, at its upper.

    ``tol`` is a fraction of the box (in x); loose, as the search ends near a bound,
    not on it (the polish of the chosen model decides with the optimiser's own flags).
    """
    x = problem.to_x(theta)
    lo, hi = problem.x_bounds()
    width = np.where(np.isfinite(hi - lo), hi - lo, np.maximum(np.abs(x), 1.0))
    return np.where(x - lo <= tol * width, -1, np.where(hi - x <= tol * width, 1, 0))


def lag1(r: np.ndarray) -> float:
    """Lag-1 autocorrelation of a residual sequence (-)."""
    r = r - np.mean(r)
    denom = float(r @ r)
    return float(r[1:] @ r[:-1]) / denom if denom > 0 else 0.0


def is_white(r: np.ndarray) -> bool:
    """Residuals that look like independent noise: both of

    * Q = Σ_{l=1}^{L} ρ_l < 3 √(L/m): a smooth systematic part of size a·σ adds
      ≈ a²/(1 + a²) to every ρ_l, so Q detects a ≳ (9/(L m))^¼ — about 0.23 at m = 300,
      below the a ≈ 0.3 at which another element would lower BIC by ΔBIC + 3 ln m;
    * Ljung–Box, m(m + 2) Σ ρ_l²/(m − l) below the 0.999 quantile of χ²(L): residuals
      that oscillate (autocorrelations of both signs) are not white either.
    """
    # the χ² quantile chi2.ppf(q, L) is chdtri(L, 1 − q): scipy.stats would cost 0.4 s to import
    from scipy.special import chdtri

    m = r.size
    lags = int(min(WHITE_LAGS, max(1, m // 10)))
    r = r - np.mean(r)
    denom = float(r @ r)
    if denom == 0 or m < 20:
        return False
    rho = np.array([float(r[k:] @ r[:-k]) / denom for k in range(1, lags + 1)])
    ljung_box = m * (m + 2) * float(np.sum(rho**2 / (m - np.arange(1, lags + 1))))
    return bool(rho.sum() < WHITE_SIGMAS * np.sqrt(lags / m) and ljung_box < chdtri(lags, 0.001))


def candidate(problem_full: Problem, local: Local, do_polish: bool) -> Candidate:
    """Assess a search result on all samples (optionally polishing it there first)."""
    polished = False
    if do_polish:
        local_p, active = polish(problem_full, local.theta)
        local = Local(local_p.theta, local_p.cost, local_p.status if local.status > 0 else local_p.status,
                      local.nfev + local_p.nfev, local.starts)
        polished = True
    else:
        r = problem_full.residual(local.theta)
        local = Local(local.theta, 0.5 * float(r @ r), local.status, local.nfev, local.starts)
        active = bound_flags(problem_full, local.theta)
    m = problem_full.t.size
    ass = assess(problem_full, local, active, m)
    rss = max(2.0 * local.cost, np.finfo(float).tiny)
    return Candidate(problem_full.form, problem_full.n, problem_full, local, active, ass, rss, m,
                     polished, _rejection(problem_full, local, ass), _notes(problem_full, local.theta))


def _collapsed(theta: Theta) -> bool:
    """An element of two or more with under a tenth of :data:`MIN_COMPLIANCE_SHARE` of the
    elements' compliance: it stands for nothing, and the candidate will be rejected as degenerate."""
    if theta.elements.shape[0] < 2:
        return False
    compliances = 1.0 / theta.elements[:, 0]
    return bool(np.min(compliances) < 0.1 * MIN_COMPLIANCE_SHARE * np.sum(compliances))


def _rejection(problem: Problem, local: Local, ass: Assessment) -> str | None:
    if local.status <= 0:
        return "least squares did not converge within its budget"
    if problem.n > 1:
        compliances = 1.0 / local.theta.elements[:, 0]
        shares = compliances / compliances.sum()
        i = int(np.argmin(shares))
        if shares[i] < MIN_COMPLIANCE_SHARE:
            return (f"element with nu = {local.theta.elements[i, 1]:.3g} s carries only {100 * shares[i]:.2g} % "
                    "of the elements' compliance")
    if not ass.identifiable:
        return "Jacobian is singular: parameters not identifiable"
    values = np.abs(problem.to_natural(local.theta))
    rel = np.where(ass.free, ass.stderr / np.where(values > 0, values, np.inf), 0.0)
    if np.any(rel > 1.0):
        j = int(np.argmax(rel))
        return f"standard error of {problem.varied_names()[j]} exceeds its value"
    return None


def _notes(problem: Problem, theta: Theta) -> tuple[str, ...]:
    """Elements whose ν lies outside the data: what they stand for."""
    t_min, t_max = float(problem.t[0]), float(problem.t[-1])
    notes = []
    for K, nu, alpha in sorted(theta.elements.tolist(), key=lambda r: r[1]):
        if nu < t_min:
            notes.append(f"element with nu = {nu:.3g} s lies below the data (t >= {t_min:.3g} s): "
                         f"it acts as an instantaneous compliance (a series spring)")
        elif nu > t_max:
            notes.append(f"element with nu = {nu:.3g} s lies above the data (t <= {t_max:.3g} s): it acts as "
                         + ("flow (a series dashpot)" if alpha > 0.95 else f"power-law creep ~ t^{alpha:.2g}"))
    return tuple(notes)


def choose(candidates: list[Candidate], delta_bic: float) -> tuple[Candidate, str]:
    """The selected candidate and a one-line account of the rule."""
    eligible = [c for c in candidates if c.rejected is None] or list(candidates)
    lowest = min(c.bic for c in eligible)
    near = [c for c in eligible if c.bic <= lowest + delta_bic]
    chosen = min(near, key=lambda c: (c.k, c.bic))
    best = min(eligible, key=lambda c: c.bic)
    why = (f"{chosen.label} by BIC: the fewest parameters (k = {chosen.k}) within {delta_bic:g} of the lowest BIC "
           f"({best.label})")
    if not any(c.rejected is None for c in candidates):
        why += "; every candidate was rejected, so the lowest BIC of all is shown"
    return chosen, why


def run_candidates(
    forms: list[Form], counts: list[int], build: Callable[[Form, int], tuple[Problem, Problem, Theta]],
    starts_for: Callable[[Form, int, dict], list[np.ndarray]], search_fn: Callable, delta_bic: float,
    tick: Callable[[str], None], polish_all: bool, floor_rms: Callable[[Form], float] | None = None,
) -> tuple[list[Candidate], str]:
    """Search the candidates (form, N) in order of their parameter count, with the early stops
    of the module docstring.

    ``build(form, n)`` gives (problem on the search samples, problem on all samples,
    given start values); ``starts_for(form, n, found)`` the starts, knowing the
    candidates ``found`` so far (keyed by (form name, n)).  A candidate is skipped
    (and counted as done) when an accepted candidate with white residuals has no more
    parameters: its residuals are noise, which more parameters cannot lower by ΔBIC.
    White needs, besides :func:`is_white`, an RMS on the search samples within
    ``WHITE_FLOOR_FACTOR`` of ``floor_rms(form)`` (the model-free spectrum's there),
    when given.  Returns the candidates and a line on those skipped ("" if none).
    """
    order = sorted(((f, n) for f in forms for n in counts), key=lambda fn: (3 * fn[1] + fn[0].spring + fn[0].dashpot,
                                                                             forms.index(fn[0])))
    found: dict[tuple[str, int], Candidate] = {}
    out: list[Candidate] = []
    best_of_form: dict[str, float] = {}
    misses: dict[str, int] = {}
    white_k, white_label = np.inf, ""
    past_white, past_misses = 0, 0
    best_bic = np.inf
    for form, n in order:
        tick(f"{form.name}, N = {n}")
        search_problem, full_problem, given = build(form, n)
        if full_problem.n_varied >= white_k:
            past_white += 1
            continue
        if misses.get(form.name, 0) >= 2:
            past_misses += 1
            continue
        local = search_fn(search_problem, starts_for(form, n, found))
        cand = candidate(full_problem, local, polish_all)
        if local.status <= 0 and cand.bic < best_bic + delta_bic and not _collapsed(local.theta):
            # out of budget but in contention: follow the valley to its end (not for a candidate
            # with an element that carries next to no compliance: that is the N − 1 chain, already
            # tried, and a degenerate valley the budget cannot finish; rigid creep spent 0.85 s here)
            local = refine(search_problem, local)
            cand = candidate(full_problem, local, polish_all)
        found[(form.name, n)] = cand
        out.append(cand)
        best = best_of_form.get(form.name, np.inf)
        misses[form.name] = 0 if cand.bic < best - delta_bic else misses.get(form.name, 0) + 1
        best_of_form[form.name] = min(best, cand.bic)
        if cand.rejected is None:
            best_bic = min(best_bic, cand.bic)
        near_floor = floor_rms is None or (np.sqrt(np.mean(search_problem.residual(cand.local.theta) ** 2))
                                           <= WHITE_FLOOR_FACTOR * floor_rms(form))
        if cand.rejected is None and near_floor and is_white(full_problem.residual(cand.local.theta)) \
                and cand.k < white_k:
            white_k, white_label = cand.k, cand.label
    notes = []
    if past_white:
        notes.append(f"{past_white} with as many parameters as {white_label} or more (its residuals are white)")
    if past_misses:
        notes.append(f"{past_misses} past two N of their form that did not lower BIC by {delta_bic:g}")
    return out, ("not tried: " + "; ".join(notes) if notes else "")
