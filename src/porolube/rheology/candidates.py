"""The models a material fit tries: the spring-pot families and the fractional Kelvin–Voigt chains,
each with its parameters, their transforms and bounds, and deterministic starts.

A :class:`Spec` names a model's parameters and builds the model record from their values.
The fitter works in x: ln of each positive parameter (moduli, viscosities,
quasi-properties, times, compliances), the value itself for an order.  Bounds are
generous and data-derived (``POSITIVE_SPAN`` e-folds either side of the data's scale);
orders of a family lie in ``ORDER_BOUNDS`` (0 and 1 are the spring and the dashpot, which
are families of their own), a chain's α in [0.1, 1] as for creep.

Starts (:func:`starts`) spread the model's characteristic time over the data's span and
its orders over (0, 1), from a generator seeded by the model's name, so a fit is the same
every time it runs.

References
----------
docs/theory.md, "Models beyond the chains"; pyRheo (I. Y. Miranda-Valdez et al.) and
RHEOS.jl name the same families.
"""
from __future__ import annotations

import math
import zlib
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from porolube.errors import UserInputError
from porolube.rheology.models import Chain, FractionalKelvinVoigt
from porolube.rheology.springpots import FAMILIES, ORDER_NAMES

#: ln-bounds of positive parameters: the data's scale times e^(±POSITIVE_SPAN) (±20 decades).
POSITIVE_SPAN = 46.0
#: Orders of a family's free spring-pots.
ORDER_BOUNDS = (0.01, 0.99)
#: A chain element's α, as for creep fits (porolube.rheology.search.ALPHA_MIN).
CHAIN_ALPHA_BOUNDS = (0.1, 1.0)
#: Families with two interchangeable spring-pots: reported with alpha >= beta (V with alpha).
SYMMETRIC = ("fractional_maxwell", "fractional_kelvin_voigt", "fractional_zener_spring", "fractional_zener")
#: Chains tried by ``auto`` beside the families: N elements and forms.
CHAIN_FORMS = ("chain", "chain+spring", "chain+dashpot", "chain+spring+dashpot")
AUTO_CHAIN_ELEMENTS = (1, 2)


@dataclass(frozen=True)
class Scales:
    """The data's scales: a modulus M (stiffness unit) and times τ (s) from the data's span.

    Attributes
    ----------
    modulus : float — a typical |G*| or G(t), or 1/J(t), of the data
    tau_lo, tau_hi : float — the time span the data see (s): t_min … t_max, or 1/ω_max … 1/ω_min
    """

    modulus: float
    tau_lo: float
    tau_hi: float

    @property
    def tau(self) -> float:
        return math.sqrt(self.tau_lo * self.tau_hi)


