"""lmfit-style bounded fit parameters of a fractional Kelvin–Voigt chain.

A :class:`Parameter` is one named, bounded value that can be held fixed
(``vary=False``); :class:`Parameters` is an immutable, ordered set of them.
The names are ``K_n``, ``nu_n``, ``alpha_n`` for element n = 1, 2, … and
``C0`` (the series spring's instantaneous compliance) and ``eta`` (the series
dashpot's viscosity).  :func:`chain_params` and :func:`model_params` build the
default sets; :func:`porolube.rheology.fit_model` takes them.

Units follow the data's compliance unit U (m/N, m²/N or 1/Pa): K in 1/U,
ν in s, α dimensionless, C0 in U, η in s/U.  The docstrings write U = m/N.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Iterator, Mapping

from porolube.errors import UserInputError

#: The three parameter kinds of an element, in order, and their units (for U = m/N).
KINDS = ("K", "nu", "alpha")
#: The series spring and dashpot, in the order the fitter keeps them.
TERMS = ("C0", "eta")
UNITS = {"K": "N/m", "nu": "s", "alpha": "", "C0": "m/N", "eta": "N s/m"}
_NAMES_HELP = "names are K_n, nu_n, alpha_n (n = 1, 2, ...), C0 or eta"


@dataclass(frozen=True)
class Parameter:
    """One bounded fit parameter, as in lmfit.

    Attributes
    ----------
    name : str — ``K_n`` (N/m), ``nu_n`` (s), ``alpha_n`` (-), ``C0`` (m/N) or ``eta`` (N·s/m)
    value : float or None — start value (``None``: seed from the data), or the fitted value
    min, max : float or None — bounds in the parameter's unit (``None``: the
        data-derived default of docs/theory.md, "Fitting")
    vary : bool — ``False`` holds the parameter at ``value``
    stderr : float or None — standard error of a fitted, varied parameter (its
        unit); ``None`` when held, at a bound, or not identifiable
    at_bound : str or None — ``"lower"`` or ``"upper"`` when the fit ended on that bound
    """

    name: str
    value: float | None = None
    min: float | None = None
    max: float | None = None
    vary: bool = True
    stderr: float | None = None
    at_bound: str | None = None

    @property
    def element(self) -> int:
        """The element number n (1-based); 0 for ``C0`` and ``eta``."""
        return parse_name(self.name)[1]

    @property
    def kind(self) -> str:
        """``"K"``, ``"nu"``, ``"alpha"``, ``"C0"`` or ``"eta"``."""
        return parse_name(self.name)[0]


def parse_name(name: str) -> tuple[str, int]:
    """(kind, element) of a parameter name; ``("C0", 0)`` and ``("eta", 0)`` for the terms.

    Raises
    ------
    UserInputError — not a parameter name
    """
    name = str(name)
    if name in TERMS:
        return name, 0
    kind, _, index = name.rpartition("_")
    if kind not in KINDS or not (index.isascii() and index.isdigit()) or int(index) < 1:
        raise UserInputError(f"unknown parameter {name!r}: {_NAMES_HELP}")
    return kind, int(index)


@dataclass(frozen=True)
class Parameters:
    """An immutable, ordered set of :class:`Parameter` records, indexed by name.

    ``params["alpha_1"]`` is a record; ``params.set("alpha_1", value=1.0,
    vary=False)`` is a new set with that record changed (or added).
    """

    items: tuple[Parameter, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "items", tuple(self.items))
        names = [p.name for p in self.items]
        for name in names:
            parse_name(name)
        if len(set(names)) != len(names):
            raise UserInputError(f"duplicate parameter names in {names}")

    def __getitem__(self, name: str) -> Parameter:
        for p in self.items:
            if p.name == name:
                return p
        raise KeyError(name)

    def __contains__(self, name: object) -> bool:
        return any(p.name == name for p in self.items)

    def __iter__(self) -> Iterator[Parameter]:
        return iter(self.items)

    def __len__(self) -> int:
        return len(self.items)

    @property
    def n_elements(self) -> int:
        """The highest element number named (0 if none)."""
        return max((p.element for p in self.items), default=0)

    @property
    def names_terms(self) -> tuple[str, ...]:
        """The series terms (``C0``, ``eta``) named."""
        return tuple(t for t in TERMS if t in self)

    def set(self, name: str, **changes) -> "Parameters":
        """A copy with ``name``'s ``value``, ``min``, ``max`` or ``vary`` changed."""
        parse_name(name)
        if name in self:
            return Parameters(tuple(replace(p, **changes) if p.name == name else p for p in self.items))
        return Parameters((*self.items, Parameter(name, **changes)))

    def fix(self, values: Mapping[str, float] | None) -> "Parameters":
        """A copy with each ``name: value`` of ``values`` held."""
        params = self
        for name, value in (values or {}).items():
            params = params.set(name, value=float(value), vary=False)
        return params

    def bound(self, bounds: Mapping[str, tuple[float | None, float | None]] | None) -> "Parameters":
        """A copy with each ``name: (min, max)`` of ``bounds`` set (``None`` keeps the default)."""
        params = self
        for name, (lo, hi) in (bounds or {}).items():
            params = params.set(name, min=None if lo is None else float(lo), max=None if hi is None else float(hi))
        return params


def model_params(n: int, spring: bool = False, dashpot: bool = False,
                 fix: Mapping[str, float] | None = None) -> Parameters:
    """Default parameters of an ``n``-element chain with an optional series spring and dashpot.

    Parameters
    ----------
    n : int — number of elements, ≥ 1
    spring : bool — include ``C0`` (m/N);  dashpot : bool — include ``eta`` (N·s/m)
    fix : mapping, optional — values to hold, e.g. ``{"alpha_1": 1.0}``
    """
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise UserInputError(f"the number of elements must be an integer >= 1, got {n!r}")
    items = [Parameter(f"{k}_{i}") for i in range(1, int(n) + 1) for k in KINDS]
    items += [Parameter(t) for t, on in zip(TERMS, (spring, dashpot)) if on]
    return Parameters(tuple(items)).fix(fix)


def chain_params(n: int, fix: Mapping[str, float] | None = None) -> Parameters:
    """Default parameters ``K_1, nu_1, alpha_1, …`` of an ``n``-element chain.

    Parameters
    ----------
    n : int — number of elements, ≥ 1
    fix : mapping, optional — values to hold, e.g. ``{"alpha_1": 1.0}`` (K: N/m, ν: s, α: -)
    """
    return model_params(n, fix=fix)


def correlation_lines(names, correlation, min_correlation: float) -> list[str]:
    """The report's ``[[Correlations]]`` block (lmfit's form): every pair of ``names`` whose
    correlation (a square array over them) is at least ``min_correlation`` in size, largest first;
    no lines when there is none."""
    import math

    pairs = []
    for a in range(len(names)):
        for b in range(a + 1, len(names)):
            r = float(correlation[a, b])
            if math.isfinite(r) and abs(r) >= min_correlation:
                pairs.append((abs(r), f"    C({names[a]}, {names[b]}) = {r:+.4f}"))
    if not pairs:
        return []
    return [f"[[Correlations]] (unreported correlations are < {min_correlation:.3f})",
            *(text for _, text in sorted(pairs, reverse=True))]
