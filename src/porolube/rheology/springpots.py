"""Spring-pot networks: the fractional Maxwell, Kelvin–Voigt and Zener families and their limits.

A spring-pot (Scott Blair element) of quasi-property c and order a, 0 ≤ a ≤ 1, has
G*(s) = c s^a: a = 0 is a spring (c a modulus), a = 1 a dashpot (c a viscosity).  A
:class:`Network` puts branches in parallel, each a series of spring-pots:

    G*(s) = Σ_b [ Σ_j 1/(c_bj s^(a_bj)) ]⁻¹.

Closed forms (Mittag-Leffler terms, :mod:`porolube.rheology.views`):

* G(t) of a branch of one spring-pot: c t^(−a)/Γ(1 − a); of two in series (a > b):
  c₂ t^(−b) E_{a−b, 1−b}(−(c₂/c₁) t^(a−b)); G(t) of a network is the sum over branches;
* J(t) of one branch: Σ_j t^(a_j)/(c_j Γ(1 + a_j)); of two single spring-pots in
  parallel (a > b): (t^a/c₁) E_{a−b, 1+a}(−(c₂/c₁) t^(a−b));
* J(t) of a Zener network, c₀ s^p in parallel with (c₁ s^a in series with c₂ s^b),
  a > b, when p = b:  J = t^b E_{a−b,1+b}(−λt^(a−b))/(c₀ + c₂) + c₂ t^a E_{a−b,1+a}(−λt^(a−b))/(c₁(c₀ + c₂)),
  λ = c₀c₂/(c₁(c₀ + c₂));  when p = a:  J = t^a E_{a−b,1+a}(−μt^(a−b))/c₀ + c₂ t^(2a−b) E_{a−b,1+2a−b}(−μt^(a−b))/(c₀c₁),
  μ = c₂(c₀ + c₁)/(c₀c₁) (partial fractions of 1/(s G*(s)));

every other view is the Talbot inverse of its transform.  :data:`FAMILIES` names the
networks pyRheo and RHEOS fit (springpot, Maxwell, Kelvin–Voigt, standard linear solid,
fractional Maxwell / Kelvin–Voigt / Zener and their gel, liquid and solid limits), each
with its parameters; :func:`build` makes one from parameter values.  Stiffness units
follow the data: Pa for a material, N/m for a specimen, N/m² per unit depth.

References
----------
G. W. Scott Blair (1947); H. Schiessel, R. Metzler, A. Blumen, T. F. Nonnenmacher,
J. Phys. A 28 (1995) 6567 (fractional Maxwell, Kelvin–Voigt, Zener); A. Jaishankar,
G. H. McKinley, Proc. R. Soc. A 469 (2013) 20120284; docs/theory.md, "Models beyond the chains".
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np
from numpy.typing import ArrayLike

from porolube.errors import UserInputError
from porolube.rheology.models import Views
from porolube.rheology.views import MIN_ML_ORDER, MLTerm, TimeViews

#: Orders closer than this are one spring-pot (c₁c₂/(c₁ + c₂) in series, c₁ + c₂ in parallel).
SAME_ORDER = 1e-12


@dataclass(frozen=True)
class Springpot:
    """A spring-pot: G*(s) = c s^order.

    Attributes
    ----------
    c : float — quasi-property (stiffness unit × s^order), > 0: a modulus for order 0,
        a viscosity for order 1
    order : float — 0 ≤ order ≤ 1
    """

    c: float
    order: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.c) and self.c > 0):
            raise UserInputError(f"a spring-pot's quasi-property must be positive and finite, got {self.c!r}")
        if not (0.0 <= self.order <= 1.0):
            raise UserInputError(f"a spring-pot's order must lie in [0, 1], got {self.order!r}")

    def modulus_s(self, s: np.ndarray) -> np.ndarray:
        return self.c * s**self.order if self.order else np.full(np.shape(s), self.c, dtype=complex)


def _series_pair(branch: tuple[Springpot, ...]) -> tuple[Springpot, ...]:
    """A branch with spring-pots of one order merged (series: compliances add), orders descending."""
    merged: list[Springpot] = []
    for sp in sorted(branch, key=lambda e: -e.order):
        if merged and abs(merged[-1].order - sp.order) <= SAME_ORDER:
            last = merged.pop()
            merged.append(Springpot(last.c * sp.c / (last.c + sp.c), last.order))
        else:
            merged.append(sp)
    return tuple(merged)


@dataclass(frozen=True, eq=False)
class Network(Views, TimeViews):
    """Branches in parallel, each a series of spring-pots (module docstring).

    Attributes
    ----------
    branches : tuple of tuple of Springpot
    name : str — the family, if any (:data:`FAMILIES`)
    """

    branches: tuple[tuple[Springpot, ...], ...]
    name: str = ""

    def __post_init__(self) -> None:
        branches = tuple(tuple(b) for b in self.branches)
        if not branches or not all(branches):
            raise UserInputError("a network needs at least one branch, each of at least one spring-pot")
        object.__setattr__(self, "branches", branches)

    # ----------------------------------------------------------------- frequency views
    def modulus_s(self, s: ArrayLike) -> np.ndarray:
        """G*(s) (stiffness unit) at complex ``s`` (1/s), principal branch of s^a."""
        s = np.asarray(s, dtype=complex)
        total = np.zeros(s.shape, dtype=complex)
        for branch in self.branches:
            if len(branch) == 1:
                total = total + branch[0].modulus_s(s)
            else:
                total = total + 1.0 / sum(1.0 / sp.modulus_s(s) for sp in branch)
        return total

    def impedance(self, omega: ArrayLike) -> np.ndarray:
        """G*(iω) = G′ + iG″ (stiffness unit); ``omega`` > 0 in rad/s."""
        return self.frequency_response(omega)[0]

    def frequency_response(self, omega: ArrayLike, derivatives: bool = False):
        """G*(iω) and, with ``derivatives``, ∂G*/∂ln c and ∂G*/∂a of every spring-pot (branch
        order): (iω)^a = ω^a e^(iπa/2), so no complex power is taken; in a series branch
        B = (Σ 1/e_j)⁻¹ of e_j = c_j (iω)^(a_j), ∂B/∂ln c_j = B²/e_j, ∂B/∂a_j = (B²/e_j)(ln ω + iπ/2).

        Returns
        -------
        (G*, [(∂G*/∂ln c, ∂G*/∂a), …]) — the list empty without ``derivatives``.
        """
        omega = np.asarray(omega, dtype=float)
        with np.errstate(divide="ignore"):
            return self.response_s(np.log(omega) + 0.5j * np.pi, derivatives, log_given=True)

    def response_s(self, s: ArrayLike, derivatives: bool = False, log_given: bool = False):
        """G*(s) at complex ``s`` (1/s) and, with ``derivatives``, ∂G*/∂ln c and ∂G*/∂a of every
        spring-pot (as :meth:`frequency_response`, ln(iω) replaced by ln s, principal branch);
        ``log_given``: ``s`` holds ln s already."""
        log_iw = np.asarray(s, dtype=complex) if log_given else np.log(np.asarray(s, dtype=complex))
        total = np.zeros(log_iw.shape, dtype=complex)
        parts = []
        for branch in self.branches:
            e = [sp.c * np.exp(sp.order * log_iw) for sp in branch]
            if len(e) == 1:
                B = e[0]
                if derivatives:
                    parts.append((B, B * log_iw))
            else:
                B = 1.0 / sum(1.0 / ej for ej in e)
                if derivatives:
                    for ej in e:
                        d = B * B / ej
                        parts.append((d, d * log_iw))
            total = total + B
        return total, parts

    def complex_modulus(self, omega: ArrayLike) -> np.ndarray:
        """G*(iω), the same as :meth:`impedance`."""
        return self.impedance(omega)

    def s_compliance(self, s: ArrayLike) -> np.ndarray:
        """s·J(s) = 1/G*(s) (compliance unit)."""
        return 1.0 / self.modulus_s(s)

    @property
    def static_stiffness(self) -> float:
        """G*(0): the equilibrium modulus (0 for a liquid)."""
        total = 0.0
        for branch in self.branches:
            if all(sp.order == 0.0 for sp in branch):
                total += 1.0 / sum(1.0 / sp.c for sp in branch)
        return total

    @property
    def has_flow(self) -> bool:
        """J(t) grows without bound: every branch holds a spring-pot of order > 0."""
        return self.static_stiffness == 0.0

    # ----------------------------------------------------------------- closed forms
    def relaxation_terms(self) -> tuple[MLTerm, ...] | None:
        terms = []
        for branch in self.branches:
            branch = _series_pair(branch)
            if len(branch) == 1:
                sp = branch[0]
                terms.append(MLTerm(sp.c, 0.0, 1.0, 1.0 - sp.order))
            elif len(branch) == 2:
                (c1, a), (c2, b) = ((sp.c, sp.order) for sp in branch)
                if a - b < MIN_ML_ORDER:
                    return None
                terms.append(MLTerm(c2, c2 / c1, a - b, 1.0 - b))
            else:
                return None
        return tuple(terms)

    def creep_terms(self) -> tuple[MLTerm, ...] | None:
        branches = [_series_pair(b) for b in self.branches]
        if len(branches) == 1:
            return tuple(MLTerm(1.0 / sp.c, 0.0, 1.0, 1.0 + sp.order) for sp in branches[0])
        singles = sorted((b[0] for b in branches if len(b) == 1), key=lambda e: -e.order)
        pairs = [b for b in branches if len(b) == 2]
        if len(branches) == len(singles):  # spring-pots in parallel: merge equal orders
            merged: list[Springpot] = []
            for sp in singles:
                if merged and abs(merged[-1].order - sp.order) <= SAME_ORDER:
                    merged[-1] = Springpot(merged[-1].c + sp.c, sp.order)
                else:
                    merged.append(sp)
            if len(merged) == 1:
                return (MLTerm(1.0 / merged[0].c, 0.0, 1.0, 1.0 + merged[0].order),)
            if len(merged) == 2 and merged[0].order - merged[1].order >= MIN_ML_ORDER:
                (c1, a), (c2, b) = ((sp.c, sp.order) for sp in merged)
                return (MLTerm(1.0 / c1, c2 / c1, a - b, 1.0 + a),)
            return None
        if len(branches) == 2 and len(singles) == 1 and len(pairs) == 1:
            c0, p = singles[0].c, singles[0].order
            (c1, a), (c2, b) = ((sp.c, sp.order) for sp in pairs[0])
            if a - b < MIN_ML_ORDER:
                return None
            if abs(p - b) <= SAME_ORDER:
                lam = c0 * c2 / (c1 * (c0 + c2))
                return (MLTerm(1.0 / (c0 + c2), lam, a - b, 1.0 + b), MLTerm(c2 / (c1 * (c0 + c2)), lam, a - b, 1.0 + a))
            if abs(p - a) <= SAME_ORDER:
                mu = c2 * (c0 + c1) / (c0 * c1)
                return (MLTerm(1.0 / c0, mu, a - b, 1.0 + a), MLTerm(c2 / (c0 * c1), mu, a - b, 1.0 + 2 * a - b))
        return None

    # ----------------------------------------------------------------- creep naming shared with Chain
    def compliance(self, t: ArrayLike) -> np.ndarray:
        """J(t), the creep compliance (the same as :meth:`creep`)."""
        return self.creep(t)


# --------------------------------------------------------------------------- families
@dataclass(frozen=True)
class Family:
    """A named network and its parameters.

    Attributes
    ----------
    name : str
    title : str — words for reports
    parameters : tuple of str — names in order; ``alpha``, ``beta``, ``kappa`` are orders
    structure : tuple of tuple of (str, str or float) — per branch, per spring-pot the
        name of its quasi-property and its order (a number, or the name of an order)
    pyrheo : str — the name pyRheo gives the same model
    """

    name: str
    title: str
    parameters: tuple[str, ...]
    structure: tuple[tuple[tuple[str, str | float], ...], ...]
    pyrheo: str = ""

    def springpot_parameters(self) -> tuple[tuple[str, str | None], ...]:
        """(quasi-property name, order name or None when fixed) of every spring-pot, in branch order."""
        return tuple((c, o if isinstance(o, str) else None) for branch in self.structure for c, o in branch)

    @property
    def orders(self) -> tuple[str, ...]:
        """The parameters that are orders (dimensionless, in [0, 1])."""
        return tuple(p for p in self.parameters if p in ORDER_NAMES)

    def order_of(self, parameter: str, values: Mapping[str, float] | None = None) -> float | None:
        """The order of the spring-pot whose quasi-property is ``parameter`` (None for an order)."""
        for branch in self.structure:
            for c_name, order in branch:
                if c_name == parameter:
                    return float(order) if not isinstance(order, str) else (None if values is None else values[order])
        return None

    def build(self, values: Mapping[str, float]) -> Network:
        """The network with these parameter values (stiffness unit, s, -)."""
        missing = [p for p in self.parameters if p not in values]
        if missing:
            raise UserInputError(f"model {self.name} needs {', '.join(missing)}")
        branches = []
        for branch in self.structure:
            branches.append(tuple(Springpot(float(values[c]), float(values[o]) if isinstance(o, str) else float(o))
                                  for c, o in branch))
        return Network(tuple(branches), self.name)


ORDER_NAMES = ("alpha", "beta", "kappa")


def _family(name, title, parameters, structure, pyrheo=""):
    return Family(name, title, tuple(parameters), tuple(tuple(b) for b in structure), pyrheo)


#: The named networks, simplest first.
FAMILIES: dict[str, Family] = {f.name: f for f in (
    _family("springpot", "spring-pot", ("V", "alpha"), [[("V", "alpha")]], "SpringPot"),
    _family("maxwell", "Maxwell (spring and dashpot in series)", ("G", "eta"), [[("G", 0.0), ("eta", 1.0)]],
            "Maxwell"),
    _family("kelvin_voigt", "Kelvin–Voigt (spring and dashpot in parallel)", ("G", "eta"),
            [[("G", 0.0)], [("eta", 1.0)]]),
    _family("standard_linear_solid", "standard linear solid (Zener: spring parallel to a Maxwell arm)",
            ("G_e", "G", "eta"), [[("G_e", 0.0)], [("G", 0.0), ("eta", 1.0)]], "Zener"),
    _family("fractional_maxwell_gel", "fractional Maxwell gel (spring and spring-pot in series)",
            ("G", "V", "alpha"), [[("G", 0.0), ("V", "alpha")]], "FractionalMaxwellGel"),
    _family("fractional_maxwell_liquid", "fractional Maxwell liquid (spring-pot and dashpot in series)",
            ("G", "beta", "eta"), [[("eta", 1.0), ("G", "beta")]], "FractionalMaxwellLiquid"),
    _family("fractional_kelvin_voigt_solid", "fractional Kelvin–Voigt solid (spring parallel to a spring-pot)",
            ("G", "V", "alpha"), [[("G", 0.0)], [("V", "alpha")]], "FractionalKelvinVoigtS"),
    _family("fractional_kelvin_voigt_liquid", "fractional Kelvin–Voigt liquid (spring-pot parallel to a dashpot)",
            ("G", "beta", "eta"), [[("G", "beta")], [("eta", 1.0)]], "FractionalKelvinVoigtD"),
    _family("fractional_maxwell", "fractional Maxwell (two spring-pots in series)", ("V", "alpha", "G", "beta"),
            [[("V", "alpha"), ("G", "beta")]], "FractionalMaxwell"),
    _family("fractional_kelvin_voigt", "fractional Kelvin–Voigt (two spring-pots in parallel)",
            ("V", "alpha", "G", "beta"), [[("V", "alpha")], [("G", "beta")]], "FractionalKelvinVoigt"),
    _family("fractional_zener_solid", "fractional Zener solid (spring parallel to spring and spring-pot in series)",
            ("G_e", "G", "V", "alpha"), [[("G_e", 0.0)], [("G", 0.0), ("V", "alpha")]], "FractionalZenerSolidS"),
    _family("fractional_zener_liquid", "fractional Zener liquid (spring parallel to spring-pot and dashpot in series)",
            ("G_e", "G", "beta", "eta"), [[("G_e", 0.0)], [("eta", 1.0), ("G", "beta")]], "FractionalZenerLiquidS"),
    _family("fractional_zener_liquid_dashpot", "fractional Zener liquid with a parallel dashpot",
            ("eta_e", "G", "beta", "eta"), [[("eta_e", 1.0)], [("eta", 1.0), ("G", "beta")]],
            "FractionalZenerLiquidD"),
    _family("fractional_zener_spring", "fractional Zener (spring parallel to a fractional Maxwell arm)",
            ("G_e", "V", "alpha", "G", "beta"), [[("G_e", 0.0)], [("V", "alpha"), ("G", "beta")]], "FractionalZenerS"),
    _family("fractional_zener", "fractional Zener (spring-pot parallel to a fractional Maxwell arm)",
            ("K", "kappa", "V", "alpha", "G", "beta"), [[("K", "kappa")], [("V", "alpha"), ("G", "beta")]],
            "FractionalZener"),
)}


def build(family: str, values: Mapping[str, float]) -> Network:
    """The network of ``family`` (a key of :data:`FAMILIES`) with parameter ``values``."""
    if family not in FAMILIES:
        raise UserInputError(f"model must be one of {', '.join(FAMILIES)}, got {family!r}")
    return FAMILIES[family].build(values)


def parameter_unit(family: str, parameter: str, stiffness: str, values: Mapping[str, float] | None = None) -> str:
    """The unit of a family's parameter as a report writes it: ``Pa``, ``Pa·s``, ``Pa·s^0.42``, ``""``."""
    f = FAMILIES[family]
    if parameter in ORDER_NAMES:
        return ""
    order = f.order_of(parameter, values)
    if order == 0.0:
        return stiffness
    if order == 1.0:
        return f"{stiffness}·s"
    return f"{stiffness}·s^{order:.3g}" if order is not None else f"{stiffness}·s^a"