@dataclass(frozen=True)
class Spec:
    """One candidate model.

    Attributes
    ----------
    name : str — a family name, or ``chain``, ``chain+spring``, … with ``elements``
    parameters : tuple of str
    kinds : tuple of str — per parameter: ``modulus``, ``viscosity``, ``quasi`` (with an
        order), ``order``, ``time``, ``compliance``
    elements : int — chain elements (0 for a family)
    title : str
    """

    name: str
    parameters: tuple[str, ...]
    kinds: tuple[str, ...]
    elements: int = 0
    title: str = ""

    @property
    def label(self) -> str:
        return self.name if not self.elements else f"{self.name}, N = {self.elements}"

    @property
    def is_chain(self) -> bool:
        return self.elements > 0

    def build(self, values: Mapping[str, float]):
        """The model record (Network or Chain) with these values."""
        if not self.is_chain:
            return FAMILIES[self.name].build(values)
        elements = [FractionalKelvinVoigt(values[f"K_{i}"], values[f"nu_{i}"], values[f"alpha_{i}"])
                    for i in range(1, self.elements + 1)]
        return Chain(elements, C0=values.get("C0", 0.0), eta=values.get("eta", math.inf)).sorted()

    def bounds(self, scales: Scales) -> tuple[np.ndarray, np.ndarray]:
        """Bounds in x (ln of positive parameters, orders as they are)."""
        lo, hi = [], []
        for kind in self.kinds:
            if kind == "order":
                b = CHAIN_ALPHA_BOUNDS if self.is_chain else ORDER_BOUNDS
                lo.append(b[0])
                hi.append(b[1])
                continue
            centre = _centre(kind, scales)
            if kind == "time":
                lo.append(math.log(scales.tau_lo / 1e4))
                hi.append(math.log(scales.tau_hi * 1e4))
            else:
                lo.append(centre - POSITIVE_SPAN)
                hi.append(centre + POSITIVE_SPAN)
        return np.array(lo), np.array(hi)

    def swap(self, x: np.ndarray) -> np.ndarray | None:
        """The permutation of x that puts the larger order on (V, alpha), or None when x has it
        already (the two spring-pots of a :data:`SYMMETRIC` family are interchangeable)."""
        if self.name not in SYMMETRIC or self.is_chain:
            return None
        p = {name: i for i, name in enumerate(self.parameters)}
        if x[p["alpha"]] >= x[p["beta"]]:
            return None
        order = np.arange(len(self.parameters))
        for a, b in (("V", "G"), ("alpha", "beta")):
            order[p[a]], order[p[b]] = p[b], p[a]
        return order

    def to_values(self, x: np.ndarray) -> dict[str, float]:
        return {p: (float(v) if k == "order" else float(np.exp(v))) for p, k, v in zip(self.parameters, self.kinds, x)}

    def to_x(self, values: Mapping[str, float]) -> np.ndarray:
        return np.array([values[p] if k == "order" else math.log(values[p]) for p, k in zip(self.parameters, self.kinds)])


def _centre(kind: str, scales: Scales) -> float:
    """ln of a parameter's typical size: M, M τ, 1/M; a quasi-property's τ^a is inside the span."""
    M, tau = scales.modulus, scales.tau
    return {"modulus": math.log(M), "viscosity": math.log(M * tau), "quasi": math.log(M * math.sqrt(tau)),
            "compliance": -math.log(M), "time": math.log(tau)}[kind]


def family_spec(name: str) -> Spec:
    """The :class:`Spec` of a spring-pot family."""
    f = FAMILIES[name]
    kinds = []
    for p in f.parameters:
        if p in ORDER_NAMES:
            kinds.append("order")
            continue
        order = f.order_of(p)
        kinds.append("modulus" if order == 0.0 else "viscosity" if order == 1.0 else "quasi")
    return Spec(name, f.parameters, tuple(kinds), 0, f.title)


def chain_spec(form: str, n: int) -> Spec:
    """The :class:`Spec` of an n-element chain of ``form`` (``chain``, ``chain+spring``, …)."""
    if form not in CHAIN_FORMS:
        raise UserInputError(f"chain form must be one of {', '.join(CHAIN_FORMS)}, got {form!r}")
    params, kinds = [], []
    for i in range(1, n + 1):
        params += [f"K_{i}", f"nu_{i}", f"alpha_{i}"]
        kinds += ["modulus", "time", "order"]
    if "spring" in form:
        params.append("C0")
        kinds.append("compliance")
    if "dashpot" in form:
        params.append("eta")
        kinds.append("viscosity")
    title = f"fractional Kelvin–Voigt chain of {n} element{'s' if n > 1 else ''}" + (
        " with a series spring" if "spring" in form else "") + (" and a series dashpot" if "dashpot" in form else "")
    return Spec(form, tuple(params), tuple(kinds), n, title)


def all_specs() -> list[Spec]:
    """What ``auto`` tries: every family, then the chains of :data:`AUTO_CHAIN_ELEMENTS`."""
    specs = [family_spec(name) for name in FAMILIES]
    specs += [chain_spec(form, n) for n in AUTO_CHAIN_ELEMENTS for form in CHAIN_FORMS]
    return specs


