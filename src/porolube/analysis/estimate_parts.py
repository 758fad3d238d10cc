"""The parts of the error estimates that go through a fitted chain or an impedance.

The creep curve's errors carried through a fit's linearisation to each element's parameters,
the fitted chain's storage and loss from those parameter errors, its departure from the
bearing's own K*(iω), and the direct K*(iω)'s mesh part; the relative-error helpers they
share with :mod:`porolube.analysis.accuracy` (docs/theory.md, "Error estimates").
"""
from __future__ import annotations

import numpy as np

from porolube.errors import ConvergenceError, UserInputError

__all__ = ["relative", "part_scale", "PART_FLOOR", "ELEMENT_KEYS", "parameter_sensitivity", "fit_parts",
           "spectra_parts", "direct_mesh_parts", "reference_impedance", "sampled_impedance", "supported_band", "chain_params",
           "REFERENCE_SAMPLES", "REFERENCE_AAA_TOL"]

#: Element parameters estimated, as (fit.to_dict key suffix, attribute).
ELEMENT_KEYS = (("K_f_N_per_m2", "K_f"), ("nu_s", "nu"), ("alpha", "alpha"))


def relative(a: float | np.ndarray, b: float | np.ndarray, scale=None):
    """|a − b| / |scale or a| (inf where the scale is zero)."""
    a, b = np.asarray(a, dtype=complex if np.iscomplexobj(a) else float), np.asarray(b)
    s = np.abs(a if scale is None else scale)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(s > 0, np.abs(a - b) / s, np.where(np.abs(a - b) > 0, np.inf, 0.0))
    return float(r) if r.ndim == 0 else r


#: Storage and loss are estimated relative to themselves (floored at this fraction of |K*|, so a
#: part that is exactly zero has a finite estimate).
PART_FLOOR = 1e-6


def part_scale(part: np.ndarray, k: np.ndarray) -> np.ndarray:
    """The scale of a storage or loss estimate: max(|part|, PART_FLOOR |K*|)."""
    return np.maximum(np.abs(part), PART_FLOOR * np.abs(k))


def _log_weights(t: np.ndarray) -> np.ndarray:
    """Width in ln t of the cell each sample represents (the fits' log-time weights)."""
    lt = np.log(t)
    edges = np.concatenate([[lt[0] - (lt[1] - lt[0]) / 2], (lt[1:] + lt[:-1]) / 2, [lt[-1] + (lt[-1] - lt[-2]) / 2]])
    w = np.diff(edges)
    return w * (w.size / w.sum())


def chain_params(chain) -> np.ndarray:
    return np.array([[e.K_f, e.nu, e.alpha] for e in chain.elements], dtype=float)


def _chain_from(params: np.ndarray, template):
    from porolube.rheology.models import Chain, FractionalKelvinVoigt

    elements = [FractionalKelvinVoigt(K_f=float(k), nu=float(n), alpha=float(min(1.0, a))) for k, n, a in params]
    return Chain(elements, C0=template.C0, eta=template.eta)


def parameter_sensitivity(chain, t: np.ndarray, dC_list: list[np.ndarray]) -> list[np.ndarray]:
    """δθ = (JᵀWJ)⁺ JᵀW δC for each δC: the change of each element's (K_f, ν, α) that a
    change δC(t) of the fitted curve would cause, to first order (arrays n_elements × 3)."""
    p0 = chain_params(chain)
    n = p0.shape[0]
    w = np.sqrt(_log_weights(t))
    cols = []
    for i in range(n):
        for j in range(3):
            p = p0.copy()
            if j < 2:
                h = 1e-6 * p[i, j]
            else:
                h = 1e-6 if p[i, 2] < 1.0 - 1e-6 else -1e-6
            p[i, j] += h
            cols.append((_chain_from(p, chain).compliance(t) - chain.compliance(t)) / h)
    J = np.column_stack(cols) * w[:, None]
    scale = np.linalg.norm(J, axis=0)
    scale[scale == 0] = 1.0
    out = []
    for dC in dC_list:
        sol, *_ = np.linalg.lstsq(J / scale, dC * w, rcond=1e-10)
        out.append((sol / scale).reshape(n, 3))
    return out


