"""lmfit-style bounded fit parameters of a fractional Kelvin–Voigt chain.

A :class:`Parameter` is one named, bounded value that can be held fixed
(``vary=False``); :class:`Parameters` is an immutable, ordered set of them, and
:func:`chain_params` builds the default set ``K_1, nu_1, alpha_1, …`` of an
N-element chain.  :func:`porolube.rheology.fit_chain` takes them.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Iterator, Mapping

from porolube.errors import UserInputError

#: The three parameter kinds of an element, in order, and their units.
KINDS = ("K", "nu", "alpha")
UNITS = {"K": "N/m", "nu": "s", "alpha": ""}


@dataclass(frozen=True)
class Parameter:
    """One bounded fit parameter, as in lmfit.

    Attributes
    ----------
    name : str — ``K_n`` (N/m), ``nu_n`` (s) or ``alpha_n`` (-), n = 1, 2, …
    value : float or None — start value (``None``: seed from the data), or the fitted value
    min, max : float or None — bounds in the parameter's unit (``None``: the
        data-derived default of docs/theory.md, "Fitting")
    vary : bool — ``False`` holds the parameter at ``value``
    stderr : float or None — standard error of a fitted, varied parameter (its unit)
    """

    name: str
    value: float | None = None
    min: float | None = None
    max: float | None = None
    vary: bool = True
    stderr: float | None = None

    @property
    def element(self) -> int:
        """The element number n (1-based)."""
        return _parse_name(self.name)[1]

    @property
    def kind(self) -> str:
        """``"K"``, ``"nu"`` or ``"alpha"``."""
        return _parse_name(self.name)[0]


def _parse_name(name: str) -> tuple[str, int]:
    kind, _, index = str(name).rpartition("_")
    if kind not in KINDS or not index.isdigit() or int(index) < 1:
        raise UserInputError(f"unknown parameter {name!r}: names are K_n, nu_n or alpha_n with n = 1, 2, ...")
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
            _parse_name(name)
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

    def set(self, name: str, **changes) -> "Parameters":
        """A copy with ``name``'s ``value``, ``min``, ``max`` or ``vary`` changed."""
        _parse_name(name)
        if name in self:
            return Parameters(tuple(replace(p, **changes) if p.name == name else p for p in self.items))
        return Parameters((*self.items, Parameter(name, **changes)))


def chain_params(n: int, fix: Mapping[str, float] | None = None) -> Parameters:
    """Default parameters ``K_1, nu_1, alpha_1, …`` of an ``n``-element chain.

    Parameters
    ----------
    n : int — number of elements, ≥ 1
    fix : mapping, optional — values to hold, e.g. ``{"alpha_1": 1.0}`` (K: N/m, ν: s, α: -)
    """
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise UserInputError(f"the number of elements must be an integer >= 1, got {n!r}")
    params = Parameters(tuple(Parameter(f"{k}_{i}") for i in range(1, int(n) + 1) for k in KINDS))
    for name, value in (fix or {}).items():
        params = params.set(name, value=float(value), vary=False)
    return params