def spec_named(model: str, elements: int | None = None) -> Spec:
    """The spec of ``model``: a family name, or a chain form with ``elements`` (default 1)."""
    if model in FAMILIES:
        return family_spec(model)
    if model in CHAIN_FORMS:
        return chain_spec(model, int(elements or 1))
    raise UserInputError(f"model must be auto, a family ({', '.join(FAMILIES)}) or a chain form "
                         f"({', '.join(CHAIN_FORMS)}), got {model!r}")


def starts(spec: Spec, scales: Scales, count: int, held: Mapping[str, float] | None = None) -> list[np.ndarray]:
    """``count`` deterministic starts in x: characteristic times log-uniform over the data's
    span (a decade beyond each end), orders uniform in (0.15, 0.85), amplitudes within ×/÷ 3
    of what makes the model's modulus at 1/τ of the data's size."""
    rng = np.random.default_rng(zlib.crc32(spec.label.encode()))
    lo, hi = spec.bounds(scales)
    out = []
    M = scales.modulus
    for k in range(count):
        # the first start: the middle of the span, orders 0.5; then random
        u = 0.5 if k == 0 else rng.uniform(-0.1, 1.1)
        tau = math.exp(math.log(scales.tau_lo) + u * (math.log(scales.tau_hi) - math.log(scales.tau_lo)))
        values: dict[str, float] = {}
        orders = {p: (0.5 if k == 0 else rng.uniform(0.15, 0.85)) for p, kind in zip(spec.parameters, spec.kinds)
                  if kind == "order"}
        if spec.is_chain:
            taus = np.sort(tau * np.exp(rng.uniform(-2.0, 2.0, spec.elements))) if k else \
                tau * np.exp(np.linspace(-1.5, 1.5, spec.elements)) if spec.elements > 1 else np.array([tau])
            for i in range(1, spec.elements + 1):
                values[f"K_{i}"] = M * spec.elements * math.exp(rng.uniform(-1.1, 1.1) if k else 0.0)
                values[f"nu_{i}"] = float(taus[i - 1])
                values[f"alpha_{i}"] = min(max(orders[f"alpha_{i}"] + 0.15, 0.15), 1.0)
            if "C0" in spec.parameters:
                values["C0"] = 0.3 / M
            if "eta" in spec.parameters:
                values["eta"] = 3.0 * M * scales.tau_hi
        else:
            f = FAMILIES[spec.name]
            values.update(orders)
            n_branches = len(f.structure)
            for p, kind in zip(spec.parameters, spec.kinds):
                if kind == "order":
                    continue
                order = f.order_of(p, values)
                share = M / n_branches * (math.exp(rng.uniform(-1.1, 1.1)) if k else 1.0)
                values[p] = share * tau**order
        if held:
            values.update(held)
        x = np.clip(spec.to_x(values), lo, hi)
        out.append(x)
    return out


def check_names(spec: Spec, names) -> None:
    """Refuse a held or bounded parameter the model does not have."""
    for name in names:
        if name not in spec.parameters:
            raise UserInputError(f"model {spec.label} has no parameter {name!r} (it has {', '.join(spec.parameters)})")


def kind_unit(kind: str, stiffness: str, order: float | None = None) -> str:
    """A parameter's unit as a report writes it (stiffness unit ``stiffness``)."""
    viscosity = {"Pa": "Pa·s", "N/m": "N·s/m", "N/m²": "N·s/m²"}.get(stiffness, f"{stiffness}·s")
    return {"modulus": stiffness, "viscosity": viscosity, "time": "s", "order": "",
            "compliance": f"1/({stiffness})" if "/" in stiffness else f"1/{stiffness}",
            "quasi": f"{stiffness}·s^{order:.3g}" if order is not None else f"{stiffness}·s^a"}[kind]