def _impedance_change(chain, p0: np.ndarray, d: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """The first-order change of the chain's K*(ω) for a parameter change d (n × 3): a
    directional difference small enough to keep every parameter in range, scaled back."""
    rel = np.max(np.abs(d) / np.abs(p0)) if np.any(d) else 0.0
    if rel == 0.0:
        return np.zeros(omega.shape, dtype=complex)
    eps = min(1.0, 1e-4 / rel)
    p = p0 + eps * d
    p[:, 2] = np.minimum(p[:, 2], 1.0)
    return (np.asarray(_chain_from(p, chain).impedance(omega)) - np.asarray(chain.impedance(omega))) / eps


def fit_parts(fit, creep, dC_mesh, dC_time, route: str) -> dict:
    """Per element parameter: {"mesh": …, "time": …} relative estimates."""
    if not getattr(fit, "success", False) or fit.chain is None or len(fit.chain.elements) == 0:
        return {}
    late = creep.t > 0
    t = creep.t[late]
    dCs = [dC_mesh[late]] + ([dC_time[late]] if dC_time is not None else [])
    try:
        deltas = parameter_sensitivity(fit.chain, t, dCs)
    except (ValueError, np.linalg.LinAlgError, FloatingPointError):
        return {}
    p0 = chain_params(fit.chain)
    out: dict[str, dict] = {}
    for i in range(p0.shape[0]):
        for j, (suffix, _) in enumerate(ELEMENT_KEYS):
            key = f"{route}.elements[{i}].{suffix}"
            out[key] = {"mesh": abs(deltas[0][i, j]) / abs(p0[i, j])}
            if len(deltas) > 1:
                out[key]["time"] = abs(deltas[1][i, j]) / abs(p0[i, j])
    return out


def direct_mesh_parts(result, impedance, factor: float) -> dict | None:
    """The direct K*(iω)'s mesh part per ω from a companion's ``impedance``: storage and loss, each
    relative to itself (:func:`part_scale`); None without both."""
    h = result.harmonic
    if h is None or impedance is None:
        return None
    k, kc = h.direct.impedance, np.asarray(impedance)
    return {"storage": factor * relative(k.real, kc.real, scale=part_scale(k.real, k)),
            "loss": factor * relative(k.imag, kc.imag, scale=part_scale(k.imag, k))}


def spectra_parts(result, direct_parts: dict | None, parts: dict, dC_mesh, dC_time) -> None:
    """Storage and loss: the direct ones' mesh estimate per ω (``direct_parts``, from
    :func:`direct_mesh_parts`), and the reported spectra's."""
    h = result.harmonic
    if direct_parts is not None:
        parts["harmonic.direct.storage_N_per_m2"] = {"mesh": direct_parts["storage"]}
        parts["harmonic.direct.loss_N_per_m2"] = {"mesh": direct_parts["loss"]}
    spectra = result.spectra
    if spectra is None:
        return
    from porolube.analysis.results import ROUTE_DIRECT

    fit, creep = result.fit, result.creep
    if result.spectra_route == ROUTE_DIRECT:
        if direct_parts is not None:
            parts["spectra.storage_N_per_m2"] = {"mesh": direct_parts["storage"]}
            parts["spectra.loss_N_per_m2"] = {"mesh": direct_parts["loss"]}
            if fit is not None and fit.success and creep is not None and dC_mesh is not None:
                _fitted_parts(fit, creep, np.asarray(h.direct.omega), dC_mesh, dC_time, parts,
                              "fitted", direct=np.asarray(h.direct.impedance))
        return
    if fit is None or creep is None or dC_mesh is None or not fit.success:
        return
    omega = np.asarray(spectra.omega)
    _fitted_parts(fit, creep, omega, dC_mesh, dC_time, parts, "spectra",
                  direct=reference_impedance(result, omega))


def reference_impedance(result, omega: np.ndarray) -> np.ndarray | None:
    """The bearing's own K*(iω) where it costs little beside a creep test: a rigid pad's exact
    K + iωB, or a flexible pad's from the modal basis its creep test built (None otherwise).

    Only the estimates use it: the fitted chain's departure from it is part of the fitted
    spectra's estimate, so a chain that misrepresents the bearing says so."""
    from porolube.coupled.harmonic import SPARSE_ABOVE_VERTICES

    model, steady, linear = result.model, result.steady, result.linear
    if model is None or steady is None or linear is None:
        return None
    if model.kind == "rigid":
        return linear.stiffness + 1j * omega * linear.damping
    pad = getattr(model.bearing, "pad", None)
    if pad is None or pad.pad_mesh.mesh.nvertices > SPARSE_ABOVE_VERTICES or pad.step_method not in ("modal", "scaled"):
        return None
    try:
        return sampled_impedance(model.linearise(steady), omega)
    except (ConvergenceError, UserInputError):
        return None


#: At most this many frequencies of a spectrum are solved for the reference K*(iω); the rest come
#: from the AAA rational approximant through them, checked at held-out frequencies.
REFERENCE_SAMPLES = 41
#: Largest relative error of that approximant at the held-out frequencies (else all are solved): the
#: reference only measures a fitted chain's departure, warned of above 2 % (measured 6e-5 on the
#: reference pad with 41 samples).
REFERENCE_AAA_TOL = 1e-3


def sampled_impedance(system, omega: np.ndarray) -> np.ndarray | None:
    """K*(iω) at every ``omega`` from solves at REFERENCE_SAMPLES of them and the AAA rational
    approximant through those, checked at the frequencies half-way between them (solved too);
    all frequencies are solved where the check fails.  None if K* is not finite."""
    from porolube.rheology.poles import aaa

    omega = np.asarray(omega, dtype=float)
    if omega.size <= 2 * REFERENCE_SAMPLES:
        k = np.asarray(system.impedance(1j * omega))
        return k if np.all(np.isfinite(k)) else None
    picks = np.unique(np.linspace(0, omega.size - 1, REFERENCE_SAMPLES).round().astype(int))
    held = np.unique(((picks[1:] + picks[:-1]) // 2)[::4])
    held = held[~np.isin(held, picks)]
    solved = np.asarray(system.impedance(1j * omega[np.concatenate([picks, held])]))
    if not np.all(np.isfinite(solved)):
        return None
    k_picks, k_held = solved[: picks.size], solved[picks.size:]
    import warnings

    with warnings.catch_warnings():  # a fractional response's cut is approximated, never converged
        warnings.simplefilter("ignore", RuntimeWarning)
        r = aaa(1j * omega[picks], k_picks, rtol=1e-13, max_terms=min(picks.size - 1, 30))
    if np.max(np.abs(r(1j * omega[held]) - k_held) / np.abs(k_held)) > REFERENCE_AAA_TOL:
        k = np.asarray(system.impedance(1j * omega))
        return k if np.all(np.isfinite(k)) else None
    k = np.asarray(r(1j * omega))
    k[picks], k[held] = k_picks, k_held
    return k


def _fitted_parts(fit, creep, omega, dC_mesh, dC_time, parts, prefix: str, direct=None) -> None:
    """The fitted chain's storage and loss: its parameters' errors (mesh, time) carried to K*(ω)
    and, beside the bearing's own K*(ω), its departure from it ("fit"); each relative to the part
    itself (:func:`part_scale`), NaN outside the band the creep record supports."""
    late = creep.t > 0
    try:
        dCs = [dC_mesh[late]] + ([dC_time[late]] if dC_time is not None else [])
        deltas = parameter_sensitivity(fit.chain, creep.t[late], dCs)
    except (ValueError, np.linalg.LinAlgError, FloatingPointError):
        return
    k0 = np.asarray(fit.chain.impedance(omega))
    p0 = chain_params(fit.chain)
    st, lo = {}, {}
    band = supported_band(creep)
    outside = (omega < band[0]) | (omega > band[1]) if band is not None else np.zeros(omega.shape, bool)
    for name, d in zip(("mesh", "time"), deltas):
        dk = _impedance_change(fit.chain, p0, d, omega)
        st[name] = np.where(outside, np.nan, np.abs(dk.real) / part_scale(k0.real, k0))
        lo[name] = np.where(outside, np.nan, np.abs(dk.imag) / part_scale(k0.imag, k0))
    if direct is not None:
        st["fit"] = np.where(outside, np.nan, relative(k0.real, direct.real, scale=part_scale(direct.real, direct)))
        lo["fit"] = np.where(outside, np.nan, relative(k0.imag, direct.imag, scale=part_scale(direct.imag, direct)))
    parts[f"{prefix}.storage_N_per_m2"] = st
    parts[f"{prefix}.loss_N_per_m2"] = lo


def supported_band(creep) -> tuple[float, float] | None:
    """The band of ω a creep record pins down: 1/t_end … 1/t_start (rad/s)."""
    if creep is None or creep.t.size < 2:
        return None
    t = creep.t[creep.t > 0]
    return float(1.0 / t[-1]), float(1.0 / t[0])
